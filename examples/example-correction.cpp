// examples/example-correction.cpp - the library in one page: build a table from
// a (virtual) stand, then correct one near-vertical reading with it.
//
//   build/examples/example-correction
//
// Prints the raw and corrected toolface and azimuth of a tool the virtual
// sensor reads at inclination 1.2 deg, toolface 100 deg, azimuth 230 deg.
#include <cstdio>
#include <vector>

#include <plumb/core/angles.hpp>
#include <plumb/core/calibration_table.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/sim/sensor.hpp>
#include <plumb/sim/simulate.hpp>

int main() {
  using namespace plumb;
  const SensorModel sensor = default_sensor();

  // 1. The paper's stand: 7 tilts x 12 rolls, 100 frames each (StandPlan's defaults), averaged per position.
  const std::vector<StandPosition> positions =
      stand_positions(simulate_stand(sensor, StandPlan{}, /*seed=*/7), "virtual stand");

  // 2. The table (paper eq. 5) and a corrector (Hyman-limited Akima spline).
  const CalibrationTable table = build_table(positions, TableOptions{}, "virtual stand");
  const Corrector corrector(table, CorrectorOptions{}, "virtual stand");

  // 3. One frame of the tool at a known orientation (the sum of the paper's
  //    samples_per_frame raw samples: only the direction counts), and its correction.
  VirtualSensor tool(sensor, /*seed=*/8);
  const Orientation truth{1.2, 100.0, 230.0};
  RawSample sum{};
  for (std::size_t k = 0; k < paper::samples_per_frame; ++k) {
    const RawSample s = tool.sample(truth);
    sum.g = {sum.g.x + s.g.x, sum.g.y + s.g.y, sum.g.z + s.g.z};
    sum.b = {sum.b.x + s.b.x, sum.b.y + s.b.y, sum.b.z + s.b.z};
  }
  const auto c = corrector.correct_reading(sum.g, sum.b);  // raw angles, dphi, corrected angles, flags
  if (!c) return 1;                                        // only a G of zero length has no direction
  const StationAngles<double>& a = c->angles;

  std::printf("set:       inc %.3f  tf %8.3f  azi %8.3f deg\n", truth.inc_deg, truth.tf_deg, truth.azi_deg);
  std::printf("raw:       inc %.3f  tf %8.3f  azi %8.3f deg\n", rad_to_deg(a.inc_rad), rad_to_deg(*a.tf_rad),
              rad_to_deg(*a.azi_rad));
  std::printf("corrected:            tf %8.3f  azi %8.3f deg  (dphi %+.3f deg, %s)\n", rad_to_deg(*c->tf_corr_rad),
              rad_to_deg(*c->azi_corr_rad), c->dphi_deg, correction_flag_words(c->flags).c_str());
  return 0;
}
