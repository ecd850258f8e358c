// src/io/input_file.hpp - an input file by name: "-" is standard input; a
// directory, an empty name or a file that cannot be opened is a DataError
// naming it. It is opened once and read once, through read(2), so that a
// pipe, a FIFO, a terminal or a socket is read as it arrives (a line is
// there as soon as its bytes are); a file still being written can be
// followed. Also the bounds every reader holds to (the longest line, the
// largest file read whole) and the bounded line and whole-file readers.
#pragma once

#include <signal.h>

#include <cstddef>
#include <cstdint>
#include <istream>
#include <memory>
#include <new>
#include <optional>
#include <streambuf>
#include <string>
#include <utility>

namespace plumb {

/// How an input that reaches its end goes on: `follow` waits for more bytes
/// (a file still being written) until SIGINT, SIGTERM or SIGHUP arrives or,
/// with `until_idle_s`, until no byte came for that long; either is then the
/// input's end (the command finishes its output as at a real end).
struct FollowOptions {
  bool follow = false;
  std::optional<double> until_idle_s;  ///< seconds, > 0
};

/// A read-only stream buffer over a file descriptor: read(2) as the bytes
/// come (a line of a pipe is there as soon as it is written), retried on
/// EINTR; a read error throws (the istream then sets badbit). With
/// FollowOptions::follow, the end of the file waits for more (inotify, or a
/// poll of the descriptor that is not a file) until a signal or the idle
/// time ends it.
class FdInputBuffer final : public std::streambuf {
 public:
  /// `own`: close `fd` at destruction. `regular`: `fd` is a regular file.
  FdInputBuffer(int fd, bool own, bool regular, const std::string& path, const FollowOptions& follow);
  FdInputBuffer(const FdInputBuffer&) = delete;
  FdInputBuffer& operator=(const FdInputBuffer&) = delete;
  ~FdInputBuffer() override;  ///< closes what it owns, gives the signals back their mask

 protected:
  int_type underflow() override;
  std::streamsize xsgetn(char* s, std::streamsize n) override;
  std::streamsize showmanyc() override;

 private:
  /// One read(2) into `to` (at most `n`), waiting as FollowOptions says;
  /// 0 at the end.
  std::size_t read_some(char* to, std::size_t n);
  /// Waits for more bytes of a followed input; false when the wait ends the
  /// input (a signal, the idle time).
  bool wait_for_more();
  int fd_;
  bool own_;
  bool regular_;
  FollowOptions follow_;
  bool ended_ = false;  ///< a signal or the idle time ended a followed input
  int watch_fd_ = -1;   ///< inotify on a followed regular file
  int signal_fd_ = -1;  ///< SIGINT, SIGTERM, SIGHUP while following
  sigset_t old_mask_{};
  std::unique_ptr<char[]> buf_;
};

/// Opens `path` for reading ("-" = standard input) and keeps the stream.
class Input {
 public:
  explicit Input(const std::string& path, const FollowOptions& follow = {});
  Input(const Input&) = delete;
  Input& operator=(const Input&) = delete;
  ~Input();
  std::istream& stream() noexcept { return *in_; }
  const std::string& name() const noexcept { return name_; }
  /// True when the input is a regular file (not a pipe, FIFO, terminal,
  /// socket or device): one that is there whole before it is read.
  bool regular() const noexcept { return regular_; }

 private:
  std::string name_;
  bool regular_ = false;
  std::unique_ptr<FdInputBuffer> buf_;
  std::unique_ptr<std::istream> in_;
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
