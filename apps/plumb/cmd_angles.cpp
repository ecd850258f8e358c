// plumb angles IN.csv|IN.las [-o OUT] [--average N|auto] [--curves MAP] [--format las|csv]
// Toolface, inclination, azimuth and the quality figures of every frame
// (the log pipeline without a corrector, src/io/log_pipeline.hpp).
#include <iostream>
#include <memory>

#include "cli_options.hpp"
#include "commands.hpp"
#include "io/input_file.hpp"
#include "log_io.hpp"

namespace plumb::cli {

void add_angles(CLI::App& app, OutputScope& outputs) {
  auto opts = std::make_shared<LogOptions>();
  auto* cmd = app.add_subcommand("angles", "Toolface, inclination, azimuth, |G|, |B| and dip of every frame");
  add_log_options(*cmd, *opts);
  cmd->footer(column_help(false) +
              "\nAngles in degrees; tf and azi in [0,360), inc in [0,180]. An empty value (LAS: NULL) is undefined;\n"
              "flags says why (vertical: no toolface; no_magnetic; null_input: a NULL triad value); LAS FLAG is the "
              "sum of the bits listed in ~O. docs/logging.md.");
  cmd->callback([opts, &outputs] {
    naming_input_on_bad_alloc(opts->input, [&] {
      LogJob job = log_job(*opts, nullptr, {});
      job.no_flags_word = "ok";
      run_log(job, outputs, std::cerr);
    });
  });
}

}  // namespace plumb::cli
