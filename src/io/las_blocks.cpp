#include "io/las_blocks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <plumb/core/correction_flags.hpp>
#include <plumb/core/error.hpp>
#include <plumb/io/las.hpp>
#include <plumb/io/log_columns.hpp>

#include "io/frame_compute.hpp"
#include "io/well_log_detail.hpp"

namespace plumb {

namespace {

// A block of depth steps: their value texts end to end, the values of a step
// separated by single blanks (as the LAS output writes them), where each
// value starts and each step ends, each step's line; and what the reader
// threw when it read the step after the last one. (The frame path reads
// the next step once a frame is done with, so that error comes after the
// last step's checks and its row.)
struct StepBlock {
  BlockText text;
  std::size_t curves = 0;           // values per step
  std::vector<std::size_t> starts;  // value k of step i starts at starts[i * curves + k]
  std::vector<std::size_t> ends, lines;
  std::exception_ptr reader_error;

  std::size_t size() const noexcept { return ends.size(); }
  std::string_view step(std::size_t i) const noexcept {
    const std::size_t begin = starts[i * curves];
    return text.view().substr(begin, ends[i] - begin);
  }
  std::string_view value(std::size_t i, std::size_t k) const noexcept {
    const std::size_t j = i * curves + k;
    const std::size_t end = k + 1 < curves ? starts[j + 1] - 1 : ends[i];
    return text.view().substr(starts[j], end - starts[j]);
  }
  void clear() noexcept {
    text.clear();
    starts.clear();
    ends.clear();
    lines.clear();
    reader_error = nullptr;
  }
  void add(const std::vector<std::string_view>& values, std::size_t line) {
    curves = values.size();
    std::size_t n = values.size() - 1;  // the blanks
    for (const std::string_view v : values) n += v.size();
    char* const at = text.room(n);
    const std::size_t offset = text.view().size();
    starts.resize(starts.size() + curves);
    std::size_t* start = starts.data() + starts.size() - curves;
    // A line of the values with a blank between each (as LAS writers write
    // them) is copied at once.
    const char* first = values.front().data();
    bool one_blank = static_cast<std::size_t>(values.back().data() + values.back().size() - first) == n;
    for (std::size_t k = 0; one_blank && k + 1 < values.size(); ++k)
      one_blank = values[k].data()[values[k].size()] == ' ';
    if (one_blank) {
      std::memcpy(at, first, n);
      for (std::size_t k = 0; k < curves; ++k) start[k] = offset + static_cast<std::size_t>(values[k].data() - first);
    } else {
      char* p = at;
      for (std::size_t k = 0; k < curves; ++k) {
        if (k) *p++ = ' ';
        start[k] = offset + static_cast<std::size_t>(p - at);
        std::memcpy(p, values[k].data(), values[k].size());
        p += values[k].size();
      }
    }
    text.end_at(at + n);
    ends.push_back(text.view().size());
    lines.push_back(line);
  }
  // The last step into `to` (a block of it alone), off this block.
  void move_last(StepBlock& to) {
    to.clear();
    to.curves = curves;
    const std::size_t i = size() - 1;
    const std::string_view last = step(i);
    const std::size_t begin = starts[i * curves];
    to.text.append(last);
    for (std::size_t k = 0; k < curves; ++k) to.starts.push_back(starts[i * curves + k] - begin);
    to.ends.push_back(last.size());
    to.lines.push_back(lines[i]);
    text.end_at(last.data());
    starts.resize(i * curves);
    ends.pop_back();
    lines.pop_back();
  }
  // Appends the steps of `from` (cleared).
  void take(StepBlock& from) {
    curves = from.curves;
    const std::size_t offset = text.view().size();
    text.append(from.text.view());
    for (const std::size_t v : from.starts) starts.push_back(offset + v);
    for (const std::size_t e : from.ends) ends.push_back(offset + e);
    lines.insert(lines.end(), from.lines.begin(), from.lines.end());
    from.clear();
  }
};

// The depth steps of a LasRows in blocks of about block_bytes, read by its
// LAS reader in input order (the pipeline calls next() under its input
// lock). A block ends once the step after it is read: that step starts the
// next block, and a reader error there belongs to this one (StepBlock).
class StepSource final : public BlockSource<StepBlock> {
 public:
  StepSource(LasRows& rows, std::size_t block_bytes)
      : rows_(rows), block_bytes_(std::max<std::size_t>(block_bytes, 1)) {}

  bool next(StepBlock& b) override {
    b.clear();
    if (done_) return false;
    if (carried_) {
      b.take(carry_);
      carried_ = false;
    } else if (!read(b)) {  // the first step: what the reader throws here has no step before it
      done_ = true;
      return false;
    }
    for (;;) {
      const std::size_t held = b.text.view().size();
      try {
        if (!read(b)) {
          done_ = true;
          break;
        }
      } catch (...) {
        b.reader_error = std::current_exception();
        done_ = true;
        break;
      }
      if (held >= block_bytes_) {
        b.move_last(carry_);
        carried_ = true;
        break;
      }
    }
    steps_ += b.size();
    return true;
  }
  /// The depth steps given in blocks so far.
  std::size_t steps() const noexcept { return steps_; }

 private:
  bool read(StepBlock& b) {
    std::size_t line = 0;
    if (!rows_.next_values(values_, line)) return false;
    b.add(values_, line);
    return true;
  }

  LasRows& rows_;
  std::size_t block_bytes_;
  std::vector<std::string_view> values_;
  StepBlock carry_;  // the step read after the last block
  bool carried_ = false;
  bool done_ = false;
  std::size_t steps_ = 0;
};

// The two triad blocks of a block's frames: the frames with a magnetometer
// reading and those without (no magnetometer, or a NULL magnetic value), as
// the frame path computes each frame (a block of one, with or without B).
enum : unsigned char { with_b = 0, without_b = 1, not_computed = 2 };

// A depth step's frame: which triad block it is in (not_computed: a NULL
// gravity value) and where.
struct StepFrame {
  std::size_t index = 0;
  unsigned char block = not_computed;
  bool null_input = false;  // a triad value is NULL
  bool late_zero = false;   // a step without NULL: its zero-length G is refused once its sum is checked
};

// The first frames of the input, made on the calling thread before the
// writer's header is closed: the |G| and |B| of the first `wanted` frames
// with a gravity reading, and the first write error of their rows. (The
// frame path holds its rows until the magnitudes are checked, and meets
// their write errors only then, at the last of these frames.)
struct Head {
  std::size_t wanted = 0;
  std::vector<double> g, b;
  std::exception_ptr deferred;
  bool done() const noexcept { return g.size() >= wanted; }
};

// One worker's storage, reused from block to block, on cache lines of its
// own (a push_back on one worker's vectors must not invalidate a line
// another worker is reading).
struct alignas(64) Scratch {
  std::vector<double> parsed;  // the number columns of a step as read (NaN: not a number)
  std::vector<char> is_null;   // and whether each is the NULL
  std::vector<double> values;  // and as a sum of one
  std::vector<StepFrame> frames;
  TriadBlock triads[2];
  AnglesBlock results[2];
  FlagCounts counts;  // the flags of the steps this worker wrote
};

// The words of the flags, which a LAS row does not write (its flags column
// is the number, LasRowText::put_computed): for_each_frame_text's argument.
const FlagWords& unused_flag_words() {
  static const FlagWords words("");
  return words;
}

class StepProcessor {
 public:
  StepProcessor(const LasBlockJob& job, const LasRowText& text)
      : job_(job), rows_(*job.rows), frames_(*job.frames), text_(text), scratch_(std::max(job.stream.threads, 1u)) {
    const auto& number_cols = frames_.number_columns();
    magnetic_ = frames_.has_magnetic();
    for (std::size_t k = 0; k < (magnetic_ ? 6u : 3u); ++k)
      for (std::size_t j = 0; j < number_cols.size(); ++j)
        if (number_cols[j] == frames_.triad_columns()[k]) position_[k] = j;
    // The format's columns must be the writer's (a frame of undefined values counts them).
    const double nan = std::numeric_limits<double>::quiet_NaN();
    AnglesBlock one;
    for (const OutputColumn& c : output_columns)
      if (c.value) (one.*c.value).assign(1, nan);
    one.flags.assign(1, 0);
    std::size_t columns = 0;
    for_each_frame_text(one, 0, job.format, unused_flag_words(), [&](auto&&) { ++columns; });
    if (columns != text.columns())
      throw std::logic_error("correct_las_blocks: the format's columns are not the writer's computed columns");
  }

  // The checks of a step come in the frame path's order: its values as it
  // reads them (read_step), its late checks (late_checks), its row's text
  // (write_row), then the reader's error on the step after it.
  void operator()(const StepBlock& b, unsigned worker, BlockText& out, Head* head) {
    Scratch& s = scratch_[worker];
    std::exception_ptr pending;  // a bad step: the steps before it still go through the kernel first
    read_steps(b, s, pending);
    compute(s);
    for (std::size_t i = 0; i < s.frames.size(); ++i) {
      late_checks(b, s, i);
      if (head && !head->done())
        write_held(b, s, i, out, *head);
      else
        write_row(b, s, i, out);
      s.counts.add(row_flags(s, i));
      if (i + 1 == b.size() && b.reader_error) std::rethrow_exception(b.reader_error);
    }
    if (pending) std::rethrow_exception(pending);
  }

  // Every worker's flag counts.
  FlagCounts counts() const noexcept {
    FlagCounts all;
    for (const Scratch& s : scratch_) all += s.counts;
    return all;
  }

 private:
  void read_steps(const StepBlock& b, Scratch& s, std::exception_ptr& pending) const {
    s.frames.clear();
    for (TriadBlock& t : s.triads) t.clear();
    try {
      for (std::size_t i = 0; i < b.size(); ++i) s.frames.push_back(read_step(b, i, s));
    } catch (const DataError&) {
      pending = std::current_exception();
    }
  }

  // Number column j's value of step i (LasRows::number: its message when it is none).
  double number(const StepBlock& b, std::size_t i, const Scratch& s, std::size_t j) const {
    if (!std::isnan(s.parsed[j])) return s.parsed[j];
    csv::Row row{{}, b.lines[i]};
    for (std::size_t k = 0; k < b.curves; ++k) row.fields.emplace_back(b.value(i, k));
    return rows_.number(row, frames_.number_columns()[j]);
  }

  // A step's values read as FrameReader::next reads a row into a frame of
  // one: with a NULL triad value a frame of its own (a NULL gravity value:
  // nothing to compute; a NULL magnetic one: no B), else every number column
  // parsed and the sums checked.
  StepFrame read_step(const StepBlock& b, std::size_t i, Scratch& s) const {
    const std::size_t line = b.lines[i];
    const auto& number_cols = frames_.number_columns();
    const auto& factor = frames_.triad_factors();
    const std::size_t channels = magnetic_ ? 6 : 3;
    // Each number column read once: its number, and whether it is the NULL.
    s.parsed.resize(number_cols.size());
    s.is_null.resize(number_cols.size());
    unsigned nulls = 0;  // FrameReader's mask: bits 0-5 the triad channels, bit 6 any number column
    for (std::size_t j = 0; j < number_cols.size(); ++j) {
      const std::optional<double> v = parse_las_number(b.value(i, number_cols[j]));
      s.parsed[j] = v ? *v : std::numeric_limits<double>::quiet_NaN();  // NaN: no number (a value read is finite)
      s.is_null[j] = rows_.is_null_number(v);
      if (s.is_null[j]) nulls |= 1u << 6;
    }
    for (std::size_t k = 0; k < channels; ++k)
      if (s.is_null[position_[k]]) nulls |= 1u << k;
    StepFrame f;
    double v[6] = {};
    if (nulls) {
      f.null_input = (nulls & 077u) != 0;
      if (nulls & 07u) return f;  // a NULL gravity value: nothing computed
      for (std::size_t k = 0; k < 3; ++k) v[k] = factor[k] * number(b, i, s, position_[k]);
      if (!(norm(Vec3<double>{v[0], v[1], v[2]}) > 0.0))
        rows_.fail(line, "gravity reading has zero length: no direction");
      f.block = magnetic_ && (nulls & 070u) == 0 ? with_b : without_b;
      if (f.block == with_b)
        for (std::size_t k = 3; k < 6; ++k) v[k] = factor[k] * number(b, i, s, position_[k]);
    } else {
      s.values.resize(number_cols.size());
      // As FrameReader's sum of one row: 0.0 + v (a -0 read becomes +0);
      // the first that is no number refused.
      bool numbers = true;
      for (std::size_t j = 0; j < number_cols.size(); ++j) {
        s.values[j] = 0.0 + s.parsed[j];
        numbers &= !std::isnan(s.parsed[j]);
      }
      for (std::size_t j = 0; !numbers; ++j) number(b, i, s, j);
      frames_.check_sum(line, s.values);
      for (std::size_t k = 0; k < channels; ++k) v[k] = factor[k] * s.values[position_[k]];
      f.block = magnetic_ ? with_b : without_b;
      f.late_zero = true;
    }
    TriadBlock& t = s.triads[f.block];
    f.index = t.size();
    t.gx.push_back(v[0]);
    t.gy.push_back(v[1]);
    t.gz.push_back(v[2]);
    if (f.block == with_b) {
      t.bx.push_back(v[3]);
      t.by.push_back(v[4]);
      t.bz.push_back(v[5]);
    }
    return f;
  }

  void compute(Scratch& s) const {
    for (std::size_t k = 0; k < 2; ++k) {
      if (s.triads[k].size() == 0) continue;
      compute_frames(job_.base, job_.corrector, job_.noise, job_.tf_switch_deg, job_.declination_deg, s.triads[k],
                     s.results[k]);
      if (job_.qc) apply_qc(*job_.qc, s.results[k]);
    }
  }

  // What the frame path refuses once the step's frame is made: a G of zero
  // length (of a step without NULL), a magnitude that overflows in the kernel.
  void late_checks(const StepBlock& b, const Scratch& s, std::size_t i) const {
    const StepFrame& f = s.frames[i];
    if (f.block == not_computed) return;
    const TriadBlock& t = s.triads[f.block];
    const std::size_t j = f.index;
    if (f.late_zero && !(norm(Vec3<double>{t.gx[j], t.gy[j], t.gz[j]}) > 0.0))
      rows_.fail(b.lines[i],
                 fmt::format("gravity reading ({}, {}, {}) has zero length: no direction", t.gx[j], t.gy[j], t.gz[j]));
    frames_.check_magnitudes(b.lines[i], t, s.results[f.block], j);
  }

  // The flags of step i: null_input, and the kernel's when it computed the step.
  static unsigned row_flags(const Scratch& s, std::size_t i) {
    const StepFrame& f = s.frames[i];
    const unsigned null_bit = f.null_input ? unsigned(CorrectionFlag::null_input) : 0u;
    return f.block == not_computed ? null_bit : null_bit | s.results[f.block].flags[f.index];
  }

  void write_row(const StepBlock& b, const Scratch& s, std::size_t i, BlockText& out) const {
    const StepFrame& f = s.frames[i];
    text_.append_step(out, b.step(i), b.lines[i]);
    const std::size_t columns = text_.columns();
    char* p = out.room(columns * text_.computed_room(frame_value_room) + 1);
    const unsigned flags = row_flags(s, i);
    if (f.block == not_computed) {  // every value undefined
      for (std::size_t k = 0; k < columns; ++k) p = text_.put_computed(p, k, flags, [](char* q) { return q; });
    } else {
      const AnglesBlock& r = s.results[f.block];
      std::size_t k = 0;
      for_each_frame_text(r, f.index, job_.format, unused_flag_words(),
                          [&](auto&& put) { p = text_.put_computed(p, k++, flags, put); });
    }
    *p++ = '\n';
    out.end_at(p);
  }

  // A row of the head (Head): its frame's magnitudes kept, its write error
  // deferred to the last frame of the head.
  void write_held(const StepBlock& b, const Scratch& s, std::size_t i, BlockText& out, Head& head) const {
    const StepFrame& f = s.frames[i];
    if (f.block != not_computed) {
      head.g.push_back(s.results[f.block].g_total[f.index]);
      head.b.push_back(s.results[f.block].b_total[f.index]);
    }
    if (head.done()) {  // the frame path closes its header here and writes the rows it held
      if (head.deferred) std::rethrow_exception(head.deferred);
      write_row(b, s, i, out);
      return;
    }
    try {
      write_row(b, s, i, out);
    } catch (const DataError&) {
      if (!head.deferred) head.deferred = std::current_exception();
    }
  }

  const LasBlockJob& job_;
  const LasRows& rows_;
  const FrameReader& frames_;
  const LasRowText& text_;
  std::vector<Scratch> scratch_;
  std::size_t position_[6] = {};
  bool magnetic_ = false;
};

}  // namespace

std::size_t correct_las_blocks(const LasBlockJob& job, const BlockWriter& write) {
  const LasRowText& text = streamed_las_row_text(*job.writer);
  StepSource source(*job.rows, job.stream.block_bytes);
  StepProcessor processor(job, text);
  // The head, on this thread: the caller sees its magnitudes before the
  // header is closed, and so before any row is written.
  Head head;
  head.wanted = job.sample_frames;
  StepBlock block;
  BlockText held, out;
  bool more = true;
  while (!head.done()) {
    if (!source.next(block)) {
      more = false;
      break;
    }
    out.clear();
    processor(block, 0, out, &head);
    held.append(out.view());
  }
  if (head.deferred) std::rethrow_exception(head.deferred);  // the input ended within the head
  if (job.before_rows) job.before_rows(head.g, head.b);
  job.writer->close_header();
  if (!held.view().empty()) write(held.view());
  if (more)
    process_blocks<StepBlock>(
        source, job.stream.threads,
        [&processor](const StepBlock& b, unsigned worker, BlockText& o) { processor(b, worker, o, nullptr); }, write);
  count_streamed_las_rows(*job.writer, source.steps());
  if (job.counts) *job.counts += processor.counts();
  return source.steps();
}

}  // namespace plumb
