#include "plumb/core/error.hpp"

#include <fmt/format.h>

#include <utility>

#include "core/text_escape.hpp"

namespace plumb {

namespace {
std::string format_location(const std::string& file, std::size_t line, const std::string& message) {
  // A file name is shown as one line (a newline in it would break the
  // message in two).
  const std::string name = file.empty() ? std::string("-") : one_line(file);
  // So is the message: a NUL from the input (a JSON string "a\u0000b")
  // would cut what() short, a newline break it.
  const std::string what = one_line(message);
  return line > 0 ? fmt::format("{}:{}: {}", name, line, what) : fmt::format("{}: {}", name, what);
}
}  // namespace

DataError::DataError(std::string file, std::size_t line, const std::string& message)
    : std::runtime_error(format_location(file, line, message)),
      file_(std::move(file)),
      line_(line),
      message_(message) {}

ParameterError::ParameterError(std::string parameter, const std::string& message)
    : UsageError(message), parameter_(std::move(parameter)) {}

}  // namespace plumb
