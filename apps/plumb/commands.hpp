// apps/plumb/commands.hpp - each subcommand registers itself on the CLI11 app.
// A command's callback does the work; it reports bad data by throwing
// plumb::DataError (exit 1) and bad requests by plumb::UsageError (exit 2).
#pragma once

#include <CLI/CLI.hpp>

namespace plumb {
class OutputScope;  // src/io/output_file.hpp
}  // namespace plumb

namespace plumb::cli {

/// The plumb tool's app: its version flag, and every command below
/// registered on it (apps/plumb/main.cpp; fuzz/fuzz_cli_options.cpp parses
/// options with it). Every output a command writes is one of `outputs`,
/// which outlives the app.
void add_commands(CLI::App& app, OutputScope& outputs);

void add_angles(CLI::App& app, OutputScope& outputs);
void add_base(CLI::App& app, OutputScope& outputs);
void add_calibrate(CLI::App& app, OutputScope& outputs);
void add_correct(CLI::App& app, OutputScope& outputs);
void add_demo(CLI::App& app, OutputScope& outputs);
void add_evaluate(CLI::App& app, OutputScope& outputs);
void add_export(CLI::App& app, OutputScope& outputs);
void add_field(CLI::App& app, OutputScope& outputs);
void add_limits(CLI::App& app, OutputScope& outputs);
void add_report(CLI::App& app, OutputScope& outputs);
void add_model(CLI::App& app, OutputScope& outputs);
void add_noise(CLI::App& app, OutputScope& outputs);
void add_simulate(CLI::App& app, OutputScope& outputs);
void add_survey(CLI::App& app, OutputScope& outputs);

}  // namespace plumb::cli
