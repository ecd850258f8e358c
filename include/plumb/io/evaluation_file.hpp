// plumb/io/evaluation_file.hpp - the JSON summary of an evaluation on check
// positions: what plumb evaluate --json prints, read back by plumb demo and
// plumb report --evaluation (docs/formats.md, "JSON summaries on standard
// output"). The evaluation itself is plumb/core/evaluation.hpp; the
// positions' CSV is plumb/io/check_results_file.hpp.
#pragma once

#include <string>

#include <plumb/core/evaluation.hpp>

namespace plumb {

/// An evaluation as its summary holds it: every method's statistics per
/// band, without the positions.
struct EvaluationSummary {
  std::string table;          ///< the table file evaluated, as named
  std::string check;          ///< the check file evaluated, as named
  std::string accepted_edit;  ///< the table's accepted edit ("" when none)
  /// Its methods, bands (with every method), has_clean and
  /// noise_model_note (empty: no noise model); no positions.
  Evaluation evaluation;
};

// ---- The JSON document: the writer and the reader side by side.

/// {"accepted_edit" (when there is one), "bands", "check", "method" (the
/// first), "methods", "noise_limit": {"clean_readings", "from", "model"},
/// "table"}: keys in alphabetical order, 2-space indentation, an unknown
/// value null, numbers that read back exactly; ends with a newline. A band
/// holds the first method's values beside its raw ones and every method's
/// in "corrected". The evaluation has at least one method.
std::string evaluation_to_json(const EvaluationSummary& summary);
/// Parses a document of evaluation_to_json: every key it writes is required
/// ("accepted_edit" only when present); the methods are correction methods,
/// none twice, "method" the first of them, each band's "corrected" those
/// methods in that order and its first method's values those of
/// "corrected"[0]; angles and their spreads in [0, 180] deg, ratios >= 0,
/// "noise_limit.from" what "clean_readings" and "model" say. A DataError
/// names `file` and the field ("field 'bands[2].corrected[0].tf_mean_deg':
/// missing"); a JSON syntax error the line.
EvaluationSummary evaluation_from_json(const std::string& text, const std::string& file);
/// Reads an evaluation file ("-" = standard input) by evaluation_from_json.
EvaluationSummary read_evaluation_file(const std::string& path);

}  // namespace plumb
