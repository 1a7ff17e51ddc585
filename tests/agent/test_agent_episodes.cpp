// End-to-end: the composed agent with ground-truth perception and language on procedural episodes
// (and, with FILM_ALFRED_DATA, on imported ALFRED episodes).
#include <film/agent/agent.hpp>
#include <film/agent/episode.hpp>
#include <film/eval/runner.hpp>
#include <film/language/parser.hpp>
#include <film/perception/degraded.hpp>
#include <film/perception/ground_truth.hpp>
#include <film/search/policies.hpp>
#include <film/sim/alfred_import.hpp>
#include <film/sim/generator.hpp>
#include <film/sim/simulator.hpp>
#include <film/testing/archetypes.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "language/model_path.hpp"
#include "support/data.hpp"
#include "support/film_catch.hpp"

namespace {
using gt_agent = film::agent<film::ground_truth_perception, film::ground_truth_perception,
                             film::testing::instruction_parser_archetype, film::receptacle_prior_search<8>>;
gt_agent make_agent() {
  return gt_agent(film::ground_truth_perception{}, film::ground_truth_perception{},
                  film::testing::instruction_parser_archetype{}, film::receptacle_prior_search<8>{}, film::presets::film_sim());
}
film::episode_result run(std::uint64_t scene_seed, std::uint64_t agent_seed, film::task_type t) {
  film::sim::generator_options g;
  g.task = t;
  const auto ep = film::sim::generate_episode(scene_seed, g);
  auto a = make_agent();
  return film::evaluate_sim_episode(ep.start, a, agent_seed);
}
}  // namespace

TEST_CASE("agent episodes: ground-truth perception solves procedural episodes of every task type", "[agent][e2e]") {
  const auto base = film::testing::test_seed(100);
  INFO("base seed " << base);
  for (const auto t : film::all_task_types) {
    int solved = 0;
    std::string notes;
    for (std::uint64_t k = 0; k < 4 && solved == 0; ++k) {
      const auto r = run(film::derive_seed(base, k), k, t);
      solved += r.success;
      notes += " [seed " + std::to_string(k) + ": " + std::to_string(r.satisfied) + "/" + std::to_string(r.total) +
               " in " + std::to_string(r.steps) + " steps, " + r.details + "]";
    }
    INFO(film::to_string(t) << notes);
    CHECK(solved > 0);
  }
}

TEST_CASE("agent episodes: results do not depend on the thread count", "[agent][e2e]") {
  const auto episode = [](const film::episode_context& ctx) {
    const auto ep = film::sim::generate_episode(ctx.seed);
    auto a = make_agent();
    auto r = film::evaluate_sim_episode(ep.start, a, ctx.seed);
    r.index = ctx.index;
    return r;
  };
  film::runner_options one, two;
  one.seed = two.seed = film::testing::test_seed(7);
  INFO("seed " << one.seed);
  one.threads = 1;
  two.threads = 2;
  const auto a = film::run_episodes(6, episode, one);
  const auto b = film::run_episodes(6, episode, two);
  REQUIRE(a.results.size() == 6);
  CHECK(a.results == b.results);
}

namespace {
// The valid_seen trajectories of the task type whose folder names start with `type`.
std::vector<std::filesystem::path> valid_seen_trajectories(const std::filesystem::path& alfred, std::string_view type) {
  std::vector<std::filesystem::path> out;
  for (const auto& task : std::filesystem::directory_iterator(alfred / "json_2.1.0" / "valid_seen"))
    if (task.path().filename().string().starts_with(type))
      for (const auto& trial : std::filesystem::directory_iterator(task.path())) out.push_back(trial.path() / "traj_data.json");
  std::sort(out.begin(), out.end());
  return out;
}
// FILM's 12 m map (presets::film_alfred(), FILM_SPEC Table 0) for a film+ rule whose failure was
// traced on it: film+ maps 16 m since the eighteenth session (presets::film_plus_map_cells), and on
// the larger map the agent takes other paths through these episodes, where the traced failure
// no longer occurs either way.
void use_films_map(film::agent_config& c) { c.grid = film::grid_geometry{}; }
// film+ without the twenty-second session's blocked-move rules (the planner's
// relaxed_keeps_blocked_moves, the agent's ahead_free_uses_blocked_moves), for a rule whose failure
// was traced before them: they change the agent's paths, and on the new paths some of these
// episodes no longer meet the traced failure without the rule under test either.
void without_blocked_move_rules(film::agent_config& c) {
  c.planning.relaxed_keeps_blocked_moves = false;
  c.ahead_free_uses_blocked_moves = false;
}
// How the episode's world is built: the importer's and the simulator's options.
struct world_options {
  film::sim::import_options import{};
  film::sim::simulator_options sim{};
};
// The world as film::sim built it before the nineteenth session, where a target inside a closed
// receptacle could be seen: drawn where its box sticks out of the receptacle's (draw_shut_in), and
// the two doors of a double cabinet in one box each (no split_door_twins).
world_options see_through_world() {
  world_options w;
  w.import.split_door_twins = false;
  w.sim.draw_shut_in = true;
  return w;
}
// Runs the film+ agent (configured further by `edit`) with `Perception` as depth estimator and
// segmenter (made by `perception(seed)`) and gt language on the imported episode (built as `world`
// says) through `make_env(sim)`; returns the task name.
template <class Perception, class MakePerception, class Edit, class MakeEnv>
std::string run_film_plus_with(MakePerception&& perception, const std::filesystem::path& traj,
                               const std::filesystem::path& alfred, std::uint64_t seed, Edit&& edit, MakeEnv&& make_env,
                               const world_options& world = {}) {
  const auto ep = film::sim::import_alfred(traj, alfred / "layouts", world.import);
  auto cfg = film::presets::film_sim();
  constexpr bool learned = std::is_same_v<Perception, film::degraded_perception>;  // as film_eval --perception degraded
  film::presets::enable_film_plus(cfg, learned ? film::presets::depth_source::learned : film::presets::depth_source::ground_truth);
  if constexpr (learned) film::presets::use_learned_depth(cfg);
  edit(cfg);
  film::agent<Perception, Perception, film::testing::instruction_parser_archetype, film::receptacle_prior_search<8>> a(
      perception(seed), perception(seed), film::testing::instruction_parser_archetype{}, film::receptacle_prior_search<8>{},
      cfg);
  film::sim::simulator sim(ep.start, world.sim);
  auto env = make_env(sim);
  (void)film::run_episode(env, a, ep.start.goal.sentence, film::instruction_of(ep.start.goal), seed);
  return ep.task;
}
// degraded_perception with its default knobs, seeded as film_eval seeds it (per episode).
film::degraded_perception degraded_perception_seeded(std::uint64_t seed) {
  film::degraded_perception_config d;
  d.seed = seed;
  return film::degraded_perception(d);
}
// run_film_plus_with() with ground-truth perception.
template <class Edit, class MakeEnv>
std::string run_film_plus(const std::filesystem::path& traj, const std::filesystem::path& alfred, std::uint64_t seed,
                          Edit&& edit, MakeEnv&& make_env, const world_options& world = {}) {
  return run_film_plus_with<film::ground_truth_perception>([](std::uint64_t) { return film::ground_truth_perception{}; },
                                                            traj, alfred, seed, std::forward<Edit>(edit),
                                                            std::forward<MakeEnv>(make_env), world);
}

// The traj_data.json files of the named trials of an ALFRED split (each must exist).
std::vector<std::filesystem::path> split_trajectories(const std::filesystem::path& alfred, std::string_view split,
                                                      const std::vector<std::string>& trials) {
  std::vector<std::filesystem::path> out;
  for (const auto& t : trials) {
    out.push_back(alfred / "json_2.1.0" / split / t / "traj_data.json");
    REQUIRE(std::filesystem::exists(out.back()));
  }
  return out;
}
std::vector<std::filesystem::path> valid_seen_trajectories(const std::filesystem::path& alfred,
                                                           const std::vector<std::string>& trials) {
  return split_trajectories(alfred, "valid_seen", trials);
}

// One episode of film_eval's ALFRED suite: its trial, the annotation it follows and its index in
// the split (film_eval seeds it with derive_seed(1, index), its default --seed 1).
struct eval_episode {
  std::string name;
  std::size_t annotation, episode;
};
// What a rule changed on some eval_episode runs: the summed counts with it and without it, and the
// episodes that counted.
struct eval_on_off {
  std::size_t with = 0, without = 0;
  std::string tasks;
};
// Runs each episode of `split` as film_eval did, with a rule on and off: `run(traj, seed, world,
// on)` runs one episode and returns what it counts.
template <class Run>
eval_on_off eval_episodes_on_and_off(const std::filesystem::path& alfred, std::string_view split,
                                     const std::vector<eval_episode>& episodes, Run&& run) {
  eval_on_off out;
  for (const eval_episode& e : episodes) {
    const auto traj = split_trajectories(alfred, split, {e.name}).front();
    world_options world;
    world.import.annotation = e.annotation;
    for (const bool on : {true, false}) {
      const std::size_t n = run(traj, film::derive_seed(1, e.episode), world, on);
      (on ? out.with : out.without) += n;
      if (n > 0) out.tasks += " " + std::to_string(e.episode) + (on ? " (with)" : " (without)");
    }
  }
  return out;
}

// One side of an on/off comparison of a film+ rule: the summed per-episode counts and the tasks
// of the episodes that counted.
struct rule_run {
  std::size_t count = 0;
  std::string tasks;
};
// Runs `episode(traj, seed, on)` — which returns {count, task name} for one episode — on every
// trajectory with the rule on, then off (episode k gets derive_seed(base, k) both times).
template <class Episode>
std::pair<rule_run, rule_run> rule_on_and_off(const std::vector<std::filesystem::path>& trajs, std::uint64_t base,
                                              Episode&& episode) {
  std::pair<rule_run, rule_run> out;
  for (const bool on : {true, false}) {
    rule_run& r = on ? out.first : out.second;
    for (std::size_t k = 0; k < trajs.size(); ++k) {
      const auto [n, task] = episode(trajs[k], film::derive_seed(base, k), on);
      r.count += n;
      if (n > 0) r.tasks += " " + task;
    }
  }
  return out;
}
}  // namespace

namespace {
// The object ids of the successful pickups and puts of one episode, in order.
struct pick_put_log {
  std::vector<std::string> picked, placed;
  std::vector<std::string> receptacles;  // where each placed goal object went (goal_receptacle())
};
struct logging_env {
  film::sim::simulator& sim;
  pick_put_log& log;
  // The id of `r` or of its nearest container whose id names the goal's parent class, as ALFRED's
  // goal test matches receptacles (a slice put on a plate inside the fridge is in the fridge).
  [[nodiscard]] std::string goal_receptacle(std::int32_t r) const {
    const auto& st = sim.state();
    const auto name = film::alfred_class_name(st.goal.parent_target);
    for (std::int32_t p = r; p >= 0; p = st.objects[static_cast<std::size_t>(p)].parent)
      if (st.objects[static_cast<std::size_t>(p)].id.find(name) != std::string::npos) return st.objects[static_cast<std::size_t>(p)].id;
    return r >= 0 ? st.objects[static_cast<std::size_t>(r)].id : std::string();
  }
  film::observation reset() { return sim.reset(); }
  film::step_result step(const film::action& a) {
    const std::int32_t held = sim.state().agent.held;
    film::step_result r = sim.step(a);
    if (r.success && a.kind == film::action_kind::pickup_object)
      log.picked.push_back(sim.state().objects[static_cast<std::size_t>(sim.state().agent.held)].id);
    if (r.success && a.kind == film::action_kind::put_object && held >= 0) {
      const auto& o = sim.state().objects[static_cast<std::size_t>(held)];
      log.placed.push_back(o.id);
      if (o.id.find(film::alfred_class_name(sim.state().goal.object_target)) != std::string::npos)  // not the knife
        log.receptacles.push_back(goal_receptacle(o.parent));
    }
    return r;
  }
};
}  // namespace

namespace {
// The pick_two_obj_and_place trajectories of valid_seen with the film+ rule `flag` on, then off:
// an episode counts when `note(log)` returns a text (printed after its task name).
template <class Note>
std::pair<rule_run, rule_run> pick_two_on_and_off(const std::filesystem::path& alfred, std::uint64_t base,
                                                  bool film::agent_config::*flag, Note&& note, bool films_map = false) {
  const auto trajs = valid_seen_trajectories(alfred, "pick_two_obj_and_place");
  REQUIRE(trajs.size() > 20);
  return rule_on_and_off(trajs, base, [&](const auto& traj, std::uint64_t seed, bool on) {
    pick_put_log log;
    const std::string task = run_film_plus(
        traj, alfred, seed,
        [&](film::agent_config& c) {
          c.*flag = on;
          if (films_map) use_films_map(c);
        },
        [&](film::sim::simulator& sim) { return logging_env{sim, log}; });
    const std::optional<std::string> n = note(log);
    return std::pair{std::size_t{n ? 1u : 0u}, n ? task + *n : task};
  });
}
}  // namespace

TEST_CASE("agent episodes: pick_two never picks up again the object it placed (exclude_placed_from_view)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  const auto base = film::testing::test_seed(11);
  INFO("base seed " << base);
  // Episodes whose second successful pickup takes the object of the first put.
  const auto [with, without] =
      pick_two_on_and_off(*alfred, base, &film::agent_config::exclude_placed_from_view, [](const pick_put_log& log) {
        const bool repicked = log.picked.size() >= 2 && !log.placed.empty() && log.picked[1] == log.placed[0];
        return repicked ? std::optional<std::string>("") : std::nullopt;
      }, /*films_map=*/true);  // on film+'s 16 m map, with the option, 1 re-pick (Book-Desk-302)
  INFO("re-picked with the option: " << with.count << with.tasks << "; without: " << without.count << without.tasks);
  CHECK(with.count == 0);
  CHECK(without.count > 0);  // the case exists: the placed object is in view right after the put
}

TEST_CASE("agent episodes: pick_two does not pick up again an object it placed out of view "
          "(placed_unseen_on_first_receptacle)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // train episodes of film_eval (--seed 1, twentieth session) whose first object landed beyond the
  // frame on a desk and a coffee table: nothing appeared where exclude_placed_from_view looks, and
  // the second pickup took the placed object again.
  const std::vector<eval_episode> episodes{
      {"pick_two_obj_and_place-Mug-None-Desk-313/trial_T20190908_220402_027299", 0, 2209},
      {"pick_two_obj_and_place-CreditCard-None-CoffeeTable-217/trial_T20190909_053611_198561", 1, 2082}};
  const eval_on_off r = eval_episodes_on_and_off(*alfred, "train", episodes, [&](const auto& traj, std::uint64_t seed,
                                                                                 const world_options& world, bool on) {
    pick_put_log log;
    (void)run_film_plus(
        traj, *alfred, seed,
        [&](film::agent_config& c) {
          without_blocked_move_rules(c);  // with them, one of the two no longer re-picks without the rule
          c.placed_unseen_on_first_receptacle = on;
        },
        [&](film::sim::simulator& sim) { return logging_env{sim, log}; }, world);
    return std::size_t{log.picked.size() >= 2 && !log.placed.empty() && log.picked[1] == log.placed[0] ? 1u : 0u};
  });
  INFO("re-picked the placed object:" << r.tasks);
  CHECK(r.with == 0);
  CHECK(r.without == episodes.size());
}

TEST_CASE("agent episodes: under degraded perception, pick_two finds where it placed an object it did not segment "
          "(put_cells_from_frame_change)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  const auto base = film::testing::test_seed(41);
  INFO("base seed " << base);
  // With degraded perception (misses, erosion, depth noise) the segmenter often labels nothing of
  // the object where it appeared at the first put (52 of the 124 pick_two annotations, thirteenth
  // session), so exclude_placed_from_view has no cells and the agent may take the placed object again.
  const auto trajs = valid_seen_trajectories(*alfred, "pick_two_obj_and_place");
  REQUIRE(trajs.size() > 20);
  const auto [with, without] = rule_on_and_off(trajs, base, [&](const auto& traj, std::uint64_t seed, bool on) {
    pick_put_log log;
    const std::string task = run_film_plus_with<film::degraded_perception>(
        degraded_perception_seeded, traj, *alfred, seed,
        [&](film::agent_config& c) {
          c.put_cells_from_frame_change = on;
          // The twenty-first session's rule for a put left out of view also finds these placed
          // objects (on the first receptacle) without the colour change: off, to test this one.
          c.placed_unseen_on_first_receptacle = false;
        },
        [&](film::sim::simulator& sim) { return logging_env{sim, log}; });
    const bool repicked = log.picked.size() >= 2 && !log.placed.empty() && log.picked[1] == log.placed[0];
    return std::pair{std::size_t{repicked ? 1u : 0u}, task};
  });
  INFO("re-picked with the option: " << with.count << with.tasks << "; without: " << without.count << without.tasks);
  CHECK(with.count < without.count);
}

TEST_CASE("agent episodes: pick_two puts the second object into the receptacle of the first (place_second_with_first)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  const auto base = film::testing::test_seed(19);
  INFO("base seed " << base);
  // Episodes whose first two successful puts of goal objects went into two different receptacles.
  const auto [with, without] =
      pick_two_on_and_off(*alfred, base, &film::agent_config::place_second_with_first, [](const pick_put_log& log) {
        const auto& r = log.receptacles;
        const bool split = r.size() >= 2 && r[0] != r[1];
        return split ? std::optional<std::string>(" (" + r[0] + ", " + r[1] + ")") : std::nullopt;
      });
  INFO("two receptacles with the rule: " << with.count << with.tasks << "; without: " << without.count << without.tasks);
  CHECK(with.count == 0);
  CHECK(without.count > 0);  // the case exists: several drawers or cabinets of the class
}

TEST_CASE("agent episodes: under degraded perception, pick_two's second object goes into the first's receptacle, "
          "also among stacked shelves (place_second_with_first)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // valid_seen episodes where film_eval --perception degraded (--seed 1, twentieth session) put the
  // second object into another instance of the class: the first receptacle was out of view and the
  // rule gave way to FILM's largest instance (726 a shelf, 752-753 a counter top, 805 a drawer), or
  // the shelf below it shared its map cells (724).
  const std::vector<eval_episode> episodes{
      {"pick_two_obj_and_place-Glassbottle-None-Shelf-1/trial_T20190907_122204_941737", 4, 724},
      {"pick_two_obj_and_place-KeyChain-None-Shelf-207/trial_T20190909_131701_482365", 1, 726},
      {"pick_two_obj_and_place-Pan-None-CounterTop-14/trial_T20190907_012519_974044", 0, 752},
      {"pick_two_obj_and_place-Pan-None-CounterTop-14/trial_T20190907_012519_974044", 1, 753},
      {"pick_two_obj_and_place-ToiletPaper-None-Drawer-423/trial_T20190907_111251_461099", 0, 805}};
  const eval_on_off r = eval_episodes_on_and_off(*alfred, "valid_seen", episodes, [&](const auto& traj, std::uint64_t seed,
                                                                                      const world_options& world, bool on) {
    pick_put_log log;
    (void)run_film_plus_with<film::degraded_perception>(
        degraded_perception_seeded, traj, *alfred, seed, [&](film::agent_config& c) { c.place_second_with_first = on; },
        [&](film::sim::simulator& sim) { return logging_env{sim, log}; }, world);
    const auto& rec = log.receptacles;
    return std::size_t{rec.size() >= 2 && rec[0] != rec[1] ? 1u : 0u};
  });
  INFO("second object into another receptacle:" << r.tasks);
  CHECK(r.with == 0);
  CHECK(r.without > 0);  // FILM's rule: the largest instance of the class in view
}

namespace {
// Counts (into `wrong`) the pickups right after a put into one of `receptacles` that took another
// object of the put object's class than the one put there; with `only_if_visible`, only those at
// which the one put there was in view.
struct repick_env {
  film::sim::simulator& sim;
  std::size_t& wrong;
  std::vector<std::string_view> receptacles;
  bool only_if_visible = true;
  std::string put_id{};
  bool after_put = false;
  film::observation reset() { return sim.reset(); }
  film::step_result step(const film::action& a) {
    const auto& st = sim.state();
    const std::int32_t held = st.agent.held;
    const bool put_visible = after_put && a.kind == film::action_kind::pickup_object &&
                             std::isfinite(sim.nearest_distance(st.find(put_id)));
    film::step_result r = sim.step(a);
    const auto& objects = sim.state().objects;
    if (r.success && a.kind == film::action_kind::put_object && held >= 0) {
      const auto& o = objects[static_cast<std::size_t>(held)];
      const std::string_view into = o.parent >= 0 ? film::alfred_class_name(objects[static_cast<std::size_t>(o.parent)].cls) : "";
      after_put = std::find(receptacles.begin(), receptacles.end(), into) != receptacles.end();
      put_id = o.id;
    }
    if (r.success && a.kind == film::action_kind::pickup_object && after_put) {
      const auto& took = objects[static_cast<std::size_t>(sim.state().agent.held)];
      if ((put_visible || !only_if_visible) && took.cls == objects[static_cast<std::size_t>(sim.state().find(put_id))].cls &&
          took.id != put_id)
        ++wrong;
      after_put = false;
    }
    return r;
  }
};
}  // namespace

TEST_CASE("agent episodes: after washing, the agent picks up the object it washed (repick_from_state_receptacle)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  const auto trajs = valid_seen_trajectories(*alfred, "pick_clean_then_place_in_recep");
  REQUIRE(trajs.size() > 20);
  const auto base = film::testing::test_seed(13);
  INFO("base seed " << base);
  const auto [with, without] = rule_on_and_off(trajs, base, [&](const auto& traj, std::uint64_t seed, bool on) {
    std::size_t wrong = 0;
    const std::string task = run_film_plus(
        traj, *alfred, seed, [&](film::agent_config& c) { c.repick_from_state_receptacle = on; },
        [&](film::sim::simulator& sim) { return repick_env{sim, wrong, {"SinkBasin"}}; });
    return std::pair{wrong, task};
  });
  INFO("pickups of another instance while the washed one was in view: with the rule " << with.count << with.tasks
       << "; without " << without.count << without.tasks);
  CHECK(with.count == 0);
  CHECK(without.count > 0);  // the case exists (e.g. a second butter knife beside the basin)
}

TEST_CASE("agent episodes: under degraded perception, the object picked up after heating, cooling or washing is the "
          "one put there (repick_from_state_receptacle)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // valid_seen sliced tasks where film_eval --perception degraded (--seed 1: episodes 422, 423,
  // 601 and 660, twentieth session) took another slice after the state change: the segmenter had
  // missed slices on the counter on the frame before the put, so they counted as where the put
  // object appeared, or none lay where it appeared and FILM's rule took the largest slice in view.
  const std::vector<eval_episode> episodes{
      {"pick_clean_then_place_in_recep-LettuceSliced-None-Fridge-19/trial_T20190909_010452_388275", 1, 422},
      {"pick_clean_then_place_in_recep-LettuceSliced-None-Fridge-19/trial_T20190909_010452_388275", 2, 423},
      {"pick_heat_then_place_in_recep-AppleSliced-None-Fridge-18/trial_T20190911_045200_839773", 0, 601},
      {"pick_heat_then_place_in_recep-PotatoSliced-None-GarbageCan-15/trial_T20190908_042418_987263", 2, 660}};
  const eval_on_off r = eval_episodes_on_and_off(*alfred, "valid_seen", episodes, [&](const auto& traj, std::uint64_t seed,
                                                                                      const world_options& world, bool on) {
    std::size_t wrong = 0;
    (void)run_film_plus_with<film::degraded_perception>(
        degraded_perception_seeded, traj, *alfred, seed, [&](film::agent_config& c) { c.repick_from_state_receptacle = on; },
        [&](film::sim::simulator& sim) { return repick_env{sim, wrong, {"SinkBasin", "Microwave", "Fridge"}, false}; },
        world);
    return wrong;
  });
  INFO("another instance picked up after the state change:" << r.tasks);
  CHECK(r.with == 0);
  CHECK(r.without > 0);  // FILM's rule takes the largest instance in view
}

namespace {
// Counts (into `missed`) the Faucets turned on while an object put into a SinkBasin lay there
// that did not wash it (ALFRED's cleaned set: the faucet washes the basin nearest to it).
struct faucet_env {
  film::sim::simulator& sim;
  std::size_t& missed;
  std::int32_t in_basin = -1;  // the object last put into a SinkBasin
  film::observation reset() { return sim.reset(); }
  film::step_result step(const film::action& a) {
    const std::int32_t held = sim.state().agent.held;
    film::step_result r = sim.step(a);
    const auto& st = sim.state();
    if (r.success && a.kind == film::action_kind::put_object && held >= 0) {
      const std::int32_t p = st.objects[static_cast<std::size_t>(held)].parent;
      in_basin = p >= 0 && st.objects[static_cast<std::size_t>(p)].cls == film::alfred_class("SinkBasin") ? held : -1;
    }
    if (r.success && a.kind == film::action_kind::pickup_object) in_basin = -1;
    if (r.success && a.kind == film::action_kind::toggle_object_on && in_basin >= 0 &&
        std::find(st.cleaned.begin(), st.cleaned.end(), in_basin) == st.cleaned.end())
      ++missed;
    return r;
  }
};
}  // namespace

TEST_CASE("agent episodes: the faucet turned on is the one of the basin the object was put into "
          "(faucet_nearest_put_basin)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // valid_seen 433 under degraded perception (film_eval --seed 1, twenty-first session): two sinks
  // side by side; the soap bar went into one basin and FILM's largest faucet in view was the other's.
  const std::vector<eval_episode> episodes{
      {"pick_clean_then_place_in_recep-SoapBar-None-BathtubBasin-413/trial_T20190908_191121_189259", 0, 433}};
  const eval_on_off r = eval_episodes_on_and_off(*alfred, "valid_seen", episodes, [&](const auto& traj, std::uint64_t seed,
                                                                                      const world_options& world, bool on) {
    std::size_t missed = 0;
    (void)run_film_plus_with<film::degraded_perception>(
        degraded_perception_seeded, traj, *alfred, seed, [&](film::agent_config& c) { c.faucet_nearest_put_basin = on; },
        [&](film::sim::simulator& sim) { return faucet_env{sim, missed}; }, world);
    return missed;
  });
  INFO("faucets turned on that did not wash the object:" << r.tasks);
  CHECK(r.with == 0);
  CHECK(r.without > 0);  // FILM's rule: the largest faucet in view
}

TEST_CASE("agent episodes: a target FILM's mapping never registers is approached from its sightings (target_sighting)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // A cloth on the floor (below FILM's 5 cm obstacle band) and a tennis racket lying on the floor.
  const std::vector<std::filesystem::path> trajs{
      *alfred / "json_2.1.0/valid_seen/look_at_obj_in_light-Cloth-None-DeskLamp-303/trial_T20190908_170503_844252/traj_data.json",
      *alfred / "json_2.1.0/valid_seen/look_at_obj_in_light-TennisRacket-None-DeskLamp-324/trial_T20190907_065522_867032/traj_data.json"};
  const auto base = film::testing::test_seed(17);
  INFO("base seed " << base);
  for (const auto& t : trajs) REQUIRE(std::filesystem::exists(t));
  const auto [with, without] = rule_on_and_off(trajs, base, [&](const auto& traj, std::uint64_t seed, bool on) {
    pick_put_log log;
    const std::string task = run_film_plus(
        traj, *alfred, seed, [&](film::agent_config& c) { c.target_sighting = on; },
        [&](film::sim::simulator& sim) { return logging_env{sim, log}; });
    return std::pair{std::size_t{log.picked.empty() ? 0u : 1u}, task};
  });
  INFO("episodes that picked up their object: with sightings " << with.count << " of 2" << with.tasks << ", without "
       << without.count << without.tasks);
  CHECK(with.count == 2);
  CHECK(without.count < 2);  // FILM's map never holds these objects
}

namespace {
// Passes every step to the simulator and records in `success` whether the goal conditions hold.
struct goal_env {
  film::sim::simulator& sim;
  bool& success;
  film::observation reset() { return sim.reset(); }
  film::step_result step(const film::action& a) {
    film::step_result r = sim.step(a);
    success = sim.goals().success();
    return r;
  }
};

// Passes every step to the simulator and counts in `refused` the interactions it refuses because
// the target is not visible from where the agent stands (beyond the visibility distance).
struct not_visible_env {
  film::sim::simulator& sim;
  std::size_t& refused;
  film::observation reset() { return sim.reset(); }
  film::step_result step(const film::action& a) {
    film::step_result r = sim.step(a);
    if (!r.success && r.error.find("is not visible (nearest pixel at") != std::string::npos) ++refused;
    return r;
  }
};

// Successful film+ episodes (goal_env) on `trajs` with a rule on and off: `edit(config, on)`
// switches it (rule_on_and_off()).
template <class Edit>
std::pair<rule_run, rule_run> successes_on_and_off(const std::vector<std::filesystem::path>& trajs,
                                                   const std::filesystem::path& alfred, std::uint64_t base, Edit&& edit,
                                                   const world_options& world = {}) {
  return rule_on_and_off(trajs, base, [&](const auto& traj, std::uint64_t seed, bool on) {
    bool success = false;
    const std::string task = run_film_plus(
        traj, alfred, seed, [&](film::agent_config& c) { edit(c, on); },
        [&](film::sim::simulator& sim) { return goal_env{sim, success}; }, world);
    return std::pair{std::size_t{success ? 1u : 0u}, task};
  });
}

// Successful film+ episodes (goal_env) of `episodes` of `split`, run as film_eval ran them (with
// `perception(seed)` as both perception backends), with a rule on and off: `edit(config, on)`
// switches it (eval_episodes_on_and_off()).
template <class Perception, class MakePerception, class Edit>
eval_on_off eval_successes_on_and_off_with(MakePerception&& perception, const std::filesystem::path& alfred,
                                           std::string_view split, const std::vector<eval_episode>& episodes, Edit&& edit) {
  return eval_episodes_on_and_off(alfred, split, episodes, [&](const auto& traj, std::uint64_t seed,
                                                               const world_options& world, bool on) {
    bool success = false;
    (void)run_film_plus_with<Perception>(
        perception, traj, alfred, seed, [&](film::agent_config& c) { edit(c, on); },
        [&](film::sim::simulator& sim) { return goal_env{sim, success}; }, world);
    return std::size_t{success ? 1u : 0u};
  });
}
// eval_successes_on_and_off_with() with ground-truth perception.
template <class Edit>
eval_on_off eval_successes_on_and_off(const std::filesystem::path& alfred, std::string_view split,
                                      const std::vector<eval_episode>& episodes, Edit&& edit) {
  return eval_successes_on_and_off_with<film::ground_truth_perception>(
      [](std::uint64_t) { return film::ground_truth_perception{}; }, alfred, split, episodes, std::forward<Edit>(edit));
}
}  // namespace

TEST_CASE("agent episodes: a move known to be blocked stays blocked on the relaxed map (relaxed_keeps_blocked_moves)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // valid_seen 254 and 326 (a cup and a plate on a dining table) and 505 (a microwave on a counter),
  // gt perception, film_eval's seeds (twenty-second session): the relaxed map forgot the strip of
  // a blocked move, the planner's path went through it, the veto turned the agent away and marked
  // it, the goal became unreachable, and the next search goal's relaxed retry forgot it again, a
  // cycle of 25-50 actions until the step limit.
  const std::vector<eval_episode> episodes{
      {"pick_and_place_with_movable_recep-ButterKnife-Cup-DiningTable-23/trial_T20190908_233553_192059", 1, 254},
      {"pick_and_place_with_movable_recep-Spoon-Plate-DiningTable-15/trial_T20190907_112652_334388", 1, 326},
      {"pick_cool_then_place_in_recep-Egg-None-Microwave-20/trial_T20190908_051942_388647", 0, 505}};
  const eval_on_off r = eval_successes_on_and_off(*alfred, "valid_seen", episodes, [](film::agent_config& c, bool on) {
    // As traced (twenty-second session): without the twenty-fifth session's early fallbacks, whose
    // relaxed map or square goal reach 326's plate and 505's microwave another way.
    c.planning.early_fallback_degree = 0;
    c.planning.relaxed_keeps_blocked_moves = on;
  });
  INFO("successful episodes of 3:" << r.tasks);
  CHECK(r.with == 3);
  CHECK(r.without == 0);
}

TEST_CASE("agent episodes: a found object is approached on the relaxed map or the square goal before the cross grows "
          "past 1.5 m (early_fallback_degree)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // valid_seen 66 (a pillow under a floor lamp) and 349 (a watch in a bowl onto a side table), gt
  // perception, film_eval's seeds (twenty-fifth session): the cross reached the lamp only at degree
  // 48, so the agent stopped 2.4 m from it, beyond the visibility distance, until the step limit.
  const std::vector<eval_episode> episodes{
      {"look_at_obj_in_light-Pillow-None-FloorLamp-223/trial_T20190906_201007_149137", 3, 66},
      {"pick_and_place_with_movable_recep-Watch-Bowl-SideTable-326/trial_T20190907_183137_838565", 1, 349}};
  const eval_on_off r = eval_successes_on_and_off(*alfred, "valid_seen", episodes, [](film::agent_config& c, bool on) {
    c.planning.early_fallback_degree = on ? film::presets::film_plus_early_fallback_degree : 0;
  });
  INFO("successful episodes of 2:" << r.tasks);
  CHECK(r.with == 2);
  CHECK(r.without == 0);
}

namespace {
// Passes every step to the simulator and counts in `repeated` the MoveAheads blocked from a pose
// (position and heading) from which a MoveAhead was blocked before.
struct repeated_bump_env {
  film::sim::simulator& sim;
  std::size_t& repeated;
  std::vector<std::array<long, 3>> blocked{};
  film::observation reset() { return sim.reset(); }
  film::step_result step(const film::action& a) {
    const auto& ag = sim.state().agent;
    const std::array<long, 3> pose{std::lround(ag.x_m * 100), std::lround(ag.z_m * 100), ag.yaw_deg};
    film::step_result r = sim.step(a);
    if (a.kind == film::action_kind::move_ahead && !r.success) {
      if (std::find(blocked.begin(), blocked.end(), pose) != blocked.end()) ++repeated;
      else blocked.push_back(pose);
    }
    return r;
  }
};
}  // namespace

TEST_CASE("agent episodes: a side step does not repeat a move known to be blocked (ahead_free_uses_blocked_moves)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // valid_seen 466 (gt perception) and 686 (degraded), film_eval's seeds (twenty-second session):
  // the navigator never repeats a blocked MoveAhead, but SideStep's move read only the map.
  const std::vector<eval_episode> gt{
      {"pick_cool_then_place_in_recep-Apple-None-GarbageCan-2/trial_T20190906_195943_081289", 0, 466}};
  const std::vector<eval_episode> degraded{
      {"pick_heat_then_place_in_recep-TomatoSliced-None-CounterTop-12/trial_T20190907_102658_284984", 4, 686}};
  const auto edit = [](bool on) { return [on](film::agent_config& c) { c.ahead_free_uses_blocked_moves = on; }; };
  const eval_on_off r_gt = eval_episodes_on_and_off(*alfred, "valid_seen", gt, [&](const auto& traj, std::uint64_t seed,
                                                                                   const world_options& world, bool on) {
    std::size_t repeated = 0;
    (void)run_film_plus(traj, *alfred, seed, edit(on), [&](film::sim::simulator& sim) { return repeated_bump_env{sim, repeated}; },
                        world);
    return repeated;
  });
  const eval_on_off r_deg = eval_episodes_on_and_off(*alfred, "valid_seen", degraded, [&](const auto& traj, std::uint64_t seed,
                                                                                          const world_options& world, bool on) {
    std::size_t repeated = 0;
    (void)run_film_plus_with<film::degraded_perception>(
        degraded_perception_seeded, traj, *alfred, seed, edit(on),
        [&](film::sim::simulator& sim) { return repeated_bump_env{sim, repeated}; }, world);
    return repeated;
  });
  INFO("repeated blocked moves: gt " << r_gt.with << " with, " << r_gt.without << " without; degraded " << r_deg.with
       << " with, " << r_deg.without << " without;" << r_gt.tasks << r_deg.tasks);
  CHECK(r_gt.with == 0);
  CHECK(r_deg.with == 0);
  CHECK(r_gt.without + r_deg.without > 0);
}

TEST_CASE("agent episodes: a target inside a closed fridge or microwave is found by opening it (search_inside_receptacles)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // valid_seen trajectories whose target FILM never finds: every instance starts inside the fridge
  // (tomato, apple, potato, pot, pan) or the microwave (cup, potato) — docs/agent.md.
  const std::vector<std::string> trials{
      "pick_and_place_with_movable_recep-DishSponge-Pot-SinkBasin-1/trial_T20190908_103955_680867",
      "pick_and_place_with_movable_recep-Ladle-Pan-SinkBasin-4/trial_T20190908_192636_561572",
      "pick_clean_then_place_in_recep-Tomato-None-CounterTop-25/trial_T20190909_012550_586494",
      "pick_cool_then_place_in_recep-Cup-None-Microwave-17/trial_T20190906_192817_654400",
      "pick_cool_then_place_in_recep-PotatoSliced-None-SinkBasin-13/trial_T20190907_073447_193556",
      "pick_heat_then_place_in_recep-Apple-None-SinkBasin-25/trial_T20190909_103008_353204",
      "pick_heat_then_place_in_recep-PotatoSliced-None-SinkBasin-13/trial_T20190909_115736_122556",
      "pick_heat_then_place_in_recep-Tomato-None-SinkBasin-11/trial_T20190908_070653_021555"};
  const auto trajs = valid_seen_trajectories(*alfred, trials);
  const auto base = film::testing::test_seed(19);
  INFO("base seed " << base);
  const auto [with, without] = successes_on_and_off(trajs, *alfred, base, [](film::agent_config& c, bool on) {
    // Earlier than film+'s 80: these searches also collect bumps toward the 10-failure limit.
    c.search_inside_after_decisions = 50;
    if (!on) c.search_inside_receptacles.clear();
  });
  INFO("successful episodes of 8: opening fridge and microwave to search " << with.count << with.tasks << "; without "
       << without.count << without.tasks);
  CHECK(with.count >= 6);     // film_eval with 50 (tenth session): all 26 annotations of these trajectories succeed
  CHECK(without.count == 0);  // the target is never in view
}

TEST_CASE("agent episodes: a target in one of many closed cabinets or drawers is found by opening them one by one "
          "(search_inside_instances)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // train episodes of film_eval (twenty-seventh session) whose target starts in a closed cabinet
  // (a soap bar, a bowl) or in one of a dresser's drawers (a tissue box): film+ opens only the
  // fridge and the microwave to search, so it looked until the step limit.
  const std::vector<eval_episode> episodes{
      {"pick_clean_then_place_in_recep-SoapBar-None-BathtubBasin-402/trial_T20190908_004355_402711", 0, 1486},
      {"pick_and_place_simple-TissueBox-None-Dresser-301/trial_T20190906_221445_679815", 0, 889},
      {"pick_cool_then_place_in_recep-Bowl-None-DiningTable-23/trial_T20190908_140213_904372", 0, 1594}};
  const eval_on_off r = eval_successes_on_and_off(*alfred, "train", episodes, [](film::agent_config& c, bool on) {
    if (!on) c.search_inside_instances.clear();
  });
  INFO("successful episodes of 3:" << r.tasks);
  CHECK(r.with == 3);
  CHECK(r.without == 0);
}

TEST_CASE("agent episodes: with degraded perception, the cabinet search does not run into ALFRED's failure limit "
          "(search_instances_below_failures)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // valid_seen 170 and 174 with degraded perception, film_eval's seeds (twenty-seventh session):
  // after 5-7 bumps the search's refused Opens, wrong Closes and bumps reached 10 failed actions,
  // where the plain search found the plunger by step 570.
  const std::vector<eval_episode> episodes{
      {"pick_and_place_simple-Plunger-None-Cabinet-406/trial_T20190906_200341_074379", 0, 170},
      {"pick_and_place_simple-Plunger-None-Cabinet-414/trial_T20190909_031040_889814", 1, 174}};
  const eval_on_off r = eval_successes_on_and_off_with<film::degraded_perception>(
      degraded_perception_seeded, *alfred, "valid_seen", episodes,
      [](film::agent_config& c, bool on) { if (!on) c.search_instances_below_failures = 0; });
  INFO("successful episodes of 2:" << r.tasks);
  CHECK(r.with == 2);
  CHECK(r.without == 0);
}

TEST_CASE("agent episodes: a target seen inside a closed microwave is picked up after opening it "
          "(search_inside_after_failed_pickups)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // A valid_seen trajectory whose apple starts inside the closed microwave and sticks out of its box:
  // film::sim drew it until the nineteenth session, so it was seen there, and every Pickup failed
  // until ALFRED's 10-failure limit (eleventh session). film::sim now hides it (AI2-THOR's door
  // does), so the rule is tested in the world where a target is seen inside (see_through_world()).
  // (The eleventh session's second trajectory, Knife-Mug-DiningTable-27, first put its knife into
  // the mug inside the closed microwave, which film::sim now refuses.)
  const std::vector<std::string> trials{
      "pick_cool_then_place_in_recep-Apple-None-CounterTop-14/trial_T20190909_044933_815840"};
  const auto trajs = valid_seen_trajectories(*alfred, trials);
  const auto base = film::testing::test_seed(23);
  INFO("base seed " << base);
  const auto [with, without] = successes_on_and_off(
      trajs, *alfred, base, [](film::agent_config& c, bool on) { if (!on) c.search_inside_after_failed_pickups = 0; },
      see_through_world());
  INFO("successful episodes of 1: with the rule " << with.count << with.tasks << "; without " << without.count
       << without.tasks);
  CHECK(with.count == 1);
  CHECK(without.count == 0);  // the Pickups fail until the failure limit
}

TEST_CASE("agent episodes: an object put into the fridge or microwave out of view is picked up from another side "
          "(walk_around_hidden_put)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // valid_seen trajectories whose agent puts the object in from a solid side of the fridge or
  // microwave (the opening faces elsewhere): after the state change the consecutive Pickup sees
  // nothing, and FILM takes another cup or slice whose state did not change (eleventh session).
  const std::vector<std::string> trials{
      "pick_cool_then_place_in_recep-Cup-None-SinkBasin-19/trial_T20190906_195826_107019",
      "pick_cool_then_place_in_recep-TomatoSliced-None-SinkBasin-4/trial_T20190907_071506_149865",
      "pick_heat_then_place_in_recep-TomatoSliced-None-CounterTop-2/trial_T20190910_180358_375701"};
  const auto trajs = valid_seen_trajectories(*alfred, trials);
  const auto base = film::testing::test_seed(29);
  INFO("base seed " << base);
  const auto [with, without] = successes_on_and_off(trajs, *alfred, base, [](film::agent_config& c, bool on) {
    c.walk_around_hidden_put = on;
    // As in the eleventh session: with film+'s look down at a low target (twentieth session) the
    // heated tomato slice of CounterTop-2 goes in where it stays in view, so the rule is not needed.
    c.automaton.low_target_looks = 0;
  });
  INFO("successful episodes of 3: with the rule " << with.count << with.tasks << "; without " << without.count
       << without.tasks);
  CHECK(with.count >= 2);     // 3 with the default seed; film_eval: the 11 annotations that failed succeed
  CHECK(without.count == 0);  // every one ends with all subtasks done and the wrong instance placed
}

TEST_CASE("agent episodes: a target whose region was deleted too far away is approached again when seen elsewhere "
          "(readmit_deleted_after_m)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // valid_seen trajectories whose target (a bowl, a pillow on the bed, a sink basin in its counter)
  // is reachable only through a large goal dilation (§2.7): the agent stops 2 m away, the
  // look-around fails, and FILM keeps the region deleted while the agent sees the target on every
  // pass until the step limit (twelfth session).
  const std::vector<std::string> trials{
      "look_at_obj_in_light-Bowl-None-DeskLamp-301/trial_T20190909_150719_492274",
      "look_at_obj_in_light-Pillow-None-DeskLamp-302/trial_T20190909_150916_682139",
      "pick_and_place_simple-Bowl-None-CoffeeTable-201/trial_T20190907_171639_045329",
      "pick_and_place_with_movable_recep-Spoon-Cup-SinkBasin-6/trial_T20190907_054459_336922"};
  const auto trajs = valid_seen_trajectories(*alfred, trials);
  const auto base = film::testing::test_seed(31);
  INFO("base seed " << base);
  const auto [with, without] = successes_on_and_off(trajs, *alfred, base, [](film::agent_config& c, bool on) {
    // As traced (twelfth session): FILM's map, without the eighteenth session's two rules for the
    // same failures, which solve all four without this one too (and so does the 16 m map).
    // Nor the twenty-fifth session's early fallbacks, which let the planner approach these targets
    // without the large dilation (three of the four succeed without this rule then).
    use_films_map(c);
    c.readmit_deleted_when_visible = false;
    c.automaton.approach_seen_target_moves = 0;
    c.planning.early_fallback_degree = 0;
    if (!on) c.readmit_deleted_after_m = 0.0;
  });
  INFO("successful episodes of 4: with the rule " << with.count << with.tasks << "; without " << without.count
       << without.tasks);
  CHECK(with.count >= 3);
  CHECK(without.count <= 1);
}

TEST_CASE("agent episodes: a lamp deleted while cycling is readmitted once it is visible (readmit_deleted_when_visible)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // train trajectories (eighteenth session) whose desk lamp is out of view where the agent stops:
  // FILM deletes the lamp's region at that look-around decision (§1.11), the lamp comes into view
  // one rotation later, visible and centred but off the map, and the approach waits (LookUp_0)
  // for an execute flag that needs the region on the map until the step limit.
  const std::vector<std::string> trials{
      "look_at_obj_in_light-Statue-None-DeskLamp-218/trial_T20190909_085249_636757",
      "look_at_obj_in_light-Pencil-None-DeskLamp-304/trial_T20190908_235326_884738"};
  const auto trajs = split_trajectories(*alfred, "train", trials);
  const auto base = film::testing::test_seed(41);
  INFO("base seed " << base);
  const auto [with, without] = successes_on_and_off(trajs, *alfred, base, [](film::agent_config& c, bool on) {
    c.readmit_deleted_when_visible = on;
  });
  INFO("successful episodes of 2: with the rule " << with.count << with.tasks << "; without " << without.count
       << without.tasks);
  CHECK(with.count == 2);     // film_eval: the 6 annotations of the two trajectories succeed
  CHECK(without.count == 0);  // each waits at the lamp until the step limit
}

TEST_CASE("agent episodes: the movable receptacle picked up is the one the object was just put into "
          "(pick_up_receptacle_put_into)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // train trajectories (nineteenth session) with two plates side by side: the object goes into one,
  // and FILM's consecutive Pickup takes the largest plate in view, the other one.
  const std::vector<std::string> trials{
      "pick_and_place_with_movable_recep-CellPhone-Plate-SideTable-211/trial_T20190908_012205_528141",
      "pick_and_place_with_movable_recep-CreditCard-Plate-Shelf-214/trial_T20190906_182116_445685"};
  const auto trajs = split_trajectories(*alfred, "train", trials);
  const auto base = film::testing::test_seed(47);
  INFO("base seed " << base);
  const auto [with, without] = successes_on_and_off(trajs, *alfred, base, [](film::agent_config& c, bool on) {
    c.pick_up_receptacle_put_into = on;
  });
  INFO("successful episodes of 2: with the rule " << with.count << with.tasks << "; without " << without.count
       << without.tasks);
  CHECK(with.count == 2);     // film_eval: the 9 annotations of the two trajectories succeed
  CHECK(without.count == 0);  // the other plate goes onto the receptacle
}

TEST_CASE("agent episodes: a receptacle seen out of reach where the planner stops is walked to "
          "(approach_seen_target_moves)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // train trajectories (eighteenth session) whose receptacle or object the planner reaches only
  // through a large goal dilation (§2.7): the look-around at the stop sees it 1.6-2 m away, deletes
  // its region, and after the readmissions the target is off the map until the step limit.
  const std::vector<std::string> trials{
      "pick_two_obj_and_place-SoapBar-None-GarbageCan-420/trial_T20190908_143300_746836",
      "look_at_obj_in_light-Plate-None-FloorLamp-223/trial_T20190908_115332_812519",
      "pick_two_obj_and_place-CellPhone-None-SideTable-310/trial_T20190908_123211_754215",
      "pick_two_obj_and_place-CreditCard-None-SideTable-326/trial_T20190908_184844_354498"};
  const auto trajs = split_trajectories(*alfred, "train", trials);
  const auto base = film::testing::test_seed(43);
  INFO("base seed " << base);
  const auto [with, without] = successes_on_and_off(trajs, *alfred, base, [](film::agent_config& c, bool on) {
    use_films_map(c);  // on film+'s 16 m map 3 of the 4 succeed without the rule too
    without_blocked_move_rules(c);  // with them 2 of the 4 succeed without the rule too
    if (!on) c.automaton.approach_seen_target_moves = 0;
  });
  INFO("successful episodes of 4: with the rule " << with.count << with.tasks << "; without " << without.count
       << without.tasks);
  CHECK(with.count >= 2);
  CHECK(without.count + 2 <= with.count);  // default seed: 3 with, 1 without
}

TEST_CASE("agent episodes: a lamp beyond FILM's 12 m map is mapped on film+'s 16 m map (film_plus_map_cells)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // train living rooms (eighteenth session) whose floor lamp stands more than 6 m from the start,
  // the map's centre: the agent sees it, but its pixels project off FILM's 240-cell map, so it is
  // never mapped and the agent searches for it until the step limit.
  const std::vector<std::string> trials{
      "look_at_obj_in_light-CreditCard-None-FloorLamp-210/trial_T20190908_102153_543329",
      "look_at_obj_in_light-CreditCard-None-FloorLamp-213/trial_T20190909_144511_768997",
      "look_at_obj_in_light-Laptop-None-FloorLamp-223/trial_T20190907_044919_990609"};
  const auto trajs = split_trajectories(*alfred, "train", trials);
  const auto base = film::testing::test_seed(47);
  INFO("base seed " << base);
  const auto [with, without] = successes_on_and_off(trajs, *alfred, base, [](film::agent_config& c, bool on) {
    if (!on) use_films_map(c);  // FILM's 240 x 240 cells of 5 cm
  });
  INFO("successful episodes of 3: on the 16 m map " << with.count << with.tasks << "; on FILM's " << without.count
       << without.tasks);
  CHECK(with.count >= 2);
  CHECK(without.count == 0);
}

TEST_CASE("agent episodes: a target seen inside a closed cabinet is picked up after opening it (failed_pickup_receptacles)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // A valid_seen trajectory whose spray bottle lies in a closed low cabinet and, drawn where it
  // sticks out of the box (see_through_world(): film::sim before the nineteenth session), is
  // segmented in view: every Pickup fails ("inside the closed Cabinet") until the failure limit
  // (twelfth session).
  const std::vector<std::string> trials{"pick_two_obj_and_place-SprayBottle-None-Toilet-402/trial_T20190910_222914_814642"};
  const auto trajs = valid_seen_trajectories(*alfred, trials);
  const auto base = film::testing::test_seed(37);
  INFO("base seed " << base);
  const auto [with, without] = successes_on_and_off(
      trajs, *alfred, base, [](film::agent_config& c, bool on) { if (!on) c.failed_pickup_receptacles.clear(); },
      see_through_world());
  INFO("successful episodes of 1: with the rule " << with.count << with.tasks << "; without " << without.count
       << without.tasks);
  CHECK(with.count == 1);
  CHECK(without.count == 0);  // the Pickups fail until the failure limit
}

TEST_CASE("agent episodes: with learned depth, film+ interacts from within ALFRED's visibility distance "
          "(film_plus_learned_depth_visibility_m)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // valid_seen trajectories whose degraded-perception episodes failed with "not visible (nearest
  // pixel at 1.52-1.62 m)": the minimum of the noisy depths over the mask was under 1.5 m
  // (thirteenth session).
  const std::vector<std::string> trials{
      "pick_and_place_simple-SoapBottle-None-CounterTop-417/trial_T20190910_112922_368384",
      "pick_and_place_with_movable_recep-Fork-Mug-DiningTable-18/trial_T20190906_235214_456832",
      "pick_and_place_with_movable_recep-Ladle-Pan-SinkBasin-4/trial_T20190908_192636_561572",
      "pick_clean_then_place_in_recep-ButterKnife-None-CounterTop-8/trial_T20190909_105559_983897",
      "pick_cool_then_place_in_recep-Tomato-None-CounterTop-12/trial_T20190909_063844_274181",
      "pick_heat_then_place_in_recep-TomatoSliced-None-GarbageCan-16/trial_T20190909_004537_873323"};
  const auto trajs = valid_seen_trajectories(*alfred, trials);
  const auto base = film::testing::test_seed(43);
  INFO("base seed " << base);
  // Counted: interactions the environment refuses as not visible, the failure this rule is for (the
  // episodes' success also depends on what else the noisy perception does on the way).
  const auto [with, without] = rule_on_and_off(trajs, base, [&](const auto& traj, std::uint64_t seed, bool on) {
    std::size_t refused = 0;
    const std::string task = run_film_plus_with<film::degraded_perception>(
        degraded_perception_seeded, traj, *alfred, seed,
        [&](film::agent_config& c) { c.automaton.visibility_distance_m = on ? c.automaton.visibility_distance_m : 1.5; },
        [&](film::sim::simulator& sim) { return not_visible_env{sim, refused}; });
    return std::pair{refused, task};
  });
  INFO("interactions refused as not visible over 6 episodes: at " << film::presets::film_plus_learned_depth_visibility_m
       << " m " << with.count << with.tasks << "; at 1.5 m " << without.count << without.tasks);
  CHECK(with.count < without.count);
}

TEST_CASE("agent episodes: with film's parser, a misread class the scene lacks gives way to the next reading "
          "(reparse_alternatives)",
          "[agent][e2e][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // valid_seen trajectories (first annotation) whose parse names a class the scene lacks: a soap
  // bottle "in the drawer" where the bathroom has cabinets; a "spoon" that is the kitchen's ladle.
  // Without the option both ran to a limit searching for it in film_eval's run (sixteenth session).
  // They are run with that run's agent seeds (film_eval --seed 1: episodes 188 and 406), as the
  // wait of 400 decisions leaves little slack: with other seeds the soap bottle episode reaches the
  // failure limit (bumps while searching) before it.
  const std::vector<std::string> trials{
      "pick_and_place_simple-SoapBottle-None-Cabinet-414/trial_T20190908_110131_524518",
      "pick_clean_then_place_in_recep-Ladle-None-DiningTable-27/trial_T20190911_131350_027076"};
  const std::vector<std::uint64_t> seeds{film::derive_seed(1, 188), film::derive_seed(1, 406)};
  const auto trajs = valid_seen_trajectories(*alfred, trials);
  const film::shared_statistical_parser parser{std::make_shared<const film::statistical_parser>(
      film::statistical_parser::load(film::testing::default_parser_model()))};
  film::sim_episode_options o;
  o.ground_truth_language = false;
  o.step_instructions = true;
  std::string notes;
  std::size_t with = 0, without = 0, changed_to_truth = 0;
  for (std::size_t k = 0; k < trajs.size(); ++k) {
    const auto ep = film::sim::import_alfred(trajs[k], *alfred / "layouts");
    const auto seed = seeds[k];
    INFO("seed " << seed);
    for (const bool on : {true, false}) {
      auto cfg = film::presets::film_sim();
      film::presets::enable_film_plus(cfg);
      use_films_map(cfg);  // film_eval's run of the sixteenth session; on the 16 m map neither changes reading
      if (!on) cfg.reparse_alternatives = 0;
      film::agent<film::ground_truth_perception, film::ground_truth_perception, film::shared_statistical_parser,
                  film::receptacle_prior_search<8>>
          a(film::ground_truth_perception{}, film::ground_truth_perception{}, parser, film::receptacle_prior_search<8>{}, cfg);
      const auto r = film::evaluate_sim_episode(ep.start, a, seed, o);
      notes += " [" + ep.task + (on ? " with: " : " without: ") + std::to_string(r.steps) + " steps, " + r.details + "]";
      (on ? with : without) += r.success ? 1 : 0;
      if (on && !a.reparses().empty() && film::same_task_for_film(a.instruction(), film::instruction_of(ep.start.goal)))
        ++changed_to_truth;
      if (!on) CHECK(r.mode == film::error_mode::language_processing_error);
    }
  }
  INFO(notes);
  CHECK(changed_to_truth == 2);
  CHECK(with == 2);
  CHECK(without == 0);
}
