// plumb/io/log_columns.hpp - the columns `plumb angles` and `plumb correct`
// add to a log, declared once: CSV name, LAS mnemonic, unit, description, when
// the column is written and where its value comes from. The CSV writer, the
// LAS writer, the block paths' text, the commands' help and the column list of
// docs/formats.md follow this table (tests/test_log_columns.cpp holds the
// document to it). Adding a column is one entry here plus its computation (a
// field of AnglesBlock that the kernel fills).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <plumb/core/frame_block.hpp>

namespace plumb {

/// What a column's unit is.
enum class ColumnUnit {
  none,      ///< a count or a bit set
  deg,       ///< degrees
  gravity,   ///< the accelerometer triad's unit (a LAS curve's as written; CSV: none stated)
  magnetic,  ///< the magnetometer triad's unit
};

/// How a column's value is written (src/io/frame_text.hpp).
enum class ColumnKind {
  angle,           ///< deg, fixed with --digits decimals (inclination, dip, a standard uncertainty)
  circular_angle,  ///< deg in [0, 360), fixed with --digits decimals; one that rounds to 360 is 0
  magnitude,       ///< 9 significant digits
  flags,           ///< CSV: the flags' words joined by '|'; LAS: the number, the sum of the bits
  count,           ///< a whole number (the rows averaged into a frame)
};

/// When a run writes the column.
enum class ColumnWhen {
  always,             ///< angles and correct
  averaged,           ///< frames of more than one row (--average N > 1 or auto), right after the input's columns
  corrected,          ///< correct
  uncertainty,        ///< correct with the readings' noise (--noise or --sigma)
  smoothed,           ///< correct with a moving mean of more than one frame (--smooth M > 1)
  located,            ///< the well's place and date given (--lat, --lon, --date): the field there is known
  located_corrected,  ///< correct, with the well's place and date
};

struct OutputColumn {
  std::string_view csv_name;
  std::string_view mnemonic;  ///< LAS
  ColumnUnit unit;
  ColumnKind kind;
  ColumnWhen when;
  /// What it is, for the help and the LAS ~C line (a flags column's ~C line
  /// lists its bits instead); for a smoothed column a format with one {}, the
  /// window's frames.
  std::string_view description;
  /// The range of its values, as docs/formats.md gives it.
  std::string_view range;
  /// Its value in the kernel's output (angles, magnitudes: NaN when
  /// undefined); nullptr for the flags (AnglesBlock::flags) and the count.
  std::vector<double> AnglesBlock::*value = nullptr;
  /// A smoothed column: the column whose values it is the moving circular
  /// mean of (nullptr otherwise; `value` then is nullptr).
  std::vector<double> AnglesBlock::*smooths = nullptr;
};

/// Every column plumb adds, in the order a run writes those it has.
inline constexpr std::array output_columns{
    OutputColumn{"n_avg", "NAVG", ColumnUnit::none, ColumnKind::count, ColumnWhen::averaged,
                 "raw rows averaged into the frame", ">= 1"},
    OutputColumn{"inc_deg", "INC", ColumnUnit::deg, ColumnKind::angle, ColumnWhen::always, "inclination",
                 "[0, 180]", &AnglesBlock::inc_deg},
    OutputColumn{"tf_deg", "TF", ColumnUnit::deg, ColumnKind::circular_angle, ColumnWhen::always,
                 "toolface, uncorrected", "[0, 360)", &AnglesBlock::tf_deg},
    OutputColumn{"azi_deg", "AZI", ColumnUnit::deg, ColumnKind::circular_angle, ColumnWhen::always,
                 "magnetic azimuth from the uncorrected toolface", "[0, 360)", &AnglesBlock::azi_deg},
    OutputColumn{"azi_true_deg", "AZI_T", ColumnUnit::deg, ColumnKind::circular_angle, ColumnWhen::located,
                 "AZI referenced to true north: AZI + the declination (WMM2025)", "[0, 360)",
                 &AnglesBlock::azi_true_deg},
    OutputColumn{"gtotal", "GTOT", ColumnUnit::gravity, ColumnKind::magnitude, ColumnWhen::always, "|G|, total gravity",
                 "> 0", &AnglesBlock::g_total},
    OutputColumn{"btotal", "BTOT", ColumnUnit::magnetic, ColumnKind::magnitude, ColumnWhen::always,
                 "|B|, total magnetic field", ">= 0", &AnglesBlock::b_total},
    OutputColumn{"dip_deg", "DIP", ColumnUnit::deg, ColumnKind::angle, ColumnWhen::always, "magnetic dip", "[-90, 90]",
                 &AnglesBlock::dip_deg},
    OutputColumn{"gtf_deg", "GTF", ColumnUnit::deg, ColumnKind::circular_angle, ColumnWhen::always,
                 "high-side gravity toolface of the +y axis (TF + 180)", "[0, 360)", &AnglesBlock::gtf_deg},
    OutputColumn{"mtf_deg", "MTF", ColumnUnit::deg, ColumnKind::circular_angle, ColumnWhen::always,
                 "magnetic toolface of the +y axis (from magnetic north)", "[0, 360)", &AnglesBlock::mtf_deg},
    OutputColumn{"tf_ref_deg", "TFREF", ColumnUnit::deg, ColumnKind::circular_angle, ColumnWhen::always,
                 "the toolface to steer by: MTF below --tf-switch, GTF at and above it", "[0, 360)",
                 &AnglesBlock::tf_ref_deg},
    OutputColumn{"inc_corr_deg", "INC_C", ColumnUnit::deg, ColumnKind::angle, ColumnWhen::corrected,
                 "inclination of the corrected gravity vector (the table's offset out)", "[0, 180]",
                 &AnglesBlock::inc_corr_deg},
    OutputColumn{"tf_corr_deg", "TF_C", ColumnUnit::deg, ColumnKind::circular_angle, ColumnWhen::corrected,
                 "toolface corrected by the calibration table", "[0, 360)", &AnglesBlock::tf_corr_deg},
    OutputColumn{"azi_corr_deg", "AZI_C", ColumnUnit::deg, ColumnKind::circular_angle, ColumnWhen::corrected,
                 "magnetic azimuth from the corrected toolface and inclination", "[0, 360)",
                 &AnglesBlock::azi_corr_deg},
    OutputColumn{"azi_corr_true_deg", "AZI_C_T", ColumnUnit::deg, ColumnKind::circular_angle,
                 ColumnWhen::located_corrected, "AZI_C referenced to true north: AZI_C + the declination (WMM2025)",
                 "[0, 360)", &AnglesBlock::azi_corr_true_deg},
    OutputColumn{"gtf_corr_deg", "GTF_C", ColumnUnit::deg, ColumnKind::circular_angle, ColumnWhen::corrected,
                 "high-side gravity toolface of the corrected gravity vector (TF_C + 180)", "[0, 360)",
                 &AnglesBlock::gtf_corr_deg},
    OutputColumn{"mtf_corr_deg", "MTF_C", ColumnUnit::deg, ColumnKind::circular_angle, ColumnWhen::corrected,
                 "magnetic toolface of the corrected gravity vector", "[0, 360)", &AnglesBlock::mtf_corr_deg},
    OutputColumn{"tf_ref_corr_deg", "TFREF_C", ColumnUnit::deg, ColumnKind::circular_angle, ColumnWhen::corrected,
                 "MTF_C below --tf-switch (of INC_C), GTF_C at and above it", "[0, 360)",
                 &AnglesBlock::tf_ref_corr_deg},
    OutputColumn{"flags", "FLAG", ColumnUnit::none, ColumnKind::flags, ColumnWhen::always,
                 "what applied to the frame (LAS: its bits, listed in ~O)", "bits"},
    OutputColumn{"inc_corr_sd_deg", "INC_C_SD", ColumnUnit::deg, ColumnKind::angle, ColumnWhen::uncertainty,
                 "standard uncertainty of INC_C (the reading's noise and the calibration's)", "[0, 52]",
                 &AnglesBlock::inc_corr_sd_deg},
    OutputColumn{"tf_corr_sd_deg", "TF_C_SD", ColumnUnit::deg, ColumnKind::angle, ColumnWhen::uncertainty,
                 "standard uncertainty of TF_C (the reading's noise and the calibration's)", "[0, 104]",
                 &AnglesBlock::tf_corr_sd_deg},
    OutputColumn{"azi_corr_sd_deg", "AZI_C_SD", ColumnUnit::deg, ColumnKind::angle, ColumnWhen::uncertainty,
                 "standard uncertainty of AZI_C (the reading's noise and the calibration's)", "[0, 104]",
                 &AnglesBlock::azi_corr_sd_deg},
    OutputColumn{"tf_corr_smooth_deg", "TF_C_SM", ColumnUnit::deg, ColumnKind::circular_angle, ColumnWhen::smoothed,
                 "TF_C, moving circular mean over {} frames", "[0, 360)", nullptr, &AnglesBlock::tf_corr_deg},
    OutputColumn{"azi_corr_smooth_deg", "AZI_C_SM", ColumnUnit::deg, ColumnKind::circular_angle, ColumnWhen::smoothed,
                 "AZI_C, moving circular mean over {} frames", "[0, 360)", nullptr, &AnglesBlock::azi_corr_deg},
};

/// Which of the columns a run writes.
struct ColumnSelection {
  bool averaged = false;     ///< frames of more than one row
  bool corrected = false;    ///< a corrector
  bool uncertainty = false;  ///< a corrector and the readings' noise
  bool smoothed = false;     ///< a moving mean of more than one frame
  bool located = false;      ///< the field at the well's place and date

  constexpr bool has(ColumnWhen when) const noexcept {
    switch (when) {
      case ColumnWhen::always:
        return true;
      case ColumnWhen::averaged:
        return averaged;
      case ColumnWhen::corrected:
        return corrected;
      case ColumnWhen::uncertainty:
        return uncertainty;
      case ColumnWhen::smoothed:
        return smoothed;
      case ColumnWhen::located:
        return located;
      case ColumnWhen::located_corrected:
        return located && corrected;
    }
    return false;
  }
};

/// The text of a unit for a LAS ~C line: "deg", the triads' unit as written
/// (`gravity`, `magnetic`), or empty.
inline std::string column_unit_text(ColumnUnit unit, std::string_view gravity, std::string_view magnetic) {
  switch (unit) {
    case ColumnUnit::deg:
      return "deg";
    case ColumnUnit::gravity:
      return std::string(gravity);
    case ColumnUnit::magnetic:
      return std::string(magnetic);
    case ColumnUnit::none:
      break;
  }
  return {};
}

}  // namespace plumb
