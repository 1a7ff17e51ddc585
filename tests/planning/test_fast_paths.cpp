// The planner's fast paths against the obviously-correct versions on random maps (seeds printed;
// FILM_TEST_SEED overrides them): the row-pass traversable map against the composition of the
// general morphology kernels, and the navigator's distance-field reuse and agent-level exit against
// a fresh FMM solve with the 9 candidates as queries at every decision. Also: a steady-state decision allocates nothing.
#include <film/planning.hpp>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "planning/reference_planning.hpp"
#include "projection/alloc_counter.hpp"
#include "support/data.hpp"
#include "support/film_catch.hpp"

namespace {

std::vector<float> random_obstacles(std::mt19937& gen, std::size_t rows, std::size_t cols, double density) {
  std::vector<float> obs(rows * cols, 0.0f);
  std::uniform_real_distribution<float> value(0.0f, 1.0f);
  std::bernoulli_distribution on(density);
  for (auto& v : obs) v = on(gen) ? value(gen) : 0.0f;
  return obs;
}

std::vector<std::uint8_t> random_mask(std::mt19937& gen, std::size_t n, double density) {
  std::vector<std::uint8_t> m(n, 0);
  std::bernoulli_distribution on(density);
  for (auto& v : m) v = on(gen) ? static_cast<std::uint8_t>(1 + gen() % 3) : 0;
  return m;
}

// A 240x240 world of boxes and walls, revealed to the navigator within `sight` cells of the agent.
struct world {
  std::size_t n = 240;
  std::vector<float> truth, seen;
  world(std::mt19937& gen, std::size_t boxes) : truth(n * n, 0.0f), seen(n * n, 0.0f) {
    std::uniform_int_distribution<std::size_t> pos(5, n - 40), len(3, 30);
    for (std::size_t k = 0; k < boxes; ++k) {
      const std::size_t r = pos(gen), c = pos(gen), h = len(gen), w = len(gen);
      for (std::size_t i = r; i < r + h; ++i)
        for (std::size_t j = c; j < c + w; ++j) truth[i * n + j] = 1.0f;
    }
    for (std::size_t i = 0; i < n; ++i) truth[i] = truth[(n - 1) * n + i] = truth[i * n] = truth[i * n + n - 1] = 1.0f;
  }
  [[nodiscard]] bool free_at(double x, double y) const {
    const auto r = static_cast<long>(std::floor(y / 0.05)), c = static_cast<long>(std::floor(x / 0.05));
    if (r < 0 || c < 0 || r >= static_cast<long>(n) || c >= static_cast<long>(n)) return false;
    return truth[static_cast<std::size_t>(r) * n + static_cast<std::size_t>(c)] < 0.5f;
  }
  void reveal(const film::pose2& p, long sight) {
    const auto r0 = static_cast<long>(p.y_m / 0.05), c0 = static_cast<long>(p.x_m / 0.05);
    for (long r = std::max(0L, r0 - sight); r <= std::min(static_cast<long>(n) - 1, r0 + sight); ++r)
      for (long c = std::max(0L, c0 - sight); c <= std::min(static_cast<long>(n) - 1, c0 + sight); ++c) {
        const auto i = static_cast<std::size_t>(r) * n + static_cast<std::size_t>(c);
        seen[i] = truth[i];
      }
  }
};

}  // namespace

TEST_CASE("planning: the row-pass traversable map equals the morphology-kernel composition on random maps",
          "[planning][fast]") {
  const std::uint64_t seed = film::testing::test_seed(20261214);
  INFO("seed " << seed << " (FILM_TEST_SEED)");
  std::mt19937 gen(static_cast<std::mt19937::result_type>(seed));
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t h = 1 + gen() % 40, w = 1 + gen() % 40;
    film::planning_config cfg;
    cfg.obstacle_dilation = 1 + gen() % 6;
    cfg.border_dilation = gen() % 4;
    cfg.pad = gen() % 3;
    cfg.agent_clearance = gen() % 3;
    cfg.obstacle_threshold = trial % 2 == 0 ? 0.5f : 0.2f;
    const auto obs = random_obstacles(gen, h, w, 0.02 + 0.1 * static_cast<double>(gen() % 4));
    const auto coll = random_mask(gen, h * w, 0.05), vis = random_mask(gen, h * w, 0.1);
    const bool with_coll = gen() % 4 != 0, with_vis = gen() % 4 != 0;
    const film::cell agent{static_cast<std::int32_t>(gen() % (h + 4)) - 2, static_cast<std::int32_t>(gen() % (w + 4)) - 2};
    const std::size_t hp = h + 2 * cfg.pad, wp = w + 2 * cfg.pad;
    std::vector<std::uint8_t> fast(hp * wp, 7), slow(hp * wp, 9), s1(hp * wp, 3), s2(hp * wp, 5);
    film::morphology_workspace ws1, ws2;
    const auto ov = film::make_view(obs.data(), h, w);
    const film::const_mask_view cv = with_coll ? film::make_view(coll.data(), h, w) : film::const_mask_view{};
    const film::const_mask_view vv = with_vis ? film::make_view(vis.data(), h, w) : film::const_mask_view{};
    film::detail::traversable_map_rows(ov, cv, vv, agent, cfg, film::make_view(s1.data(), hp, wp),
                                       film::make_view(fast.data(), hp, wp), ws1);
    film::detail::traversable_map_kernels(ov, cv, vv, agent, cfg, film::make_view(s2.data(), hp, wp),
                                          film::make_view(slow.data(), hp, wp), ws2);
    INFO("trial " << trial << ": " << h << " x " << w << ", square " << cfg.obstacle_dilation << ", disk "
                  << cfg.border_dilation << ", pad " << cfg.pad << ", clearance " << cfg.agent_clearance);
    REQUIRE(fast == slow);
  }
}

TEST_CASE("planning: the bounding-box goal map equals the whole-grid reference on random goals", "[planning][fast]") {
  const std::uint64_t seed = film::testing::test_seed(99);
  INFO("seed " << seed << " (FILM_TEST_SEED)");
  std::mt19937 gen(static_cast<std::mt19937::result_type>(seed));
  film::goal_workspace gw;
  film::morphology_workspace ws;
  for (int trial = 0; trial < 400; ++trial) {
    const std::size_t h = 1 + gen() % 50, w = 1 + gen() % 50;
    std::vector<std::uint8_t> goal(h * w, 0);
    const std::size_t blobs = gen() % 5;  // 0 = empty goal
    for (std::size_t b = 0; b < blobs; ++b) {
      const std::size_t r = gen() % h, c = gen() % w, bh = 1 + gen() % 8, bw = 1 + gen() % 8;
      for (std::size_t i = r; i < std::min(h, r + bh); ++i)
        for (std::size_t j = c; j < std::min(w, c + bw); ++j)
          if (gen() % 4 != 0) goal[i * w + j] = static_cast<std::uint8_t>(1 + gen() % 200);
    }
    film::planning_config cfg;
    cfg.goal_cross_half_thickness = gen() % 4;
    const std::size_t degree = trial % 3 == 0 ? 0 : gen() % 30;
    const bool found = gen() % 2 == 0;
    std::vector<std::uint8_t> fast(h * w, 5), slow(h * w, 0);
    const auto gv = film::make_view(static_cast<const std::uint8_t*>(goal.data()), h, w);
    const std::size_t nf = film::goal_map(gv, degree, found, cfg, film::make_view(fast.data(), h, w), gw, ws);
    const std::size_t ns = film::testing::reference_goal_map(gv, degree, found, cfg, film::make_view(slow.data(), h, w));
    INFO("trial " << trial << ": " << h << " x " << w << ", degree " << degree << ", found " << found);
    REQUIRE(nf == ns);
    REQUIRE(fast == slow);
  }
}

TEST_CASE("planning: field reuse, resumed solves, skipped unreachable solves and the agent-level exit give the same "
          "decisions as fresh solves on random episodes",
          "[planning][fast]") {
  const std::uint64_t seed = film::testing::test_seed(7);
  INFO("seed " << seed << " (FILM_TEST_SEED)");
  std::mt19937 gen(static_cast<std::mt19937::result_type>(seed));
  std::size_t reuses = 0, solves = 0, skipped = 0, resumed = 0;
  for (int episode = 0; episode < 8; ++episode) {
    world wd(gen, 6 + gen() % 12);
    film::planning_config fast_cfg, slow_cfg;
    fast_cfg.reuse_distance_field = fast_cfg.skip_unreachable_solves = true;
    slow_cfg.reuse_distance_field = slow_cfg.skip_unreachable_solves = slow_cfg.resume_distance_field = false;
    slow_cfg.exit_at_agent_level = false;  // the 9 candidates (or the window) as queries
    REQUIRE(fast_cfg.exit_at_agent_level);
    REQUIRE(fast_cfg.resume_distance_field);
    // FILM's 9 candidates, and the whole window read by film+'s fallback.
    fast_cfg.stg_window_fallback = slow_cfg.stg_window_fallback = episode % 4 == 3;
    fast_cfg.turn_on_blocked_diagonal = slow_cfg.turn_on_blocked_diagonal = episode % 2 == 1;
    if (episode % 3 == 2) fast_cfg.agent_clearance = slow_cfg.agent_clearance = 0;
    // A short dilation fallback keeps the test quick (each degree is one more solve).
    fast_cfg.max_goal_dilation = slow_cfg.max_goal_dilation = 3 + gen() % 5;
    film::navigator<> fast(wd.n, wd.n, fast_cfg, 11), slow(wd.n, wd.n, slow_cfg, 11);
    std::uniform_int_distribution<std::size_t> cellpos(2, wd.n - 3);
    film::pose2 pose{6.0, 6.0, 90.0 * static_cast<double>(gen() % 4)};
    while (!wd.free_at(pose.x_m, pose.y_m))
      pose = {0.05 * static_cast<double>(cellpos(gen)), 0.05 * static_cast<double>(cellpos(gen)), 0.0};
    std::vector<std::uint8_t> goal(wd.n * wd.n, 0);
    bool found = false;
    const auto new_goal = [&] {
      std::fill(goal.begin(), goal.end(), std::uint8_t{0});
      found = gen() % 2 == 0;
      std::size_t r = cellpos(gen), c = cellpos(gen);
      // Every third goal lies in a seen obstacle (reached, if at all, through the dilation fallback).
      const bool in_obstacle = gen() % 3 == 0;
      for (int tries = 0; tries < 400 && in_obstacle && wd.seen[r * wd.n + c] < 0.5f; ++tries) {
        r = cellpos(gen);
        c = cellpos(gen);
      }
      const std::size_t size = found ? 1 + gen() % 12 : 1;
      for (std::size_t i = r; i < std::min(wd.n, r + size); ++i)
        for (std::size_t j = c; j < std::min(wd.n, c + size + gen() % 3); ++j) goal[i * wd.n + j] = 1;
      fast.new_goal();
      slow.new_goal();
    };
    new_goal();
    const long sight = 20 + static_cast<long>(gen() % 40);
    for (int step = 0; step < 100; ++step) {
      wd.reveal(pose, sight);
      const auto ov = film::make_view(static_cast<const float*>(wd.seen.data()), wd.n, wd.n);
      const auto gv = film::make_view(static_cast<const std::uint8_t*>(goal.data()), wd.n, wd.n);
      const film::nav_decision a = fast.next_action(ov, pose, gv, found);
      const film::nav_decision b = slow.next_action(ov, pose, gv, found);
      INFO("episode " << episode << " step " << step);
      REQUIRE(a.action == b.action);
      REQUIRE(a.status == b.status);
      REQUIRE(a.short_term_goal == b.short_term_goal);
      REQUIRE(a.real_goal == b.real_goal);
      REQUIRE(a.goal_distance_cells == b.goal_distance_cells);  // bit-identical (both +inf when unreachable)
      REQUIRE(fast.dilation_degree() == slow.dilation_degree());
      REQUIRE(fast.wall_goal() == slow.wall_goal());
      REQUIRE(fast.traversable().shape == slow.traversable().shape);
      if (a.action == film::action_kind::stop || gen() % 40 == 0) {
        new_goal();
      } else if (a.action == film::action_kind::move_ahead) {
        const double t = film::deg_to_rad(pose.theta_deg);
        const double x = pose.x_m + 0.25 * std::cos(t), y = pose.y_m + 0.25 * std::sin(t);
        if (wd.free_at(x, y) && wd.free_at(pose.x_m + 0.125 * std::cos(t), pose.y_m + 0.125 * std::sin(t))) {
          pose.x_m = x;
          pose.y_m = y;
        }
      } else {
        pose.theta_deg += a.action == film::action_kind::rotate_left ? 90.0 : -90.0;
      }
    }
    reuses += fast.field_reuses();
    solves += fast.fmm_solves();
    skipped += fast.skipped_solves();
    resumed += fast.resumed_solves();
    REQUIRE(slow.field_reuses() == 0);
    REQUIRE(slow.skipped_solves() == 0);
    REQUIRE(slow.resumed_solves() == 0);
  }
  // The fast path must actually run, and fresh solves must still happen after changes.
  INFO("reuses " << reuses << ", solves " << solves << ", skipped " << skipped << ", resumed " << resumed);
  CHECK(reuses > 50);
  CHECK(resumed > 20);
  CHECK(skipped > 0);  // the skip path ran (the decisions above are identical either way)
  CHECK(solves > 50);
}

TEST_CASE("planning: a steady-state navigator decision allocates nothing", "[planning][alloc]") {
  const std::size_t n = 240;
  std::vector<float> obs(n * n, 0.0f);
  for (std::size_t r = 40; r < 200; ++r) obs[r * n + 120] = 1.0f;
  std::vector<std::uint8_t> goal(n * n, 0);
  for (std::size_t r = 100; r < 110; ++r)
    for (std::size_t c = 180; c < 190; ++c) goal[r * n + c] = 1;
  for (const bool reuse : {true, false}) {
    film::planning_config cfg;
    cfg.reuse_distance_field = cfg.skip_unreachable_solves = reuse;
    film::navigator<> nav(n, n, cfg);
    const auto ov = film::make_view(static_cast<const float*>(obs.data()), n, n);
    const auto gv = film::make_view(static_cast<const std::uint8_t*>(goal.data()), n, n);
    (void)nav.next_action(ov, {3.0, 6.0, 0.0}, gv, true);  // first decision: buffers reach their size
    const std::size_t before = film_test_allocation_count();
    for (int k = 0; k < 40; ++k) {
      obs[(30 + static_cast<std::size_t>(k)) * n + 60] = 1.0f;  // a changing map: fresh solves too
      const film::nav_decision d =
          nav.next_action(ov, {3.0 + 0.05 * (k % 5), 6.0, 90.0 * (k % 4)}, gv, k % 3 != 0);
      REQUIRE(d.status != film::nav_status::no_goal);
    }
    const std::size_t allocations = film_test_allocation_count() - before;  // before INFO, which may allocate
    INFO("reuse " << reuse);
    REQUIRE(allocations == 0);
  }
}
