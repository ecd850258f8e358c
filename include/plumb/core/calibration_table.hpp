// plumb/core/calibration_table.hpp - the table of toolface errors (paper eq. 5,
// sec. "Results"; docs/method.md) built from stand data. Its JSON file is
// plumb/io/table_file.hpp (docs/formats.md, "Calibration table").
//
// On a stand the tool is set to about the paper's inclinations
// (paper::stand_incs_deg, 0.25 to 16 deg; "tilts"; not precisely: the computed
// inclination is what counts) and at each tilt visits the same roll positions,
// about every paper::roll_step_deg. For roll position j the reference toolface
// phi_ref_j is the one computed at the reference tilt (paper::reference_inc_deg);
// the entry of tilt i is
//     dphi_ij = wrap(phi_ref_j - phi_ij)            (deg, in (-180, 180])
// stored at the computed (theta_ij, phi_ij). P_max(theta_i) = max_j |dphi_ij|.
// Adding dphi to a computed toolface moves it to what the tool would have read
// at the reference tilt; no precise rotary limb is needed.
#pragma once

#include <cstddef>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <plumb/core/angles.hpp>
#include <plumb/core/axes.hpp>
#include <plumb/core/base_calibration.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/core/residual_model.hpp>

namespace plumb {

/// One averaged stand position, as read from a stand file.
struct StandPosition {
  std::string station;  ///< label of the station in the stand file
  long long tilt = 0;   ///< inclination setting index
  long long roll = 0;   ///< roll position index, the same physical roll at every tilt
  Vec3<double> g_mean;  ///< mean accelerometer reading, tool frame
  std::size_t samples = 0;
  std::size_t line = 0;  ///< first line of the station in the file
};

struct TableNode {
  long long roll = 0;
  std::string station;
  double inc_deg = 0;   ///< computed inclination theta_ij, eq. (2)
  double tf_deg = 0;    ///< computed toolface phi_ij, eq. (1), [0, 360)
  double dphi_deg = 0;  ///< wrap(phi_ref_j - phi_ij), (-180, 180]
  std::size_t samples = 0;
  bool operator==(const TableNode&) const = default;
};

struct TableRow {
  long long tilt = 0;
  double inc_deg = 0;            ///< mean computed inclination of the row
  double p_max_deg = 0;          ///< max_j |dphi_ij|
  std::vector<TableNode> nodes;  ///< sorted by roll index
  bool operator==(const TableRow&) const = default;
};

/// Limits of the model's correction (plumb/core/limits.hpp, docs/model.md).
struct ModelLimits {
  /// Eq. (9) with the model's largest correction P_model(theta) = max over
  /// toolface |e_model| in place of P_max; absent when they do not cross.
  std::optional<double> inc_min_deg;
  /// Below the lowest row: where the model's uncertainty (largest over
  /// toolface) reaches sigma_phi; absent when it stays below it down to the
  /// bottom of the search.
  std::optional<double> inc_extrap_deg;
  /// Largest over the non-reference rows of max_j |r_ij| / (4 sigma_phi(theta_i)):
  /// >= 1 where the model misses an error the noise does not hide.
  double residual_ratio_max = 0;
  std::string note;  ///< the three in words
  bool operator==(const ModelLimits&) const = default;
};

/// Limits of the method (paper eq. 7-9, plumb/core/limits.hpp), stored in a table once known.
struct MethodLimits {
  double inc_accuracy_deg = 0;          ///< |dtheta_abs|, the tool's permitted inclination error (passport)
  double sigma_inc_deg = 0;             ///< sigma_theta of the noise model
  double inc_lim_deg = 0;               ///< eq. (7): dead-zone bound |dtheta_abs| + 2 sigma_theta
  std::optional<double> inc_min_deg;    ///< eq. (9): P_max = 4 sigma_phi; absent when they do not cross
  std::optional<double> inc_upper_deg;  ///< above it P_max < 4 sigma_phi again: eq. (8) fails
  std::string inc_min_note;             ///< how inc_min was found, or why it was not
  std::vector<double> sigma_xyz;        ///< the noise sigmas used (normalised units)
  std::optional<ModelLimits> model;     ///< when the table has a model
  bool operator==(const MethodLimits&) const = default;
};

/// One method's leave-out cross-validation score (plumb/core/cross_validation.hpp).
struct MethodScore {
  std::string method;                                ///< a method name, or "model_only": the model without its residual
  double roll_out_rms_deg = 0, row_out_rms_deg = 0;  ///< rms of predicted - tabulated dphi, each scheme
  double score_deg = 0;  ///< rms of (predicted - tabulated) x sin(theta) over both: what ranks the methods
  bool operator==(const MethodScore&) const = default;
};

/// The correction method `calibrate` chose for this tool by cross-validation
/// (plumb/core/cross_validation.hpp); `correct` and `evaluate` use it unless told.
struct DefaultMethod {
  std::string method;               ///< a method name (plumb/core/correction.hpp: parse_method)
  std::string reason;               ///< why, in words, with the scores that decided it
  std::vector<MethodScore> scores;  ///< every method cross-validated
  bool operator==(const DefaultMethod&) const = default;
};

/// The base calibration a table was built on (calibrate --base,
/// docs/base.md): whatever uses the table applies it to every reading first.
struct TableBase {
  std::string file;    ///< BASE.json as given to calibrate
  std::string sha256;  ///< the SHA-256 of its bytes
  std::string axes;    ///< the axis mapping it was fitted in (AxisMap::to_string)
  BaseCalibration calibration;
  bool operator==(const TableBase&) const = default;
};

/// Who calibrated what, when: the facts a calibration certificate states
/// (calibrate and report --lab ...; docs/report.md, "The certificate").
/// Every field may be empty (not given).
struct LabFacts {
  std::string laboratory, operator_name, instrument, serial, customer;
  std::string date;                     ///< the calibration's date as the lab writes it (e.g. 2026-12-25)
  std::optional<double> temperature_c;  ///< the stand's temperature, deg C
  bool empty() const { return *this == LabFacts{}; }
  bool operator==(const LabFacts&) const = default;
};

struct CalibrationTable {
  static constexpr const char* schema_name = "plumb.calibration_table";
  static constexpr int schema_version = 1;

  std::string sensor_id;      ///< identity of the tool (serial, model)
  std::string source_file;    ///< stand file name as given
  std::string source_sha256;  ///< digest of the stand file's bytes
  /// Mean |G| of the stand positions, in the stand file's unit: the |G| a
  /// log of this tool in the same unit should show (plumb/core/qc.hpp); absent
  /// in tables of older plumb.
  std::optional<double> stand_g_total;
  /// Empty, unless the table was read although its content digest did not
  /// match (TableReadOptions::accept_edited): then what was accepted, in
  /// words, naming the file; written into every output made from it (a
  /// table written again keeps it as `made.accepted_edit`).
  std::string accepted_edit;
  std::size_t average = 0;  ///< rows averaged per position (0: all rows of a station)
  long long reference_tilt = 0;
  double reference_inc_deg = 0;
  std::string created_by;      ///< "plumb VERSION"
  std::vector<TableRow> rows;  ///< ascending inclination; the last is the reference row
  std::optional<MethodLimits> limits;
  /// The physical model of the toolface error fitted to the rows
  /// (plumb/core/residual_model.hpp), once `calibrate` has fitted it.
  std::optional<ResidualModel> model;
  /// The method to correct with unless told, once `calibrate` has chosen it.
  std::optional<DefaultMethod> default_method;
  /// The base calibration the stand's readings were calibrated with, if any.
  std::optional<TableBase> base;
  /// The lab's facts given to `calibrate` (`lab` in the JSON); empty: none given.
  LabFacts lab;

  const TableRow& reference_row() const { return rows.back(); }
  bool operator==(const CalibrationTable&) const = default;
};

/// Base-calibrates the positions' mean readings in place (the stand's
/// readings are averaged first: exact for the linear model).
void apply_base(const BaseCalibration& base, std::vector<StandPosition>& positions);

struct TableOptions {
  double reference_inc_deg = paper::reference_inc_deg;  ///< the reference row is the tilt nearest to this
  std::size_t average = 0;                              ///< rows per position (0: all); a station with fewer is refused
  std::size_t min_rolls = 3;                            ///< fewest roll positions per tilt
  std::string sensor_id;
};

/// Builds the table from averaged positions. Refuses (plumb::DataError,
/// naming `file` and the line of the offending station) a set that does not
/// form the stand pattern: fewer than two tilts, no tilt near the reference,
/// a tilt above the reference, roll positions that differ between tilts,
/// duplicate positions, too few rolls or samples, a vertical reading.
/// ParameterError("reference_inc_deg") when that is not a finite number > 0.
CalibrationTable build_table(const std::vector<StandPosition>& positions, const TableOptions& options,
                             const std::string& file);

}  // namespace plumb
