#include "commands.hpp"

#include <fmt/format.h>

#include <plumb/core/version.hpp>

#include "cli_options.hpp"

namespace plumb::cli {

void add_commands(CLI::App& app) {
  app.set_version_flag("--version", fmt::format("plumb {}", plumb::version_string));
  app.require_subcommand(1);
  app.footer("Angles are degrees in every file and option. See `plumb COMMAND --help`.");
  add_angles(app);
  add_calibrate(app);
  add_correct(app);
  add_demo(app);
  add_evaluate(app);
  add_export(app);
  add_limits(app);
  add_report(app);
  add_model(app);
  add_noise(app);
  add_simulate(app);
  // Before any command runs: the checks across its file options, and of
  // every value given.
  app.parse_complete_callback([&app] {
    check_file_options(app);
    refuse_empty_values(app);
  });
}

}  // namespace plumb::cli
