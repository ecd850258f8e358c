// plumb/core/noise.hpp - noise of the primary converters from a stationary record
// (paper eq. (4) and the section on experiments; docs/noise.md). The record's
// file and NOISE.json are plumb/io/noise_file.hpp (docs/formats.md, "NOISE.json").
//
// A stationary record is a samples CSV (columns t?, gx, gy, gz[, bx, by, bz])
// taken with the tool at rest. Each triad is normalized by the record's mean
// magnitude (mean over samples of |G|, resp. |B|), not reading by reading:
// dividing every reading by its own |G| would cancel the noise component along
// gravity (for a vertical tool, all of z's noise), while the paper's eq. (4)
// adds independent noise to each normalized projection. What follows is then
// measured in normalized units (a fraction of |G|), the units of `plumb model`.
//
// Characterizing it:
//  * frames: means of N consecutive samples (non-overlapping; a last, partial
//    block is dropped); per axis the mean and the sample sd (divisor n - 1) of
//    the frames, with the chi-square 95% interval of sigma (which assumes
//    independent frames: a low-frequency component makes it too narrow);
//  * a normality test: Anderson-Darling with mean and variance estimated,
//    A*^2 = A^2 (1 + 0.75/n + 2.25/n^2) against the 5% point 0.752 (Stephens
//    1974, JASA 69:730-737, Table 1A case 3; D'Agostino & Stephens 1986,
//    "Goodness-of-Fit Techniques", Table 4.7), with the p-value of their
//    Table 4.9; A^2 itself from Boost.Math (anderson_darling.hpp);
//  * the Pearson correlation matrix of the frames of the three axes;
//  * the spread of sigma between axes: max/min - 1, and the largest deviation
//    from their mean in percent (the paper: within +-25%);
//  * a sweep of N: sigma per axis for N = 1, 2, 5, 10, 20, 50, 100, ... while
//    there are at least 8 frames;
//  * the overlapping Allan deviation of the raw samples (Allan 1966; IEEE Std
//    1139-2008; NIST SP 1065, Riley 2008, eq. 14) at tau = 2^k tau0, with its
//    number of terms, and where it stops falling as 1/sqrt(tau): the first tau
//    at which it lies more than max(25%, 3 standard errors) above the white-
//    noise line adev(tau0) sqrt(tau0/tau) - averaging longer than that no
//    longer helps as the white-noise law promises (the paper's low-frequency
//    noise).
#pragma once

#include <array>
#include <cstddef>
#include <istream>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include <plumb/core/base_calibration.hpp>
#include <plumb/core/angles.hpp>
#include <plumb/core/paper.hpp>

namespace plumb {

/// Anderson-Darling test of normality with estimated mean and variance
/// (case 3). Needs n >= 8 values.
struct AndersonDarling {
  double a2 = 0;       ///< A^2
  double a2_star = 0;  ///< A^2 (1 + 0.75/n + 2.25/n^2)
  double critical_5pct = 0.752;
  double p_value = 0;          ///< D'Agostino & Stephens 1986, Table 4.9 (approximate)
  bool normal_at_5pct = true;  ///< A*^2 < 0.752: normality not rejected at 5%
  bool operator==(const AndersonDarling&) const = default;
};
/// Throws std::invalid_argument for n < 8 or zero variance.
AndersonDarling anderson_darling_normal(std::span<const double> values);

/// One point of an overlapping Allan deviation.
struct AllanPoint {
  double tau_s = 0;       ///< averaging time m tau0, s
  std::size_t m = 0;      ///< samples per average
  double adev = 0;        ///< overlapping Allan deviation, input units
  std::size_t terms = 0;  ///< number of overlapping differences, M - 2m + 1
  bool operator==(const AllanPoint&) const = default;
};
/// Overlapping Allan deviation of the samples y (period tau0_s > 0) at
/// m = 1, 2, 4, ... while M - 2m + 1 >= 2 (NIST SP 1065 eq. 14, computed from
/// the cumulative sum of y minus its mean).
std::vector<AllanPoint> overlapping_adev(std::span<const double> y, double tau0_s);

/// Where an Allan deviation leaves the white-noise law (see file comment).
struct AllanFloor {
  bool low_frequency = false;           ///< a departure above the white-noise line was seen
  std::optional<double> white_until_s;  ///< last tau still on the line, when low_frequency
  std::optional<double> departs_at_s;   ///< first tau above it, when low_frequency
  double min_adev = 0;                  ///< smallest adev over the curve
  double min_tau_s = 0;                 ///< its tau
  bool operator==(const AllanFloor&) const = default;
};
AllanFloor allan_floor(std::span<const AllanPoint> curve);

struct AxisNoise {
  std::string name;       ///< column name (gx, ...)
  double mean = 0;        ///< mean of the normalized frames
  double sigma = 0;       ///< sd of the normalized frames (n - 1)
  double sigma_lo95 = 0;  ///< chi-square 95% interval of sigma
  double sigma_hi95 = 0;
  AndersonDarling ad;
  std::vector<AllanPoint> allan;  ///< of the raw normalized samples
  AllanFloor floor;
  bool operator==(const AxisNoise&) const = default;
};

struct SweepPoint {
  std::size_t average = 0;
  std::size_t frames = 0;
  std::array<double, 3> sigma{};  ///< per axis, normalized units
  bool operator==(const SweepPoint&) const = default;
};

/// Statistics of one triad (accelerometer or magnetometer).
struct TriadNoise {
  double magnitude_mean = 0;  ///< mean |G| (or |B|), input units: the normalizer
  std::array<AxisNoise, 3> axes;
  std::array<std::array<double, 3>, 3> correlation{};  ///< Pearson, of the frames
  double spread_ratio = 0;                             ///< max sigma / min sigma - 1
  double spread_pct = 0;                               ///< max |sigma_i - mean| / mean * 100
  std::vector<SweepPoint> sweep;
  bool operator==(const TriadNoise&) const = default;
};

/// A stationary record as read from the CSV, input units.
struct StationaryRecord {
  std::string source;
  std::array<std::vector<double>, 3> g;
  std::optional<std::array<std::vector<double>, 3>> b;
  std::optional<double> period_s;  ///< median step of the t column, when there is one
};

/// Base-calibrates every sample of the record in place (plumb base,
/// docs/base.md): the noise of the calibrated readings.
void apply_base(const BaseCalibration& base, StationaryRecord& record);

/// Fewest frames analyze_noise takes (Stephens' case-3 table of the
/// Anderson-Darling test holds for n >= 8).
inline constexpr std::size_t min_noise_frames = 8;

struct NoiseOptions {
  std::size_t average = paper::samples_per_frame;  ///< N samples per frame, >= 1
  std::optional<double> period_s;                  ///< sample period; default: from t, else paper::sample_period_s
};

struct NoiseReport {
  std::string source;
  std::size_t samples = 0;
  double period_s = paper::sample_period_s;
  std::string period_from;  ///< "t column", "option" or "default"
  std::size_t average = 0;
  std::size_t frames = 0;
  TriadNoise accel;
  std::optional<TriadNoise> mag;
  bool operator==(const NoiseReport&) const = default;
};

/// Statistics of `values` (normalized samples per axis) for frames of `average`.
TriadNoise analyze_triad(const std::array<std::vector<double>, 3>& normalized, std::size_t average, double tau0_s,
                         const std::array<std::string, 3>& names);

/// The whole characterization. DataError (file level) when the record has
/// fewer than 8 frames of `average` samples; ParameterError ("average",
/// "period_s") when average < 1 or the period is outside [1e-6, 86400] s;
/// DataError when a measured sigma is outside [min_model_sigma,
/// max_model_sigma] (a noise-free record shows no noise) or the t column's
/// median step is outside the period range.
NoiseReport analyze_noise(const StationaryRecord& record, const NoiseOptions& options);

/// What `plumb model` and `plumb limits` need from a NOISE.json.
struct NoiseSummary {
  Vec3<double> sigma{};                   ///< accelerometer sigma after `average`, normalized
  Vec3<double> mean{};                    ///< mean normalized reading (the constant part, not the noise mean)
  std::size_t average = 0;                ///< N the sigmas hold for
  std::optional<Vec3<double>> mag_sigma;  ///< magnetometer sigma, when the record had one
  std::string source;                     ///< the record it came from
};
/// The summary of a characterization.
NoiseSummary noise_summary(const NoiseReport& report);

}  // namespace plumb
