// The paper's Fig. 1 sweep through the Monte Carlo noise model (docs/noise.md):
// inclination 0.05 to 20 deg every 0.05 deg (400 values), toolface every
// 10 deg (36), 10,000 draws per point = 144 million draws, on 1 and 2
// threads. bench/numpy_model.py does the same sweep in NumPy;
// bench/run_model_side_by_side.sh runs both and prints the ratio.
#include <benchmark/benchmark.h>

#include <numbers>
#include <vector>

#include <plumb/core/noise_model.hpp>
#include <plumb/core/paper.hpp>

namespace {

std::vector<double> fig1_inclinations_rad() {
  std::vector<double> inc;
  for (int k = 1; k <= 400; ++k) inc.push_back(0.05 * k * std::numbers::pi / 180);
  return inc;
}

void BM_Fig1Sweep(benchmark::State& state) {
  plumb::ModelOptions o;
  o.sigma = {plumb::paper::sigma_x, plumb::paper::sigma_y, plumb::paper::sigma_z};
  o.samples = plumb::paper::model_draws;
  o.tf_step_deg = 10;
  o.threads = unsigned(state.range(0));
  const std::vector<double> inc = fig1_inclinations_rad();
  double mean_inc = 0;
  for (auto _ : state) {
    const auto rows = plumb::run_monte_carlo(o, inc);
    benchmark::DoNotOptimize(rows.data());
    mean_inc = 0;
    for (const auto& r : rows) mean_inc += r.sigma_inc_rad;
    mean_inc /= double(rows.size());
  }
  const double draws = 400.0 * 36 * double(o.samples);
  state.counters["draws"] = draws;
  state.counters["ns_per_draw"] = benchmark::Counter(draws * double(state.iterations()) * 1e-9,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["mean_sigma_inc_deg"] = mean_inc * 180 / std::numbers::pi;
}
BENCHMARK(BM_Fig1Sweep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
