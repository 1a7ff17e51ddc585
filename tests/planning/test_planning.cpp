#include <film/planning.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "support/data.hpp"
#include "support/film_catch.hpp"

namespace {

struct map_fixture {
  std::size_t n;
  std::vector<float> obstacle;
  std::vector<std::uint8_t> goal;
  explicit map_fixture(std::size_t size) : n(size), obstacle(size * size, 0.0f), goal(size * size, 0) {}
  void wall(std::size_t r0, std::size_t r1, std::size_t c0, std::size_t c1) {
    for (std::size_t r = r0; r < r1; ++r)
      for (std::size_t c = c0; c < c1; ++c) obstacle[r * n + c] = 1.0f;
  }
  // Clears rows [r0, r1) × cols [c0, c1) of obstacles.
  void open(std::size_t r0, std::size_t r1, std::size_t c0, std::size_t c1) {
    for (std::size_t r = r0; r < r1; ++r)
      for (std::size_t c = c0; c < c1; ++c) obstacle[r * n + c] = 0.0f;
  }
  // Marks rows [r0, r1) × cols [c0, c1) as the goal.
  void goal_box(std::size_t r0, std::size_t r1, std::size_t c0, std::size_t c1) {
    for (std::size_t r = r0; r < r1; ++r)
      for (std::size_t c = c0; c < c1; ++c) goal[r * n + c] = 1;
  }
  // The walls of the box rows [r0, r1) × cols [c0, c1), `t` cells thick.
  void box(std::size_t r0, std::size_t r1, std::size_t c0, std::size_t c1, std::size_t t = 1) {
    wall(r0, r0 + t, c0, c1);
    wall(r1 - t, r1, c0, c1);
    wall(r0, r1, c0, c0 + t);
    wall(r0, r1, c1 - t, c1);
  }
  [[nodiscard]] film::strided_view<const float, 2> obs() const { return film::make_view(obstacle.data(), n, n); }
  [[nodiscard]] film::const_mask_view g() const { return film::make_view(goal.data(), n, n); }
};

film::pose2 at(film::cell c, double theta) { return {(c.col + 0.5) * 0.05, (c.row + 0.5) * 0.05, theta}; }

}  // namespace

TEST_CASE("planning: traversable map dilates an obstacle by FILM's 4x4 square and the 3x3 cross", "[planning]") {
  const std::size_t n = 30;
  std::vector<float> obs(n * n, 0.0f);
  obs[10 * n + 12] = 0.9f;
  obs[20 * n + 20] = 0.4f;  // below the 0.5 threshold: ignored
  std::vector<std::uint8_t> out((n + 2) * (n + 2)), scratch(out.size());
  film::morphology_workspace ws;
  const film::planning_config cfg;
  film::traversable_map(film::make_view(static_cast<const float*>(obs.data()), n, n), {}, {}, {0, 0}, cfg,
                        film::make_view(scratch.data(), n + 2, n + 2), film::make_view(out.data(), n + 2, n + 2), ws);
  // Blocked: rows 8..11 x cols 10..13 (square), grown by the cross; +1 for the padding.
  for (int r = 0; r < 32; ++r)
    for (int c = 0; c < 32; ++c) {
      const int rr = r - 1, cc = c - 1;
      const bool sq = rr >= 8 && rr <= 11 && cc >= 10 && cc <= 13;
      const bool grown = sq || (rr >= 7 && rr <= 12 && cc >= 10 && cc <= 13) || (rr >= 8 && rr <= 11 && cc >= 9 && cc <= 14);
      INFO("cell " << r << ", " << c);
      REQUIRE((out[static_cast<std::size_t>(r) * (n + 2) + static_cast<std::size_t>(c)] == 0) == grown);
    }
}

TEST_CASE("planning: the collision strip is 2 cells deep, 20-25 cm ahead, width 10 on the first collision", "[planning]") {
  const std::size_t n = 60;
  std::vector<std::uint8_t> coll(n * n, 0);
  const film::planning_config cfg;
  const film::pose2 p{1.0, 1.0, 0.0};
  const std::size_t w = film::next_collision_width(cfg.collision_width, p, p, cfg);
  REQUIRE(w == 10);
  REQUIRE(film::next_collision_width(15, p, p, cfg) == 15);
  REQUIRE(film::next_collision_width(10, p, {1.1, 1.0, 0.0}, cfg) == 5);
  REQUIRE(film::mark_collision(p, p, w, cfg, film::make_view(coll.data(), n, n)));
  std::size_t marked = 0;
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < n; ++c)
      if (coll[r * n + c]) {
        ++marked;
        REQUIRE((c == 24 || c == 25));
        REQUIRE((r >= 16 && r <= 25));
      }
  REQUIRE(marked == 20);
  // A move of 0.25 m is not a collision.
  REQUIRE_FALSE(film::mark_collision(p, {1.25, 1.0, 0.0}, w, cfg, film::make_view(coll.data(), n, n)));
}

TEST_CASE("planning: stop threshold is 11 cells, 7 under heavy dilation; action rule turns by 45 degrees", "[planning]") {
  const film::planning_config cfg;
  REQUIRE(film::stop_threshold_cells(0, cfg) > 11.0);
  REQUIRE(film::stop_threshold_cells(0, cfg) < 11.0 + 1e-9);
  REQUIRE(std::fabs(film::stop_threshold_cells(6, cfg) - 7.0) < 1e-9);
  REQUIRE(std::fabs(film::stg_dist_mask(0, 0, 5) - std::sqrt(2 * 4.5 * 4.5)) < 1e-12);
  REQUIRE(film::stg_dist_mask(5, 5, 5) == 5.0);
  const film::cell a{50, 50};
  REQUIRE(film::choose_action(a, 0.0, {50, 55}, cfg) == film::action_kind::move_ahead);
  REQUIRE(film::choose_action(a, 0.0, {55, 50}, cfg) == film::action_kind::rotate_left);   // +row is left of +col
  REQUIRE(film::choose_action(a, 0.0, {45, 50}, cfg) == film::action_kind::rotate_right);
  REQUIRE(film::choose_action(a, 90.0, {55, 55}, cfg) == film::action_kind::move_ahead);  // 45 degrees: not > 45
  REQUIRE(film::choose_action(a, 180.0, {50, 55}, cfg) != film::action_kind::move_ahead);
}

TEST_CASE("planning: short-term goal keeps the agent's cell in FILM, the window's lowest walkable cell with stg_window_fallback", "[planning]") {
  // A field far from the goal (no stop) that falls only through a gap off the 9 candidates, toward
  // the cell (+3, +4) of the agent: every candidate is blocked (+inf) or higher than the agent's cell.
  const film::cell agent{50, 50};
  const auto field = [&](film::cell c) {
    const int dr = c.row - agent.row, dc = c.col - agent.col;
    if (dr == 0 && dc == 0) return 100.0;
    if (dr >= 1 && dr <= 3 && dc >= 1 && dc <= 4) return 100.0 - dr - dc;  // the gap, lowest at (+3, +4)
    return std::abs(dr) + std::abs(dc) == 5 || std::abs(dr) == 5 || std::abs(dc) == 5
               ? std::numeric_limits<double>::infinity()
               : 100.0 + std::abs(dr) + std::abs(dc);
  };
  film::planning_config cfg;
  const film::stg_result film_rule = film::short_term_goal(field, agent, 0, 1000.0, cfg);
  CHECK_FALSE(film_rule.stop);
  CHECK(film_rule.goal == agent);  // FILM: the centre wins when no candidate is lower
  cfg.stg_window_fallback = true;
  const film::stg_result fallback = film::short_term_goal(field, agent, 0, 1000.0, cfg);
  CHECK_FALSE(fallback.stop);
  CHECK(fallback.goal == film::cell{53, 54});
  // A goal cell behind the obstacle the agent faces (value 0, 4 cells away: Δ / dist_mask = −100 / 5)
  // drops faster than reject_ratio allows, so the fallback rejects it as FILM rejects a candidate.
  const auto behind_wall = [&](film::cell c) { return c == film::cell{50, 46} ? 0.0 : field(c); };
  CHECK(film::short_term_goal(behind_wall, agent, 0, 1000.0, cfg).goal == film::cell{53, 54});
  // A candidate that is lower still wins as in FILM: the fallback only replaces a centre win.
  const auto with_candidate = [&](film::cell c) { return c == film::cell{55, 55} ? 95.0 : field(c); };  // above the gap's 93
  CHECK(film::short_term_goal(with_candidate, agent, 0, 1000.0, cfg).goal == film::cell{55, 55});
  // Near the goal the stop test wins and the goal is untouched.
  const auto near = [&](film::cell c) { return field(c) - 95.0; };
  const film::stg_result stop = film::short_term_goal(near, agent, 0, 1000.0, cfg);
  CHECK(stop.stop);
  CHECK(stop.goal == agent);
}

TEST_CASE("planning: goal map uses component centres, cross dilation, and adds back a found region", "[planning]") {
  const std::size_t n = 20;
  std::vector<std::uint8_t> goal(n * n, 0), out(n * n, 0);
  for (std::size_t r = 4; r <= 6; ++r)
    for (std::size_t c = 4; c <= 8; ++c) goal[r * n + c] = 1;  // centre (5, 6)
  goal[15 * n + 15] = 1;
  film::goal_workspace gw;
  film::morphology_workspace ws;
  const film::planning_config cfg;
  const auto gv = film::make_view(static_cast<const std::uint8_t*>(goal.data()), n, n);
  REQUIRE(film::goal_map(gv, 0, false, cfg, film::make_view(out.data(), n, n), gw, ws) == 2);
  REQUIRE(out[5 * n + 6] == 1);
  REQUIRE(out[15 * n + 15] == 1);
  REQUIRE(film::goal_map(gv, 0, true, cfg, film::make_view(out.data(), n, n), gw, ws) == 15 + 1);
  // Degree 3 cross around (15, 15): rows 12..18 x cols 13..17 and rows 13..17 x cols 12..18, clipped.
  (void)film::goal_map(gv, 3, false, cfg, film::make_view(out.data(), n, n), gw, ws);
  REQUIRE(out[12 * n + 15] == 1);
  REQUIRE(out[15 * n + 18] == 1);
  REQUIRE(out[12 * n + 12] == 0);
}

TEST_CASE("planning: navigator turns toward the goal, moves, and stops at 0.55 m", "[planning]") {
  map_fixture m(100);
  m.goal[50 * 100 + 80] = 1;
  film::navigator<> nav(100, 100);
  // Facing +col with the goal ahead: move.
  auto d = nav.next_action(m.obs(), at({50, 40}, 0.0), m.g());
  REQUIRE(d.action == film::action_kind::move_ahead);
  REQUIRE(d.status == film::nav_status::moving);
  REQUIRE(std::fabs(d.goal_distance_cells - 40.0) < 1e-9);
  // Facing +row (90 degrees): the goal is to the right.
  nav.reset();
  d = nav.next_action(m.obs(), at({50, 40}, 90.0), m.g());
  REQUIRE(d.action == film::action_kind::rotate_right);
  // 10 cells (50 cm) away: stop; 12 cells: keep moving.
  nav.reset();
  d = nav.next_action(m.obs(), at({50, 70}, 0.0), m.g());
  REQUIRE(d.action == film::action_kind::stop);
  REQUIRE(d.status == film::nav_status::reached);
  nav.reset();
  d = nav.next_action(m.obs(), at({50, 68}, 0.0), m.g());
  REQUIRE(d.action == film::action_kind::move_ahead);
}

namespace {
// A point agent (0.25 m moves, 90 degree turns) on a true occupancy grid; returns decisions used
// until stop, or -1.
int drive(film::navigator<>& nav, const map_fixture& known, const std::vector<std::uint8_t>& truth, film::pose2 pose,
          int max_steps, film::pose2* final_pose = nullptr) {
  const std::size_t n = known.n;
  for (int step = 0; step < max_steps; ++step) {
    const auto d = nav.next_action(known.obs(), pose, known.g());
    if (d.action == film::action_kind::stop) {
      if (final_pose) *final_pose = pose;
      return step;
    }
    if (d.action == film::action_kind::rotate_left) pose.theta_deg = film::wrap_deg(pose.theta_deg + 90);
    if (d.action == film::action_kind::rotate_right) pose.theta_deg = film::wrap_deg(pose.theta_deg - 90);
    if (d.action == film::action_kind::move_ahead) {
      const film::pose2 next = film::apply_odometry(pose, 0.25, 0.0, 0.0);
      bool blocked = false;
      for (int k = 1; k <= 5; ++k) {
        const film::pose2 q = film::apply_odometry(pose, 0.05 * k, 0.0, 0.0);
        const auto r = static_cast<long>(std::floor(q.y_m / 0.05)), c = static_cast<long>(std::floor(q.x_m / 0.05));
        if (r < 0 || c < 0 || r >= static_cast<long>(n) || c >= static_cast<long>(n) ||
            truth[static_cast<std::size_t>(r) * n + static_cast<std::size_t>(c)])
          blocked = true;
      }
      if (!blocked) pose = next;
    }
  }
  return -1;
}
}  // namespace

TEST_CASE("planning: navigator goes around a wall", "[planning]") {
  map_fixture m(120);
  m.wall(20, 90, 58, 62);  // a wall between the agent and the goal
  m.goal[50 * 120 + 90] = 1;
  film::navigator<> nav(120, 120);
  film::pose2 end;
  const int steps = drive(nav, m, std::vector<std::uint8_t>(m.obstacle.begin(), m.obstacle.end()), at({50, 30}, 0.0), 300, &end);
  REQUIRE(steps > 0);
  REQUIRE(std::hypot(end.x_m - 90.5 * 0.05, end.y_m - 50.5 * 0.05) < 0.55 + 0.05);
}

TEST_CASE("planning: navigator escapes after collisions with an unmapped obstacle", "[planning]") {
  map_fixture m(120);
  m.goal[50 * 120 + 95] = 1;
  std::vector<std::uint8_t> truth(120 * 120, 0);
  for (std::size_t r = 35; r < 66; ++r)
    for (std::size_t c = 60; c < 63; ++c) truth[r * 120 + c] = 1;  // not in the obstacle map
  film::navigator<> nav(120, 120);
  film::pose2 end;
  const int steps = drive(nav, m, truth, at({50, 30}, 0.0), 400, &end);
  REQUIRE(steps > 0);
  std::size_t marked = 0;
  const auto cm = nav.collision_map();
  for (std::size_t r = 0; r < 120; ++r)
    for (std::size_t c = 0; c < 120; ++c) marked += cm(r, c) != 0;
  REQUIRE(marked > 0);
  REQUIRE(std::hypot(end.x_m - 95.5 * 0.05, end.y_m - 50.5 * 0.05) < 0.55 + 0.05);
}

TEST_CASE("planning: an unreachable goal falls back to dilation, then to a wall goal", "[planning]") {
  map_fixture m(100);
  // The goal sits inside a closed box far larger than any dilation can bridge... a thin box first:
  m.box(40, 61, 40, 61);
  m.goal[50 * 100 + 50] = 1;
  film::navigator<> nav(100, 100);
  auto d = nav.next_action(m.obs(), at({20, 20}, 0.0), m.g());  // first decision: no fallback yet
  d = nav.next_action(m.obs(), at({20, 20}, 0.0), m.g());
  REQUIRE(d.status == film::nav_status::unreachable_fallback);
  REQUIRE(nav.dilation_degree() > 0);   // the cross dilation grew until the goal became reachable
  REQUIRE(std::isfinite(d.goal_distance_cells));
  // A goal in a separate sealed region of a split map: no dilation < 60 reaches it -> wall goal.
  map_fixture s(100);
  s.wall(0, 100, 10, 90);  // an 80-cell-thick wall
  s.goal[50 * 100 + 95] = 1;
  film::navigator<> nav2(100, 100);
  (void)nav2.next_action(s.obs(), at({50, 3}, 90.0), s.g());
  d = nav2.next_action(s.obs(), at({50, 3}, 90.0), s.g());
  REQUIRE(d.status == film::nav_status::unreachable_fallback);
  REQUIRE(nav2.wall_goal().has_value());
  REQUIRE_FALSE(d.real_goal);
  REQUIRE(nav2.wall_goal()->col < 10);
}

TEST_CASE("planning: fallback_from_first_decision applies the unreachable-goal fallback at the first decision", "[planning]") {
  // A goal sealed in a small box: its reachable field is the goal cell alone (the dilated walls fill
  // the box), so FILM's filled value at the agent (field max + 1 = 1) passes the stop test.
  map_fixture m(100);
  m.box(45, 56, 45, 56);
  m.goal[50 * 100 + 50] = 1;
  film::navigator<> film_rule(100, 100);
  const auto d0 = film_rule.next_action(m.obs(), at({20, 20}, 0.0), m.g());
  REQUIRE(d0.action == film::action_kind::stop);  // FILM: "reached" 30+ cells from an unreachable goal
  REQUIRE(d0.status == film::nav_status::reached);
  REQUIRE(std::isinf(d0.goal_distance_cells));
  film::planning_config cfg;
  cfg.fallback_from_first_decision = true;
  film::navigator<> nav(100, 100, cfg);
  const auto d1 = nav.next_action(m.obs(), at({20, 20}, 0.0), m.g());
  REQUIRE(d1.status == film::nav_status::unreachable_fallback);
  REQUIRE(d1.action != film::action_kind::stop);
  REQUIRE(nav.dilation_degree() > 0);
  REQUIRE(std::isfinite(d1.goal_distance_cells));
  REQUIRE(d1.goal_distance_cells > 11.0);
}

TEST_CASE("planning: relaxed_obstacle_dilation lets a boxed-in agent out through a gap the 4x4 dilation closes", "[planning]") {
  // A pocket (rows/cols 10-40) whose only exit is a 5-cell gap in its right wall; the goal is 160+
  // cells away, beyond any goal dilation < 60.
  const std::size_t n = 240;
  map_fixture m(n);
  m.wall(10, 11, 10, 41);
  m.wall(40, 41, 10, 41);
  m.wall(10, 41, 10, 11);
  m.wall(10, 23, 40, 41);
  m.wall(28, 41, 40, 41);  // gap: rows 23-27 of column 40
  m.goal[200 * n + 200] = 1;
  const std::vector<std::uint8_t> truth(m.obstacle.begin(), m.obstacle.end());
  const film::pose2 start = at({25, 25}, 0.0);
  const auto gap_open = [&](const film::navigator<>& nav) {
    const std::size_t p = nav.config().pad;
    return nav.traversable()(25 + p, 40 + p) != 0;
  };

  film::navigator<> film_rule(n, n);
  (void)film_rule.next_action(m.obs(), start, m.g());
  auto d = film_rule.next_action(m.obs(), start, m.g());
  REQUIRE_FALSE(gap_open(film_rule));
  REQUIRE(film_rule.wall_goal().has_value());  // FILM: a wall goal inside the pocket
  REQUIRE_FALSE(d.real_goal);
  REQUIRE_FALSE(film_rule.relaxed());

  film::planning_config cfg;
  cfg.relaxed_obstacle_dilation = 2;
  film::navigator<> nav(n, n, cfg);
  (void)nav.next_action(m.obs(), start, m.g());
  d = nav.next_action(m.obs(), start, m.g());
  REQUIRE(nav.relaxed());
  REQUIRE(gap_open(nav));
  REQUIRE_FALSE(nav.wall_goal().has_value());
  REQUIRE(d.real_goal);
  REQUIRE(std::isfinite(d.goal_distance_cells));
  // Driven by a point agent, it leaves the pocket and reaches the goal; FILM's rule stops inside.
  film::pose2 end;
  nav.reset();
  REQUIRE(drive(nav, m, truth, start, 600, &end) > 0);
  REQUIRE(std::hypot(end.x_m - 200.5 * 0.05, end.y_m - 200.5 * 0.05) < 0.55 + 0.05);
  film_rule.reset();
  REQUIRE(drive(film_rule, m, truth, start, 600, &end) >= 0);
  REQUIRE(end.x_m < 41 * 0.05);
  REQUIRE(end.y_m < 41 * 0.05);
  // A new goal returns to FILM's dilation.
  nav.new_goal();
  REQUIRE_FALSE(nav.relaxed());
}

TEST_CASE("planning: entering the relaxed map forgets the collision strips marked so far", "[planning]") {
  const std::size_t n = 240;
  film::planning_config cfg;
  cfg.relaxed_obstacle_dilation = 2;
  film::navigator<> nav(n, n, cfg);
  map_fixture open_map(n);
  open_map.goal[50 * n + 200] = 1;
  const film::pose2 here = at({50, 50}, 0.0);
  REQUIRE(nav.next_action(open_map.obs(), here, open_map.g()).action == film::action_kind::move_ahead);
  (void)nav.next_action(open_map.obs(), here, open_map.g());  // it did not move: a collision strip
  const auto marked = [&] {
    std::size_t k = 0;
    const auto cm = nav.collision_map();
    for (std::size_t r = 0; r < n; ++r)
      for (std::size_t c = 0; c < n; ++c) k += cm(r, c) != 0;
    return k;
  };
  REQUIRE(marked() > 0);
  REQUIRE_FALSE(nav.relaxed());
  // The agent is now sealed in a box (3 cells thick, even the thinner dilation keeps it closed).
  map_fixture sealed(n);
  sealed.goal = open_map.goal;
  sealed.box(35, 66, 35, 66, 3);
  const auto d = nav.next_action(sealed.obs(), at({50, 45}, 0.0), sealed.g());
  REQUIRE(nav.relaxed());
  REQUIRE(marked() == 0);
  REQUIRE(nav.wall_goal().has_value());
  REQUIRE_FALSE(d.real_goal);
}

TEST_CASE("planning: choose_action_avoiding takes the unblocked heading nearest the goal", "[planning]") {
  film::planning_config cfg;
  const film::cell a{50, 50};
  const unsigned heading_180 = 1u << 2;
  // The goal 141° off +col (4 rows up, 5 columns left): from heading 90° FILM turns left toward
  // 180°; with 180° blocked from this cell the agent moves ahead along 90° (51° off) instead.
  const film::cell up_left{54, 45};
  CHECK(film::choose_action(a, 90.0, up_left, cfg) == film::action_kind::rotate_left);
  CHECK(film::choose_action_avoiding(a, 90.0, up_left, heading_180, cfg) == film::action_kind::move_ahead);
  // ... and from heading 180° (blocked) it turns right, toward 90°.
  CHECK(film::choose_action(a, 180.0, up_left, cfg) == film::action_kind::move_ahead);
  CHECK(film::choose_action_avoiding(a, 180.0, up_left, heading_180, cfg) == film::action_kind::rotate_right);
  // The goal straight ahead along a blocked heading: the neighbours are 90° off, so FILM's rule
  // with the move replaced by a turn (right when the goal is straight ahead).
  CHECK(film::choose_action_avoiding(a, 0.0, {50, 55}, 1u, cfg) == film::action_kind::rotate_right);
  CHECK(film::choose_action_avoiding(a, 0.0, {51, 55}, 1u, cfg) == film::action_kind::rotate_left);  // goal a bit left
  // Every heading blocked: FILM's turn, or a turn instead of its move.
  CHECK(film::choose_action_avoiding(a, 0.0, {55, 50}, 15u, cfg) == film::action_kind::rotate_left);
  CHECK(film::choose_action_avoiding(a, 0.0, {50, 55}, 15u, cfg) == film::action_kind::rotate_right);
  // The goal exactly behind, only the opposite heading free: the agent turns to the side FILM's
  // rule turns there (right: FILM wraps the angle to (−180, 180], so it is +180).
  CHECK(film::relative_goal_deg(a, 0.0, {50, 45}) == 180.0);
  CHECK(film::choose_action(a, 0.0, {50, 45}, cfg) == film::action_kind::rotate_right);
  CHECK(film::choose_action_avoiding(a, 0.0, {50, 45}, 1u | 2u | 8u, cfg) == film::action_kind::rotate_right);
  CHECK(film::choose_action_avoiding(a, 270.0, {55, 50}, 1u | 4u | 8u, cfg) == film::action_kind::rotate_right);
  // Nothing blocked: FILM's rule exactly, on random goals and headings.
  const auto seed = film::testing::test_seed(31);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> off(-5, 5), quarter(0, 3);
  for (int k = 0; k < 500; ++k) {
    const film::cell g{a.row + off(rng), a.col + off(rng)};
    const double theta = 90.0 * quarter(rng);
    REQUIRE(film::choose_action_avoiding(a, theta, g, 0u, cfg) == film::choose_action(a, theta, g, cfg));
  }
}

TEST_CASE("planning: avoid_blocked_moves never repeats a MoveAhead blocked from the same cell and heading", "[planning]") {
  const std::size_t n = 240;
  map_fixture open_map(n);
  open_map.goal[50 * n + 200] = 1;
  map_fixture sealed(n);
  sealed.goal = open_map.goal;
  sealed.box(35, 66, 35, 66, 3);
  const film::pose2 here = at({50, 50}, 0.0);
  // Blocked at `here`, then boxed in (the relaxed map forgets the strip), then back at `here` facing
  // the goal on the open map: FILM's rules move ahead into the known obstacle again.
  const auto replay = [&](bool avoid) {
    film::planning_config cfg;
    cfg.relaxed_obstacle_dilation = 2;
    cfg.avoid_blocked_moves = avoid;
    film::navigator<> nav(n, n, cfg);
    REQUIRE(nav.next_action(open_map.obs(), here, open_map.g()).action == film::action_kind::move_ahead);
    (void)nav.next_action(open_map.obs(), here, open_map.g());  // it did not move: blocked
    (void)nav.next_action(sealed.obs(), at({50, 45}, 0.0), sealed.g());
    REQUIRE(nav.relaxed());
    const auto cm = nav.collision_map();
    REQUIRE(cm(50, 55) == 0);  // the strip 20-25 cm ahead of `here` was forgotten
    const std::size_t vetoed_before = nav.vetoed_moves();
    const auto d = nav.next_action(open_map.obs(), here, open_map.g());
    return std::make_pair(d.action, std::make_pair(nav.vetoed_moves() - vetoed_before, nav.collision_map()(50, 55)));
  };
  const auto film_rules = replay(false);
  CHECK(film_rules.first == film::action_kind::move_ahead);
  CHECK(film_rules.second.first == 0);
  const auto avoided = replay(true);
  // The goal is straight ahead: turn right, and the strip is marked again.
  CHECK(avoided.first == film::action_kind::rotate_right);
  CHECK(avoided.second.first == 1);
  CHECK(avoided.second.second != 0);
}

TEST_CASE("planning: move_blocked_before() answers from the blocked-move memory, by cell and heading", "[planning]") {
  const std::size_t n = 120;
  map_fixture m(n);
  m.goal[50 * n + 100] = 1;
  const film::pose2 here = at({50, 50}, 0.0);
  for (const bool avoid : {false, true}) {
    INFO("avoid_blocked_moves " << avoid);
    film::planning_config cfg;
    cfg.avoid_blocked_moves = avoid;
    film::navigator<> nav(n, n, cfg);
    REQUIRE(nav.next_action(m.obs(), here, m.g()).action == film::action_kind::move_ahead);
    CHECK_FALSE(nav.move_blocked_before(here));
    (void)nav.next_action(m.obs(), here, m.g());  // it did not move: blocked
    CHECK(nav.move_blocked_before(here) == avoid);
    CHECK(nav.move_blocked_before({here.x_m + 0.01, here.y_m - 0.01, 360.0}) == avoid);  // same cell, same heading
    CHECK_FALSE(nav.move_blocked_before({here.x_m, here.y_m, 90.0}));                   // another heading
    CHECK_FALSE(nav.move_blocked_before(at({50, 45}, 0.0)));                            // another cell
    nav.reset();
    CHECK_FALSE(nav.move_blocked_before(here));
  }
}

namespace {
// A navigator on the relaxed map's settings with the blocked-move memory (and
// relaxed_keeps_blocked_moves = `keep`) after a MoveAhead from `here` toward `open_map`'s goal was
// blocked (the second decision sees the same pose).
film::navigator<> blocked_at(const map_fixture& open_map, const film::pose2& here, bool keep) {
  film::planning_config cfg;
  cfg.relaxed_obstacle_dilation = 2;
  cfg.avoid_blocked_moves = true;
  cfg.relaxed_keeps_blocked_moves = keep;
  film::navigator<> nav(open_map.n, open_map.n, cfg);
  REQUIRE(nav.next_action(open_map.obs(), here, open_map.g()).action == film::action_kind::move_ahead);
  (void)nav.next_action(open_map.obs(), here, open_map.g());
  return nav;
}
}  // namespace

TEST_CASE("planning: relaxed_keeps_blocked_moves keeps a blocked move's strip on the relaxed map, at the initial width",
          "[planning]") {
  const std::size_t n = 240;
  map_fixture open_map(n);
  open_map.goal[50 * n + 200] = 1;
  map_fixture sealed(n);
  sealed.goal = open_map.goal;
  sealed.box(25, 76, 25, 76, 3);  // about 2 m² inside: the strip does not box the agent in
  const film::pose2 here = at({50, 50}, 0.0);
  // Blocked at `here` (first collision: width 10, rows 47-56 of columns 55-56), then sealed in the
  // box, where the goal is unreachable on both maps: the relaxed map is entered.
  const auto strip_after_relaxing = [&](bool keep) {
    film::navigator<> nav = blocked_at(open_map, here, keep);
    const auto cm = nav.collision_map();
    REQUIRE(cm(47, 55) != 0);
    REQUIRE(cm(56, 56) != 0);
    (void)nav.next_action(sealed.obs(), at({50, 45}, 0.0), sealed.g());
    REQUIRE(nav.relaxed());
    std::vector<std::uint8_t> out(n * n);
    for (std::size_t r = 0; r < n; ++r)
      for (std::size_t c = 0; c < n; ++c) out[r * n + c] = cm(r, c);
    return out;
  };
  const auto forgotten = strip_after_relaxing(false), kept = strip_after_relaxing(true);
  CHECK(std::count(forgotten.begin(), forgotten.end(), std::uint8_t{1}) == 0);
  // Width 5 (rows 49-53) of columns 55-56, nothing else.
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < n; ++c) {
      INFO("cell " << r << ", " << c);
      REQUIRE((kept[r * n + c] != 0) == (r >= 49 && r <= 53 && (c == 55 || c == 56)));
    }
}

TEST_CASE("planning: relaxed_keeps_blocked_moves forgets the strips too when they box the agent in", "[planning]") {
  // A pocket (rows/cols 20-35, 2 cells thick) whose only exit is a 5-cell gap in its right wall,
  // which FILM's 4x4 dilation closes and the relaxed map opens. The agent was blocked facing the
  // gap: its strip (columns 33-34, rows 27-31) closes the gap again, and the pocket is < 1 m².
  const std::size_t n = 240;
  map_fixture open_map(n);
  open_map.goal[28 * n + 200] = 1;
  map_fixture pocket(n);
  pocket.goal = open_map.goal;
  pocket.box(20, 36, 20, 36, 2);
  for (std::size_t r = 26; r < 31; ++r)
    for (std::size_t c = 34; c < 36; ++c) pocket.obstacle[r * n + c] = 0.0f;
  const film::pose2 here = at({28, 28}, 0.0);
  const auto after_blocked_move = [&](bool keep) {
    film::navigator<> nav = blocked_at(open_map, here, keep);
    // One cell to the left (at `here` itself the veto would mark the strip again after the plan).
    const film::nav_decision d = nav.next_action(pocket.obs(), at({28, 27}, 0.0), pocket.g());
    REQUIRE(nav.relaxed());
    const auto cm = nav.collision_map();
    std::size_t marked = 0;
    for (std::size_t r = 0; r < n; ++r)
      for (std::size_t c = 0; c < n; ++c) marked += cm(r, c) != 0;
    return std::make_pair(d, marked);
  };
  for (const bool keep : {false, true}) {
    INFO("relaxed_keeps_blocked_moves " << keep);
    const auto [d, marked] = after_blocked_move(keep);
    CHECK(marked == 0);
    CHECK(d.real_goal);  // through the gap, not a wall goal inside the pocket
    CHECK(std::isfinite(d.goal_distance_cells));
  }
}

TEST_CASE("planning: stop_when_blocked_near_goal stops a blocked agent within 0.55 m of a heavily dilated goal",
          "[planning]") {
  // A counter (solid block, 0.5 m deep) with the goal on it 2-4 cells behind its front: reachable
  // only at a heavy goal dilation (degree >= 6: the cross must cross the dilated front), where §2.5
  // stops at 0.35 m. The agent stands 0.4 m from the goal, facing the counter's front beside it,
  // and moves ahead; the move is blocked (the next decision sees the same pose). The collision
  // strip falls on cells the dilated counter already blocks, so the distance does not change.
  map_fixture m(120);
  m.wall(40, 80, 70, 80);
  for (std::size_t r = 58; r < 62; ++r)
    for (std::size_t c = 72; c < 75; ++c) m.goal[r * 120 + c] = 1;
  const film::pose2 pose = at({50, 66}, 0.0);
  const auto decide = [&](bool rule) {
    film::planning_config cfg;
    cfg.stop_when_blocked_near_goal = rule;
    cfg.fallback_from_first_decision = true;  // §2.7's dilation at the first decision already
    film::navigator<> nav(120, 120, cfg);
    const film::nav_decision first = nav.next_action(m.obs(), pose, m.g());
    INFO("first decision: distance " << first.goal_distance_cells << " cells, degree " << nav.dilation_degree());
    REQUIRE(first.action == film::action_kind::move_ahead);
    REQUIRE(nav.dilation_degree() >= 6);
    REQUIRE(first.goal_distance_cells >= 7.0);
    REQUIRE(first.goal_distance_cells < 11.0);
    return nav.next_action(m.obs(), pose, m.g());  // blocked: the pose did not change
  };
  const film::nav_decision film_rule = decide(false), rule = decide(true);
  CHECK(film_rule.action == film::action_kind::move_ahead);  // FILM bumps again
  CHECK(film_rule.status != film::nav_status::reached);
  CHECK(rule.action == film::action_kind::stop);
  CHECK(rule.status == film::nav_status::reached);
  CHECK(rule.goal_distance_cells == film_rule.goal_distance_cells);
}

TEST_CASE("planning: square_goal_fallback reaches a goal that lies diagonally from the agent's region", "[planning]") {
  // Everything is obstacle except the agent's room (rows and cols 10-49); the object sits at
  // (75, 75), diagonally beyond the room's corner. FILM's cross (rows and columns through the
  // goal) never touches the room at any degree, so FILM falls back to a wall goal; a square
  // around the object touches it from half-width ~28 (the corner at Chebyshev distance 25, plus
  // the obstacle dilation).
  map_fixture m(120);
  m.wall(0, 120, 0, 120);
  m.open(10, 50, 10, 50);
  m.goal_box(74, 77, 74, 77);
  const film::pose2 start = at({25, 25}, 0.0);
  film::planning_config cfg;
  cfg.fallback_from_first_decision = true;
  film::navigator<> film_rule(120, 120, cfg);
  const film::nav_decision a = film_rule.next_action(m.obs(), start, m.g());
  CHECK(a.status == film::nav_status::unreachable_fallback);
  CHECK_FALSE(a.real_goal);  // a wall goal
  CHECK(film_rule.wall_goal().has_value());
  CHECK(film_rule.square_goal() == 0);

  cfg.square_goal_fallback = 36;
  film::navigator<> nav(120, 120, cfg);
  const film::nav_decision b = nav.next_action(m.obs(), start, m.g());
  INFO("square half-width " << nav.square_goal() << ", distance " << b.goal_distance_cells);
  CHECK(b.real_goal);
  CHECK_FALSE(nav.wall_goal().has_value());
  CHECK(std::isfinite(b.goal_distance_cells));
  CHECK(nav.square_goal() >= 25);
  CHECK(nav.square_goal() <= 36);
  // Driving there stops at the heavy-dilation distance (7 cells) from the square, next to the corner.
  film::pose2 end;
  const std::size_t k = nav.square_goal();
  const int steps = drive(nav, m, std::vector<std::uint8_t>(m.obstacle.begin(), m.obstacle.end()), start, 200, &end);
  REQUIRE(steps > 0);
  const double er = end.y_m / 0.05, ec = end.x_m / 0.05;
  const double cheb = std::max(std::fabs(er - 75.5), std::fabs(ec - 75.5));
  CHECK(cheb <= static_cast<double>(k) + 1.5 + 7.0 + 2.0);  // square edge + goal extent + stop distance + cell rounding
  CHECK(er < 50.0);
  CHECK(ec < 50.0);
  // A new goal forgets the square.
  nav.new_goal();
  CHECK(nav.square_goal() == 0);
}

namespace {
// A closed pocket (rows and cols 10-70) whose only opening is a 5-cell gap in its right wall,
// closed by FILM's 4x4 obstacle dilation and open on the relaxed 2x2 map; the object lies in its
// middle at (39-41, 39-41), 30 cells from every wall. The agent stands outside at (40, 100).
map_fixture pocket_with_object() {
  map_fixture m(160);
  m.wall(10, 11, 10, 71);
  m.wall(70, 71, 10, 71);
  m.wall(10, 71, 10, 11);
  m.wall(10, 38, 70, 71);
  m.wall(43, 71, 70, 71);  // gap: rows 38-42 of column 70
  m.goal_box(39, 42, 39, 42);
  return m;
}

// Everything is obstacle except the agent's room (rows and cols 10-69) and an alcove below it
// (rows 70-89, cols 20-34); the object sits at (75-77, 75-77), diagonally beyond the room's corner.
// The cross's row arm reaches the alcove only at a large degree (~40), a square around the object
// reaches the room's corner at a small half-width.
map_fixture room_with_alcove() {
  map_fixture m(120);
  m.wall(0, 120, 0, 120);
  m.open(10, 70, 10, 70);
  m.open(70, 90, 20, 35);
  m.goal_box(75, 78, 75, 78);
  return m;
}
}  // namespace

TEST_CASE("planning: early_fallback_degree reaches a found object on the relaxed map before the cross grows far",
          "[planning]") {
  const map_fixture m = pocket_with_object();
  const std::vector<std::uint8_t> truth(m.obstacle.begin(), m.obstacle.end());
  const film::pose2 start = at({40, 100}, 180.0);
  film::planning_config cfg;
  cfg.relaxed_obstacle_dilation = 2;
  cfg.fallback_from_first_decision = true;
  // Without the option the cross grows until an arm leaves the pocket (about 33: through a wall
  // and its dilation), and the agent stops outside the pocket.
  film::navigator<> film_rule(160, 160, cfg);
  const film::nav_decision a = film_rule.next_action(m.obs(), start, m.g());
  INFO("without the option: degree " << film_rule.dilation_degree() << ", relaxed " << film_rule.relaxed());
  REQUIRE(std::isfinite(a.goal_distance_cells));
  REQUIRE_FALSE(film_rule.relaxed());
  REQUIRE(film_rule.dilation_degree() > 30);
  film::pose2 end;
  film_rule.reset();
  REQUIRE(drive(film_rule, m, truth, start, 600, &end) >= 0);
  const bool inside = end.x_m < 70 * 0.05 && end.y_m > 10 * 0.05 && end.y_m < 70 * 0.05;
  CHECK_FALSE(inside);

  cfg.early_fallback_degree = 30;
  film::navigator<> nav(160, 160, cfg);
  const film::nav_decision b = nav.next_action(m.obs(), start, m.g());
  INFO("with it: degree " << nav.dilation_degree() << ", relaxed " << nav.relaxed() << ", distance "
                          << b.goal_distance_cells);
  REQUIRE(nav.relaxed());
  REQUIRE(nav.dilation_degree() == 0);  // the object's own region, through the gap
  REQUIRE(b.real_goal);
  REQUIRE(nav.early_relaxed_maps() == 1);
  // Driven by a point agent, it enters the pocket and stops within the stop distance of the object.
  nav.reset();
  const int steps = drive(nav, m, truth, start, 600, &end);
  REQUIRE(steps > 0);
  CHECK(std::hypot(end.x_m - 40.5 * 0.05, end.y_m - 40.5 * 0.05) < 0.55 + 1.5 * 0.05);
  nav.new_goal();
  CHECK_FALSE(nav.relaxed());
}

TEST_CASE("planning: early_fallback_degree takes the square goal before the cross grows far", "[planning]") {
  const map_fixture m = room_with_alcove();
  const std::vector<std::uint8_t> truth(m.obstacle.begin(), m.obstacle.end());
  const film::pose2 start = at({40, 40}, 0.0);
  film::planning_config cfg;
  cfg.relaxed_obstacle_dilation = 2;
  cfg.fallback_from_first_decision = true;
  cfg.square_goal_fallback = 18;
  film::navigator<> film_rule(120, 120, cfg);
  (void)film_rule.next_action(m.obs(), start, m.g());
  INFO("without the option: degree " << film_rule.dilation_degree() << ", square " << film_rule.square_goal());
  REQUIRE(film_rule.dilation_degree() > 30);  // the row arm into the alcove
  REQUIRE(film_rule.square_goal() == 0);

  cfg.early_fallback_degree = 30;
  film::navigator<> nav(120, 120, cfg);
  const film::nav_decision b = nav.next_action(m.obs(), start, m.g());
  INFO("with it: degree " << nav.dilation_degree() << ", square " << nav.square_goal() << ", relaxed "
                          << nav.relaxed());
  REQUIRE(b.real_goal);
  REQUIRE_FALSE(nav.relaxed());  // the relaxed map was tried, failed and was undone
  REQUIRE(nav.dilation_degree() == 30);
  REQUIRE(nav.square_goal() >= 1);
  REQUIRE(nav.square_goal() <= 18);
  REQUIRE(nav.early_relaxed_maps() == 0);
  REQUIRE(nav.early_square_goals() == 1);
  // The agent stops at the room's corner, near the object; FILM's cross takes it into the alcove.
  film::pose2 end;
  const std::size_t k = nav.square_goal();
  nav.reset();
  REQUIRE(drive(nav, m, truth, start, 400, &end) > 0);
  const double cheb = std::max(std::fabs(end.y_m / 0.05 - 76.5), std::fabs(end.x_m / 0.05 - 76.5));
  CHECK(cheb <= static_cast<double>(k) + 1.5 + 7.0 + 2.0);  // square edge + goal extent + stop distance + rounding
  film_rule.reset();
  REQUIRE(drive(film_rule, m, truth, start, 400, &end) > 0);
  CHECK(end.y_m / 0.05 > 69.0);  // in the alcove
  CHECK(end.x_m / 0.05 < 35.0);
}

TEST_CASE("planning: early_fallback_degree restores the map and its strips when neither fallback reaches",
          "[planning]") {
  // The alcove room without the square fallback: the relaxed map does not reach the object either,
  // so every decision must be the one without the option, collision strips included (an unmapped
  // block on the way makes the agent bump and mark strips before and between the fallbacks).
  const map_fixture m = room_with_alcove();
  std::vector<std::uint8_t> truth(m.obstacle.begin(), m.obstacle.end());
  for (std::size_t r = 56; r < 64; ++r)
    for (std::size_t c = 26; c < 46; ++c) truth[r * 120 + c] = 1;  // not on the map, across the way
  film::planning_config cfg;
  cfg.relaxed_obstacle_dilation = 2;
  cfg.fallback_from_first_decision = true;
  film::navigator<> plain(120, 120, cfg);
  cfg.early_fallback_degree = 30;
  film::navigator<> nav(120, 120, cfg);
  film::pose2 pa = at({40, 40}, 0.0), pb = pa;
  std::size_t collided = 0;
  bool retried = false;
  for (int step = 0; step < 200; ++step) {
    const film::nav_decision a = plain.next_action(m.obs(), pa, m.g());
    const film::nav_decision b = nav.next_action(m.obs(), pb, m.g());
    INFO("decision " << step);
    REQUIRE(a.action == b.action);
    REQUIRE(a.goal_distance_cells == b.goal_distance_cells);
    REQUIRE(a.short_term_goal == b.short_term_goal);
    REQUIRE(plain.dilation_degree() == nav.dilation_degree());
    REQUIRE(std::equal(plain.collision_map().data, plain.collision_map().data + 120 * 120, nav.collision_map().data));
    if (step == 0 || retried) REQUIRE(nav.dilation_degree() > 30);  // so the fallbacks were tried at 30, and undone
    retried = false;
    if (a.action == film::action_kind::stop) break;
    if (a.action == film::action_kind::rotate_left) pa.theta_deg = film::wrap_deg(pa.theta_deg + 90);
    if (a.action == film::action_kind::rotate_right) pa.theta_deg = film::wrap_deg(pa.theta_deg - 90);
    if (a.action == film::action_kind::move_ahead) {
      const film::pose2 next = film::apply_odometry(pa, 0.25, 0.0, 0.0);
      const auto r = static_cast<std::size_t>(std::floor(next.y_m / 0.05)), c = static_cast<std::size_t>(std::floor(next.x_m / 0.05));
      if (truth[r * 120 + c] == 0) {
        pa = next;
      } else {  // and a goal change (as the agent's new search goal): the fallbacks run again, with the strip
        ++collided;
        plain.new_goal();
        nav.new_goal();
        retried = true;
      }
    }
    pb = pa;
  }
  INFO("collisions " << collided);
  CHECK(collided > 0);
  CHECK(nav.early_relaxed_maps() == 0);
}

TEST_CASE("planning: bad configuration and shapes throw", "[planning][errors]") {
  using Catch::Matchers::Contains;
  film::planning_config cfg;
  cfg.fmm_order = 3;
  REQUIRE_THROWS_WITH(film::navigator<>(10, 10, cfg), Contains("fmm_order 3"));
  cfg = {};
  cfg.relaxed_obstacle_dilation = 4;
  REQUIRE_THROWS_WITH(film::navigator<>(10, 10, cfg), Contains("relaxed_obstacle_dilation 4 must be < obstacle_dilation 4"));
  cfg = {};
  cfg.relaxed_keeps_blocked_moves = true;
  REQUIRE_THROWS_WITH(film::navigator<>(10, 10, cfg), Contains("relaxed_keeps_blocked_moves needs avoid_blocked_moves"));
  cfg = {};
  cfg.early_fallback_degree = 30;
  REQUIRE_THROWS_WITH(film::navigator<>(10, 10, cfg),
                      Contains("early_fallback_degree 30 needs relaxed_obstacle_dilation or square_goal_fallback > 0 "
                               "(they are 0, 0)"));
  cfg.square_goal_fallback = 18;
  REQUIRE_NOTHROW(film::navigator<>(10, 10, cfg));
  cfg.early_fallback_degree = 59;
  REQUIRE_THROWS_WITH(film::navigator<>(10, 10, cfg), Contains("must be < max_goal_dilation - 1 = 59"));
  cfg = {};
  cfg.cell_size_m = -1;
  REQUIRE_THROWS_WITH(film::navigator<>(10, 10, cfg), Contains("cell_size_m -1"));
  film::navigator<> nav(10, 10);
  map_fixture m(12);
  REQUIRE_THROWS_WITH(nav.next_action(m.obs(), {0.2, 0.2, 0.0}, m.g()), Contains("obstacle has shape 12 x 12, expected 10 x 10"));
  map_fixture e(10);
  const auto d = nav.next_action(e.obs(), {0.2, 0.2, 0.0}, e.g());
  REQUIRE(d.status == film::nav_status::no_goal);
}

TEST_CASE("planning: fmm_sources(), traversable() and agent_cell() are the problem the navigator solved", "[planning]") {
  // A fresh full solve of the exposed problem gives the navigator's distance at the agent, bit for
  // bit, on a map with a wall (two decisions) and with a goal the dilation fallback had to grow.
  const auto solve_exposed = [](const film::navigator<>& nav) {
    const film::const_mask_view trav = nav.traversable();
    film::fmm_workspace<> ws(trav.shape[0], trav.shape[1]);
    film::fmm_problem pb;
    pb.traversable = trav;
    pb.sources = nav.fmm_sources();
    film::fmm_options opt;
    opt.order = nav.config().fmm_order;
    opt.unblock_sources = true;
    (void)film::fast_marching(pb, opt, ws);
    return ws.value(nav.agent_cell());
  };
  const auto check = [&](const film::navigator<>& nav, const film::nav_decision& d, film::cell agent) {
    const auto pad = static_cast<std::int32_t>(nav.config().pad);
    REQUIRE(nav.agent_cell() == film::cell{agent.row + pad, agent.col + pad});
    REQUIRE_FALSE(nav.fmm_sources().empty());
    const double v = solve_exposed(nav);
    if (std::isfinite(d.goal_distance_cells))
      REQUIRE(v == d.goal_distance_cells);
    else
      REQUIRE(std::isinf(v));
  };
  map_fixture m(100);
  m.wall(20, 80, 48, 52);
  m.goal[50 * 100 + 80] = 1;
  m.goal[51 * 100 + 80] = 1;
  film::navigator<> nav(100, 100);
  REQUIRE(nav.fmm_sources().empty());
  auto d = nav.next_action(m.obs(), at({50, 20}, 0.0), m.g());
  check(nav, d, {50, 20});
  // Every source is a goal cell (padded) of the plain goal.
  const auto pad = static_cast<std::int32_t>(nav.config().pad);
  for (const film::cell& s : nav.fmm_sources())
    REQUIRE(m.goal[static_cast<std::size_t>(s.row - pad) * 100 + static_cast<std::size_t>(s.col - pad)] == 1);
  d = nav.next_action(m.obs(), at({30, 30}, 90.0), m.g());
  check(nav, d, {30, 30});
  // A goal inside a box: the dilation fallback's last solve is the one exposed.
  map_fixture b(100);
  b.box(40, 61, 40, 61);
  b.goal[50 * 100 + 50] = 1;
  film::navigator<> nav2(100, 100);
  (void)nav2.next_action(b.obs(), at({20, 20}, 0.0), b.g());
  d = nav2.next_action(b.obs(), at({20, 20}, 0.0), b.g());
  REQUIRE(nav2.dilation_degree() > 0);
  REQUIRE(nav2.fmm_sources().size() > 1);  // the cross-dilated goal
  check(nav2, d, {20, 20});
  nav2.reset();
  REQUIRE(nav2.fmm_sources().empty());
}
