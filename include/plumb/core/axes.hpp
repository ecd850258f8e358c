// plumb/core/axes.hpp - vendors' axis labels mapped onto the tool frame
// (docs/conventions.md, "Axis mapping").
//
// A mapping says, for each of the six tool-frame channels gx, gy, gz (the
// accelerometer) and bx, by, bz (the magnetometer), which input column holds it
// and with which sign. Text form:
//
//     gx=-Ay,gy=Ax,gz=Az,bx=-My,by=Mx,bz=Mz
//
// Channels not named keep their default column (the channel's own name, e.g.
// `gx`). A mapping must be a proper rotation or reflection fix-up: each triad
// must use three distinct columns.
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace plumb {

/// Where one tool-frame channel comes from.
struct AxisSource {
  std::string column;  ///< input column name
  int sign = +1;       ///< +1 or -1
};

/// Channel order: gx, gy, gz, bx, by, bz.
struct AxisMap {
  std::array<AxisSource, 6> channel{{{"gx", 1}, {"gy", 1}, {"gz", 1}, {"bx", 1}, {"by", 1}, {"bz", 1}}};
  /// The channels the text form named (parse); the others have their default.
  std::array<bool, 6> given{};

  static constexpr std::array<std::string_view, 6> names{"gx", "gy", "gz", "bx", "by", "bz"};

  /// Parses the text form above. Throws plumb::ParameterError "axes" naming
  /// the bad item.
  static AxisMap parse(std::string_view spec);
  /// The text form of this mapping (every channel spelled out).
  std::string to_string() const;
  /// True when every channel reads its own column with sign +1.
  bool is_identity() const;
};

}  // namespace plumb
