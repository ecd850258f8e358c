// plumb/core/correction_flags.hpp - the flag bits of a corrected row: which
// case of the correction applied, and what the quality checks found
// (docs/method.md, "Flags").
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>

namespace plumb {

/// Which case applied to a row: a bit set, written as words joined by '|'.
enum class CorrectionFlag : unsigned {
  corrected = 1u << 0,       ///< inside the table: dphi interpolated and applied
  extrapolated = 1u << 1,    ///< below the lowest row: dphi extrapolated and applied
  passed_through = 1u << 2,  ///< above the reference row or the user's bound: unchanged
  dead_zone = 1u << 3,       ///< theta < theta_lim (eq. 7): values present, not trustworthy
  below_min = 1u << 4,       ///< theta < theta_min (eq. 9): the correction is below the noise
  vertical = 1u << 5,        ///< no toolface at all: nothing to correct
  no_magnetic = 1u << 6,     ///< no magnetometer: no azimuth
  null_input = 1u << 7,      ///< a triad value of the row is the log's NULL (LAS): what it needs is not computed
  gtotal_off = 1u << 8,      ///< |G| outside the tolerance of its expected value (plumb/core/qc.hpp)
  btotal_off = 1u << 9,      ///< |B| outside the tolerance of its expected value
  dip_off = 1u << 10,        ///< the magnetic dip outside the tolerance of its expected value
  beyond_stand = 1u << 11,   ///< above where the stand determines the correction: every angle unchanged
};

/// Each flag: its bit, its word (the CSV output's `flags`) and what it means
/// (the LAS output's legend of FLAG), in bit order.
struct CorrectionFlagInfo {
  CorrectionFlag flag;
  const char* word;
  const char* meaning;
};
extern const std::array<CorrectionFlagInfo, 12> correction_flags;

/// The words of the bits set in `flags`, joined by '|' ("" when none).
std::string correction_flag_words(unsigned flags);
/// The bits of words as correction_flag_words writes them ("" is none);
/// empty for a word that is not a flag's, an empty word or a word given twice.
std::optional<unsigned> parse_correction_flag_words(std::string_view words);

/// How many rows (frames) of a run carry each flag: the run's summary line
/// (plumb correct, plumb angles).
struct FlagCounts {
  static constexpr std::size_t n_flags = std::tuple_size_v<std::remove_cv_t<decltype(correction_flags)>>;
  std::size_t rows = 0;                 ///< rows counted
  std::array<std::size_t, n_flags> set{};  ///< per entry of correction_flags: rows with its bit
  std::size_t qc_flagged = 0;           ///< rows with any QC bit (gtotal_off, btotal_off, dip_off)

  /// Counts one row with `flags`.
  void add(unsigned flags) noexcept;
  FlagCounts& operator+=(const FlagCounts& other) noexcept;
  /// Rows with `flag`.
  std::size_t count(CorrectionFlag flag) const noexcept;
};

/// One line of what `counts` found: with a corrector (`corrected` true) the
/// rows corrected, extrapolated, passed through, in the dead zone, beyond the
/// stand; for the angles alone the rows without a toolface or an azimuth;
/// then the rows QC flagged, or "QC not applied" when `qc` is false.
std::string flag_summary(const FlagCounts& counts, bool corrected, bool qc);

}  // namespace plumb
