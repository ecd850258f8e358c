// plumb/io/frames.hpp - frames from a log (a samples CSV, docs/formats.md, or a
// LAS well log, docs/logging.md): axis mapping and averaging.
//
// A frame is the mean of N consecutive raw samples (paper: N =
// paper::samples_per_frame gives a frame every 1.6 s at
// paper::sample_period_s). Averaging never crosses a change of the
// `station` column; the last frame of a station may hold fewer than N rows and
// says how many it holds. Triad columns and the source's mean columns (a
// CSV's `t`, `md`; a LAS file's index) are averaged arithmetically; every
// other column (labels, set values) takes the value of the frame's first row,
// unchanged. A row that holds the file's NULL mark in a triad or mean column
// (LAS) is a frame of its own: averaging never crosses it.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <plumb/core/angles.hpp>
#include <plumb/core/axes.hpp>
#include <plumb/core/frame_block.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/row_source.hpp>

namespace plumb {

/// The number of raw samples per frame chosen by inclination (`correct
/// --average auto`), after the paper ("Problem statement"): averaging 100
/// points "is advisable only at small theta, that is, at theta >= 7 deg data
/// can be obtained considerably more often", and the high-frequency noise
/// "yields well to filtering by averaging over a sufficiently large (more than
/// 50) number of points". A frame first averages `inclined` rows; when the
/// inclination of their mean (eq. 2) is below `switch_inc_deg` it goes on to
/// `near_vertical` rows. As with a fixed count, a frame never crosses a change
/// of station (the last frame of a station may hold fewer rows).
struct AutoAverage {
  std::size_t near_vertical = paper::samples_per_frame;        ///< rows per frame below switch_inc_deg
  std::size_t inclined = paper::high_frequency_filter_points;  ///< rows per frame from switch_inc_deg up
  double switch_inc_deg = paper::frequent_frames_inc_deg;
};

struct Frame {
  Vec3<double> G;                   ///< mean accelerometer reading, tool frame, input units (of gx)
  std::optional<Vec3<double>> B;    ///< mean magnetometer reading, when the file has one (units of bx)
  bool has_gravity = true;          ///< false when a gravity value is NULL: G is zero, nothing to compute
  bool null_input = false;          ///< a triad value of the row is NULL (B absent if a magnetic one is)
  std::vector<std::string> fields;  ///< text of every input column for output
  std::size_t line = 0;             ///< line of the frame's first row
  std::size_t count = 0;            ///< raw rows averaged into this frame
};

class FrameReader {
 public:
  /// `average` >= 1 rows per frame (ParameterError "average" otherwise). The
  /// gravity columns of `axes` are required; the magnetic ones are used when
  /// all three are present (one or two of them alone is an error), and
  /// required when `need_magnetic`.
  FrameReader(RowSource& reader, const AxisMap& axes, std::size_t average, bool need_magnetic = false);
  /// Rows per frame by inclination (AutoAverage); ParameterError "average"
  /// unless 1 <= inclined <= near_vertical.
  FrameReader(RowSource& reader, const AxisMap& axes, const AutoAverage& rule, bool need_magnetic = false);

  bool has_magnetic() const noexcept { return has_b_; }
  /// The columns of gx, gy, gz, bx, by, bz (the magnetometer's only when
  /// has_magnetic()), as the mapping resolved them.
  const std::array<std::size_t, 6>& triad_columns() const noexcept { return col_; }
  /// Each channel's factor: the mapping's sign times the source's unit factor.
  const std::array<double, 6>& triad_factors() const noexcept { return sign_; }
  /// The columns parsed as numbers in every row: the triads and the source's
  /// mean columns.
  const std::vector<std::size_t>& number_columns() const noexcept { return mean_cols_; }
  /// Next frame; false at the end. DataError on bad rows. A zero-length
  /// gravity reading is refused here, with its line.
  bool next(Frame& frame);
  /// Refuses frame `i` of a block the angle kernel computed (`triads` its
  /// input, `results` its output) when the kernel found no |G| or no |B|
  /// because the reading's magnitude overflows a double (above 1.8e308, in
  /// the input's units times the unit factor): DataError at `line` naming
  /// the triad's columns. A zero-length G never gets here (next() refuses
  /// it); a zero-length B stays the frame's no_magnetic flag.
  void check_magnitudes(std::size_t line, const TriadBlock& triads, const AnglesBlock& results, std::size_t i) const;
  /// Refuses (DataError at `line`) a frame whose running sum of a triad's
  /// magnitude, or of another mean column, overflows a double; `sum` holds
  /// the sums of number_columns(), in that order (the units not applied).
  void check_sum(std::size_t line, const std::vector<double>& sum) const;

 private:
  bool read_row();
  unsigned null_mask(const csv::Row& row) const;
  RowSource& reader_;
  std::size_t average_;
  std::optional<AutoAverage> auto_;
  std::array<std::size_t, 6> col_{};
  std::array<double, 6> sign_{};  ///< the mapping's sign times the source's unit factor
  bool has_b_ = false;
  std::optional<std::size_t> station_col_;
  std::vector<std::size_t> mean_cols_;  ///< averaged columns (triads, t, md)
  csv::Row pending_;
  bool have_pending_ = false;
};

/// Mean of all rows of each station (all rows of a station belong to one
/// position), for stand and check files.
struct StationMean {
  std::string station;
  std::size_t line = 0;                ///< first line of the station
  std::size_t samples = 0;             ///< rows averaged
  Vec3<double> G;                      ///< mean accelerometer reading, tool frame
  std::optional<Vec3<double>> B;       ///< mean magnetometer reading, if the file has one
  std::vector<std::string> constants;  ///< values of the `constant_columns`, in that order
  /// With `keep_readings`: the gravity reading of each averaged row, tool
  /// frame (the axis map applied), in file order, and its line.
  std::vector<Vec3<double>> readings;
  std::vector<std::size_t> reading_lines;
};

/// Reads a station file: `station` and the gravity columns are required, the
/// magnetic ones when `need_magnetic`; each of `constant_columns` is required
/// and must hold one value throughout a station (DataError naming both lines
/// otherwise). With `average` > 0 a station is the mean of its first `average`
/// rows, and a station with fewer is refused. Stations come in order of first
/// appearance; their rows need not be contiguous. With `keep_readings` each
/// station keeps its rows' gravity readings too.
std::vector<StationMean> read_station_means(RowSource& reader, const AxisMap& axes, bool need_magnetic,
                                            std::size_t average, const std::vector<std::string>& constant_columns,
                                            bool keep_readings = false);

/// The median time step (core/median.hpp: the upper median) between
/// consecutive rows of one station, over every station of a station file
/// read from its first data row: none without a `t` or a `station` column,
/// or when no station has two rows. DataError on a `t` that is no number.
std::optional<double> median_station_step(RowSource& reader);

}  // namespace plumb
