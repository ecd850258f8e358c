// Internal: reading plumb's JSON documents (the calibration table, NOISE.json,
// the model run) so that every error names the file and the field. Used by
// the readers beside their writers (calibration_table.cpp, noise.cpp,
// model_run.cpp); nothing else parses these documents.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace plumb::detail {

/// Deepest nesting of arrays and objects in a document: plumb's own are at
/// most 6 deep.
inline constexpr std::size_t max_json_depth = 64;

/// Parses a whole document (nested at most max_json_depth deep). A syntax error is a DataError naming `file` and
/// the line; a number the parser cannot hold (1e999) names the line and the
/// field it stands in.
nlohmann::json parse_json(const std::string& text, const std::string& file);

/// One value of a parsed document with its place in it ("rows[2].nodes[0].tf_deg").
/// Every accessor checks the value's type and range and throws
/// DataError(file, 0, "field 'PATH': what is wrong") otherwise. The document
/// and the file name must outlive the field.
class JsonField {
 public:
  /// The root of a document read from `file`.
  JsonField(const nlohmann::json& root, const std::string& file) : value_(&root), file_(&file) {}

  /// Member `key` of this object; "missing" when absent.
  JsonField operator[](const char* key) const;
  /// Element `i` of this array.
  JsonField operator[](std::size_t i) const;
  /// Member `key` when present and not null.
  std::optional<JsonField> find(const char* key) const;

  bool is_null() const { return value_->is_null(); }
  /// This array's length; it must be in [min_size, max_size].
  std::size_t array_size(std::size_t min_size = 0, std::size_t max_size = SIZE_MAX) const;

  double number() const;                         ///< a finite number
  std::optional<double> number_or_null() const;  ///< a finite number, or null
  /// A finite number in [lo, hi]; `what` says why the range (a failure reads
  /// "field 'rows[0].p_max_deg': 1e+300 is outside [0, 180]: WHAT").
  double number_in(double lo, double hi, const char* what) const;
  /// Null, or a number in [lo, hi] as number_in.
  std::optional<double> number_in_or_null(double lo, double hi, const char* what) const;
  long long integer() const;    ///< a JSON integer
  std::uint64_t count() const;  ///< a JSON integer >= 0
  bool boolean() const;
  std::string text() const;
  std::array<double, 3> triple() const;  ///< an array of three finite numbers
  std::vector<double> numbers() const;   ///< an array of finite numbers

  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& what) const;

 private:
  JsonField(const nlohmann::json& value, std::string path, const std::string& file)
      : value_(&value), file_(&file), path_(std::move(path)) {}
  void expect_object() const;
  std::string member_path(const char* key) const;

  const nlohmann::json* value_;
  const std::string* file_;
  std::string path_;  ///< "" for the root
};

}  // namespace plumb::detail
