// The correction methods' table; see plumb/core/method.hpp.
#include "plumb/core/method.hpp"

#include <fmt/format.h>

#include <plumb/core/error.hpp>

namespace plumb {

const MethodInfo& method_info(InterpolationMethod m) {
  for (const MethodInfo& info : methods)
    if (info.method == m) return info;
  return methods.front();  // unreachable: every enumerator has its entry
}

std::string method_names(std::string_view separator, std::string_view last) {
  std::string out;
  for (std::size_t k = 0; k < methods.size(); ++k) {
    if (k > 0) out += (k + 1 == methods.size() && !last.empty()) ? last : separator;
    out += methods[k].name;
  }
  return out;
}

InterpolationMethod parse_method(std::string_view text) {
  for (const MethodInfo& info : methods)
    if (text == info.name) return info.method;
  throw ParameterError("method", fmt::format("the interpolation method must be {}, got '{}'", method_names(), text));
}

const char* method_name(InterpolationMethod m) { return method_info(m).name; }

}  // namespace plumb
