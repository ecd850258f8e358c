// plumb/core/paper.hpp - the numbers the paper publishes, each in one named place.
//
// The paper: I. V. Grinev, A. B. Korolev, V. N. Sitnikov, "Increasing the
// accuracy of inclinometric measurements in subvertical wells" (Russian;
// docs/method.md follows it step by step). Section names below are the paper's:
// "Problem statement", "Results of experiments and discussion" ("Results"),
// "Conclusion". The library's defaults, the simulator's default sensor and
// procedures, and the tests' published check values take these names; the
// values themselves appear nowhere else in the code.
#pragma once

#include <array>
#include <cstddef>

namespace plumb::paper {

// --- Primary data -----------------------------------------------------------

/// Raw sample period, s: "a sampling period of about 16 ms" ("Problem statement").
inline constexpr double sample_period_s = 0.016;
/// Raw samples averaged into one frame: "averaging over 100 points of the
/// primary data ... one frame every 1.6 s" ("Problem statement").
inline constexpr std::size_t samples_per_frame = 100;
/// Length of a stationary record for the noise figures, s: "no less than two
/// hours per point" ("Results").
inline constexpr double stationary_record_s = 7200.0;
/// Inclination from which frames may come much more often, deg: averaging 100
/// points "is advisable only at small theta, that is, at theta >= 7 deg data
/// can be obtained considerably more often" ("Problem statement").
inline constexpr double frequent_frames_inc_deg = 7.0;
/// Points that average out the high-frequency noise: it "yields well to
/// filtering by averaging over a sufficiently large (more than 50) number of
/// points" ("Problem statement").
inline constexpr std::size_t high_frequency_filter_points = 50;

// --- Noise of the primary converters, eq. (4) ("Results") -----------------

/// Standard deviations of the normalized accelerometer projections x, y, z
/// after averaging, normalized units (a fraction of |G|): 1.274e-4,
/// 1.223e-4, 1.211e-4. The paper says "after averaging over 100 frames";
/// plumb reads it as the mean of the 100 raw samples of one frame
/// (samples_per_frame; docs/simulator.md, "Default sensor").
inline constexpr double sigma_x = 1.274e-4;
inline constexpr double sigma_y = 1.223e-4;
inline constexpr double sigma_z = 1.211e-4;
/// Their mean, normalized units ("Conclusion": 1.236e-4).
inline constexpr double sigma_mean = 1.236e-4;

// --- Noise propagation model ("Results", Figs. 1-2) -----------------------

/// Noise draws per (theta, phi) point of the model: "a large number (more
/// than 10 000)".
inline constexpr std::size_t model_draws = 10000;
/// Model <sigma_theta>, flat in theta, deg (Fig. 2: 7.07e-3).
inline constexpr double mean_sigma_inc_deg = 7.07e-3;

// --- Calibration stand ("Results") ----------------------------------------

/// Inclinations of the table's rows, deg: "approximately (0.25; 0.5; 1.0;
/// 2.0; 4.0; 8.0; 16.0)".
inline constexpr std::array<double, 7> stand_incs_deg{0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0};
/// The reference inclination, deg: the toolface computed at theta = 16 deg
/// is taken as true ("Problem statement", eq. (5)).
inline constexpr double reference_inc_deg = 16.0;
/// Roll (toolface) step of the stand, deg: "about 30 deg from 0 to 330".
inline constexpr double roll_step_deg = 30.0;
/// Roll positions per inclination: 0, 30, ..., 330 deg.
inline constexpr int stand_rolls = 12;
/// Frames averaged in one stand position: "averaging in one position over
/// 100 frames of data".
inline constexpr std::size_t frames_per_stand_position = 100;

// --- Check positions between the nodes (Figs. 6-7) ------------------------

/// Mean inclinations of the check bands, deg (Fig. 6: <theta> = 7.03, 3.13,
/// 1.56, 0.77, 0.40, 0.23).
inline constexpr std::array<double, 6> check_incs_deg{7.03, 3.13, 1.56, 0.77, 0.40, 0.23};
/// Azimuths of the check positions, deg (Fig. 7: 45, 135, 225, 315).
inline constexpr std::array<double, 4> check_azimuths_deg{45.0, 135.0, 225.0, 315.0};

// --- Limits of the method, eq. (7)-(9) ("Results") ------------------------

/// Dead-zone bound theta_lim of the paper's sensor, deg, eq. (7).
inline constexpr double inc_lim_deg = 0.165;
/// Applicability bound theta_min of the paper's sensor, deg, eq. (9).
inline constexpr double inc_min_deg = 0.106;
/// Permitted absolute inclination error |dtheta_abs| of the paper's sensor,
/// deg. Not printed: eq. (7) with theta_lim = 0.165 and sigma_theta =
/// 7.07e-3 gives 0.165 - 2 x 7.07e-3 = 0.151, a passport value of 0.15.
inline constexpr double inc_accuracy_deg = 0.15;

}  // namespace plumb::paper
