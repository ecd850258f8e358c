#include "io/block_stream.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/io/csv.hpp>

#include "core/thread_start.hpp"
#include "io/input_file.hpp"
#include "io/line_scan.hpp"

namespace plumb {

void BlockText::grow(std::size_t n) {
  const std::size_t capacity = std::max(2 * capacity_, size_ + n);
  auto data = std::make_unique_for_overwrite<char[]>(capacity);
  if (size_) std::memcpy(data.get(), data_.get(), size_);
  data_ = std::move(data);
  capacity_ = capacity;
}

namespace {

// A block of whole lines in storage of its own: buf[0, used), its storage
// reused (it grows, never shrinks, so it is not cleared for every block).
struct LineBlock {
  std::string buf;
  std::size_t used = 0, first_line = 0;
};

// Cuts the input into blocks of whole lines. `carry_` holds what followed the
// last line end of the previous read.
class BlockCutter final : public BlockSource<LineBlock> {
 public:
  BlockCutter(std::istream& in, const std::string& file, std::size_t first_line, std::size_t block_bytes, bool live)
      : in_(in),
        file_(file),
        next_line_(first_line),
        block_bytes_(std::max<std::size_t>(block_bytes, 1)),
        live_(live) {}

  /// The next block, false at the end.
  bool next(LineBlock& block) override {
    std::string& buf = block.buf;
    std::size_t& used = block.used;
    used = carry_.size();
    if (buf.size() < used + block_bytes_) buf.resize(used + block_bytes_);
    carry_.copy(buf.data(), used);
    carry_.clear();
    while (!eof_) {
      if (buf.size() < used + block_bytes_) buf.resize(2 * buf.size());  // a line longer than a block reads on
      const std::size_t want = buf.size() - used;
      const std::size_t got = read(buf.data() + used, want);
      if (in_.bad()) throw DataError(file_, next_line_, "read error");
      if (live_ ? got == 0 : got < want) eof_ = true;
      const std::size_t old = used;
      used += got;
      // The carried text holds no line end: the last one is in what was just
      // read. The block ends there, the rest waits for the next one.
      const std::string_view fresh(buf.data() + old, got);
      const std::size_t last = fresh.rfind('\n');
      if (last != std::string_view::npos) {
        carry_.assign(fresh.substr(last + 1));
        used = old + last + 1;
        break;
      }
      // buf[0, used) is one line (no line end in it): at most max_line_bytes.
      if (used > max_line_bytes) throw DataError(file_, next_line_, line_too_long());
    }
    if (used == 0) return false;
    const std::string_view text(buf.data(), used);
    block.first_line = next_line_;
    next_line_ += scan::count_line_ends(text.data(), text.size());
    if (text.back() != '\n') ++next_line_;  // the input's last line, without its end
    return true;
  }
  std::size_t lines_read() const noexcept { return next_line_; }

 private:
  // Up to `want` bytes into `to`: as many as there are (a full block but at
  // the end); live, what has come, waiting only while nothing has (0: the end).
  std::size_t read(char* to, std::size_t want) {
    if (!live_) {
      in_.read(to, static_cast<std::streamsize>(want));
      return static_cast<std::size_t>(in_.gcount());
    }
    if (std::istream::traits_type::eq_int_type(in_.peek(), std::istream::traits_type::eof())) return 0;
    return static_cast<std::size_t>(in_.readsome(to, static_cast<std::streamsize>(want)));
  }
  std::istream& in_;
  const std::string& file_;
  std::size_t next_line_;
  std::size_t block_bytes_;
  bool live_;
  std::string carry_;
  bool eof_ = false;
};

// Every thread runs the same loop: take the next block from the source (one
// reader at a time, under a lock), process it, wait for its turn, write it.
// So a block is read, made and written by one thread, on one core: the copy
// of its output into the kernel (write(2)) reads memory that core has just
// written. (The first version let whoever found a block's turn write every
// block after it that was done: two threads then spent ~40 % more CPU than
// one, nearly all in the kernel's copy of text another core had formatted;
// measured in docs/performance.md.) The wait for a turn costs nothing in the
// steady state: the threads settle one write apart. A block that fails (its
// read, processing or write threw) sets the error that is rethrown, the
// first in input order; no later block is written and no new one is read.
class Pipeline {
 public:
  using Read = std::function<bool(unsigned worker)>;
  using Process = std::function<void(unsigned worker, BlockText& out)>;
  Pipeline(const Read& read, const Process& process, const BlockWriter& write)
      : read_(read), process_(process), write_(write) {}

  /// One thread's loop (`worker`: its index for the processor's scratch).
  /// Never throws: what a block throws is kept for rethrow().
  void run(unsigned worker) noexcept {
    BlockText out;  // this thread's output, its storage reused
    while (true) {
      std::size_t seq = 0;
      std::exception_ptr error;
      {
        std::lock_guard lock(input_mutex_);
        if (input_done_ || failed_.load(std::memory_order_relaxed)) return;
        try {
          if (!read_(worker)) {
            input_done_ = true;
            return;
          }
        } catch (...) {
          error = std::current_exception();
          input_done_ = true;
        }
        seq = next_read_++;
      }
      out.clear();
      if (!error) {
        try {
          process_(worker, out);
        } catch (...) {
          error = std::current_exception();
        }
      }
      std::unique_lock lock(output_mutex_);
      turn_.wait(lock, [&] { return next_write_ == seq; });
      if (!error && !failed_.load(std::memory_order_relaxed)) {
        lock.unlock();  // its turn: no other thread writes until next_write_ moves
        try {
          write_(out.view());
        } catch (...) {
          error = std::current_exception();
        }
        lock.lock();
      }
      if (error && !failed_.load(std::memory_order_relaxed)) {
        first_error_ = error;
        failed_.store(true, std::memory_order_relaxed);
      }
      ++next_write_;
      lock.unlock();
      turn_.notify_all();
    }
  }
  /// After every thread's run() has returned: the first error in input order.
  void rethrow() const {
    if (first_error_) std::rethrow_exception(first_error_);
  }

 private:
  const Read& read_;
  const Process& process_;
  const BlockWriter& write_;
  std::mutex input_mutex_;  ///< guards the source, next_read_, input_done_
  std::size_t next_read_ = 0;
  bool input_done_ = false;
  std::mutex output_mutex_;  ///< guards next_write_, first_error_
  std::condition_variable turn_;
  std::size_t next_write_ = 0;
  std::exception_ptr first_error_;
  std::atomic<bool> failed_{false};  ///< set under output_mutex_; read under either lock
};

}  // namespace

namespace detail {

void run_block_pipeline(unsigned threads, const std::function<bool(unsigned worker)>& read,
                        const std::function<void(unsigned worker, BlockText& out)>& process, const BlockWriter& write) {
  Pipeline pipeline(read, process, write);
  threads = std::max(threads, 1u);
  {
    std::vector<std::thread> helpers;
    // Fewer helpers if the system refuses some: the calling thread runs the
    // same loop, so even none is a correct (slower) run.
    detail::start_threads(helpers, threads - 1,
                          [&pipeline](unsigned w) { return [&pipeline, w] { pipeline.run(w); }; });
    pipeline.run(threads - 1);
    for (auto& t : helpers) t.join();
  }
  pipeline.rethrow();
}

}  // namespace detail

std::size_t process_blocks(std::istream& in, const std::string& file, std::size_t first_line,
                           const BlockStreamOptions& options, const BlockProcessor& process, const BlockWriter& write) {
  BlockCutter cutter(in, file, first_line, options.block_bytes, options.live);
  process_blocks<LineBlock>(
      cutter, options.threads,
      [&process](const LineBlock& b, unsigned worker, BlockText& out) {
        process(TextBlock{std::string_view(b.buf.data(), b.used), b.first_line}, worker, out);
      },
      write);
  return cutter.lines_read() - first_line;
}

}  // namespace plumb
