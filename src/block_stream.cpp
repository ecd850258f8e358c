#include "plumb/block_stream.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "line_scan.hpp"
#include "plumb/csv.hpp"
#include "plumb/error.hpp"
#include "plumb/input_file.hpp"
#include "thread_start.hpp"

namespace plumb {

void BlockText::grow(std::size_t n) {
  const std::size_t capacity = std::max(2 * capacity_, size_ + n);
  auto data = std::make_unique_for_overwrite<char[]>(capacity);
  if (size_) std::memcpy(data.get(), data_.get(), size_);
  data_ = std::move(data);
  capacity_ = capacity;
}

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
      // buf[0, used) is one line (no line end in it): at most max_line_bytes.
      if (used > max_line_bytes) throw DataError(file_, next_line_, line_too_long());
    }
    if (used == 0) return false;
    const std::string_view text(buf.data(), used);
    first_line = next_line_;
    next_line_ += scan::count_line_ends(text.data(), text.size());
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
  std::string in;
  BlockText out;
  std::size_t used = 0;  ///< the block: in[0, used)
  std::size_t first_line = 0;
  std::size_t seq = 0;     ///< the block's place in the input
  bool processed = false;  ///< its output made (or its error caught)
  bool done = false;       ///< written, or skipped after an error
  std::exception_ptr error;
};

// `workers` threads take slots from the queue in input order and process
// them; the reading thread helps (work_one) while it has no free slot, so
// that N threads are busy, not N + 1. Whoever finishes the block whose turn
// it is writes it, then every following block already processed: the output
// goes out in input order from the core that made it, and no thread waits
// for its turn. After a failed block (its processing or its write threw) no
// later block is written.
class Pool {
 public:
  Pool(unsigned workers, std::size_t slots, const BlockProcessor& process, const BlockWriter& write)
      : process_(process), write_(write), ring_(slots, nullptr) {
    // Fewer workers if the system refuses some: the reading thread works on
    // whatever is queued, so even none is a correct (slower) run.
    detail::start_threads(workers_, workers, [this](unsigned w) { return [this, w] { run(w); }; });
  }
  ~Pool() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    work_ready_.notify_all();
    for (auto& t : workers_) t.join();
  }
  /// Queues block `seq` in `s` (its text read; its state set here, under
  /// the lock: a thread may look at a recycled slot through ring_).
  void submit(Slot* s, std::size_t seq) {
    {
      std::lock_guard lock(mutex_);
      s->seq = seq;
      s->processed = s->done = false;
      s->error = nullptr;
      ring_[seq % ring_.size()] = s;
      queue_.push_back(s);
    }
    work_ready_.notify_one();
  }
  /// Processes one queued block on the calling thread (as `worker`); false
  /// when none is queued.
  bool work_one(unsigned worker) {
    Slot* s = nullptr;
    {
      std::lock_guard lock(mutex_);
      if (queue_.empty() || stop_) return false;
      s = queue_.front();
      queue_.pop_front();
    }
    process_and_write(s, worker);
    return true;
  }
  bool done(const Slot* s) {
    std::lock_guard lock(mutex_);
    return s->done;
  }
  void wait(const Slot* s) {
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
      process_and_write(s, worker);
    }
  }

  void process_and_write(Slot* s, unsigned worker) {
    try {
      process_(TextBlock{std::string_view(s->in.data(), s->used), s->first_line}, worker, s->out);
    } catch (...) {
      s->error = std::current_exception();
    }
    std::unique_lock lock(mutex_);
    s->processed = true;
    // Not its turn: the thread writing the block before it writes it too.
    for (Slot* cur = s; cur && cur->seq == next_write_ && cur->processed && !cur->done;) {
      if (!failed_ && !cur->error) {
        lock.unlock();  // only the thread that found the turn writes
        try {
          write_(cur->out.view());
        } catch (...) {
          cur->error = std::current_exception();
        }
        lock.lock();
      }
      if (cur->error) failed_ = true;
      cur->done = true;
      ++next_write_;
      cur = ring_[next_write_ % ring_.size()];
    }
    lock.unlock();
    slot_done_.notify_all();
  }

  const BlockProcessor& process_;
  const BlockWriter& write_;
  std::mutex mutex_;
  std::condition_variable work_ready_, slot_done_;
  std::deque<Slot*> queue_;
  std::vector<Slot*> ring_;  ///< the slot of block seq at seq % size, while in flight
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
      write(s.out.view());
    }
    return cutter.lines_read() - first_line;
  }
  // Slots in flight: each thread busy with one and one waiting for it, plus
  // the one being read.
  const std::size_t n_slots = 2 * std::size_t(options.threads) + 1;
  std::vector<Slot> slots(n_slots);
  std::deque<Slot*> in_flight;  // in input order
  std::vector<Slot*> free_slots;
  for (auto& s : slots) free_slots.push_back(&s);
  const unsigned helper = options.threads - 1;  // the reading thread's worker index
  Pool pool(options.threads - 1, n_slots, process, write);
  // The oldest block once it is written (or skipped): its slot is free
  // again; its error, the first in input order, is rethrown (the pool's
  // destructor stops the workers; no later block is written). Until then the
  // reading thread works on the queued blocks.
  const auto retire_oldest = [&] {
    Slot* s = in_flight.front();
    while (!pool.done(s) && pool.work_one(helper)) {
    }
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
    in_flight.push_back(s);
    pool.submit(s, seq++);
  }
  while (!in_flight.empty()) retire_oldest();
  return cutter.lines_read() - first_line;
}

}  // namespace plumb
