// plumb demo end to end (docs/report.md): the report renders in headless
// Chromium with all its figures, its numbers come from the run, the
// headline numbers agree with plumb limits and plumb evaluate run by hand,
// and plumb report refuses a broken artifact naming the file and the field.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include <plumb/core/model_run.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/io/check_results_file.hpp>
#include <plumb/io/evaluation_file.hpp>
#include <plumb/io/model_run_file.hpp>

#include "browser_check.hpp"
#include "cli_runner.hpp"
#include "report/process.hpp"

namespace plumb {
namespace {

using test::run_plumb;
using test::TempDir;

// The report's figures in page order: the paper's Figs. 1-5, the residual-error
// model against the table, the paper's Figs. 6-7, every method against the
// noise limit.
const std::vector<std::string> kFigureIds{"fig1",      "fig2", "fig3", "fig4",       "fig5",
                                          "fig-model", "fig6", "fig7", "fig-methods"};
const int kFigures = static_cast<int>(kFigureIds.size());
constexpr double kMinFigureWidthPx = 300, kMinFigureHeightPx = 150;

// The <figure> elements of a report, by id.
std::map<std::string, std::string> figures_of(const std::string& html) {
  std::map<std::string, std::string> out;
  const std::regex open("<figure id=\"(fig[1-7]|fig-model|fig-methods)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), open); it != std::sregex_iterator(); ++it) {
    const auto start = static_cast<std::size_t>(it->position());
    const auto end = html.find("</figure>", start);
    out[(*it)[1]] = html.substr(start, end - start);
  }
  return out;
}

class Demo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    result_ = new test::CliResult(run_plumb({"demo", "-o", dir_->file("demo"), "--seed", "1"}));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete result_;
  }
  static std::string file(const std::string& name) { return dir_->file("demo/" + name); }
  static TempDir* dir_;
  static test::CliResult* result_;
};
TempDir* Demo::dir_ = nullptr;
test::CliResult* Demo::result_ = nullptr;

TEST_F(Demo, RunsAndSaysWhereTheReportIs) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  EXPECT_NE(result_->out.find("report.html"), std::string::npos);
  EXPECT_NE(result_->out.find("theta_lim"), std::string::npos);
  EXPECT_NE(result_->err.find("plumb demo: stationary record"), std::string::npos) << "progress on stderr";
  EXPECT_EQ(figures_of(test::read_file(file("report.html"))).size(), static_cast<std::size_t>(kFigures));
}

TEST_F(Demo, ReportLoadsInHeadlessChromiumWithEveryFigureNonEmpty) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const auto chromium = test::find_chromium();
  if (!chromium) {
    if (std::getenv("CI")) FAIL() << "chromium is not installed (scripts/setup.sh --tests installs it)";
    GTEST_SKIP() << "chromium not installed";
  }
  const auto seen = test::load_in_chromium(*chromium, file("report.html"));
  ASSERT_TRUE(seen.loaded) << seen.error;
  EXPECT_TRUE(seen.console.empty()) << seen.console.front();
  EXPECT_TRUE(seen.external.empty()) << seen.external.front();
  EXPECT_TRUE(seen.broken_anchors.empty()) << seen.broken_anchors.front();
  EXPECT_EQ(seen.scripts, 0);
  ASSERT_EQ(seen.figures.size(), static_cast<std::size_t>(kFigures));
  for (int k = 0; k < kFigures; ++k) {
    const auto& f = seen.figures[k];
    EXPECT_EQ(f.id, kFigureIds[k]);
    EXPECT_GE(f.width_px, kMinFigureWidthPx) << f.id;
    EXPECT_GE(f.height_px, kMinFigureHeightPx) << f.id;
    EXPECT_GE(f.bbox_width, kMinFigureWidthPx) << f.id;
    EXPECT_GT(f.drawn_elements, 10) << f.id;
    EXPECT_TRUE(f.has_caption) << f.id;
  }
}

TEST_F(Demo, HeadlineNumbersAgreeWithLimitsAndEvaluateRunByHand) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const auto lim = run_plumb({"limits", file("table.json"), "--noise", file("noise.json"), "--inc-accuracy",
                              fmt::format("{}", plumb::paper::inc_accuracy_deg), "--json"});  // plumb demo's default
  ASSERT_EQ(lim.exit_code, 0) << lim.err;
  const auto l = nlohmann::json::parse(lim.out);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(result_->out, m, std::regex("theta_lim = ([0-9.]+) deg")));
  EXPECT_NEAR(std::stod(m[1]), l["inc_lim_deg"].get<double>(), 5e-5);
  ASSERT_TRUE(std::regex_search(result_->out, m, std::regex("theta_min = ([0-9.]+) deg")));
  EXPECT_NEAR(std::stod(m[1]), l["inc_min_deg"].get<double>(), 5e-5);

  // The default method: the one the table records, named and starred in the summary.
  const auto table = nlohmann::json::parse(test::read_file(file("table.json")));
  const std::string def = table["default_method"]["method"].get<std::string>();
  EXPECT_NE(result_->out.find("  default method: " + def + " ("), std::string::npos) << result_->out;
  ASSERT_TRUE(std::regex_search(result_->out, m, std::regex("<inc> +raw +limit +(.*)\n")));
  const std::string header = m[1];
  EXPECT_NE(header.find(def + "*"), std::string::npos) << header;

  // Every method per band against the noise limit, as plumb evaluate gives it by hand.
  const auto all = run_plumb({"evaluate", file("table.json"), file("check.csv"), "--method",
                              "spline,triangulation,linear,model", "--noise", file("noise.json"), "--json"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  const auto j = nlohmann::json::parse(all.out);
  const auto bs = j["bands"];
  std::vector<std::string> methods;
  for (const auto& x : j["methods"]) methods.push_back(x.get<std::string>());
  std::string names;
  for (const auto& x : methods) names += " +" + x + (x == def ? "\\*" : "");
  EXPECT_TRUE(std::regex_search(header, std::regex("^" + names.substr(2) + "$"))) << header;
  const std::string cell = " +([0-9.]+) +([0-9.]+)x";
  std::string pattern = "\n +([0-9.]+) +([0-9.]+) +([0-9.]+)";
  for (std::size_t k = 0; k < methods.size(); ++k) pattern += cell;
  const std::regex band(pattern + "(?=\n)");
  std::size_t i = 0;
  for (auto it = std::sregex_iterator(result_->out.begin(), result_->out.end(), band); it != std::sregex_iterator();
       ++it, ++i) {
    ASSERT_LT(i, bs.size());
    const auto& b = bs[i];
    EXPECT_NEAR(std::stod((*it)[1]), b["inc_mean_deg"].get<double>(), 5e-4);
    EXPECT_NEAR(std::stod((*it)[2]), b["tf_raw_mean_deg"].get<double>(), 5e-5);
    EXPECT_NEAR(std::stod((*it)[3]), b["tf_limit_mean_deg"].get<double>(), 5e-5);
    for (std::size_t k = 0; k < methods.size(); ++k) {
      const auto& c = b["corrected"][k];
      EXPECT_EQ(c["method"], methods[k]);
      EXPECT_NEAR(std::stod((*it)[4 + 2 * k]), c["tf_mean_deg"].get<double>(), 5e-5) << methods[k];
      EXPECT_NEAR(std::stod((*it)[5 + 2 * k]), c["tf_to_limit"].get<double>(), 5e-3) << methods[k];
    }
  }
  EXPECT_EQ(i, bs.size()) << "one headline line per band";
  // The report shows the default method's numbers.
  const auto by_default = run_plumb({"evaluate", file("table.json"), file("check.csv"), "--json"});
  ASSERT_EQ(by_default.exit_code, 0) << by_default.err;
  const auto bd = nlohmann::json::parse(by_default.out);
  EXPECT_EQ(bd["method"], def);
  const auto html = test::read_file(file("report.html"));
  char ratio[32];
  std::snprintf(ratio, sizeof ratio, "%.2fx", bd["bands"][0]["tf_ratio"].get<double>());
  EXPECT_NE(html.find(ratio), std::string::npos) << ratio;
}

TEST_F(Demo, FiguresComeFromTheRunNotFromConstants) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const auto other = run_plumb({"demo", "-o", dir_->file("seed2"), "--seed", "2", "--duration", "1800"});
  ASSERT_EQ(other.exit_code, 0) << other.err;
  const auto a = figures_of(test::read_file(file("report.html")));
  const auto b = figures_of(test::read_file(dir_->file("seed2/report.html")));
  ASSERT_EQ(a.size(), static_cast<std::size_t>(kFigures));
  ASSERT_EQ(b.size(), static_cast<std::size_t>(kFigures));
  for (const auto& [id, svg] : a) EXPECT_NE(svg, b.at(id)) << id << " did not change with the seed";
}

TEST_F(Demo, ReportRefusesABrokenArtifactNamingTheFileAndTheField) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const std::string out = dir_->file("never.html");
  auto report = [&](const std::string& noise, const std::string& model) {
    return run_plumb({"report", file("table.json"), "--noise", noise, "--stand", file("stand.csv"), "--check",
                      file("check.csv"), "--model", model, "-o", out});
  };
  auto broken = [&](const std::string& name, const std::string& from, auto change) {
    nlohmann::json j = nlohmann::json::parse(test::read_file(file(from)));
    change(j);
    return dir_->write(name, j.dump(2));
  };
  const auto noise = broken("noise_no_sweep_sigma.json", "noise.json",
                            [](nlohmann::json& j) { j["accelerometer"]["sweep"][1].erase("sigma"); });
  auto r = report(noise, file("model.json"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "plumb: error: " + noise + ": field 'accelerometer.sweep[1].sigma': missing\n");
  const auto model =
      broken("model_no_sigma_inc.json", "model.json", [](nlohmann::json& j) { j["rows"][3].erase("sigma_inc_deg"); });
  r = report(file("noise.json"), model);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "plumb: error: " + model + ": field 'rows[3].sigma_inc_deg': missing\n");
  const auto wrong =
      broken("model_text.json", "model.json", [](nlohmann::json& j) { j["rows"][0]["inc_deg"] = "0.05"; });
  r = report(file("noise.json"), wrong);
  EXPECT_EQ(r.err, "plumb: error: " + wrong + ": field 'rows[0].inc_deg': expected a number\n");
  // A model the report cannot draw on its log axes.
  const auto zero = broken("model_zero.json", "model.json", [](nlohmann::json& j) { j["rows"][0]["inc_deg"] = 0.0; });
  r = report(file("noise.json"), zero);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "plumb: error: " + zero +
                       ": field 'rows[0].inc_deg': 0 deg; the report needs inclinations > 0 in increasing order\n");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(Demo, CommandsShListsEveryStepAndTheStepsOutputsAreWhole) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const std::string script = test::read_file(file("commands.sh"));
  EXPECT_EQ(script.rfind("#!/bin/sh\n", 0), 0u);
  for (const char* step : {"plumb simulate stationary", "plumb noise", "plumb model", "plumb simulate stand",
                           "plumb calibrate", "plumb limits", "plumb simulate check", "plumb evaluate", "plumb report"})
    EXPECT_NE(script.find(std::string("\n") + step + " "), std::string::npos) << step;
  // The files kept from the steps' standard output parse as the documents they are.
  const ModelRun model = read_model_file(file("model.json"));
  EXPECT_EQ(model.method, ModelMethod::monte_carlo);
  EXPECT_EQ(model.rows.size(), 400u);  // --inc 0.05:20:0.05
  const auto limits = nlohmann::json::parse(test::read_file(file("limits.json")));
  EXPECT_TRUE(limits["inc_lim_deg"].is_number());
  const auto evaluation = nlohmann::json::parse(test::read_file(file("evaluation.json")));
  EXPECT_EQ(evaluation["bands"].size(), 6u);
  // The report step's own note reaches standard error after its progress line.
  EXPECT_NE(result_->err.find(" s\nplumb: wrote "), std::string::npos) << result_->err;
}

// The report step shows the evaluation the evaluate steps wrote, read back
// to the bit: the same page as the report that evaluates here, and both
// files read back write the same bytes.
TEST_F(Demo, ReportReadsTheEvaluationEvaluateWrote) {
  ASSERT_EQ(result_->exit_code, 0) << result_->err;
  const std::string script = test::read_file(file("commands.sh"));
  EXPECT_NE(script.find(" --evaluation " + file("evaluation_methods.json") + " --positions " +
                        file("check_positions.csv") + " "),
            std::string::npos)
      << script;
  const std::string here = dir_->file("evaluated_here.html");
  const auto r = run_plumb({"report", file("table.json"), "--noise", file("noise.json"), "--stand", file("stand.csv"),
                            "--check", file("check.csv"), "--model", file("model.json"), "-o", here});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // the same report but for the command each records ("made by plumb report ...")
  const auto without_command = [](std::string html) {
    const auto at = html.find("made by plumb report");
    if (at != std::string::npos) html.erase(at, html.find("</p>", at) - at);
    return html;
  };
  EXPECT_TRUE(without_command(test::read_file(here)) == without_command(test::read_file(file("report.html"))))
      << "the report of the evaluation read back differs from the one evaluated here";
  const std::string json = test::read_file(file("evaluation_methods.json"));
  EXPECT_EQ(evaluation_to_json(evaluation_from_json(json, "evaluation_methods.json")), json);
  const std::string csv = test::read_file(file("check_positions.csv"));
  std::istringstream in(csv);
  std::ostringstream out;
  write_check_results(out, read_check_results(in, "check_positions.csv"), "");
  EXPECT_EQ(out.str(), csv);
}

TEST(DemoUsage, BadOutputDirectoryIsADataError) {
  TempDir dir;
  const auto blocker = dir.write("file", "x");
  const auto r = run_plumb({"demo", "-o", blocker + "/sub"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("plumb: error: "), std::string::npos);
}

// '-' is standard output, not a directory: a usage error that leaves nothing.
TEST(DemoUsage, StandardOutputIsNoDirectory) {
  TempDir dir;
  const auto r = plumb::run_process(
      {"/bin/sh", "-c", "cd \"$1\" && exec \"$0\" demo -o -", test::plumb_executable(), dir.path().string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "plumb: usage: -o: the demo writes a directory of files; '-' (standard output) cannot hold them\n");
  EXPECT_TRUE(test::list_dir(dir.path()).empty());
}

// A directory whose name starts with '-' is passed to every step as ./-NAME
// (else each step would read it as an option), in commands.sh too.
TEST(DemoUsage, ADirectoryNamedLikeAnOptionRunsEveryStep) {
  TempDir dir;
  const auto r = plumb::run_process({"/bin/sh", "-c", "cd \"$1\" && exec \"$0\" demo -o -dash --duration 12.8",
                                     test::plumb_executable(), dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string out = dir.path().string() + "/-dash/";
  EXPECT_TRUE(std::filesystem::exists(out + "report.html"));
  EXPECT_NE(test::read_file(out + "commands.sh").find("plumb noise ./-dash/stationary.csv"), std::string::npos);
}

}  // namespace
}  // namespace plumb
