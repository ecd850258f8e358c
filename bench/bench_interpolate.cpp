// Per-query cost of the table interpolators (core/triangulation.hpp,
// core/spline_surface.hpp, core/linear_surface.hpp) on a stand-shaped
// table: 7 rows x 12 positions.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <plumb/core/node_grid.hpp>
#include <plumb/core/paper.hpp>

#include "core/linear_surface.hpp"
#include "core/spline_surface.hpp"
#include "core/triangulation.hpp"

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

plumb::NodeGrid stand_grid() {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<std::vector<plumb::GridNode>> rows;
  namespace paper = plumb::paper;
  for (double inc : paper::stand_incs_deg) {
    std::vector<plumb::GridNode> row;
    for (int j = 0; j < paper::stand_rolls; ++j) {
      const double phi = (3.0 + paper::roll_step_deg * j + 8.0 * 0.25 / inc * unit(rng)) * kDeg;
      const double theta = inc * kDeg * (1.0 + 0.03 * unit(rng));
      row.push_back({theta, phi, inc >= paper::reference_inc_deg ? 0.0 : 0.02 * std::cos(phi) / std::sin(theta)});
    }
    rows.push_back(std::move(row));
  }
  return plumb::NodeGrid(std::move(rows));
}

// Queries spread over 0.1..20 deg (some below and above the table) and all toolfaces.
std::vector<std::pair<double, double>> queries() {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> lu(std::log(0.1 * kDeg), std::log(20.0 * kDeg));
  std::uniform_real_distribution<double> phi(0.0, 2.0 * std::numbers::pi);
  std::vector<std::pair<double, double>> q(4096);
  for (auto& p : q) p = {std::exp(lu(rng)), phi(rng)};
  return q;
}

template <class Interpolator>
void run(benchmark::State& state, const Interpolator& f) {
  const auto q = queries();
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& p = q[k++ & 4095];
    benchmark::DoNotOptimize(f.evaluate(p.first, p.second));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_TriangulationQuery(benchmark::State& state) { run(state, plumb::Triangulation(stand_grid())); }
void BM_SplineSurfaceQuery(benchmark::State& state) { run(state, plumb::SplineSurface(stand_grid())); }
void BM_LinearSurfaceQuery(benchmark::State& state) { run(state, plumb::LinearSurface(stand_grid())); }
void BM_LinearSurfaceInverseSineQuery(benchmark::State& state) {
  run(state, plumb::LinearSurface(stand_grid(), {plumb::Extrapolation::inverse_sine, plumb::AcrossRows::inverse_sine}));
}
void BM_TriangulationBuild(benchmark::State& state) {
  const plumb::NodeGrid g = stand_grid();
  for (auto _ : state) benchmark::DoNotOptimize(plumb::Triangulation(g));
}
void BM_SplineSurfaceBuild(benchmark::State& state) {
  const plumb::NodeGrid g = stand_grid();
  for (auto _ : state) benchmark::DoNotOptimize(plumb::SplineSurface(g));
}

}  // namespace

BENCHMARK(BM_TriangulationQuery);
BENCHMARK(BM_SplineSurfaceQuery);
BENCHMARK(BM_LinearSurfaceQuery);
BENCHMARK(BM_LinearSurfaceInverseSineQuery);
BENCHMARK(BM_TriangulationBuild);
BENCHMARK(BM_SplineSurfaceBuild);
BENCHMARK_MAIN();
