// An input file by name; see src/io/input_file.hpp.
#include "io/input_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/inotify.h>
#include <sys/signalfd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <ios>

#include <plumb/core/error.hpp>

namespace plumb {

namespace {

constexpr std::size_t input_buffer_size = std::size_t{1} << 16;

[[noreturn]] void throw_read_error(int error_number) {
  throw std::ios_base::failure(fmt::format("read error: {}", std::strerror(error_number)));
}

}  // namespace

FdInputBuffer::FdInputBuffer(int fd, bool own, bool regular, const std::string& path, const FollowOptions& follow)
    : fd_(fd), own_(own), regular_(regular), follow_(follow), buf_(new char[input_buffer_size]) {
  setg(buf_.get(), buf_.get(), buf_.get());
  if (!follow_.follow) return;
  // The signals that end a followed input are taken from a descriptor, not
  // by a handler: they wait, blocked, until the reading looks for them, and
  // then end the input, not the program (the output is finished).
  sigset_t set;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&set, sig);
  ::pthread_sigmask(SIG_BLOCK, &set, &old_mask_);
  signal_fd_ = ::signalfd(-1, &set, SFD_CLOEXEC);
  if (regular_) {
    watch_fd_ = ::inotify_init1(IN_CLOEXEC);
    if (watch_fd_ >= 0 && ::inotify_add_watch(watch_fd_, path.c_str(), IN_MODIFY | IN_CLOSE_WRITE | IN_ATTRIB) < 0) {
      ::close(watch_fd_);
      watch_fd_ = -1;  // the file is then looked at again every 10 ms
    }
  }
}

FdInputBuffer::~FdInputBuffer() {
  if (own_ && fd_ >= 0) ::close(fd_);
  if (watch_fd_ >= 0) ::close(watch_fd_);
  if (follow_.follow) {
    if (signal_fd_ >= 0) ::close(signal_fd_);
    ::pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
  }
}

bool FdInputBuffer::wait_for_more() {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  while (true) {
    int timeout_ms = -1;
    if (follow_.until_idle_s) {
      const double left_s = *follow_.until_idle_s - std::chrono::duration<double>(clock::now() - start).count();
      if (left_s <= 0) return false;
      timeout_ms = static_cast<int>(std::ceil(std::min(left_s, 3600.0) * 1000.0));
    }
    // A regular file is always readable: its growth is watched (inotify),
    // or looked at every 10 ms when it cannot be watched.
    const int data_fd = regular_ ? watch_fd_ : fd_;
    if (regular_ && watch_fd_ < 0) timeout_ms = timeout_ms < 0 ? 10 : std::min(timeout_ms, 10);
    pollfd fds[2] = {{signal_fd_, POLLIN, 0}, {data_fd, POLLIN, 0}};
    const int n = ::poll(fds, 2, timeout_ms);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw_read_error(errno);
    }
    if (fds[0].revents & POLLIN) {
      signalfd_siginfo info;
      (void)!::read(signal_fd_, &info, sizeof info);  // taken: the signal ended the input
      return false;
    }
    if (fds[1].revents != 0) {
      if (regular_ && watch_fd_ >= 0) {
        char events[4096];
        (void)!::read(watch_fd_, events, sizeof events);
      }
      return true;
    }
    if (regular_ && watch_fd_ < 0) {
      if (follow_.until_idle_s && std::chrono::duration<double>(clock::now() - start).count() >= *follow_.until_idle_s)
        return false;
      return true;  // look again
    }
  }
}

std::size_t FdInputBuffer::read_some(char* to, std::size_t n) {
  if (ended_) return 0;
  // A followed input that is not a regular file waits in poll() too, so
  // that a signal or the idle time can end it while no byte comes.
  if (follow_.follow && !regular_ && !wait_for_more()) {
    ended_ = true;
    return 0;
  }
  while (true) {
    const ssize_t k = ::read(fd_, to, n);
    if (k > 0) return static_cast<std::size_t>(k);
    if (k < 0) {
      if (errno == EINTR) continue;
      throw_read_error(errno);
    }
    if (!follow_.follow || !regular_ || !wait_for_more()) {
      ended_ = follow_.follow;
      return 0;
    }
  }
}

FdInputBuffer::int_type FdInputBuffer::underflow() {
  if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
  const std::size_t n = read_some(buf_.get(), input_buffer_size);
  setg(buf_.get(), buf_.get(), buf_.get() + n);
  if (n == 0) return traits_type::eof();
  return traits_type::to_int_type(*gptr());
}

std::streamsize FdInputBuffer::xsgetn(char* s, std::streamsize n) {
  // What is buffered, then large requests straight into `s` (a block of
  // the threaded path is not copied twice), until `n` or the end.
  std::streamsize done = 0;
  while (done < n) {
    const std::streamsize held = egptr() - gptr();
    if (held > 0) {
      const std::streamsize k = std::min(held, n - done);
      std::memcpy(s + done, gptr(), static_cast<std::size_t>(k));
      gbump(static_cast<int>(k));
      done += k;
      continue;
    }
    const auto want = static_cast<std::size_t>(n - done);
    if (want >= input_buffer_size) {
      const std::size_t k = read_some(s + done, want);
      if (k == 0) break;
      done += static_cast<std::streamsize>(k);
    } else if (traits_type::eq_int_type(underflow(), traits_type::eof())) {
      break;
    }
  }
  return done;
}

std::streamsize FdInputBuffer::showmanyc() { return egptr() - gptr(); }

Input::Input(const std::string& path, const FollowOptions& follow) : name_(path) {
  if (path.empty()) throw DataError("''", 0, "an empty file name: name the input, or give - for standard input");
  int fd = STDIN_FILENO;
  if (path != "-") {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw DataError(path, 0, "is a directory, expected a file");
    do fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    while (fd < 0 && errno == EINTR);
    if (fd < 0) throw DataError(path, 0, "cannot open for reading");
  }
  struct stat st {};
  regular_ = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  try {
    buf_ = std::make_unique<FdInputBuffer>(fd, path != "-", regular_, path, follow);
  } catch (...) {
    if (path != "-") ::close(fd);
    throw;
  }
  in_ = std::make_unique<std::istream>(buf_.get());
}

Input::~Input() = default;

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
