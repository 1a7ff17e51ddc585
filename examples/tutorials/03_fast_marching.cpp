// Tutorial 03 — fast marching: the geodesic distance field FILM plans on (FILM_SPEC §2.5), around a
// wall with a door, then the same query with an early exit, and a re-plan that resumes the last
// solve after the map changed. docs/tutorials/03_fast_marching.md.
#include <film/fmm/fast_marching.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

int main() {
  // 1. A 60 x 60 traversable mask (nonzero = free) with a wall in column 30 and a door in rows 50-54.
  const std::size_t N = 60;
  std::vector<std::uint8_t> free_cells(N * N, 1);
  for (std::size_t r = 0; r < N; ++r)
    if (r < 50 || r > 54) free_cells[r * N + 30] = 0;

  // 2. Distance from a goal cell, everywhere (order 2, unit cells): like scikit-fmm's distance().
  const film::cell goal[] = {{10, 10}};
  film::fmm_problem pb;
  pb.traversable = film::make_view(static_cast<const std::uint8_t*>(free_cells.data()), N, N);
  pb.sources = goal;
  const film::fmm_options opt;  // order 2, dx = 1 cell
  film::fmm_workspace<> ws(N, N);  // binary-heap queue (exact); allocate once per grid size
  std::vector<double> dist(N * N);
  const film::fmm_result full = film::fast_marching(pb, opt, ws, film::make_view(dist.data(), N, N));
  std::printf("full field: %zu cells frozen, %zu blocked, %zu unreached, max %.2f cells\n", full.frozen, full.blocked,
              full.unreached, full.max_value);
  for (const film::cell c : {film::cell{10, 20}, film::cell{10, 40}, film::cell{52, 40}}) {
    const double straight = std::hypot(c.row - goal[0].row, c.col - goal[0].col);
    std::printf("  cell (%2d, %2d): geodesic %6.2f, straight line %6.2f\n", c.row, c.col, ws.value(c), straight);
  }

  // 3. FILM only needs the distances in the agent's window: stop once the query cells are frozen.
  std::vector<film::cell> window;
  for (std::int32_t r = 5; r <= 15; ++r)
    for (std::int32_t c = 15; c <= 25; ++c) window.push_back({r, c});
  pb.queries = window;
  const film::fmm_result early = film::fast_marching(pb, opt, ws, {});  // {} = leave the field in ws
  std::printf("early exit: status %s, %zu cells frozen (of %zu); distance to (10, 20) still %.2f\n",
              early.status == film::fmm_status::queries_frozen ? "queries_frozen" : "other", early.frozen,
              full.frozen, ws.value(film::cell{10, 20}));

  // 4. The map grows as the agent explores; the target stays. fast_marching_resume() keeps the values
  // the change cannot reach (those frozen before the first cell within 2 cells of a changed one) and
  // marches on from there: the same field as a fresh solve, bit for bit.
  pb.queries = {};
  (void)film::fast_marching(pb, opt, ws, {});
  for (std::size_t r = 40; r < 43; ++r)
    for (std::size_t c = 44; c < 47; ++c) free_cells[r * N + c] = 0;  // a newly seen box behind the wall
  const film::fmm_result resumed = film::fast_marching_resume(pb, opt, ws, film::make_view(dist.data(), N, N));
  film::fmm_workspace<> fresh_ws(N, N);
  std::vector<double> fresh(N * N);
  (void)film::fast_marching(pb, opt, fresh_ws, film::make_view(fresh.data(), N, N));
  std::printf("resumed after a box appeared: %zu of %zu values kept, the same field as a fresh solve: %s\n",
              resumed.kept, resumed.frozen, dist == fresh ? "yes" : "no");

  // 5. Bad input is an exception naming the argument and the value.
  try {
    film::fmm_options bad;
    bad.order = 3;
    (void)film::fast_marching(pb, bad, ws, {});
  } catch (const std::invalid_argument& e) {
    std::printf("error: %s\n", e.what());
  }
  return 0;
}
