// Uses the installed library: toolface of a known reading, and a CSV number.
#include <cmath>
#include <cstdio>

#include <plumb/core/angles.hpp>
#include <plumb/core/version.hpp>
#include <plumb/io/csv.hpp>

int main() {
  const auto tf = plumb::toolface_rad(plumb::Vec3<double>{1.0, 0.0, 1.0});  // atan2(1, 0) = 90 deg
  const auto v = plumb::csv::parse_number("0.25");
  if (!tf || std::abs(plumb::rad_to_deg(*tf) - 90.0) > 1e-12 || !v || *v != 0.25) return 1;
  std::printf("plumb %s ok\n", plumb::version_string);
  return 0;
}
