// src/io/csv_blocks.hpp - the data rows of a samples CSV turned into `plumb
// angles` / `plumb correct` output rows in blocks, on several threads
// (src/io/block_stream.hpp), each row read with its own line number.
//
// This is the fast form of the frame-by-frame path (csv::Reader,
// FrameReader, LogWriter) for one frame per row: the same rows are refused
// with the same messages, and every output row has the same bytes as that
// path writes for it (tests/test_cli_parallel.cpp holds the two to each
// other). Each row: the input fields as read (a line without quotes or blanks
// is copied as it is, the others are written as csv::quote writes their
// fields), then the computed columns (src/io/frame_text.hpp).
#pragma once

#include <cstddef>
#include <istream>
#include <optional>

#include <plumb/core/base_calibration.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/correction_flags.hpp>
#include <plumb/core/qc.hpp>
#include <plumb/core/toolface_conventions.hpp>
#include <plumb/core/uncertainty.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/frames.hpp>

#include "io/block_stream.hpp"
#include "io/frame_text.hpp"

namespace plumb {

struct CsvBlockJob {
  const csv::Reader* reader = nullptr;   ///< the header read; its stream is `in` of correct_csv_blocks
  const FrameReader* frames = nullptr;   ///< the columns (built on `reader`, --average 1, no row read yet)
  const Corrector* corrector = nullptr;  ///< nullptr: angles only (station_angles_block)
  FrameTextFormat format;
  const FlagWords* words = nullptr;
  const FrameQc* qc = nullptr;            ///< nullptr: no QC flags (plumb/core/qc.hpp)
  std::optional<double> declination_deg;  ///< the true azimuths' (nullopt: none)
  BlockStreamOptions stream;
  /// With the corrector: the noise of a row, for the corrected angles'
  /// standard uncertainties (corrected_uncertainty_block); nullptr: none.
  const ReadingNoise* noise = nullptr;
  /// tf_ref's switch inclination, deg (plumb/core/toolface_conventions.hpp).
  const BaseCalibration* base = nullptr;  ///< applied to every frame first (nullptr: none)
  double tf_switch_deg = default_tf_switch_deg;
  /// When set: the rows' flags counted into it (the run's summary line).
  FlagCounts* counts = nullptr;
};

/// Reads the data rows from `in` (the stream after the reader's header),
/// computes each row as a frame and passes the output rows to `write` in
/// input order. DataError at the first bad row (in input order), with the
/// message csv::Reader / FrameReader give for it. Returns the number of data
/// rows.
std::size_t correct_csv_blocks(std::istream& in, const CsvBlockJob& job, const BlockWriter& write);

}  // namespace plumb
