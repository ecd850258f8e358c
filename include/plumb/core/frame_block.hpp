// plumb/core/frame_block.hpp - the angle kernel on a block of frames at once.
//
// `plumb angles` and `plumb correct` compute their frames in blocks
// (structure of arrays, one array per channel), so that the kernel runs as
// vector loops instead of one libm call per angle per frame.
// station_angles_block is station_angles (plumb/core/angles.hpp) for every frame of
// a block, and Corrector::correct_block (plumb/core/correction.hpp) is
// Corrector::correct_reading; each agrees with its one-frame form to 1e-9 deg
// in every angle, 1e-12 relative in |G| and |B|, with the same flags
// (tests/test_frame_block.cpp).
#pragma once

#include <cstddef>
#include <vector>

namespace plumb {

/// The triads of n frames, tool frame, any units: gx[i], gy[i], gz[i] is
/// frame i's accelerometer reading. The magnetometer's arrays are either all
/// empty (no magnetometer) or all of size n.
struct TriadBlock {
  std::vector<double> gx, gy, gz, bx, by, bz;
  std::size_t size() const noexcept { return gx.size(); }
  bool has_magnetic() const noexcept { return !bx.empty(); }
  void clear() noexcept {
    for (auto* v : {&gx, &gy, &gz, &bx, &by, &bz}) v->clear();
  }
};

/// The results of n frames. Angles in degrees (inc in [0, 180], tf, azi,
/// tf_corr, azi_corr in [0, 360), dip in [-90, 90]); |G| and |B| in the
/// triads' units. A value that is undefined is NaN, and flags says why
/// (CorrectionFlag bits: vertical, no_magnetic). A frame whose G has zero
/// length or is not finite has NaN everywhere and flags 0: callers refuse
/// such a frame before (with its line).
struct AnglesBlock {
  std::vector<double> inc_deg, tf_deg, azi_deg, g_total, b_total, dip_deg;
  /// Corrector::correct_block only (empty after station_angles_block).
  std::vector<double> inc_corr_deg, tf_corr_deg, azi_corr_deg;
  /// toolface_conventions_block only (plumb/core/toolface_conventions.hpp):
  /// the high-side gravity, magnetic and reference toolfaces, raw and (after
  /// a correction) corrected.
  std::vector<double> gtf_deg, mtf_deg, tf_ref_deg, gtf_corr_deg, mtf_corr_deg, tf_ref_corr_deg;
  /// corrected_uncertainty_block only (plumb/core/uncertainty.hpp; empty
  /// otherwise): the total standard uncertainty of inc_corr, tf_corr and
  /// azi_corr, NaN where the angle is undefined.
  std::vector<double> inc_corr_sd_deg, tf_corr_sd_deg, azi_corr_sd_deg;
  /// true_azimuth_block only (plumb/core/true_north.hpp; empty otherwise):
  /// azi and (after a correction) azi_corr referenced to true north.
  std::vector<double> azi_true_deg, azi_corr_true_deg;
  std::vector<unsigned> flags;  ///< CorrectionFlag bits
  std::size_t size() const noexcept { return inc_deg.size(); }
};

/// station_angles of every frame of `in` into `out` (resized to in.size()):
/// inc, tf, azi, |G|, |B|, dip, and flags vertical / no_magnetic as
/// CorrectionFlag bits. Never throws on data.
void station_angles_block(const TriadBlock& in, AnglesBlock& out);

/// The CorrectionFlag bits (vertical, no_magnetic) of StationFlag bits.
unsigned correction_bits_of_station(unsigned station_flags);

}  // namespace plumb
