// fuzz/fuzz_sensor_json.cpp - the sensor file loader (plumb/sim/sensor.hpp
// sensor_from_json, as simulate reads --sensor). A sensor it accepts is
// written by sensor_to_json, which must read back to the same text. The input
// is the file.
#include <string>

#include <plumb/sim/sensor.hpp>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = plumb::fuzz::text_of(data, size);
  plumb::fuzz::refused_or_read([&] {
    const std::string written = plumb::sensor_to_json(plumb::sensor_from_json(text, "fuzz.json"));
    std::string again;
    try {
      again = plumb::sensor_to_json(plumb::sensor_from_json(written, "written.json"));
    } catch (const plumb::DataError& e) {
      plumb::fuzz::fuzz_check(false, std::string("sensor_to_json wrote a file sensor_from_json refuses: ") + e.what());
    }
    plumb::fuzz::fuzz_check(again == written, "sensor_to_json: the file does not read back to the same text");
  });
  return 0;
}
