// The LAS 1.2 / 2.0 reader and writer (docs/las.md) over the corpus of real
// files (lasio's test files, read in place) and synthetic cases. Every
// expected value below was read off the files themselves (by eye and grep),
// not produced by the reader.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <plumb/core/error.hpp>
#include <plumb/io/las.hpp>

namespace plumb {
namespace {

const std::filesystem::path corpus{PLUMB_LAS_CORPUS};

LasFile read_file(const std::string& name) {
  std::ifstream in(corpus / name, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + (corpus / name).string());
  return read_las(in, name);
}

LasFile read_text(const std::string& bytes, const std::string& name = "t.las") {
  std::istringstream in(bytes);
  return read_las(in, name);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::string join_mnemonics(const LasFile& las) {
  std::string s;
  for (const LasCurve& c : las.curves) s += (s.empty() ? "" : " ") + c.mnemonic;
  return s;
}
std::string join_units(const LasFile& las) {
  std::string s;
  for (std::size_t i = 0; i < las.curves.size(); ++i) s += (i ? "|" : "") + las.curves[i].unit;
  return s;
}

bool has_warning(const LasFile& las, const std::string& fragment) {
  return std::any_of(las.warnings.begin(), las.warnings.end(),
                     [&](const std::string& w) { return w.find(fragment) != std::string::npos; });
}

const std::string sample_mnemonics = "DEPT DT RHOB NPHI SFLU SFLA ILM ILD";
const std::string sample_units = "M|US/M|K/M3|V/V|OHMM|OHMM|OHMM|OHMM";
const std::string minimal_mnemonics = "DEPT RHOB NPHI MSFL SFLA ILM ILD SP";
const std::string minimal_units = "M|K/M3|VOL/VOL|OHMM|OHMM|OHMM|OHMM|MV";
const std::string wrapped_mnemonics =
    "DEPT DT RHOB NPHI RX0 RESS RESM RESD SP GR CALI DRHO EATT TPL PEF FFI DCAL RHGF RHGA SPBL GRC PHIA PHID PHIE "
    "PHIN PHIC R0 RWA SW MSI BVW FGAS PIDX FBH FHCC LSWB";
const std::string wrapped_units =
    "M|US/M|K/M|V/V|OHMM|OHMM|OHMM|OHMM|MV|GAPI|MM|K/M3|DBM|NS/M||V/V|MM|K/M3|K/M3|MV|GAPI|V/V|V/V|V/V|V/V|V/V|OHMM|"
    "OHMM||||||||";
const std::string kgs_mnemonics =
    "DEPT GSGR GSTK GST GSK GSTH GSUR NCNPL DLDPL DLDC DLPE DLDN DLCL DLTN IDGR ACCL1 ACCL2 ACTC ACAPL IDIM IDID "
    "IDIDC IDL3 IDTN IDSP MEL1 ME";
const std::string kgs_units =
    "FT|API|API|API|PERCNT|PPM|PPM|PERCNT|PERCNT|GM/CC|B/E|GM/CC|INCHES|LBS|API|INCHES|INCHES|US/FT|PERCNT|OHMM|OHMM|"
    "MMHOS|OHMM|LBS|MVOLT|OHMM|OHMM";
const std::string odd_mnemonics = "DEPT DT ºᶟᵌᴬń NPHI SFLU SFLA ILM ILD";  // the encodings files' RHOB

// A file that reads: what it holds.
struct Readable {
  std::string version;
  bool wrapped;
  std::string mnemonics;  // space-separated
  std::string units;      // '|'-separated
  std::size_t rows;
  std::string first_index, last_index;  // as written
  std::size_t first_data_line;          // 1-based line of the first depth step (0: no rows)
  bool stop_warning;                    // STOP disagrees with the last index value
  std::string null_curve;               // a curve with NULLs ("" = none anywhere)
  std::size_t null_count;               // how many in that curve
  std::size_t null_row;                 // one of them (0-based depth step)
  std::string not_number;               // "" or "CURVE:LINE": numbers() refuses that value
};

// A file that is refused: the line and a part of the message.
struct Refused {
  std::size_t line;
  std::string fragment;
};

const std::map<std::string, Readable> readable = {
    {"1.2_sample.las",
     {"1.2", false, sample_mnemonics, sample_units, 3, "1670.000", "1669.750", 44, false, "", 0, 0, ""}},
    {"1.2_sample_minimal.las",
     {"1.2", false, minimal_mnemonics, minimal_units, 2, "635.0000", "634.8750", 27, true, "", 0, 0, ""}},
    {"1.2_sample_wrapped.las",
     {"1.20", true, wrapped_mnemonics, wrapped_units, 5, "910.000000", "909.500000", 60, false, "DT", 5, 4, ""}},
    {"1001178549.las",
     {"2.0", true, kgs_mnemonics, kgs_units, 5, "1783.5000", "1784.5000", 101, false, "GSGR", 5, 0, ""}},
    {"2.0_sample_2.0.las",
     {"2.0", false, sample_mnemonics, sample_units, 3, "1670.000", "1669.750", 45, false, "", 0, 0, ""}},
    {"2.0_sample_2.0_minimal.las",
     {"2.0", false, minimal_mnemonics, minimal_units, 2, "635.0000", "634.8750", 27, true, "", 0, 0, ""}},
    {"2.0_sample_2.0_tab_dlm.las",
     {"2.0", false, sample_mnemonics, sample_units, 3, "1670.000", "1669.750", 46, false, "", 0, 0, ""}},
    // CRLF lines, but line 7 ends with a lone CR: STOP is line 8 (1660.0000).
    {"2.0_sample_2.0_universal_newline.las",
     {"2.0", false, sample_mnemonics, sample_units, 3, "1670.000", "1669.750", 0, true, "", 0, 0, ""}},
    {"2.0_sample_2.0_wrapped.las",
     {"2.0", true, wrapped_mnemonics, wrapped_units, 2, "910.000000", "909.875000", 60, true, "EATT", 2, 1, ""}},
    {"2.0_sample_2.0_wrong_stop_value.las",
     {"2.0", false, sample_mnemonics, sample_units, 3, "1670.000", "1669.750", 45, true, "", 0, 0, ""}},
    {"blank_line.las", {"2.0", false, "DEPT", "ft", 0, "", "", 0, false, "", 0, 0, ""}},
    {"colon_pick_end.las",
     {"2.0", false, sample_mnemonics, sample_units, 3, "1670.000", "1669.750", 47, true, "", 0, 0, ""}},
    {"colon_pick_start.las",
     {"2.0", false, sample_mnemonics, sample_units, 3, "1670.000", "1669.750", 47, true, "", 0, 0, ""}},
    {"comma_decimal_mark.las",
     {"1.2", false, sample_mnemonics, sample_units, 3, "1670.000", "1669.750", 44, true, "", 0, 0, "SFLU:45"}},
    {"encodings_cp1252.las",
     {"1.2", false, sample_mnemonics, sample_units, 3, "1670.000", "1669.750", 44, true, "", 0, 0, ""}},
    {"encodings_utf16lebom.las",
     {"1.2", false, odd_mnemonics, sample_units, 3, "1670.000", "1669.750", 44, true, "", 0, 0, ""}},
    {"encodings_utf8wbom.las",
     {"1.2", false, odd_mnemonics, sample_units, 3, "1670.000", "1669.750", 44, true, "", 0, 0, ""}},
    {"missing_a_section.las", {"2.0", false, "DEPT", "ft", 0, "", "", 0, false, "", 0, 0, ""}},
    {"missing_null.las",
     {"1.2", false, sample_mnemonics, sample_units, 3, "1670.000", "1669.750", 43, true, "", 0, 0, ""}},
    {"null_policy_ERR.las",
     {"1.2", false, sample_mnemonics, sample_units, 3, "1670.000", "1669.750", 44, true, "SFLA", 1, 2, "RHOB:46"}},
    {"null_policy_dashes.las",
     {"1.2", false, sample_mnemonics, sample_units, 3, "1670.000", "1669.750", 44, true, "SFLA", 1, 2, "RHOB:44"}},
    {"null_policy_null.las",
     {"1.2", false, sample_mnemonics, sample_units, 3, "1670.000", "1669.750", 44, true, "SFLA", 1, 2, "RHOB:46"}},
    {"sample_cyrillic_depth_unit.las",
     {"1.2", false, sample_mnemonics, "метер|US/м|K/M3|V/V|OHMM|OHMM|OHMM|OHMM", 3, "1670.000", "1669.750", 44, true,
      "", 0, 0, ""}},
};

const std::map<std::string, Refused> refused = {
    {"3.0_sample_3.0.las", {2, "LAS 3.0 is not supported"}},
    {"data_characters.las", {41, "index TIME value '00:00:00' is not a number"}},
    {"dodgy_param_sect.las", {31, "is not MNEM.UNIT VALUE : DESCRIPTION"}},
    {"excess_curves.las", {27, "4 values on a data line; the ~C section defines 6 curves"}},
    {"header_only.las", {55, "no ~A (data) section"}},
    {"index_null.las", {30, "is the NULL value"}},
    {"missing_vers.las", {1, "no VERS item"}},
    {"missing_wrap.las", {1, "no WRAP item"}},
    {"mnemonic_duplicate.las", {27, "SFLU defined twice"}},
    {"mnemonic_missing.las", {26, "no mnemonic"}},
    {"not_a_las_file.las", {1, "not a LAS file"}},
    {"null_policy_runon.las", {33, "6 values on a data line; the ~C section defines 7 curves"}},
    {"sample_lastcolblanked.las", {45, "7 values on a data line; the ~C section defines 8 curves"}},
};

TEST(LasCorpus, EveryFileIsInTheTable) {
  std::set<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(corpus))
    if (entry.path().extension() == ".las") files.insert(entry.path().filename().string());
  EXPECT_EQ(files.size(), 36u);
  for (const std::string& f : files) EXPECT_TRUE(readable.count(f) + refused.count(f) == 1) << f;
  EXPECT_EQ(readable.size() + refused.size(), files.size());
}

TEST(LasCorpus, WellFormedFilesRead) {
  for (const auto& [name, want] : readable) {
    SCOPED_TRACE(name);
    const LasFile las = read_file(name);
    EXPECT_EQ(las.version, want.version);
    EXPECT_EQ(las.wrapped, want.wrapped);
    EXPECT_EQ(join_mnemonics(las), want.mnemonics);
    EXPECT_EQ(join_units(las), want.units);
    ASSERT_EQ(las.rows(), want.rows);
    for (const LasCurve& c : las.curves) EXPECT_EQ(c.text.size(), want.rows) << c.mnemonic;
    if (want.rows > 0) {
      EXPECT_EQ(las.curves[0].text.front(), want.first_index);
      EXPECT_EQ(las.curves[0].text.back(), want.last_index);
      if (want.first_data_line) EXPECT_EQ(las.row_lines.front(), want.first_data_line);
    }
    EXPECT_EQ(has_warning(las, "STOP is"), want.stop_warning);
    EXPECT_FALSE(has_warning(las, "STRT is")) << "every readable file's STRT is its first depth";
    for (std::size_t k = 0; k < las.curves.size(); ++k) {
      const std::string where = las.curves[k].mnemonic + ":";
      if (!want.not_number.empty() && want.not_number.rfind(where, 0) == 0) {
        try {
          (void)las.numbers(k);
          ADD_FAILURE() << "numbers() of " << las.curves[k].mnemonic << " should refuse a value";
        } catch (const DataError& e) {
          EXPECT_EQ(e.file(), name);
          EXPECT_EQ(std::to_string(e.line()), want.not_number.substr(where.size()));
        }
        continue;
      }
      const std::vector<std::optional<double>> v = las.numbers(k);
      const std::size_t absent = static_cast<std::size_t>(std::count(v.begin(), v.end(), std::nullopt));
      if (las.curves[k].mnemonic == want.null_curve) {
        EXPECT_EQ(absent, want.null_count);
        EXPECT_FALSE(v[want.null_row].has_value());
      } else if (want.null_curve.empty()) {
        EXPECT_EQ(absent, 0u) << las.curves[k].mnemonic;
      }
    }
  }
}

TEST(LasCorpus, MalformedFilesAreRefusedWithFileAndLine) {
  for (const auto& [name, want] : refused) {
    SCOPED_TRACE(name);
    try {
      (void)read_file(name);
      ADD_FAILURE() << "read";
    } catch (const DataError& e) {
      EXPECT_EQ(e.file(), name);
      EXPECT_EQ(e.line(), want.line) << e.what();
      EXPECT_NE(std::string(e.what()).find(name + ":" + std::to_string(want.line) + ": "), std::string::npos)
          << e.what();
      EXPECT_NE(e.message().find(want.fragment), std::string::npos) << e.what();
    }
  }
}

TEST(LasCorpus, HeaderFieldsAsTheStandardReadsThem) {
  const LasFile v2 = read_file("2.0_sample_2.0.las");
  ASSERT_NE(v2.well_item("COMP"), nullptr);
  EXPECT_EQ(v2.well_item("COMP")->value, "ANY OIL COMPANY INC.");
  EXPECT_EQ(v2.well_item("COMP")->description, "COMPANY");
  EXPECT_EQ(v2.well_item("STRT")->unit, "M");  // "STRT    .M": spaces before the '.'
  EXPECT_EQ(v2.null_text, "-999.25");
  EXPECT_EQ(v2.curves[1].api_code, "60 520 32 00");
  EXPECT_EQ(v2.curves[1].description, "2  SONIC TRANSIT TIME");
  // LAS 1.2: "WELL.                WELL:   ANY ET AL OIL WELL #12"
  const LasFile v12 = read_file("1.2_sample.las");
  EXPECT_TRUE(v12.las12);
  EXPECT_EQ(v12.well_item("WELL")->value, "ANY ET AL OIL WELL #12");
  EXPECT_EQ(v12.well_item("WELL")->description, "WELL");
  EXPECT_EQ(v12.well_item("COMP")->value, "# ANY OIL COMPANY LTD.");
  EXPECT_EQ(v12.well_item("STRT")->value, "1670.000000");
  EXPECT_EQ(v12.well_item("NULL")->value, "-999.2500");
  // Colons inside the value (times) and inside the description.
  for (const char* name : {"colon_pick_end.las", "colon_pick_start.las"}) {
    SCOPED_TRACE(name);
    const LasFile c = read_file(name);
    const LasSection* p = c.section('P');
    ASSERT_NE(p, nullptr);
    std::map<std::string, const LasHeaderItem*> items;
    for (const LasHeaderItem& item : p->items) items[item.mnemonic] = &item;
    ASSERT_TRUE(items.count("TCS") && items.count("TIML"));
    EXPECT_EQ(items["TCS"]->unit, "hh:mm");
    EXPECT_EQ(items["TCS"]->value, "21:30 23-JAN-2001");
    EXPECT_EQ(items["TCS"]->description, "Time Circ. Stopped");
    EXPECT_EQ(items["TIML"]->value, "23:15 23-JAN-2001");
    EXPECT_EQ(items["TIML"]->description,
              std::string(name) == "colon_pick_end.las" ? "Time Logger At Bottom:" : "Time Logger: At Bottom");
    EXPECT_EQ(items["MUD"]->value, "GEL CHEM");
  }
  // ~O kept as free text; the CP1252 byte 0xBA is 'º' (line 41).
  const LasFile cp = read_file("encodings_cp1252.las");
  ASSERT_NE(cp.section('O'), nullptr);
  EXPECT_EQ(cp.section('O')->lines.front(),
            "     Note: ºThe logging tools became stuck at 625 meters causing the data");
  EXPECT_TRUE(cp.section('O')->items.empty());
  // Tab-delimited data: the same values as the space-delimited sample.
  const LasFile tab = read_file("2.0_sample_2.0_tab_dlm.las");
  for (std::size_t k = 0; k < v2.curves.size(); ++k)
    EXPECT_EQ(tab.curves[k].text.strings(), v2.curves[k].text.strings());
  // The wrapped KGS log: the second depth step's GSGR..ILD values from lines 106-110.
  const LasFile kgs = read_file("1001178549.las");
  EXPECT_EQ(kgs.row_lines, (std::vector<std::size_t>{101, 106, 111, 116, 121}));
  EXPECT_EQ(kgs.curves[14].mnemonic, "IDGR");
  EXPECT_EQ(kgs.curves[14].text[1], "49.6767");  // the last value of line 108
  EXPECT_EQ(kgs.curves[15].text[1], "8.3951");   // ACCL1: the first of line 109
  EXPECT_EQ(kgs.curves[26].text[1], "-999.2500");
}

}  // namespace
}  // namespace plumb

namespace plumb {
namespace {

// A small LAS 2.0 file; `eol` ends every line, `sep` separates values.
std::string synthetic(const std::string& eol = "\n", const std::string& sep = " ") {
  std::string s;
  auto line = [&](const std::string& l) { s += l + eol; };
  line("~Version information");
  line(" VERS.   2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0");
  line(" WRAP.   NO  : ONE LINE PER DEPTH STEP");
  line("~Well");
  line(" STRT.M  100.0 : START DEPTH");
  line(" STOP.M  100.2 : STOP DEPTH");
  line(" STEP.M  0.1 : STEP");
  line(" NULL.   -999.25 : NULL VALUE");
  line(" DATE.   01-JAN-2020 12:30:00 : LOG DATE: DAY ONE");
  line("~Curve");
  line("# the curves");
  line(" DEPT.M : DEPTH");
  line(" GX.m/s2 : ACCELERATION X");
  line(" BX.nT : FIELD X");
  line("~Parameter");
  line(" RUN. 1 : RUN NUMBER");
  line("~Other");
  line(" free text: kept");
  line("~A DEPT GX BX");
  line("100.0" + sep + "1.5" + sep + "-999.25");
  line("# a comment in the data");
  line("100.1" + sep + "-1.5e-3" + sep + "20000");
  line("100.2" + sep + "0.000" + sep + "-999.250");
  return s;
}

void expect_synthetic(const LasFile& las) {
  ASSERT_EQ(las.rows(), 3u);
  EXPECT_EQ(join_mnemonics(las), "DEPT GX BX");
  EXPECT_EQ(join_units(las), "M|m/s2|nT");
  EXPECT_EQ(las.curves[1].text.strings(), (std::vector<std::string>{"1.5", "-1.5e-3", "0.000"}));
  EXPECT_EQ(las.curves[2].text.strings(), (std::vector<std::string>{"-999.25", "20000", "-999.250"}));
  const auto bx = las.numbers(2);
  EXPECT_FALSE(bx[0].has_value());
  EXPECT_EQ(bx[1], 20000.0);
  EXPECT_FALSE(bx[2].has_value());
  EXPECT_EQ(las.numbers(1)[1], -1.5e-3);
  EXPECT_EQ(las.row_lines, (std::vector<std::size_t>{20, 22, 23}));
  EXPECT_TRUE(las.warnings.empty()) << las.warnings.front();
  // The value runs to the first ':' followed by a space: times stay in the
  // value, a colon in the description stays there.
  EXPECT_EQ(las.well_item("DATE")->value, "01-JAN-2020 12:30:00");
  EXPECT_EQ(las.well_item("DATE")->description, "LOG DATE: DAY ONE");
}

std::string refusal(const std::string& bytes, const std::string& name = "t.las") {
  try {
    (void)read_text(bytes, name);
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  if (at == std::string::npos) throw std::logic_error("no " + from);
  return s.replace(at, from.size(), to);
}

TEST(LasSynthetic, LineEndsAndDelimiters) {
  for (const char* eol : {"\n", "\r\n", "\r"})
    for (const char* sep : {" ", "\t", " \t  "}) {
      SCOPED_TRACE(testing::Message() << "eol " << (eol[0] == '\r' ? (eol[1] ? "CRLF" : "CR") : "LF") << " sep '" << sep
                                      << "'");
      expect_synthetic(read_text(synthetic(eol, sep)));
    }
}

TEST(LasSynthetic, Encodings) {
  expect_synthetic(read_text("\xEF\xBB\xBF" + synthetic()));  // UTF-8 BOM
  // A CP1252 byte (0xB0, degree sign; 0x80, euro sign) in a description: read as U+00B0 / U+20AC.
  const LasFile cp = read_text(replace(synthetic(), "FIELD X", "FIELD X \xB0 \x80"));
  EXPECT_EQ(cp.curves[2].description, "FIELD X \xC2\xB0 \xE2\x82\xAC");
  // Valid UTF-8 is kept as it is.
  const LasFile u8 = read_text(replace(synthetic(), "FIELD X", "FIELD X \xC2\xB0"));
  EXPECT_EQ(u8.curves[2].description, "FIELD X \xC2\xB0");
  // UTF-16 with a BOM, both byte orders, with a character beyond the BMP.
  const std::string text = replace(synthetic("\r\n"), "FIELD X", "FIELD X \xC2\xB0 \xF0\x9F\x98\x80");
  for (bool le : {true, false}) {
    std::string bytes = le ? "\xFF\xFE" : "\xFE\xFF";
    std::u16string u16;
    for (std::size_t i = 0; i < text.size();) {  // the test's own UTF-8 -> UTF-16
      const auto b = static_cast<unsigned char>(text[i]);
      char32_t cp;
      if (b < 0x80) {
        cp = b;
        i += 1;
      } else if (b < 0xE0) {
        cp = ((b & 0x1F) << 6) | (text[i + 1] & 0x3F);
        i += 2;
      } else if (b < 0xF0) {
        cp = ((b & 0x0F) << 12) | ((text[i + 1] & 0x3F) << 6) | (text[i + 2] & 0x3F);
        i += 3;
      } else {
        cp = ((b & 0x07) << 18) | ((text[i + 1] & 0x3F) << 12) | ((text[i + 2] & 0x3F) << 6) | (text[i + 3] & 0x3F);
        i += 4;
      }
      if (cp >= 0x10000) {
        u16 += static_cast<char16_t>(0xD800 + ((cp - 0x10000) >> 10));
        u16 += static_cast<char16_t>(0xDC00 + ((cp - 0x10000) & 0x3FF));
      } else {
        u16 += static_cast<char16_t>(cp);
      }
    }
    for (char16_t u : u16) {
      const char lo = static_cast<char>(u & 0xFF), hi = static_cast<char>(u >> 8);
      bytes += le ? lo : hi;
      bytes += le ? hi : lo;
    }
    SCOPED_TRACE(le ? "UTF-16LE" : "UTF-16BE");
    const LasFile las = read_text(bytes);
    expect_synthetic(las);
    EXPECT_EQ(las.curves[2].description, "FIELD X \xC2\xB0 \xF0\x9F\x98\x80");
    // A UTF-16 file cut in the middle of a code unit is refused, not misread.
    EXPECT_NE(refusal(bytes.substr(0, bytes.size() - 1)).find("t.las: UTF-16 file with an odd number of bytes"),
              std::string::npos);
  }
}

TEST(LasSynthetic, Las12ValueDescriptionOrder) {
  std::string s = replace(synthetic(), " VERS.   2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0", " VERS.  1.2: CWLS 1.2");
  s = replace(s, " DATE.   01-JAN-2020 12:30:00 : LOG DATE: DAY ONE", " WELL.   WELL:   ANY ET AL 12");
  const LasFile las = read_text(s);
  EXPECT_TRUE(las.las12);
  EXPECT_EQ(las.well_item("WELL")->value, "ANY ET AL 12");
  EXPECT_EQ(las.well_item("WELL")->description, "WELL");
  EXPECT_EQ(las.well_item("STEP")->value, "0.1");    // STRT STOP STEP NULL keep the 2.0 order
  EXPECT_EQ(las.section('P')->items[0].value, "1");  // only ~W is swapped
}

TEST(LasSynthetic, WrappedRows) {
  std::string s = replace(synthetic(), " WRAP.   NO  : ONE LINE PER DEPTH STEP", " WRAP.   YES : MANY LINES");
  const std::size_t data = s.find("~A DEPT GX BX\n") + 14;
  const std::string head = s.substr(0, data);
  const LasFile ok = read_text(head + "100.0\n1.5 -999.25\n100.1\n-1.5e-3\n20000\n100.2 0.000 -999.250\n");
  EXPECT_TRUE(ok.wrapped);
  EXPECT_EQ(ok.curves[1].text.strings(), (std::vector<std::string>{"1.5", "-1.5e-3", "0.000"}));
  EXPECT_EQ(ok.curves[2].text.strings(), (std::vector<std::string>{"-999.25", "20000", "-999.250"}));
  EXPECT_EQ(ok.row_lines, (std::vector<std::size_t>{20, 22, 25}));
  // A line that runs past the depth step's last value (line 21: 100.0 then 3 values).
  EXPECT_EQ(refusal(head + "100.0\n1.5 -999.25 7\n"),
            "t.las:21: wrapped depth step (from line 20) does not add up: 4 values, 3 curves");
  // The file ends inside a depth step.
  EXPECT_EQ(refusal(head + "100.0\n1.5 -999.25\n100.1\n-1.5e-3\n"),
            "t.las:23: truncated: the depth step from line 22 has 2 of 3 values");
}

TEST(LasSynthetic, MalformedInputIsRefusedWithFileAndLine) {
  const std::string s = synthetic();
  EXPECT_EQ(refusal(""), "t.las: empty file: no LAS sections");
  EXPECT_EQ(refusal("\n# only a comment\n\n"), "t.las:3: empty file: no LAS sections");
  EXPECT_EQ(refusal("\x01\x02garbage\xFF\x00zz", "g.las"),
            "g.las:1: not a LAS file: the first section must be ~V (version)");
  EXPECT_EQ(refusal("depth,gx\n1,2\n"), "t.las:1: not a LAS file: the first section must be ~V (version)");
  // Truncated in the header, and in the middle of a data line.
  EXPECT_EQ(refusal(s.substr(0, s.find("~Well"))), "t.las:3: truncated: the file ends after its ~V section");
  EXPECT_EQ(refusal(s.substr(0, s.find("~Parameter"))), "t.las:14: the file has no ~A (data) section");
  EXPECT_EQ(refusal(s.substr(0, s.size() - 9)), "t.las:23: 2 values on a data line; the ~C section defines 3 curves");
  // Wrong curve count, a garbage data line, a section after ~A.
  EXPECT_EQ(refusal(replace(s, "100.1 -1.5e-3 20000", "100.1 -1.5e-3 20000 4")),
            "t.las:22: 4 values on a data line; the ~C section defines 3 curves");
  EXPECT_EQ(refusal(replace(s, "100.1 -1.5e-3 20000", "th!s garbage \x01")),
            "t.las:22: index DEPT value 'th!s' is not a number");
  EXPECT_EQ(refusal(s + "~Other\n"), "t.las:24: a section after the ~A (data) section, which must be last");
  // ~A before ~C.
  const std::string a_first = s.substr(0, s.find("~Curve")) + s.substr(s.find("~A"));
  EXPECT_EQ(refusal(a_first), "t.las:10: ~A (data) section before the ~C (curve) section");
  // LAS 3.0, an unknown version, a bad WRAP, a bad NULL, a bad header line, an unknown section.
  EXPECT_EQ(refusal(replace(s, "VERS.   2.0", "VERS.   3.0")),
            "t.las:2: LAS 3.0 is not supported: plumb reads LAS 1.2 and 2.0");
  EXPECT_EQ(refusal(replace(s, "VERS.   2.0", "VERS.   4.0")), "t.las:2: VERS '4.0': plumb reads LAS 1.2 and 2.0");
  EXPECT_EQ(refusal(replace(s, "WRAP.   NO ", "WRAP.   MAYBE")), "t.las:3: WRAP 'MAYBE' must be YES or NO");
  EXPECT_EQ(refusal(replace(s, "NULL.   -999.25", "NULL.   none")), "t.las:8: NULL value 'none' is not a number");
  EXPECT_EQ(refusal(replace(s, " RUN. 1 : RUN NUMBER", " RUN 1 RUN NUMBER")),
            "t.las:16: header line 'RUN 1 RUN NUMBER' is not MNEM.UNIT VALUE : DESCRIPTION (no '.')");
  EXPECT_EQ(refusal(replace(s, " RUN. 1 : RUN NUMBER", " RUN. 1 RUN NUMBER")),
            "t.las:16: header line 'RUN. 1 RUN NUMBER' has no ':' before its description");
  EXPECT_EQ(refusal(replace(s, "~Other", "~Log_Definition")),
            "t.las:17: unknown section '~Log_Definition' (LAS 2.0 has ~V ~W ~C ~P ~O ~A)");
  EXPECT_EQ(refusal(replace(s, "~Other", "~Well")), "t.las:17: second ~W section");
  // The index holding the NULL value.
  EXPECT_EQ(refusal(replace(s, "100.1 -1.5e-3", "-999.25 -1.5e-3")),
            "t.las:22: index DEPT value '-999.25' is the NULL value: the depth step has no index");
  // Every prefix of the file is refused or read; none crashes.
  for (std::size_t n = 0; n < s.size(); ++n) {
    try {
      (void)read_text(s.substr(0, n));
    } catch (const DataError& e) {
      EXPECT_EQ(e.file(), "t.las");
    }
  }
}

TEST(LasSynthetic, NullIsTheNumberNotTheText) {
  // "-999.250" and "-999.25" are the NULL value; "-999.2501" is a value.
  const LasFile las = read_text(replace(synthetic(), "100.1 -1.5e-3 20000", "100.1 -1.5e-3 -999.2501"));
  const auto bx = las.numbers(2);
  EXPECT_FALSE(bx[0].has_value());
  EXPECT_EQ(bx[1], -999.2501);
  EXPECT_FALSE(bx[2].has_value());
  EXPECT_EQ(las.curves[2].text[2], "-999.250");  // the text as written
}

TEST(LasSynthetic, StartStopStepDisagreementsAreWarnings) {
  const std::string s = synthetic();
  const LasFile strt = read_text(replace(s, "STRT.M  100.0", "STRT.M  99.0"));
  ASSERT_EQ(strt.warnings.size(), 1u);
  EXPECT_EQ(strt.warnings[0], "t.las:5: STRT is 99.0 but the first index value is 100");
  const LasFile stop = read_text(replace(s, "STOP.M  100.2", "STOP.M  100.5"));
  ASSERT_EQ(stop.warnings.size(), 1u);
  EXPECT_EQ(stop.warnings[0], "t.las:6: STOP is 100.5 but the last index value is 100.2");
  const LasFile step = read_text(replace(s, "100.2 0.000", "100.4 0.000"));
  EXPECT_TRUE(has_warning(step, "t.las:7: STEP is 0.1 but the index steps by"));
  EXPECT_TRUE(has_warning(step, "at line 23"));
  // A STEP that is not a number, or none, cannot be checked: said, not passed over.
  const LasFile step_text = read_text(replace(s, "STEP.M  0.1", "STEP.M  abc"));
  ASSERT_EQ(step_text.warnings.size(), 1u);
  EXPECT_EQ(step_text.warnings[0], "t.las:7: STEP 'abc' is not a number");
  const LasFile no_step = read_text(replace(s, "STEP.M  0.1", "XSTP.M  0.1"));
  ASSERT_EQ(no_step.warnings.size(), 1u);
  EXPECT_EQ(no_step.warnings[0], "t.las: the ~W section has no STEP");
  // A time index: the first curve, in seconds.
  std::string t = replace(replace(replace(s, "STRT.M  100.0", "STRT.S  0"), "STOP.M  100.2", "STOP.S  2"),
                          "STEP.M  0.1", "STEP.S  1");
  t = replace(replace(replace(replace(t, " DEPT.M : DEPTH", " TIME.S : TIME"), "100.0 1.5", "0 1.5"), "100.1 -1.5e-3",
                      "1 -1.5e-3"),
              "100.2 0.000", "2 0.000");
  const LasFile time = read_text(t);
  EXPECT_TRUE(time.warnings.empty());
  EXPECT_EQ(time.curves[0].mnemonic, "TIME");
  EXPECT_EQ(time.curves[0].unit, "S");
  EXPECT_EQ(time.numbers(0), (std::vector<std::optional<double>>{0.0, 1.0, 2.0}));
}

LasFile reread(const LasFile& las, const std::vector<LasAppendedCurve>& appended) {
  std::ostringstream out;
  write_las(out, las, appended);
  return read_text(out.str(), "out.las");
}

// Read -> write with two appended curves -> read: every input curve's text
// identical, the header items kept, the appended curves there with their
// units, descriptions and NULLs.
void expect_round_trip(const LasFile& in) {
  const std::size_t rows = in.rows();
  LasAppendedCurve inc{"INC", "deg", "INCLINATION", {}};
  LasAppendedCurve flag{"FLAG", "", "QUALITY FLAGS, BIT 0: NEAR VERTICAL", {}};
  for (std::size_t r = 0; r < rows; ++r) {
    inc.values.push_back(r % 2 == 0 ? std::optional<double>(0.1 * static_cast<double>(r) + 1.0 / 3.0) : std::nullopt);
    flag.values.push_back(static_cast<double>(r % 4));
  }
  const LasFile out = reread(in, {inc, flag});
  EXPECT_EQ(out.version, in.las12 ? "2.0" : in.version);
  EXPECT_FALSE(out.wrapped);
  ASSERT_EQ(out.curves.size(), in.curves.size() + 2);
  ASSERT_EQ(out.rows(), rows);
  for (std::size_t k = 0; k < in.curves.size(); ++k) {
    EXPECT_EQ(out.curves[k].mnemonic, in.curves[k].mnemonic);
    EXPECT_EQ(out.curves[k].unit, in.curves[k].unit);
    EXPECT_EQ(out.curves[k].api_code, in.curves[k].api_code);
    EXPECT_EQ(out.curves[k].description, in.curves[k].description);
    EXPECT_EQ(out.curves[k].text.strings(), in.curves[k].text.strings()) << in.curves[k].mnemonic;
  }
  for (char kind : {'W', 'P'}) {
    const LasSection* a = in.section(kind);
    const LasSection* b = out.section(kind);
    ASSERT_EQ(a == nullptr, b == nullptr);
    if (!a) continue;
    for (const LasHeaderItem& item : a->items) {
      const auto it = std::find_if(b->items.begin(), b->items.end(),
                                   [&](const LasHeaderItem& x) { return x.mnemonic == item.mnemonic; });
      ASSERT_NE(it, b->items.end()) << item.mnemonic;
      EXPECT_EQ(it->unit, item.unit);
      EXPECT_EQ(it->value, item.value) << item.mnemonic;
      EXPECT_EQ(it->description, item.description) << item.mnemonic;
    }
  }
  if (in.section('O')) EXPECT_EQ(out.section('O')->lines, in.section('O')->lines);
  const LasCurve& inc_out = out.curves[in.curves.size()];
  const LasCurve& flag_out = out.curves[in.curves.size() + 1];
  EXPECT_EQ(inc_out.mnemonic, "INC");
  EXPECT_EQ(inc_out.unit, "deg");
  EXPECT_EQ(inc_out.description, "INCLINATION");
  EXPECT_EQ(flag_out.mnemonic, "FLAG");
  EXPECT_EQ(flag_out.unit, "");
  EXPECT_EQ(flag_out.description, "QUALITY FLAGS, BIT 0: NEAR VERTICAL");
  ASSERT_TRUE(out.null_text.has_value());
  const auto inc_values = out.numbers(in.curves.size());
  const auto flag_values = out.numbers(in.curves.size() + 1);
  for (std::size_t r = 0; r < rows; ++r) {
    EXPECT_EQ(inc_values[r], inc.values[r]) << r;  // shortest round-trip text: exact
    if (r % 2 == 1) EXPECT_EQ(inc_out.text[r], *out.null_text);
    EXPECT_EQ(flag_values[r], flag.values[r]);
  }
}

TEST(LasRoundTrip, SyntheticFile) {
  const LasFile in = read_text(synthetic("\r\n", "\t"));
  expect_round_trip(in);
  // The written text itself: 2.0 order, one line per step, NULL for absences.
  std::ostringstream out;
  write_las(out, in, {{"TF", "deg", "TOOLFACE", {12.5, std::nullopt, -0.25}}});
  const std::string text = out.str();
  EXPECT_NE(text.find("TF.deg : TOOLFACE\n~Parameter"), std::string::npos) << text;
  EXPECT_NE(text.find("~A\n100.0 1.5 -999.25 12.5\n100.1 -1.5e-3 20000 -999.25\n100.2 0.000 -999.250 -0.25\n"),
            std::string::npos)
      << text;
}

TEST(LasRoundTrip, EveryReadableCorpusFile) {
  for (const auto& [name, want] : readable) {
    SCOPED_TRACE(name);
    expect_round_trip(read_file(name));
  }
}

TEST(LasRoundTrip, WrappedAnd12InputsBecome20WrapNo) {
  std::ostringstream out;
  write_las(out, read_file("1.2_sample_wrapped.las"), {});
  const std::string text = out.str();
  EXPECT_NE(text.find("VERS.   2.0 : CWLS LOG ASCII STANDARD - VERSION 2.0\n"), std::string::npos);
  EXPECT_NE(text.find("WRAP.   NO : ONE LINE PER DEPTH STEP\n"), std::string::npos);
  // The file's first depth step (lines 60-65), on one line.
  EXPECT_NE(text.find("\n910.000000 -999.2500 2692.7075 0.3140 19.4086 19.4086 13.1709 12.2681 -1.5010 96.5306"),
            std::string::npos);
  // A file without NULL gets one, and the appended absences use it.
  std::ostringstream no_null;
  const LasFile missing = read_file("missing_null.las");
  write_las(no_null, missing, {{"X", "", "", {1.0, std::nullopt, 2.0}}});
  const LasFile back = read_text(no_null.str());
  EXPECT_EQ(back.null_text, "-999.25");
  EXPECT_FALSE(back.numbers(8)[1].has_value());
}

TEST(LasRoundTrip, AppendedCurvesAreChecked) {
  const LasFile in = read_text(synthetic());
  std::ostringstream out;
  auto parameter = [&](const LasAppendedCurve& c) {
    try {
      write_las(out, in, {c});
    } catch (const ParameterError& e) {
      EXPECT_EQ(e.parameter(), "appended");
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(parameter({"TF", "deg", "", {1.0}}), "curve TF has 1 values; the file has 3 depth steps");
  EXPECT_EQ(parameter({"GX", "deg", "", {1.0, 2.0, 3.0}}), "curve GX is already in the file");
  EXPECT_EQ(parameter({"T F", "deg", "", {1.0, 2.0, 3.0}}),
            "curve mnemonic 'T F' must be non-empty, without spaces, '.' or ':'");
  EXPECT_EQ(parameter({"TF", "d g", "", {1.0, 2.0, 3.0}}), "curve TF: unit 'd g' must hold no space or ':'");
  EXPECT_EQ(parameter({"TF", "deg", "a\nb", {1.0, 2.0, 3.0}}), "curve TF: the description must be one line");
}

}  // namespace
}  // namespace plumb

namespace plumb {
namespace {

std::string file_bytes(const std::string& name) {
  std::ifstream in(corpus / name, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A LAS 2.0 input's header comes back line for line: the writer adds the
// appended curves' ~C lines and rewrites nothing else.
TEST(LasRoundTrip, A20HeaderIsWrittenBackAsItWas) {
  const std::string in = file_bytes("2.0_sample_2.0.las");
  std::ostringstream out;
  write_las(out, read_text(in, "2.0_sample_2.0.las"), {{"TF", "deg", "TOOLFACE", {1.0, 2.0, 3.0}}});
  const std::vector<std::string> a = split(in.substr(0, in.find("~A")), '\n');
  const std::vector<std::string> b = split(out.str().substr(0, out.str().find("~A")), '\n');
  ASSERT_EQ(b.size(), a.size() + 1);
  std::vector<std::string> expected = a;
  const auto param = std::find(expected.begin(), expected.end(), "~PARAMETER INFORMATION");
  ASSERT_NE(param, expected.end());
  expected.insert(param, "TF.deg : TOOLFACE");
  EXPECT_EQ(b, expected);
}

// Cut or damaged copies of every corpus file are read or refused with a
// DataError naming the file; none crashes (the library never aborts).
TEST(LasCorpus, DamagedCopiesAreReadOrRefused) {
  std::size_t read = 0, refused_count = 0;
  std::uint32_t state = 12345;
  auto next = [&] { return state = state * 1664525u + 1013904223u; };
  for (const auto& entry : std::filesystem::directory_iterator(corpus)) {
    if (entry.path().extension() != ".las") continue;
    const std::string bytes = file_bytes(entry.path().filename().string());
    for (int k = 0; k < 150; ++k) {
      std::string m = bytes;
      if (k < 50) {
        m.resize(bytes.size() * static_cast<std::size_t>(k) / 50);  // truncated
      } else {
        for (int j = 0; j < 3; ++j) {
          const std::size_t p = next() % m.size();
          if (j == 0) m[p] = static_cast<char>(next() >> 24);
          if (j == 1) m.insert(p, 1, "~.:# \t\r\n\xFF"[next() % 9]);
          if (j == 2) m.erase(p, next() % 8);
          if (m.empty()) break;
        }
      }
      try {
        const LasFile las = read_text(m, "damaged.las");
        for (std::size_t c = 0; c < las.curves.size(); ++c) {
          try {
            (void)las.numbers(c);
          } catch (const DataError& e) {
            EXPECT_EQ(e.file(), "damaged.las");
          }
        }
        ++read;
      } catch (const DataError& e) {
        EXPECT_EQ(e.file(), "damaged.las");
        ++refused_count;
      }
    }
  }
  EXPECT_GT(read, 0u);
  EXPECT_GT(refused_count, 0u);
}

}  // namespace
}  // namespace plumb
