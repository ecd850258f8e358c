// fuzz/fuzz_base_shots.cpp - the shots reader and the base calibration's fit
// (plumb/io/shots_file.hpp, plumb/core/base_fit.hpp), as `plumb base` runs
// them. The input is the shots file (CSV or LAS by its content). A fit the
// library returns must be finite everywhere, its quality figures too, and
// must turn a finite reading into a finite one; BASE.json written from it
// must read back. The model is linear: cross-validating every model of a
// 4 KiB input takes longer under the sanitizers than an input may.
#include <cmath>
#include <sstream>
#include <string>

#include <plumb/core/base_fit.hpp>
#include <plumb/io/base_file.hpp>
#include <plumb/io/shots_file.hpp>

#include "fuzz_check.hpp"

namespace {

bool finite(const plumb::Vec3<double>& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = plumb::fuzz::text_of(data, size);
  plumb::fuzz::refused_or_read([&] {
    const auto shots = plumb::read_base_shots(text, "fuzz", plumb::AxisMap{}, std::nullopt);
    plumb::BaseFitOptions o;
    o.source = "fuzz";
    o.model = plumb::BaseModel::linear;  // one model: the fit and its checks, within the fuzzer's time per input
    const plumb::BaseFitResult r = plumb::fit_base(shots, o);
    plumb::fuzz::fuzz_check(std::isfinite(r.delta) && std::isfinite(r.dip_sd_rad), "fit_base: delta or dip sd not finite");
    for (const auto& s : r.shots)
      plumb::fuzz::fuzz_check(std::isfinite(s.total_deg), "fit_base: a shot's residual is not finite");
    for (const auto& s : shots) {
      plumb::fuzz::fuzz_check(finite(r.calibration.apply_gravity(s.gravity)), "a calibrated reading is not finite");
      plumb::fuzz::fuzz_check(finite(r.calibration.apply_magnetic(s.magnetic)), "a calibrated reading is not finite");
    }
    std::ostringstream written;
    plumb::write_base_json(written, r, {"fuzz", "0", plumb::AxisMap{}.to_string(), {}});
    try {
      (void)plumb::base_from_json(written.str(), "written.json");
    } catch (const plumb::DataError& e) {
      plumb::fuzz::fuzz_check(false, std::string("write_base_json wrote a file base_from_json refuses: ") + e.what());
    }
  });
  return 0;
}
