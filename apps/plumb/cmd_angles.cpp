// plumb angles IN.csv|IN.las [-o OUT] [--average N|auto] [--curves MAP] [--format las|csv]
// Toolface, inclination, azimuth and the quality figures of every frame.
#include <memory>
#include <string>

#include <plumb/core/correction.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/frames.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"
#include "log_io.hpp"

namespace plumb::cli {

namespace {
struct AnglesOptions {
  LogOptions log;
  std::string average = "1";  // a whole number, or "auto" (AutoAverage)
};

void run_angles(const AnglesOptions& o, OutputScope& outputs) {
  LogInput in = open_log(o.log);
  const std::optional<std::size_t> average = parse_average(o.average);
  FrameReader frames = open_frames(*in.rows, in.axes, average);
  const bool with_count = !average || *average > 1;
  AtomicOutput out(o.log.output, outputs);
  std::vector<LogColumn> inserted;
  if (with_count) inserted.push_back({"n_avg", "NAVG", "", "raw rows averaged into the frame", {}});
  std::vector<LogColumn> computed = station_columns(in.units);
  computed.push_back(flags_column("ok"));
  const auto writer = open_log_writer(o.log, in, out.stream(), inserted, computed, !with_count);
  note_axes(in, *writer);
  if (!average) note_auto_average(in, *writer);
  const FrameQc qc = resolve_qc(o.log, nullptr, {}, in, *writer);
  const FrameTextFormat format{o.log.digits, false, false};
  const FlagWords words("ok");
  if (block_path(o.log, in, average, 1)) {
    write_csv_blocks(o.log, in, *writer, out, frames, nullptr, qc, format, words);
    out.commit();
    print_messages(in);
    return;
  }
  MagnitudeCheck magnitudes;
  LogValues values;
  Frame frame;
  TriadBlock block;
  AnglesBlock results;
  std::size_t n_frames = 0;
  while (frames.next(frame)) {
    values.text.clear();
    values.flags = frame.null_input ? unsigned(CorrectionFlag::null_input) : 0u;
    values.line = frame.line;
    if (frame.has_gravity) {
      compute_frame(frame, nullptr, qc, frames, block, results);
      append_frame_text(values.text, results, 0, format, words);
      values.flags |= results.flags[0];
      magnitudes.add(results.g_total[0], results.b_total[0], in, *writer);
    } else {
      values.text.assign(computed.size(), std::string());
    }
    if (with_count) frame.fields.push_back(std::to_string(frame.count));
    writer->row(frame.fields, values);
    ++n_frames;
  }
  if (n_frames == 0) in.rows->fail(in.rows->header_line(), "header only: the file has no data rows");
  magnitudes.finish(in, *writer);
  writer->finish();
  out.commit();
  print_messages(in);
}
}  // namespace

void add_angles(CLI::App& app, OutputScope& outputs) {
  auto opts = std::make_shared<AnglesOptions>();
  auto* cmd = app.add_subcommand("angles", "Toolface, inclination, azimuth, |G|, |B| and dip of every frame");
  add_log_options(*cmd, opts->log);
  add_average_option(*cmd, opts->average);
  cmd->footer(
      "Output: the input columns, then inc_deg,tf_deg,azi_deg,gtotal,btotal,dip_deg,flags\n"
      "(n_avg before them with --average N > 1 or auto); in LAS the curves INC,TF,AZI,GTOT,BTOT,DIP,FLAG (NAVG).\n"
      "Angles in degrees; tf and azi in [0,360), inc in [0,180]. An empty value (LAS: NULL) is undefined;\n"
      "flags says why (vertical: no toolface; no_magnetic; null_input: a NULL triad value). docs/logging.md.");
  cmd->callback([opts, &outputs] { naming_input_on_bad_alloc(opts->log.input, [&] { run_angles(*opts, outputs); }); });
}

}  // namespace plumb::cli
