// plumb/io/model_run_file.hpp - the JSON document of a noise-model run
// (plumb model --json, read by plumb report; docs/formats.md). The run itself
// is plumb/core/model_run.hpp.
#pragma once

#include <string>

#include <plumb/core/model_run.hpp>

namespace plumb {

// ---- The JSON document: the writer and the reader side by side.

/// {"rows": [{"inc_deg", then model_columns(method)}...], "mean_sigma_inc_deg",
/// "method", "samples", "seed", "tf_step_deg", "sigma", "mu", "azi_deg",
/// "dip_deg"[, "mag_sigma"]}: keys in this order, 2-space indentation, an
/// empty value null, numbers that read back exactly; ends with a newline.
std::string model_run_to_json(const ModelRun& run);
/// Parses a document of model_run_to_json: every key it writes for the
/// document's method is required (`mag_sigma` only when present); numbers
/// finite or null where a value may be empty, counts JSON integers >= 0,
/// `method` one of mc, analytic, both. A DataError names `file` and the
/// field ("field 'rows[3].sigma_tf_deg': missing"); a JSON syntax error the line.
ModelRun model_run_from_json(const std::string& text, const std::string& file);
/// Reads a model JSON file ("-" = standard input) by model_run_from_json.
ModelRun read_model_file(const std::string& path);

}  // namespace plumb
