// Variants of the table interpolation taken apart, for docs/interpolation.md
// ("Which interpolation, measured"); run by bench/interpolation_sweep.sh.
//
//   interpolation_variants compare [--eref] TABLE.json CHECK.csv [EREF.csv] ...
//     per check band (the `tilt` column), averaged over the (table, check)
//     pairs, the mean |corrected dtf| (deg) of each variant and its ratio to
//     `linear`; with --eref, triples whose EREF.csv (lines "station,deg": the
//     reference row's own toolface error at that position) makes it the mean
//     |corrected dtf - e_ref| instead. A variant is a
//     row curve (polyline, or periodic makima Hermite splines Hyman-limited or
//     plain, as the spline surface's) and a rule across rows (straight line or
//     makima spline over all rows, Hyman-limited or plain, in ln theta or
//     1 / sin theta), all on the shared RowLocator with the `inverse_sine`
//     rule below the lowest row. `linear` and `spline` are the library's
//     LinearSurface and SplineSurface; the rest are compositions.
//   interpolation_variants noise-gain
//     how much independent node noise each library method passes on:
//     grids of the stand's shape (rows 0.25..16 deg, 12 roll positions 30 deg
//     apart) whose values are independent normal noise with sd proportional
//     to 1 / sin theta (0 on the reference row), queried midway between the
//     toolface nodes at the check inclinations; prints the rms of the
//     interpolated noise divided by the node noise's sd at the query
//     inclination, over 400 grids.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <plumb/core/angles.hpp>
#include <plumb/core/calibration_table.hpp>
#include <plumb/core/correction.hpp>
#include <plumb/core/evaluation.hpp>
#include <plumb/core/hermite.hpp>
#include <plumb/core/paper.hpp>
#include <plumb/io/check_file.hpp>
#include <plumb/io/table_file.hpp>

#include "core/linear_surface.hpp"
#include "core/row_locator.hpp"
#include "core/spline_surface.hpp"
#include "core/triangulation.hpp"

namespace {

using namespace plumb;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDeg = std::numbers::pi / 180.0;

enum class Row { polyline, makima_hyman, makima_plain };
enum class Across { line_log, line_inverse_sine, makima_log, makima_log_plain, makima_inverse_sine };

// A row curve and a rule across rows on the shared core.
class Composed {
 public:
  Composed(const NodeGrid& g, Row row, Across across)
      : rows_(g, Extrapolation::inverse_sine), row_(row), across_(across) {
    if (row_ == Row::polyline) return;
    for (std::size_t i = 0; i < rows_.row_count(); ++i) {
      const SlopeLimit limit = row_ == Row::makima_hyman ? SlopeLimit::hyman : SlopeLimit::none;
      const PeriodicMakimaSpline v(rows_.phi(i), rows_.v(i), kTwoPi, limit);
      const PeriodicMakimaSpline u(rows_.phi(i), rows_.u(i), kTwoPi, SlopeLimit::hyman);
      su_.insert(su_.end(), u.slopes().begin(), u.slopes().end());
      sv_.insert(sv_.end(), v.slopes().begin(), v.slopes().end());
    }
  }
  double evaluate(double theta_rad, double phi_rad) const {
    return rows_
        .evaluate(
            RowLocator::query("Composed", theta_rad, phi_rad), [this](std::size_t i, double p) { return row_at(i, p); },
            [this](std::size_t lo, const GridQuery& q, std::size_t, RowPoint) { return between(lo, q); })
        .value;
  }

 private:
  RowPoint row_at(std::size_t i, double phi) const {
    if (row_ == Row::polyline) return rows_.polyline(i, phi);
    const RowPiece c = rows_.piece(i, phi);
    const std::size_t o = i * rows_.column_count();
    const double* u = rows_.u(i).data();
    const double* v = rows_.v(i).data();
    return {hermite_piece(0.0, c.h, u[c.k0], u[c.k1], su_[o + c.k0], su_[o + c.k1], c.t * c.h),
            hermite_piece(0.0, c.h, v[c.k0], v[c.k1], sv_[o + c.k0], sv_[o + c.k1], c.t * c.h)};
  }
  double between(std::size_t lo, const GridQuery& q) const {
    // -1 / sin theta: increasing with theta, as the splines need.
    auto w = [](double u) { return -1.0 / std::sin(std::exp(u)); };
    const bool by_sine = across_ == Across::line_inverse_sine || across_ == Across::makima_inverse_sine;
    const double x = by_sine ? w(q.u) : q.u;
    if (across_ == Across::line_log || across_ == Across::line_inverse_sine) {
      const RowPoint a = row_at(lo, q.phi_rad);
      const RowPoint b = row_at(lo + 1, q.phi_rad);
      const double xa = by_sine ? w(a.u) : a.u;
      const double xb = by_sine ? w(b.u) : b.u;
      return a.v + (x - xa) / (xb - xa) * (b.v - a.v);
    }
    std::vector<double> xs, ys;
    for (std::size_t i = 0; i < rows_.row_count(); ++i) {
      const RowPoint p = row_at(i, q.phi_rad);
      xs.push_back(by_sine ? w(p.u) : p.u);
      ys.push_back(p.v);
    }
    const SlopeLimit limit = across_ == Across::makima_log_plain ? SlopeLimit::none : SlopeLimit::hyman;
    const PieceSlopes s = makima_piece_slopes(xs, ys, lo, limit);
    return hermite_piece(xs[lo], xs[lo + 1], ys[lo], ys[lo + 1], s.left, s.right, x);
  }

  RowLocator rows_;
  Row row_;
  Across across_;
  std::vector<double> su_, sv_;
};

using Evaluate = std::function<double(double, double)>;
struct Variant {
  const char* name;
  std::function<Evaluate(const NodeGrid&)> make;
};

template <class T, class... A>
Evaluate hold(A&&... args) {
  auto p = std::make_shared<T>(std::forward<A>(args)...);
  return [p](double th, double ph) {
    if constexpr (std::is_same_v<T, Composed>)
      return p->evaluate(th, ph);
    else
      return p->evaluate(th, ph).value;
  };
}

std::vector<Variant> variants() {
  auto composed = [](Row r, Across a) { return [r, a](const NodeGrid& g) { return hold<Composed>(g, r, a); }; };
  return {
      {"linear", [](const NodeGrid& g) { return hold<LinearSurface>(g); }},
      {"linear_1/sin",
       [](const NodeGrid& g) {
         return hold<LinearSurface>(g, LinearOptions{Extrapolation::inverse_sine, AcrossRows::inverse_sine});
       }},
      {"spline", [](const NodeGrid& g) { return hold<SplineSurface>(g); }},
      {"spline_plain",
       [](const NodeGrid& g) {
         return hold<SplineSurface>(g, SplineOptions{Extrapolation::inverse_sine, SlopeLimit::none});
       }},
      {"triangulation", [](const NodeGrid& g) { return hold<Triangulation>(g); }},
      {"spline_across_1/sin", composed(Row::makima_hyman, Across::makima_inverse_sine)},
      {"splinerows_line_log", composed(Row::makima_hyman, Across::line_log)},
      {"splinerows_line_1/sin", composed(Row::makima_hyman, Across::line_inverse_sine)},
      {"plainrows_line_1/sin", composed(Row::makima_plain, Across::line_inverse_sine)},
      {"polyrows_makima_log", composed(Row::polyline, Across::makima_log)},
  };
}

int compare(int argc, char** argv) {
  const auto vars = variants();
  struct Acc {
    std::vector<double> sum;
    double inc = 0;
    int pairs = 0;
  };
  std::map<long long, Acc> bands;
  const bool with_eref = std::string(argv[2]) == "--eref";
  const int group = with_eref ? 3 : 2;
  if ((argc - 2 - (with_eref ? 1 : 0)) % group != 0) {
    std::cerr << "interpolation_variants compare: the files come in " << (with_eref ? "triples" : "pairs") << "\n";
    return 2;
  }
  for (int a = with_eref ? 3 : 2; a < argc;) {
    const std::string table_file = argv[a++];
    const std::string check_file = argv[a++];
    std::map<std::string, double> eref;
    if (with_eref) {
      std::ifstream in(argv[a++]);
      std::string line;
      while (std::getline(in, line)) {
        const auto c = line.find(',');
        eref[line.substr(0, c)] = std::stod(line.substr(c + 1));
      }
    }
    const CalibrationTable table = read_table_file(table_file);
    std::ifstream in(check_file);
    const auto checks = read_check_positions(in, check_file);
    const NodeGrid g = table_grid(table);
    std::vector<Evaluate> fs;
    for (const auto& v : vars) fs.push_back(v.make(g));
    std::map<long long, std::vector<double>> sum;
    std::map<long long, std::pair<int, double>> count;
    for (const auto& c : checks) {
      const auto s = station_angles(c.G, std::optional<Vec3<double>>(c.B));
      if (!s || !s->tf_rad || !c.tilt) continue;
      const long long b = *c.tilt;
      auto& row = sum[b];
      row.resize(fs.size() + 1);
      const double ref = eref.empty() ? 0.0 : eref.at(c.station);
      row[fs.size()] += std::abs(rad_to_deg(wrap_pi(*s->tf_rad - deg_to_rad(c.set_tf_deg))));
      for (std::size_t k = 0; k < fs.size(); ++k) {
        const double d = fs[k](s->inc_rad, *s->tf_rad);
        row[k] += std::abs(rad_to_deg(wrap_pi(*s->tf_rad + deg_to_rad(d) - deg_to_rad(c.set_tf_deg))) - ref);
      }
      count[b].first++;
      count[b].second += rad_to_deg(s->inc_rad);
    }
    for (const auto& [b, row] : sum) {
      Acc& acc = bands[b];
      acc.sum.resize(row.size());
      for (std::size_t k = 0; k < row.size(); ++k) acc.sum[k] += row[k] / count[b].first;
      acc.inc += count[b].second / count[b].first;
      acc.pairs++;
    }
  }
  std::printf("| band | inc, deg |");
  for (const auto& v : vars) std::printf(" %s |", v.name);
  std::printf(" raw |\n|---|---|");
  for (std::size_t k = 0; k <= vars.size(); ++k) std::printf("---|");
  std::printf("\n");
  for (const auto& [b, acc] : bands) {
    std::printf("| %lld | %.3f |", b, acc.inc / acc.pairs);
    const double linear = acc.sum[0] / acc.pairs;
    for (std::size_t k = 0; k < vars.size(); ++k)
      std::printf(" %.4f (%.2f) |", acc.sum[k] / acc.pairs, acc.sum[k] / acc.pairs / linear);
    std::printf(" %.4f |\n", acc.sum[vars.size()] / acc.pairs);
  }
  return 0;
}

int noise_gain() {
  const double incs_deg[] = {7.03, 3.13, 1.56, 0.77, 0.4};
  constexpr int kGrids = 400;
  const double sin_lowest = std::sin(paper::stand_incs_deg.front() * kDeg);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const char* names[] = {"spline", "triangulation", "linear", "linear, 1 / sin theta"};
  double s2[5][4] = {};
  int n = 0;
  for (int trial = 0; trial < kGrids; ++trial) {
    std::vector<std::vector<GridNode>> rows;
    for (double inc : paper::stand_incs_deg) {
      std::vector<GridNode> row;
      for (int j = 0; j < paper::stand_rolls; ++j) {
        const double theta = inc * kDeg * (1.0 + 0.01 * unit(rng));
        const double phi = (paper::roll_step_deg * j + 0.2 * unit(rng)) * kDeg;
        const double value = inc >= paper::reference_inc_deg ? 0.0 : normal(rng) * sin_lowest / std::sin(theta);
        row.push_back({theta, std::fmod(phi + kTwoPi, kTwoPi), value});
      }
      rows.push_back(std::move(row));
    }
    const NodeGrid g(std::move(rows));
    const SplineSurface spline(g);
    const Triangulation tri(g);
    const LinearSurface lin(g);
    const LinearSurface lin_sine(g, LinearOptions{Extrapolation::inverse_sine, AcrossRows::inverse_sine});
    for (int b = 0; b < 5; ++b)
      for (int k = 0; k < paper::stand_rolls; ++k) {
        const double th = incs_deg[b] * kDeg;
        const double ph = (paper::roll_step_deg * (k + 0.5)) * kDeg;
        const double scale = std::sin(th) / sin_lowest;  // in units of the node noise's sd at th
        const double v[4] = {spline.evaluate(th, ph).value, tri.evaluate(th, ph).value, lin.evaluate(th, ph).value,
                             lin_sine.evaluate(th, ph).value};
        for (int m = 0; m < 4; ++m) s2[b][m] += v[m] * v[m] * scale * scale;
        if (b == 0) ++n;
      }
  }
  std::printf("| band, deg |");
  for (const char* name : names) std::printf(" %s |", name);
  std::printf("\n|---|---|---|---|---|\n");
  for (int b = 0; b < 5; ++b) {
    std::printf("| %.2f |", incs_deg[b]);
    for (int m = 0; m < 4; ++m) std::printf(" %.3f |", std::sqrt(s2[b][m] / n));
    std::printf("\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "compare" && argc >= 4) return compare(argc, argv);
  if (mode == "noise-gain" && argc == 2) return noise_gain();
  std::cerr << "usage: interpolation_variants compare TABLE.json CHECK.csv [EREF.csv] ...\n"
               "       interpolation_variants noise-gain\n";
  return 2;
}
