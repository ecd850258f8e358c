// plumb - command-line front end. Exit codes (docs/cli.md): 0 success, 1 data
// or I/O error (one line "plumb: error: FILE:LINE: what"), 2 usage error (one
// line "plumb: usage: what"; a library parameter out of range is named by the
// flag that sets it, apps/plumb/parameter_flags.cpp). Standard output is
// checked here, once, at the end of every command: a write that failed there
// (a full disk, /dev/full) is exit 1 like any other output's, and then no
// output file is replaced: the renames of the outputs are the last step.
// SIGINT, SIGTERM, SIGHUP, SIGPIPE and SIGXFSZ remove the temporary files of
// unfinished outputs (src/io/output_file.hpp).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include <plumb/core/error.hpp>

#include "cli_options.hpp"
#include "commands.hpp"
#include "core/text_escape.hpp"
#include "io/input_file.hpp"
#include "io/output_file.hpp"
#include "parameter_flags.hpp"

namespace {

int run(int argc, char** argv, plumb::OutputScope& outputs) {
  CLI::App app{"plumb - accurate toolface and azimuth of a borehole inclinometer near vertical"};
  plumb::cli::add_commands(app, outputs);
  plumb::cli::set_command_line(argc, argv);
  try {
    app.parse(argc, argv);
    plumb::cli::print_deferred_messages();
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::cout << app.version() << '\n';
    return 0;
  } catch (const CLI::ParseError& e) {
    // Subcommand help arrives as CallForHelp through the subcommand; other
    // parse errors are usage errors.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "plumb: usage: " << plumb::one_line(e.what()) << "\n";
    return 2;
  } catch (const plumb::ParameterError& e) {
    std::cerr << "plumb: usage: " << plumb::one_line(plumb::cli::usage_message(e)) << "\n";
    return 2;
  } catch (const plumb::UsageError& e) {
    std::cerr << "plumb: usage: " << plumb::one_line(e.what()) << "\n";
    return 2;
  } catch (const plumb::DataError& e) {
    std::cerr << "plumb: error: " << plumb::one_line(e.what()) << "\n";
    return 1;
  } catch (const std::bad_alloc& e) {
    // The stack is unwound: what the command held is freed, the message can
    // be made. The input named is the one read or worked on (io/input_file.hpp).
    const auto* named = dynamic_cast<const plumb::InputOutOfMemory*>(&e);
    const std::string what =
        "out of memory: the command needs more than the process may use (the machine's memory, or ulimit -v)";
    std::cerr << "plumb: error: " << (named ? plumb::one_line(plumb::DataError(named->file(), 0, what).what()) : what)
              << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "plumb: error: " << plumb::one_line(e.what()) << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Every output of the command: renamed into place last, once the command
  // and its standard output have succeeded (src/io/output_file.hpp): a
  // failure anywhere, standard output included, leaves every existing file
  // as it was; a signal removes their temporary files.
  plumb::OutputScope outputs;
  outputs.remove_on_signals();
  plumb::StandardOutput standard_output;
  const int code = run(argc, argv, outputs);
  if (code != 0) return code;  // its one line is printed; ~OutputScope removes the temporary files
  try {
    standard_output.finish();
    outputs.publish();  // the last step: from here a signal no longer ends plumb
  } catch (const plumb::DataError& e) {
    std::cerr << "plumb: error: " << plumb::one_line(e.what()) << "\n";
    return 1;
  }
  return 0;
}
