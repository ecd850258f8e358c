// Browser test of the report (docs/report.md, "Tests"): a report with the seven
// figures is rendered to report.html and loaded in headless Chromium, which
// must see all seven figures with a non-empty drawing, nothing loaded from
// outside the file, and no console message. A negative control proves the
// check can fail. Without Chromium the tests skip, unless CI is set (the set-up
// script installs it for tests), where they fail.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <plumb/report/report.hpp>

#include "browser_check.hpp"
#include "cli_runner.hpp"
#include "report_fixture.hpp"

namespace {

using plumb::test::find_chromium;
using plumb::test::PageSeen;

constexpr double kMinFigureWidthPx = 300;  // the page is 52rem wide: a figure spans it
constexpr double kMinFigureHeightPx = 150;
constexpr int kMinDrawnElements = 10;  // axes, ticks and curves are paths

/// Finds Chromium; skips the test when it is absent, unless CI is set.
class ReportInBrowser : public ::testing::Test {
 protected:
  void SetUp() override {
    if (auto c = find_chromium()) {
      chromium_ = *c;
      return;
    }
    const char* ci = std::getenv("CI");
    if (ci && *ci) FAIL() << "chromium not found but CI is set: scripts/setup.sh --tests installs it";
    GTEST_SKIP() << "chromium is not installed (scripts/setup.sh --tests)";
  }
  std::string chromium_;
};

TEST_F(ReportInBrowser, AllSevenFiguresArePresentNonEmptyAndThePageLoadsWithoutErrors) {
  const std::filesystem::path artifacts(PLUMB_REPORT_ARTIFACT_DIR);
  std::filesystem::create_directories(artifacts);
  const auto html = artifacts / "report.html";
  plumb::report::render_html(plumb::test::synthetic_report(), html.string());

  const PageSeen seen = plumb::test::load_in_chromium(chromium_, html);
  EXPECT_TRUE(seen.error.empty()) << seen.error;
  EXPECT_TRUE(seen.loaded);
  EXPECT_EQ(seen.title, "Calibration report: synthetic tool <S/N 0042> & friends");
  EXPECT_EQ(seen.scripts, 0);
  EXPECT_TRUE(seen.external.empty()) << "first: " << seen.external.front();
  EXPECT_TRUE(seen.broken_anchors.empty()) << "first: " << seen.broken_anchors.front();
  EXPECT_TRUE(seen.console.empty()) << "first: " << seen.console.front();
  ASSERT_EQ(seen.figures.size(), 7u);
  for (std::size_t i = 0; i < seen.figures.size(); ++i) {
    const auto& f = seen.figures[i];
    EXPECT_EQ(f.id, "fig" + std::to_string(i + 1));
    EXPECT_GE(f.width_px, kMinFigureWidthPx) << f.id;
    EXPECT_GE(f.height_px, kMinFigureHeightPx) << f.id;
    EXPECT_GE(f.bbox_width, kMinFigureWidthPx) << f.id;
    EXPECT_GE(f.bbox_height, kMinFigureHeightPx) << f.id;
    EXPECT_GE(f.drawn_elements, kMinDrawnElements) << f.id;
    EXPECT_TRUE(f.has_caption) << f.id;
  }

  // A picture for people to look at (build dir, tests/report_artifacts/).
  const auto png = artifacts / "report.png";
  std::filesystem::remove(png);
  const auto console = plumb::test::screenshot_in_chromium(chromium_, html, png, 7000);
  EXPECT_TRUE(console.empty()) << "first: " << console.front();
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 10000u);
}

TEST_F(ReportInBrowser, CheckFlagsAPageWithAScriptErrorAndAnExternalImage) {
  plumb::test::TempDir dir;
  const auto page = dir.write("bad.html",
                              "<!DOCTYPE html><html><head><title>bad</title></head><body>"
                              "<figure id=\"fig1\"><figcaption>empty</figcaption></figure>"
                              "<a href=\"#nowhere\">x</a><img src=\"missing.png\">"
                              "<script>undefined_function();</script></body></html>");
  const PageSeen seen = plumb::test::load_in_chromium(chromium_, page);
  ASSERT_EQ(seen.figures.size(), 1u);
  EXPECT_EQ(seen.figures[0].drawn_elements, 0);
  EXPECT_EQ(seen.figures[0].width_px, 0);
  EXPECT_EQ(seen.scripts, 1);
  ASSERT_EQ(seen.external.size(), 1u);
  EXPECT_EQ(seen.external[0], "img src=missing.png");
  ASSERT_EQ(seen.broken_anchors.size(), 1u);
  EXPECT_EQ(seen.broken_anchors[0], "#nowhere");
  ASSERT_FALSE(seen.console.empty());
  EXPECT_NE(seen.console[0].find("Uncaught ReferenceError"), std::string::npos) << seen.console[0];
}

}  // namespace
