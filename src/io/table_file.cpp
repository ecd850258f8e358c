// The calibration table's file; see plumb/io/table_file.hpp.
#include "plumb/io/table_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

#include <plumb/core/correction.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/noise_model.hpp>

#include "io/base_json.hpp"
#include "io/canonical_json.hpp"
#include "io/digest.hpp"
#include "io/input_file.hpp"
#include "io/json_reader.hpp"
#include "io/output_file.hpp"

namespace plumb {

// ------------------------------------------------------------------ JSON
// The table's file (schema plumb.calibration_table, version 1; docs/formats.md,
// "Calibration table"): the writer and the reader side by side.

namespace {
using nlohmann::json;

// The ranges the reader holds a table's angles to: an edited value outside
// them is refused by field, not carried into the limits or the figures.
constexpr const char* kInclination = "an inclination in degrees";
constexpr const char* kSpread = "a spread (root mean square or sd) of angles in degrees";

json limits_to_json(const MethodLimits& l) {
  json j{{"inc_accuracy_deg", l.inc_accuracy_deg},
         {"sigma_inc_deg", l.sigma_inc_deg},
         {"inc_lim_deg", l.inc_lim_deg},
         {"inc_min_deg", l.inc_min_deg ? json(*l.inc_min_deg) : json(nullptr)},
         {"inc_upper_deg", l.inc_upper_deg ? json(*l.inc_upper_deg) : json(nullptr)},
         {"inc_min_note", l.inc_min_note},
         {"sigma_xyz", l.sigma_xyz}};
  if (l.model) {
    const ModelLimits& m = *l.model;
    j["model"] = {{"inc_min_deg", m.inc_min_deg ? json(*m.inc_min_deg) : json(nullptr)},
                  {"inc_extrap_deg", m.inc_extrap_deg ? json(*m.inc_extrap_deg) : json(nullptr)},
                  {"residual_ratio_max", m.residual_ratio_max},
                  {"note", m.note}};
  }
  return j;
}

json model_to_json(const ResidualModel& m) {
  json rows = json::array();
  for (const auto& r : m.rows)
    rows.push_back({{"tilt", r.tilt},
                    {"inc_deg", r.inc_deg},
                    {"fit_rms_deg", r.fit_rms_deg},
                    {"sigma_deg", r.sigma_deg},
                    {"residual_rms_deg", r.residual_rms_deg},
                    {"roll_out_rms_deg", r.roll_out_rms_deg},
                    {"row_out_rms_deg", r.row_out_rms_deg},
                    {"gate", r.gate}});
  json cov = json::array();
  for (const auto& row : m.covariance) cov.push_back(row);
  return json{{"d0", m.d0},
              {"mu_rad", m.mu},
              {"covariance", cov},
              {"tilt_fitted", m.tilt_fitted},
              {"tilt_wald", m.tilt_wald},
              {"mu_full_rad", m.mu_full},
              {"mu_full_sd_rad", m.mu_full_sd},
              {"weighting", m.weighting},
              {"nodes", m.nodes},
              {"dof", m.dof},
              {"iterations", m.iterations},
              {"sigma_scale", m.sigma_scale},
              {"condition", m.condition},
              {"condition_b_mu", m.condition_b_mu},
              {"rows", rows}};
}
// The lab's facts: the keys given, each a string (temperature_c a number).
json lab_to_json(const LabFacts& l) {
  json j = json::object();
  for (const auto& [key, value] : {std::pair<const char*, const std::string*>{"laboratory", &l.laboratory},
                                   {"operator", &l.operator_name},
                                   {"instrument", &l.instrument},
                                   {"serial", &l.serial},
                                   {"customer", &l.customer},
                                   {"date", &l.date}})
    if (!value->empty()) j[key] = *value;
  if (l.temperature_c) j["temperature_c"] = *l.temperature_c;
  return j;
}

json default_method_to_json(const DefaultMethod& d) {
  json scores = json::array();
  for (const auto& m : d.scores)
    scores.push_back({{"method", m.method},
                      {"roll_out_rms_deg", m.roll_out_rms_deg},
                      {"row_out_rms_deg", m.row_out_rms_deg},
                      {"score_deg", m.score_deg}});
  return json{{"method", d.method}, {"reason", d.reason}, {"scores", scores}};
}
}  // namespace

std::string table_to_json(const CalibrationTable& t) {
  json rows = json::array();
  for (const auto& r : t.rows) {
    json nodes = json::array();
    for (const auto& n : r.nodes)
      nodes.push_back({{"roll", n.roll},
                       {"station", n.station},
                       {"inc_deg", n.inc_deg},
                       {"tf_deg", n.tf_deg},
                       {"dphi_deg", n.dphi_deg},
                       {"samples", n.samples}});
    rows.push_back({{"tilt", r.tilt}, {"inc_deg", r.inc_deg}, {"p_max_deg", r.p_max_deg}, {"nodes", nodes}});
  }
  json j{{"schema", CalibrationTable::schema_name},
         {"version", CalibrationTable::schema_version},
         {"sensor", {{"id", t.sensor_id}}},
         {"made",
          {{"by", t.created_by},
           {"source_file", t.source_file},
           {"source_sha256", t.source_sha256},
           {"average", t.average},
           {"reference_tilt", t.reference_tilt},
           {"reference_inc_deg", t.reference_inc_deg}}},
         {"units", {{"angles", "deg"}, {"dphi", "deg, wrap(phi_ref - phi) in (-180, 180]"}}},
         {"rows", rows}};
  if (t.limits) j["limits"] = limits_to_json(*t.limits);
  if (t.model) j["model"] = model_to_json(*t.model);
  if (t.default_method) j["default_method"] = default_method_to_json(*t.default_method);
  if (t.base) {
    json b{{"file", t.base->file}, {"sha256", t.base->sha256}, {"axes", t.base->axes}};
    detail::add_base_calibration_json(b, t.base->calibration);
    j["base"] = b;
  }
  if (!t.lab.empty()) j["lab"] = lab_to_json(t.lab);
  if (t.stand_g_total) j["made"]["stand_g_total"] = *t.stand_g_total;
  if (!t.accepted_edit.empty()) j["made"]["accepted_edit"] = t.accepted_edit;
  // The content digest over everything above (docs/formats.md, "Content
  // digest"), computed as every reader computes it: from the text written,
  // parsed again. Text that is not UTF-8 (a file name) is written as U+FFFD,
  // and the digest is of what a reader reads, not of the bytes before.
  j["made"]["content_sha256"] =
      table_content_sha256(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "the table written");
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

void write_table_file(const std::string& path, const CalibrationTable& table) {
  const std::string text = table_to_json(table);
  AtomicOutput out(path);
  out.stream() << text;
  out.commit();
}

void write_table_file(const std::string& path, const CalibrationTable& table, OutputScope& outputs) {
  const std::string text = table_to_json(table);
  AtomicOutput out(path, outputs);
  out.stream() << text;
  out.commit();
}

namespace {

MethodLimits limits_from_json(const detail::JsonField& f) {
  MethodLimits l;
  l.inc_accuracy_deg = f["inc_accuracy_deg"].number_in(0, 10, "the permitted inclination error, deg");
  l.sigma_inc_deg = f["sigma_inc_deg"].number_in(0, 180, kSpread);
  l.inc_lim_deg = f["inc_lim_deg"].number_in(0, 180, kInclination);
  // The key must be there, null when the curves do not cross.
  l.inc_min_deg = f["inc_min_deg"].number_in_or_null(0, 180, kInclination);
  if (const auto u = f.find("inc_upper_deg")) l.inc_upper_deg = u->number_in(0, 180, kInclination);
  l.inc_min_note = f["inc_min_note"].text();
  const auto sigma_xyz = f["sigma_xyz"];
  l.sigma_xyz = sigma_xyz.numbers();
  for (std::size_t k = 0; k < l.sigma_xyz.size(); ++k)
    if (const std::string problem = noise_sd_problem(l.sigma_xyz[k]); !problem.empty())
      sigma_xyz[k].fail("the noise sd " + problem);
  if (const auto mf = f.find("model")) {  // the model's limits: every key required, the limits null when absent
    ModelLimits m;
    m.inc_min_deg = (*mf)["inc_min_deg"].number_in_or_null(0, 180, kInclination);
    m.inc_extrap_deg = (*mf)["inc_extrap_deg"].number_in_or_null(0, 180, kInclination);
    m.residual_ratio_max = (*mf)["residual_ratio_max"].number();
    if (!(m.residual_ratio_max >= 0))
      (*mf)["residual_ratio_max"].fail(fmt::format("a ratio of magnitudes is >= 0, got {}", m.residual_ratio_max));
    m.note = (*mf)["note"].text();
    l.model = m;
  }
  return l;
}

// The keys of a lab's facts, as the table's `lab` and a --lab-file hold them.
constexpr std::array<const char*, 7> lab_keys{"laboratory", "operator", "instrument",   "serial",
                                              "customer",   "date",     "temperature_c"};

LabFacts lab_facts_from_json(const detail::JsonField& f) {
  LabFacts l;
  for (const auto& [key, value] : {std::pair<const char*, std::string*>{"laboratory", &l.laboratory},
                                   {"operator", &l.operator_name},
                                   {"instrument", &l.instrument},
                                   {"serial", &l.serial},
                                   {"customer", &l.customer},
                                   {"date", &l.date}})
    if (const auto v = f.find(key)) {
      *value = v->text();
      if (value->empty()) v->fail("an empty fact: leave the key out");  // so that the table reads back as written
    }
  if (const auto t = f.find("temperature_c"))
    l.temperature_c = t->number_in(-273.15, 1000, "a temperature in deg C, at least absolute zero");
  if (l.empty()) f.fail("no fact of the lab: leave the key out");
  return l;
}

// The default method's keys (plumb/core/cross_validation.hpp); every one is required.
DefaultMethod default_method_from_json(const detail::JsonField& f) {
  auto method_name_of = [](const detail::JsonField& field, bool model_only_allowed) {
    std::string name = field.text();
    if (model_only_allowed && name == "model_only") return name;
    try {
      return std::string(method_name(parse_method(name)));
    } catch (const ParameterError&) {
      field.fail(fmt::format("'{}' is not a correction method ({}{})", name, method_names(", ", ""),
                             model_only_allowed ? ", model_only" : ""));
    }
  };
  DefaultMethod d;
  d.method = method_name_of(f["method"], false);
  d.reason = f["reason"].text();
  const auto scores = f["scores"];
  for (std::size_t k = 0, n = scores.array_size(); k < n; ++k) {
    const auto sf = scores[k];
    MethodScore m;
    m.method = method_name_of(sf["method"], true);
    for (auto [key, v] : {std::pair{"roll_out_rms_deg", &m.roll_out_rms_deg},
                          std::pair{"row_out_rms_deg", &m.row_out_rms_deg}, std::pair{"score_deg", &m.score_deg}}) {
      *v = sf[key].number();
      if (!(*v >= 0)) sf[key].fail(fmt::format("a root mean square is >= 0, got {}", *v));
    }
    d.scores.push_back(std::move(m));
  }
  return d;
}

std::array<double, 2> pair_of(const detail::JsonField& f) {
  f.array_size(2, 2);
  return {f[std::size_t{0}].number(), f[1].number()};
}

// The model's keys (plumb/core/residual_model.hpp); every one is required.
ResidualModel model_from_json(const detail::JsonField& f, const CalibrationTable& t) {
  ResidualModel m;
  m.d0 = pair_of(f["d0"]);
  m.mu = pair_of(f["mu_rad"]);
  for (const auto& [key, v] : {std::pair{"d0", m.d0}, std::pair{"mu_rad", m.mu}})
    for (std::size_t k = 0; k < 2; ++k)
      if (!(std::abs(v[k]) <= max_model_term))
        f[key][k].fail(fmt::format("|{}| exceeds {}: not a residual error of a calibrated tool", v[k], max_model_term));
  const auto cov = f["covariance"];
  cov.array_size(4, 4);
  for (std::size_t k = 0; k < 4; ++k) {
    const auto row = cov[k];
    row.array_size(4, 4);
    for (std::size_t l = 0; l < 4; ++l) m.covariance[k][l] = row[l].number();
  }
  // A variance in [0, max_model_term^2] (an sd above the largest term a
  // model may hold leaves the term undetermined: calibrate stores no such
  // model), symmetric, and |c_kl| <= sqrt(c_kk c_ll) as every covariance
  // (positive semidefinite) has it, up to the rounding of the inverse.
  for (std::size_t k = 0; k < 4; ++k) {
    if (!(m.covariance[k][k] >= 0 && m.covariance[k][k] <= max_model_variance))
      cov[k][k].fail(fmt::format("a variance must be in [0, {:g}] (an sd of at most {:g}), got {}", max_model_variance,
                                 max_model_term, m.covariance[k][k]));
    for (std::size_t l = 0; l < k; ++l) {
      if (m.covariance[k][l] != m.covariance[l][k])
        cov[k][l].fail(fmt::format("the covariance must be symmetric: {} here, {} at [{}][{}]", m.covariance[k][l],
                                   m.covariance[l][k], l, k));
      const double bound = std::sqrt(m.covariance[k][k] * m.covariance[l][l]);
      if (!(std::abs(m.covariance[k][l]) <= bound * (1 + 1e-9) + 1e-300))
        cov[k][l].fail(fmt::format("|{}| exceeds sqrt([{}][{}] x [{}][{}]) = {:.6g}: not a covariance",
                                   m.covariance[k][l], k, k, l, l, bound));
    }
  }
  m.tilt_fitted = f["tilt_fitted"].boolean();
  m.tilt_wald = f["tilt_wald"].number();
  if (!(m.tilt_wald >= 0)) f["tilt_wald"].fail(fmt::format("a Wald statistic is >= 0, got {}", m.tilt_wald));
  m.mu_full = pair_of(f["mu_full_rad"]);
  m.mu_full_sd = pair_of(f["mu_full_sd_rad"]);
  if (!m.tilt_fitted && (m.mu[0] != 0 || m.mu[1] != 0))
    f["mu_rad"].fail(fmt::format("must be [0, 0] when tilt_fitted is false, got [{}, {}]", m.mu[0], m.mu[1]));
  const auto weighting = f["weighting"];
  m.weighting = weighting.text();
  try {
    parse_weighting(m.weighting);
  } catch (const ParameterError& e) {
    weighting.fail(e.what());
  }
  m.nodes = f["nodes"].count();
  m.dof = f["dof"].count();
  if (m.dof < 1) f["dof"].fail("the fit must have at least 1 degree of freedom, got 0");
  m.iterations = f["iterations"].count();
  m.sigma_scale = f["sigma_scale"].number();
  if (!(m.sigma_scale >= 0)) f["sigma_scale"].fail(fmt::format("must be >= 0, got {}", m.sigma_scale));
  m.condition = f["condition"].number();
  if (!(m.condition >= 1)) f["condition"].fail(fmt::format("a condition number is >= 1, got {}", m.condition));
  m.condition_b_mu = f["condition_b_mu"].number();
  if (!(m.condition_b_mu >= 1))
    f["condition_b_mu"].fail(fmt::format("a condition number is >= 1, got {}", m.condition_b_mu));
  const auto rows = f["rows"];
  const std::size_t n = rows.array_size(t.rows.size(), t.rows.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = rows[i];
    ResidualModelRow row;
    row.tilt = r["tilt"].integer();
    if (row.tilt != t.rows[i].tilt)
      r["tilt"].fail(
          fmt::format("the model's row {} is tilt {}, the table's row {} is tilt {}", i, row.tilt, i, t.rows[i].tilt));
    row.inc_deg = r["inc_deg"].number_in(0, 180, kInclination);
    row.fit_rms_deg = r["fit_rms_deg"].number_in(0, 180, kSpread);
    row.sigma_deg = r["sigma_deg"].number_in(0, 180, kSpread);
    row.residual_rms_deg = r["residual_rms_deg"].number_in(0, 180, kSpread);
    row.roll_out_rms_deg = r["roll_out_rms_deg"].number_in(0, 180, kSpread);
    row.row_out_rms_deg = r["row_out_rms_deg"].number_in(0, 180, kSpread);
    row.gate = r["gate"].number();
    if (!(row.gate >= 0 && row.gate <= 1)) r["gate"].fail(fmt::format("{} is outside [0, 1]", row.gate));
    m.rows.push_back(row);
  }
  return m;
}

}  // namespace

namespace {

// The content digest of a parsed table document: of its canonical text
// without made.content_sha256.
std::string content_sha256(json doc) {
  if (doc.is_object() && doc.contains("made") && doc["made"].is_object()) doc["made"].erase("content_sha256");
  return sha256_hex(detail::canonical_json(doc));
}

CalibrationTable fields_from_json(const json& doc, const std::string& file) {
  const detail::JsonField root(doc, file);
  if (!doc.is_object()) root.fail("not a calibration table: the document is not a JSON object");
  const std::string schema = root["schema"].text();
  if (schema != CalibrationTable::schema_name)
    root["schema"].fail(fmt::format("expected \"{}\", got \"{}\"", CalibrationTable::schema_name, schema));
  const long long version = root["version"].integer();
  if (version != CalibrationTable::schema_version)
    root["version"].fail(
        fmt::format("this plumb reads version {}, the file is version {}", CalibrationTable::schema_version, version));
  CalibrationTable t;
  t.sensor_id = root["sensor"]["id"].text();
  const auto made = root["made"];
  t.created_by = made["by"].text();
  t.source_file = made["source_file"].text();
  t.source_sha256 = made["source_sha256"].text();
  t.average = made["average"].count();
  t.reference_tilt = made["reference_tilt"].integer();
  t.reference_inc_deg = made["reference_inc_deg"].number_in(0, 180, kInclination);
  if (const auto g = made.find("stand_g_total")) {
    t.stand_g_total = g->number();
    if (!(*t.stand_g_total > 0)) g->fail(fmt::format("a magnitude is > 0, got {}", *t.stand_g_total));
  }
  if (const auto a = made.find("accepted_edit")) t.accepted_edit = a->text();
  if (const auto c = made.find("content_sha256")) c->text();  // a string, when there
  const auto rows = root["rows"];
  const std::size_t n_rows = rows.array_size(2);
  for (std::size_t i = 0; i < n_rows; ++i) {
    const auto r = rows[i];
    TableRow row;
    row.tilt = r["tilt"].integer();
    row.inc_deg = r["inc_deg"].number_in(0, 180, kInclination);
    row.p_max_deg = r["p_max_deg"].number_in(0, 180, "P_max is the largest |dphi| of the row, in degrees");
    const auto nodes = r["nodes"];
    const std::size_t n_nodes = nodes.array_size(3);
    for (std::size_t k = 0; k < n_nodes; ++k) {
      const auto nf = nodes[k];
      TableNode n;
      n.roll = nf["roll"].integer();
      n.station = nf["station"].text();
      n.inc_deg = nf["inc_deg"].number();
      n.tf_deg = nf["tf_deg"].number();
      n.dphi_deg = nf["dphi_deg"].number();
      n.samples = nf["samples"].count();
      if (!(n.inc_deg > 0 && n.inc_deg < 180)) nf["inc_deg"].fail(fmt::format("{} is outside (0, 180)", n.inc_deg));
      if (!(n.tf_deg >= 0 && n.tf_deg < 360)) nf["tf_deg"].fail(fmt::format("{} is outside [0, 360)", n.tf_deg));
      if (!(n.dphi_deg > -180 && n.dphi_deg <= 180))
        nf["dphi_deg"].fail(fmt::format("{} is outside (-180, 180]", n.dphi_deg));
      if (!row.nodes.empty() && !(n.roll > row.nodes.back().roll))
        nf["roll"].fail(fmt::format("roll {} after roll {}: a row's nodes are in increasing roll, each roll once",
                                    n.roll, row.nodes.back().roll));
      row.nodes.push_back(std::move(n));
    }
    if (i > 0 && !(row.inc_deg > t.rows.back().inc_deg)) r["inc_deg"].fail("rows must be in increasing inclination");
    t.rows.push_back(std::move(row));
  }
  if (t.rows.back().tilt != t.reference_tilt) made["reference_tilt"].fail("the last row must be the reference tilt");
  if (const auto limits = root.find("limits")) t.limits = limits_from_json(*limits);
  if (const auto model = root.find("model")) t.model = model_from_json(*model, t);
  if (const auto d = root.find("default_method")) t.default_method = default_method_from_json(*d);
  if (const auto b = root.find("base"))
    t.base = TableBase{(*b)["file"].text(), (*b)["sha256"].text(), (*b)["axes"].text(),
                       detail::base_calibration_from_json(*b)};
  if (const auto lab = root.find("lab")) t.lab = lab_facts_from_json(*lab);
  return t;
}

}  // namespace

std::string table_content_sha256(const std::string& json_text, const std::string& file) {
  return content_sha256(detail::parse_json(json_text, file));
}

TableFile read_table(const std::string& text, const std::string& file, const TableReadOptions& options) {
  const json doc = detail::parse_json(text, file);
  TableFile out{fields_from_json(doc, file), TableSeal::intact, {}};
  const json& made = doc["made"];
  if (!made.contains("content_sha256") || made["content_sha256"].is_null()) {
    out.seal = TableSeal::unsealed;
    out.warning = fmt::format(
        "{}: the table has no content digest (made.content_sha256; written by {}, before plumb sealed its tables): "
        "an edit of its nodes or limits cannot be detected; write it again with this plumb (plumb limits -o) to "
        "seal it",
        file, out.table.created_by);
    return out;
  }
  const std::string recorded = made["content_sha256"].get<std::string>();
  const std::string computed = content_sha256(doc);
  if (recorded == computed) return out;
  const std::string what = fmt::format(
      "the table was edited since plumb wrote it: its content digest is {}, made.content_sha256 says {} (a node, "
      "P_max, a limit or another value was changed)",
      computed, recorded);
  if (!options.accept_edited) throw DataError(file, 0, what + "; give --accept-edited-table to use it knowingly");
  out.seal = TableSeal::edited;
  const std::string accepted = fmt::format("{}: {}; accepted with --accept-edited-table", file, what);
  out.table.accepted_edit = out.table.accepted_edit.empty() ? accepted : out.table.accepted_edit + "; then " + accepted;
  out.warning = accepted;
  return out;
}

TableFile read_table_file(const std::string& path, const TableReadOptions& options) {
  return naming_input_on_bad_alloc(path, [&] { return read_table(read_whole(path), path, options); });
}

CalibrationTable table_from_json(const std::string& text, const std::string& file) {
  return read_table(text, file, {}).table;
}

CalibrationTable read_table_file(const std::string& path) { return read_table_file(path, {}).table; }

void check_table_source(const CalibrationTable& table, const std::string& table_file, const std::string& stand_path,
                        std::string_view bytes) {
  const std::string digest = sha256_hex(bytes);
  if (digest == table.source_sha256) return;
  throw DataError(stand_path, 0,
                  fmt::format("not the stand file table {} was built from: its SHA-256 is {}, the table's "
                              "made.source_sha256 is {} (made.source_file '{}')",
                              table_file, digest, table.source_sha256, table.source_file));
}

LabFacts read_lab_facts_file(const std::string& path) {
  const std::string text = read_whole(path);
  const nlohmann::json doc = detail::parse_json(text, path);
  const detail::JsonField root(doc, path);
  if (!doc.is_object()) throw DataError(path, 0, "expected a JSON object of the lab's facts");
  for (const auto& item : doc.items())
    if (std::find_if(lab_keys.begin(), lab_keys.end(), [&](const char* k) { return item.key() == k; }) ==
        lab_keys.end())
      throw DataError(path, 0,
                      fmt::format("unknown key '{}': the lab's facts are laboratory, operator, instrument, serial, "
                                  "customer, date and temperature_c",
                                  item.key()));
  return lab_facts_from_json(root);
}

}  // namespace plumb
