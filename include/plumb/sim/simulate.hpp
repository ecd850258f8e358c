// plumb/sim/simulate.hpp - a virtual inclinometer and the procedures run with it:
// the paper's calibration stand (the table of eq. (5)), its check positions
// between the table's nodes (Figs. 6-7), a long stationary record for the
// noise of eq. (4) and a logged near-vertical run (docs/simulator.md).
//
// Truth comes from rotation matrices, independently of the angle kernel:
// the tool's body-to-earth rotation is R = Rz(azi) Ry(inc) Rz(tf + 90 deg) in
// the NED earth frame (x north, y east, z down); with it the paper's toolface
// eq. (1) of the ideal reading equals tf and the kernel's azimuth equals azi
// (the same forward model as tests/forward_model.hpp, docs/conventions.md).
// True unit readings are R^T (0, 0, 1) and R^T (cos dip, 0, sin dip); the
// sensor model (plumb/sim/sensor.hpp) turns them into raw samples.
//
// Random numbers: std::mt19937_64 (its sequence is fixed by the C++ standard)
// turned into uniforms with 53 explicit bits and into normals by the
// Box-Muller transform (Box & Muller 1958, both outputs used), not
// std::normal_distribution, whose algorithm differs between standard
// libraries. The same seed gives the same numbers wherever log, sqrt, sin and
// cos round the same way (glibc on x86_64 and aarch64 does). Independent
// streams for the sensor's noise and for the stand's setting errors are
// seeded with SplitMix64 (Steele, Lea, Flood 2014) of (seed, stream).
//
// The generators are pure: they return rows, the command line writes them. A
// plan they cannot run is a ParameterError naming the plan's field
// (e.g. "n_rolls") and the quantity (plumb/core/error.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <plumb/core/angles.hpp>
#include <plumb/core/calibration_table.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/sim/sensor.hpp>

namespace plumb {

/// A true orientation of the tool, degrees. inc in [0, 180], tf and azi any
/// (taken modulo 360).
struct Orientation {
  double inc_deg = 0.0;
  double tf_deg = 0.0;
  double azi_deg = 0.0;
};

/// The site's gravity and field as unit vectors in tool axes, for orientation
/// `o` (rotation matrices, see the file comment). dip_deg positive down.
struct UnitReadings {
  Vec3<double> g;  ///< R^T (0, 0, 1)
  Vec3<double> b;  ///< R^T (cos dip, 0, sin dip)
};
UnitReadings true_unit_readings(const Orientation& o, double dip_deg);

/// One raw sample: accelerometer in m/s^2, magnetometer in nT, tool axes.
struct RawSample {
  Vec3<double> g;
  Vec3<double> b;
};

/// SplitMix64 finalizer of `seed` mixed with a stream number.
std::uint64_t seed_stream(std::uint64_t seed, std::uint64_t stream);

/// Reproducible standard normal numbers: mt19937_64 + Box-Muller.
class NormalSource {
 public:
  explicit NormalSource(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  /// Standard normal N(0, 1).
  double normal();

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// A virtual inclinometer sampling every model.sample_period_s. Its clock
/// starts at 0 and counts whole microseconds, so sample times print exactly.
class VirtualSensor {
 public:
  /// Throws ParameterError "sample_period_s" for a sample period below 1
  /// microsecond.
  VirtualSensor(const SensorModel& model, std::uint64_t seed);

  /// One raw sample at the true orientation `o`, taken at time_s(); the
  /// clock then advances one sample period. Draws, in this order, the
  /// accelerometer's Gauss-Markov innovations (x, y, z) and white noise, then
  /// the magnetometer's.
  RawSample sample(const Orientation& o);
  /// The reading with every systematic error and no noise: the mean of
  /// sample(o) over the noise.
  RawSample expected(const Orientation& o) const;
  /// Time passes without sampling (moving the stand); the Gauss-Markov state
  /// evolves exactly over the gap. `seconds` >= 0, rounded to microseconds.
  void wait(double seconds);

  /// Time of the next sample, s.
  double time_s() const { return static_cast<double>(now_us_) / 1e6; }
  /// Time of the next sample, whole microseconds.
  std::int64_t time_us() const { return now_us_; }
  std::int64_t sample_period_us() const { return period_us_; }
  const SensorModel& model() const { return model_; }

 private:
  void advance_gm(double dt_s);
  SensorModel model_;
  NormalSource rng_;
  std::int64_t period_us_;
  std::int64_t now_us_ = 0;
  std::array<double, 3> gm_a_{}, gm_b_{};  ///< Gauss-Markov states, normalized
};

/// One row of a stand or check file (docs/simulator.md, "Commands and files").
struct StandRow {
  std::string station;  ///< unique per position
  int tilt = 0;         ///< index of the inclination setting
  int roll = 0;         ///< index of the roll (toolface) setting
  double t_s = 0.0;     ///< sample time
  RawSample reading;
  Orientation set;  ///< true orientation of the position (what the stand really set)
  /// The noise-free reading at `set` (VirtualSensor::expected: every
  /// systematic error, no noise); check rows only.
  std::optional<RawSample> clean;
};

/// The most rows one plan may write (stand, check, stationary, survey) and the
/// most raw samples it may draw: a plan beyond either is a ParameterError
/// naming the count (e.g. md_step_m for a survey), checked before anything is
/// allocated. 10^7 rows are ~1 GB of output text; 10^9 samples ~2 min here.
inline constexpr double max_simulated_rows = 1e7;
inline constexpr double max_simulated_samples = 1e9;

/// The paper's stand procedure (sec. "Results", the table of eq. (5)). Tilt i is set to
/// incs_deg[i] + e_i, e_i ~ N(0, inc_setting_error_deg^2), once per tilt; at
/// each tilt the stand visits the same physical roll positions
/// roll_offset_deg + j roll_step_deg (j < n_rolls), each with a jitter
/// N(0, roll_jitter_deg^2); toolface equals that roll (forward model).
/// samples_per_position rows per position, each the mean of frame_samples
/// raw samples: by default 100 frames of 100 samples (the paper: "averaging
/// in one position over 100 frames of data"; a stand file may hold frames or
/// raw samples); frame_samples = 1 writes raw samples. settle_s pass between
/// positions and tilt_change_s between tilts.
struct StandPlan {
  std::vector<double> incs_deg = std::vector<double>(paper::stand_incs_deg.begin(), paper::stand_incs_deg.end());
  double roll_step_deg = paper::roll_step_deg;  ///< in [-360, 360]
  int n_rolls = paper::stand_rolls;
  double roll_offset_deg = 0.0;
  double azimuth_deg = 0.0;
  double inc_setting_error_deg = 0.01;  ///< sd, deg, in [0, 10] (as every setting sd)
  double roll_jitter_deg = 0.02;
  std::size_t samples_per_position = paper::frames_per_stand_position;  ///< rows per position
  std::size_t frame_samples = paper::samples_per_frame;                 ///< raw samples averaged into each row
  double settle_s = 20.0;
  double tilt_change_s = 120.0;
};

/// Rows tilt by tilt (in the order of incs_deg), roll by roll; station
/// labels "T<tilt>R<roll>" (e.g. "T0R07"). Throws ParameterError on a plan
/// it cannot run (no inclination, an inclination outside (0, 180),
/// n_rolls < 1, no samples, a negative sd or time).
std::vector<StandRow> simulate_stand(const SensorModel& model, const StandPlan& plan, std::uint64_t seed);

/// Check positions between the table's nodes (the paper's Figs. 6-7: mean
/// inclinations paper::check_incs_deg, toolface between the 30-deg rolls,
/// azimuths paper::check_azimuths_deg). Visited azimuth by azimuth, then
/// inclination (set with a setting error), then toolface (with jitter).
struct CheckPlan {
  std::vector<double> incs_deg = std::vector<double>(paper::check_incs_deg.begin(), paper::check_incs_deg.end());
  std::vector<double> tfs_deg{15, 45, 75, 105, 135, 165, 195, 225, 255, 285, 315, 345};
  std::vector<double> azimuths_deg =
      std::vector<double>(paper::check_azimuths_deg.begin(), paper::check_azimuths_deg.end());
  double inc_setting_error_deg = 0.01;
  double tf_jitter_deg = 0.2;
  std::size_t samples_per_position =
      paper::samples_per_frame;   ///< rows per position (default: one frame of raw samples)
  std::size_t frame_samples = 1;  ///< raw samples averaged into each row
  double settle_s = 20.0;
  double tilt_change_s = 120.0;
};

/// Rows with tilt = inclination index, roll = toolface index; station labels
/// "A<azimuth>T<tilt>R<roll>" (e.g. "A2T5R11"); every row carries the
/// position's clean reading (the same random draws as without it, so the
/// noisy readings do not depend on it). Throws ParameterError on a
/// plan it cannot run.
std::vector<StandRow> simulate_check(const SensorModel& model, const CheckPlan& plan, std::uint64_t seed);

/// A base-calibration tumble (docs/base.md): the tool pointed in
/// `directions` directions over the sphere, each held at `rolls` rolls about
/// its axis (one group per direction), and `free_shots` shots in random
/// directions at random rolls (no group). Each shot is one frame, the mean of
/// frame_samples raw samples. A direction is set with an error of sd
/// direction_error_deg (the shots of a group share it: one direction), each
/// roll with sd roll_jitter_deg about its even spacing. bad_shots shots (the
/// last roll of the first groups) are taken bad_shot_deg off their group's
/// direction, as a slipped hand would.
struct TumblePlan {
  int directions = 14;  ///< 14: the six axis directions and the eight cube diagonals; else a Fibonacci spiral
  int rolls = 4;        ///< per direction, >= 2
  int free_shots = 0;
  int bad_shots = 0;  ///< at most one per group
  double bad_shot_deg = 3.0;
  double direction_error_deg = 1.0;
  double roll_jitter_deg = 5.0;
  std::size_t frame_samples = paper::samples_per_frame;
  double settle_s = 5.0;  ///< between shots
};
struct TumbleShot {
  std::string shot;   ///< "1", "2", ...
  std::string group;  ///< "D<direction>", empty for a free shot
  bool bad = false;   ///< one of the plan's bad shots
  double t_s = 0.0;
  RawSample reading;
  Orientation set;  ///< the true orientation
};
/// Throws ParameterError on a plan it cannot run (fewer than 2 rolls, no
/// direction, more bad shots than groups, a negative sd).
std::vector<TumbleShot> simulate_tumble(const SensorModel& model, const TumblePlan& plan, std::uint64_t seed);

/// A long record at one orientation (the paper, sec. "Results": no less than
/// two hours per point).
struct StationaryPlan {
  Orientation orientation{1.0, 0.0, 0.0};
  double duration_s = paper::stationary_record_s;  ///< number of samples = duration / sample period (rounded down)
};

struct TimedSample {
  double t_s = 0.0;
  RawSample reading;
};

/// Throws ParameterError on an orientation outside (0, 180) deg of
/// inclination, a duration that is not > 0, makes more rows than
/// max_simulated_rows or is shorter than one sample (what
/// simulate_stationary checks first, for a caller that checks before it runs).
void validate(const SensorModel& model, const StationaryPlan& plan);
/// The record; validate(model, plan) first.
std::vector<TimedSample> simulate_stationary(const SensorModel& model, const StationaryPlan& plan, std::uint64_t seed);

/// A logged near-vertical run: the tool moves down at md_step_m per frame,
/// each frame the mean of samples_per_frame raw samples taken at the
/// frame's orientation (which changes by < 0.01 deg within one frame at the
/// defaults, so it is held constant inside a frame). Along s = (md -
/// md_start) / length in [0, 1]:
///   inc = inc_start + (inc_end - inc_start) (1 - cos(pi s)) / 2
///         + inc_wobble sin(2 pi (md - md_start) / wobble_period) sin(pi s)
///   azi = azi_start + (azi_end - azi_start) s
///   tf  = tf_start + 360 tf_turns_per_100m (md - md_start) / 100
/// Ranges of a plan's pauses and of a survey (simulate_survey refuses others
/// with a ParameterError naming the field): settle_s, tilt_change_s and
/// VirtualSensor::wait in [0, max_pause_s]; length_m in [0,
/// max_survey_length_m], md_step_m in (0, max_survey_length_m] and at least
/// 4 units in the last place of |md_start_m| + length_m + md_step_m (so that
/// every frame's md differs); |tf_turns_per_100m| <= max_tf_turns_per_100m;
/// wobble_period_m 0 (no wobble) or >= min_wobble_period_m.
inline constexpr double max_pause_s = 1e5;
inline constexpr double max_survey_length_m = 1e6;
inline constexpr double max_tf_turns_per_100m = 1000.0;
inline constexpr double min_wobble_period_m = 1e-3;

struct SurveyPlan {
  double md_start_m = 0.0;
  double length_m = 600.0;
  double md_step_m = 0.2;
  std::size_t samples_per_frame = paper::samples_per_frame;
  double inc_start_deg = 0.1;
  double inc_end_deg = 8.0;
  double inc_wobble_deg = 0.05;
  double wobble_period_m = 37.0;
  double azi_start_deg = 60.0;
  double azi_end_deg = 120.0;
  double tf_start_deg = 0.0;
  double tf_turns_per_100m = 1.0;
};

struct SurveyFrame {
  double md_m = 0.0;
  double t_s = 0.0;   ///< mean time of the frame's samples
  RawSample reading;  ///< mean of the frame's raw samples
  Orientation set;    ///< true orientation (tf, azi in [0, 360))
  std::size_t samples = 0;
};

/// The orientation of the survey plan at measured depth md_m.
Orientation survey_orientation(const SurveyPlan& plan, double md_m);

/// Frames at md_start, md_start + step, ... up to md_start + length. Throws
/// ParameterError on a profile it cannot run.
std::vector<SurveyFrame> simulate_survey(const SensorModel& model, const SurveyPlan& plan, std::uint64_t seed);

/// The positions of stand rows made in memory (simulate_stand): each
/// station's rows averaged, in order of first appearance, as
/// read_stand_positions reads the file they would be written to (less that
/// file's rounding to text). `line` is the 1-based index in `rows` of the
/// station's first row. Rows of one station that disagree on tilt or roll
/// are a DataError naming `source` and the row.
std::vector<StandPosition> stand_positions(const std::vector<StandRow>& rows, const std::string& source);

}  // namespace plumb
