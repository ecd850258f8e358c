// The calibration certificate; see plumb/report/certificate.hpp.
#include "plumb/report/certificate.hpp"

#include <fmt/format.h>

#include <algorithm>

#include <plumb/core/limits.hpp>

namespace plumb {

namespace {

std::string given(const std::string& v) { return v.empty() ? std::string("not given") : v; }

std::string range_text(const SpecItem& s) {
  if (s.from_deg == 0 && !s.to_deg) return "every inclination";
  if (!s.to_deg) return fmt::format("{:g} deg and up", s.from_deg);
  if (s.from_deg == 0) return fmt::format("below {:g} deg", *s.to_deg);
  return fmt::format("{:g} to {:g} deg", s.from_deg, *s.to_deg);
}

report::Table who_table(const CertificateFacts& f) {
  const LabFacts& l = f.lab;
  const CalibrationTable& t = *f.table;
  report::Table w;
  w.id = "cert-facts";
  w.title = "Calibration";
  w.header = {"", "", "", ""};
  w.rows = {{"laboratory", given(l.laboratory), "customer", given(l.customer)},
            {"instrument", given(l.instrument), "serial number", given(l.serial.empty() ? t.sensor_id : l.serial)},
            {"date of calibration", given(l.date), "stand temperature",
             l.temperature_c ? fmt::format("{:g} deg C", *l.temperature_c) : "not given"},
            {"operator", given(l.operator_name), "correction method", f.method}};
  return w;
}

report::Table identity_table(const CertificateFacts& f) {
  const CalibrationTable& t = *f.table;
  report::Table w;
  w.id = "cert-identity";
  w.title = "The files, by their SHA-256";
  w.header = {"", "file", "SHA-256"};
  w.rows = {
      {"stand", t.source_file, t.source_sha256},
      {fmt::format("table ({} rows, {:.4g} to {:.4g} deg)", t.rows.size(), t.rows.front().inc_deg, t.reference_inc_deg),
       f.table_file, f.table_sha256},
      {"check", f.check_file, "-"}};
  w.note = fmt::format("Made by {}; the command that made this report is under the report's title.", t.created_by);
  return w;
}

report::Table spec_table(const std::vector<SpecResult>& spec) {
  report::Table s;
  s.id = "cert-spec";
  s.title = "Specification against the check positions (corrected angle - set angle)";
  s.header = {"angle",     "inclination range",  "accuracy (deg)",
              "positions", "mean |error| (deg)", "largest |error| (deg)",
              "result"};
  for (const SpecResult& r : spec)
    s.rows.push_back({spec_angle_name(r.item.angle), range_text(r.item), fmt::format("{:g}", r.item.accuracy_deg),
                      std::to_string(r.positions), r.positions ? fmt::format("{:.3g}", r.mean_deg) : "-",
                      r.positions ? fmt::format("{:.3g}", r.max_deg) : "-",
                      r.positions == 0 ? "FAIL (no check position)"
                      : r.pass         ? "PASS"
                                       : "FAIL"});
  s.note = "PASS: every check position in the range within the accuracy (its largest error at most the accuracy).";
  return s;
}

report::Table limits_verdict_table(const CalibrationTable& t) {
  report::Table v;
  v.id = "cert-limits";
  v.title = "Where the correction holds";
  v.header = {"inclination", "verdict"};
  for (const InclinationVerdict& r : limit_verdicts(*t.limits, t.reference_inc_deg))
    v.rows.push_back({verdict_range_text(r), verdict_label(r.verdict)});
  v.note =
      "dead zone: the inclination is within its own error, no angle to trust; correction helps: the stand's "
      "error is above a frame's noise; within the noise: below it, the correction removes it but gains less "
      "than a frame's scatter; beyond the stand: not calibrated there.";
  return v;
}

report::Table signature_table(const LabFacts& l) {
  report::Table s;
  s.id = "cert-signatures";
  s.title = "Signatures";
  s.header = {"", "name", "signature", "date"};
  s.rows = {{"calibrated by", l.operator_name, "", ""}, {"approved by", "", "", ""}};
  s.style = "signature";
  return s;
}

}  // namespace

LabFacts merged_lab_facts(const LabFacts& table, const LabFacts& over) {
  LabFacts m = table;
  for (const auto& [to, from] : {std::pair<std::string*, const std::string*>{&m.laboratory, &over.laboratory},
                                 {&m.operator_name, &over.operator_name},
                                 {&m.instrument, &over.instrument},
                                 {&m.serial, &over.serial},
                                 {&m.customer, &over.customer},
                                 {&m.date, &over.date}})
    if (!from->empty()) *to = *from;
  if (over.temperature_c) m.temperature_c = over.temperature_c;
  return m;
}

report::Section certificate_section(const CertificateFacts& f) {
  report::Section c;
  c.heading = "Calibration certificate";
  const LabFacts& l = f.lab;
  c.blocks.push_back(report::Paragraph{
      fmt::format("{} {} was calibrated on the stand {}{}; the pages after this one are the evidence.",
                  l.instrument.empty() ? "The inclinometer" : l.instrument,
                  l.serial.empty() ? (f.table->sensor_id.empty() ? std::string() : "serial " + f.table->sensor_id)
                                   : "serial " + l.serial,
                  l.laboratory.empty() ? std::string("of the laboratory") : "of " + l.laboratory,
                  l.date.empty() ? std::string() : " on " + l.date)});
  c.blocks.push_back(who_table(f));
  c.blocks.push_back(identity_table(f));
  if (f.spec.empty()) {
    c.blocks.push_back(report::Paragraph{"Result: no specification given (report --spec): no PASS or FAIL."});
  } else {
    const bool pass = std::all_of(f.spec.begin(), f.spec.end(), [](const SpecResult& r) { return r.pass; });
    std::string failed;
    for (const SpecResult& r : f.spec)
      if (!r.pass) failed += (failed.empty() ? "" : "; ") + spec_item_text(r.item);
    c.blocks.push_back(report::Paragraph{
        pass ? fmt::format("Result: PASS - every item of the specification is met on the check positions, "
                           "corrected by {}.",
                           f.method)
             : fmt::format("Result: FAIL - not met: {}.", failed)});
    c.blocks.push_back(spec_table(f.spec));
  }
  if (f.table->limits)
    c.blocks.push_back(limits_verdict_table(*f.table));
  else
    c.blocks.push_back(report::Paragraph{
        "Where the correction holds: not known - the table has no limits (plumb limits stores them)."});
  c.blocks.push_back(signature_table(l));
  return c;
}

}  // namespace plumb
