// The calibration certificate (plumb/report/certificate.hpp,
// plumb/core/specification.hpp): the specification's syntax and its check on
// hand-made check positions; the lab's facts through calibrate into the table
// (sealed by its digest) and over them report's own; and the report of a
// simulated stand with a specification it meets and one it does not,
// printed to PDF by Chromium: the certificate alone on the first A4 page,
// its text layer holding the certificate's fields.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <plumb/core/error.hpp>
#include <plumb/core/specification.hpp>
#include <plumb/report/certificate.hpp>

#include "browser_check.hpp"
#include "cli_runner.hpp"
#include "parameter_error.hpp"

namespace plumb {
namespace {

using test::run_plumb;
using test::TempDir;

TEST(Specification, ItemsParseWithEitherEndLeftOut) {
  const auto s = parse_spec("tf=0.5@1:, tf=2@0.25:1,inc=0.1,azi=3@:1");
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0], (SpecItem{SpecAngle::toolface, 0.5, 1.0, std::nullopt}));
  EXPECT_EQ(s[1], (SpecItem{SpecAngle::toolface, 2.0, 0.25, 1.0}));
  EXPECT_EQ(s[2], (SpecItem{SpecAngle::inclination, 0.1, 0.0, std::nullopt}));
  EXPECT_EQ(s[3], (SpecItem{SpecAngle::azimuth, 3.0, 0.0, 1.0}));
  EXPECT_EQ(spec_item_text(s[0]), "toolface within 0.5 deg, inclination 1 deg and up");
  EXPECT_EQ(spec_item_text(s[1]), "toolface within 2 deg, inclination 0.25 to 1 deg");
  EXPECT_EQ(spec_item_text(s[2]), "inclination within 0.1 deg, at every inclination");
  EXPECT_EQ(spec_item_text(s[3]), "azimuth within 3 deg, inclination below 1 deg");
}

TEST(Specification, BadItemsAreParameterErrorsNamingThem) {
  for (const char* bad : {"tf", "roll=1", "tf=0", "tf=-1", "tf=x", "tf=1@2", "tf=1@3:2", "tf=1@-1:", "tf=1@0:200", ""})
    test::expect_parameter_error([&] { (void)parse_spec(bad); }, "spec");
  try {
    (void)parse_spec("tf=1,roll=2");
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("'roll=2': the angle 'roll' is not inc, tf or azi"), std::string::npos)
        << e.what();
  }
}

// Positions at 0.5, 2 and 5 deg with known corrected errors.
Evaluation three_positions() {
  Evaluation ev;
  const double incs[] = {0.5, 2.0, 5.0}, tf[] = {1.5, -0.4, 0.3}, inc[] = {0.01, -0.02, 0.005};
  for (int k = 0; k < 3; ++k) {
    CheckResult p;
    p.set_inc_deg = incs[k];
    MethodResult m;
    m.dtf_corr_deg = tf[k];
    m.dinc_corr_deg = inc[k];
    m.dazi_corr_deg = 0.0;
    p.methods.push_back(m);
    ev.positions.push_back(p);
  }
  return ev;
}

TEST(Specification, EveryPositionOfTheRangeWithinTheAccuracyPasses) {
  const auto r = check_spec(three_positions(), parse_spec("tf=0.4@1:,tf=0.39@1:,tf=1@:1,inc=0.02,tf=1@10:"));
  ASSERT_EQ(r.size(), 5u);
  EXPECT_TRUE(r[0].pass);  // 0.4 and 0.3: the largest equal to the accuracy passes
  EXPECT_EQ(r[0].positions, 2u);
  EXPECT_DOUBLE_EQ(r[0].max_deg, 0.4);
  EXPECT_DOUBLE_EQ(r[0].mean_deg, 0.35);
  EXPECT_FALSE(r[1].pass);  // 0.4 > 0.39
  EXPECT_FALSE(r[2].pass);  // 1.5 at 0.5 deg
  EXPECT_EQ(r[2].positions, 1u);
  EXPECT_TRUE(r[3].pass);
  EXPECT_EQ(r[3].positions, 3u);
  EXPECT_FALSE(r[4].pass);  // no position from 10 deg up: nothing shows it
  EXPECT_EQ(r[4].positions, 0u);
}

TEST(Certificate, SaysPassOnlyWhenEveryItemPassesAndNamesWhatFailed) {
  CalibrationTable t;
  t.sensor_id = "SN-7";
  t.source_file = "stand.csv";
  t.source_sha256 = std::string(64, 'a');
  t.reference_inc_deg = 16;
  t.rows.resize(2);
  t.rows[0].inc_deg = 0.25;
  t.rows[1].inc_deg = 16;
  CertificateFacts f;
  f.table = &t;
  f.lab = merged_lab_facts(LabFacts{"Lab A", "Ann", "PL-3", "", "", "2026-12-01", 20.0},
                           LabFacts{"", "Bob", "", "", "DrillCo", "", std::nullopt});
  EXPECT_EQ(f.lab, (LabFacts{"Lab A", "Bob", "PL-3", "", "DrillCo", "2026-12-01", 20.0}));
  f.spec = check_spec(three_positions(), parse_spec("tf=0.4@1:,inc=0.02"));
  const auto text = [](const report::Section& s) {
    std::string out;
    for (const auto& b : s.blocks) {
      if (const auto* p = std::get_if<report::Paragraph>(&b)) out += p->text + "\n";
      if (const auto* tb = std::get_if<report::Table>(&b))
        for (const auto& row : tb->rows)
          for (const auto& cell : row) out += cell + "|";
    }
    return out;
  };
  const std::string pass = text(certificate_section(f));
  EXPECT_NE(pass.find("Result: PASS"), std::string::npos) << pass;
  for (const char* field : {"Lab A", "Bob", "PL-3", "SN-7", "DrillCo", "2026-12-01", "20 deg C", "stand.csv"})
    EXPECT_NE(pass.find(field), std::string::npos) << field;
  f.spec = check_spec(three_positions(), parse_spec("tf=0.39@1:,inc=0.02"));
  const std::string fail = text(certificate_section(f));
  EXPECT_NE(fail.find("Result: FAIL - not met: toolface within 0.39 deg, inclination 1 deg and up.\n"),
            std::string::npos)
      << fail;
  EXPECT_EQ(fail.find("Result: PASS"), std::string::npos);
}

// ---------------------------------------------------------------- the tool

class CertificateOfAStand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto step = [](const std::vector<std::string>& args) {
      const auto r = run_plumb(args);
      ASSERT_EQ(r.exit_code, 0) << r.err;
    };
    step({"simulate", "stationary", "--seed", "1", "--duration", "600", "-o", file("stationary.csv")});
    step({"noise", file("stationary.csv"), "--average", "100", "-o", file("noise.json")});
    const auto model = run_plumb({"model", "--noise", file("noise.json"), "--samples", "400", "--json"});
    ASSERT_EQ(model.exit_code, 0) << model.err;
    dir_->write("model.json", model.out);
    step({"simulate", "stand", "--seed", "2", "-o", file("stand.csv")});
    const std::string lab_file = dir_->write("lab.json", R"({"laboratory": "Stand Lab Ltd", "customer": "DrillCo",
      "instrument": "PL-3 inclinometer", "temperature_c": 21.5})");
    step({"calibrate", file("stand.csv"), "-o", file("table.json"), "--lab-file", lab_file, "--operator", "J. Smith",
          "--serial", "SN-0042", "--date", "2026-12-25"});
    step({"limits", file("table.json"), "--noise", file("noise.json"), "--inc-accuracy", "0.15", "-o",
          file("table.json")});
    step({"simulate", "check", "--seed", "3", "-o", file("check.csv")});
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string file(const std::string& name) { return dir_->file(name); }
  static test::CliResult report(const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args{"report",  file("table.json"), "--noise", file("noise.json"),
                                  "--stand", file("stand.csv"),  "--check", file("check.csv"),
                                  "--model", file("model.json"), "-o",      out};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_plumb(args);
  }
  static TempDir* dir_;
};
TempDir* CertificateOfAStand::dir_ = nullptr;

TEST_F(CertificateOfAStand, TheTableRecordsTheLabsFactsUnderItsDigest) {
  const auto j = nlohmann::json::parse(test::read_file(file("table.json")));
  EXPECT_EQ(j["lab"], nlohmann::json::parse(R"({"laboratory": "Stand Lab Ltd", "customer": "DrillCo",
      "instrument": "PL-3 inclinometer", "temperature_c": 21.5, "operator": "J. Smith", "serial": "SN-0042",
      "date": "2026-12-25"})"));
  // An edited fact is an edited table: refused by every reader.
  nlohmann::json edited = j;
  edited["lab"]["date"] = "2027-01-01";
  const std::string path = dir_->write("edited.json", edited.dump(2));
  const auto e = run_plumb({"evaluate", path, file("check.csv")});
  EXPECT_EQ(e.exit_code, 1);
  EXPECT_NE(e.err.find("the table was edited since plumb wrote it"), std::string::npos) << e.err;
  // A lab file with a key plumb does not know is refused, naming it.
  const std::string typo = dir_->write("typo.json", R"({"operater": "J. Smith"})");
  const auto t = run_plumb({"calibrate", file("stand.csv"), "-o", file("never.json"), "--lab-file", typo});
  EXPECT_EQ(t.exit_code, 1);
  EXPECT_EQ(t.err, "plumb: error: " + typo +
                       ": unknown key 'operater': the lab's facts are laboratory, operator, instrument, serial, "
                       "customer, date and temperature_c\n");
  EXPECT_FALSE(std::filesystem::exists(file("never.json")));
  const auto cold = run_plumb({"calibrate", file("stand.csv"), "-o", file("never.json"), "--temperature", "-300"});
  EXPECT_EQ(cold.exit_code, 2);
}

// A specification the check meets and one it does not, from the same data;
// the certificate is the first printed page, alone.
TEST_F(CertificateOfAStand, APassAndAFailCertificatePrintToPdf) {
  const std::string pass = file("pass.html"), fail = file("fail.html");
  auto r = report(pass, {"--spec", "tf=3@1:,tf=10@0.25:1,inc=0.1", "--customer", "Field Co"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = report(fail, {"--spec", "tf=0.3@1:;inc=0.01"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string pass_html = test::read_file(pass), fail_html = test::read_file(fail);
  EXPECT_NE(pass_html.find("Result: PASS"), std::string::npos);
  EXPECT_NE(fail_html.find("Result: FAIL - not met: toolface within 0.3 deg, inclination 1 deg and up; inclination "
                           "within 0.01 deg, at every inclination."),
            std::string::npos);
  EXPECT_LT(pass_html.find("class=\"certificate\""), pass_html.find("<header>"));  // the report opens with it
  // A bad item is a usage error naming --spec.
  r = report(file("never.html"), {"--spec", "tf=1@3:2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("plumb: usage: --spec: 'tf=1@3:2': ", 0), 0u) << r.err;

  const auto chromium = test::find_chromium();
  const bool ci = std::getenv("CI") && *std::getenv("CI");
  if (!chromium || std::system("command -v pdftotext >/dev/null 2>&1") != 0) {
    if (ci) FAIL() << "chromium or pdftotext missing but CI is set: scripts/setup.sh --tests installs them";
    GTEST_SKIP() << "chromium or pdftotext (poppler-utils) is not installed";
  }
  for (const std::string& html : {pass, fail}) {
    const std::string pdf = html + ".pdf", page1 = html + ".p1.txt", page2 = html + ".p2.txt", info = html + ".info";
    const std::string print = fmt::format(
        "timeout 180 {} --headless --no-sandbox --disable-gpu --no-pdf-header-footer --print-to-pdf='{}' 'file://{}' "
        ">/dev/null 2>&1",
        *chromium, pdf, html);
    ASSERT_EQ(std::system(print.c_str()), 0) << print;
    ASSERT_EQ(std::system(fmt::format("pdfinfo '{}' > '{}'", pdf, info).c_str()), 0);
    const std::string pdf_info = test::read_file(info);
    EXPECT_NE(pdf_info.find("(A4)"), std::string::npos) << pdf_info;
    const auto pages_at = pdf_info.find("Pages:");
    ASSERT_NE(pages_at, std::string::npos);
    const int pages = std::atoi(pdf_info.c_str() + pages_at + 6);
    EXPECT_GE(pages, 10) << "the whole report";
    ASSERT_EQ(std::system(fmt::format("pdftotext -f 1 -l 1 '{}' '{}'", pdf, page1).c_str()), 0);
    ASSERT_EQ(std::system(fmt::format("pdftotext -f 2 -l 2 '{}' '{}'", pdf, page2).c_str()), 0);
    const std::string one = test::read_file(page1), two = test::read_file(page2);
    for (const char* field :
         {"Calibration certificate", "Stand Lab Ltd", "J. Smith", "PL-3 inclinometer", "SN-0042", "2026-12-25",
          "21.5 deg C", "Specification", "Where the correction holds", "Signatures", "approved by", "dead zone"})
      EXPECT_NE(one.find(field), std::string::npos) << html << ": page 1 lacks " << field << "\n" << one;
    EXPECT_NE(one.find(html == pass ? "Result: PASS" : "Result: FAIL"), std::string::npos) << one;
    EXPECT_NE(one.find(html == pass ? "Field Co" : "DrillCo"), std::string::npos);
    // The certificate is alone on its page: the report's title starts page 2.
    EXPECT_EQ(one.find("plumb calibration report"), std::string::npos);
    EXPECT_EQ(two.rfind("plumb calibration report", 0), 0u) << two.substr(0, 200);
  }
}

}  // namespace
}  // namespace plumb
