#include "parameter_flags.hpp"

#include <utility>

namespace plumb::cli {

namespace {
// One row per library parameter that a flag sets: {parameter, flag}. A
// parameter keeps one flag name in every command that offers it. The
// parameter is the field's name in the library's options struct.
constexpr std::pair<std::string_view, std::string_view> kParameterFlags[] = {
    {"average", "--average"},  // plumb::FrameReader
    {"smooth", "--smooth"},    // plumb::MovingCircularMean (correct)
    // plumb::AxisMap::parse
    {"axes", "--axes"},
    // plumb::CorrectorOptions, parse_method, parse_extrapolation (correct, evaluate, calibrate, report)
    {"method", "--method"},
    {"spec", "--spec"},  // plumb::parse_spec (report)
    {"below", "--extrapolate"},
    {"max_inc_deg", "--max-inc"},
    {"g_total", "--g-total"},  // plumb::FrameQc (angles, correct)
    {"b_total", "--b-total"},
    {"g_tol", "--g-tol"},
    {"b_tol", "--b-tol"},
    {"dip_tol_deg", "--dip-tol"},
    // plumb::ModelOptions (plumb model; --sigma also in limits)
    {"sigma", "--sigma"},
    {"mag_sigma", "--mag-sigma"},
    {"mu", "--mu"},
    {"samples", "--samples"},
    {"threads", "--threads"},
    {"tf_step_deg", "--tf-step"},
    {"azi_deg", "--azi"},
    {"dip_deg", "--dip"},
    // plumb::ModelMethod (plumb model --method) shares "method" above.
    // plumb::NoiseOptions (plumb noise; "average" above)
    {"period_s", "--period"},
    // plumb::CheckNoiseModel (plumb evaluate --noise)
    {"row_samples", "--row-samples"},
    {"tf_switch", "--tf-switch"},
    // plumb::method_limits (plumb limits, calibrate)
    {"inc_accuracy_deg", "--inc-accuracy"},
    // plumb::TableOptions (plumb calibrate)
    {"reference_inc_deg", "--reference-inc"},
    // plumb::StandPlan and plumb::CheckPlan (plumb simulate stand, check)
    {"incs_deg", "--incs"},
    {"n_rolls", "--rolls"},
    {"roll_step_deg", "--roll-step"},
    {"roll_offset_deg", "--roll-offset"},
    {"azimuth_deg", "--azimuth"},
    {"tfs_deg", "--tfs"},
    {"azimuths_deg", "--azimuths"},
    {"samples_per_position", "--samples"},
    {"frame_samples", "--frame-samples"},
    {"inc_setting_error_deg", "--inc-error"},
    {"roll_jitter_deg", "--roll-jitter"},
    {"bad_shot_deg", "--bad-shot-error"},
    {"direction_error_deg", "--direction-error"},
    {"bad_shots", "--bad-shots"},
    {"free_shots", "--free"},
    {"directions", "--directions"},
    {"rolls", "--rolls"},
    {"tf_jitter_deg", "--tf-jitter"},
    {"settle_s", "--settle"},
    {"tilt_change_s", "--tilt-change"},
    // plumb::StationaryPlan (plumb simulate stationary)
    {"orientation.inc_deg", "--inc"},
    {"orientation.tf_deg", "--tf"},
    {"orientation.azi_deg", "--azi"},
    {"duration_s", "--duration"},
    // plumb::SurveyPlan (plumb simulate survey)
    {"md_start_m", "--md-start"},
    {"length_m", "--length"},
    {"md_step_m", "--md-step"},
    {"samples_per_frame", "--samples"},
    {"inc_start_deg", "--inc-from"},
    {"inc_end_deg", "--inc-to"},
    {"inc_wobble_deg", "--inc-wobble"},
    {"wobble_period_m", "--wobble-period"},
    {"azi_start_deg", "--azi-from"},
    {"azi_end_deg", "--azi-to"},
    {"tf_start_deg", "--tf-from"},
    {"tf_turns_per_100m", "--tf-turns"},
    // plumb::magnetic_field, parse_calendar_date (field, angles, correct)
    {"lat_deg", "--lat"},
    {"lon_deg", "--lon"},
    {"height_m", "--height"},
    {"date", "--date"},
    // plumb::SurveyOptions (plumb survey)
    {"start", "--start"},
    {"vs_azimuth_deg", "--vs-azimuth"},
    {"md_unit_m", "--md-unit"},
    // plumb::VirtualSensor (plumb simulate): the sensor model itself
    {"sensor", "--sensor"},
};
}  // namespace

std::string_view flag_of(std::string_view parameter) {
  for (const auto& [name, flag] : kParameterFlags)
    if (name == parameter) return flag;
  return {};
}

std::string usage_message(const ParameterError& e) {
  const std::string_view flag = flag_of(e.parameter());
  if (flag.empty()) return e.what();
  return std::string(flag) + ": " + e.what();
}

}  // namespace plumb::cli
