#include <film/agent/agent.hpp>
#include <film/agent/colour_segmenter.hpp>
#include <film/agent/episode.hpp>
#include <film/concepts/any.hpp>
#include <film/perception/ground_truth.hpp>
#include <film/search/policies.hpp>
#include <film/sim/generator.hpp>
#include <film/sim/simulator.hpp>
#include <film/testing/archetypes.hpp>
#include <film/testing/conformance.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "support/data.hpp"
#include "support/film_catch.hpp"

namespace {
using gt_agent = film::agent<film::ground_truth_perception, film::ground_truth_perception,
                             film::testing::instruction_parser_archetype, film::uniform_search<8>>;
gt_agent make_agent() {
  return gt_agent(film::ground_truth_perception{}, film::ground_truth_perception{},
                  film::testing::instruction_parser_archetype{}, film::uniform_search<8>{}, film::presets::film_sim());
}
}  // namespace

TEST_CASE("agent: composes over archetype backends and runs an episode to its end", "[agent]") {
  const auto ep = film::sim::generate_episode(3);
  auto a = make_agent();
  const auto r = film::evaluate_sim_episode(ep.start, a, 3);
  CAPTURE(r.id, r.steps, r.satisfied, r.total, r.details);
  CHECK(r.steps > 0);
  CHECK(r.steps <= 1001);
  CHECK(r.total >= 1);
  CHECK(a.done());
  CHECK(a.log().size() + 1 == r.steps);  // every step but FILM's setup look is in the log
  CHECK(a.decision_records().size() == a.log().size());
}

TEST_CASE("agent: run_options::before_step sees every action with the frame it was chosen on", "[agent]") {
  const auto seed = film::testing::test_seed(5);
  INFO("seed " << seed);
  const auto ep = film::sim::generate_episode(seed);
  // The frames and actions of the episode, replayed by hand (the same seed gives the same episode).
  std::vector<std::vector<std::uint8_t>> frames;
  std::vector<film::action> actions;
  {
    film::sim::simulator env(ep.start);
    auto a = make_agent();
    film::observation o = env.reset();
    o = env.step(film::action::look_down(15)).obs;
    a.begin_episode(o, ep.start.goal.sentence, film::instruction_of(ep.start.goal), seed);
    while (!a.done()) {
      const auto act = a.act();
      if (act.kind == film::action_kind::stop) break;
      frames.push_back(o.rgb);
      actions.push_back(act);
      auto r = env.step(act);
      a.observe(r);
      o = std::move(r.obs);
    }
  }
  REQUIRE(actions.size() > 10);
  film::sim::simulator env(ep.start);
  auto a = make_agent();
  std::size_t calls = 0, mismatched_frames = 0, mismatched_actions = 0, interactions = 0;
  film::run_options opt;
  opt.before_step = [&](std::size_t index, const film::observation& seen, const film::action& act) {
    REQUIRE(index == calls);
    ++calls;
    if (index >= actions.size()) return;
    if (seen.rgb != frames[index]) ++mismatched_frames;
    if (act.kind != actions[index].kind || act.amount != actions[index].amount || act.mask != actions[index].mask)
      ++mismatched_actions;
    if (film::is_interaction(act.kind)) {
      ++interactions;
      CHECK(act.mask.size() == seen.height_px * seen.width_px);
    }
  };
  const auto t = film::run_episode(env, a, ep.start.goal.sentence, film::instruction_of(ep.start.goal), seed, opt);
  CHECK(calls == actions.size());
  CHECK(calls + 1 == t.steps);  // every step but the setup look
  CHECK(calls == a.log().size());
  CHECK(mismatched_frames == 0);
  CHECK(mismatched_actions == 0);
  CHECK(interactions > 0);
}

TEST_CASE("agent: odometry tracks the simulator's true motion without reading its pose", "[agent]") {
  const auto seed = film::testing::test_seed(17);
  INFO("seed " << seed);
  const auto ep = film::sim::generate_episode(seed);
  film::sim::simulator env(ep.start);
  auto a = make_agent();
  film::observation o = env.reset();
  o = env.step(film::action::look_down(15)).obs;
  a.begin_episode(o, ep.start.goal.sentence, film::instruction_of(ep.start.goal), seed);
  const auto start_world = env.state().agent;
  for (int i = 0; i < 60 && !a.done(); ++i) {
    const auto act = a.act();
    a.observe(env.step(act));
  }
  // The agent's map frame is its start frame: +x = initial forward, +y = initial left (docs/conventions.md).
  const auto now = env.state().agent;
  const double yaw0 = film::deg_to_rad(start_world.yaw_deg);
  const double dx = now.x_m - start_world.x_m, dz = now.z_m - start_world.z_m;
  const double fwd = dx * std::sin(yaw0) + dz * std::cos(yaw0);   // AI2-THOR: yaw 0 faces +z, 90 faces +x
  const double left = -(dx * std::cos(yaw0) - dz * std::sin(yaw0));
  const auto start = a.config().grid.start_pose();
  CHECK(std::abs((a.pose().x_m - start.x_m) - fwd) < 1e-6);
  CHECK(std::abs((a.pose().y_m - start.y_m) - left) < 1e-6);
  const double turned = film::wrap_deg(static_cast<double>(start_world.yaw_deg - now.yaw_deg));  // a left turn adds
  CHECK(std::abs(film::wrap_deg(a.pose().theta_deg - turned)) < 1e-6);
}

TEST_CASE("agent: the map collects obstacles, explored space and the agent's marks", "[agent]") {
  const auto ep = film::sim::generate_episode(5);
  film::sim::simulator env(ep.start);
  auto a = make_agent();
  a.begin_episode(env.step(film::action::look_down(15)).obs, "", film::instruction_of(ep.start.goal), 5);
  const auto& m = a.map();
  const auto count = [&](film::channel c) {
    std::size_t n = 0;
    const float* p = m.channel_data(c);
    for (std::size_t i = 0; i < m.plane_size(); ++i) n += p[i] > 0.5f;
    return n;
  };
  CHECK(count(film::channel::explored) > 100);
  CHECK(count(film::channel::agent) == 25);  // FILM's 5 x 5 current-location block
  CHECK(m.channels() >= 4 + 25);             // FILM's 25 fixed categories plus the instruction's
}

TEST_CASE("agent: an instruction that cannot be expanded ends the episode at once", "[agent]") {
  const auto ep = film::sim::generate_episode(8);
  film::sim::simulator env(ep.start);
  auto a = make_agent();
  film::parsed_instruction bad;
  bad.type = film::task_type::pick_heat_then_place_in_recep;
  bad.object_target = film::alfred_class("Lettuce");  // not heatable
  bad.parent_target = film::alfred_class("CounterTop");
  a.begin_episode(env.reset(), "heat the lettuce", bad, 1);
  CHECK_FALSE(a.valid_instruction());
  CHECK(a.done());
  CHECK(a.act().kind == film::action_kind::stop);
}

TEST_CASE("agent: a bad configuration is refused by the constructor, naming the field and the value", "[agent]") {
  const auto make = [](auto edit) {
    auto cfg = film::presets::film_sim();
    edit(cfg);
    return gt_agent(film::ground_truth_perception{}, film::ground_truth_perception{},
                    film::testing::instruction_parser_archetype{}, film::uniform_search<8>{}, cfg);
  };
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(make([](film::agent_config& c) { c.search_resample_decisions = 0; }),
                    Contains("search_resample_decisions"));
  CHECK_THROWS_WITH(make([](film::agent_config& c) { c.same_place_min_overlap = 1.5; }),
                    Contains("same_place_min_overlap 1.5") && Contains("[0, 1]"));
  CHECK_THROWS_WITH(make([](film::agent_config& c) { c.same_place_min_overlap = std::nan(""); }),
                    Contains("same_place_min_overlap"));
  CHECK_THROWS_WITH(make([](film::agent_config& c) { c.same_place_height_tolerance_m = -0.1; }),
                    Contains("same_place_height_tolerance_m -0.1") && Contains(">= 0"));
  CHECK_THROWS_WITH(make([](film::agent_config& c) { c.same_place_height_tolerance_m = INFINITY; }),
                    Contains("same_place_height_tolerance_m"));
  CHECK_THROWS_WITH(make([](film::agent_config& c) { c.search_inside_instances = {film::alfred_class("Cabinet"), -1}; }),
                    Contains("search_inside_instances holds class id -1") && Contains("not an ALFRED class id"));
  CHECK_THROWS_WITH(make([](film::agent_config& c) { c.failed_pickup_receptacles = {film::class_id{5000}}; }),
                    Contains("failed_pickup_receptacles holds class id 5000"));
  CHECK_NOTHROW(make([](film::agent_config& c) { film::presets::enable_film_plus(c); }));
  CHECK_NOTHROW(make([](film::agent_config& c) {
    c.same_place_min_overlap = 0.0;
    c.same_place_height_tolerance_m = 0.0;
  }));
}

TEST_CASE("colour_segmenter: labels simulator frames from RGB alone, mostly as the ground truth", "[agent][perception]") {
  const auto ep = film::sim::generate_episode(21);
  film::sim::simulator env(ep.start);
  const auto o = env.step(film::action::look_down(15)).obs;
  film::colour_segmenter seg;
  CHECK(film::testing::check_segmenter_conformance(seg, o).empty());
  const std::size_t n = o.height_px * o.width_px;
  std::vector<std::int32_t> labels(n), ids(n), gt_labels(n), gt_ids(n);
  seg.segment(o, {film::make_view(labels.data(), o.height_px, o.width_px), film::make_view(ids.data(), o.height_px, o.width_px)});
  film::ground_truth_perception{}.segment(
      o, {film::make_view(gt_labels.data(), o.height_px, o.width_px), film::make_view(gt_ids.data(), o.height_px, o.width_px)});
  std::size_t object_px = 0, agree = 0, false_pos = 0, background = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (gt_labels[i] >= 0) {
      ++object_px;
      agree += labels[i] == gt_labels[i];
    } else {
      ++background;
      false_pos += labels[i] >= 0;
    }
  }
  CAPTURE(object_px, agree, background, false_pos);
  REQUIRE(object_px > 1000);
  CHECK(static_cast<double>(agree) / static_cast<double>(object_px) > 0.8);
}

TEST_CASE("colour_segmenter: every class's colour is read back as that class over film::sim's light range", "[agent][perception]") {
  // film::sim lights a face by 0.5-1.0 and dims it with distance (1 / (1 + 0.04 d)); the look-up must
  // not depend on the light. The lit colour of a toggleable class (a lamp switched on) too. (When the
  // segmenter kept a lit colour for every class, a dim Spatula read as a "lit Apple".)
  const std::vector<double> lights = {1.0, 0.8, 0.6, 0.4};
  std::vector<std::pair<film::class_id, bool>> cases;  // class, lit
  for (std::size_t c = 0; c < film::alfred_class_count; ++c) {
    const auto cls = static_cast<film::class_id>(c);
    cases.emplace_back(cls, false);
    if (film::sim::make_object(cls, film::sim::aabb{}).toggleable) cases.emplace_back(cls, true);
  }
  film::observation o;
  o.height_px = cases.size();
  o.width_px = lights.size();
  o.rgb.resize(o.height_px * o.width_px * 3);
  for (std::size_t r = 0; r < cases.size(); ++r) {
    film::sim::scene_object obj = film::sim::make_object(cases[r].first, film::sim::aabb{});
    obj.is_on = cases[r].second;
    const auto base = film::sim::state_color(obj);
    for (std::size_t j = 0; j < lights.size(); ++j)
      for (std::size_t ch = 0; ch < 3; ++ch)
        o.rgb[(r * lights.size() + j) * 3 + ch] = static_cast<std::uint8_t>(std::lround(base[ch] * lights[j]));
  }
  const std::size_t n = o.height_px * o.width_px;
  std::vector<std::int32_t> labels(n), ids(n);
  film::colour_segmenter seg;
  seg.segment(o, {film::make_view(labels.data(), o.height_px, o.width_px), film::make_view(ids.data(), o.height_px, o.width_px)});
  std::size_t wrong = 0;
  for (std::size_t r = 0; r < cases.size(); ++r)
    for (std::size_t j = 0; j < lights.size(); ++j) {
      const std::int32_t got = labels[r * lights.size() + j];
      if (got == cases[r].first) continue;
      ++wrong;
      UNSCOPED_INFO(film::alfred_class_name(cases[r].first) << (cases[r].second ? " (lit)" : "") << " at light " << lights[j]
                                                            << " read as " << (got < 0 ? "nothing" : film::alfred_class_name(got)));
    }
  CAPTURE(cases.size(), lights.size());
  CHECK(wrong == 0);
}

TEST_CASE("presets: learned depth changes the mapper's thresholds and film+'s visibility test only", "[agent][presets]") {
  const film::agent_config fi = film::presets::film_sim();
  film::agent_config gt = fi, learned = fi, mapped = fi;
  film::presets::enable_film_plus(gt);
  film::presets::enable_film_plus(learned, film::presets::depth_source::learned);
  CHECK(fi.automaton.visibility_distance_m == 1.5);  // FILM's (ALFRED's) 1.5 m
  CHECK(gt.automaton.visibility_distance_m == 1.5);
  CHECK(learned.automaton.visibility_distance_m == film::presets::film_plus_learned_depth_visibility_m);
  CHECK(learned.automaton.visibility_distance_m < 1.5);
  CHECK(learned.exclude_placed_from_view == gt.exclude_placed_from_view);
  film::presets::use_learned_depth(mapped);
  const auto want = film::projector_config::film_learned_depth();
  CHECK(mapped.projection.obstacle_threshold == want.obstacle_threshold);
  CHECK(mapped.projection.category_threshold == want.category_threshold);
  CHECK(mapped.projection.category_min_value == want.category_min_value);
  CHECK(mapped.projection.stride == fi.projection.stride);  // FILM's 300 -> 150 subsampling kept
  CHECK(mapped.projection.stride_offset == fi.projection.stride_offset);
  CHECK(film::presets::film_alfred_learned_depth().projection.obstacle_threshold == want.obstacle_threshold);
}

TEST_CASE("presets: film+ maps 16 m instead of FILM's 12 m, with FILM's cells", "[agent][presets]") {
  film::agent_config c = film::presets::film_sim();
  CHECK(c.grid.rows() == 240);  // FILM_SPEC Table 0
  film::presets::enable_film_plus(c);
  CHECK(c.grid.rows() == film::presets::film_plus_map_cells);
  CHECK(c.grid.cols() == film::presets::film_plus_map_cells);
  CHECK(c.grid.cell_size_m() == 0.05);
  CHECK(c.planning.cell_size_m == c.grid.cell_size_m());
  CHECK(std::abs(static_cast<double>(c.grid.rows()) * c.grid.cell_size_m() - 16.0) < 1e-9);  // metres
}

namespace {
// A parser whose readings of every sentence are given, most probable first.
struct scripted_n_best_parser {
  std::vector<film::parsed_instruction> readings;
  film::parsed_instruction parse(std::string_view) { return readings.front(); }
  std::vector<film::parsed_instruction> parse_n_best(std::string_view, std::span<const std::string>, std::size_t k) {
    return {readings.begin(), readings.begin() + static_cast<std::ptrdiff_t>(std::min(k, readings.size()))};
  }
};
static_assert(film::NBestInstructionParser<scripted_n_best_parser>);
static_assert(film::NBestInstructionParser<film::any_instruction_parser>);

using reparse_agent = film::agent<film::ground_truth_perception, film::ground_truth_perception, scripted_n_best_parser,
                                  film::uniform_search<8>>;
reparse_agent make_reparse_agent(std::vector<film::parsed_instruction> readings, std::size_t alternatives) {
  film::agent_config c = film::presets::film_sim();
  c.reparse_alternatives = alternatives;
  c.reparse_after_decisions = 40;
  return reparse_agent(film::ground_truth_perception{}, film::ground_truth_perception{},
                       scripted_n_best_parser{std::move(readings)}, film::uniform_search<8>{}, c);
}

// A procedural episode with a parent receptacle that the agent with the true instruction solves,
// and another receptacle class that could hold the object but is not in the scene.
struct misread_parent_case {
  std::uint64_t seed = 0;
  film::sim::generated_episode ep;
  film::parsed_instruction truth, misread;
};
misread_parent_case find_misread_parent_case() {
  for (std::uint64_t seed = 1; seed < 200; ++seed) {
    misread_parent_case c{seed, film::sim::generate_episode(seed), {}, {}};
    c.truth = film::instruction_of(c.ep.start.goal);
    if (c.truth.type != film::task_type::pick_and_place_simple) continue;
    for (std::size_t r = 0; r < film::alfred_class_count; ++r) {
      const auto cls = static_cast<film::class_id>(r);
      const bool present = std::any_of(c.ep.start.objects.begin(), c.ep.start.objects.end(),
                                       [&](const auto& o) { return o.cls == cls; });
      film::parsed_instruction m = c.truth;
      m.parent_target = cls;
      if (present || cls == c.truth.parent_target || !film::try_expand(m)) continue;
      if (!film::can_hold(cls, c.truth.object_target)) continue;
      auto a = make_reparse_agent({c.truth}, 0);
      film::sim_episode_options o;
      o.ground_truth_language = false;
      if (!film::evaluate_sim_episode(c.ep.start, a, seed, o).success) break;  // the truth must work
      c.misread = m;
      return c;
    }
  }
  FAIL("no procedural episode with a solvable pick_and_place_simple and an absent receptacle class in seeds 1-199");
  return {};
}
}  // namespace

TEST_CASE("agent: with reparse_alternatives, a receptacle that is never found gives way to the next reading", "[agent]") {
  const misread_parent_case c = find_misread_parent_case();
  INFO("seed " << c.seed << ", misread parent " << film::alfred_class_name(c.misread.parent_target) << ", true parent "
               << film::alfred_class_name(c.truth.parent_target));
  film::sim_episode_options o;
  o.ground_truth_language = false;
  // Without alternatives the agent searches for the missing receptacle until a limit.
  auto plain = make_reparse_agent({c.misread, c.truth}, 0);
  const auto r0 = film::evaluate_sim_episode(c.ep.start, plain, c.seed, o);
  CHECK_FALSE(r0.success);
  CHECK(plain.reparses().empty());
  CHECK(plain.alternatives().empty());
  // With them it goes on with the true reading once the missing one has been searched for long enough.
  auto a = make_reparse_agent({c.misread, c.truth}, 1);
  const auto r = film::evaluate_sim_episode(c.ep.start, a, c.seed, o);
  CAPTURE(r.details, r.steps);
  CHECK(r.success);
  REQUIRE(a.reparses().size() == 1);
  const film::reparse_record& rec = a.reparses().front();
  CHECK(rec.from == c.misread);
  CHECK(rec.to == c.truth);
  CHECK(rec.missing == c.misread.parent_target);
  CHECK(rec.subtasks_done == 1);  // the pickup of the object, kept
  CHECK(a.instruction() == c.truth);
  CHECK(a.alternatives().empty());
  CHECK(r.extra.at("reparses") == 1.0);
  // The object was picked up once: the switch kept the completed pickup.
  std::size_t pickups = 0;
  for (const auto& e : a.log()) pickups += e.action == film::action_kind::pickup_object && e.success;
  CHECK(pickups == 1);
}

TEST_CASE("agent: kept alternatives change nothing until the agent switches to one", "[agent]") {
  const misread_parent_case c = find_misread_parent_case();
  INFO("seed " << c.seed);
  film::sim_episode_options o;
  o.ground_truth_language = false;
  auto plain = make_reparse_agent({c.truth, c.misread}, 0);
  auto kept = make_reparse_agent({c.truth, c.misread}, 1);
  const auto r0 = film::evaluate_sim_episode(c.ep.start, plain, c.seed, o);
  const auto r1 = film::evaluate_sim_episode(c.ep.start, kept, c.seed, o);
  CHECK(kept.alternatives().size() == 1);  // the misread reading is kept (its classes are mapped) …
  CHECK(kept.reparses().empty());          // … and never used: the true target is found
  CHECK(kept.map().channels() >= plain.map().channels());
  CHECK(r1.success == r0.success);
  CHECK(r1.steps == r0.steps);
  REQUIRE(kept.log().size() == plain.log().size());
  for (std::size_t i = 0; i < plain.log().size(); ++i) {
    INFO("action " << i);
    CHECK(kept.log()[i].action == plain.log()[i].action);
    CHECK(kept.log()[i].pose == plain.log()[i].pose);
  }
}

TEST_CASE("agent: film+ runs pick_two into a state-changing receptacle (the put cells on the frame after the put)",
          "[agent]") {
  // After the first put into a SinkBasin, Fridge or Microwave, the frame that follows is perceived
  // (and the second object's mask computed) before the cells where the object appeared are known;
  // until 2026-12-24 repick_from_state_receptacle read the cells of no put there (an empty plane)
  // and crashed (train's pick_two_obj_and_place-Cloth-None-SinkBasin-405).
  film::sim::generator_options g;
  g.task = film::task_type::pick_two_obj_and_place;
  g.room = film::sim::room_type::kitchen;
  std::size_t ran = 0;
  for (std::uint64_t seed = 1; seed < 400 && ran < 2; ++seed) {
    const auto ep = film::sim::generate_episode(seed, g);
    const auto parent = ep.start.goal.parent_target;
    if (parent != film::alfred_class("SinkBasin") && parent != film::alfred_class("Fridge") &&
        parent != film::alfred_class("Microwave"))
      continue;
    INFO("seed " << seed << ", parent " << film::alfred_class_name(parent));
    film::agent_config c = film::presets::film_sim();
    film::presets::enable_film_plus(c);
    gt_agent a(film::ground_truth_perception{}, film::ground_truth_perception{},
               film::testing::instruction_parser_archetype{}, film::uniform_search<8>{}, c);
    const auto r = film::evaluate_sim_episode(ep.start, a, seed);
    CAPTURE(r.details, r.steps);
    std::size_t puts = 0;
    for (const auto& e : a.log()) puts += e.action == film::action_kind::put_object && e.success;
    CHECK(puts >= 1);  // the put happened, and the frames after it were perceived
    ++ran;
  }
  CHECK(ran == 2);
}

TEST_CASE("agent: a right reading given up for a wrong one is judged by its missing target, not as a language error",
          "[agent]") {
  // reparse_after_decisions = 1: the agent gives up the (right) first reading as soon as its object
  // is off the map while another reading's object is on it.
  film::sim_episode_options o;
  o.ground_truth_language = false;
  for (std::uint64_t seed = 1; seed < 200; ++seed) {
    const auto ep = film::sim::generate_episode(seed);
    const film::parsed_instruction truth = film::instruction_of(ep.start.goal);
    if (truth.type != film::task_type::pick_and_place_simple) continue;
    for (const auto& obj : ep.start.objects) {
      film::parsed_instruction other = truth;
      other.object_target = obj.cls;
      if (obj.cls < 0 || obj.cls == truth.object_target || !film::try_expand(other)) continue;
      film::agent_config c = film::presets::film_sim();
      c.reparse_alternatives = 1;
      c.reparse_after_decisions = 1;
      reparse_agent a(film::ground_truth_perception{}, film::ground_truth_perception{},
                      scripted_n_best_parser{{truth, other}}, film::uniform_search<8>{}, c);
      const auto r = film::evaluate_sim_episode(ep.start, a, seed, o);
      if (a.reparses().empty() || r.success) continue;
      INFO("seed " << seed << ", other reading's object " << film::alfred_class_name(other.object_target));
      CAPTURE(r.details);
      CHECK(a.instruction() == other);
      CHECK(r.mode != film::error_mode::language_processing_error);
      CHECK((r.mode == film::error_mode::goal_object_not_found || r.mode == film::error_mode::object_in_closed_receptacle));
      CHECK_THAT(r.details, Catch::Matchers::Contains("the right reading's target"));
      return;
    }
  }
  FAIL("no procedural episode in seeds 1-199 where the agent gave up the right reading and failed");
}
