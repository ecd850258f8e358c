// src/io/block_stream.hpp - a text stream processed in blocks of whole lines
// on several threads, the results written in input order.
//
// `plumb angles` and `plumb correct` read a samples CSV this way: each of
// `threads` threads (the calling thread one of them) takes the next block of
// about block_bytes that ends at a line end, turns it into its output text
// (parse, compute, format), waits for its turn and writes it, so the outputs
// go out in the order of the blocks, and each block stays on the core that
// read and made it. The output is the same bytes for any number of threads:
// each block's output depends only on its own text and first line number.
// Memory is bounded by one block and its output per thread, not by the
// length of the input.
//
// Written by hand on std::thread (oneTBB's parallel_pipeline does the same
// with a serial-in-order filter): one loop of a fixed shape does not call for
// a new dependency.
#pragma once

#include <cstddef>
#include <cstring>
#include <functional>
#include <istream>
#include <memory>
#include <string>
#include <string_view>

namespace plumb {

struct BlockStreamOptions {
  unsigned threads = 1;  ///< workers; 1: all in the calling thread
  /// A block's size before it is cut at a line end: 256 KiB, so that a
  /// block, its output text and its parsed columns stay in one core's cache
  /// (1 MiB took a tenth more CPU, docs/performance.md).
  std::size_t block_bytes = std::size_t(1) << 18;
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

/// Turns a block into its output text (appended to `out`, which is empty on
/// entry). Called from several threads at once, for different blocks;
/// `worker` (0 .. threads - 1) tells which thread, for per-thread scratch.
/// What it throws is rethrown by process_blocks once the blocks before are
/// written.
using BlockProcessor = std::function<void(const TextBlock& block, unsigned worker, BlockText& out)>;
/// Receives the outputs, in input order, one call at a time (from the
/// thread that made each one).
using BlockWriter = std::function<void(std::string_view text)>;

/// Reads `in` to its end: the line after the lines already read, whose number
/// is `first_line`; `file` names it in a read error (DataError). Each block
/// goes through `process`, and its output to `write`, in input order. When
/// `process` throws for a block, the blocks before it are written, no later
/// one, and the exception is rethrown (a thrown DataError of the first bad
/// line in input order is the one that surfaces). Returns the number of lines
/// read.
std::size_t process_blocks(std::istream& in, const std::string& file, std::size_t first_line,
                           const BlockStreamOptions& options, const BlockProcessor& process, const BlockWriter& write);

}  // namespace plumb
