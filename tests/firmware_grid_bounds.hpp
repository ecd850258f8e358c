// tests/firmware_grid_bounds.hpp - the measured agreement of the firmware's
// grid (the spline surface resampled by plumb export's default grid) with
// the library's spline, by inclination band: what test_firmware (host) and
// test_firmware_qemu (emulated Cortex-M4F) hold it to (docs/firmware.md).
#pragma once

namespace plumb::test {

struct GridBand {
  double inc_lo_deg, inc_hi_deg, bound_deg;  // worst |tf_corr firmware - library| allowed in [lo, hi)
};

// Measured worst with the default grid (1 deg x 0.04 in ln theta; host,
// 2026-12-15: 3.8e-2, 1.1e-2, 8.3e-3, 1.6e-3, 6.8e-4 deg) times about 1.5,
// and the 1e-3 deg target from 5 deg up. Below the lowest node (0.26 deg)
// the rule's 1 / sin(theta) growth amplifies the grid's toolface
// interpolation error; inside, the spline's kinks (where its slope limit
// switches, and at the row curves) keep a bilinear grid at first order.
inline constexpr GridBand kGridBands[] = {
    {0.02, 0.1, 0.06}, {0.1, 0.3, 0.016}, {0.3, 2.0, 0.0125}, {2.0, 5.0, 2.4e-3}, {5.0, 30.0, 1e-3}};

inline double grid_bound_deg(double inc_deg) {
  for (const auto& b : kGridBands)
    if (inc_deg >= b.inc_lo_deg && inc_deg < b.inc_hi_deg) return b.bound_deg;
  return kGridBands[0].bound_deg;  // below 0.02 deg: not measured, the loosest
}

// The model's grid (plumb export --grid-method model, the same default
// columns and step; lines from 20 times below the lowest node to 90 deg,
// lowered by their curvature / 16). Measured worst (host, 2026-12-15):
// 1.7e-2, 2.6e-3, 7.0e-4, 1.1e-4, 5.7e-5, 4.2e-5 deg, times about 1.5, and
// 1e-3 deg from 0.3 deg up. The model's correction grows as |d0| / theta
// (|d0| = 0.033 deg on this table), so the grid's step in u costs about
// (0.04)^2 / 16 of it. Below 0.05 deg,
// where theta approaches |d0|, the model's correction turns through up to
// 180 deg within a fraction of a degree of toolface (worst 172 deg over
// 0.02 - 0.05 deg): not held to any bound.
inline constexpr GridBand kModelGridBands[] = {{0.05, 0.1, 0.026}, {0.1, 0.3, 4e-3},  {0.3, 2.0, 1e-3},
                                               {2.0, 5.0, 1e-3},   {5.0, 30.0, 1e-3}, {30.0, 90.0, 1e-3}};

/// The bound at an inclination; 0 (none) below the first band.
inline double model_grid_bound_deg(double inc_deg) {
  for (const auto& b : kModelGridBands)
    if (inc_deg >= b.inc_lo_deg && inc_deg < b.inc_hi_deg) return b.bound_deg;
  return 0;
}

}  // namespace plumb::test
