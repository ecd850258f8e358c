// plumb/core/method.hpp - the correction methods: the one table of them that
// parsing, help texts, error messages, cross-validation and the evaluation
// follow (docs/interpolation.md, docs/model.md).
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace plumb {

/// spline: Hyman-limited makima (core/spline_surface.hpp);
/// triangulation: planes of a fixed triangulation
/// (core/triangulation.hpp); linear: linear along each row and across
/// rows (core/linear_surface.hpp); model: the absolute correction of
/// the physical residual-error model (plumb/core/residual_model.hpp,
/// docs/model.md) plus the table's gated residual after it, interpolated by
/// the spline surface.
enum class InterpolationMethod { spline, triangulation, linear, model };

/// One correction method: what the command line calls it, what it does, how
/// it is built from a table, and whether the firmware corrector has it.
struct MethodInfo {
  InterpolationMethod method;
  const char* name;         ///< its name in options, files and outputs
  const char* description;  ///< one line for help texts
  const char* built_from;   ///< what Corrector builds from the table
  bool interpolates;        ///< an interpolator of the table's dphi (false: the model's absolute correction)
  bool firmware;            ///< plumb export can carry it to the C corrector (docs/firmware.md)
};

/// Every method, in the order help texts, error messages, cross-validation
/// and the evaluation list them.
inline constexpr std::array methods{
    MethodInfo{InterpolationMethod::spline, "spline", "Hyman-limited Akima surface over the table's dphi",
               "the table's node grid", true, true},
    MethodInfo{InterpolationMethod::triangulation, "triangulation",
               "planes of a fixed triangulation of the table's nodes", "the table's node grid", true, true},
    MethodInfo{InterpolationMethod::linear, "linear", "linear along each row and across rows", "the table's node grid",
               true, false},
    MethodInfo{InterpolationMethod::model, "model",
               "the residual-error model's absolute correction plus the table's gated residual, docs/model.md",
               "the table's fitted model (fitted now when it has none) and its residual grid", false, true},
};

/// The method's entry of `methods`.
const MethodInfo& method_info(InterpolationMethod m);
/// "spline", "triangulation", "linear" or "model"; ParameterError("method") otherwise.
InterpolationMethod parse_method(std::string_view text);
const char* method_name(InterpolationMethod m);
/// The names of the methods, "spline, triangulation, linear or model" (with
/// `last` "or"), or joined by `separator` alone when `last` is empty
/// ("spline|triangulation|linear|model").
std::string method_names(std::string_view separator = ", ", std::string_view last = " or ");

}  // namespace plumb
