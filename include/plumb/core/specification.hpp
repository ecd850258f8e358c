// plumb/core/specification.hpp - a tool's accuracy specification per
// inclination range ("toolface within 0.5 deg from 1 deg up"), and the check
// of an evaluation's positions against it: the calibration certificate's
// PASS / FAIL (docs/report.md, "The certificate").
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <plumb/core/evaluation.hpp>

namespace plumb {

enum class SpecAngle { inclination, toolface, azimuth };
/// "inclination", "toolface", "azimuth".
const char* spec_angle_name(SpecAngle angle);

/// One line of a specification: |corrected - set| of `angle` at most
/// `accuracy_deg` at every check position whose set inclination lies in
/// [from_deg, to_deg) (to_deg none: no upper end).
struct SpecItem {
  SpecAngle angle = SpecAngle::toolface;
  double accuracy_deg = 0;
  double from_deg = 0;
  std::optional<double> to_deg;
  bool operator==(const SpecItem&) const = default;
};

/// Parses items ANGLE=ACCURACY[@FROM:TO], comma separated: ANGLE is inc, tf
/// or azi; ACCURACY, FROM and TO in degrees; FROM or TO may be left out
/// ("tf=0.5@1:" from 1 deg up, "tf=2@:1" below 1 deg, "inc=0.1" at every
/// inclination). ParameterError "spec" naming the item that is not so:
/// an unknown angle, an accuracy not in (0, 180], a range not within
/// [0, 180] or empty.
std::vector<SpecItem> parse_spec(std::string_view text);

/// "toolface within 0.5 deg, inclination 1 deg and up" (inclination 0.25 to 1 deg, at every inclination).
std::string spec_item_text(const SpecItem& item);

/// An item checked against the check positions of its range.
struct SpecResult {
  SpecItem item;
  std::size_t positions = 0;  ///< check positions in the range
  double mean_deg = 0;        ///< mean |corrected - set| over them
  double max_deg = 0;         ///< largest |corrected - set| over them
  /// PASS: every position within the accuracy (max_deg <= accuracy_deg);
  /// false also when no position lies in the range (nothing shows it).
  bool pass = false;
};

/// Each item against the positions of `evaluation` corrected by its first
/// (the report's) method.
std::vector<SpecResult> check_spec(const Evaluation& evaluation, const std::vector<SpecItem>& items);

}  // namespace plumb
