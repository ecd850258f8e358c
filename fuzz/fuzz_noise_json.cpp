// fuzz/fuzz_noise_json.cpp - the NOISE.json loader (plumb/core/noise.hpp
// noise_from_json and noise_summary, as model and limits read --noise). A
// document it accepts is written by write_noise_json, which must read back to
// the same text. The input is the file.
#include <sstream>
#include <string>

#include <plumb/core/noise.hpp>
#include <plumb/io/noise_file.hpp>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = plumb::fuzz::text_of(data, size);
  plumb::fuzz::refused_or_read([&] {
    const plumb::NoiseReport report = plumb::noise_from_json(text, "fuzz.json");
    (void)plumb::noise_summary(report);
    std::ostringstream written;
    plumb::write_noise_json(written, report);
    std::ostringstream again;
    try {
      plumb::write_noise_json(again, plumb::noise_from_json(written.str(), "written.json"));
    } catch (const plumb::DataError& e) {
      plumb::fuzz::fuzz_check(false, std::string("write_noise_json wrote a file noise_from_json refuses: ") + e.what());
    }
    plumb::fuzz::fuzz_check(again.str() == written.str(),
                            "write_noise_json: the file does not read back to the same text");
  });
  return 0;
}
