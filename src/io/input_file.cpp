// An input file by name; see src/io/input_file.hpp.
#include "io/input_file.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include <plumb/core/error.hpp>

namespace plumb {

Input::Input(const std::string& path) : name_(path) {
  if (path.empty()) throw DataError("''", 0, "an empty file name: name the input, or give - for standard input");
  if (path == "-") {
    in_ = &std::cin;
    return;
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw DataError(path, 0, "is a directory, expected a file");
  auto file = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*file) throw DataError(path, 0, "cannot open for reading");
  owned_ = std::move(file);
  in_ = owned_.get();
}

std::string line_too_long() {
  return fmt::format("line longer than {} MiB, the most a line may hold", max_line_bytes >> 20);
}

bool read_line_bounded(std::istream& in, std::string& line, std::size_t max_bytes) {
  // istream::getline into a buffer, chunk by chunk: std::getline would hold
  // an endless line whole.
  line.clear();
  // A small chunk on the stack (plumb runs in a 100 KiB stack, docs/cli.md);
  // a longer line takes more rounds, each appended.
  char chunk[1 << 12];
  while (true) {
    in.getline(chunk, sizeof chunk);
    const auto n = static_cast<std::size_t>(in.gcount());
    if (!in.fail()) {  // a line end (extracted, counted in n), or the input's end after n bytes
      line.append(chunk, in.eof() ? n : n - 1);
      return true;
    }
    if (in.bad()) return false;
    if (!in.eof() && n == sizeof chunk - 1) {  // the chunk is full: the line goes on
      line.append(chunk, n);
      in.clear(in.rdstate() & ~std::ios::failbit);
      if (line.size() > max_bytes) return true;
      continue;
    }
    return !line.empty();  // the input's end, nothing more read
  }
}

namespace {

std::string read_all(std::istream& stream, const std::string& path, std::size_t max_bytes, std::size_t max_line) {
  std::string text;
  std::size_t line_start = 0, line = 1;
  constexpr std::size_t chunk = std::size_t{1} << 16;  // read into the string itself, not the stack
  while (stream) {
    const std::size_t old = text.size();
    text.resize(old + chunk);
    stream.read(text.data() + old, static_cast<std::streamsize>(chunk));
    const auto n = static_cast<std::size_t>(stream.gcount());
    text.resize(old + n);
    if (text.size() > max_bytes)
      throw DataError(path, 0, fmt::format("larger than {} MiB, the most a file read whole may hold", max_bytes >> 20));
    if (max_line != SIZE_MAX) {
      for (std::size_t i = old; i < text.size(); ++i)
        if (text[i] == '\n') {
          if (i - line_start > max_line) throw DataError(path, line, line_too_long());
          ++line;
          line_start = i + 1;
        }
      if (text.size() - line_start > max_line) throw DataError(path, line, line_too_long());
    }
  }
  if (stream.bad()) throw DataError(path, 0, "read error");
  return text;
}

}  // namespace

std::string read_whole(const std::string& path, std::size_t max_bytes, std::size_t max_line) {
  Input in(path);
  return read_whole(in.stream(), path, max_bytes, max_line);
}

std::string read_whole(std::istream& stream, const std::string& path, std::size_t max_bytes, std::size_t max_line) {
  return naming_input_on_bad_alloc(path, [&] { return read_all(stream, path, max_bytes, max_line); });
}

}  // namespace plumb
