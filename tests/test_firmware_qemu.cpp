// The firmware corrector on an emulated Cortex-M4F: QEMU's mps2-an386 runs
// the bare-metal image of firmware/qemu/ (tests/CMakeLists.txt), which checks
// the exported tables and corrects a dense set of frames with both (the
// triangulation and the spline's grid), printing the bit patterns of every
// frame and result. Here each frame goes through the library (double) and the
// host build of the same corrector: the emulated core must agree with both.
// A second image, traced instruction by instruction, gives the cost per
// frame (docs/firmware.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "firmware_grid_bounds.hpp"
#include "firmware_header_table.h"
#include "plumb/angles.hpp"
#include "plumb/calibration_table.hpp"
#include "plumb/correction.hpp"
#include "plumb/process.hpp"
#include "plumb_fw.h"

namespace {

float from_bits(std::uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

double angle_diff_deg(double a, double b) { return std::abs(plumb::wrap_180(a - b)); }

struct TargetFrame {
  float g[3], b[3];
  std::uint32_t flags[3];  // triangulation, the spline's grid, the model's grid
  float tf_corr[3], azi_corr[3];
};

// The semihosting output on standard output (a chardev of its own: without
// one QEMU writes it to standard error when standard output is a pipe).
std::vector<std::string> qemu_command(const std::string& image) {
  return {PLUMB_QEMU_ARM,
          "-machine",
          "mps2-an386",
          "-cpu",
          "cortex-m4",
          "-display",
          "none",
          "-monitor",
          "none",
          "-serial",
          "none",
          "-chardev",
          "stdio,id=semihosting",
          "-semihosting-config",
          "enable=on,target=native,chardev=semihosting",
          "-kernel",
          image};
}

std::vector<TargetFrame> run_on_target() {
  const plumb::ProcessResult r = plumb::run_process(qemu_command(PLUMB_QEMU_IMAGE));
  EXPECT_EQ(r.exit_code, 0) << r.err << r.out.substr(0, 200);
  EXPECT_NE(r.out.find("BEGIN\n"), std::string::npos) << r.out.substr(0, 200);
  EXPECT_NE(r.out.find("END\n"), std::string::npos);
  std::vector<TargetFrame> frames;
  std::istringstream in(r.out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] != 'F') continue;
    std::istringstream words(line.substr(1));
    std::uint32_t w[15];
    for (auto& x : w) words >> std::hex >> x;
    EXPECT_TRUE(bool(words)) << line;
    TargetFrame f{};
    for (int k = 0; k < 3; ++k) f.g[k] = from_bits(w[k]), f.b[k] = from_bits(w[3 + k]);
    for (int m = 0; m < 3; ++m) {
      f.flags[m] = w[6 + 3 * m];
      f.tf_corr[m] = from_bits(w[7 + 3 * m]);
      f.azi_corr[m] = from_bits(w[8 + 3 * m]);
    }
    frames.push_back(f);
  }
  return frames;
}

TEST(FirmwareOnQemu, BothMethodsAgreeWithTheLibraryAndTheHostBuild) {
  const auto table = plumb::table_from_json(plumb::test::read_file(PLUMB_FW_TABLE_JSON), PLUMB_FW_TABLE_JSON);
  const plumb::Corrector tri(table, {plumb::InterpolationMethod::triangulation, plumb::Extrapolation::inverse_sine, {}},
                             PLUMB_FW_TABLE_JSON);
  const plumb::Corrector spline(table, {plumb::InterpolationMethod::spline, plumb::Extrapolation::inverse_sine, {}},
                                PLUMB_FW_TABLE_JSON);
  const plumb::Corrector model(table, {plumb::InterpolationMethod::model, plumb::Extrapolation::inverse_sine, {}},
                               PLUMB_FW_TABLE_JSON);
  const plumb::Corrector* lib[3] = {&tri, &spline, &model};
  const plumb_fw_table* host[3] = {fw_header_triangulation(), fw_header_grid(), fw_header_model_grid()};
  const char* name[3] = {"triangulation", "grid (spline)", "grid (model)"};
  const std::vector<TargetFrame> frames = run_on_target();
  ASSERT_EQ(frames.size(), 16u * 104u);
  double worst_lib[3] = {0, 0, 0}, worst_host[3] = {0, 0, 0};
  std::size_t model_unbounded = 0;  // frames below the model grid's first band (theta near |d0|)
  std::size_t below = 0, seam = 0, above = 0, inside = 0;
  double worst_model_band[std::size(plumb::test::kModelGridBands)] = {};
  const auto band_of = [](double inc_deg) {
    std::size_t b = 0;
    while (b + 1 < std::size(plumb::test::kModelGridBands) && inc_deg >= plumb::test::kModelGridBands[b].inc_hi_deg)
      ++b;
    return b;
  };
  double lowest_node_deg = 90;
  for (const auto& r : table.rows)
    for (const auto& n : r.nodes) lowest_node_deg = std::min(lowest_node_deg, n.inc_deg);
  for (const TargetFrame& f : frames) {
    const plumb::Vec3<double> G{f.g[0], f.g[1], f.g[2]}, B{f.b[0], f.b[1], f.b[2]};
    for (int m = 0; m < 3; ++m) {
      const auto want = lib[m]->correct_reading(G, B);
      ASSERT_TRUE(want && want->tf_corr_rad && want->azi_corr_rad);
      const double inc_deg = plumb::rad_to_deg(want->angles.inc_rad);
      const double d_tf = angle_diff_deg(f.tf_corr[m], plumb::rad_to_deg(*want->tf_corr_rad));
      const double d_azi = angle_diff_deg(f.azi_corr[m], plumb::rad_to_deg(*want->azi_corr_rad));
      const double bound = m == 0   ? 5e-4
                           : m == 1 ? plumb::test::grid_bound_deg(inc_deg)
                                    : plumb::test::model_grid_bound_deg(inc_deg);
      if (bound > 0) {
        EXPECT_LT(d_tf, bound) << name[m] << " inc " << inc_deg;
        EXPECT_LT(d_azi, bound) << name[m] << " inc " << inc_deg;
      } else {
        ++model_unbounded;
      }
      if (m == 0) EXPECT_EQ(f.flags[m], want->flags) << name[m] << " inc " << inc_deg;
      // worst: triangulation everywhere, spline's grid from 5 deg, model's grid from 0.3 deg up
      const double from_deg = m == 0 ? 0.0 : m == 1 ? 5.0 : 0.3;
      worst_lib[m] = std::max({worst_lib[m], inc_deg >= from_deg ? d_tf : 0.0, inc_deg >= from_deg ? d_azi : 0.0});
      if (m == 2 && bound > 0)
        worst_model_band[band_of(inc_deg)] = std::max({worst_model_band[band_of(inc_deg)], d_tf, d_azi});
      // the same corrector built for the host, on the same floats
      plumb_fw_result h{};
      ASSERT_EQ(plumb_fw_correct(host[m], f.g, f.b, &h), PLUMB_FW_OK);
      EXPECT_EQ(f.flags[m], h.flags) << name[m] << " inc " << inc_deg;
      worst_host[m] = std::max(
          {worst_host[m], angle_diff_deg(f.tf_corr[m], h.tf_corr_deg), angle_diff_deg(f.azi_corr[m], h.azi_corr_deg)});
      if (m == 0) {
        below += inc_deg < lowest_node_deg;
        above += (want->flags & unsigned(plumb::CorrectionFlag::passed_through)) != 0;
        inside += (want->flags & unsigned(plumb::CorrectionFlag::corrected)) != 0;
        const double tf = plumb::rad_to_deg(*want->angles.tf_rad);
        seam += tf > 359.5 || tf < 0.5;
      }
    }
  }
  // Every case was visited: below the lowest node, inside, above, across 0/360.
  EXPECT_GT(below, 300u);
  EXPECT_GT(inside, 600u);
  EXPECT_GT(above, 100u);
  EXPECT_GT(seam, 40u);
  // The emulated core and the host differ only by their libm (newlib, glibc).
  EXPECT_LT(worst_host[0], 1e-4);
  EXPECT_LT(worst_host[1], 1e-4);
  EXPECT_LT(worst_host[2], 1e-4);
  EXPECT_EQ(model_unbounded, 104u);  // only the frames at 0.03 deg
  for (std::size_t b = 0; b < std::size(plumb::test::kModelGridBands); ++b)
    std::printf("  model grid, inc %.2f to %.2f deg: worst |target - library model| %.2e deg\n",
                plumb::test::kModelGridBands[b].inc_lo_deg, plumb::test::kModelGridBands[b].inc_hi_deg,
                worst_model_band[b]);
  std::printf(
      "on QEMU mps2-an386 (Cortex-M4F), %zu frames (%zu below the lowest node, %zu inside, %zu above, %zu at "
      "the 0/360 seam):\n  triangulation: worst |target - library| %.2e deg, |target - host build| %.2e deg\n"
      "  grid: worst |target - library spline| %.2e deg from 5 deg up (band bounds below), |target - host "
      "build| %.2e deg\n  model's grid: worst |target - library model| %.2e deg from 0.3 deg up, |target - host build| "
      "%.2e "
      "deg\n",
      frames.size(), below, inside, above, seam, worst_lib[0], worst_host[0], worst_lib[1], worst_host[1], worst_lib[2],
      worst_host[2]);
}

// Instructions per frame: QEMU with one instruction per translation block
// and its execution log (-singlestep -d exec,nochain) writes one line per
// instruction executed; the lines between the two markers of the timing
// image (96 corrections per table, their loop included) are counted.
TEST(FirmwareOnQemu, InstructionsPerFrameFromTheEmulatorsTrace) {
  const plumb::ProcessResult nm = plumb::run_process({PLUMB_ARM_NM, PLUMB_QEMU_TIMING_IMAGE});
  ASSERT_EQ(nm.exit_code, 0) << nm.err;
  std::uint32_t begin = 0, end = 0;
  std::istringstream syms(nm.out);
  std::string addr, type, sym;
  while (syms >> addr >> type >> sym) {
    if (sym == "harness_timing_begin") begin = std::uint32_t(std::stoul(addr, nullptr, 16));
    if (sym == "harness_timing_end") end = std::uint32_t(std::stoul(addr, nullptr, 16));
  }
  ASSERT_NE(begin, 0u);
  ASSERT_NE(end, 0u);
  const plumb::test::TempDir dir;
  const std::string log = dir.file("trace.log");
  auto argv = qemu_command(PLUMB_QEMU_TIMING_IMAGE);
  for (const char* a : {"-singlestep", "-d", "exec,nochain", "-D"}) argv.emplace_back(a);
  argv.push_back(log);
  const plumb::ProcessResult r = plumb::run_process(argv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // "Trace 0: 0x7f... [00800408/000001f0/00000110/ff000201] name": the second field is the pc.
  std::ifstream in(log);
  std::string line;
  std::vector<long> counts;
  long n = -1;
  while (std::getline(in, line)) {
    const auto open = line.find('[');
    if (open == std::string::npos || line.compare(0, 6, "Trace ") != 0) continue;
    const std::uint32_t pc = std::uint32_t(std::stoul(line.substr(open + 10, 8), nullptr, 16));
    if (pc == begin && n < 0) n = 0;
    if (n >= 0) ++n;
    if (pc == end && n >= 0) {
      counts.push_back(n);
      n = -1;
    }
  }
  ASSERT_EQ(counts.size(), 2u);
  const double per_frame[2] = {double(counts[0]) / 96.0, double(counts[1]) / 96.0};
  std::printf(
      "instructions per frame on Cortex-M4F (QEMU trace, 96 frames, loop included): triangulation %.0f, "
      "grid %.0f\n",
      per_frame[0], per_frame[1]);
  for (double p : per_frame) {
    EXPECT_GT(p, 300.0);   // at least the libm calls of eq. (1)-(3)
    EXPECT_LT(p, 5000.0);  // bounded: no loop over the table's size
  }
}

}  // namespace
