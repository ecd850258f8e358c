// Internal: starting worker threads when the system may refuse some.
#pragma once

#include <system_error>
#include <thread>
#include <vector>

namespace plumb::detail {

/// Appends up to `n` threads running make(i)() (i = 0, 1, ...) to `pool` and
/// returns how many started. std::thread throws std::system_error when the
/// system has no thread to give (EAGAIN: a memory limit, RLIMIT_NPROC); the
/// threads started so far keep working and the caller, which hands out its
/// work dynamically, runs with fewer: a run never ends in std::terminate
/// because a thread could not be made. Other exceptions propagate.
template <class Make>
unsigned start_threads(std::vector<std::thread>& pool, unsigned n, Make make) {
  unsigned started = 0;
  for (; started < n; ++started) {
    try {
      pool.emplace_back(make(started));
    } catch (const std::system_error&) {
      break;
    }
  }
  return started;
}

}  // namespace plumb::detail
