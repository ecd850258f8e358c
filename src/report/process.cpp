// Running another program; see src/report/process.hpp.
#include "report/process.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace plumb {

ProcessError::ProcessError(const std::string& program, int error_number, const std::string& message)
    : DataError(program, 0, message), error_number_(error_number) {}

namespace {

class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  Fd(Fd&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  Fd& operator=(Fd&& other) noexcept {
    if (this != &other) {
      close();
      fd_ = other.fd_;
      other.fd_ = -1;
    }
    return *this;
  }
  ~Fd() { close(); }
  int get() const { return fd_; }
  bool open() const { return fd_ >= 0; }
  void close() {
    if (fd_ >= 0) ::close(fd_);  // not retried on EINTR: on Linux the descriptor is closed regardless
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

struct Pipe {
  Fd read, write;
};

/// A pipe whose ends are close-on-exec: only the child they are given to (by
/// dup2 onto its standard streams) keeps them across exec.
Pipe make_pipe(const std::string& program) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    const int e = errno;
    throw ProcessError(program, e, fmt::format("cannot create a pipe: {}", std::strerror(e)));
  }
  return Pipe{Fd(fds[0]), Fd(fds[1])};
}

// Blocks SIGPIPE in this thread while writing to a child that may have died
// (the write then fails with EPIPE instead of killing plumb), discards a
// SIGPIPE raised meanwhile, and restores the mask afterwards.
class SigpipeGuard {
 public:
  SigpipeGuard() {
    sigset_t pipe_set;
    sigemptyset(&pipe_set);
    sigaddset(&pipe_set, SIGPIPE);
    sigset_t pending;
    sigemptyset(&pending);
    sigpending(&pending);
    was_pending_ = sigismember(&pending, SIGPIPE) == 1;
    pthread_sigmask(SIG_BLOCK, &pipe_set, &old_);
  }
  ~SigpipeGuard() {
    if (!was_pending_) {
      sigset_t pipe_set;
      sigemptyset(&pipe_set);
      sigaddset(&pipe_set, SIGPIPE);
      const timespec zero{0, 0};
      while (sigtimedwait(&pipe_set, nullptr, &zero) > 0) {
      }
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  SigpipeGuard(const SigpipeGuard&) = delete;
  SigpipeGuard& operator=(const SigpipeGuard&) = delete;

 private:
  sigset_t old_{};
  bool was_pending_ = false;
};

/// The started child: wait() reaps it; leaving by an exception kills it and
/// reaps it, so that no zombie is left behind.
class Child {
 public:
  explicit Child(pid_t pid) : pid_(pid) {}
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      wait();
    }
  }
  int wait() {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    return status;
  }

 private:
  pid_t pid_;
};

/// SIGINT, SIGTERM and SIGHUP (those not ignored) while a child runs: held
/// back from this process and taken from a descriptor in the poll loop, so
/// that the child gets the signal too (forward()) and ends before this
/// process does: a child never outlives the program that started it (the
/// demo's step would go on writing its files). The destructor gives the
/// signals their mask back and raises the one taken, which then ends this
/// process as it would have (its handlers remove its temporary files).
class SignalForward {
 public:
  SignalForward() {
    sigemptyset(&set_);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;  // nohup: stays ignored
      sigaddset(&set_, sig);
    }
    ::pthread_sigmask(SIG_BLOCK, &set_, &old_);
    fd_ = Fd(::signalfd(-1, &set_, SFD_CLOEXEC | SFD_NONBLOCK));
  }
  ~SignalForward() {
    take();
    ::pthread_sigmask(SIG_SETMASK, &old_, nullptr);
    if (taken_) ::raise(taken_);
  }
  SignalForward(const SignalForward&) = delete;
  SignalForward& operator=(const SignalForward&) = delete;
  int fd() const { return fd_.get(); }
  /// A signal that arrived, passed on to `child`.
  void forward(pid_t child) {
    if (take() && child > 0) ::kill(child, taken_);
  }

 private:
  // Reads a pending signal (the first one is kept); true when one came now.
  bool take() {
    if (!fd_.open()) return false;
    signalfd_siginfo info{};
    bool got = false;
    while (::read(fd_.get(), &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
      if (!taken_) taken_ = static_cast<int>(info.ssi_signo);
      got = true;
    }
    return got;
  }
  sigset_t set_{}, old_{};
  Fd fd_;
  int taken_ = 0;
};

/// The spawn attributes and file actions, destroyed on every way out.
struct SpawnSetup {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  SpawnSetup() {
    posix_spawn_file_actions_init(&actions);
    posix_spawnattr_init(&attr);
  }
  ~SpawnSetup() {
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
  }
  SpawnSetup(const SpawnSetup&) = delete;
  SpawnSetup& operator=(const SpawnSetup&) = delete;
};

}  // namespace

ProcessResult run_process(const std::vector<std::string>& argv, std::string_view input) {
  if (argv.empty()) throw std::invalid_argument("run_process: no program given");
  const std::string& program = argv[0];
  Pipe in = make_pipe(program), out = make_pipe(program), err = make_pipe(program);
  SignalForward signals;  // from before the start: a signal then is the child's too

  pid_t pid = 0;
  {
    SpawnSetup s;
    posix_spawn_file_actions_adddup2(&s.actions, in.read.get(), STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&s.actions, out.write.get(), STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&s.actions, err.write.get(), STDERR_FILENO);
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGPIPE);
    posix_spawnattr_setsigmask(&s.attr, &none);
    posix_spawnattr_setsigdefault(&s.attr, &defaults);
    posix_spawnattr_setflags(&s.attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const int rc = posix_spawnp(&pid, args[0], &s.actions, &s.attr, args.data(), environ);
    if (rc == ENOENT) throw ProcessError(program, rc, "not found");
    if (rc != 0) throw ProcessError(program, rc, fmt::format("cannot run: {}", std::strerror(rc)));
  }
  Child child(pid);
  in.read.close();
  out.write.close();
  err.write.close();

  ProcessResult result;
  {
    SigpipeGuard guard;
    ::fcntl(in.write.get(), F_SETFL, ::fcntl(in.write.get(), F_GETFL) | O_NONBLOCK);
    std::size_t written = 0;
    if (input.empty()) in.write.close();
    std::vector<char> buffer(65536);  // on the heap: plumb runs in a 100 KiB stack (docs/cli.md)
    while (out.read.open() || err.read.open()) {
      std::array<pollfd, 4> fds{};
      nfds_t n = 0;
      auto add = [&](const Fd& fd, short events) {
        if (fd.open()) fds[n++] = pollfd{fd.get(), events, 0};
      };
      if (signals.fd() >= 0) fds[n++] = pollfd{signals.fd(), POLLIN, 0};
      add(in.write, POLLOUT);
      add(out.read, POLLIN);
      add(err.read, POLLIN);
      if (::poll(fds.data(), n, -1) < 0) {
        if (errno == EINTR) continue;
        const int e = errno;
        throw ProcessError(program, e, fmt::format("cannot wait for its output: {}", std::strerror(e)));
      }
      for (nfds_t i = 0; i < n; ++i) {
        if (fds[i].revents == 0) continue;
        if (fds[i].fd == signals.fd()) {
          signals.forward(pid);  // the child ends, closes its output, and this loop ends
        } else if (fds[i].fd == in.write.get()) {
          const ssize_t k = ::write(in.write.get(), input.data() + written, input.size() - written);
          if (k > 0) written += static_cast<std::size_t>(k);
          // EPIPE (the child closed its input) or another failure: it reads no more.
          if ((k < 0 && errno != EAGAIN && errno != EINTR) || written == input.size()) in.write.close();
        } else {
          const bool is_out = fds[i].fd == out.read.get();
          Fd& fd = is_out ? out.read : err.read;
          const ssize_t k = ::read(fd.get(), buffer.data(), buffer.size());
          if (k > 0) {
            (is_out ? result.out : result.err).append(buffer.data(), static_cast<std::size_t>(k));
          } else if (k == 0) {
            fd.close();
          } else if (errno != EAGAIN && errno != EINTR) {
            const int e = errno;
            throw ProcessError(program, e, fmt::format("cannot read its output: {}", std::strerror(e)));
          }
        }
      }
    }
    in.write.close();
  }
  const int status = child.wait();
  signals.forward(-1);  // one that came at the very end: raised once the child is gone
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return result;
}

}  // namespace plumb
