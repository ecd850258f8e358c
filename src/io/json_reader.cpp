#include "io/json_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>

#include <plumb/core/error.hpp>

namespace plumb::detail {

namespace {

using nlohmann::json;

std::size_t line_of_byte(const std::string& text, std::size_t byte) {
  byte = std::min(byte, text.size());
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(byte), '\n'));
}

/// nlohmann's message without its "[json.exception.KIND.N] " prefix.
std::string plain_message(const std::string& what) {
  if (what.rfind("[json.exception.", 0) == 0)
    if (const auto end = what.find("] "); end != std::string::npos) return what.substr(end + 2);
  return what;
}

// A SAX consumer that only follows where the parser is (the field path) and
// records where it stopped: run on a document the DOM parser refused, it
// names the field of a number out of range.
class PathTracker {
 public:
  bool null() { return value(); }
  bool boolean(bool) { return value(); }
  bool number_integer(json::number_integer_t) { return value(); }
  bool number_unsigned(json::number_unsigned_t) { return value(); }
  bool number_float(json::number_float_t, const json::string_t&) { return value(); }
  bool string(json::string_t&) { return value(); }
  bool binary(json::binary_t&) { return value(); }
  bool start_object(std::size_t) {
    stack_.push_back({false, 0, {}, {}});
    return true;
  }
  bool key(json::string_t& k) {
    stack_.back().key = k;
    if (!stack_.back().keys.insert(k).second) {  // a key an object already has: the document is ambiguous
      duplicate_ = path();
      return false;
    }
    return true;
  }
  bool end_object() {
    stack_.pop_back();
    return value();
  }
  bool start_array(std::size_t) {
    stack_.push_back({true, 0, {}, {}});
    return true;
  }
  bool end_array() {
    stack_.pop_back();
    return value();
  }
  bool parse_error(std::size_t position, const std::string&, const json::exception& e) {
    position_ = position;
    message_ = plain_message(e.what());
    path_ = path();
    return false;
  }

  std::size_t position_ = 0;
  std::string message_, path_;
  std::optional<std::string> duplicate_;  ///< the path of a key given twice in one object

 private:
  struct Level {
    bool array;
    std::size_t index;
    std::string key;
    std::set<std::string> keys;  ///< an object's keys so far
  };
  bool value() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
    return true;
  }
  std::string path() const {
    std::string p;
    for (const Level& l : stack_) {
      if (l.array)
        p += fmt::format("[{}]", l.index);
      else if (!l.key.empty())
        p += (p.empty() ? "" : ".") + l.key;
    }
    return p;
  }
  std::vector<Level> stack_;
};

// The deepest nesting of arrays and objects outside strings, and the byte
// where it first exceeds `limit` (npos: never). nlohmann's parser keeps its
// own stack, but a value nested 100,000 deep is destroyed, copied and dumped
// recursively: the document is refused before it is parsed.
std::size_t too_deep_at(const std::string& text, std::size_t limit) {
  std::size_t depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return i;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::string::npos;
}

}  // namespace

json parse_json(const std::string& text, const std::string& file) {
  if (const std::size_t at = too_deep_at(text, max_json_depth); at != std::string::npos)
    throw DataError(file, line_of_byte(text, at),
                    fmt::format("JSON nested more than {} levels deep (arrays and objects)", max_json_depth));
  try {
    json doc = json::parse(text);
    // nlohmann keeps the last of two equal keys; plumb refuses the document
    // (which value was meant?).
    PathTracker keys;
    json::sax_parse(text, &keys);
    if (keys.duplicate_)
      throw DataError(file, 0, fmt::format("field '{}': the key is given twice in its object", *keys.duplicate_));
    return doc;
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    const auto pos = what.find("parse error");
    throw DataError(file, line_of_byte(text, e.byte > 0 ? e.byte - 1 : 0),
                    "not valid JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const json::exception& e) {
    // A number out of range (1e999): find the field it stands in.
    PathTracker tracker;
    json::sax_parse(text, &tracker);
    const std::string where = tracker.path_.empty() ? std::string() : "field '" + tracker.path_ + "': ";
    throw DataError(file, line_of_byte(text, tracker.position_ > 0 ? tracker.position_ - 1 : 0),
                    where + (tracker.message_.empty() ? plain_message(e.what()) : tracker.message_));
  }
}

void JsonField::fail(const std::string& what) const {
  throw DataError(*file_, 0, path_.empty() ? what : fmt::format("field '{}': {}", path_, what));
}

void JsonField::expect_object() const {
  if (!value_->is_object()) fail("expected an object");
}

std::string JsonField::member_path(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

JsonField JsonField::operator[](const char* key) const {
  expect_object();
  const auto it = value_->find(key);
  if (it == value_->end()) JsonField(*value_, member_path(key), *file_).fail("missing");
  return JsonField(*it, member_path(key), *file_);
}

JsonField JsonField::operator[](std::size_t i) const {
  if (!value_->is_array()) fail("expected an array");
  if (i >= value_->size()) fail(fmt::format("has {} elements, element {} is missing", value_->size(), i));
  return JsonField((*value_)[i], fmt::format("{}[{}]", path_, i), *file_);
}

std::optional<JsonField> JsonField::find(const char* key) const {
  expect_object();
  const auto it = value_->find(key);
  if (it == value_->end() || it->is_null()) return std::nullopt;
  return JsonField(*it, member_path(key), *file_);
}

std::size_t JsonField::array_size(std::size_t min_size, std::size_t max_size) const {
  if (!value_->is_array()) fail("expected an array");
  const std::size_t n = value_->size();
  if (n < min_size || n > max_size) {
    if (min_size == max_size) fail(fmt::format("expected {} elements, got {}", min_size, n));
    if (max_size == SIZE_MAX) fail(fmt::format("expected at least {} elements, got {}", min_size, n));
    fail(fmt::format("expected {} to {} elements, got {}", min_size, max_size, n));
  }
  return n;
}

double JsonField::number() const {
  if (!value_->is_number()) fail(value_->is_null() ? "expected a number, got null" : "expected a number");
  const double d = value_->get<double>();
  if (!std::isfinite(d)) fail("expected a finite number");
  return d;
}

std::optional<double> JsonField::number_or_null() const {
  if (value_->is_null()) return std::nullopt;
  if (!value_->is_number()) fail("expected a number or null");
  return number();
}

double JsonField::number_in(double lo, double hi, const char* what) const {
  const double d = number();
  if (!(d >= lo && d <= hi)) fail(fmt::format("{} is outside [{}, {}]: {}", d, lo, hi, what));
  return d;
}

std::optional<double> JsonField::number_in_or_null(double lo, double hi, const char* what) const {
  if (value_->is_null()) return std::nullopt;
  if (!value_->is_number()) fail("expected a number or null");
  return number_in(lo, hi, what);
}

long long JsonField::integer() const {
  if (value_->is_number_unsigned()) {
    const auto u = value_->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<long long>::max()))
      fail(fmt::format("{} is out of range", u));
    return static_cast<long long>(u);
  }
  if (!value_->is_number_integer()) fail("expected an integer");
  return value_->get<long long>();
}

std::uint64_t JsonField::count() const {
  if (value_->is_number_unsigned()) return value_->get<std::uint64_t>();
  if (value_->is_number_integer() && value_->get<long long>() == 0) return 0;  // -0 is 0
  if (value_->is_number_integer()) fail(fmt::format("expected an integer >= 0, got {}", value_->get<long long>()));
  fail("expected an integer >= 0");
}

bool JsonField::boolean() const {
  if (!value_->is_boolean()) fail("expected true or false");
  return value_->get<bool>();
}

std::string JsonField::text() const {
  if (!value_->is_string()) fail("expected a string");
  return value_->get<std::string>();
}

std::array<double, 3> JsonField::triple() const {
  array_size(3, 3);
  return {(*this)[std::size_t{0}].number(), (*this)[1].number(), (*this)[2].number()};
}

std::vector<double> JsonField::numbers() const {
  const std::size_t n = array_size();
  std::vector<double> v;
  v.reserve(n);
  for (std::size_t i = 0; i < n; ++i) v.push_back((*this)[i].number());
  return v;
}

}  // namespace plumb::detail
