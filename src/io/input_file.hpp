// src/io/input_file.hpp - an input file by name: "-" is standard input; a
// directory, an empty name or a file that cannot be opened is a DataError
// naming it. Also the bounds every reader holds to (the longest line, the
// largest file read whole) and the bounded line and whole-file readers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <istream>
#include <memory>
#include <new>
#include <string>
#include <utility>

namespace plumb {

/// Opens `path` for reading ("-" = standard input) and keeps the stream.
class Input {
 public:
  explicit Input(const std::string& path);
  Input(const Input&) = delete;
  Input& operator=(const Input&) = delete;
  std::istream& stream() noexcept { return *in_; }
  const std::string& name() const noexcept { return name_; }

 private:
  std::string name_;
  std::unique_ptr<std::istream> owned_;
  std::istream* in_ = nullptr;
};

/// Memory ran out while `file()` was read or worked on: a std::bad_alloc
/// that names the input, for a message that names it (main: "plumb: error:
/// big.csv: out of memory ...").
class InputOutOfMemory : public std::bad_alloc {
 public:
  explicit InputOutOfMemory(std::string file) : file_(std::move(file)) {}
  const std::string& file() const noexcept { return file_; }

 private:
  std::string file_;
};

/// work(), a std::bad_alloc it throws rethrown as InputOutOfMemory naming
/// `file`. One that already names an input (a reader's inside `work`) goes
/// on unchanged: the innermost name, the most precise. An empty `file` (no
/// input), or no memory left for the name's copy, leaves it unnamed.
template <class Work>
decltype(auto) naming_input_on_bad_alloc(const std::string& file, Work&& work) {
  try {
    return std::forward<Work>(work)();
  } catch (const InputOutOfMemory&) {
    throw;
  } catch (const std::bad_alloc&) {
    if (file.empty()) throw;
    throw InputOutOfMemory(file);  // a std::bad_alloc of its own when the copy fails: unnamed
  }
}

/// The longest line any reader takes (CSV, LAS, the stand file): 64 MiB. A
/// longer one (an endless stream without line ends, /dev/zero) is a
/// DataError at its line, found before more than this much is held.
inline constexpr std::size_t max_line_bytes = std::size_t{64} << 20;
/// The largest document read whole (a table, NOISE.json, a sensor or model
/// file; a UTF-16 LAS file): 256 MiB.
inline constexpr std::size_t max_document_bytes = std::size_t{256} << 20;

/// "line longer than 64 MiB, the most a line may hold": the one message of
/// every reader for a line over max_line_bytes.
std::string line_too_long();

/// One line of `in` without its '\n' into `line`; false at the end of the
/// input. A line longer than `max_bytes` stops the reading there: `line`
/// then holds more than `max_bytes` bytes (the caller refuses it), never the
/// rest of an endless line.
bool read_line_bounded(std::istream& in, std::string& line, std::size_t max_bytes = max_line_bytes);

/// The whole content of `path` ("-" = standard input); DataError when it
/// cannot be read, when it is larger than `max_bytes`, or when a line in it is
/// longer than `max_line` (line and file named); InputOutOfMemory naming it
/// when memory runs out while it is read.
std::string read_whole(const std::string& path, std::size_t max_bytes = max_document_bytes,
                       std::size_t max_line = SIZE_MAX);
/// The same for a stream already open, named `path` in messages.
std::string read_whole(std::istream& in, const std::string& path, std::size_t max_bytes = max_document_bytes,
                       std::size_t max_line = SIZE_MAX);

}  // namespace plumb
