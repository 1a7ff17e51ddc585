// One full decision of the composed agent at FILM's configuration (presets::film_sim(): FILM's
// film_alfred() numbers — 240² map of 5 cm, 300×300 frames strided to 150×150, 60° FOV — with the
// environment's success flag) on mid-episode states: each procedural episode of film::sim is first
// replayed for `warm-up` primitive actions untimed, then its decisions are timed. A decision is
// act() (automaton, goal, planning: traversability + FMM + short-term goal) plus observe() of the
// answer (ground-truth perception, projection into the map, marks, success test, search goal every
// 25 decisions); the simulator's rendering and rules run outside the timed region.
//
// The agent exposes no timings, so the parts are measured by shadow components fed the agent's own
// inputs at every decision, outside the agent's timed region:
//   projection — a voxel_projector projecting the same frame at the agent's pose into a second map;
//   planning   — a navigator given the agent's obstacle map, pose and goal (search cell or the
//                target's region) whenever the agent planned; a second one runs with the
//                planner's fast paths off, for the cost without them, and a third with every
//                fast path but resume_distance_field (planning_noresume_*);
//   search     — the search policy on the agent's map every 25th decision (per call).
// Medians (and means, p90, max) over the timed decisions are reported as counters, in ms of thread
// CPU time (the machine is shared; the wall-clock median is decision_ms_wall). Arg 0 = warm-up
// actions per episode, arg 1 = the agent's planner fast paths on (1) / off (0), arg 2 = FILM's
// rules (0) / film+ (1: presets::enable_film_plus(), the configuration of film_eval --planner film+;
// with ground-truth language, so reparse_alternatives has no readings to keep).
#include <film/agent/agent.hpp>
#include <film/agent/episode.hpp>
#include <film/perception/ground_truth.hpp>
#include <film/search/policies.hpp>
#include <film/sim/generator.hpp>
#include <film/sim/simulator.hpp>
#include <film/testing/archetypes.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <vector>

namespace {

using policy = film::receptacle_prior_search<8>;
using gt_agent = film::agent<film::ground_truth_perception, film::ground_truth_perception,
                             film::testing::instruction_parser_archetype, policy>;

double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}
double wall_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A clock pair: thread CPU and wall time of one region.
struct stopwatch {
  double c0 = cpu_ms(), w0 = wall_ms();
  void add(std::vector<double>& cpu, std::vector<double>& wall) const {
    cpu.push_back(cpu_ms() - c0);
    wall.push_back(wall_ms() - w0);
  }
};

void bm_agent_decision(benchmark::State& state) {
  const auto warmup = static_cast<std::size_t>(state.range(0));
  film::agent_config cfg = film::presets::film_sim();
  // Arg 1: the planner's exact fast paths (distance-field reuse, skipped unreachable solves) on / off.
  if (state.range(2) != 0) film::presets::enable_film_plus(cfg);
  cfg.planning.reuse_distance_field = cfg.planning.skip_unreachable_solves = cfg.planning.resume_distance_field =
      state.range(1) != 0;
  std::uint64_t seed = 0;
  auto ep = film::sim::generate_episode(1);
  film::sim::simulator env(ep.start);
  gt_agent a({}, {}, {}, policy{}, cfg);
  film::step_result r;
  // Shadow components (see the file comment).
  film::voxel_projector projector(cfg.projection);
  film::projection_workspace proj_ws;
  film::semantic_map shadow_map;
  std::vector<std::int32_t> lut;
  std::vector<float> depth;
  std::vector<std::int32_t> labels, instances;
  film::planning_config slow_cfg = cfg.planning;
  slow_cfg.reuse_distance_field = slow_cfg.skip_unreachable_solves = slow_cfg.resume_distance_field = false;
  film::planning_config noresume_cfg = cfg.planning;
  noresume_cfg.resume_distance_field = false;
  film::navigator<> nav(cfg.grid.rows(), cfg.grid.cols(), cfg.planning, cfg.planner_seed);
  film::navigator<> nav_slow(cfg.grid.rows(), cfg.grid.cols(), slow_cfg, cfg.planner_seed);
  film::navigator<> nav_noresume(cfg.grid.rows(), cfg.grid.cols(), noresume_cfg, cfg.planner_seed);
  std::vector<std::uint8_t> goal(cfg.grid.rows() * cfg.grid.cols());
  policy shadow_policy;
  std::array<float, 64> grid{};
  film::cell last_goal{-1, -1};
  film::class_id last_target = -2;

  const auto restart = [&] {
    for (;;) {
      ep = film::sim::generate_episode(++seed);
      env = film::sim::simulator(ep.start);
      (void)env.reset();
      a.begin_episode(env.step(film::action::look_down(15)).obs, ep.start.goal.sentence,
                      film::instruction_of(ep.start.goal), seed);
      for (std::size_t k = 0; k < warmup && !a.done(); ++k) a.observe(env.step(a.act()));
      if (a.done()) continue;  // too short for a mid-episode state
      const auto cats = a.map().categories();
      shadow_map = film::semantic_map(cfg.grid, std::vector<film::class_id>(cats.begin(), cats.end()));
      lut = shadow_map.category_lut(film::alfred_class_count);
      nav.reset();
      nav_slow.reset();
      nav_noresume.reset();
      last_goal = {-1, -1};
      last_target = -2;
      return;
    }
  };
  std::vector<double> dec_c, dec_w, act_c, act_w, obs_c, obs_w, proj_c, proj_w, plan_c, plan_w, slow_c, slow_w,
      noresume_c, noresume_w, search_c, search_w;
  std::size_t decisions = 0;
  restart();
  for (auto _ : state) {
    if (a.done()) {
      state.PauseTiming();
      restart();
      state.ResumeTiming();
    }
    const stopwatch t_act;
    const film::action act = a.act();
    t_act.add(act_c, act_w);
    state.PauseTiming();
    // Planning on what the agent planned on at this act(): its map, pose and goal.
    const film::agent_log_entry& e = a.log().back();
    if (e.goal != film::goal_kind::none) {
      std::fill(goal.begin(), goal.end(), std::uint8_t{0});
      const bool found = e.goal == film::goal_kind::object;
      if (found) {
        const auto ch = a.map().find_channel(e.target);
        if (ch) {
          const float* p = a.map().channel_data(*ch);
          for (std::size_t i = 0; i < goal.size(); ++i) goal[i] = p[i] > 0.0f;
        }
      } else {
        goal[cfg.grid.index(e.goal_cell)] = 1;
      }
      if (!(e.goal_cell == last_goal) || e.target != last_target) {
        nav.new_goal();
        nav_slow.new_goal();
        nav_noresume.new_goal();
      }
      last_goal = e.goal_cell;
      last_target = e.target;
      const auto ov = a.map().plane(film::index(film::channel::obstacle));
      const auto gv = film::make_view(static_cast<const std::uint8_t*>(goal.data()), cfg.grid.rows(), cfg.grid.cols());
      const stopwatch t_plan;
      benchmark::DoNotOptimize(nav.next_action(ov, e.pose, gv, found));
      t_plan.add(plan_c, plan_w);
      const stopwatch t_slow;
      benchmark::DoNotOptimize(nav_slow.next_action(ov, e.pose, gv, found));
      t_slow.add(slow_c, slow_w);
      const stopwatch t_noresume;
      benchmark::DoNotOptimize(nav_noresume.next_action(ov, e.pose, gv, found));
      t_noresume.add(noresume_c, noresume_w);
    }
    r = env.step(act);  // the simulator's rendering is not part of the agent's decision
    state.ResumeTiming();
    const stopwatch t_obs;
    a.observe(r);
    t_obs.add(obs_c, obs_w);
    dec_c.push_back(act_c.back() + obs_c.back());
    dec_w.push_back(act_w.back() + obs_w.back());
    ++decisions;
    state.PauseTiming();
    // Projection of the same frame at the agent's pose.
    const std::size_t h = r.obs.height_px, w = r.obs.width_px;
    depth.resize(h * w);
    labels.resize(h * w);
    instances.resize(h * w);
    film::ground_truth_perception gt;
    gt.estimate_depth(r.obs, film::make_view(depth.data(), h, w));
    gt.segment(r.obs, {film::make_view(labels.data(), h, w), film::make_view(instances.data(), h, w)});
    film::depth_frame f;
    f.depth = film::make_view(static_cast<const float*>(depth.data()), h, w);
    f.labels = film::make_view(static_cast<const std::int32_t*>(labels.data()), h, w);
    f.camera = film::pinhole_camera::from_hfov(w, h, cfg.hfov_deg);
    f.horizon_deg = a.automaton().state().horizon_deg;
    f.label_to_category = lut;
    const stopwatch t_proj;
    benchmark::DoNotOptimize(projector.project(f, a.pose(), shadow_map, proj_ws));
    t_proj.add(proj_c, proj_w);
    if (decisions % cfg.search_resample_decisions == 0) {
      const stopwatch t_search;
      shadow_policy.predict_goal(a.map().make_search_input(std::max(a.automaton().target_class(), 0)),
                                 film::make_view(grid.data(), 8, 8));
      t_search.add(search_c, search_w);
    }
    state.ResumeTiming();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(decisions));
  state.counters["decision_ms"] = median(dec_c);
  state.counters["decision_ms_wall"] = median(dec_w);
  state.counters["act_ms"] = median(act_c);
  state.counters["observe_ms"] = median(obs_c);
  state.counters["projection_ms"] = median(proj_c);
  state.counters["planning_ms"] = median(plan_c);
  state.counters["planning_noreuse_ms"] = median(slow_c);
  state.counters["search_call_ms"] = median(search_c);
  state.counters["planned"] = static_cast<double>(plan_c.size());
  state.counters["fmm_reuse_pct"] =
      nav.fmm_solves() + nav.field_reuses() == 0
          ? 0.0
          : 100.0 * static_cast<double>(nav.field_reuses()) / static_cast<double>(nav.fmm_solves() + nav.field_reuses());
  const auto mean = [](const std::vector<double>& v) {
    double sum = 0.0;
    for (double x : v) sum += x;
    return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
  };
  const auto p90 = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() * 9 / 10];
  };
  state.counters["decision_mean_ms"] = mean(dec_c);
  state.counters["decision_p90_ms"] = p90(dec_c);
  state.counters["decision_max_ms"] = dec_c.empty() ? 0.0 : *std::max_element(dec_c.begin(), dec_c.end());
  state.counters["act_mean_ms"] = mean(act_c);
  state.counters["observe_mean_ms"] = mean(obs_c);
  state.counters["planning_mean_ms"] = mean(plan_c);
  state.counters["planning_noreuse_mean_ms"] = mean(slow_c);
  state.counters["planning_p90_ms"] = p90(plan_c);
  state.counters["planning_noreuse_p90_ms"] = p90(slow_c);
  state.counters["planning_noresume_mean_ms"] = mean(noresume_c);
  state.counters["planning_noresume_p90_ms"] = p90(noresume_c);
  state.counters["fmm_resumed_pct"] =
      nav.fmm_solves() == 0 ? 0.0
                            : 100.0 * static_cast<double>(nav.resumed_solves()) / static_cast<double>(nav.fmm_solves());
  state.counters["projection_mean_ms"] = mean(proj_c);
}
BENCHMARK(bm_agent_decision)
    ->Args({30, 1, 0})
    ->Args({30, 0, 0})
    ->Args({30, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(400);

}  // namespace
