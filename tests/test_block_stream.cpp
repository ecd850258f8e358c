// process_blocks (src/io/block_stream.hpp) against the plain line-by-line
// reading of the same text (std::getline): every line given once, in order,
// with its own number, whatever the block size and the number of threads;
// errors surface in input order, with the output of the blocks before.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <sstream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <vector>

#include <plumb/core/error.hpp>

#include "io/block_stream.hpp"
#include "io/line_scan.hpp"  // src/: the block path's scans

namespace plumb {
namespace {

// The reference: each line of `text` as "NUMBER:LINE\n", by std::getline.
std::string numbered_by_getline(const std::string& text, std::size_t first_line) {
  std::istringstream in(text);
  std::string out, line;
  for (std::size_t n = first_line; std::getline(in, line); ++n) out += fmt::format("{}:{}\n", n, line);
  return out;
}

// The processor under test: the same numbering, from the block's own first line.
void number_lines(const TextBlock& b, unsigned /*worker*/, BlockText& out) {
  std::size_t n = b.first_line;
  std::size_t pos = 0;
  while (pos < b.text.size()) {
    std::size_t end = b.text.find('\n', pos);
    if (end == std::string_view::npos) end = b.text.size();
    out.append(fmt::format("{}:{}\n", n++, b.text.substr(pos, end - pos)));
    pos = end + 1;
  }
}

std::string run(const std::string& text, std::size_t first_line, unsigned threads, std::size_t block_bytes,
                std::size_t* lines = nullptr, std::size_t* blocks = nullptr) {
  std::istringstream in(text);
  std::string out;
  std::size_t n_blocks = 0;
  const std::size_t n =
      process_blocks(in, "in.csv", first_line, {threads, block_bytes}, number_lines, [&](std::string_view t) {
        out += t;
        ++n_blocks;
      });
  if (lines) *lines = n;
  if (blocks) *blocks = n_blocks;
  return out;
}

std::string random_text(std::mt19937_64& rng, std::size_t n_lines, std::size_t max_len, bool final_newline) {
  std::uniform_int_distribution<std::size_t> len(0, max_len);
  std::uniform_int_distribution<int> ch('a', 'z');
  std::string text;
  for (std::size_t i = 0; i < n_lines; ++i) {
    const std::size_t l = len(rng);
    for (std::size_t k = 0; k < l; ++k) text += static_cast<char>(ch(rng));
    if (i + 1 < n_lines || final_newline) text += '\n';
  }
  return text;
}

TEST(BlockStream, EveryLineOnceInOrderForAnyBlockSizeAndThreads) {
  std::mt19937_64 rng(7);
  for (const bool final_newline : {true, false}) {
    const std::string text = random_text(rng, 3000, 120, final_newline);
    const std::string want = numbered_by_getline(text, 5);
    for (const std::size_t block :
         {std::size_t(1), std::size_t(7), std::size_t(64), std::size_t(4096), std::size_t(1) << 20}) {
      for (const unsigned threads : {1u, 2u, 3u, 8u}) {
        SCOPED_TRACE(fmt::format("block {} threads {} final newline {}", block, threads, final_newline));
        std::size_t lines = 0, blocks = 0;
        EXPECT_EQ(run(text, 5, threads, block, &lines, &blocks), want);
        EXPECT_EQ(lines, 3000u);
        if (block == 4096) EXPECT_GT(blocks, 20u) << "the input must span many blocks";
      }
    }
  }
}

TEST(BlockStream, LinesLongerThanABlockStayWhole) {
  std::mt19937_64 rng(11);
  const std::string text = random_text(rng, 50, 20000, true) + std::string(100000, 'x') + "\nend";
  for (const unsigned threads : {1u, 2u}) EXPECT_EQ(run(text, 1, threads, 1000), numbered_by_getline(text, 1));
}

TEST(BlockStream, EmptyInputGivesNoBlock) {
  std::size_t lines = 1, blocks = 1;
  EXPECT_EQ(run("", 3, 2, 64, &lines, &blocks), "");
  EXPECT_EQ(lines, 0u);
  EXPECT_EQ(blocks, 0u);
  EXPECT_EQ(run("\n", 3, 2, 64, &lines), "3:\n");
  EXPECT_EQ(lines, 1u);
}

// A processor that fails on every block holding a line whose text is "bad".
void fail_on_bad(const TextBlock& b, unsigned worker, BlockText& out) {
  std::size_t n = b.first_line;
  std::size_t pos = 0;
  while (pos < b.text.size()) {
    std::size_t end = b.text.find('\n', pos);
    if (end == std::string_view::npos) end = b.text.size();
    if (b.text.substr(pos, end - pos) == "bad") throw DataError("in.csv", n, "bad line");
    ++n;
    pos = end + 1;
  }
  number_lines(b, worker, out);
}

TEST(BlockStream, TheFirstBadLineInInputOrderIsTheErrorAndNothingAfterItIsWritten) {
  std::string text;
  for (int i = 1; i <= 20000; ++i) text += (i == 12345 || i == 17000) ? "bad\n" : fmt::format("row {}\n", i);
  for (const unsigned threads : {1u, 2u, 4u}) {
    std::istringstream in(text);
    std::string out;
    try {
      process_blocks(in, "in.csv", 1, {threads, 512}, fail_on_bad, [&](std::string_view t) { out += t; });
      ADD_FAILURE() << "no error";
    } catch (const DataError& e) {
      EXPECT_EQ(e.line(), 12345u) << threads;
    }
    // What was written: whole blocks, every one before the bad line's.
    const std::string want = numbered_by_getline(text, 1);
    ASSERT_LE(out.size(), want.size());
    EXPECT_EQ(want.compare(0, out.size(), out), 0) << "a prefix of the whole output";
    EXPECT_EQ(out.find("12345:"), std::string::npos);
    EXPECT_GT(out.size(), want.find("12000:")) << "the blocks before the error are written (512-byte blocks)";
  }
}

// A stream buffer that fails (throws) after `good` bytes: istream::read sets badbit.
class FailingBuffer : public std::streambuf {
 public:
  explicit FailingBuffer(std::string text, std::size_t good) : text_(std::move(text)), good_(good) {}

 private:
  int_type underflow() override {
    if (pos_ >= good_) throw std::runtime_error("device error");
    const std::size_t n = std::min<std::size_t>(64, good_ - pos_);
    setg(text_.data() + pos_, text_.data() + pos_, text_.data() + pos_ + n);
    pos_ += n;
    return traits_type::to_int_type(text_[pos_ - n]);
  }
  std::string text_;
  std::size_t good_, pos_ = 0;
};

TEST(BlockStream, AReadErrorIsADataErrorNamingTheFile) {
  std::string text;
  for (int i = 0; i < 1000; ++i) text += "0123456789\n";
  for (const unsigned threads : {1u, 2u}) {
    FailingBuffer buf(text, 5000);
    std::istream in(&buf);
    try {
      process_blocks(in, "log.csv", 1, {threads, 1024}, number_lines, [](std::string_view) {});
      ADD_FAILURE() << "no error";
    } catch (const DataError& e) {
      EXPECT_EQ(e.file(), "log.csv");
      EXPECT_NE(std::string(e.what()).find("read error"), std::string::npos) << e.what();
    }
  }
}

TEST(BlockStream, AWriterErrorStopsTheRun) {
  std::string text;
  for (int i = 0; i < 5000; ++i) text += "line\n";
  std::istringstream in(text);
  std::size_t writes = 0;
  EXPECT_THROW(process_blocks(in, "in.csv", 1, {2, 256}, number_lines,
                              [&](std::string_view) {
                                if (++writes == 3) throw DataError("out.csv", 0, "write error");
                              }),
               DataError);
  EXPECT_EQ(writes, 3u);
}

// The scans of the block path (src/io/line_scan.hpp) against the same found
// byte by byte: each line's end, commas and whether it is plain, over
// random lines of digits, commas and the bytes that make a line not plain,
// at every offset of a text (the last lines end within 16 bytes of it).
TEST(LineScan, LinesCommasAndPlainAsByteByByte) {
  std::mt19937_64 rng(2);
  const std::string alphabet = "0123456789.,,,-e\r\n\n \t\"#\x01\x7f\x80\xff$";
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1), len(0, 80);
  for (int round = 0; round < 300; ++round) {
    std::string text;
    const std::size_t n = len(rng) * 4;
    for (std::size_t i = 0; i < n; ++i) text += alphabet[pick(rng)];
    std::size_t pos = 0;
    while (pos < text.size()) {
      std::size_t commas[8];
      const scan::Line got = scan::scan_line(text.data(), text.size(), pos, commas, 8);
      std::size_t end = text.find('\n', pos);
      const std::size_t next = end == std::string::npos ? text.size() : end + 1;
      if (end == std::string::npos) end = text.size();
      std::string_view line(text.data() + pos, end - pos);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      bool plain = true;
      std::vector<std::size_t> want;
      for (std::size_t i = 0; i < line.size(); ++i) {
        const auto c = static_cast<unsigned char>(line[i]);
        if (c == ',') want.push_back(i);
        if (c < 0x24 || c > 0x7f) plain = false;
      }
      ASSERT_EQ(got.next, next) << pos;
      ASSERT_EQ(got.length, line.size()) << pos;
      ASSERT_EQ(got.plain, plain) << pos << ": '" << line << "'";
      ASSERT_EQ(got.commas, want.size()) << pos;
      for (std::size_t k = 0; k < std::min<std::size_t>(8, want.size()); ++k) ASSERT_EQ(commas[k], want[k]);
      pos = next;
    }
    for (std::size_t from = 0; from <= text.size(); from += 7)
      ASSERT_EQ(scan::count_line_ends(text.data() + from, text.size() - from),
                std::size_t(std::count(text.begin() + std::ptrdiff_t(from), text.end(), '\n')));
  }
  // More than 255 rounds of 16 bytes (the counter of a byte lane).
  std::string many(100000, '\n');
  for (std::size_t i = 0; i < many.size(); i += 3) many[i] = 'x';
  EXPECT_EQ(scan::count_line_ends(many.data(), many.size()), std::size_t(std::count(many.begin(), many.end(), '\n')));
}

}  // namespace
}  // namespace plumb
