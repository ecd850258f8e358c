// plumb/io/shots_file.hpp - the shots of a base calibration (docs/base.md,
// docs/formats.md "Shots"): a CSV or LAS file with the six channels gx..bz
// (any units, mapped by an AxisMap), an optional `group` column (shots with
// the same group share one tool-axis direction at different rolls; empty: a
// free shot) and an optional `shot` column that names shots in messages.
// Other columns are ignored.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <plumb/core/axes.hpp>
#include <plumb/core/base_fit.hpp>
#include <plumb/io/well_log.hpp>

namespace plumb {

/// Reads the shots of `text` (the whole input, named `file`): CSV or LAS by
/// `format`, else by the file's name, else by its first line that is not
/// blank or a comment. A shot without a `shot` column is named by its
/// 1-based row number. DataError (file, line) for a missing channel, a value
/// that is not a finite number or a LAS NULL in a channel, a repeated shot
/// name, or no shot.
std::vector<BaseShot> read_base_shots(const std::string& text, const std::string& file, const AxisMap& axes,
                                      std::optional<LogFormat> format);

}  // namespace plumb
