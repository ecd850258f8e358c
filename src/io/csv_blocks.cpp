#include "io/csv_blocks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include <plumb/core/error.hpp>

#include "core/ascii_text.hpp"
#include "io/frame_compute.hpp"
#include "io/line_scan.hpp"

namespace plumb {

namespace {

// A data row of the block: where its text is, its line, and whether the
// text can be copied as it is (no quote, blank, carriage return or '#': the
// fields need no quoting and no trimming).
struct RowRef {
  std::size_t begin = 0, length = 0, line = 0;
  bool raw = false;
};

// One worker's storage, reused from block to block. Aligned to a cache line
// (64 bytes): the workers' vectors sit side by side, and a push_back on one
// worker's must not invalidate the line another worker is reading.
struct alignas(64) Scratch {
  std::vector<RowRef> rows;
  TriadBlock triads;
  AnglesBlock results;
  std::vector<std::string_view> fields;
  std::vector<std::size_t> commas;  // a line's commas (scan::scan_line)
  std::vector<std::string> owned;   // the fields of a line with quotes
  std::string line;                 // the output fields of a line that is not copied as it is
  std::vector<double> values;       // the number columns of a row
  FlagCounts counts;                // the flags of the rows this worker wrote
};

class BlockJob {
 public:
  explicit BlockJob(const CsvBlockJob& job) : job_(job), scratch_(std::max(job.stream.threads, 1u)) {
    const auto& number_cols = job.frames->number_columns();
    const bool magnetic = job.frames->has_magnetic();
    for (std::size_t k = 0; k < (magnetic ? 6u : 3u); ++k)
      for (std::size_t j = 0; j < number_cols.size(); ++j)
        if (number_cols[j] == job.frames->triad_columns()[k]) position_[k] = j;
    magnetic_ = magnetic;
  }

  void operator()(const TextBlock& block, unsigned worker, BlockText& out) {
    Scratch& s = scratch_[worker];
    std::exception_ptr pending;  // a bad row: the rows before it still go through the kernel first
    read_rows(block, s, pending);
    compute_frames(job_.base, job_.corrector, job_.noise, job_.tf_switch_deg, job_.declination_deg, s.triads,
                   s.results);
    if (job_.qc) apply_qc(*job_.qc, s.results);
    for (std::size_t i = 0; i < s.rows.size(); ++i)
      job_.frames->check_magnitudes(s.rows[i].line, s.triads, s.results, i);
    if (pending) std::rethrow_exception(pending);
    write_rows(block, s, out);
    for (std::size_t i = 0; i < s.rows.size(); ++i) s.counts.add(s.results.flags[i]);
    rows_ += s.rows.size();
  }

  std::size_t rows() const noexcept { return rows_; }
  // Every worker's flag counts.
  FlagCounts counts() const noexcept {
    FlagCounts all;
    for (const Scratch& s : scratch_) all += s.counts;
    return all;
  }

 private:
  // The fields of `line` into s.fields, in one pass: split at the commas,
  // and whether the line holds a quote (then csv::split_fields reads it), or
  // a blank, carriage return or '#' (the fields are trimmed, as
  // csv::split_line trims them, and quoted on output). Returns true when the
  // line can be copied as it is (raw).
  bool split(std::string_view line, std::size_t line_no, Scratch& s) const {
    bool quoted = false, raw = true;
    s.fields.clear();
    std::size_t start = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (c == ',') {
        s.fields.push_back(line.substr(start, i - start));
        start = i + 1;
      }
      quoted |= c == '"';
      raw &= c != '"' && c != ' ' && c != '\t' && c != '\r' && c != '#';
    }
    s.fields.push_back(line.substr(start));
    if (quoted) {
      if (!csv::split_fields(line, s.owned)) job_.reader->fail_quotes(line_no);
      s.fields.assign(s.owned.begin(), s.owned.end());
    } else if (!raw) {
      for (auto& f : s.fields) f = ascii::trim_blanks(f);
    }
    return raw;
  }

  void read_rows(const TextBlock& block, Scratch& s, std::exception_ptr& pending) const {
    s.rows.clear();
    s.triads.clear();
    const std::string_view text = block.text;
    const auto& number_cols = job_.frames->number_columns();
    const auto& factor = job_.frames->triad_factors();
    const std::size_t n_fields = job_.reader->header().size();
    std::size_t line_no = block.first_line;
    std::size_t pos = 0;
    // A line's commas: one more than a row of the header's fields has tells a
    // line with too many.
    const auto commas_kept = static_cast<unsigned>(n_fields);
    s.commas.resize(n_fields);
    try {
      for (; pos < text.size(); ++line_no) {
        const scan::Line l = scan::scan_line(text.data(), text.size(), pos, s.commas.data(), commas_kept);
        const std::string_view line = text.substr(pos, l.length);
        pos = l.next;
        bool raw = true;
        if (l.plain && l.commas + 1 == n_fields) {  // the fields are the text between the commas
          if (line.empty()) continue;
          s.fields.resize(n_fields);  // a line split by split() may have left another count
          std::size_t start = 0;
          for (std::size_t f = 0; f + 1 < n_fields; ++f) {
            s.fields[f] = line.substr(start, s.commas[f] - start);
            start = s.commas[f] + 1;
          }
          s.fields[n_fields - 1] = line.substr(start);
        } else {
          if (csv::is_comment_or_blank_line(line)) continue;
          raw = split(line, line_no, s);
        }
        if (s.fields.size() != n_fields)
          job_.reader->fail_field_count(line_no, s.fields.size(),
                                        s.fields.size() > n_fields ? s.fields[n_fields] : std::string_view());
        s.values.resize(number_cols.size());
        for (std::size_t j = 0; j < number_cols.size(); ++j) {
          const auto v = csv::parse_number(s.fields[number_cols[j]]);
          if (!v) {  // the reader's own message
            csv::Row row{std::vector<std::string>(s.fields.begin(), s.fields.end()), line_no};
            job_.reader->number(row, number_cols[j]);
          }
          // As FrameReader's mean of one row: 0.0 + v (a -0 read becomes +0).
          s.values[j] = 0.0 + *v;
        }
        const double g[3] = {factor[0] * s.values[position_[0]], factor[1] * s.values[position_[1]],
                             factor[2] * s.values[position_[2]]};
        if (!(norm(Vec3<double>{g[0], g[1], g[2]}) > 0.0))
          job_.reader->fail(
              line_no, fmt::format("gravity reading ({}, {}, {}) has zero length: no direction", g[0], g[1], g[2]));
        s.triads.gx.push_back(g[0]);
        s.triads.gy.push_back(g[1]);
        s.triads.gz.push_back(g[2]);
        if (magnetic_) {
          s.triads.bx.push_back(factor[3] * s.values[position_[3]]);
          s.triads.by.push_back(factor[4] * s.values[position_[4]]);
          s.triads.bz.push_back(factor[5] * s.values[position_[5]]);
        }
        s.rows.push_back({std::size_t(line.data() - text.data()), line.size(), line_no, raw});
      }
    } catch (const DataError&) {
      pending = std::current_exception();
    }
  }

  // Each row's text is written straight into `out` (no string per field),
  // in room for the row's most.
  void write_rows(const TextBlock& block, Scratch& s, BlockText& out) const {
    const std::size_t room = frame_csv_room(*job_.words) + 1;
    for (std::size_t i = 0; i < s.rows.size(); ++i) {
      const RowRef& r = s.rows[i];
      std::string_view line = block.text.substr(r.begin, r.length);
      if (!r.raw) {  // the fields as csv::quote writes them
        split(line, r.line, s);
        s.line.clear();
        for (std::size_t f = 0; f < s.fields.size(); ++f) {
          if (f) s.line += ',';
          csv::append_field(s.line, s.fields[f]);
        }
        line = s.line;
      }
      char* p = out.room(line.size() + room);
      std::memcpy(p, line.data(), line.size());
      p = write_frame_csv(p + line.size(), s.results, i, job_.format, *job_.words);
      *p++ = '\n';
      out.end_at(p);
    }
  }

  const CsvBlockJob& job_;
  std::vector<Scratch> scratch_;
  std::atomic<std::size_t> rows_{0};
  std::size_t position_[6] = {};
  bool magnetic_ = false;
};

}  // namespace

std::size_t correct_csv_blocks(std::istream& in, const CsvBlockJob& job, const BlockWriter& write) {
  BlockJob processor(job);
  const BlockProcessor process = [&](const TextBlock& block, unsigned worker, BlockText& out) {
    processor(block, worker, out);
  };
  process_blocks(in, job.reader->file(), job.reader->header_line() + 1, job.stream, process, write);
  if (job.counts) *job.counts += processor.counts();
  return processor.rows();
}

}  // namespace plumb
