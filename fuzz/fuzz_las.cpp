// fuzz/fuzz_las.cpp - the LAS reader (plumb/io/las.hpp): read_las, the streaming
// LasReader under LasRows with the curve and unit resolution and FrameReader
// (as angles and correct read a LAS log, plumb/io/well_log.hpp), and write_las:
// a file that was read is written as LAS 2.0, which must read back with the
// same curves and depth steps. The input is the file.
#include <memory>
#include <sstream>
#include <string>

#include <plumb/core/error.hpp>
#include <plumb/io/frames.hpp>
#include <plumb/io/las.hpp>
#include <plumb/io/well_log.hpp>

#include "fuzz_check.hpp"

namespace {

void whole_and_back(const std::string& text) {
  std::istringstream in(text);
  const plumb::LasFile las = plumb::read_las(in, "fuzz.las");
  for (std::size_t c = 0; c < las.curves.size(); ++c) {
    try {
      (void)las.numbers(c);
    } catch (const plumb::DataError&) {
    }
  }
  std::ostringstream out;
  plumb::write_las(out, las, {});
  std::istringstream again(out.str());
  plumb::LasFile back;
  try {
    back = plumb::read_las(again, "written.las");
  } catch (const plumb::DataError& e) {
    plumb::fuzz::fuzz_check(false, std::string("write_las wrote a file read_las refuses: ") + e.what());
  }
  plumb::fuzz::fuzz_check(back.curves.size() == las.curves.size(), "write_las: the curves do not read back");
  plumb::fuzz::fuzz_check(back.rows() == las.rows(), "write_las: the depth steps do not read back");
}

void frames(const std::string& text) {
  plumb::LasRows rows(std::make_unique<std::istringstream>(text), "fuzz.las");
  const plumb::AxisMap axes = plumb::resolve_las_curves(rows, plumb::AxisMap{});
  (void)rows.set_triads(axes);
  plumb::FrameReader frames(rows, axes, 2);
  plumb::Frame f;
  while (frames.next(f)) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = plumb::fuzz::text_of(data, size);
  plumb::fuzz::refused_or_read([&] { whole_and_back(text); });
  plumb::fuzz::refused_or_read([&] { frames(text); });
  return 0;
}
