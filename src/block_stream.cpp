#include "plumb/block_stream.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "plumb/error.hpp"

namespace plumb {

namespace {

// Cuts the input into blocks of whole lines. `carry_` holds what followed the
// last line end of the previous read.
class BlockCutter {
 public:
  BlockCutter(std::istream& in, const std::string& file, std::size_t first_line, std::size_t block_bytes)
      : in_(in), file_(file), next_line_(first_line), block_bytes_(std::max<std::size_t>(block_bytes, 1)) {}

  /// The next block into buf[0, used) (buf's storage reused: it grows,
  /// never shrinks, so it is not cleared for every block), false at the end.
  bool next(std::string& buf, std::size_t& used, std::size_t& first_line) {
    used = carry_.size();
    if (buf.size() < used + block_bytes_) buf.resize(used + block_bytes_);
    carry_.copy(buf.data(), used);
    carry_.clear();
    while (!eof_) {
      if (buf.size() < used + block_bytes_) buf.resize(2 * buf.size());  // a line longer than a block reads on
      const std::size_t want = buf.size() - used;
      in_.read(buf.data() + used, static_cast<std::streamsize>(want));
      const auto got = static_cast<std::size_t>(in_.gcount());
      if (in_.bad()) throw DataError(file_, next_line_, "read error");
      if (got < want) eof_ = true;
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
    }
    if (used == 0) return false;
    const std::string_view text(buf.data(), used);
    first_line = next_line_;
    next_line_ += static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
    if (text.back() != '\n') ++next_line_;  // the input's last line, without its end
    return true;
  }
  std::size_t lines_read() const noexcept { return next_line_; }

 private:
  std::istream& in_;
  const std::string& file_;
  std::size_t next_line_;
  std::size_t block_bytes_;
  std::string carry_;
  bool eof_ = false;
};

struct Slot {
  std::string in, out;
  std::size_t used = 0;  ///< the block: in[0, used)
  std::size_t first_line = 0;
  std::size_t seq = 0;  ///< the block's place in the input
  bool done = false;    ///< processed, and written or skipped
  std::exception_ptr error;
};

// The workers take slots from `queue` in order, process them, and write
// each one's output themselves when its turn comes (the block that comes
// first in the input is written first): the output is written from the core
// that made it, and the reading thread only reads. After a failed block
// (its processing or its write threw) no later block is written.
class Pool {
 public:
  Pool(unsigned threads, const BlockProcessor& process, const BlockWriter& write) : process_(process), write_(write) {
    for (unsigned w = 0; w < threads; ++w) workers_.emplace_back([this, w] { run(w); });
  }
  ~Pool() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    work_ready_.notify_all();
    turn_.notify_all();
    for (auto& t : workers_) t.join();
  }
  void submit(Slot* s) {
    {
      std::lock_guard lock(mutex_);
      queue_.push_back(s);
    }
    work_ready_.notify_one();
  }
  void wait(Slot* s) {
    std::unique_lock lock(mutex_);
    slot_done_.wait(lock, [s] { return s->done; });
  }

 private:
  void run(unsigned worker) {
    while (true) {
      Slot* s = nullptr;
      {
        std::unique_lock lock(mutex_);
        work_ready_.wait(lock, [this] { return stop_ || !queue_.empty(); });
        if (stop_) return;  // the end, or an error: what is queued is not needed
        s = queue_.front();
        queue_.pop_front();
      }
      try {
        process_(TextBlock{std::string_view(s->in.data(), s->used), s->first_line}, worker, s->out);
      } catch (...) {
        s->error = std::current_exception();
      }
      std::unique_lock lock(mutex_);
      // The block before this one is taken (blocks are taken in order) and
      // will be written or skipped: the turn comes.
      turn_.wait(lock, [this, s] { return stop_ || next_write_ == s->seq; });
      if (stop_) return;
      if (!failed_ && !s->error) {
        lock.unlock();  // only the block whose turn it is writes
        try {
          write_(s->out);
        } catch (...) {
          s->error = std::current_exception();
        }
        lock.lock();
      }
      if (s->error) failed_ = true;
      ++next_write_;
      s->done = true;
      lock.unlock();
      turn_.notify_all();
      slot_done_.notify_all();
    }
  }
  const BlockProcessor& process_;
  const BlockWriter& write_;
  std::mutex mutex_;
  std::condition_variable work_ready_, slot_done_, turn_;
  std::deque<Slot*> queue_;
  std::size_t next_write_ = 0;
  bool failed_ = false;
  bool stop_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace

std::size_t process_blocks(std::istream& in, const std::string& file, std::size_t first_line,
                           const BlockStreamOptions& options, const BlockProcessor& process, const BlockWriter& write) {
  BlockCutter cutter(in, file, first_line, options.block_bytes);
  if (options.threads <= 1) {
    Slot s;
    while (cutter.next(s.in, s.used, s.first_line)) {
      s.out.clear();
      process(TextBlock{std::string_view(s.in.data(), s.used), s.first_line}, 0, s.out);
      write(s.out);
    }
    return cutter.lines_read() - first_line;
  }
  // Slots in flight: each worker busy with one and one waiting for it, plus
  // the one being read.
  const std::size_t n_slots = 2 * std::size_t(options.threads) + 1;
  std::vector<Slot> slots(n_slots);
  std::deque<Slot*> in_flight;  // in input order
  std::vector<Slot*> free_slots;
  for (auto& s : slots) free_slots.push_back(&s);
  Pool pool(options.threads, process, write);
  // The oldest block once it is written (or skipped): its slot is free
  // again; its error, the first in input order, is rethrown (the pool's
  // destructor stops the workers; no later block is written).
  const auto retire_oldest = [&] {
    Slot* s = in_flight.front();
    pool.wait(s);
    in_flight.pop_front();
    if (s->error) std::rethrow_exception(s->error);
    free_slots.push_back(s);
  };
  std::size_t seq = 0;
  while (true) {
    if (free_slots.empty()) retire_oldest();
    Slot* s = free_slots.back();
    if (!cutter.next(s->in, s->used, s->first_line)) break;
    free_slots.pop_back();
    s->out.clear();
    s->done = false;
    s->error = nullptr;
    s->seq = seq++;
    in_flight.push_back(s);
    pool.submit(s);
  }
  while (!in_flight.empty()) retire_oldest();
  return cutter.lines_read() - first_line;
}

}  // namespace plumb
