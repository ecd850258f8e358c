// fuzz/fuzz_table_json.cpp - the calibration table loader
// (plumb/core/calibration_table.hpp table_from_json, as every command reads
// TABLE.json). A table it accepts is written by table_to_json, which must
// read back to the same text. The input is the file.
#include <string>

#include <plumb/core/calibration_table.hpp>
#include <plumb/io/table_file.hpp>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = plumb::fuzz::text_of(data, size);
  plumb::fuzz::refused_or_read([&] {
    const plumb::CalibrationTable table = plumb::table_from_json(text, "fuzz.json");
    const std::string written = plumb::table_to_json(table);
    std::string again;
    try {
      again = plumb::table_to_json(plumb::table_from_json(written, "written.json"));
    } catch (const plumb::DataError& e) {
      plumb::fuzz::fuzz_check(false, std::string("table_to_json wrote a table table_from_json refuses: ") + e.what());
    }
    plumb::fuzz::fuzz_check(again == written, "table_to_json: the table does not read back to the same text");
  });
  return 0;
}
