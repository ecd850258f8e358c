// The evaluation's JSON summary; see plumb/io/evaluation_file.hpp.
#include "plumb/io/evaluation_file.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <utility>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/core/method.hpp>

#include "io/input_file.hpp"
#include "io/json_reader.hpp"

namespace plumb {

// ------------------------------------------------------------------ JSON

namespace {
using nlohmann::json;

constexpr const char* kInclination = "an inclination in degrees";
constexpr const char* kError = "a mean or largest |error| in degrees";

json value(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

// Where the noise limit came from: the clean readings, else the noise model
// (an evaluation with one has its note), else none.
const char* noise_limit_from(const Evaluation& ev) {
  return ev.has_clean ? "clean" : (ev.noise_model_note.empty() ? "none" : "model");
}

json method_band_to_json(const MethodBand& m) {
  return {{"method", m.method},
          {"tf_mean_deg", m.tf.mean},
          {"tf_max_deg", m.tf.max},
          {"tf_ratio", m.tf_ratio},
          {"tf_to_limit", value(m.tf_to_limit)},
          {"azi_mean_deg", m.azi.mean},
          {"azi_max_deg", m.azi.max},
          {"azi_ratio", m.azi_ratio},
          {"azi_to_limit", value(m.azi_to_limit)}};
}

json band_to_json(const BandStats& b) {
  json corrected = json::array();
  for (const auto& m : b.methods) corrected.push_back(method_band_to_json(m));
  const auto mean = [](const std::optional<ErrorStats>& s) { return s ? json(s->mean) : json(nullptr); };
  const auto max = [](const std::optional<ErrorStats>& s) { return s ? json(s->max) : json(nullptr); };
  const MethodBand& m0 = b.first();
  return {{"band", b.band},
          {"n", b.n},
          {"inc_mean_deg", b.inc_mean_deg},
          {"tf_raw_mean_deg", b.tf_raw_mean},
          {"tf_raw_max_deg", b.tf_raw_max},
          {"tf_corr_mean_deg", m0.tf.mean},
          {"tf_corr_max_deg", m0.tf.max},
          {"tf_ratio", m0.tf_ratio},
          {"tf_limit_clean_mean_deg", mean(b.tf_limit_clean)},
          {"tf_limit_clean_max_deg", max(b.tf_limit_clean)},
          {"tf_limit_model_mean_deg", value(b.tf_limit_model_mean)},
          {"tf_limit_mean_deg", value(b.tf_limit_mean)},
          {"tf_corr_to_limit", value(m0.tf_to_limit)},
          {"azi_raw_mean_deg", b.azi_raw_mean},
          {"azi_raw_max_deg", b.azi_raw_max},
          {"azi_corr_mean_deg", m0.azi.mean},
          {"azi_corr_max_deg", m0.azi.max},
          {"azi_ratio", m0.azi_ratio},
          {"azi_limit_clean_mean_deg", mean(b.azi_limit_clean)},
          {"azi_limit_clean_max_deg", max(b.azi_limit_clean)},
          {"azi_limit_model_mean_deg", value(b.azi_limit_model_mean)},
          {"azi_limit_mean_deg", value(b.azi_limit_mean)},
          {"azi_corr_to_limit", value(m0.azi_to_limit)},
          {"corrected", corrected}};
}

}  // namespace

std::string evaluation_to_json(const EvaluationSummary& s) {
  const Evaluation& ev = s.evaluation;
  json bands = json::array();
  for (const auto& b : ev.bands) bands.push_back(band_to_json(b));
  json j{{"table", s.table},
         {"check", s.check},
         {"method", ev.methods.front()},
         {"methods", ev.methods},
         {"noise_limit",
          {{"from", noise_limit_from(ev)},
           {"clean_readings", ev.has_clean},
           {"model", ev.noise_model_note.empty() ? json(nullptr) : json(ev.noise_model_note)}}},
         {"bands", bands}};
  if (!s.accepted_edit.empty()) j["accepted_edit"] = s.accepted_edit;
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

namespace {

double ratio_of(const detail::JsonField& f) {
  const double v = f.number();
  if (!(v >= 0)) f.fail(fmt::format("a ratio of mean |errors| is >= 0, got {}", v));
  return v;
}

std::optional<double> ratio_or_null(const detail::JsonField& f) {
  if (f.is_null()) return std::nullopt;
  return ratio_of(f);
}

// Null, or the mean and largest |error| of the keys PREFIX_mean_deg and PREFIX_max_deg.
std::optional<ErrorStats> stats_or_null(const detail::JsonField& band, const std::string& prefix) {
  const auto mean = band[(prefix + "_mean_deg").c_str()].number_in_or_null(0, 180, kError);
  const auto max = band[(prefix + "_max_deg").c_str()].number_in_or_null(0, 180, kError);
  if (mean.has_value() != max.has_value())
    band[(prefix + (mean ? "_max_deg" : "_mean_deg")).c_str()].fail(
        fmt::format("null beside a number in {}_mean_deg and {}_max_deg: both or neither", prefix, prefix));
  if (!mean) return std::nullopt;
  return ErrorStats{*mean, *max};
}

MethodBand method_band_from_json(const detail::JsonField& f, const std::string& method) {
  MethodBand m;
  m.method = f["method"].text();
  if (m.method != method)
    f["method"].fail(fmt::format("expected \"{}\" (the methods' order), got \"{}\"", method, m.method));
  m.tf = {f["tf_mean_deg"].number_in(0, 180, kError), f["tf_max_deg"].number_in(0, 180, kError)};
  m.tf_ratio = ratio_of(f["tf_ratio"]);
  m.tf_to_limit = ratio_or_null(f["tf_to_limit"]);
  m.azi = {f["azi_mean_deg"].number_in(0, 180, kError), f["azi_max_deg"].number_in(0, 180, kError)};
  m.azi_ratio = ratio_of(f["azi_ratio"]);
  m.azi_to_limit = ratio_or_null(f["azi_to_limit"]);
  return m;
}

// The first method's values a band repeats beside "corrected"[0]: each must be that one's.
void check_first_method(const detail::JsonField& band, const MethodBand& m0) {
  const std::pair<const char*, std::optional<double>> repeated[] = {
      {"tf_corr_mean_deg", m0.tf.mean},     {"tf_corr_max_deg", m0.tf.max},        {"tf_ratio", m0.tf_ratio},
      {"tf_corr_to_limit", m0.tf_to_limit}, {"azi_corr_mean_deg", m0.azi.mean},    {"azi_corr_max_deg", m0.azi.max},
      {"azi_ratio", m0.azi_ratio},          {"azi_corr_to_limit", m0.azi_to_limit}};
  for (const auto& [key, expected] : repeated) {
    const auto f = band[key];
    if (f.number_or_null() != expected)
      f.fail(fmt::format("not the first method's value ({} in corrected[0])",
                         expected ? fmt::format("{}", *expected) : std::string("null")));
  }
}

BandStats band_from_json(const detail::JsonField& f, const std::vector<std::string>& methods) {
  BandStats b;
  b.band = f["band"].text();
  b.n = f["n"].count();
  if (b.n < 1) f["n"].fail("a band has at least one position, got 0");
  b.inc_mean_deg = f["inc_mean_deg"].number_in(0, 180, kInclination);
  b.tf_raw_mean = f["tf_raw_mean_deg"].number_in(0, 180, kError);
  b.tf_raw_max = f["tf_raw_max_deg"].number_in(0, 180, kError);
  b.azi_raw_mean = f["azi_raw_mean_deg"].number_in(0, 180, kError);
  b.azi_raw_max = f["azi_raw_max_deg"].number_in(0, 180, kError);
  b.tf_limit_clean = stats_or_null(f, "tf_limit_clean");
  b.azi_limit_clean = stats_or_null(f, "azi_limit_clean");
  b.tf_limit_model_mean = f["tf_limit_model_mean_deg"].number_in_or_null(0, 180, kError);
  b.azi_limit_model_mean = f["azi_limit_model_mean_deg"].number_in_or_null(0, 180, kError);
  b.tf_limit_mean = f["tf_limit_mean_deg"].number_in_or_null(0, 180, kError);
  b.azi_limit_mean = f["azi_limit_mean_deg"].number_in_or_null(0, 180, kError);
  const auto corrected = f["corrected"];
  corrected.array_size(methods.size(), methods.size());
  for (std::size_t k = 0; k < methods.size(); ++k) b.methods.push_back(method_band_from_json(corrected[k], methods[k]));
  check_first_method(f, b.first());
  return b;
}

// The methods, each a correction method and none twice; "method" the first.
std::vector<std::string> methods_from_json(const detail::JsonField& root) {
  const auto list = root["methods"];
  std::vector<std::string> methods;
  for (std::size_t k = 0, n = list.array_size(1); k < n; ++k) {
    const std::string name = list[k].text();
    try {
      (void)parse_method(name);
    } catch (const ParameterError&) {
      list[k].fail(fmt::format("'{}' is not a correction method ({})", name, method_names(", ", "")));
    }
    for (const auto& m : methods)
      if (m == name) list[k].fail(fmt::format("'{}' is given twice", name));
    methods.push_back(name);
  }
  if (const std::string first = root["method"].text(); first != methods.front())
    root["method"].fail(fmt::format("expected \"{}\", the first of \"methods\", got \"{}\"", methods.front(), first));
  return methods;
}

// has_clean and noise_model_note, with "from" as they make it.
void noise_limit_from_json(const detail::JsonField& f, Evaluation& ev) {
  ev.has_clean = f["clean_readings"].boolean();
  if (const auto model = f["model"]; !model.is_null()) ev.noise_model_note = model.text();  // null: no noise model
  const std::string from = f["from"].text(), expected = noise_limit_from(ev);
  if (from != expected)
    f["from"].fail(fmt::format("expected \"{}\" (clean_readings {}, model {}), got \"{}\"", expected, ev.has_clean,
                               ev.noise_model_note.empty() ? "null" : "given", from));
}

}  // namespace

EvaluationSummary evaluation_from_json(const std::string& text, const std::string& file) {
  const json doc = detail::parse_json(text, file);
  const detail::JsonField root(doc, file);
  if (!doc.is_object()) root.fail("not a plumb evaluation: the document is not a JSON object");
  EvaluationSummary s;
  s.table = root["table"].text();
  s.check = root["check"].text();
  if (const auto edit = root.find("accepted_edit")) s.accepted_edit = edit->text();
  Evaluation& ev = s.evaluation;
  ev.methods = methods_from_json(root);
  noise_limit_from_json(root["noise_limit"], ev);
  const auto bands = root["bands"];
  for (std::size_t k = 0, n = bands.array_size(); k < n; ++k) ev.bands.push_back(band_from_json(bands[k], ev.methods));
  return s;
}

EvaluationSummary read_evaluation_file(const std::string& path) {
  return naming_input_on_bad_alloc(path, [&] { return evaluation_from_json(read_whole(path), path); });
}

}  // namespace plumb
