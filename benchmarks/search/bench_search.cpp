// Benchmarks of one search decision (issue 5): exploration mask + coarse mask + prior + sample, at
// M = 240, 480, 960 and N = 8, 16, next to one FMM solve (film::fast_marching, order 2, single-cell
// goal, full field) on the same room. Run from a Release build:
//   build/benchmarks/search/film_bench_search --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <film/fmm/fast_marching.hpp>
#include <film/search/coarse_grid.hpp>
#include <film/search/policies.hpp>

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

namespace {

/// A FILM-like room scaled to M: walls, furniture blocks (obstacles), 24 receptacle channels with
/// blobs on the furniture, explored = the left 60 % of the room.
struct room {
  std::size_t m, c;
  std::vector<float> map;
  std::vector<film::class_id> classes;
  explicit room(std::size_t size) : m(size), c(4 + film::film_large_objects().size()), map(c * size * size, 0.0f) {
    classes.assign(4, film::no_class);
    for (auto k : film::film_large_objects()) classes.push_back(k);
    const auto at = [&](std::size_t ch, std::size_t r, std::size_t col) -> float& { return map[(ch * m + r) * m + col]; };
    const std::size_t lo = m / 6, hi = m - m / 6;  // the room occupies the middle two thirds
    for (std::size_t r = lo; r <= hi; ++r)
      for (std::size_t col = lo; col <= hi; ++col) {
        if (r == lo || r == hi || col == lo || col == hi) at(0, r, col) = 1.0f;
        if (col < lo + (hi - lo) * 6 / 10) at(1, r, col) = 1.0f;
      }
    for (std::size_t k = 0; k < 24; ++k) {  // one furniture block per receptacle class
      const std::size_t r0 = lo + 4 + (k * 37 % 20) * (hi - lo - 20) / 20, c0 = lo + 4 + (k * 53 % 20) * (hi - lo - 20) / 20;
      const std::size_t s = m / 40 + 2;
      for (std::size_t r = r0; r < r0 + s && r < hi; ++r)
        for (std::size_t col = c0; col < c0 + s && col < hi; ++col) {
          at(0, r, col) = 1.0f;
          at(4 + k, r, col) = 1.0f;
        }
    }
  }
  film::search_input input() const {
    film::search_input in;
    in.map = film::make_view(static_cast<const float*>(map.data()), c, m, m);
    in.channel_classes = classes.data();
    in.channel_count = c;
    in.target = film::alfred_class("Apple");
    in.env_steps = 100;
    return in;
  }
};

template <std::size_t N>
void bm_exploration_mask(benchmark::State& state) {
  const room r(static_cast<std::size_t>(state.range(0)));
  film::coarse_grid<N> grid(r.m);
  const auto in = r.input();
  const film::cell start{static_cast<std::int32_t>(r.m / 2), static_cast<std::int32_t>(r.m / 2)};
  for (auto _ : state) {
    auto rule = grid.compute_exploration_mask(film::detail::map_plane(in.map, 0), start);
    benchmark::DoNotOptimize(rule);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(r.m * r.m));
}

template <std::size_t N>
void bm_sample(benchmark::State& state) {
  const room r(static_cast<std::size_t>(state.range(0)));
  film::coarse_grid<N> grid(r.m);
  const auto in = r.input();
  grid.compute_exploration_mask(film::detail::map_plane(in.map, 0), {static_cast<std::int32_t>(r.m / 2), static_cast<std::int32_t>(r.m / 2)});
  std::vector<float> dist(N * N, 1.0f);
  film::rng g(1);
  for (auto _ : state) {
    auto s = grid.sample_goal(film::make_view(static_cast<const float*>(dist.data()), N, N), g);
    benchmark::DoNotOptimize(s);
  }
}

// One whole search decision: the policy's masks and distribution (predict_goal) + the sample.
template <template <std::size_t> class Policy, std::size_t N>
void search_step(benchmark::State& state) {
  const room r(static_cast<std::size_t>(state.range(0)));
  Policy<N> policy;
  const auto in = r.input();
  std::vector<float> dist(N * N);
  film::rng g(1);
  for (auto _ : state) {
    policy.predict_goal(in, film::make_view(dist.data(), N, N));
    auto s = policy.grid()->sample_goal(film::make_view(static_cast<const float*>(dist.data()), N, N), g);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(r.m * r.m));
}
// With the receptacle prior.
template <std::size_t N>
void bm_search_step_prior(benchmark::State& state) {
  search_step<film::receptacle_prior_search, N>(state);
}
// With the uniform policy (FILM without its network).
template <std::size_t N>
void bm_search_step_uniform(benchmark::State& state) {
  search_step<film::uniform_search, N>(state);
}

// One FMM solve on the same room (traversable = not obstacle), order 2, goal at a free cell.
void bm_fmm_reference(benchmark::State& state) {
  const room r(static_cast<std::size_t>(state.range(0)));
  std::vector<std::uint8_t> trav(r.m * r.m);
  for (std::size_t i = 0; i < trav.size(); ++i) trav[i] = r.map[i] == 0.0f;
  film::fmm_workspace<> ws(r.m, r.m);
  std::vector<double> out(r.m * r.m);
  const film::cell goal{static_cast<std::int32_t>(r.m / 2), static_cast<std::int32_t>(r.m / 6 + 2)};
  film::fmm_problem p;
  p.traversable = film::make_view(static_cast<const std::uint8_t*>(trav.data()), r.m, r.m);
  p.sources = std::span<const film::cell>(&goal, 1);
  const film::fmm_options opt;
  for (auto _ : state) {
    auto res = film::fast_marching(p, opt, ws, film::make_view(out.data(), r.m, r.m));
    benchmark::DoNotOptimize(res);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(r.m * r.m));
}

}  // namespace

BENCHMARK_TEMPLATE(bm_exploration_mask, 8)->Arg(240)->Arg(480)->Arg(960)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(bm_exploration_mask, 16)->Arg(240)->Arg(480)->Arg(960)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(bm_sample, 8)->Arg(240)->Arg(480)->Arg(960)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(bm_sample, 16)->Arg(240)->Arg(480)->Arg(960)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(bm_search_step_uniform, 8)->Arg(240)->Arg(480)->Arg(960)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(bm_search_step_prior, 8)->Arg(240)->Arg(480)->Arg(960)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(bm_search_step_prior, 16)->Arg(240)->Arg(480)->Arg(960)->Unit(benchmark::kMicrosecond);
BENCHMARK(bm_fmm_reference)->Arg(240)->Arg(480)->Arg(960)->Unit(benchmark::kMicrosecond);
