// The table's content digest (made.content_sha256, docs/formats.md "Content
// digest") and the stand file's check against made.source_sha256: the
// canonical form against RFC 8785's own examples, then every command that
// reads a table, run as a user runs it, on a table edited as a user would
// edit it.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <plumb/core/calibration_table.hpp>
#include <plumb/core/error.hpp>
#include <plumb/io/table_file.hpp>

#include "cli_runner.hpp"
#include "io/digest.hpp"

namespace plumb {
namespace {

using test::read_file;
using test::run_plumb;
using test::TempDir;

// ---------------------------------------------------------------- RFC 8785

TEST(CanonicalJson, NumbersAsRfc8785AppendixB) {
  // RFC 8785, Appendix B: IEEE 754 bit patterns and their canonical text.
  const std::vector<std::pair<std::uint64_t, std::string>> samples{
      {0x0000000000000000, "0"},
      {0x8000000000000000, "0"},
      {0x0000000000000001, "5e-324"},
      {0x8000000000000001, "-5e-324"},
      {0x7fefffffffffffff, "1.7976931348623157e+308"},
      {0xffefffffffffffff, "-1.7976931348623157e+308"},
      {0x4340000000000000, "9007199254740992"},
      {0xc340000000000000, "-9007199254740992"},
      {0x4430000000000000, "295147905179352830000"},
      {0x44b52d02c7e14af5, "9.999999999999997e+22"},
      {0x44b52d02c7e14af6, "1e+23"},
      {0x44b52d02c7e14af7, "1.0000000000000001e+23"},
      {0x444b1ae4d6e2ef4e, "999999999999999700000"},
      {0x444b1ae4d6e2ef4f, "999999999999999900000"},
      {0x444b1ae4d6e2ef50, "1e+21"},
      {0x3eb0c6f7a0b5ed8c, "9.999999999999997e-7"},
      {0x3eb0c6f7a0b5ed8d, "0.000001"},
      {0x41b3de4355555553, "333333333.3333332"},
      {0x41b3de4355555554, "333333333.33333325"},
      {0x41b3de4355555555, "333333333.3333333"},
      {0x41b3de4355555556, "333333333.3333334"},
      {0x41b3de4355555557, "333333333.33333343"},
      {0xbecbf647612f3696, "-0.0000033333333333333333"},
      {0x43143ff3c1cb0959, "1424953923781206.2"},
  };
  for (const auto& [bits, expected] : samples) {
    char text[64];
    std::snprintf(text, sizeof text, "[%.17g]", std::bit_cast<double>(bits));  // 17 digits: the exact double
    EXPECT_EQ(canonical_json(text, "n.json"), "[" + expected + "]") << text;
  }
}

TEST(CanonicalJson, Rfc8785Examples) {
  // RFC 8785 sec. 3.2.3 (values, strings, literals) and sec. 3.2.3's sorting
  // example in UTF-16 order; the arrays example of its reference test data.
  EXPECT_EQ(canonical_json(R"({
  "numbers": [333333333.33333329, 1E30, 4.50, 2e-3, 0.000000000000000000000000001],
  "string": "\u20ac$\u000F\u000aA'\u0042\u0022\u005c\\\"\/",
  "literals": [null, true, false]
})",
                           "x.json"),
            "{\"literals\":[null,true,false],\"numbers\":[333333333.3333333,1e+30,4.5,0.002,1e-27],"
            "\"string\":\"\xe2\x82\xac$\\u000f\\nA'B\\\"\\\\\\\\\\\"/\"}");
  EXPECT_EQ(canonical_json("[56, {\"d\": true, \"10\": null, \"1\": [ ]}]", "a.json"),
            "[56,{\"1\":[],\"10\":null,\"d\":true}]");
  // U+1F600 (a surrogate pair, D83D DE00) sorts before U+FB33 in UTF-16, after it in UTF-8.
  EXPECT_EQ(canonical_json("{\"\\ufb33\": 1, \"\\ud83d\\ude00\": 2, \"\\r\": 3, \"1\": 4}", "k.json"),
            "{\"\\r\":3,\"1\":4,\"\xf0\x9f\x98\x80\":2,\"\xef\xac\xb3\":1}");
  EXPECT_THROW((void)canonical_json("[1,", "bad.json"), DataError);
}

TEST(Sha256, FipsExamples) {
  // FIPS 180-2, appendix B.1 (one block), B.2 (two blocks), B.3 (a million
  // 'a'), and the empty message.
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, AgreesWithCoreutilsAtEveryPaddingLength) {
  // Messages of 0 to 200 bytes (every place the padding's 1 bit and length
  // can fall: one block or two, a block boundary) and one of 1 MB, every
  // byte value, against coreutils' sha256sum, an independent implementation.
  TempDir dir;
  std::string text;
  for (std::size_t n = 0; n < 1000000; ++n) text += static_cast<char>((n * 2654435761u) >> 13);
  std::vector<std::size_t> lengths;
  for (std::size_t n = 0; n <= 200; ++n) lengths.push_back(n);
  lengths.push_back(text.size());
  std::string list;
  for (const std::size_t n : lengths) {
    const auto path = dir.path() / ("m" + std::to_string(n));
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(std::fwrite(text.data(), 1, n, f), n);
    std::fclose(f);
    list += " '" + path.string() + "'";
  }
  std::FILE* p = ::popen(("sha256sum" + list).c_str(), "r");
  ASSERT_NE(p, nullptr);
  char line[4096];
  std::size_t k = 0;
  while (std::fgets(line, sizeof line, p)) {
    ASSERT_LT(k, lengths.size());
    EXPECT_EQ(std::string(line, 64), sha256_hex(std::string_view(text).substr(0, lengths[k])))
        << lengths[k] << " bytes";
    ++k;
  }
  EXPECT_EQ(::pclose(p), 0);
  EXPECT_EQ(k, lengths.size());
}

// ---------------------------------------------------------------- a real table

// A stand file and the table calibrate builds from it, once for the suite.
class TableIntegrity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    stand_ = dir_->file("stand.csv");
    table_ = dir_->file("table.json");
    const auto s = run_plumb({"simulate", "stand", "-o", stand_});
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const auto c = run_plumb({"calibrate", stand_, "-o", table_});
    ASSERT_EQ(c.exit_code, 0) << c.err;
    text_ = read_file(table_);
    reading_ = dir_->write("reading.csv", "gx,gy,gz,bx,by,bz\n0.05,0.03,9.8,20000,1000,45000\n0.5,-0.2,9.79,1,2,3\n");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  // `correct` of the reading with table `table`, to standard output.
  static test::CliResult correct(const std::string& table, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"correct", table, reading_, "-o", "-"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_plumb(args);
  }
  static nlohmann::json doc() { return nlohmann::json::parse(text_); }

  static inline TempDir* dir_ = nullptr;
  static inline std::string stand_, table_, text_, reading_;
};

TEST_F(TableIntegrity, TheRecordedDigestIsTheDocumentedRecipe) {
  // docs/formats.md: SHA-256 of the RFC 8785 text of the document less made.content_sha256.
  nlohmann::json j = doc();
  const std::string recorded = j["made"]["content_sha256"];
  j["made"].erase("content_sha256");
  EXPECT_EQ(recorded, sha256_hex(canonical_json(j.dump(), "t.json")));
  EXPECT_EQ(recorded, table_content_sha256(text_, "t.json"));
  EXPECT_EQ(read_table(text_, "t.json", {}).seal, TableSeal::intact);
  // The table names its stand file by the digest of its bytes.
  EXPECT_EQ(j["made"]["source_sha256"], sha256_hex(read_file(stand_)));
}

TEST_F(TableIntegrity, AnEditedNodeOrPmaxIsRefusedByEveryReader) {
  nlohmann::json node = doc();
  const double v = node["rows"][0]["nodes"][3]["dphi_deg"];
  ASSERT_NE(v + 1e-9, v);
  node["rows"][0]["nodes"][3]["dphi_deg"] = v + 1e-9;
  const std::string node_edit = dir_->write("node.json", node.dump(2));
  // P_max edited in the text itself, the rest of the bytes as plumb wrote them.
  std::string pmax_text = text_;
  const auto at = pmax_text.find("\"p_max_deg\": ");
  ASSERT_NE(at, std::string::npos);
  pmax_text.insert(at + 13, "1");  // 7.2 -> 17.2
  const std::string pmax_edit = dir_->write("pmax.json", pmax_text);
  nlohmann::json limit = doc();
  limit["made"]["reference_inc_deg"] = 15.0;
  const std::string made_edit = dir_->write("made.json", limit.dump(2));

  for (const std::string& edited : {node_edit, pmax_edit, made_edit}) {
    const std::string out = dir_->file("out.any");
    const std::vector<std::vector<std::string>> commands{
        {"correct", edited, reading_, "-o", out},
        {"evaluate", edited, reading_},
        {"export", edited, "--format", "c-header", "-o", out},
        {"limits", edited, "--sigma", "1e-4,1e-4,1e-4", "--inc-accuracy", "0.1", "-o", out},
        {"report", edited, "--noise", reading_, "--stand", stand_, "--check", reading_, "-o", out},
    };
    for (const auto& args : commands) {
      const auto r = run_plumb(args);
      EXPECT_EQ(r.exit_code, 1) << args[0] << " " << edited << ": " << r.err;
      EXPECT_EQ(r.err, "plumb: error: " + edited +
                           ": the table was edited since plumb wrote it: its content digest is " +
                           table_content_sha256(read_file(edited), edited) + ", made.content_sha256 says " +
                           doc()["made"]["content_sha256"].get<std::string>() +
                           " (a node, P_max, a limit or another value was changed); give --accept-edited-table to "
                           "use it knowingly\n")
          << args[0];
      EXPECT_FALSE(std::filesystem::exists(out)) << args[0];
    }
  }
  EXPECT_THROW((void)read_table_file(node_edit), DataError);
}

TEST_F(TableIntegrity, AnAcceptedEditIsRecordedInEveryOutput) {
  nlohmann::json node = doc();
  node["rows"][1]["nodes"][0]["dphi_deg"] = node["rows"][1]["nodes"][0]["dphi_deg"].get<double>() + 0.5;
  const std::string edited = dir_->write("accepted.json", node.dump(2));
  const std::string what = edited + ": the table was edited since plumb wrote it";

  const auto c = correct(edited, {"--accept-edited-table"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("# warning: " + what), std::string::npos) << c.out;
  EXPECT_NE(c.err.find("plumb: warning: " + what), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("accepted with --accept-edited-table"), std::string::npos) << c.err;

  const auto e = run_plumb({"export", edited, "--format", "c-header", "-o", "-", "--accept-edited-table"});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_NE(e.out.find(" * WARNING: " + what), std::string::npos) << e.out;

  // limits -o writes the table again: sealed anew, the acceptance kept in it.
  const std::string out = dir_->file("relimited.json");
  const auto l = run_plumb({"limits", edited, "--sigma", "1e-4,1e-4,1e-4", "--inc-accuracy", "0.1", "-o", out, "--json",
                            "--accept-edited-table"});
  ASSERT_EQ(l.exit_code, 0) << l.err;
  EXPECT_NE(nlohmann::json::parse(l.out)["accepted_edit"].get<std::string>().find(what), std::string::npos);
  const TableFile again = read_table_file(out, {});
  EXPECT_EQ(again.seal, TableSeal::intact);
  EXPECT_NE(again.table.accepted_edit.find(what), std::string::npos);
  EXPECT_EQ(again.table.rows[1].nodes[0].dphi_deg, node["rows"][1]["nodes"][0]["dphi_deg"].get<double>());
  const auto c2 = correct(out);
  ASSERT_EQ(c2.exit_code, 0) << c2.err;
  EXPECT_NE(c2.out.find("# warning: " + what), std::string::npos);
}

TEST_F(TableIntegrity, ReindentedOrReorderedKeysAreTheSameTable) {
  const auto reference = correct(table_);
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  // Every object's keys in reverse order, no whitespace; then indented by 7.
  std::function<nlohmann::ordered_json(const nlohmann::json&)> reversed = [&](const nlohmann::json& v) {
    if (v.is_object()) {
      nlohmann::ordered_json o = nlohmann::ordered_json::object();
      for (auto it = v.rbegin(); it != v.rend(); ++it) o[it.key()] = reversed(it.value());
      return o;
    }
    if (v.is_array()) {
      nlohmann::ordered_json a = nlohmann::ordered_json::array();
      for (const auto& e : v) a.push_back(reversed(e));
      return a;
    }
    return nlohmann::ordered_json(v);
  };
  const std::string compact = reversed(doc()).dump();
  ASSERT_EQ(compact.find("{\"version\":1"), 0u) << compact.substr(0, 40);
  for (const auto& [name, text] : {std::pair{"compact.json", compact}, std::pair{"wide.json", doc().dump(7)}}) {
    const std::string path = dir_->write(name, text);
    const auto r = correct(path);
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
    std::string expected = reference.out;
    for (std::size_t at = expected.find(table_); at != std::string::npos; at = expected.find(table_, at + path.size()))
      expected.replace(at, table_.size(), path);
    EXPECT_EQ(r.out, expected) << name;
  }
}

TEST_F(TableIntegrity, ATableOfAnOlderPlumbIsReadWithAWarning) {
  nlohmann::json old = doc();
  old["made"].erase("content_sha256");
  old["made"].erase("stand_g_total");
  const std::string path = dir_->write("old.json", old.dump(2));
  const auto r = correct(path);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("plumb: warning: " + path +
                       ": the table has no content digest (made.content_sha256; written by plumb "),
            std::string::npos)
      << r.err;
  EXPECT_EQ(read_table(old.dump(), "old.json", {}).seal, TableSeal::unsealed);
  // The rows are corrected as by the sealed table; only the QC note (the
  // stand's |G| is not in an older table) and the table's name differ.
  const auto sealed = correct(table_);
  auto data = [](const std::string& csv) { return csv.substr(csv.find("\ngx,")); };
  EXPECT_EQ(data(r.out), data(sealed.out));
  // limits -o seals it.
  const std::string out = dir_->file("sealed.json");
  const auto l = run_plumb({"limits", path, "--sigma", "1e-4,1e-4,1e-4", "--inc-accuracy", "0.1", "-o", out});
  ASSERT_EQ(l.exit_code, 0) << l.err;
  EXPECT_EQ(read_table_file(out, {}).seal, TableSeal::intact);
}

TEST_F(TableIntegrity, TheStandFileIsCheckedAgainstTheTable) {
  const auto ok =
      run_plumb({"limits", table_, "--sigma", "1e-4,1e-4,1e-4", "--inc-accuracy", "0.1", "--stand", stand_});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  std::string other_text = read_file(stand_);
  other_text.insert(other_text.find('\n') + 1, "# one more comment\n");
  const std::string other = dir_->write("other_stand.csv", other_text);
  const std::string message = "plumb: error: " + other + ": not the stand file table " + table_ +
                              " was built from: its SHA-256 is " + sha256_hex(other_text) +
                              ", the table's made.source_sha256 is " + sha256_hex(read_file(stand_)) +
                              " (made.source_file '" + stand_ + "')\n";
  const auto l = run_plumb({"limits", table_, "--sigma", "1e-4,1e-4,1e-4", "--inc-accuracy", "0.1", "--stand", other,
                            "-o", dir_->file("never.json")});
  EXPECT_EQ(l.exit_code, 1);
  EXPECT_EQ(l.err, message);
  EXPECT_FALSE(std::filesystem::exists(dir_->file("never.json")));
  // report reads the noise file before the stand file: a real one.
  const std::string record = dir_->file("record.csv"), noise = dir_->file("noise.json");
  ASSERT_EQ(run_plumb({"simulate", "stationary", "--duration", "60", "-o", record}).exit_code, 0);
  ASSERT_EQ(run_plumb({"noise", record, "-o", noise}).exit_code, 0);
  const auto r = run_plumb(
      {"report", table_, "--noise", noise, "--stand", other, "--check", reading_, "-o", dir_->file("never.html")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, message);
  EXPECT_FALSE(std::filesystem::exists(dir_->file("never.html")));
}

// evaluate on the table's own stand file: the errors are of the calibration
// data itself; a warning says so (the file's SHA-256 is made.source_sha256).
TEST_F(TableIntegrity, EvaluateOnTheTablesOwnStandFileWarns) {
  const auto own = run_plumb({"evaluate", table_, stand_});
  ASSERT_EQ(own.exit_code, 0) << own.err;
  EXPECT_NE(own.err.find("plumb: warning: " + stand_ +
                         ": this is the stand file the table was made from (its SHA-256 is the table's "
                         "made.source_sha256)"),
            std::string::npos)
      << own.err;
  const std::string check = dir_->file("check.csv");
  ASSERT_EQ(run_plumb({"simulate", "check", "-o", check}).exit_code, 0);
  const auto other = run_plumb({"evaluate", table_, check});
  ASSERT_EQ(other.exit_code, 0) << other.err;
  EXPECT_EQ(other.err.find("plumb: warning:"), std::string::npos) << other.err;
}

// export without --grid-method exports the table's recorded default method,
// as correct, evaluate and report use it; a default the firmware lacks is
// refused, naming it. --format defaults to c-header, its only format.
TEST_F(TableIntegrity, ExportFollowsTheRecordedDefaultMethod) {
  const std::string recorded = doc()["default_method"]["method"];
  const std::string grid = recorded == "model" ? "model" : "spline";
  const auto by_default = run_plumb({"export", table_, "-o", "-"});
  ASSERT_EQ(by_default.exit_code, 0) << by_default.err;
  const auto given = run_plumb({"export", table_, "--format", "c-header", "--grid-method", grid, "-o", "-"});
  ASSERT_EQ(given.exit_code, 0) << given.err;
  // The same header but for the line that says where the method came from
  // and the command that made it.
  const auto without_method_line = [](std::string h) {
    const auto cmd = h.find(" * Generated by plumb");
    if (cmd != std::string::npos) h.erase(cmd, h.find('\n', cmd) + 1 - cmd);
    const auto at = h.find(" * the table's recorded default method");
    const auto given_at = h.find(" * plumb_table_grid by --grid-method");
    const auto from = at != std::string::npos ? at : given_at;
    if (from == std::string::npos) return h;
    return h.erase(from, h.find('\n', from) + 1 - from);
  };
  EXPECT_NE(by_default.out.find(" * the table's recorded default method, " + recorded + ": plumb_table_"),
            std::string::npos)
      << by_default.out.substr(0, 1200);
  EXPECT_NE(given.out.find(" * plumb_table_grid by --grid-method " + grid +
                           "; the table's recorded default method is " + recorded),
            std::string::npos);
  EXPECT_EQ(without_method_line(by_default.out), without_method_line(given.out));
  // A table whose recorded default is linear (edited, its digest dropped: read with a warning).
  nlohmann::json linear = doc();
  linear["made"].erase("content_sha256");
  linear["default_method"]["method"] = "linear";
  const std::string path = dir_->write("linear.json", linear.dump(2));
  const auto refused = run_plumb({"export", path, "-o", dir_->file("never.h")});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("plumb: error: " + path +
                             ": the table's recorded default method is linear, which the firmware corrector does "
                             "not have: give --grid-method spline or model"),
            std::string::npos)
      << refused.err;
  EXPECT_FALSE(std::filesystem::exists(dir_->file("never.h")));
  const auto spline = run_plumb({"export", path, "--grid-method", "spline", "-o", "-"});
  EXPECT_EQ(spline.exit_code, 0) << spline.err;
}

}  // namespace
}  // namespace plumb
