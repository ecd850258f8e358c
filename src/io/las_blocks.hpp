// src/io/las_blocks.hpp - the depth steps of a LAS log turned into `plumb
// angles` / `plumb correct` LAS output rows in blocks, on several threads
// (src/io/block_stream.hpp).
//
// This is the fast form of the frame-by-frame path (LasRows, FrameReader, a
// LAS LogWriter that streams its rows) for one frame per depth step: the same
// steps are refused with the same messages, at the same first one in input
// order, and every output row has the bytes that path writes for it
// (tests/test_las_blocks.cpp holds the two to each other). The depth steps
// are read in input order by the LAS reader itself (LasReader::next, under
// the pipeline's input lock: its decoding, line ends, wrapped steps,
// comments, errors and STRT/STOP/STEP warnings are the reader's), packed
// into blocks of about block_bytes of value texts with each step's own line;
// the threads then parse the triads, compute and format the rows (the row
// text of src/io/well_log_detail.hpp, the computed columns of
// src/io/frame_text.hpp).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include <plumb/core/base_calibration.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/correction_flags.hpp>
#include <plumb/core/qc.hpp>
#include <plumb/core/toolface_conventions.hpp>
#include <plumb/core/uncertainty.hpp>
#include <plumb/io/frames.hpp>
#include <plumb/io/well_log.hpp>

#include "io/block_stream.hpp"
#include "io/frame_text.hpp"

namespace plumb {

/// The |G| and |B| (NaN where a frame has none) of the first frames with a
/// gravity reading, in input order.
using MagnitudeSample = std::function<void(const std::vector<double>& g_total, const std::vector<double>& b_total)>;

struct LasBlockJob {
  LasRows* rows = nullptr;              ///< the header read, no depth step read yet: the steps are read here
  const FrameReader* frames = nullptr;  ///< the columns (built on `rows`, --average 1, no frame read yet)
  /// The output's writer: make_log_writer(LogFormat::las, ..., *rows, ...,
  /// same_rows = true), its notes given, its header not closed yet. Its row
  /// text is the rows' (src/io/well_log_detail.hpp); correct_las_blocks
  /// closes its header before the first row and counts the rows it writes,
  /// so that the caller's finish() afterwards holds them to the input's.
  LogWriter* writer = nullptr;
  const Corrector* corrector = nullptr;   ///< nullptr: angles only (station_angles_block)
  FrameTextFormat format;                 ///< the computed columns, the writer's in order (a flags column included)
  const FrameQc* qc = nullptr;            ///< nullptr: no QC flags (plumb/core/qc.hpp)
  std::optional<double> declination_deg;  ///< the true azimuths' (nullopt: none)
  BlockStreamOptions stream;
  /// How many of the first frames with a gravity reading `before_rows` is
  /// given (MagnitudeCheck::rows in the CLI).
  std::size_t sample_frames = 0;
  /// When set, called once, before the writer's header is closed and so before the
  /// first row is written (for a log without depth steps too), with the
  /// first `sample_frames` frames' |G| and |B| (all of them when the log has
  /// fewer): the caller's notes about them go into the header (the CLI's
  /// median |G| / |B| check). Those frames are read and computed on the
  /// calling thread, then the rest on `stream.threads`.
  MagnitudeSample before_rows;
  /// With the corrector: the noise of a row, for the corrected angles'
  /// standard uncertainties (corrected_uncertainty_block); nullptr: none.
  const ReadingNoise* noise = nullptr;
  /// tf_ref's switch inclination, deg (plumb/core/toolface_conventions.hpp).
  const BaseCalibration* base = nullptr;  ///< applied to every frame first (nullptr: none)
  double tf_switch_deg = default_tf_switch_deg;
  /// When set: the depth steps' flags counted into it (the run's summary line).
  FlagCounts* counts = nullptr;
};

/// Reads the depth steps of `job.rows` to the end, computes each as a frame
/// and passes the output rows to `write` in input order, after the writer's
/// header (written by the writer to its own stream: `write` writes to the
/// same one). DataError at the first bad depth step (in input order, as the
/// frame path finds it), with the message LasReader / LasRows /
/// FrameReader / the writer give for it. Returns the number of depth steps.
std::size_t correct_las_blocks(const LasBlockJob& job, const BlockWriter& write);

}  // namespace plumb
