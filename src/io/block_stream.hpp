// src/io/block_stream.hpp - an input processed in blocks on several threads,
// the results written in input order.
//
// `plumb angles` and `plumb correct` read a samples CSV and a LAS log this
// way: each of `threads` threads (the calling thread one of them) takes the
// next block from a BlockSource (one thread at a time, under a lock: for a
// CSV the next block of about block_bytes that ends at a line end, for a LAS
// log the next depth steps), turns it into its output text (parse, compute,
// format), waits for its turn and writes it, so the outputs go out in the
// order of the blocks, and each block stays on the core that read and made
// it. The output is the same bytes for any number of threads when each
// block's output depends only on the block. Memory is bounded by one block
// and its output per thread, not by the length of the input.
//
// Written by hand on std::thread (oneTBB's parallel_pipeline does the same
// with a serial-in-order filter): one loop of a fixed shape does not call for
// a new dependency.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <functional>
#include <istream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace plumb {

struct BlockStreamOptions {
  unsigned threads = 1;  ///< workers; 1: all in the calling thread
  /// A block's size before it is cut at a line end (or after a depth
  /// step): 256 KiB, so that a block, its output text and its parsed columns
  /// stay in one core's cache (1 MiB took a tenth more CPU,
  /// docs/performance.md).
  std::size_t block_bytes = std::size_t(1) << 18;
  /// A live input (a pipe, a followed file): a block ends at the last line
  /// end of what has come, so that a line goes through as soon as it is
  /// there (a fast feed still fills blocks of block_bytes).
  bool live = false;
};

/// One block of the input: whole lines, each ended by '\n' except perhaps
/// the input's last; `first_line` is the 1-based number of its first line in
/// the whole input.
struct TextBlock {
  std::string_view text;
  std::size_t first_line = 0;
};

/// A block's output text, reused from block to block: it grows without
/// filling its new bytes (they are written at once by whoever asked for
/// room; a std::string would write zeros there first).
class BlockText {
 public:
  /// Room for at least `n` bytes after the text; the pointer is valid until
  /// the next call that grows it.
  char* room(std::size_t n) {
    if (capacity_ - size_ < n) grow(n);
    return data_.get() + size_;
  }
  /// The text now ends at `end`, in the last room().
  void end_at(const char* end) noexcept { size_ = static_cast<std::size_t>(end - data_.get()); }
  void append(std::string_view text) {
    std::memcpy(room(text.size()), text.data(), text.size());
    size_ += text.size();
  }
  void clear() noexcept { size_ = 0; }
  std::string_view view() const noexcept { return {data_.get(), size_}; }

 private:
  void grow(std::size_t n);
  std::unique_ptr<char[]> data_;
  std::size_t size_ = 0, capacity_ = 0;
};

/// Where the blocks come from. next() fills `block` with the next block of
/// the input and returns false at its end. `block` is one worker's, reused
/// from block to block (its storage grows, it need not be cleared to its
/// capacity). The pipeline calls next() under its input lock: one call at a
/// time, in input order, on the thread that then processes the block. What
/// next() throws is the run's error at that place in the input order (the
/// blocks before it are written).
template <class Block>
class BlockSource {
 public:
  virtual ~BlockSource() = default;
  virtual bool next(Block& block) = 0;
};

/// Turns a block into its output text (appended to `out`, which is empty on
/// entry). Called from several threads at once, for different blocks;
/// `worker` (0 .. threads - 1) tells which thread, for per-thread scratch.
/// What it throws is rethrown by process_blocks once the blocks before are
/// written.
template <class Block>
using BlockProcessorOf = std::function<void(const Block& block, unsigned worker, BlockText& out)>;
using BlockProcessor = BlockProcessorOf<TextBlock>;
/// Receives the outputs, in input order, one call at a time (from the
/// thread that made each one).
using BlockWriter = std::function<void(std::string_view text)>;

namespace detail {
/// The pipeline on blocks it does not see: read(worker) fills that worker's
/// block under the input lock (false at the end), process(worker, out) makes
/// its output, write(text) writes the outputs in input order. The first
/// error in input order is rethrown once every thread has stopped.
void run_block_pipeline(unsigned threads, const std::function<bool(unsigned worker)>& read,
                        const std::function<void(unsigned worker, BlockText& out)>& process, const BlockWriter& write);
}  // namespace detail

/// Reads `source` to its end on `threads` threads: each block goes through
/// `process`, and its output to `write`, in input order. When reading or
/// processing a block throws, the blocks before it are written, no later
/// one, and the exception is rethrown (the first error in input order is
/// the one that surfaces).
template <class Block>
void process_blocks(BlockSource<Block>& source, unsigned threads, const BlockProcessorOf<Block>& process,
                    const BlockWriter& write) {
  // Each worker's block on cache lines of its own: one worker filling its
  // block must not invalidate the line another worker is reading.
  struct alignas(64) Slot {
    Block block;
  };
  std::vector<Slot> slots(std::max(threads, 1u));
  detail::run_block_pipeline(
      threads, [&](unsigned w) { return source.next(slots[w].block); },
      [&](unsigned w, BlockText& out) { process(slots[w].block, w, out); }, write);
}

/// Reads `in` to its end in blocks of whole lines (TextBlock): the line
/// after the lines already read, whose number is `first_line`; `file` names
/// it in a read error (DataError). Each block goes through `process`, and its
/// output to `write`, in input order, as process_blocks above (a thrown
/// DataError of the first bad line in input order is the one that surfaces).
/// Returns the number of lines read.
std::size_t process_blocks(std::istream& in, const std::string& file, std::size_t first_line,
                           const BlockStreamOptions& options, const BlockProcessor& process, const BlockWriter& write);

}  // namespace plumb
