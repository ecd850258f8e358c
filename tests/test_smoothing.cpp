// The moving circular mean of corrected curves (plumb/core/smoothing.hpp), the
// frame count chosen by inclination (AutoAverage, plumb/io/frames.hpp), and both
// through `plumb correct --smooth M --average auto`. Truth: the 1/sqrt(M)
// reduction of independent noise, closed-form means of constant and linear
// sequences, and hand-counted frame sizes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <plumb/core/angles.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/smoothing.hpp>
#include <plumb/io/csv.hpp>
#include <plumb/io/frames.hpp>

#include "cli_runner.hpp"

namespace {

using plumb::deg_to_rad;
using plumb::moving_circular_mean;
using plumb::rad_to_deg;
using plumb::wrap_pi;
using Curve = std::vector<std::optional<double>>;

double sd_about(const Curve& c, double truth_rad, std::size_t from, std::size_t to) {
  double s = 0;
  std::size_t n = 0;
  for (std::size_t i = from; i < to; ++i) {
    const double d = wrap_pi(*c[i] - truth_rad);
    s += d * d;
    ++n;
  }
  return std::sqrt(s / static_cast<double>(n));
}

TEST(MovingCircularMean, ReducesSteadyNoiseAsOneOverSqrtM) {
  const double truth = deg_to_rad(123.0), sigma = deg_to_rad(2.0);
  const std::size_t n = 20000;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, sigma);
  Curve raw(n);
  for (auto& a : raw) a = plumb::wrap_2pi(truth + noise(rng));
  const std::vector<std::size_t> one_segment(n, 0);
  const double sd_raw = sd_about(raw, truth, 0, n);
  EXPECT_NEAR(sd_raw / sigma, 1.0, 0.03);
  for (std::size_t m : {5u, 9u, 25u}) {
    const Curve s = moving_circular_mean(raw, one_segment, m);
    ASSERT_EQ(s.size(), n);
    const double ratio = sd_about(s, truth, m, n - m) / sd_raw;  // full windows only
    EXPECT_NEAR(ratio * std::sqrt(double(m)), 1.0, 0.15) << "M = " << m << ": sd ratio " << ratio;
  }
}

TEST(MovingCircularMean, StepAtAStationChangeStaysSharp) {
  // 60 frames at 10 deg, then 60 at 200 deg (a new station), noise 0.5 deg.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, deg_to_rad(0.5));
  Curve raw;
  std::vector<std::size_t> seg;
  for (std::size_t i = 0; i < 120; ++i) {
    raw.push_back(plumb::wrap_2pi(deg_to_rad(i < 60 ? 10.0 : 200.0) + noise(rng)));
    seg.push_back(i < 60 ? 0 : 1);
  }
  const Curve s = moving_circular_mean(raw, seg, 9);
  // Any blending across the step would move the frames next to it by
  // (190 deg) x (the share of the other side) >= 190 / 9 = 21 deg.
  for (std::size_t i = 0; i < 120; ++i) {
    const double level = deg_to_rad(i < 60 ? 10.0 : 200.0);
    EXPECT_LT(std::abs(rad_to_deg(wrap_pi(*s[i] - level))), 1.0) << "frame " << i;
  }
  // Noise-free: every frame keeps its station's value exactly (to rounding).
  Curve clean;
  for (std::size_t i = 0; i < 120; ++i) clean.push_back(deg_to_rad(i < 60 ? 10.0 : 200.0));
  const Curve c = moving_circular_mean(clean, seg, 9);
  EXPECT_NEAR(*c[59], deg_to_rad(10.0), 1e-12);
  EXPECT_NEAR(*c[60], deg_to_rad(200.0), 1e-12);
}

TEST(MovingCircularMean, WrapsAroundZero) {
  Curve raw;
  for (int i = 0; i < 20; ++i) raw.push_back(deg_to_rad(i % 2 ? 359.0 : 1.0));
  const std::vector<std::size_t> seg(raw.size(), 0);
  const Curve s = moving_circular_mean(raw, seg, 5);
  for (std::size_t i = 2; i + 2 < raw.size(); ++i) {
    // Five of 359, 1, 359, 1, 359 (or 1, 359, ...): circular mean +-0.2 deg, never 180.
    const double expect = (i % 2 ? -1.0 : 1.0) * 0.2;
    EXPECT_NEAR(rad_to_deg(wrap_pi(*s[i])), expect, 1e-3) << i;
    EXPECT_GE(*s[i], 0.0);
    EXPECT_LT(*s[i], 2 * std::numbers::pi);
  }
}

TEST(MovingCircularMean, AbsentValuesSplitSegmentsAndStayAbsent) {
  const Curve raw{deg_to_rad(10.0), deg_to_rad(10.0), deg_to_rad(10.0), std::nullopt,
                  deg_to_rad(50.0), deg_to_rad(50.0), deg_to_rad(50.0)};
  const std::vector<std::size_t> seg(raw.size(), 0);
  const Curve s = moving_circular_mean(raw, seg, 5);
  ASSERT_EQ(s.size(), raw.size());
  EXPECT_FALSE(s[3].has_value());
  for (std::size_t i : {0u, 1u, 2u}) EXPECT_NEAR(rad_to_deg(*s[i]), 10.0, 1e-12);
  for (std::size_t i : {4u, 5u, 6u}) EXPECT_NEAR(rad_to_deg(*s[i]), 50.0, 1e-12);
}

TEST(MovingCircularMean, TruncatedWindowOnARamp) {
  // a_i = i deg in one segment of 11 frames, M = 5: inside, the mean of
  // i-2..i+2 is i; at the ends the window keeps only the segment's frames:
  // frame 0 -> mean(0, 1, 2) = 1, frame 1 -> mean(0..3) = 1.5.
  Curve raw;
  for (int i = 0; i < 11; ++i) raw.push_back(deg_to_rad(double(i)));
  const std::vector<std::size_t> seg(raw.size(), 0);
  const Curve s = moving_circular_mean(raw, seg, 5);
  EXPECT_NEAR(rad_to_deg(*s[0]), 1.0, 1e-4);
  EXPECT_NEAR(rad_to_deg(*s[1]), 1.5, 1e-4);
  for (int i = 2; i <= 8; ++i) EXPECT_NEAR(rad_to_deg(*s[std::size_t(i)]), double(i), 1e-9) << i;
  EXPECT_NEAR(rad_to_deg(*s[9]), 8.5, 1e-4);
  EXPECT_NEAR(rad_to_deg(*s[10]), 9.0, 1e-4);
}

TEST(MovingCircularMean, WindowOfOneIsTheIdentity) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 2 * std::numbers::pi);
  Curve raw(500);
  for (auto& a : raw) a = u(rng);
  raw[17].reset();
  std::vector<std::size_t> seg(raw.size());
  for (std::size_t i = 0; i < seg.size(); ++i) seg[i] = i / 37;
  const Curve s = moving_circular_mean(raw, seg, 1);
  ASSERT_EQ(s.size(), raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) EXPECT_EQ(s[i], raw[i]) << i;  // bit for bit
}

TEST(MovingCircularMean, StreamsWithALookAheadOfHalfTheWindow) {
  plumb::MovingCircularMean m(7, 2);
  std::vector<std::optional<double>> out;
  const std::optional<double> v[2] = {1.0, std::nullopt};
  for (int i = 0; i < 3; ++i) {
    m.push(v, i == 0);
    EXPECT_FALSE(m.pop(out)) << "frame 0 needs 3 frames after it";
  }
  m.push(v, false);
  ASSERT_TRUE(m.pop(out));
  EXPECT_NEAR(*out[0], 1.0, 1e-15);
  EXPECT_FALSE(out[1].has_value());
  EXPECT_FALSE(m.pop(out));
  m.finish();
  int rest = 0;
  while (m.pop(out)) ++rest;
  EXPECT_EQ(rest, 3);
}

TEST(MovingCircularMean, RefusesAnEvenOrZeroWindow) {
  EXPECT_THROW(plumb::MovingCircularMean(0, 1), plumb::ParameterError);
  EXPECT_THROW(plumb::MovingCircularMean(4, 1), plumb::ParameterError);
  EXPECT_NO_THROW(plumb::MovingCircularMean(3, 1));
}

// --- AutoAverage ------------------------------------------------------------

// Rows of one station at inclination inc_deg (toolface 0: gy carries the
// horizontal part, eq. 1-2).
void add_rows(std::ostringstream& csv, const std::string& station, double inc_deg, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    csv << station << ",0," << std::sin(deg_to_rad(inc_deg)) << "," << std::cos(deg_to_rad(inc_deg)) << "\n";
}

std::vector<std::size_t> frame_counts(const std::string& text, std::vector<std::string>* stations = nullptr) {
  std::istringstream in(text);
  plumb::csv::Reader reader(in, "log.csv");
  plumb::FrameReader frames(reader, plumb::AxisMap::parse(""), plumb::AutoAverage{});
  plumb::Frame f;
  std::vector<std::size_t> counts;
  while (frames.next(f)) {
    counts.push_back(f.count);
    if (stations) stations->push_back(f.fields[0]);
  }
  return counts;
}

TEST(AutoAverage, ManyRowsNearVerticalFewerFromSevenDegrees) {
  std::ostringstream csv;
  csv << "station,gx,gy,gz\n";
  add_rows(csv, "A", 3.0, 250);   // near vertical: 100, 100, 50 (station end)
  add_rows(csv, "B", 12.0, 120);  // inclined: 50, 50, 20
  add_rows(csv, "C", 6.9, 70);    // just below 7 deg: one frame of all 70
  add_rows(csv, "D", 7.1, 70);    // just above: 50, 20
  std::vector<std::string> st;
  const auto counts = frame_counts(csv.str(), &st);
  EXPECT_EQ(counts, (std::vector<std::size_t>{100, 100, 50, 50, 50, 20, 70, 50, 20}));
  EXPECT_EQ(st, (std::vector<std::string>{"A", "A", "A", "B", "B", "B", "C", "D", "D"}));  // never across a station
}

TEST(AutoAverage, DecidesByTheMeanOfTheFirstRowsOfTheFrame) {
  // 50 rows at 8 deg then 100 at 2 deg in one station: the first frame is
  // judged by its first 50 rows (inclined: 50), the next by rows 51..100
  // (near vertical: 100).
  std::ostringstream csv;
  csv << "station,gx,gy,gz\n";
  add_rows(csv, "A", 8.0, 50);
  add_rows(csv, "A", 2.0, 100);
  EXPECT_EQ(frame_counts(csv.str()), (std::vector<std::size_t>{50, 100}));
}

TEST(AutoAverage, RefusesAnInconsistentRule) {
  std::istringstream in("gx,gy,gz\n0,0,1\n");
  plumb::csv::Reader reader(in, "log.csv");
  EXPECT_THROW(plumb::FrameReader(reader, plumb::AxisMap::parse(""), plumb::AutoAverage{10, 20, 7.0}),
               plumb::ParameterError);
}

// --- plumb correct --smooth / --average auto -----------------------------------

class CorrectSmooth : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new plumb::test::TempDir;
    ASSERT_EQ(plumb::test::run_plumb({"simulate", "stand", "--seed", "5", "-o", dir_->file("stand.csv")}).exit_code, 0);
    const auto r = plumb::test::run_plumb({"calibrate", dir_->file("stand.csv"), "-o", dir_->file("table.json")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // A log: two stations of 400 frames at 3 deg inclination, toolface 40 then
    // 250 deg, Gaussian noise on x and y of 2e-3 g (about 2.2 deg of toolface).
    std::mt19937_64 rng(21);
    std::normal_distribution<double> noise(0.0, 2e-3);
    std::ostringstream csv;
    csv << "station,gx,gy,gz,bx,by,bz\n";
    const double inc = deg_to_rad(3.0);
    for (int st = 0; st < 2; ++st) {
      const double tf = deg_to_rad(st == 0 ? 40.0 : 250.0);
      for (int i = 0; i < 400; ++i)
        csv << (st == 0 ? "S1" : "S2") << "," << std::sin(inc) * std::sin(tf) + noise(rng) << ","
            << std::sin(inc) * std::cos(tf) + noise(rng) << "," << std::cos(inc) << ",20000,3000,45000\n";
    }
    log_ = dir_->write("log.csv", csv.str());
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string correct(std::vector<std::string> extra, const std::string& out) {
    std::vector<std::string> args{"correct", dir_->file("table.json"), log_, "-o", dir_->file(out)};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = plumb::test::run_plumb(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return plumb::test::read_file(dir_->file(out));
  }
  static plumb::test::TempDir* dir_;
  static std::string log_;
};
plumb::test::TempDir* CorrectSmooth::dir_ = nullptr;
std::string CorrectSmooth::log_;

TEST_F(CorrectSmooth, WindowOfOneChangesNothing) {
  EXPECT_EQ(correct({}, "plain.csv"), correct({"--smooth", "1"}, "one.csv"));
}

TEST_F(CorrectSmooth, ReducesNoiseAndKeepsTheStationStep) {
  const std::size_t m = 9;
  const auto t = plumb::test::parse_csv(correct({"--smooth", std::to_string(m)}, "smooth.csv"));
  ASSERT_EQ(t.rows.size(), 800u);
  for (const char* col : {"tf_corr_deg", "azi_corr_deg"}) {
    const std::string smooth = std::string(col).replace(std::string(col).find("_deg"), 4, "_smooth_deg");
    double ratio_sum = 0;
    for (std::size_t st = 0; st < 2; ++st) {
      // The station's level: circular mean of its unsmoothed curve.
      double c = 0, s = 0;
      for (std::size_t i = st * 400; i < st * 400 + 400; ++i) {
        c += std::cos(deg_to_rad(t.num(i, col)));
        s += std::sin(deg_to_rad(t.num(i, col)));
      }
      const double level = std::atan2(s, c);
      double v_raw = 0, v_smooth = 0;
      for (std::size_t i = st * 400 + m; i < st * 400 + 400 - m; ++i) {
        v_raw += std::pow(wrap_pi(deg_to_rad(t.num(i, col)) - level), 2);
        v_smooth += std::pow(wrap_pi(deg_to_rad(t.num(i, smooth)) - level), 2);
      }
      ratio_sum += std::sqrt(v_smooth / v_raw);
      // No blending: the frames on either side of the change stay at their level.
      const std::size_t edge = st == 0 ? 399 : 400;
      EXPECT_LT(std::abs(rad_to_deg(wrap_pi(deg_to_rad(t.num(edge, smooth)) - level))), 3.0) << col;
    }
    EXPECT_NEAR(ratio_sum / 2 * std::sqrt(double(m)), 1.0, 0.2) << col;
  }
}

TEST_F(CorrectSmooth, AverageAutoPrintsItsRuleAndCountsRows) {
  const auto r = plumb::test::run_plumb(
      {"correct", dir_->file("table.json"), log_, "--average", "auto", "-o", dir_->file("auto.csv")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("--average auto: 100 raw rows per frame"), std::string::npos) << r.err;
  const std::string text = plumb::test::read_file(dir_->file("auto.csv"));
  EXPECT_NE(text.find("# --average auto: 100 raw rows per frame"), std::string::npos);
  const auto t = plumb::test::parse_csv(text);
  ASSERT_EQ(t.rows.size(), 8u);  // 3 deg: 4 frames of 100 per station
  for (std::size_t i = 0; i < t.rows.size(); ++i) EXPECT_EQ(t.rows[i][t.col("n_avg")], "100");
}

TEST_F(CorrectSmooth, RefusesBadValues) {
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--smooth", "4"}, {"--smooth", "0"}, {"--smooth", "x"}, {"--average", "often"}}) {
    std::vector<std::string> args{"correct", dir_->file("table.json"), log_, "-o", dir_->file("bad.csv")};
    args.insert(args.end(), bad.begin(), bad.end());
    const auto r = plumb::test::run_plumb(args);
    EXPECT_EQ(r.exit_code, 2) << bad[0] << " " << bad[1] << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir_->file("bad.csv")));
  }
}

}  // namespace
