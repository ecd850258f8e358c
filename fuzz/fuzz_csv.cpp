// fuzz/fuzz_csv.cpp - the samples CSV reader (plumb/io/csv.hpp csv::Reader) and
// the readers built on it: frames (plumb/io/frames.hpp FrameReader, as angles and
// correct read a log), a stand file (read_stand_positions, as calibrate reads
// it), a station file (read_station_means) and a stationary record
// (read_stationary_csv, as noise reads it). The input is the file.
#include <sstream>
#include <string>

#include <plumb/core/calibration_table.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/noise.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/frames.hpp>
#include <plumb/io/noise_file.hpp>
#include <plumb/io/stand_file.hpp>

#include "fuzz_check.hpp"

namespace {

void rows_and_numbers(const std::string& text) {
  std::istringstream in(text);
  plumb::csv::Reader reader(in, "fuzz.csv");
  plumb::csv::Row row;
  while (reader.next(row)) {
    plumb::fuzz::fuzz_check(row.fields.size() == reader.header().size(), "a row with a field count not the header's");
    for (std::size_t c = 0; c < row.fields.size(); ++c) {
      try {
        (void)reader.number(row, c);
      } catch (const plumb::DataError&) {
      }
    }
  }
}

void frames(const std::string& text, std::size_t average, bool need_magnetic) {
  std::istringstream in(text);
  plumb::csv::Reader reader(in, "fuzz.csv");
  plumb::FrameReader frames(reader, plumb::AxisMap{}, average, need_magnetic);
  plumb::Frame f;
  while (frames.next(f)) plumb::fuzz::fuzz_check(f.count >= 1 && f.count <= average, "a frame of a bad row count");
}

void auto_frames(const std::string& text) {
  std::istringstream in(text);
  plumb::csv::Reader reader(in, "fuzz.csv");
  plumb::AutoAverage rule;
  rule.near_vertical = 4;
  rule.inclined = 2;
  plumb::FrameReader frames(reader, plumb::AxisMap{}, rule);
  plumb::Frame f;
  while (frames.next(f)) {
  }
}

void stand(const std::string& text) {
  std::istringstream in(text);
  (void)plumb::read_stand_positions(in, "fuzz.csv", 0);
}

void stations(const std::string& text) {
  std::istringstream in(text);
  plumb::csv::Reader reader(in, "fuzz.csv");
  (void)plumb::read_station_means(reader, plumb::AxisMap{}, false, 2, {"tilt"});
}

void stationary(const std::string& text) {
  std::istringstream in(text);
  (void)plumb::read_stationary_csv(in, "fuzz.csv");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = plumb::fuzz::text_of(data, size);
  plumb::fuzz::refused_or_read([&] { rows_and_numbers(text); });
  plumb::fuzz::refused_or_read([&] { frames(text, 1, false); });
  plumb::fuzz::refused_or_read([&] { frames(text, 3, true); });
  plumb::fuzz::refused_or_read([&] { auto_frames(text); });
  plumb::fuzz::refused_or_read([&] { stand(text); });
  plumb::fuzz::refused_or_read([&] { stations(text); });
  plumb::fuzz::refused_or_read([&] { stationary(text); });
  return 0;
}
