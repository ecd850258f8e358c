// plumb/correction.hpp - toolface and azimuth correction by the table
// (paper: "используя исправленное значение в формуле (3)"; docs/method.md,
// "6. Correction").
//
//   phi_corr   = phi + dphi(theta, phi)   inside the table's domain, up to the
//                reference inclination (dphi = 0 there by construction)
//   alpha_corr = consistent eq. (3) with phi_corr (angles.hpp,
//                docs/conventions.md)
//
// Above the reference row (or above a lower bound the user sets) phi passes
// through unchanged. Below the lowest row the table is extrapolated by a named
// rule and the row says so. With method limits known (eq. 7, 9), rows below
// the dead-zone bound theta_lim keep their values but are flagged, and rows
// below theta_min (where the table's errors drown in noise) are flagged too.
//
// Corrector::correct_reading is the one place that does all of this for a
// reading (G, B): the library's twin of the firmware's plumb_fw_correct
// (firmware/plumb_fw.h).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "plumb/angles.hpp"
#include "plumb/calibration_table.hpp"
#include "plumb/frame_block.hpp"
#include "plumb/node_grid.hpp"

namespace plumb {

/// spline: Hyman-limited makima (plumb/spline_surface.hpp); triangulation:
/// planes of a fixed triangulation (plumb/triangulation.hpp); linear: linear
/// along each row and across rows (plumb/linear_surface.hpp); model: the
/// absolute correction of the physical residual-error model
/// (plumb/residual_model.hpp, docs/model.md) plus the table's gated residual
/// after it, interpolated by the spline surface.
enum class InterpolationMethod { spline, triangulation, linear, model };

/// "spline", "triangulation", "linear" or "model"; ParameterError("method") otherwise.
InterpolationMethod parse_method(std::string_view text);
const char* method_name(InterpolationMethod m);
/// "hold", "linear_log" or "inverse_sine"; ParameterError("below") otherwise
/// (the field of CorrectorOptions it sets).
Extrapolation parse_extrapolation(std::string_view text);
const char* extrapolation_name(Extrapolation e);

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
  gtotal_off = 1u << 8,      ///< |G| outside the tolerance of its expected value (plumb/qc.hpp)
  btotal_off = 1u << 9,      ///< |B| outside the tolerance of its expected value
  dip_off = 1u << 10,        ///< the magnetic dip outside the tolerance of its expected value
};

/// Each flag: its bit, its word (the CSV output's `flags`) and what it means
/// (the LAS output's legend of FLAG), in bit order.
struct CorrectionFlagInfo {
  CorrectionFlag flag;
  const char* word;
  const char* meaning;
};
extern const std::array<CorrectionFlagInfo, 11> correction_flags;

/// The words of the bits set in `flags`, joined by '|' ("" when none).
std::string correction_flag_words(unsigned flags);

/// The CorrectionFlag bits (vertical, no_magnetic) of StationFlag bits.
unsigned correction_bits_of_station(unsigned station_flags);

struct CorrectorOptions {
  InterpolationMethod method = InterpolationMethod::spline;
  Extrapolation below = Extrapolation::inverse_sine;
  /// Pass phi through above this inclination (deg, finite > 0); default: the
  /// reference row.
  std::optional<double> max_inc_deg;
};

/// One reading corrected: its raw angles and every corrected quantity. The
/// firmware's plumb_fw_result in radians, plus the dip, with undefined values
/// empty instead of 0.
struct CorrectedReading {
  StationAngles<double> angles;       ///< raw: eq. (1)-(3), |G|, |B|, dip (angles.hpp)
  double dphi_deg = 0;                ///< applied correction; 0 when passed through or vertical
  std::optional<double> tf_corr_rad;  ///< phi + dphi, [0, 2 pi); empty when vertical
  /// Consistent eq. (3) with tf_corr, [0, 2 pi); empty when vertical, without a
  /// magnetometer reading, or when the field's horizontal part vanishes there.
  std::optional<double> azi_corr_rad;
  unsigned flags = 0;  ///< CorrectionFlag bits
};

/// The table with its interpolator, ready to correct frames. Building it
/// validates the options (ParameterError("max_inc_deg")) and the table as an
/// interpolation grid (DataError naming `file`). With method model the
/// table's stored model is used, or fitted now when the table has none
/// (DataError naming `file` when the table cannot determine it); table()
/// then holds it.
///
/// Method model, by region: inside the table phi_corr = phi_model + k r
/// (flag corrected); below the lowest row the model extrapolates itself and
/// the lowest row's gated residual is held (flag extrapolated); above the
/// reference row the model still corrects (its absolute correction does not
/// vanish there) and the residual is 0 (flag corrected). --max-inc passes
/// through as for every method.
class Corrector {
 public:
  Corrector(const CalibrationTable& table, const CorrectorOptions& options, const std::string& file);
  ~Corrector();
  Corrector(Corrector&&) noexcept;

  /// dphi (deg) at a computed (theta, phi), with the region it fell in: the
  /// interpolation alone, without the options' bound or the flags.
  Interpolated dphi_deg(double inc_rad, double tf_rad) const;

  /// Corrects one (averaged) reading: G the accelerometer triad, B the
  /// magnetometer triad or nullopt, tool frame, any units. The flags:
  ///  * vertical (x = y = 0: no toolface): tf_corr and azi_corr empty, dphi 0,
  ///    nothing else but no_magnetic;
  ///  * otherwise exactly one of corrected, extrapolated, passed_through, plus
  ///    dead_zone / below_min when the table holds limits and theta is below
  ///    theta_lim (eq. 7) / theta_min (eq. 9);
  ///  * no_magnetic when B is absent, zero or not finite (no azimuth, |B|, dip).
  /// Returns nullopt, and never throws, when G has zero length or is not
  /// finite: such a reading has no direction (callers that read files refuse
  /// it earlier, with its line).
  std::optional<CorrectedReading> correct_reading(const Vec3<double>& G, const std::optional<Vec3<double>>& B) const;
  /// correct_reading for every frame of `in`, into `out` (every array
  /// resized to in.size(); tf_corr_sd_deg only with method model): the
  /// raw angles as station_angles_block gives them, tf_corr, azi_corr and
  /// the flags (plumb/frame_block.hpp). Never throws on data.
  void correct_block(const TriadBlock& in, AnglesBlock& out) const;
  /// With method model: the standard uncertainty (deg) of the corrected
  /// toolface at a computed (theta, phi) from the model's parameter
  /// covariance (ResidualModel::toolface_sd_rad); empty for other methods or
  /// where the model has no toolface.
  std::optional<double> correction_sd_deg(double inc_rad, double tf_rad) const;
  /// The model used by method model (nullptr for the other methods).
  const ResidualModel* residual_model() const noexcept;
  const CalibrationTable& table() const noexcept { return table_; }
  const CorrectorOptions& options() const noexcept { return options_; }

 private:
  struct Impl;
  CalibrationTable table_;
  CorrectorOptions options_;
  std::unique_ptr<Impl> impl_;
};

/// The node grid of a table (dphi in deg as values), for the interpolators.
NodeGrid table_grid(const CalibrationTable& table);

/// Builds the corrector of every interpolating method (spline, triangulation,
/// linear) on `table`, the checks that correct, evaluate and export apply to
/// a table they read: a table that passes can be used by every command.
/// Throws DataError(file, 0, "table cannot be interpolated: ...") naming the
/// method and the rows and nodes (calibrate passes the stand file).
void check_interpolable(const CalibrationTable& table, const std::string& file);

}  // namespace plumb
