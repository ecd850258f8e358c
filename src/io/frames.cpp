#include "plumb/io/frames.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include <plumb/core/error.hpp>

#include "core/median.hpp"
#include "core/triad_overflow.hpp"

namespace plumb {

using detail::magnitude_overflow_message;
using detail::magnitude_overflows;

namespace {
/// DataError at `line`: the triad in columns col[first .. first + 2] (first
/// 0: gravity, 3: magnetometer) has a magnitude that overflows.
[[noreturn]] void refuse_overflow(const RowSource& rows, std::size_t line, const std::array<std::size_t, 6>& col,
                                  std::size_t first) {
  const auto& names = rows.header();
  rows.fail(line, magnitude_overflow_message(first == 0 ? "gravity" : "magnetometer", names[col[first]],
                                             names[col[first + 1]], names[col[first + 2]]));
}
}  // namespace

FrameReader::FrameReader(RowSource& reader, const AxisMap& axes, std::size_t average, bool need_magnetic)
    : reader_(reader), average_(average) {
  if (average_ < 1) throw ParameterError("average", "the number of rows per frame must be at least 1");
  for (std::size_t k = 0; k < 3; ++k) {
    col_[k] = reader_.require(axes.channel[k].column);
    sign_[k] = axes.channel[k].sign * reader_.unit_factor(col_[k]);
  }
  int present = 0;
  for (std::size_t k = 3; k < 6; ++k)
    if (reader_.find(axes.channel[k].column)) ++present;
  if (present != 0 && present != 3) {
    for (std::size_t k = 3; k < 6; ++k)
      if (!reader_.find(axes.channel[k].column))
        reader_.fail(reader_.header_line(),
                     fmt::format("missing column '{}': the magnetometer triad is incomplete", axes.channel[k].column));
  }
  has_b_ = present == 3;
  if (need_magnetic && !has_b_)
    reader_.fail(reader_.header_line(),
                 fmt::format("missing required column '{}' (magnetometer)", axes.channel[3].column));
  if (has_b_)
    for (std::size_t k = 3; k < 6; ++k) {
      col_[k] = *reader_.find(axes.channel[k].column);
      sign_[k] = axes.channel[k].sign * reader_.unit_factor(col_[k]);
    }
  station_col_ = reader_.find("station");
  for (std::size_t k = 0; k < (has_b_ ? 6u : 3u); ++k) mean_cols_.push_back(col_[k]);
  for (std::size_t c : reader_.mean_columns())
    if (std::find(mean_cols_.begin(), mean_cols_.end(), c) == mean_cols_.end()) mean_cols_.push_back(c);
}

FrameReader::FrameReader(RowSource& reader, const AxisMap& axes, const AutoAverage& rule, bool need_magnetic)
    : FrameReader(reader, axes, rule.near_vertical, need_magnetic) {
  if (rule.inclined < 1 || rule.inclined > rule.near_vertical)
    throw ParameterError("average", "the rows per inclined frame must be between 1 and the rows near vertical");
  if (!std::isfinite(rule.switch_inc_deg)) throw ParameterError("average", "the switching inclination must be finite");
  auto_ = rule;
  average_ = rule.inclined;
}

void FrameReader::check_magnitudes(std::size_t line, const TriadBlock& triads, const AnglesBlock& results,
                                   std::size_t i) const {
  if (std::isnan(results.inc_deg[i])) refuse_overflow(reader_, line, col_, 0);
  if (triads.has_magnetic() && std::isnan(results.b_total[i]) &&
      magnitude_overflows(triads.bx[i], triads.by[i], triads.bz[i]))
    refuse_overflow(reader_, line, col_, 3);
}

void FrameReader::check_sum(std::size_t line, const std::vector<double>& sum) const {
  // The triads are mean_cols_[0..5]; a sum that overflows is refused at the
  // row that made it overflow (the row's own reading, or the frame's total).
  for (std::size_t first = 0; first < (has_b_ ? 6u : 3u); first += 3)
    if (magnitude_overflows(sign_[first] * sum[first], sign_[first + 1] * sum[first + 1],
                            sign_[first + 2] * sum[first + 2]))
      refuse_overflow(reader_, line, col_, first);
  for (std::size_t i = has_b_ ? 6u : 3u; i < sum.size(); ++i)
    if (!std::isfinite(sum[i]))
      reader_.fail(line, fmt::format("column '{}': the frame's sum of values overflows (more than 1.8e308)",
                                     reader_.header()[mean_cols_[i]]));
}

bool FrameReader::read_row() {
  have_pending_ = reader_.next(pending_);
  return have_pending_;
}

// Bits 0-5: the triad channels whose value is NULL; bit 6: a mean column's.
unsigned FrameReader::null_mask(const csv::Row& row) const {
  unsigned mask = 0;
  for (std::size_t k = 0; k < (has_b_ ? 6u : 3u); ++k)
    if (reader_.is_null(row, col_[k])) mask |= 1u << k;
  for (std::size_t c : mean_cols_)
    if (reader_.is_null(row, c)) mask |= 1u << 6;
  return mask;
}

bool FrameReader::next(Frame& frame) {
  if (!have_pending_ && !read_row()) return false;
  frame.line = pending_.line;
  frame.count = 0;
  frame.null_input = false;
  frame.has_gravity = true;
  if (const unsigned nulls = null_mask(pending_)) {
    // A row with a NULL is a frame of its own, its fields as read.
    frame.fields.swap(pending_.fields);
    frame.count = 1;
    frame.null_input = (nulls & 077u) != 0;
    frame.has_gravity = (nulls & 07u) == 0;
    csv::Row row{frame.fields, frame.line};
    const auto value = [&](std::size_t k) { return sign_[k] * reader_.number(row, col_[k]); };
    frame.G = frame.has_gravity ? Vec3<double>{value(0), value(1), value(2)} : Vec3<double>{0.0, 0.0, 0.0};
    if (frame.has_gravity && !(norm(frame.G) > 0.0))
      reader_.fail(frame.line, "gravity reading has zero length: no direction");
    if (has_b_ && frame.has_gravity && (nulls & 070u) == 0)
      frame.B = Vec3<double>{value(3), value(4), value(5)};
    else
      frame.B.reset();
    have_pending_ = false;  // the next row is read when the next frame is asked for (a live feed's frame goes now)
    return true;
  }
  std::vector<double> sum(mean_cols_.size(), 0.0);
  const std::string* station = nullptr;  // the first row's station (never an averaged column)
  std::array<double, 6> channel{};
  std::size_t target = average_;  // with AutoAverage: the inclined count until the inclination is known
  do {
    for (std::size_t i = 0; i < mean_cols_.size(); ++i) sum[i] += reader_.number(pending_, mean_cols_[i]);
    check_sum(pending_.line, sum);
    if (frame.count++ == 0) {
      // The frame keeps the first row's text; swapping instead of copying lets
      // the reader refill the frame's old strings (no copy, no allocation).
      frame.fields.swap(pending_.fields);
      if (station_col_) station = &frame.fields[*station_col_];
    }
    if (auto_ && frame.count == auto_->inclined) {
      // The gravity columns are mean_cols_[0..2]; the mean's inclination, eq. (2).
      const Vec3<double> g{sign_[0] * sum[0], sign_[1] * sum[1], sign_[2] * sum[2]};
      if (rad_to_deg(inclination_rad(g)) < auto_->switch_inc_deg) target = auto_->near_vertical;
    }
    have_pending_ = false;
    // A full frame is complete without the next row (a live feed's frame goes
    // now); a shorter one ends at the row that does not belong to it.
    if (frame.count >= target || !read_row()) break;
  } while ((!station || pending_.fields[*station_col_] == *station) && null_mask(pending_) == 0);

  const double n = static_cast<double>(frame.count);
  for (std::size_t i = 0; i < mean_cols_.size(); ++i) {
    const double mean = sum[i] / n;
    if (frame.count > 1) frame.fields[mean_cols_[i]] = csv::format_number(mean);
    for (std::size_t k = 0; k < 6; ++k)
      if (mean_cols_[i] == col_[k] && (k < 3 || has_b_)) channel[k] = sign_[k] * mean;
  }
  frame.G = {channel[0], channel[1], channel[2]};
  if (!(norm(frame.G) > 0.0))
    reader_.fail(frame.line, fmt::format("gravity reading ({}, {}, {}) has zero length: no direction", channel[0],
                                         channel[1], channel[2]));
  if (has_b_)
    frame.B = Vec3<double>{channel[3], channel[4], channel[5]};
  else
    frame.B.reset();
  return true;
}

std::vector<StationMean> read_station_means(RowSource& reader, const AxisMap& axes, bool need_magnetic,
                                            std::size_t average, const std::vector<std::string>& constant_columns,
                                            bool keep_readings) {
  const std::size_t c_station = reader.require("station");
  std::vector<std::size_t> c_const;
  for (const auto& name : constant_columns) c_const.push_back(reader.require(name));
  std::array<std::size_t, 6> col{};
  std::size_t n_channels = 3;
  for (std::size_t k = 0; k < 3; ++k) col[k] = reader.require(axes.channel[k].column);
  if (need_magnetic) {
    for (std::size_t k = 3; k < 6; ++k) col[k] = reader.require(axes.channel[k].column);
    n_channels = 6;
  }
  std::vector<StationMean> out;
  std::vector<std::array<double, 6>> sums;
  std::map<std::string, std::size_t> index;
  csv::Row row;
  while (reader.next(row)) {
    const std::string& label = row.fields[c_station];
    if (label.empty()) reader.fail(row.line, "column 'station': empty label");
    auto [it, inserted] = index.try_emplace(label, out.size());
    if (inserted) {
      StationMean m;
      m.station = label;
      m.line = row.line;
      for (std::size_t c : c_const) m.constants.push_back(row.fields[c]);
      out.push_back(std::move(m));
      sums.push_back({});
    }
    StationMean& m = out[it->second];
    for (std::size_t i = 0; i < c_const.size(); ++i)
      if (row.fields[c_const[i]] != m.constants[i])
        reader.fail(row.line, fmt::format("station '{}': column '{}' is '{}' here but '{}' on line {}; all rows of a "
                                          "station must be one position",
                                          label, constant_columns[i], row.fields[c_const[i]], m.constants[i], m.line));
    if (average > 0 && m.samples >= average) continue;
    auto& sum = sums[it->second];
    std::array<double, 6> reading{};
    for (std::size_t k = 0; k < n_channels; ++k) {
      reading[k] = axes.channel[k].sign * reader.unit_factor(col[k]) * reader.number(row, col[k]);
      sum[k] += reading[k];
    }
    // A sum that overflows (the row's own reading, or the station's total) is
    // refused at the row that made it overflow.
    for (std::size_t first = 0; first < n_channels; first += 3)
      if (magnitude_overflows(sum[first], sum[first + 1], sum[first + 2]))
        refuse_overflow(reader, row.line, col, first);
    if (keep_readings) {
      m.readings.push_back({reading[0], reading[1], reading[2]});
      m.reading_lines.push_back(row.line);
    }
    ++m.samples;
  }
  if (out.empty()) reader.fail(reader.header_line(), "header only: the file has no data rows");
  for (std::size_t i = 0; i < out.size(); ++i) {
    StationMean& m = out[i];
    if (average > 0 && m.samples < average)
      reader.fail(m.line, fmt::format("station '{}' has {} samples, fewer than the {} to average", m.station, m.samples,
                                      average));
    const double n = static_cast<double>(m.samples);
    const auto& s = sums[i];
    m.G = {s[0] / n, s[1] / n, s[2] / n};
    if (!(norm(m.G) > 0.0))
      reader.fail(m.line, fmt::format("station '{}': mean gravity reading has zero length", m.station));
    if (need_magnetic) m.B = Vec3<double>{s[3] / n, s[4] / n, s[5] / n};
  }
  return out;
}

std::optional<double> median_station_step(RowSource& reader) {
  const auto ct = reader.find("t");
  const auto cs = reader.find("station");
  if (!ct || !cs) return std::nullopt;
  std::map<std::string, double> last;
  std::vector<double> steps;
  csv::Row row;
  while (reader.next(row)) {
    const double t = reader.number(row, *ct);
    auto [it, fresh] = last.try_emplace(row.fields[*cs], t);
    if (!fresh) {
      steps.push_back(t - it->second);
      it->second = t;
    }
  }
  if (steps.empty()) return std::nullopt;
  return median(steps);
}

}  // namespace plumb
