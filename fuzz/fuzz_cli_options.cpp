// fuzz/fuzz_cli_options.cpp - the option parsing of every plumb command
// (apps/plumb: the app of add_commands, as main() builds it). The input is a
// command line, one argument per line: "correct\nin.csv\n--table\nt.json".
//
// Only the parsing runs: the app's parse-complete callback, which CLI11
// calls once every option is converted and checked and before any command's
// callback (the command's work: files read and written, a model run, a
// simulation), makes the checks across the file options main's makes there
// (check_file_options) and ends the parse with ParsedOnly. (Removing the commands'
// callbacks instead would free the options they own: each command's options
// live in a shared_ptr its callback holds.)
// The target therefore checks what turns the arguments into a command's
// options (CLI11's parser with plumb's checks, such as whole_number() and the
// count and number conversions): an argument list is parsed, or refused with
// a CLI11 parse error (exit 2, or 0 for --help and --version) or a plumb
// error, as main() maps them; never a crash or another exception. The checks
// a command makes in its callback (--sigma triples, ranges the library
// checks) are left to the tests of the commands, which run the tool.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "cli_options.hpp"
#include "commands.hpp"
#include "fuzz_check.hpp"
#include "io/output_file.hpp"
#include "parameter_flags.hpp"

namespace {
struct ParsedOnly {};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = plumb::fuzz::text_of(data, size);
  std::vector<std::string> args{"plumb"};
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    if (end > start || end < text.size()) args.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  if (args.size() > 64) return -1;  // a command line of at most 64 arguments: not worth the corpus
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  CLI::App app{"plumb"};
  plumb::OutputScope outputs;  // no command runs: nothing is written
  plumb::cli::add_commands(app, outputs);
  app.parse_complete_callback([&app] {
    plumb::cli::check_file_options(app);
    throw ParsedOnly{};
  });
  try {
    app.parse(static_cast<int>(args.size()), argv.data());
    plumb::fuzz::fuzz_check(false, "the parse went on past the parse-complete callback");
  } catch (const ParsedOnly&) {
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) (void)app.help();  // --help: main() prints the help
  } catch (const plumb::ParameterError& e) {
    (void)plumb::cli::usage_message(e);
  } catch (const plumb::UsageError&) {
  } catch (const plumb::DataError&) {
  }
  return 0;
}
