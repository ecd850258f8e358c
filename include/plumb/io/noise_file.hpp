// plumb/io/noise_file.hpp - the files of the noise characterization: a
// stationary record (samples CSV) read for plumb noise, and NOISE.json, its
// result (docs/formats.md). The statistics themselves are plumb/core/noise.hpp.
#pragma once

#include <iosfwd>
#include <string>

#include <plumb/core/noise.hpp>

namespace plumb {

class OutputScope;  // src/io/output_file.hpp

/// Reads a samples CSV (gx, gy, gz required; bx, by, bz all or none; t
/// optional, increasing). DataError names file, line, column, value.
StationaryRecord read_stationary_csv(std::istream& in, const std::string& name);

// ---- NOISE.json: schema "plumb.noise", version 1 (docs/formats.md lists the
// keys). The writer and the reader of the whole document sit side by side;
// nothing else writes or parses it.

/// Writes the document: 2-space indentation, keys in the order of
/// docs/formats.md, numbers that read back exactly.
void write_noise_json(std::ostream& out, const NoiseReport& report);
/// Writes the document to `path` whole or not at all ("-" = standard output).
void write_noise_file(const std::string& path, const NoiseReport& report);
/// The same, the output held by `outputs` (the plumb tool's: src/io/output_file.hpp).
void write_noise_file(const std::string& path, const NoiseReport& report, OutputScope& outputs);
/// Parses a whole document: every key written by write_noise_json is
/// required (`magnetometer` only when present); numbers finite, counts JSON
/// integers >= 0, the triads' `sigma` and `mean` equal to their axes', the
/// sigmas in [min_model_sigma, max_model_sigma], period_s in the sample
/// period range (sample_period_problem). A DataError names `file` and the field
/// ("field 'accelerometer.axes[1].sigma': missing"); a JSON syntax error the line.
NoiseReport noise_from_json(const std::string& text, const std::string& file);
/// Reads a NOISE.json file ("-" = standard input) by noise_from_json.
NoiseReport read_noise_file(const std::string& path);

/// noise_summary(noise_from_json(the stream's text, name)).
NoiseSummary parse_noise_json(std::istream& in, const std::string& name);
/// noise_summary(read_noise_file(path)).
NoiseSummary read_noise_json(const std::string& path);

}  // namespace plumb
