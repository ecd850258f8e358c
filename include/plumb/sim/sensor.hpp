// plumb/sim/sensor.hpp - the error model of a virtual inclinometer and its JSON
// sensor file: the primary converters of the paper's eq. (4), their averaging
// into frames and their low-frequency noise. docs/simulator.md explains every
// term and justifies the default.
//
// One triad (accelerometer or magnetometer) turns the true unit vector u of
// the site's field in tool axes into a reading, all error terms in
// NORMALIZED units (fractions of the site's magnitude |g| or |B|):
//
//   v   = (I + diag(scale)) (I + misalignment) u          linear part
//   a_i = v_i + nonlinearity_i v_i^2 + bias_i + m_i + w_i  per axis i
//   reading = magnitude * a
//
// w_i is white noise, N(0, white_sigma_i^2), drawn anew for every raw sample;
// m_i is a first-order Gauss-Markov process (stationary sd gm_sigma_i,
// correlation time gm_tau_s), the low-frequency noise that averaging cannot
// remove (paper, sec. "Results": records of >= 2 h per point are needed).
// `misalignment` holds only off-diagonal terms (rad): row i, column j is the
// sensitivity of axis i to the true component j; m[0][2], m[1][2] are the
// tilt of the triad's x, y axes against the tool axis, m[0][1], m[1][0] the
// non-orthogonality of x and y (the diagonal belongs to `scale`).
//
// Units of readings: accelerometer m/s^2 (site gravity, default 9.81),
// magnetometer nT (site total field, default 50000); a samples file may hold
// each triad in units of its own, since readings are normalized on use.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include <plumb/core/noise_model.hpp>
#include <plumb/core/paper.hpp>

namespace plumb {

/// Errors and noise of one triaxial converter, normalized units.
struct TriadModel {
  std::array<double, 3> bias{};                         ///< constant offset, fraction of magnitude
  std::array<double, 3> scale{};                        ///< scale-factor error, dimensionless
  std::array<std::array<double, 3>, 3> misalignment{};  ///< off-diagonal only, rad
  std::array<double, 3> nonlinearity{};                 ///< quadratic coefficient, per normalized unit
  std::array<double, 3> white_sigma{};                  ///< white noise sd per raw sample
  std::array<double, 3> gm_sigma{};                     ///< Gauss-Markov stationary sd
  double gm_tau_s = 0.0;                                ///< Gauss-Markov correlation time, s (> 0 if gm used)
};

/// The largest site gravity (m/s^2) and field (nT) of a sensor file: 100
/// times the Earth's (9.8 m/s^2, at most 65000 nT), far beyond any site, and
/// small enough that the sum of a frame's raw samples stays finite.
inline constexpr double max_site_gravity_mps2 = 1000.0;
inline constexpr double max_site_field_nT = 1e7;

/// The site: gravity and the geomagnetic field (NED: field north and down).
struct SiteModel {
  double gravity_mps2 = 9.81;  ///< |g|, m/s^2, in (0, max_site_gravity_mps2]
  double field_nT = 50000.0;   ///< total geomagnetic field |B|, nT, in (0, max_site_field_nT]
  double dip_deg = 70.0;       ///< magnetic dip, positive down, in (-90, 90)
};

/// A whole virtual inclinometer at its site.
struct SensorModel {
  std::string name = "ideal";
  double sample_period_s = paper::sample_period_s;  ///< raw sample period, s (sample_period_problem)
  SiteModel site;
  TriadModel accelerometer;
  TriadModel magnetometer;
};

/// The paper's sensor (docs/simulator.md, "Default sensor"): noise after
/// averaging one frame of raw samples paper::sigma_x, sigma_y, sigma_z of the
/// normalized accelerometer projections, a quarter of that variance
/// low-frequency; residual accelerometer calibration errors that make the
/// toolface error reach ~0.1 deg at 16 deg and ~6 deg at 0.25 deg
/// inclination; small magnetometer errors.
SensorModel default_sensor();

/// A sensor without any error or noise at the default site.
SensorModel ideal_sensor();

/// `model` with every error and noise term of both triads zeroed (site,
/// sample period and name kept, name suffixed " (ideal)").
SensorModel without_errors(const SensorModel& model);

/// Variance factor of the mean of n consecutive samples of a stationary
/// first-order autoregressive process with lag-one correlation rho, in units
/// of the process variance:  h = [n + 2 sum_{k=1}^{n-1} (n - k) rho^k] / n^2.
/// h = 1/n for rho = 0, h -> 1 as rho -> 1. n >= 1 (ParameterError "n"
/// otherwise), rho in [0, 1).
double ar1_mean_variance_factor(std::size_t n, double rho);

/// Lag-one correlation exp(-dt/tau) of the Gauss-Markov component sampled
/// every dt seconds (0 when tau_s <= 0).
double gm_rho(double tau_s, double dt_s);

/// Standard deviation of the mean of n consecutive raw samples of axis `axis`
/// (0, 1, 2) of `triad` sampled every dt_s seconds:
///   sigma_n^2 = white_sigma^2 / n + gm_sigma^2 h(n, exp(-dt/tau)).
double averaged_sigma(const TriadModel& triad, int axis, std::size_t n, double dt_s);

/// The white sigma per raw sample that makes averaged_sigma(n) equal
/// `sigma_avg`, given the Gauss-Markov part:
///   white_sigma = sqrt(n (sigma_avg^2 - gm_sigma^2 h(n, rho))).
/// Throws ParameterError "gm_sigma" when the Gauss-Markov part alone exceeds it.
double white_sigma_for_average(double sigma_avg, std::size_t n, double gm_sigma, double gm_tau_s, double dt_s);

/// Reads a sensor file (schema "plumb.sensor", version 1; the format is in
/// docs/simulator.md). Missing error terms are zero; site and sample period
/// are required. Throws DataError naming `file`, the line, and the field
/// (e.g. "accelerometer.bias[1]") with its value.
SensorModel sensor_from_json(std::string_view text, const std::string& file);

/// The sensor file text of `model`; sensor_from_json() reads it back exactly
/// (numbers are written shortest round-trip).
std::string sensor_to_json(const SensorModel& model);

}  // namespace plumb
