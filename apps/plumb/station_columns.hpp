// apps/plumb/station_columns.hpp - the computed columns that `angles` and
// `correct` append to every row (docs/conventions.md, "The three angles"):
//   inc_deg, tf_deg, azi_deg, gtotal, btotal, dip_deg
// An undefined value (no toolface at vertical, no magnetometer) is an empty
// field, and the row's `flags` column says why (docs/conventions.md,
// "Undefined values").
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "plumb/angles.hpp"
#include "plumb/axes.hpp"
#include "plumb/csv.hpp"

namespace plumb::cli {

inline const std::vector<std::string> station_column_names{"inc_deg", "tf_deg", "azi_deg",
                                                           "gtotal",  "btotal", "dip_deg"};

/// Appends the six computed fields of `s` to `fields`.
void append_station_fields(std::vector<std::string>& fields, const StationAngles<double>& s);

/// Flag words of StationFlag bits joined by '|', or "ok" when none is set.
std::string station_flag_words(unsigned flags);

/// Copies the input's leading comment lines, then notes a non-identity axis
/// mapping, at the top of an output (nothing of the input's header is lost).
void write_preamble(std::ostream& out, const csv::Reader& reader, const AxisMap& axes);

/// Degrees text of an optional angle in radians (empty when absent).
std::string degrees_field(const std::optional<double>& rad);

}  // namespace plumb::cli
