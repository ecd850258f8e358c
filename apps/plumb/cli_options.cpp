#include "cli_options.hpp"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cstdint>
#include <vector>

#include "plumb/csv.hpp"
#include "plumb/error.hpp"

namespace plumb::cli {

Vec3<double> parse_triple(const std::string& option, const std::string& text) {
  const auto fields = csv::split_line(text);
  if (!fields || fields->size() != 3)
    throw UsageError(fmt::format("{}: expected three comma-separated numbers, got '{}'", option, text));
  double v[3];
  for (int i = 0; i < 3; ++i) {
    const auto x = csv::parse_number((*fields)[i]);
    if (!x) throw UsageError(fmt::format("{}: '{}' is not a finite number", option, (*fields)[i]));
    v[i] = *x;
  }
  return {v[0], v[1], v[2]};
}

CLI::Validator whole_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || ec != std::errc() || ptr != end)
          return fmt::format("expected a whole number >= 0, got '{}'", text);
        return {};
      },
      "");
}

CalibrationTable load_table(const std::string& path) { return read_table_file(path); }

}  // namespace plumb::cli
