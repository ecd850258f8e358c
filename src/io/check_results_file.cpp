// The check results' CSV; see plumb/io/check_results_file.hpp.
#include "plumb/io/check_results_file.hpp"

#include <fmt/format.h>

#include <array>
#include <optional>

#include <plumb/core/correction_flags.hpp>
#include <plumb/core/error.hpp>
#include <plumb/io/csv.hpp>

#include "core/text_escape.hpp"
#include "io/input_file.hpp"

namespace plumb {

namespace {

// The columns in file order: the station, twelve numbers, the flags and
// four numbers that may be empty.
constexpr std::array<const char*, 18> kColumns{"station",
                                               "inc_deg",
                                               "set_inc",
                                               "set_tf",
                                               "set_azi",
                                               "tf_deg",
                                               "tf_corr_deg",
                                               "azi_deg",
                                               "azi_corr_deg",
                                               "dtf_raw_deg",
                                               "dtf_corr_deg",
                                               "dazi_raw_deg",
                                               "dazi_corr_deg",
                                               "flags",
                                               "dtf_clean_deg",
                                               "dazi_clean_deg",
                                               "tf_limit_model_deg",
                                               "azi_limit_model_deg"};
constexpr std::size_t kFlags = 13, kFirstOptional = 14;

}  // namespace

void write_check_results(std::ostream& out, const std::vector<CheckResult>& positions, const std::string& warning) {
  if (!warning.empty()) out << "# warning: " << one_line(warning) << "\n";
  csv::write_row(out, std::vector<std::string>(kColumns.begin(), kColumns.end()));
  const auto cell = [](const std::optional<double>& v) { return v ? csv::format_number(*v) : std::string(); };
  for (const auto& r : positions) {
    const MethodResult& m = r.first();
    std::vector<std::string> f{r.station};
    for (double v : {r.inc_deg, r.set_inc_deg, r.set_tf_deg, r.set_azi_deg, r.tf_deg, m.tf_corr_deg, r.azi_deg,
                     m.azi_corr_deg, r.dtf_raw_deg, m.dtf_corr_deg, r.dazi_raw_deg, m.dazi_corr_deg})
      f.push_back(csv::format_number(v));
    f.push_back(correction_flag_words(m.flags));
    for (const auto& v : {r.dtf_clean_deg, r.dazi_clean_deg, r.tf_limit_model_deg, r.azi_limit_model_deg})
      f.push_back(cell(v));
    csv::write_row(out, f);
  }
}

namespace {

// One row of the file: the column indices in kColumns' order.
CheckResult check_result(const csv::Reader& reader, const csv::Row& row, const std::array<std::size_t, 18>& col) {
  const auto number = [&](std::size_t k) { return reader.number(row, col[k]); };
  const auto optional = [&](std::size_t k) -> std::optional<double> {
    if (row.fields[col[k]].empty()) return std::nullopt;
    return number(k);
  };
  CheckResult r;
  MethodResult m;
  r.station = row.fields[col[0]];
  r.inc_deg = number(1);
  r.set_inc_deg = number(2);
  r.set_tf_deg = number(3);
  r.set_azi_deg = number(4);
  r.tf_deg = number(5);
  m.tf_corr_deg = number(6);
  r.azi_deg = number(7);
  m.azi_corr_deg = number(8);
  r.dtf_raw_deg = number(9);
  m.dtf_corr_deg = number(10);
  r.dazi_raw_deg = number(11);
  m.dazi_corr_deg = number(12);
  const std::string& words = row.fields[col[kFlags]];
  const auto flags = parse_correction_flag_words(words);
  if (!flags)
    reader.fail(row.line, fmt::format("column 'flags': '{}' is not flag words as correct writes them", words));
  m.flags = *flags;
  r.methods.push_back(m);
  r.dtf_clean_deg = optional(kFirstOptional);
  r.dazi_clean_deg = optional(kFirstOptional + 1);
  r.tf_limit_model_deg = optional(kFirstOptional + 2);
  r.azi_limit_model_deg = optional(kFirstOptional + 3);
  for (std::size_t k = kFirstOptional; k < kColumns.size(); k += 2)
    if (row.fields[col[k]].empty() != row.fields[col[k + 1]].empty())
      reader.fail(row.line, fmt::format("columns '{}' and '{}': both empty or neither", kColumns[k], kColumns[k + 1]));
  return r;
}

}  // namespace

std::vector<CheckResult> read_check_results(std::istream& in, const std::string& file) {
  return naming_input_on_bad_alloc(file, [&] {
    csv::Reader reader(in, file);
    std::array<std::size_t, 18> col{};
    for (std::size_t k = 0; k < kColumns.size(); ++k) col[k] = reader.require(kColumns[k]);
    std::vector<CheckResult> out;
    for (csv::Row row; reader.next(row);) out.push_back(check_result(reader, row, col));
    return out;
  });
}

std::vector<CheckResult> read_check_results_file(const std::string& path) {
  Input in(path);
  return read_check_results(in.stream(), in.name());
}

}  // namespace plumb
