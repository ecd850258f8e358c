// plumb/io/base_file.hpp - BASE.json, the base calibration's file (schema
// "plumb.base", version 1; docs/formats.md lists the keys): the calibration
// of both triads with the standard uncertainty of every parameter, the axis
// mapping it was fitted in, and the fit's quality. The writer and the reader
// sit side by side; nothing else writes or parses it.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include <plumb/core/base_fit.hpp>

namespace plumb {

class OutputScope;  // src/io/output_file.hpp

/// What BASE.json holds besides the fit: where it came from.
struct BaseFileInfo {
  std::string source;                ///< the shots file as given
  std::string source_sha256;         ///< its content's SHA-256 (hex)
  std::string axes;                  ///< AxisMap::to_string of the mapping applied first
  std::vector<std::string> dropped;  ///< shots left out (--drop)
};

/// A base calibration read back: what the commands that apply it need.
struct BaseFile {
  BaseCalibration calibration;
  BaseFileInfo info;
  std::string sha256;  ///< the SHA-256 of BASE.json's own bytes (recorded by whoever applies it)
  std::string file;    ///< its name as given
};

/// Writes the document (2-space indentation, numbers that read back exactly).
void write_base_json(std::ostream& out, const BaseFitResult& fit, const BaseFileInfo& info);
/// Writes it to `path` whole or not at all, held by `outputs` ("-" = standard output).
void write_base_file(const std::string& path, const BaseFitResult& fit, const BaseFileInfo& info, OutputScope& outputs);
/// Parses a whole document. Every calibration key is required; numbers
/// finite; det(matrix) = 1 (to 1e-9), scale and magnitude > 0, the
/// non-linear terms zero where the model has none, at most 0.2 in size, and
/// the ranges of src/io/base_json.hpp (docs/formats.md).
/// DataError names `file` and the field.
BaseFile base_from_json(const std::string& text, const std::string& file);
/// Reads BASE.json ("-" = standard input) by base_from_json.
BaseFile read_base_file(const std::string& path);

}  // namespace plumb
