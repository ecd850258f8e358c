// Internal: how much memory this process may allocate, for checking a size
// before allocating it (a ParameterError naming the option instead of
// std::bad_alloc, or the kernel's OOM killer, half-way through a run).
#pragma once

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>

namespace plumb::detail {

/// The smaller of the machine's physical memory and the address-space limit
/// (RLIMIT_AS, `ulimit -v`); UINT64_MAX when neither is known.
inline std::uint64_t usable_memory_bytes() {
  std::uint64_t bytes = UINT64_MAX;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) bytes = std::uint64_t(pages) * std::uint64_t(page);
  rlimit as{};
  if (getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY)
    bytes = std::min<std::uint64_t>(bytes, as.rlim_cur);
  return bytes;
}

}  // namespace plumb::detail
