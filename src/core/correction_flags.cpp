// The flag bits of a corrected row; see plumb/core/correction_flags.hpp.
#include "plumb/core/correction_flags.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace plumb {

const std::array<CorrectionFlagInfo, 12> correction_flags{{
    {CorrectionFlag::corrected, "corrected", "inside the table, the toolface correction interpolated and applied"},
    {CorrectionFlag::extrapolated, "extrapolated",
     "below the table's lowest row, the correction extrapolated and applied"},
    {CorrectionFlag::passed_through, "passed_through",
     "above the reference row (or --max-inc), the toolface unchanged"},
    {CorrectionFlag::dead_zone, "dead_zone", "in the dead zone (below theta_lim): values present but not trustworthy"},
    {CorrectionFlag::below_min, "below_min", "below theta_min: the correction is below the noise"},
    {CorrectionFlag::vertical, "vertical", "no toolface at all (x = y = 0)"},
    {CorrectionFlag::no_magnetic, "no_magnetic", "no magnetometer reading, no azimuth"},
    {CorrectionFlag::null_input, "null_input", "a triad value of the row is NULL: what it needs is NULL too"},
    {CorrectionFlag::gtotal_off, "gtotal_off", "|G| outside the tolerance of its expected value (--g-total, --g-tol)"},
    {CorrectionFlag::btotal_off, "btotal_off", "|B| outside the tolerance of its expected value (--b-total, --b-tol)"},
    {CorrectionFlag::dip_off, "dip_off", "the magnetic dip outside the tolerance of its expected value (--dip)"},
    {CorrectionFlag::beyond_stand, "beyond_stand",
     "above where the stand determines the correction, every angle unchanged"},
}};

std::string correction_flag_words(unsigned flags) {
  std::string out;
  for (const CorrectionFlagInfo& f : correction_flags) {
    if (!(flags & unsigned(f.flag))) continue;
    if (!out.empty()) out += '|';
    out += f.word;
  }
  return out;
}

std::optional<unsigned> parse_correction_flag_words(std::string_view words) {
  unsigned flags = 0;
  if (words.empty()) return flags;
  for (std::size_t start = 0;;) {
    const std::size_t end = std::min(words.find('|', start), words.size());
    const std::string_view word = words.substr(start, end - start);
    const auto it = std::find_if(correction_flags.begin(), correction_flags.end(),
                                 [&](const CorrectionFlagInfo& f) { return word == f.word; });
    if (it == correction_flags.end() || (flags & unsigned(it->flag))) return std::nullopt;
    flags |= unsigned(it->flag);
    if (end == words.size()) return flags;
    start = end + 1;
  }
}

namespace {
constexpr unsigned qc_bits =
    unsigned(CorrectionFlag::gtotal_off) | unsigned(CorrectionFlag::btotal_off) | unsigned(CorrectionFlag::dip_off);
}  // namespace

void FlagCounts::add(unsigned flags) noexcept {
  ++rows;
  for (std::size_t k = 0; k < n_flags; ++k) set[k] += (flags & unsigned(correction_flags[k].flag)) ? 1u : 0u;
  qc_flagged += (flags & qc_bits) ? 1u : 0u;
}

FlagCounts& FlagCounts::operator+=(const FlagCounts& other) noexcept {
  rows += other.rows;
  for (std::size_t k = 0; k < n_flags; ++k) set[k] += other.set[k];
  qc_flagged += other.qc_flagged;
  return *this;
}

std::size_t FlagCounts::count(CorrectionFlag flag) const noexcept {
  for (std::size_t k = 0; k < n_flags; ++k)
    if (correction_flags[k].flag == flag) return set[k];
  return 0;  // unreachable: every flag has its entry
}

std::string flag_summary(const FlagCounts& c, bool corrected, bool qc) {
  std::string out = fmt::format("{} rows", c.rows);
  if (corrected)
    out += fmt::format(": {} corrected, {} extrapolated below the lowest row, {} passed through, {} in the dead zone, "
                       "{} beyond the stand",
                       c.count(CorrectionFlag::corrected), c.count(CorrectionFlag::extrapolated),
                       c.count(CorrectionFlag::passed_through), c.count(CorrectionFlag::dead_zone),
                       c.count(CorrectionFlag::beyond_stand));
  else
    out += fmt::format(": {} without a toolface (vertical), {} without an azimuth (no magnetometer)",
                       c.count(CorrectionFlag::vertical), c.count(CorrectionFlag::no_magnetic));
  out += qc ? fmt::format(", {} flagged by QC", c.qc_flagged) : std::string(", QC not applied (no expected field given)");
  if (const std::size_t nulls = c.count(CorrectionFlag::null_input)) out += fmt::format(", {} with a NULL input", nulls);
  return out;
}

}  // namespace plumb
