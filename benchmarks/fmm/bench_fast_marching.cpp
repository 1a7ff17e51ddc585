// Fast marching at FILM's size and beyond, 240² ... 4000²: full field (exact heap / untidy queue,
// orders 1 and 2) on four patterns (FILM-like room, free space, 20 % random clutter, serpentine
// maze) and early exit at an 11x11 agent window about 40 cells from the goal (plain and FMM*).
// Items = frozen cells: ns per frozen cell = 1e9 / items_per_second; compare sizes for growth.
#include <film/fmm/fast_marching.hpp>

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

namespace {

enum pattern : long { room_pattern = 0, free_pattern = 1, clutter_pattern = 2, maze_pattern = 3 };

// An n x n test grid. room: outer walls, two inner walls with doors, furniture boxes, all grown by
// FILM's 4x4 obstacle dilation (the layout scales with n); free: no obstacle; clutter: 20 % of the
// cells blocked at random; maze: horizontal walls every 8 rows, each with a 3-cell gap at
// alternating ends (one serpentine corridor). The goal sits at (3n/4, n/3), the agent about 40
// cells away; both moved to the nearest free cell.
struct room {
  std::size_t n;
  std::vector<std::uint8_t> free;
  film::cell goal, agent;
  explicit room(std::size_t size, long kind = room_pattern) : n(size), free(size * size, 1) {
    if (kind == room_pattern)
      build_room();
    else if (kind == clutter_pattern)
      build_clutter();
    else if (kind == maze_pattern)
      build_maze();
    goal = nearest_free({static_cast<std::int32_t>(3 * n / 4), static_cast<std::int32_t>(n / 3)});
    agent = nearest_free({goal.row, goal.col + 40});  // about 2 m away
  }
  void build_clutter() {
    std::mt19937 g(11);
    std::bernoulli_distribution blocked(0.2);
    for (auto& v : free) v = blocked(g) ? 0 : 1;
  }
  void build_maze() {
    for (std::size_t r = 8, k = 0; r < n; r += 8, ++k)
      for (std::size_t c = 0; c < n; ++c) {
        const bool gap = k % 2 == 0 ? c + 3 >= n : c < 3;
        if (!gap) free[r * n + c] = 0;
      }
  }
  void build_room() {
    std::mt19937 g(7);
    std::vector<std::uint8_t> obst(n * n, 0);
    const std::size_t w = std::max<std::size_t>(2, n / 120);
    auto box = [&](std::size_t r0, std::size_t r1, std::size_t c0, std::size_t c1, std::uint8_t v) {
      for (std::size_t r = r0; r < std::min(r1, n); ++r)
        for (std::size_t c = c0; c < std::min(c1, n); ++c) obst[r * n + c] = v;
    };
    box(0, w, 0, n, 1), box(n - w, n, 0, n, 1), box(0, n, 0, w, 1), box(0, n, n - w, n, 1);
    box(n / 2, n / 2 + w, 0, n, 1), box(n / 2, n / 2 + w, n / 5, n / 5 + n / 8, 0);
    box(0, n / 2, 2 * n / 3, 2 * n / 3 + w, 1), box(n / 6, n / 6 + n / 8, 2 * n / 3, 2 * n / 3 + w, 0);
    std::uniform_int_distribution<std::size_t> u(w, n - n / 10);
    for (int k = 0; k < 12; ++k) {
      const std::size_t r = u(g), c = u(g);
      box(r, r + n / 20, c, c + n / 14, 1);
    }
    for (std::size_t r = 0; r < n; ++r)
      for (std::size_t c = 0; c < n; ++c)
        if (obst[r * n + c])
          for (std::size_t dr = 0; dr < 4; ++dr)
            for (std::size_t dc = 0; dc < 4; ++dc) {
              const std::size_t rr = r + dr, cc = c + dc;
              if (rr >= 2 && cc >= 2 && rr - 2 < n && cc - 2 < n) free[(rr - 2) * n + cc - 2] = 0;
            }
  }
  // The free cell nearest to `c` (ring search), so goal and agent are never sealed in furniture.
  [[nodiscard]] film::cell nearest_free(film::cell c) const {
    const auto ni = static_cast<std::int32_t>(n);
    for (std::int32_t rad = 0; rad < ni; ++rad)
      for (std::int32_t dr = -rad; dr <= rad; ++dr)
        for (std::int32_t dc = -rad; dc <= rad; ++dc) {
          const std::int32_t r = c.row + dr, cc = c.col + dc;
          if (r >= 0 && cc >= 0 && r < ni && cc < ni && free[static_cast<std::size_t>(r) * n + static_cast<std::size_t>(cc)])
            return {r, cc};
        }
    return c;
  }
};

template <class Queue>
void bm_full(benchmark::State& state) {
  const room rm(static_cast<std::size_t>(state.range(0)), state.range(2));
  film::fmm_workspace<Queue> ws(rm.n, rm.n);
  film::fmm_problem pb;
  pb.traversable = film::make_view(static_cast<const std::uint8_t*>(rm.free.data()), rm.n, rm.n);
  const film::cell src[] = {rm.goal};
  pb.sources = src;
  film::fmm_options opt;
  opt.order = static_cast<int>(state.range(1));
  opt.skfmm_rule = Queue::exact;
  film::fmm_result res;
  for (auto _ : state) {
    res = film::fast_marching(pb, opt, ws);
    benchmark::DoNotOptimize(res);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(res.frozen));
  state.counters["frozen"] = static_cast<double>(res.frozen);
}

template <class Queue>
void bm_window(benchmark::State& state) {
  const room rm(static_cast<std::size_t>(state.range(0)));
  film::fmm_workspace<Queue> ws(rm.n, rm.n);
  film::fmm_problem pb;
  pb.traversable = film::make_view(static_cast<const std::uint8_t*>(rm.free.data()), rm.n, rm.n);
  const film::cell src[] = {rm.goal};
  pb.sources = src;
  std::vector<film::cell> q;
  if (state.range(2) == 2) {
    q.push_back(rm.agent);  // the navigator's query: the agent's cell, at its level
  } else {
    for (int i = -5; i <= 5; ++i)
      for (int j = -5; j <= 5; ++j) q.push_back({rm.agent.row + i, rm.agent.col + j});
  }
  pb.queries = q;
  film::fmm_options opt;
  opt.order = static_cast<int>(state.range(1));
  opt.heuristic = state.range(2) == 1;
  opt.complete_query_level = state.range(2) == 2;
  opt.skfmm_rule = Queue::exact;
  film::fmm_result res;
  for (auto _ : state) {
    res = film::fast_marching(pb, opt, ws);
    benchmark::DoNotOptimize(res);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(res.frozen));
  state.counters["frozen"] = static_cast<double>(res.frozen);
}

// The navigator's re-plan after its map changed near the agent: the room pattern, the agent D cells
// (arg 1) right of the goal, the agent's cell as the query at its level, order 2, exact heap; every
// iteration toggles a 4 x 4 obstacle 10 cells from the agent toward the goal (a newly seen box, then
// gone again) and solves afresh (mode 0) or resumes the last solve (mode 1, fast_marching_resume).
void bm_replan(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  room rm(n);
  rm.agent = rm.nearest_free({rm.goal.row, rm.goal.col + static_cast<std::int32_t>(state.range(1))});
  film::fmm_workspace<> ws(rm.n, rm.n);
  film::fmm_problem pb;
  pb.traversable = film::make_view(static_cast<const std::uint8_t*>(rm.free.data()), rm.n, rm.n);
  const film::cell src[] = {rm.goal};
  const film::cell query[] = {rm.agent};
  pb.sources = src;
  pb.queries = query;
  film::fmm_options opt;
  opt.complete_query_level = true;
  opt.unblock_sources = true;
  const bool resume = state.range(2) != 0;
  (void)film::fast_marching(pb, opt, ws);
  std::vector<std::uint8_t> saved = rm.free;
  const auto r0 = static_cast<std::size_t>(rm.agent.row), c0 = static_cast<std::size_t>(rm.agent.col) - 12;
  film::fmm_result res;
  std::size_t kept = 0, iterations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (std::size_t r = r0 - 2; r < r0 + 2; ++r)
      for (std::size_t c = c0; c < c0 + 4; ++c) rm.free[r * n + c] = rm.free[r * n + c] == saved[r * n + c] ? 0 : saved[r * n + c];
    state.ResumeTiming();
    res = resume ? film::fast_marching_resume(pb, opt, ws) : film::fast_marching(pb, opt, ws);
    benchmark::DoNotOptimize(res);
    kept += res.kept;
    ++iterations;
  }
  state.counters["frozen"] = static_cast<double>(res.frozen);
  state.counters["kept"] = static_cast<double>(kept) / static_cast<double>(std::max<std::size_t>(1, iterations));
}

// Args: n, order, pattern.
void sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"n", "order", "pattern"});
  for (long pat : {room_pattern, free_pattern, clutter_pattern, maze_pattern})
    for (long n : {240L, 480L, 960L, 1920L, 4000L})
      for (long order : {1L, 2L}) b->Args({n, order, pat});
  b->Unit(benchmark::kMillisecond);
}
// Args: n, order, mode (0: the 11x11 window as queries, 1: the same with FMM*, 2: the agent's cell
// with complete_query_level, as the navigator solves); the room pattern.
void window_sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"n", "order", "mode"});
  for (long n : {240L, 480L, 960L, 1920L, 4000L})
    for (long order : {1L, 2L})
      for (long mode : {0L, 1L, 2L}) b->Args({n, order, mode});
  b->Unit(benchmark::kMicrosecond);
}

}  // namespace

BENCHMARK_TEMPLATE(bm_full, film::heap_queue)->Apply(sizes);
BENCHMARK_TEMPLATE(bm_full, film::binary_heap_queue)->Apply(sizes);
BENCHMARK_TEMPLATE(bm_full, film::untidy_queue)->Apply(sizes);
BENCHMARK_TEMPLATE(bm_window, film::heap_queue)->Apply(window_sizes);
BENCHMARK_TEMPLATE(bm_window, film::binary_heap_queue)->Apply(window_sizes);
BENCHMARK_TEMPLATE(bm_window, film::untidy_queue)->Apply(window_sizes);
BENCHMARK(bm_replan)
    ->ArgNames({"n", "distance", "resume"})
    ->ArgsProduct({{240}, {20, 40, 80, 120}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);
