#include "plumb/io/row_source.hpp"

#include <fmt/format.h>

#include <plumb/core/error.hpp>

namespace plumb {

std::size_t RowSource::require(std::string_view name) const {
  if (auto i = find(name)) return *i;
  fail(header_line(), fmt::format("missing required column '{}'", name));
}

bool RowSource::is_null(const csv::Row&, std::size_t) const { return false; }

double RowSource::unit_factor(std::size_t) const { return 1.0; }

void RowSource::fail(std::size_t line, const std::string& message) const { throw DataError(file(), line, message); }

}  // namespace plumb
