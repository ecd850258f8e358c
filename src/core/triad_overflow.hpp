#pragma once
// A triad whose magnitude overflows a double: the test and the one message
// every reader gives (the frame reader, the station means, the noise record).

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string>

namespace plumb::detail {

// True when |(x, y, z)| overflows a double (more than about 1.8e308); the
// sum of squares is the cheap first test. A component that is itself
// infinite (a sum) counts: std::hypot of infinities may be NaN (libstdc++).
inline bool magnitude_overflows(double x, double y, double z) {
  return !(x * x + y * y + z * z < 1e300) && !(std::hypot(x, y, z) <= std::numeric_limits<double>::max());
}

// `what` is "gravity" or "magnetometer", the names are the triad's columns.
inline std::string magnitude_overflow_message(const char* what, const std::string& x, const std::string& y,
                                              const std::string& z) {
  return fmt::format("{} reading {},{},{}: its magnitude overflows (more than 1.8e308)", what, x, y, z);
}

}  // namespace plumb::detail
