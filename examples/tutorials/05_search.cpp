// Tutorial 05 — search: when the target is not on the map yet, FILM draws a search goal from an
// 8 x 8 distribution over the explorable area (FILM_SPEC §3). Here: the exploration mask of a small
// mapped room, the receptacle prior's distribution for an Apple (a CounterTop is on the map) next to
// the uniform policy's, and a few sampled goals. docs/tutorials/05_search.md shows the output.
#include <film/map/semantic_map.hpp>
#include <film/search.hpp>

#include <array>
#include <cstdio>
#include <string>

namespace {
template <class Policy>
void show(const char* name, Policy& policy, const film::semantic_map& map, film::coarse_grid<8>& grid,
          film::class_id target) {
  std::array<float, 64> p{};
  policy.predict_goal(map.make_search_input(target), film::make_view(p.data(), 8, 8));
  std::printf("%s: P(block) in %% over the coarse mask (rows from the top = +y up)\n", name);
  for (std::size_t i = 8; i-- > 0;) {
    std::printf("   ");
    for (std::size_t j = 0; j < 8; ++j)
      grid.in_coarse_mask(i, j) ? std::printf(" %5.1f", 100.0 * p[i * 8 + j]) : std::printf("     .");
    std::printf("\n");
  }
  film::rng g(7);  // FILM reseeds with the step count; any seed is reproducible on every platform
  std::printf("   goals:");
  for (int k = 0; k < 4; ++k) {
    const film::goal_sample s = grid.sample_goal(film::make_view(static_cast<const float*>(p.data()), 8, 8), g);
    std::printf(" block (%d, %d) -> cell (%d, %d);", s.coarse.row, s.coarse.col, s.fine.row, s.fine.col);
  }
  std::printf("\n");
}
}  // namespace

int main() {
  // 1. A map after a few steps: a 6 x 5 m room (walls), explored inside; a CounterTop along the
  //    top-right wall. Channel values are in [0, 1].
  const film::class_id apple = film::alfred_class("Apple"), counter = film::alfred_class("CounterTop");
  const std::array<film::class_id, 1> task{apple};
  film::semantic_map map(film::grid_geometry{}, film::film_episode_categories(task));
  auto ob = map.plane(film::index(film::channel::obstacle)), ex = map.plane(film::index(film::channel::explored));
  auto ct = map.plane(map.channel_of(counter));
  for (std::size_t r = 70; r <= 170; ++r)
    for (std::size_t c = 60; c <= 180; ++c) {
      const bool edge = r == 70 || r == 170 || c == 60 || c == 180;
      ob(r, c) = edge ? 1.0f : 0.0f;
      ex(r, c) = 1.0f;
      if (r >= 150 && r <= 168 && c >= 150 && c <= 178) ob(r, c) = ct(r, c) = 1.0f;  // the counter is an obstacle too
    }

  // 2. The coarse grid over the 240-cell map: blocks of 30 cells. The exploration mask is FILM's rule:
  //    the free component of the start cell, plus the obstacles dilated by 4 cells.
  film::coarse_grid<8> grid(map.rows());
  const film::exploration_rule rule = grid.compute_exploration_mask(map.plane(film::index(film::channel::obstacle)),
                                                                    {120, 120});
  std::printf("exploration mask: %zu cells (%s rule), %zu of 64 coarse blocks\n", grid.mask_count(),
              rule == film::exploration_rule::start_component ? "start-component" : "convex-hull",
              grid.coarse_mask_count());

  // 3. The prior table: where Apples lie in ALFRED (fitted from trajectories; compatibility() and
  //    from_csv() are the other sources).
  const film::search_prior table = film::search_prior::alfred_fitted();
  std::printf("Apple lies on/in:");
  const auto ranked = table.ranked(apple);
  for (std::size_t k = 0; k < 4 && k < ranked.size(); ++k)
    std::printf(" %s %.2f", std::string(film::alfred_class_name(ranked[k].first)).c_str(), ranked[k].second);
  std::printf("\n");

  // 4. Two stock policies (any SearchPolicy works: see film::network_search for a user's network).
  film::receptacle_prior_search<8> prior(table);
  film::uniform_search<8> uniform;
  show("receptacle prior", prior, map, grid, apple);
  show("uniform", uniform, map, grid, apple);
  return 0;
}
