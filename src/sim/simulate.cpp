// The virtual inclinometer and its procedures (include/plumb/sim/simulate.hpp,
// docs/simulator.md).
#include "plumb/sim/simulate.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include <plumb/core/error.hpp>

namespace plumb {

namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

double rad(double deg) { return deg * (std::numbers::pi / 180.0); }

// Streams of seed_stream(): one per use, so that e.g. the number of samples
// per position does not change the stand's setting errors.
constexpr std::uint64_t sensor_stream = 1;
constexpr std::uint64_t plan_stream = 2;

Eigen::Matrix3d body_to_earth(const Orientation& o) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return (AngleAxisd(rad(o.azi_deg), Vector3d::UnitZ()) * AngleAxisd(rad(o.inc_deg), Vector3d::UnitY()) *
          AngleAxisd(rad(o.tf_deg + 90.0), Vector3d::UnitZ()))
      .toRotationMatrix();
}

Vec3<double> to_vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The systematic part of one triad: (I + diag s)(I + M) u, quadratic term, bias.
std::array<double, 3> systematic(const TriadModel& t, const Vec3<double>& u) {
  const double uu[3] = {u.x, u.y, u.z};
  std::array<double, 3> a{};
  for (int i = 0; i < 3; ++i) {
    double v = uu[i];
    for (int j = 0; j < 3; ++j)
      if (j != i) v += t.misalignment[i][j] * uu[j];
    v *= 1.0 + t.scale[i];
    a[i] = v + t.nonlinearity[i] * v * v + t.bias[i];
  }
  return a;
}

Vec3<double> scaled(const std::array<double, 3>& a, double magnitude) {
  return {magnitude * a[0], magnitude * a[1], magnitude * a[2]};
}

// A plan's parameter out of range: ParameterError naming the plan's field
// (plumb/core/error.hpp), the message in quantities.
void require(bool ok, const char* parameter, const std::string& message) {
  if (!ok) throw ParameterError(parameter, message);
}

void check_inc(double inc_deg, const char* parameter, const char* what) {
  require(std::isfinite(inc_deg) && inc_deg > 0.0 && inc_deg < 180.0, parameter,
          fmt::format("{} {} deg is outside (0, 180)", what, inc_deg));
}

void check_finite(double v, const char* parameter, const char* what) {
  require(std::isfinite(v), parameter, fmt::format("{} must be finite, got {}", what, v));
}

// An angle set in degrees: one turn either way. Beyond it a value is a slip
// (1e308 taken mod 360 keeps no digit of what was meant).
void check_angle(double v, const char* parameter, const char* what) {
  require(v >= -360 && v <= 360, parameter, fmt::format("{} must be in [-360, 360] deg, got {}", what, v));
}

// A setting error or jitter sd of a stand, deg: at most 10 deg (an indexed
// stand repeats to hundredths of a degree; beyond 10 deg the settings of
// neighbouring positions overlap and, near 0 deg, half of them would fall
// outside (0, 180) and be set to the nominal value instead).
constexpr double max_setting_sd_deg = 10.0;
void check_sd(double sd, const char* parameter, const char* what) {
  require(sd >= 0.0 && sd <= max_setting_sd_deg, parameter,
          fmt::format("{} must be in [0, {:g}] deg, got {}", what, max_setting_sd_deg, sd));
}

// A plan's size, counted in doubles before anything is allocated (a product
// of counts cannot wrap): at most max_simulated_rows rows of at most
// max_simulated_samples raw samples in all. `rows_parameter` and
// `samples_parameter` name what to change.
// A count beyond the range of doubles (1e6 m / 1e-320 m) is "over 1e308", never "inf".
std::string count_text(double n) { return std::isfinite(n) ? fmt::format("{:.4g}", n) : std::string("over 1e308"); }

void check_size(double rows, double samples_per_row, const char* rows_parameter, const char* samples_parameter) {
  require(rows <= max_simulated_rows, rows_parameter,
          fmt::format("the plan makes {} rows, more than the limit of {:.0e}", count_text(rows), max_simulated_rows));
  require(rows * samples_per_row <= max_simulated_samples, samples_parameter,
          fmt::format("the plan draws {} raw samples, more than the limit of {:.0e}",
                      count_text(rows * samples_per_row), max_simulated_samples));
}

// A reading the sensor model made that is not finite (a site's gravity of
// 1e308 m/s^2 times the scale error, or the sum of a frame's samples).
RawSample finite_reading(const RawSample& r) {
  const bool ok = std::isfinite(r.g.x) && std::isfinite(r.g.y) && std::isfinite(r.g.z) && std::isfinite(r.b.x) &&
                  std::isfinite(r.b.y) && std::isfinite(r.b.z);
  require(ok, "sensor",
          fmt::format("the sensor model's reading ({}, {}, {}; {}, {}, {}) is not finite: its site's gravity or field "
                      "or its error terms are out of range",
                      r.g.x, r.g.y, r.g.z, r.b.x, r.b.y, r.b.z));
  return r;
}

// A pause of the plan (settle, tilt change, VirtualSensor::wait): in
// [0, max_pause_s]. A real stand settles in seconds to minutes and a thermal
// soak lasts a night; beyond 1e5 s (27.8 h) the value is a slip. The cap also
// keeps the clock (whole microseconds in 64 bits, 9.2e12 s) from wrapping:
// a plan has at most max_simulated_rows = 1e7 positions, so its pauses sum
// to at most 1e12 s, and 1e308 s never reaches llround or exp(-dt/tau).
void check_time(double seconds, const char* parameter, const char* what) {
  require(seconds >= 0.0 && seconds <= max_pause_s, parameter,
          fmt::format("{} must be in [0, {:g}] s, got {} s", what, max_pause_s, seconds));
}

}  // namespace

UnitReadings true_unit_readings(const Orientation& o, double dip_deg) {
  const Eigen::Matrix3d rt = body_to_earth(o).transpose();
  const double dip = rad(dip_deg);
  return {to_vec3(rt * Eigen::Vector3d(0.0, 0.0, 1.0)),
          to_vec3(rt * Eigen::Vector3d(std::cos(dip), 0.0, std::sin(dip)))};
}

std::uint64_t seed_stream(std::uint64_t seed, std::uint64_t stream) {
  // SplitMix64 (Steele, Lea, Flood 2014): one step from state seed + stream * golden gamma.
  std::uint64_t z = seed + (stream + 1) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double NormalSource::uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

double NormalSource::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Box-Muller: u1 in (0, 1] keeps the logarithm finite.
  const double u1 = static_cast<double>((engine_() >> 11) + 1) * 0x1.0p-53;
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(two_pi * u2);
  has_spare_ = true;
  return r * std::cos(two_pi * u2);
}

VirtualSensor::VirtualSensor(const SensorModel& model, std::uint64_t seed)
    : model_(model), rng_(seed_stream(seed, sensor_stream)) {
  const std::string problem = sample_period_problem(model.sample_period_s);
  require(problem.empty(), "sample_period_s", "the raw sample period " + problem);
  period_us_ = std::llround(model.sample_period_s * 1e6);
  // Start the Gauss-Markov processes in their stationary distribution.
  for (int i = 0; i < 3; ++i) gm_a_[i] = model_.accelerometer.gm_sigma[i] * rng_.normal();
  for (int i = 0; i < 3; ++i) gm_b_[i] = model_.magnetometer.gm_sigma[i] * rng_.normal();
}

void VirtualSensor::advance_gm(double dt_s) {
  // Exact discretization of dm = -m/tau dt + sqrt(2/tau) sigma dW over dt:
  // m' = rho m + sigma sqrt(1 - rho^2) n, rho = exp(-dt/tau).
  auto step = [&](const TriadModel& t, std::array<double, 3>& m) {
    const double rho = gm_rho(t.gm_tau_s, dt_s);
    const double k = std::sqrt(1.0 - rho * rho);
    for (int i = 0; i < 3; ++i) m[i] = rho * m[i] + t.gm_sigma[i] * k * rng_.normal();
  };
  step(model_.accelerometer, gm_a_);
  step(model_.magnetometer, gm_b_);
}

RawSample VirtualSensor::expected(const Orientation& o) const {
  const UnitReadings u = true_unit_readings(o, model_.site.dip_deg);
  return finite_reading({scaled(systematic(model_.accelerometer, u.g), model_.site.gravity_mps2),
                         scaled(systematic(model_.magnetometer, u.b), model_.site.field_nT)});
}

RawSample VirtualSensor::sample(const Orientation& o) {
  const UnitReadings u = true_unit_readings(o, model_.site.dip_deg);
  auto noisy = [&](const TriadModel& t, const Vec3<double>& unit, std::array<double, 3>& gm, double magnitude) {
    const double rho = gm_rho(t.gm_tau_s, model_.sample_period_s);
    const double k = std::sqrt(1.0 - rho * rho);
    std::array<double, 3> a = systematic(t, unit);
    for (int i = 0; i < 3; ++i) a[i] += gm[i];
    for (int i = 0; i < 3; ++i) gm[i] = rho * gm[i] + t.gm_sigma[i] * k * rng_.normal();
    for (int i = 0; i < 3; ++i) a[i] += t.white_sigma[i] * rng_.normal();
    return scaled(a, magnitude);
  };
  RawSample s;
  s.g = noisy(model_.accelerometer, u.g, gm_a_, model_.site.gravity_mps2);
  s.b = noisy(model_.magnetometer, u.b, gm_b_, model_.site.field_nT);
  now_us_ += period_us_;
  return finite_reading(s);
}

void VirtualSensor::wait(double seconds) {
  check_time(seconds, "seconds", "a pause between samples");
  const std::int64_t us = std::llround(seconds * 1e6);
  if (us == 0) return;
  advance_gm(static_cast<double>(us) / 1e6);
  now_us_ += us;
}

namespace {

// The fields StandPlan and CheckPlan share; `jitter` names the plan's
// toolface jitter field and `jitter_what` says what it is.
void check_common(std::size_t samples, std::size_t frame_samples, double settle_s, double tilt_change_s, double inc_sd,
                  double jitter_sd, const char* jitter, const char* jitter_what) {
  require(samples >= 1, "samples_per_position", "the number of rows per position must be at least 1, got 0");
  require(frame_samples >= 1, "frame_samples",
          "the number of raw samples averaged into a row must be at least 1, got 0");
  check_time(settle_s, "settle_s", "the settle time between positions");
  check_time(tilt_change_s, "tilt_change_s", "the time between inclination settings");
  check_sd(inc_sd, "inc_setting_error_deg", "the sd of the inclination setting error");
  check_sd(jitter_sd, jitter, jitter_what);
}

// A setting near `nominal_deg` with a normal error of sd `sd_deg`, kept
// inside (0, 180) (a setting error never turns the stand over).
double set_inclination(double nominal_deg, double sd_deg, NormalSource& rng) {
  const double e = sd_deg * rng.normal();
  const double v = nominal_deg + e;
  return (v > 0.0 && v < 180.0) ? v : nominal_deg;
}

// `rows_per_position` rows, each the mean of `frame_samples` consecutive raw
// samples (1: raw samples; 100: the paper's frames of 1.6 s); t_s is the time
// of a row's first sample.
// `with_clean`: every row also holds the noise-free reading at `o`.
void record_position(VirtualSensor& sensor, const Orientation& o, std::string station, int tilt, int roll,
                     std::size_t rows_per_position, std::size_t frame_samples, std::vector<StandRow>& rows,
                     bool with_clean = false) {
  const std::optional<RawSample> clean = with_clean ? std::optional<RawSample>(sensor.expected(o)) : std::nullopt;
  for (std::size_t k = 0; k < rows_per_position; ++k) {
    StandRow r;
    r.station = station;
    r.tilt = tilt;
    r.roll = roll;
    r.t_s = sensor.time_s();
    if (frame_samples == 1) {
      r.reading = sensor.sample(o);
    } else {
      RawSample sum{};
      for (std::size_t m = 0; m < frame_samples; ++m) {
        const RawSample x = sensor.sample(o);
        sum.g = {sum.g.x + x.g.x, sum.g.y + x.g.y, sum.g.z + x.g.z};
        sum.b = {sum.b.x + x.b.x, sum.b.y + x.b.y, sum.b.z + x.b.z};
      }
      const double n = static_cast<double>(frame_samples);
      r.reading.g = {sum.g.x / n, sum.g.y / n, sum.g.z / n};
      r.reading.b = {sum.b.x / n, sum.b.y / n, sum.b.z / n};
      finite_reading(r.reading);
    }
    r.set = o;
    r.clean = clean;
    rows.push_back(std::move(r));
  }
}

}  // namespace

std::vector<StandRow> simulate_stand(const SensorModel& model, const StandPlan& plan, std::uint64_t seed) {
  require(!plan.incs_deg.empty(), "incs_deg", "the stand needs at least one inclination setting");
  for (double inc : plan.incs_deg) check_inc(inc, "incs_deg", "the stand's inclination setting");
  require(plan.n_rolls >= 1, "n_rolls",
          fmt::format("the stand needs at least 1 roll position per inclination, got {}", plan.n_rolls));
  check_angle(plan.roll_step_deg, "roll_step_deg", "the roll step");
  check_angle(plan.roll_offset_deg, "roll_offset_deg", "the toolface of roll position 0");
  check_angle(plan.azimuth_deg, "azimuth_deg", "the azimuth of the stand's tilt plane");
  check_common(plan.samples_per_position, plan.frame_samples, plan.settle_s, plan.tilt_change_s,
               plan.inc_setting_error_deg, plan.roll_jitter_deg, "roll_jitter_deg", "the sd of the roll jitter");
  check_size(static_cast<double>(plan.incs_deg.size()) * plan.n_rolls * static_cast<double>(plan.samples_per_position),
             static_cast<double>(plan.frame_samples), "samples_per_position", "frame_samples");

  VirtualSensor sensor(model, seed);
  NormalSource setting(seed_stream(seed, plan_stream));
  std::vector<StandRow> rows;
  rows.reserve(plan.incs_deg.size() * static_cast<std::size_t>(plan.n_rolls) * plan.samples_per_position);
  for (std::size_t i = 0; i < plan.incs_deg.size(); ++i) {
    if (i > 0) sensor.wait(plan.tilt_change_s);
    const double inc = set_inclination(plan.incs_deg[i], plan.inc_setting_error_deg, setting);
    for (int j = 0; j < plan.n_rolls; ++j) {
      if (j > 0) sensor.wait(plan.settle_s);
      const double roll = plan.roll_offset_deg + j * plan.roll_step_deg + plan.roll_jitter_deg * setting.normal();
      const Orientation o{inc, wrap_360(roll), wrap_360(plan.azimuth_deg)};
      record_position(sensor, o, fmt::format("T{}R{:02}", i, j), static_cast<int>(i), j, plan.samples_per_position,
                      plan.frame_samples, rows);
    }
  }
  return rows;
}

std::vector<StandRow> simulate_check(const SensorModel& model, const CheckPlan& plan, std::uint64_t seed) {
  require(!plan.incs_deg.empty(), "incs_deg", "the check needs at least one inclination");
  require(!plan.tfs_deg.empty(), "tfs_deg", "the check needs at least one toolface");
  require(!plan.azimuths_deg.empty(), "azimuths_deg", "the check needs at least one azimuth");
  for (double inc : plan.incs_deg) check_inc(inc, "incs_deg", "the check's inclination");
  for (double v : plan.tfs_deg) check_angle(v, "tfs_deg", "a check toolface");
  for (double v : plan.azimuths_deg) check_angle(v, "azimuths_deg", "a check azimuth");
  check_common(plan.samples_per_position, plan.frame_samples, plan.settle_s, plan.tilt_change_s,
               plan.inc_setting_error_deg, plan.tf_jitter_deg, "tf_jitter_deg", "the sd of the toolface jitter");
  check_size(static_cast<double>(plan.azimuths_deg.size()) * static_cast<double>(plan.incs_deg.size()) *
                 static_cast<double>(plan.tfs_deg.size()) * static_cast<double>(plan.samples_per_position),
             static_cast<double>(plan.frame_samples), "samples_per_position", "frame_samples");

  VirtualSensor sensor(model, seed);
  NormalSource setting(seed_stream(seed, plan_stream));
  std::vector<StandRow> rows;
  rows.reserve(plan.azimuths_deg.size() * plan.incs_deg.size() * plan.tfs_deg.size() * plan.samples_per_position);
  bool first = true;
  for (std::size_t a = 0; a < plan.azimuths_deg.size(); ++a) {
    for (std::size_t i = 0; i < plan.incs_deg.size(); ++i) {
      if (!first) sensor.wait(plan.tilt_change_s);
      first = false;
      const double inc = set_inclination(plan.incs_deg[i], plan.inc_setting_error_deg, setting);
      for (std::size_t j = 0; j < plan.tfs_deg.size(); ++j) {
        if (j > 0) sensor.wait(plan.settle_s);
        const double tf = plan.tfs_deg[j] + plan.tf_jitter_deg * setting.normal();
        const Orientation o{inc, wrap_360(tf), wrap_360(plan.azimuths_deg[a])};
        record_position(sensor, o, fmt::format("A{}T{}R{:02}", a, i, j), static_cast<int>(i), static_cast<int>(j),
                        plan.samples_per_position, plan.frame_samples, rows, true);
      }
    }
  }
  return rows;
}

std::vector<TumbleShot> simulate_tumble(const SensorModel& model, const TumblePlan& plan, std::uint64_t seed) {
  require(plan.directions >= 1, "directions", "the tumble needs at least one direction");
  require(plan.rolls >= 2, "rolls", fmt::format("a group needs at least 2 rolls, got {}", plan.rolls));
  require(plan.free_shots >= 0, "free_shots", "the number of free shots cannot be negative");
  require(plan.bad_shots >= 0 && plan.bad_shots <= plan.directions, "bad_shots",
          fmt::format("at most one bad shot per group ({} groups), got {}", plan.directions, plan.bad_shots));
  for (const auto& [v, name] :
       {std::pair{plan.bad_shot_deg, "bad_shot_deg"}, std::pair{plan.direction_error_deg, "direction_error_deg"},
        std::pair{plan.roll_jitter_deg, "roll_jitter_deg"}})
    require(std::isfinite(v) && v >= 0.0 && v <= 90.0, name, fmt::format("must be in [0, 90] deg, got {}", v));
  check_common(1, plan.frame_samples, plan.settle_s, 0.0, 0.0, 0.0, "roll_jitter_deg", "the roll jitter");
  check_size(static_cast<double>(plan.directions) * plan.rolls + plan.free_shots,
             static_cast<double>(plan.frame_samples), "directions", "frame_samples");
  // The directions (inclination, azimuth), deg.
  std::vector<std::pair<double, double>> dirs;
  if (plan.directions == 14) {
    dirs = {{0, 0}, {180, 0}, {90, 0}, {90, 90}, {90, 180}, {90, 270}};
    const double diag = std::acos(1.0 / std::sqrt(3.0)) * 180.0 / std::numbers::pi;
    for (int k = 0; k < 4; ++k) {
      dirs.push_back({diag, 45.0 + 90.0 * k});
      dirs.push_back({180.0 - diag, 45.0 + 90.0 * k});
    }
  } else {
    const double golden = 180.0 * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < plan.directions; ++k)
      dirs.push_back({std::acos(1.0 - 2.0 * (k + 0.5) / plan.directions) * 180.0 / std::numbers::pi,
                      std::fmod(golden * k, 360.0)});
  }
  VirtualSensor sensor(model, seed);
  NormalSource setting(seed_stream(seed, plan_stream));
  std::vector<TumbleShot> shots;
  auto take = [&](const Orientation& o, std::string group, bool bad) {
    if (!shots.empty()) sensor.wait(plan.settle_s);
    std::vector<StandRow> rows;
    record_position(sensor, o, "", 0, 0, 1, plan.frame_samples, rows);
    TumbleShot t;
    t.shot = std::to_string(shots.size() + 1);
    t.group = std::move(group);
    t.bad = bad;
    t.t_s = rows.front().t_s;
    t.reading = rows.front().reading;
    t.set = o;
    shots.push_back(std::move(t));
  };
  // A direction set with an error: the tool axis turned by an angle of sd
  // direction_error_deg per component.
  auto set_direction = [&](double inc, double azi) {
    double i = inc + plan.direction_error_deg * setting.normal();
    double a = azi + plan.direction_error_deg * setting.normal();
    if (i < 0) {
      i = -i;
      a += 180.0;
    }
    if (i > 180) {
      i = 360.0 - i;
      a += 180.0;
    }
    return std::pair{i, wrap_360(a)};
  };
  for (std::size_t d = 0; d < dirs.size(); ++d) {
    const auto [inc, azi] = set_direction(dirs[d].first, dirs[d].second);
    const double start = 360.0 * setting.uniform();
    for (int r = 0; r < plan.rolls; ++r) {
      const double tf = wrap_360(start + 360.0 * r / plan.rolls + plan.roll_jitter_deg * setting.normal());
      const bool bad = static_cast<int>(d) < plan.bad_shots && r == plan.rolls - 1;
      Orientation o{inc, tf, azi};
      if (bad) o.inc_deg = inc <= 90.0 ? inc + plan.bad_shot_deg : inc - plan.bad_shot_deg;
      take(o, fmt::format("D{}", d + 1), bad);
    }
  }
  for (int f = 0; f < plan.free_shots; ++f) {
    const double inc = std::acos(1.0 - 2.0 * setting.uniform()) * 180.0 / std::numbers::pi;
    take({inc, 360.0 * setting.uniform(), 360.0 * setting.uniform()}, "", false);
  }
  return shots;
}

void validate(const SensorModel& model, const StationaryPlan& plan) {
  const Orientation& o = plan.orientation;
  check_inc(o.inc_deg, "orientation.inc_deg", "the record's inclination");
  check_angle(o.tf_deg, "orientation.tf_deg", "the record's toolface");
  check_angle(o.azi_deg, "orientation.azi_deg", "the record's azimuth");
  require(std::isfinite(plan.duration_s) && plan.duration_s > 0.0, "duration_s",
          fmt::format("the record's length must be > 0 s, got {} s", plan.duration_s));
  const std::string period = sample_period_problem(model.sample_period_s);
  require(period.empty(), "sample_period_s", "the raw sample period " + period);
  check_size(plan.duration_s / model.sample_period_s, 1.0, "duration_s", "duration_s");
  require(std::llround(plan.duration_s * 1e6) / std::llround(model.sample_period_s * 1e6) >= 1, "duration_s",
          fmt::format("the record's length {} s is shorter than one sample period ({} s)", plan.duration_s,
                      model.sample_period_s));
}

std::vector<TimedSample> simulate_stationary(const SensorModel& model, const StationaryPlan& plan, std::uint64_t seed) {
  validate(model, plan);
  const Orientation& o = plan.orientation;
  VirtualSensor sensor(model, seed);
  const std::int64_t n = std::llround(plan.duration_s * 1e6) / sensor.sample_period_us();
  const Orientation set{o.inc_deg, wrap_360(o.tf_deg), wrap_360(o.azi_deg)};
  std::vector<TimedSample> out;
  out.reserve(static_cast<std::size_t>(n));
  for (std::int64_t k = 0; k < n; ++k) {
    TimedSample s;
    s.t_s = sensor.time_s();
    s.reading = sensor.sample(set);
    out.push_back(s);
  }
  return out;
}

Orientation survey_orientation(const SurveyPlan& p, double md_m) {
  const double d = md_m - p.md_start_m;
  const double s = p.length_m > 0.0 ? d / p.length_m : 0.0;
  const double pi = std::numbers::pi;
  double inc = p.inc_start_deg + (p.inc_end_deg - p.inc_start_deg) * (1.0 - std::cos(pi * s)) / 2.0;
  if (p.wobble_period_m > 0.0) inc += p.inc_wobble_deg * std::sin(two_pi * d / p.wobble_period_m) * std::sin(pi * s);
  const double azi = p.azi_start_deg + (p.azi_end_deg - p.azi_start_deg) * s;
  const double tf = p.tf_start_deg + 360.0 * p.tf_turns_per_100m * d / 100.0;
  return {inc, wrap_360(tf), wrap_360(azi)};
}

std::vector<SurveyFrame> simulate_survey(const SensorModel& model, const SurveyPlan& p, std::uint64_t seed) {
  check_finite(p.md_start_m, "md_start_m", "the measured depth of the first frame");
  // Lengths of the run: at most max_survey_length_m (the longest wells are
  // ~15 km along hole), which also bounds the toolface angle below.
  require(p.length_m >= 0.0 && p.length_m <= max_survey_length_m, "length_m",
          fmt::format("the logged length must be in [0, {:g}] m, got {} m", max_survey_length_m, p.length_m));
  require(p.md_step_m > 0.0 && p.md_step_m <= max_survey_length_m, "md_step_m",
          fmt::format("the depth between frames must be in (0, {:g}] m, got {} m", max_survey_length_m, p.md_step_m));
  require(p.samples_per_frame >= 1, "samples_per_frame",
          "the number of raw samples averaged per frame must be at least 1, got 0");
  check_inc(p.inc_start_deg, "inc_start_deg", "the inclination at the top");
  check_inc(p.inc_end_deg, "inc_end_deg", "the inclination at the bottom");
  const double wobble_limit_deg = std::min(p.inc_start_deg, p.inc_end_deg) + 1.0;
  require(std::isfinite(p.inc_wobble_deg) && std::abs(p.inc_wobble_deg) < wobble_limit_deg, "inc_wobble_deg",
          fmt::format("the inclination wobble {} deg must be finite and smaller than {} deg", p.inc_wobble_deg,
                      wobble_limit_deg));
  // 0: no wobble; else at least 1 mm, so that 2 pi (md - md_start) / period
  // stays below 1e10 rad over the longest run (finite, and sin() of it exact).
  require(p.wobble_period_m == 0.0 || (p.wobble_period_m >= min_wobble_period_m && std::isfinite(p.wobble_period_m)),
          "wobble_period_m",
          fmt::format("the period of the wobble must be 0 (none) or a finite length >= {:g} m, got {} m",
                      min_wobble_period_m, p.wobble_period_m));
  check_angle(p.azi_start_deg, "azi_start_deg", "the azimuth at the top");
  check_angle(p.azi_end_deg, "azi_end_deg", "the azimuth at the bottom");
  check_angle(p.tf_start_deg, "tf_start_deg", "the toolface at the top");
  // At most 10 turns per metre (a tool on wireline turns a few times per 100
  // m): over the longest run the toolface angle stays below 3.6e9 deg, where
  // doubles still resolve 5e-7 deg, so wrap_360 keeps a meaningful toolface.
  require(std::abs(p.tf_turns_per_100m) <= max_tf_turns_per_100m, "tf_turns_per_100m",
          fmt::format("the tool's turns per 100 m must be in [-{0:g}, {0:g}], got {1}", max_tf_turns_per_100m,
                      p.tf_turns_per_100m));

  const double frames = std::floor(p.length_m / p.md_step_m + 1e-9) + 1.0;
  check_size(frames, static_cast<double>(p.samples_per_frame), "md_step_m", "samples_per_frame");
  // Every frame's depth distinct and increasing as computed: md_f =
  // fl(md_start + fl(f step)). Let big >= every |md_f|, |f step| and exact sum
  // (|md_start| + length + step), u = ulp at big's binade (rounded big can
  // only move up a binade, which makes u larger, not smaller). fl(f step)
  // is off by at most u/2, so consecutive exact sums differ by >= step - u;
  // rounding them to nearest moves each by <= u/2, so consecutive md_f
  // differ by >= step - 2u > 0 when step >= 4u. One comparison, no loop;
  // the written depths round-trip, so distinct doubles are distinct text.
  const double big = std::abs(p.md_start_m) + p.length_m + p.md_step_m;
  const double ulp = std::max(std::ldexp(1.0, std::ilogb(big) - 52), std::numeric_limits<double>::denorm_min());
  // A start so deep that no step allowed would show in it is the start's fault.
  require(4.0 * ulp <= max_survey_length_m, "md_start_m",
          fmt::format("the measured depth of the first frame {} m is too large: no depth between frames up to {:g} m "
                      "would show in it",
                      p.md_start_m, max_survey_length_m));
  require(p.md_step_m >= 4.0 * ulp, "md_step_m",
          fmt::format("the depth between frames {} m is too small to step from md {} m: at that depth it must be at "
                      "least {} m (4 units in the last place) for every frame's md to differ",
                      p.md_step_m, p.md_start_m + p.length_m, 4.0 * ulp));
  VirtualSensor sensor(model, seed);
  const auto n_frames = static_cast<std::size_t>(frames);
  std::vector<SurveyFrame> out;
  out.reserve(n_frames);
  const double n = static_cast<double>(p.samples_per_frame);
  for (std::size_t f = 0; f < n_frames; ++f) {
    SurveyFrame fr;
    fr.md_m = p.md_start_m + static_cast<double>(f) * p.md_step_m;
    fr.set = survey_orientation(p, fr.md_m);
    require(fr.set.inc_deg > 0.0 && fr.set.inc_deg < 180.0, "inc_wobble_deg",
            fmt::format("the profile's inclination {} deg at md {} m is outside (0, 180)", fr.set.inc_deg, fr.md_m));
    const std::int64_t t0_us = sensor.time_us();
    Vec3<double> sg{}, sb{};
    for (std::size_t k = 0; k < p.samples_per_frame; ++k) {
      const RawSample s = sensor.sample(fr.set);
      sg = {sg.x + s.g.x, sg.y + s.g.y, sg.z + s.g.z};
      sb = {sb.x + s.b.x, sb.y + s.b.y, sb.z + s.b.z};
    }
    fr.reading = {{sg.x / n, sg.y / n, sg.z / n}, {sb.x / n, sb.y / n, sb.z / n}};
    finite_reading(fr.reading);
    // Mean sample time, from whole microseconds so that it prints exactly.
    const auto twice_us = 2 * t0_us + static_cast<std::int64_t>(p.samples_per_frame - 1) * sensor.sample_period_us();
    fr.t_s = static_cast<double>(twice_us) / 2e6;
    fr.samples = p.samples_per_frame;
    out.push_back(fr);
  }
  return out;
}

std::vector<StandPosition> stand_positions(const std::vector<StandRow>& rows, const std::string& source) {
  std::vector<StandPosition> out;
  std::map<std::string, std::size_t> index;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const StandRow& r = rows[k];
    auto [it, inserted] = index.try_emplace(r.station, out.size());
    if (inserted) out.push_back({r.station, r.tilt, r.roll, {}, 0, k + 1});
    StandPosition& p = out[it->second];
    if (r.tilt != p.tilt || r.roll != p.roll)
      throw DataError(source, k + 1,
                      fmt::format("station '{}': tilt {} roll {} here but tilt {} roll {} in row {}; all rows of a "
                                  "station must be one position",
                                  r.station, r.tilt, r.roll, p.tilt, p.roll, p.line));
    p.g_mean = {p.g_mean.x + r.reading.g.x, p.g_mean.y + r.reading.g.y, p.g_mean.z + r.reading.g.z};
    ++p.samples;
  }
  for (auto& p : out) {
    const double n = static_cast<double>(p.samples);
    p.g_mean = {p.g_mean.x / n, p.g_mean.y / n, p.g_mean.z / n};
  }
  return out;
}

}  // namespace plumb
