// One FILM planning decision on the 240x240 map (traversable map, goal map, FMM with early exit,
// short-term goal, action): the C++ counterpart of benchmarks/peers/planning_numpy.py.
// Arg 0: search goal (0) or object region (1); arg 1: distance-field reuse off (0, a fresh FMM solve
// every decision, what the peer does) or on (1: the map and pose do not change here, so every
// decision after the first reuses the field; the upper bound of that fast path).
#include <film/planning/navigator.hpp>

#include <benchmark/benchmark.h>

#include <vector>

namespace {

void bm_decision(benchmark::State& state) {
  const std::size_t n = 240;
  std::vector<float> obs(n * n, 0.0f);
  for (std::size_t k = 0; k < 14; ++k) {  // the same boxes as benchmarks/peers/planning_numpy.py
    const std::size_t r = 5 + (37 * k + 11) % 200, c = 5 + (71 * k + 3) % 200;
    for (std::size_t i = r; i < r + 12; ++i)
      for (std::size_t j = c; j < c + 20; ++j) obs[i * n + j] = 1.0f;
  }
  for (std::size_t i = 0; i < n; ++i) obs[i] = obs[(n - 1) * n + i] = obs[i * n] = obs[i * n + n - 1] = 1.0f;
  std::vector<std::uint8_t> goal(n * n, 0);
  if (state.range(0) == 0) {
    goal[60 * n + 60] = 1;  // a search goal (one cell)
  } else {
    for (std::size_t r = 50; r < 70; ++r)
      for (std::size_t c = 50; c < 66; ++c) goal[r * n + c] = 1;  // an object region
  }
  film::planning_config cfg;
  cfg.reuse_distance_field = cfg.resume_distance_field = state.range(1) != 0;  // 0: a fresh solve every decision
  film::navigator<> nav(n, n, cfg);
  const film::pose2 pose{6.0, 6.0, 0.0};
  for (auto _ : state) {
    const auto d = nav.next_action(film::make_view(static_cast<const float*>(obs.data()), n, n), pose,
                                   film::make_view(static_cast<const std::uint8_t*>(goal.data()), n, n),
                                   state.range(0) != 0);
    benchmark::DoNotOptimize(d);
  }
}

}  // namespace

BENCHMARK(bm_decision)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMicrosecond);
