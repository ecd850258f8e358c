#include "commands.hpp"

#include <fmt/format.h>

#include <plumb/core/version.hpp>

#include "cli_options.hpp"

namespace plumb::cli {

void add_commands(CLI::App& app, OutputScope& outputs) {
  app.set_version_flag("--version", fmt::format("plumb {}", plumb::version_string));
  app.require_subcommand(1);
  app.footer("Angles are degrees in every file and option. See `plumb COMMAND --help`.");
  add_angles(app, outputs);
  add_base(app, outputs);
  add_calibrate(app, outputs);
  add_correct(app, outputs);
  add_demo(app, outputs);
  add_evaluate(app, outputs);
  add_export(app, outputs);
  add_field(app, outputs);
  add_limits(app, outputs);
  add_report(app, outputs);
  add_model(app, outputs);
  add_noise(app, outputs);
  add_simulate(app, outputs);
  add_survey(app, outputs);
  // Before any command runs: the checks across its file options, and of
  // every value given.
  app.parse_complete_callback([&app] {
    check_file_options(app);
    refuse_empty_values(app);
  });
}

}  // namespace plumb::cli
