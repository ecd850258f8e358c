// The calibration table (paper eq. 5; docs/method.md): built from stand
// positions made by the rotation-matrix forward model, with closed-form truth.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <plumb/core/calibration_table.hpp>
#include <plumb/core/error.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/io/stand_file.hpp>
#include <plumb/io/table_file.hpp>

#include "forward_model.hpp"

namespace plumb {
namespace {

constexpr double kTolDeg = 1e-9;
const std::vector<double> kIncs(paper::stand_incs_deg.begin(), paper::stand_incs_deg.end());

// Stand positions of an ideal tool plus a constant accelerometer bias (g units),
// on the paper's stand: its inclinations, its roll step, its frames per position.
std::vector<StandPosition> stand(const Eigen::Vector3d& bias, double roll_offset_deg = 0.0,
                                 int rolls = paper::stand_rolls) {
  std::vector<StandPosition> out;
  for (std::size_t i = 0; i < kIncs.size(); ++i)
    for (int j = 0; j < rolls; ++j) {
      const test::Orientation o{kIncs[i], roll_offset_deg + paper::roll_step_deg * j, 0.0};
      const Eigen::Vector3d g = test::gravity_reading(o) + bias;
      out.push_back({"T" + std::to_string(i) + "R" + std::to_string(j),
                     static_cast<long long>(i),
                     j,
                     {g.x(), g.y(), g.z()},
                     paper::frames_per_stand_position,
                     1 + out.size()});
    }
  return out;
}

TEST(CalibrationTable, IdealToolGivesZeroTable) {
  const auto t = build_table(stand({0, 0, 0}), {}, "stand.csv");
  ASSERT_EQ(t.rows.size(), 7u);
  EXPECT_NEAR(t.reference_inc_deg, paper::reference_inc_deg, 1e-9);
  for (const auto& r : t.rows) {
    EXPECT_NEAR(r.p_max_deg, 0.0, kTolDeg);
    ASSERT_EQ(r.nodes.size(), 12u);
    for (const auto& n : r.nodes) EXPECT_NEAR(n.dphi_deg, 0.0, kTolDeg);
  }
}

TEST(CalibrationTable, ToolfaceOffsetCommonToAllTiltsCancels) {
  // A triad turned about the tool axis reads every toolface 1.3 deg off at
  // every inclination: referenced to 16 deg, the table is zero.
  const auto t = build_table(stand({0, 0, 0}, 1.3), {}, "stand.csv");
  for (const auto& r : t.rows)
    for (const auto& n : r.nodes) EXPECT_NEAR(n.dphi_deg, 0.0, kTolDeg);
}

TEST(CalibrationTable, TransverseBiasMatchesClosedForm) {
  // Bias bx along x at the roll where x is horizontal and y points to the low
  // side (toolface 0): x = bx, y = sin(theta) exactly, so the read toolface is
  // atan2(bx, sin(theta)) and dphi = atan2(bx, sin 16) - atan2(bx, sin theta).
  const double bx = 5e-4;
  const auto t = build_table(stand({bx, 0, 0}), {}, "stand.csv");
  for (std::size_t i = 0; i < kIncs.size(); ++i) {
    const auto& n = t.rows[i].nodes[0];
    ASSERT_EQ(n.roll, 0);
    const double s_i = std::sin(test::rad(kIncs[i])), s_ref = std::sin(test::rad(paper::reference_inc_deg));
    const double want = rad_to_deg(std::atan2(bx, s_ref) - std::atan2(bx, s_i));
    EXPECT_NEAR(n.dphi_deg, want, 1e-9) << "tilt " << i;
    EXPECT_GE(t.rows[i].p_max_deg, std::abs(n.dphi_deg));
  }
  // P_max grows as the inclination falls (paper Fig. 4).
  for (std::size_t i = 0; i + 2 < t.rows.size(); ++i) EXPECT_GT(t.rows[i].p_max_deg, t.rows[i + 1].p_max_deg);
}

std::string message_of(std::vector<StandPosition> p) {
  try {
    (void)build_table(p, {}, "stand.csv");
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

TEST(CalibrationTableRefuses, MissingReferenceTilt) {
  auto p = stand({0, 0, 0});
  std::erase_if(p, [](const StandPosition& s) { return s.tilt >= 5; });  // highest is 4 deg
  EXPECT_EQ(message_of(p), "stand.csv:49: no reference tilt: the tilt nearest 16 deg is tilt 4 at 4.000 deg");
}

TEST(CalibrationTableRefuses, RollMissingAtOneTilt) {
  auto p = stand({0, 0, 0});
  std::erase_if(p, [](const StandPosition& s) { return s.tilt == 2 && s.roll == 5; });
  EXPECT_NE(message_of(p).find("tilt 2 (1.000 deg) lacks roll 5, which the reference tilt 6 has"), std::string::npos)
      << message_of(p);
}

TEST(CalibrationTableRefuses, ExtraRollNotAtReference) {
  auto p = stand({0, 0, 0});
  p.push_back({"X", 3, 99, p[40].g_mean, paper::frames_per_stand_position, 999});
  EXPECT_EQ(message_of(p),
            "stand.csv:999: station 'X': roll 99 at tilt 3 is not a roll position of the reference tilt 6");
}

TEST(CalibrationTableRefuses, DuplicatePosition) {
  auto p = stand({0, 0, 0});
  p.push_back(p[3]);
  p.back().station = "again";
  p.back().line = 1234;
  EXPECT_EQ(message_of(p), "stand.csv:1234: station 'again' repeats position tilt 0 roll 3");
}

TEST(CalibrationTableRefuses, TooFewRollsAndTilts) {
  EXPECT_NE(message_of(stand({0, 0, 0}, 0.0, 2)).find("has 2 roll positions; at least 3 are needed"),
            std::string::npos);
  auto p = stand({0, 0, 0});
  std::erase_if(p, [](const StandPosition& s) { return s.tilt != 6; });
  EXPECT_NE(message_of(p).find("1 tilt(s)"), std::string::npos);
}

// Rolls that do not go round the circle: 6 rolls of 30 deg leave 210 deg
// with no position (refused at the station before the gap), 8 rolls leave
// 150 deg (a table).
TEST(CalibrationTableRefuses, RollsThatLeaveAGapAbove180Deg) {
  const std::string m = message_of(stand({0, 0, 0}, 0.0, 6));
  EXPECT_EQ(m.rfind("stand.csv:6: tilt 0 (0.250 deg): no roll position between station 'T0R5' (toolface 150.00 deg) "
                    "and station 'T0R0' (",
                    0),
            0u)
      << m;
  EXPECT_NE(m.find("a gap of 210.00 deg; the roll positions of a tilt must spread round the circle (no gap above "
                   "180 deg), or the table cannot be interpolated"),
            std::string::npos)
      << m;
  EXPECT_EQ(message_of(stand({0, 0, 0}, 0.0, 8)), "");
}

TEST(CalibrationTableRefuses, VerticalReading) {
  auto p = stand({0, 0, 0});
  p[0].g_mean = {0, 0, 1};
  EXPECT_NE(message_of(p).find("exactly vertical"), std::string::npos);
}

TEST(CalibrationTableRefuses, TooFewSamplesInStandFile) {
  std::istringstream in("station,tilt,roll,gx,gy,gz\nA,0,0,0.01,0,1\nA,0,0,0.01,0,1\nB,0,1,0,0.01,1\n");
  try {
    (void)read_stand_positions(in, "stand.csv", 2);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_STREQ(e.what(), "stand.csv:4: station 'B' has 1 samples, fewer than the 2 to average");
  }
}

TEST(CalibrationTableRefuses, StationThatMovesBetweenRows) {
  std::istringstream in("station,tilt,roll,gx,gy,gz\nA,0,0,0.01,0,1\nA,0,1,0.01,0,1\n");
  try {
    (void)read_stand_positions(in, "stand.csv", 0);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_STREQ(e.what(),
                 "stand.csv:3: station 'A': column 'roll' is '1' here but '0' on line 2; all rows of a station must be "
                 "one position");
  }
}

// A tilt written as the stand's angle in degrees: refused, saying the column
// is the position's index; a roll likewise; an integer written 2.0 is 2.
TEST(CalibrationTableRefuses, TiltInDegreesIsNamedAnIndex) {
  const auto message = [](const std::string& text) {
    std::istringstream in(text);
    try {
      (void)read_stand_positions(in, "stand.csv", 0);
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message("station,tilt,roll,gx,gy,gz\nA,0.25,0,0.01,0,1\n"),
            "stand.csv:2: column 'tilt': '0.25' is not an integer: tilt is the position's index in the stand's tilt "
            "sequence (0, 1, 2, ...), not its angle in degrees");
  EXPECT_EQ(message("station,tilt,roll,gx,gy,gz\nA,0,30.5,0.01,0,1\n"),
            "stand.csv:2: column 'roll': '30.5' is not an integer: roll is the position's index in the stand's roll "
            "sequence (0, 1, 2, ...), not its angle in degrees");
  EXPECT_EQ(message("station,tilt,roll,gx,gy,gz\nA,x,0,0.01,0,1\n"),
            "stand.csv:2: column 'tilt': 'x' is not an integer");
}

TEST(CalibrationTableJson, RoundTripsEveryField) {
  auto t = build_table(stand({3e-4, -2e-4, 0}), {paper::reference_inc_deg, 0, 3, "SN-42"}, "stand.csv");
  t.source_sha256 = std::string(64, 'a');
  t.limits = MethodLimits{paper::inc_accuracy_deg,
                          paper::mean_sigma_inc_deg,
                          paper::inc_accuracy_deg + 2 * paper::mean_sigma_inc_deg,
                          paper::inc_min_deg,
                          8.5,
                          "note",
                          {paper::sigma_x, paper::sigma_y, paper::sigma_z}};
  const auto back = table_from_json(table_to_json(t), "t.json");
  EXPECT_EQ(back.sensor_id, "SN-42");
  EXPECT_EQ(back.source_sha256, t.source_sha256);
  ASSERT_EQ(back.rows.size(), t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    EXPECT_EQ(back.rows[i].p_max_deg, t.rows[i].p_max_deg);
    for (std::size_t j = 0; j < t.rows[i].nodes.size(); ++j) {
      EXPECT_EQ(back.rows[i].nodes[j].dphi_deg, t.rows[i].nodes[j].dphi_deg);  // bit-exact
      EXPECT_EQ(back.rows[i].nodes[j].tf_deg, t.rows[i].nodes[j].tf_deg);
    }
  }
  ASSERT_TRUE(back.limits);
  EXPECT_EQ(*back.limits->inc_min_deg, paper::inc_min_deg);
  EXPECT_EQ(*back.limits->inc_upper_deg, 8.5);
}

TEST(CalibrationTableJson, BadDocumentsNameTheField) {
  auto msg = [](const std::string& text) {
    try {
      (void)table_from_json(text, "t.json");
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg("{\"schema\": 1").find("t.json:1: not valid JSON"), std::string::npos);
  EXPECT_EQ(msg("{\"schema\": \"other\", \"version\": 1}"),
            "t.json: field 'schema': expected \"plumb.calibration_table\", got \"other\"");
  auto t = build_table(stand({0, 0, 0}), {}, "stand.csv");
  std::string text = table_to_json(t);
  const auto pos = text.find("\"dphi_deg\": ");
  text.replace(pos, 12, "\"dphi_deg\": \"x\", \"_\": ");
  EXPECT_EQ(msg(text), "t.json: field 'rows[0].nodes[0].dphi_deg': expected a number");
}

}  // namespace
}  // namespace plumb
