// An output written whole or not at all; see src/io/output_file.hpp.
#include "io/output_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <vector>

#include <plumb/core/error.hpp>

namespace plumb {

namespace {

std::string reason(int error_number) { return std::strerror(error_number); }

// ------------------------------------------------ the signals

static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads the slots' state");
static_assert(std::atomic<OutputScope*>::is_always_lock_free, "the signal handler reads the scope");

// The scope whose temporary files a signal removes. A handler has no
// argument to find it by, and may only read what is lock-free: this one
// pointer, set by OutputScope::remove_on_signals() and cleared by that
// scope's destructor, is all it reads besides the scope's own fixed array.
std::atomic<OutputScope*> signal_scope{nullptr};

// The signals that remove the live temporary files: those that end a
// program by default and that a user, a terminal, a pipe or `ulimit -f`
// send to one that runs too long or writes too much.
constexpr int cleanup_signals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGXFSZ};

sigset_t cleanup_signal_set() {
  sigset_t set;
  sigemptyset(&set);
  for (int sig : cleanup_signals) sigaddset(&set, sig);
  return set;
}

}  // namespace

// Async-signal-safe: atomic loads, unlink(2), signal(2), raise(3). The
// first signal removes the files; one arriving meanwhile on another thread
// waits for the first to end the program (the cleanup runs once). Once
// OutputScope::publish() has taken the scope's `cleaning_`, a handler on
// another thread waits for the program to end by its exit status.
void OutputScope::remove_live_temps_and_reraise(int sig) {
  if (OutputScope* scope = signal_scope.load()) {
    if (scope->cleaning_.test_and_set()) {
      for (;;) ::pause();
    }
    for (std::size_t i = 0; i < max_live; ++i)
      if (scope->slots_[i].state.load() == 2) ::unlink(scope->slots_[i].path);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);  // delivered at the default action when the handler returns
}

namespace {

extern "C" void on_cleanup_signal(int sig) { OutputScope::remove_live_temps_and_reraise(sig); }

// ------------------------------------------------ the file's creation

// A temporary name beside `target` whose last component fits within
// NAME_MAX: ".NAME.tmpXXXXXXXX", NAME cut short when it is too long.
std::string temp_name(const std::filesystem::path& target, unsigned random) {
  constexpr std::size_t name_max = NAME_MAX;  // 255 on Linux, every file system plumb writes to
  const std::string suffix = fmt::format(".tmp{:08x}", random);
  std::string base = target.filename().string();
  const std::size_t room = name_max - 1 - suffix.size();
  if (base.size() > room) base.resize(room);
  const std::filesystem::path dir = target.parent_path();
  const std::string name = "." + base + suffix;
  return dir.empty() ? name : (dir / name).string();
}

std::string directory_of(const std::string& path) {
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  return dir.empty() ? std::string(".") : dir.string();
}

}  // namespace

int make_spool(const std::string& for_path, OutputScope* scope) {
  const char* env = std::getenv("TMPDIR");
  const std::string dir = env && *env ? env : "/tmp";
  int fd = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd >= 0) return fd;
  // A file system without O_TMPFILE: a named file, listed, removed at once.
  std::random_device rd;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string name = fmt::format("{}/.plumb-spool.{:08x}", dir, rd());
    const int slot = scope ? scope->list(name) : -1;
    fd = ::open(name.c_str(), O_CREAT | O_EXCL | O_RDWR | O_CLOEXEC, 0600);
    const int e = errno;
    if (fd >= 0) ::unlink(name.c_str());
    if (scope) scope->unlist(slot);
    if (fd >= 0) return fd;
    if (e != EEXIST)
      throw DataError(for_path, 0, fmt::format("cannot make a temporary file in {}: {}", dir, reason(e)));
  }
  throw DataError(for_path, 0, fmt::format("cannot make a temporary file in {}", dir));
}

namespace {

/// Writes the spool `from` (from its start) to descriptor `to`; errno of the
/// failure, 0 on success. `read_failed` tells which side failed.
int copy_spool(int from, int to, bool& read_failed) {
  read_failed = false;
  if (::lseek(from, 0, SEEK_SET) < 0) {
    read_failed = true;
    return errno;
  }
  std::vector<char> block(std::size_t(1) << 20);
  while (true) {
    const ssize_t n = ::read(from, block.data(), block.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      read_failed = true;
      return errno;
    }
    if (n == 0) return 0;
    std::size_t done = 0;
    while (done < static_cast<std::size_t>(n)) {
      const ssize_t k = ::write(to, block.data() + done, static_cast<std::size_t>(n) - done);
      if (k < 0) {
        if (errno == EINTR) continue;
        return errno;
      }
      done += static_cast<std::size_t>(k);
    }
  }
}

/// `path` with every symbolic link of its last component followed: the file
/// a link names is replaced, the link stays; a link to a name that does not
/// exist yet creates that name (std::filesystem::weakly_canonical would stop
/// at such a link and replace it).
std::string follow_links(const std::string& path) {
  namespace fs = std::filesystem;
  fs::path p(path);
  for (int depth = 0; depth < 40; ++depth) {  // 40: Linux's own limit (ELOOP)
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return p.string();
    const fs::path to = fs::read_symlink(p, ec);
    if (ec) throw DataError(path, 0, "cannot follow the symbolic link: " + ec.message());
    p = to.is_absolute() ? to : p.parent_path() / to;
  }
  throw DataError(path, 0, "cannot follow the symbolic link: too many levels of symbolic links");
}

/// The one failure message of a write to an output: `spooled` when what
/// failed is the spool in TMPDIR.
[[noreturn]] void throw_write_error(const std::string& path, int error_number, bool spooled) {
  const std::string why = error_number ? ": " + reason(error_number) : std::string();
  if (spooled) throw DataError(path, 0, "cannot write the temporary file in TMPDIR" + why);
  throw DataError(path, 0, "write error" + why);
}

/// Renames `temp_path` to `final_path`; DataError naming `path` on failure
/// (the temporary file is then still there: the caller removes it).
void rename_into_place(const std::string& temp_path, const std::string& final_path, const std::string& path) {
  if (::rename(temp_path.c_str(), final_path.c_str()) != 0)
    throw DataError(path, 0, fmt::format("cannot rename the finished output into place: {}", reason(errno)));
}

}  // namespace

// ------------------------------------------------ FdBuffer

namespace {
constexpr std::size_t fd_buffer_size = std::size_t(1) << 16;
}

FdBuffer::FdBuffer(int fd) : fd_(fd), buf_(new char[fd_buffer_size]) { setp(buf_.get(), buf_.get() + fd_buffer_size); }

FdBuffer::~FdBuffer() {
  if (fd_ >= 0) ::close(fd_);
}

bool FdBuffer::write_out(const char* data, std::size_t size) {
  if (error_) return false;
  while (size > 0) {
    const ssize_t k = ::write(fd_, data, size);
    if (k < 0) {
      if (errno == EINTR) continue;
      error_ = errno;
      return false;
    }
    data += k;
    size -= static_cast<std::size_t>(k);
  }
  return true;
}

bool FdBuffer::flush_all() {
  const auto n = static_cast<std::size_t>(pptr() - pbase());
  const bool ok = write_out(pbase(), n);
  setp(buf_.get(), buf_.get() + fd_buffer_size);
  return ok;
}

bool FdBuffer::close() {
  bool ok = flush_all();
  if (fd_ >= 0) {
    // Not retried on EINTR: on Linux the descriptor is closed regardless.
    // EBADF: standard output closed by the caller (">&-"), and nothing written to it.
    if (::close(fd_) != 0 && !error_ && errno != EBADF) error_ = errno;
    fd_ = -1;
  }
  return ok && !error_;
}

FdBuffer::int_type FdBuffer::overflow(int_type c) {
  if (!flush_all()) return traits_type::eof();
  if (!traits_type::eq_int_type(c, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

int FdBuffer::sync() { return flush_all() ? 0 : -1; }

std::streamsize FdBuffer::xsputn(const char* s, std::streamsize n) {
  if (n <= 0) return 0;  // an empty view may have no data pointer: memcpy may not see it
  const auto size = static_cast<std::size_t>(n);
  if (size <= static_cast<std::size_t>(epptr() - pptr())) {
    std::memcpy(pptr(), s, size);
    pbump(static_cast<int>(size));
    return n;
  }
  // Larger than the room left: what is buffered, then the block itself.
  if (!flush_all() || !write_out(s, size)) return 0;
  return n;
}

// ------------------------------------------------ AtomicOutput

AtomicOutput::AtomicOutput(std::string path) : AtomicOutput(std::move(path), nullptr, false) {}

AtomicOutput::AtomicOutput(std::string path, OutputScope& scope, bool live)
    : AtomicOutput(std::move(path), &scope, live) {}

AtomicOutput::AtomicOutput(std::string path, OutputScope* scope, bool live) : path_(std::move(path)), scope_(scope) {
  if (path_.empty()) throw DataError("''", 0, "an empty file name: name the output, or give - for standard output");
  int fd = -1;
  if (path_ == "-" && live) {
    // What was printed before goes first; then the rows, on a descriptor
    // of their own (closing it leaves standard output open).
    std::cout.flush();
    std::fflush(stdout);
    fd = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 0);
    if (fd < 0) throw DataError(path_, 0, fmt::format("cannot write to standard output: {}", reason(errno)));
    streamed_ = true;
  } else if (path_ == "-") {
    spooled_ = true;
    fd = make_spool(path_, scope_);
  } else {
    struct stat st {};
    const bool exists = ::stat(path_.c_str(), &st) == 0;  // through any symbolic link
    if (!exists && errno != ENOENT) throw DataError(path_, 0, fmt::format("cannot write: {}", reason(errno)));
    if (exists && S_ISDIR(st.st_mode)) throw DataError(path_, 0, "is a directory");
    if (exists && !S_ISREG(st.st_mode)) {
      // A device, a FIFO, a pipe or socket (/dev/fd/N): written in place at
      // commit(), never replaced. Its permission is checked now, so that one
      // that cannot be written fails before the work.
      if (::access(path_.c_str(), W_OK) != 0)
        throw DataError(path_, 0, fmt::format("cannot open for writing: {}", reason(errno)));
      if (live) {
        do fd = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
        while (fd < 0 && errno == EINTR);
        if (fd < 0) throw DataError(path_, 0, fmt::format("cannot open for writing: {}", reason(errno)));
        streamed_ = true;
      } else {
        spooled_ = true;
        fd = make_spool(path_, scope_);
      }
    } else {
      final_path_ = follow_links(path_);
      std::random_device rd;
      for (int attempt = 0; fd < 0; ++attempt) {
        temp_path_ = temp_name(final_path_, rd());
        const int slot = scope_ ? scope_->list(temp_path_) : -1;
        fd = ::open(temp_path_.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0666);  // the umask applies
        if (fd >= 0) {
          slot_ = slot;
          break;
        }
        const int e = errno;
        if (scope_) scope_->unlist(slot);
        temp_path_.clear();
        if (e != EEXIST || attempt > 100)
          throw DataError(path_, 0,
                          fmt::format("cannot create a file in {}: {}", directory_of(final_path_), reason(e)));
      }
      if (exists) {
        // The replacement keeps the mode and, where this process may set
        // them (root, or a group it is in), the owner and group.
        if (st.st_uid != ::geteuid() || st.st_gid != ::getegid())
          if (::fchown(fd, st.st_uid, st.st_gid) != 0) (void)::fchown(fd, static_cast<uid_t>(-1), st.st_gid);
        ::fchmod(fd, st.st_mode & 07777);  // after fchown, which may clear set-user-ID
      }
    }
  }
  buf_ = std::make_unique<FdBuffer>(fd);
  out_ = std::make_unique<std::ostream>(buf_.get());
}

void AtomicOutput::discard() noexcept {
  out_.reset();
  buf_.reset();  // closes the descriptor
  if (!temp_path_.empty()) {
    ::unlink(temp_path_.c_str());
    if (scope_) scope_->unlist(slot_);
    slot_ = -1;
    temp_path_.clear();
  }
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) discard();
}

void AtomicOutput::check_writes() const {
  if (committed_ || !buf_) return;
  if (buf_->error() || out_->bad()) throw_write_error(path_, buf_->error(), spooled_);
}

void AtomicOutput::flush() {
  if (!streamed_ || committed_) return;
  out_->flush();
  if (!buf_->flush_all() || out_->bad()) throw_write_error(path_, buf_->error(), false);
}

void AtomicOutput::commit() { finish(true); }

void AtomicOutput::commit_now() { finish(false); }

void AtomicOutput::finish(bool hold) {
  if (committed_) return;
  if (!buf_->flush_all() || out_->bad()) {
    const int e = buf_->error();
    discard();
    throw_write_error(path_, e, spooled_);
  }
  if (streamed_) {
    out_.reset();
    const bool ok = buf_->close();
    const int e = buf_->error();
    buf_.reset();
    if (!ok) throw_write_error(path_, e, false);
    committed_ = true;
    return;
  }
  if (spooled_) {
    int to = STDOUT_FILENO;
    if (path_ == "-") {
      // What was printed before (a summary) goes first.
      std::cout.flush();
      std::fflush(stdout);
    } else {
      do to = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
      while (to < 0 && errno == EINTR);
      if (to < 0) {
        const int e = errno;
        discard();
        throw DataError(path_, 0, fmt::format("cannot open for writing: {}", reason(e)));
      }
    }
    bool read_failed = false;
    int e = copy_spool(buf_->fd(), to, read_failed);
    if (to != STDOUT_FILENO && ::close(to) != 0 && e == 0) e = errno;
    discard();
    if (read_failed) throw DataError(path_, 0, fmt::format("cannot read the temporary file back: {}", reason(e)));
    if (e)
      throw DataError(path_, 0, fmt::format("write error{}: {}", path_ == "-" ? " on standard output" : "", reason(e)));
    committed_ = true;
    return;
  }
  out_.reset();
  if (!buf_->close()) {
    const int e = buf_->error();
    discard();
    throw_write_error(path_, e, false);
  }
  buf_.reset();
  if (hold && scope_ && !scope_->published_) {
    // Still listed in the scope: a signal before publish() removes it.
    scope_->held_.push_back({path_, final_path_, temp_path_, slot_});
    slot_ = -1;
    temp_path_.clear();
    committed_ = true;
    return;
  }
  try {
    rename_into_place(temp_path_, final_path_, path_);
  } catch (...) {
    discard();
    throw;
  }
  if (scope_) scope_->unlist(slot_);
  slot_ = -1;
  temp_path_.clear();
  committed_ = true;
}

// ------------------------------------------------ OutputScope

OutputScope::OutputScope() : slots_(new Slot[max_live]) {}

OutputScope::~OutputScope() {
  for (const Held& h : held_) {
    ::unlink(h.temp_path.c_str());
    unlist(h.slot);
  }
  if (handlers_installed_) {
    // The handlers there were before, once nothing is left to remove: a
    // signal from now on ends the program as it would have.
    for (std::size_t i = 0; i < std::size(cleanup_signals); ++i)
      if (replaced_[i]) ::sigaction(cleanup_signals[i], &old_actions_[i], nullptr);
    signal_scope.store(nullptr);
  }
}

int OutputScope::list(const std::string& path) noexcept {
  if (path.size() >= PATH_MAX) return -1;
  for (std::size_t k = 0; k < max_live; ++k) {
    const std::size_t i = next_slot_.fetch_add(1) % max_live;
    int expected = 0;
    if (!slots_[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(slots_[i].path, path.c_str(), path.size() + 1);
    slots_[i].state.store(2);
    return static_cast<int>(i);
  }
  return -1;
}

void OutputScope::unlist(int slot) noexcept {
  if (slot >= 0) slots_[slot].state.store(0);
}

void OutputScope::remove_on_signals() {
  OutputScope* none = nullptr;
  if (!signal_scope.compare_exchange_strong(none, this))
    throw std::logic_error("OutputScope::remove_on_signals: another scope's temporary files are removed on signals");
  static_assert(std::size(cleanup_signals) == std::size(decltype(old_actions_){}), "one saved handler per signal");
  handlers_installed_ = true;
  struct sigaction sa {};
  sa.sa_handler = on_cleanup_signal;
  sa.sa_mask = cleanup_signal_set();
  sa.sa_flags = 0;
  for (std::size_t i = 0; i < std::size(cleanup_signals); ++i) {
    struct sigaction old {};
    if (::sigaction(cleanup_signals[i], nullptr, &old) == 0 && old.sa_handler == SIG_IGN)
      continue;  // nohup, a shell's &
    if (::sigaction(cleanup_signals[i], &sa, &old_actions_[i]) == 0) replaced_[i] = true;
  }
}

void OutputScope::publish() {
  published_ = true;
  std::vector<Held> files;
  files.swap(held_);
  if (files.empty()) return;
  // From here the outcome is the exit status: a signal from now on stays
  // pending until the program ends, and is then discarded.
  const sigset_t set = cleanup_signal_set();
  ::pthread_sigmask(SIG_BLOCK, &set, nullptr);
  if (cleaning_.test_and_set()) {
    for (;;) ::pause();  // a handler on another thread removes the files and ends the program
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    try {
      rename_into_place(files[i].temp_path, files[i].final_path, files[i].path);
    } catch (...) {
      for (std::size_t k = i; k < files.size(); ++k) {
        ::unlink(files[k].temp_path.c_str());
        unlist(files[k].slot);
      }
      throw;
    }
    unlist(files[i].slot);
  }
}

// ------------------------------------------------ standard output

StandardOutput::StandardOutput() : buf_(STDOUT_FILENO), old_(std::cout.rdbuf(&buf_)) {}

StandardOutput::~StandardOutput() {
  buf_.flush_all();
  std::cout.rdbuf(old_);
}

void StandardOutput::finish() {
  const bool stream_ok = bool(std::cout);
  // close(2) reports what some file systems say only at the end (NFS, a quota).
  const bool ok = buf_.close();
  if (ok && stream_ok) return;
  const int e = buf_.error();
  throw DataError(
      "-", 0,
      e ? fmt::format("write error on standard output: {}", reason(e)) : std::string("write error on standard output"));
}

}  // namespace plumb
