// plumb/io/table_file.hpp - the calibration table's file (schema
// plumb.calibration_table, docs/formats.md): the writer, the reader with its
// content digest, and the check of the stand file a table came from. The
// table itself is plumb/core/calibration_table.hpp.
#pragma once

#include <string>
#include <string_view>

#include <plumb/core/calibration_table.hpp>

namespace plumb {

class OutputScope;  // src/io/output_file.hpp

/// The table's file, schema plumb.calibration_table, version 1 (docs/formats.md):
/// JSON with 2-space indentation, keys in alphabetical order, numbers that
/// read back exactly; `limits`, `model` and `default_method` only when the
/// table has them; `made.content_sha256` the table's content digest
/// (table_content_sha256).
std::string table_to_json(const CalibrationTable& table);
/// The content digest of a table document (docs/formats.md, "Content
/// digest"): the SHA-256 (lower-case hex) of the RFC 8785 canonical text
/// (src/io/digest.hpp) of the whole document less `made.content_sha256`.
/// Over values, not bytes: indentation and the order of keys do not change
/// it, any changed value does. DataError naming `file` on a syntax error.
std::string table_content_sha256(const std::string& json_text, const std::string& file);

/// What a table file's own content digest (`made.content_sha256`) says.
enum class TableSeal {
  intact,    ///< it matches: the content is what plumb wrote
  edited,    ///< it does not: the table was changed since plumb wrote it
  unsealed,  ///< there is none: a table of a plumb before content digests
};

struct TableReadOptions {
  /// Read a table whose digest does not match instead of refusing it; its
  /// accepted_edit then says so.
  bool accept_edited = false;
};

/// A table as read, with what its digest said.
struct TableFile {
  CalibrationTable table;
  TableSeal seal = TableSeal::intact;
  /// For edited (accepted) and unsealed: one line for the user, naming the
  /// file ("T.json: the table has no content digest ...").
  std::string warning;
};

/// Reads a table (table_from_json) and checks its content digest: an edited
/// table is a DataError naming `file` ("the table was edited since plumb
/// wrote it: ...") unless options.accept_edited; an unsealed one is read,
/// with a warning. The fields are checked first: a bad field is named as
/// such, edited or not.
TableFile read_table(const std::string& text, const std::string& file, const TableReadOptions& options);
/// read_table of a file ("-" = standard input).
TableFile read_table_file(const std::string& path, const TableReadOptions& options);

/// Checks that the stand file `stand_path` with content `bytes` is the one
/// the table came from (its SHA-256 is made.source_sha256): a DataError
/// naming the stand file and `table_file` otherwise.
void check_table_source(const CalibrationTable& table, const std::string& table_file, const std::string& stand_path,
                        std::string_view bytes);
/// Reads a file of the lab's facts (calibrate and report --lab-file): a JSON
/// object of the keys laboratory, operator, instrument, serial, customer,
/// date (strings) and temperature_c (a number, deg C), each optional, as the
/// table's `lab` holds them. DataError naming the file (and the field) on a
/// syntax error, a key not among them, or a value of the wrong kind.
LabFacts read_lab_facts_file(const std::string& path);
/// Writes table_to_json(table) to `path` whole or not at all ("-" = standard output).
void write_table_file(const std::string& path, const CalibrationTable& table);
/// The same, the output held by `outputs` (the plumb tool's: src/io/output_file.hpp).
void write_table_file(const std::string& path, const CalibrationTable& table, OutputScope& outputs);
/// Parses and validates a table. Every key is required except `units`,
/// `limits`, `limits.inc_upper_deg` and `model` (whose own keys are all
/// required when it is there: one entry per row in `model.rows`, a symmetric
/// 4 x 4 covariance with a diagonal >= 0, gates in [0, 1]) and `default_method`
/// (all of whose keys are required: `method` a method name, every score's
/// `method` a method name or "model_only", scores >= 0); numbers must be finite, integers JSON
/// integers (counts >= 0), rows at least two in increasing inclination, each
/// of at least three nodes with inc in (0, 180), tf in [0, 360), dphi in
/// (-180, 180], the last row the reference tilt. A DataError names `file` and
/// the field ("field 'rows[2].nodes[0].tf_deg': expected a number"); a JSON
/// syntax error names the line. The content digest is checked as read_table
/// checks it with the default options: an edited table is refused, an
/// unsealed one read.
CalibrationTable table_from_json(const std::string& text, const std::string& file);
/// Reads a table file ("-" = standard input) by table_from_json.
CalibrationTable read_table_file(const std::string& path);

}  // namespace plumb
