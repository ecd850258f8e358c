// plumb/report/certificate.hpp - the calibration certificate, the report's
// first page (docs/report.md, "The certificate"): who calibrated what, when
// and where; the stand and the table by their digests; the specification
// with PASS / FAIL per inclination range from the check positions; the
// limits as one verdict per inclination range; a signature block.
#pragma once

#include <string>
#include <vector>

#include <plumb/core/calibration_table.hpp>
#include <plumb/core/evaluation.hpp>
#include <plumb/core/specification.hpp>
#include <plumb/report/report.hpp>

namespace plumb {

/// What the certificate states, gathered by the report.
struct CertificateFacts {
  const CalibrationTable* table = nullptr;  ///< the table (its lab facts, limits, stand digest)
  std::string table_file, table_sha256;     ///< the table's file and the digest of its JSON as plumb writes it
  LabFacts lab;                             ///< the table's lab facts, with those the report was given over them
  std::string method;                       ///< the correction method of the check
  std::string check_file;                   ///< the check file the specification is checked on
  std::vector<SpecResult> spec;             ///< the specification checked (empty: none given)
};

/// `facts.lab` over `table.lab`: each field given in `over` replaces the table's.
LabFacts merged_lab_facts(const LabFacts& table, const LabFacts& over);

/// The certificate page. The overall result is PASS when every item of the
/// specification passes, FAIL otherwise; without a specification it says so.
report::Section certificate_section(const CertificateFacts& facts);

}  // namespace plumb
