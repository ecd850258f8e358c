// fuzz/fuzz_base_json.cpp - the BASE.json reader (plumb/io/base_file.hpp
// base_from_json), as every --base reads it. A calibration it accepts must
// turn finite readings of any size a sensor gives into finite readings.
#include <cmath>
#include <string>

#include <plumb/io/base_file.hpp>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = plumb::fuzz::text_of(data, size);
  plumb::fuzz::refused_or_read([&] {
    const plumb::BaseFile b = plumb::base_from_json(text, "fuzz.json");
    for (const double x : {1.0, -9.81, 5e4, 1e-3}) {
      const auto g = b.calibration.apply_gravity({x, -x, 0.5 * x});
      const auto m = b.calibration.apply_magnetic({0.5 * x, x, -x});
      plumb::fuzz::fuzz_check(std::isfinite(g.x) && std::isfinite(g.y) && std::isfinite(g.z) && std::isfinite(m.x) &&
                                  std::isfinite(m.y) && std::isfinite(m.z),
                              "an accepted BASE.json turns a finite reading into a non-finite one");
    }
  });
  return 0;
}
