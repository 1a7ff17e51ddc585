// Regression tests of the ALFRED importer's blocked-cell boxes (film::sim::detail::add_blocked_cell_fillers):
// without them the agent bumped into cells it saw as free floor (the "collision" mode of issue 8).
#include <film/sim/alfred_import.hpp>

#include <cstddef>
#include <vector>

#include "support/film_catch.hpp"

namespace {
// A 5 × 5 grid of 0.25 m cells, all free except `blocked` (row, col) pairs.
film::sim::scene grid_scene(const std::vector<std::pair<std::int64_t, std::int64_t>>& blocked) {
  film::sim::scene s;
  s.grid.x0_m = 1.0;
  s.grid.z0_m = -2.0;
  s.grid.rows = 5;
  s.grid.cols = 5;
  s.grid.free.assign(25, 1);
  for (const auto& [r, c] : blocked) s.grid.free[static_cast<std::size_t>(r * 5 + c)] = 0;
  return s;
}
const film::sim::structure* box_over(const film::sim::scene& s, double x, double z) {
  for (const auto& st : s.structures)
    if (x >= st.box.lo.x && x <= st.box.hi.x && z >= st.box.lo.z && z <= st.box.hi.z) return &st;
  return nullptr;
}
}  // namespace

TEST_CASE("import fillers: a blocked cell gets a visible box kept 0.2 m from its free neighbours", "[agent][import]") {
  auto s = grid_scene({{2, 2}});
  film::sim::detail::add_blocked_cell_fillers(s, 0, 0.75, 0, 0.2);
  const auto* b = box_over(s, s.grid.x_of(2), s.grid.z_of(2));
  REQUIRE(b != nullptr);
  CHECK(b->kind == film::sim::structure_kind::furniture);
  CHECK(b->box.lo.y == 0.0);
  CHECK_THAT(b->box.hi.y, Catch::Matchers::WithinAbs(0.75, 1e-9));
  CHECK_THAT(b->box.lo.x, Catch::Matchers::WithinAbs(s.grid.x_of(1) + 0.2, 1e-9));
  CHECK_THAT(b->box.hi.x, Catch::Matchers::WithinAbs(s.grid.x_of(3) - 0.2, 1e-9));
  CHECK_THAT(b->box.lo.z, Catch::Matchers::WithinAbs(s.grid.z_of(1) + 0.2, 1e-9));
  CHECK_THAT(b->box.hi.z, Catch::Matchers::WithinAbs(s.grid.z_of(3) - 0.2, 1e-9));
  // No free cell centre is under any box.
  for (std::int64_t r = 0; r < 5; ++r)
    for (std::int64_t c = 0; c < 5; ++c)
      if (s.grid.is_free(r, c)) CHECK(box_over(s, s.grid.x_of(c), s.grid.z_of(r)) == nullptr);
  CHECK(s.structures.size() == 1);
}

TEST_CASE("import fillers: the margin around the grid is walled, and runs along a row merge", "[agent][import]") {
  auto s = grid_scene({});
  film::sim::detail::add_blocked_cell_fillers(s, 0, 0.75, 2, 0.2);
  // Every margin cell centre is covered; nothing reaches past the margin's cell centres.
  for (std::int64_t r = -2; r < 7; ++r)
    for (std::int64_t c = -2; c < 7; ++c)
      if (!s.grid.is_free(r, c)) CHECK(box_over(s, s.grid.x_of(c), s.grid.z_of(r)) != nullptr);
  for (const auto& st : s.structures) {
    CHECK(st.box.lo.x >= s.grid.x_of(-2) - 1e-9);
    CHECK(st.box.hi.x <= s.grid.x_of(6) + 1e-9);
    CHECK(st.box.lo.z >= s.grid.z_of(-2) - 1e-9);
    CHECK(st.box.hi.z <= s.grid.z_of(6) + 1e-9);
  }
  // Two full rows below and above (one box each after merging, cut differently next to the grid)
  // and the side columns: far fewer boxes than the 56 margin cells.
  CHECK(s.structures.size() < 30);
}

TEST_CASE("import fillers: no box hides a recorded object or covers a receptacle", "[agent][import]") {
  auto s = grid_scene({{2, 2}, {0, 0}, {4, 4}});
  const double x = s.grid.x_of(2), z = s.grid.z_of(2);
  // Fixed: a table over cell (0, 0) (its footprint covers the centre) and a cabinet next to cell
  // (4, 4), whose front must stay in view. Movable: a book lying 0.4 m high on cell (2, 2), on
  // furniture that is not an ALFRED object.
  s.objects.push_back(film::sim::make_object(film::alfred_class("DiningTable"),
                                             {{s.grid.x_of(0) - 0.1, 0.0, s.grid.z_of(0) - 0.1},
                                              {s.grid.x_of(0) + 0.1, 0.7, s.grid.z_of(0) + 0.1}}));
  s.objects.push_back(film::sim::make_object(film::alfred_class("Cabinet"),
                                             {{s.grid.x_of(4) + 0.2, 0.0, s.grid.z_of(4) - 0.1},
                                              {s.grid.x_of(4) + 0.6, 0.8, s.grid.z_of(4) + 0.1}}));
  REQUIRE(s.objects.back().holds == film::sim::holding::inside);
  s.objects.push_back(film::sim::make_object(film::alfred_class("Book"), {{x - 0.05, 0.4, z - 0.05}, {x + 0.05, 0.45, z + 0.05}}));
  film::sim::detail::add_blocked_cell_fillers(s, 2, 0.75, 0, 0.2);
  CHECK(box_over(s, s.grid.x_of(0), s.grid.z_of(0)) == nullptr);  // the table is the geometry there
  const auto* b = box_over(s, x, z);
  REQUIRE(b != nullptr);
  CHECK(b->box.hi.y < 0.4);  // below the book
  CHECK(b->box.hi.y > 0.3);
  CHECK(box_over(s, s.grid.x_of(4), s.grid.z_of(4)) == nullptr);  // the cabinet's front stays open to view
}

TEST_CASE("import fillers: an object on the floor next to a blocked cell lowers its box but keeps it visible",
          "[agent][import]") {
  auto s = grid_scene({{2, 2}});
  const double x = s.grid.x_of(2), z = s.grid.z_of(2);
  // A shoe on the free cell next to it, 0.3 m from the blocked cell's centre.
  s.objects.push_back(film::sim::make_object(film::alfred_class("Boots"), {{x + 0.25, 0.0, z - 0.05}, {x + 0.35, 0.1, z + 0.05}}));
  film::sim::detail::add_blocked_cell_fillers(s, 0, 0.75, 0, 0.2);
  const auto* b = box_over(s, x, z);
  REQUIRE(b != nullptr);
  CHECK_THAT(b->box.hi.y, Catch::Matchers::WithinAbs(0.15, 1e-9));
}
