// Properties of the subtask automaton over random worlds (seeded): it never exceeds the step and
// failure limits, never emits an action outside ALFRED's action set (plus FILM's 0° no-op look),
// always terminates; and every template's subtask list (film/language/templates.hpp) is driven to
// completion by a scripted fake world.
#include <film/language/templates.hpp>
#include <film/subtask/automaton.hpp>

#include <random>
#include <string>
#include <vector>

#include "harness.hpp"
#include "support/data.hpp"
#include "support/film_catch.hpp"

using film::action_kind;
using film::decision_reason;
using film::episode_status;
using film::planner_advice;

namespace {

film::parsed_instruction instr(film::task_type t, const char* obj, const char* parent, const char* mrecep = nullptr,
                               const char* toggle = nullptr, bool sliced = false) {
  film::parsed_instruction p;
  p.type = t;
  p.object_target = film::alfred_class(obj);
  p.parent_target = parent ? film::alfred_class(parent) : film::no_class;
  p.mrecep_target = mrecep ? film::alfred_class(mrecep) : film::no_class;
  p.toggle_target = toggle ? film::alfred_class(toggle) : film::no_class;
  p.object_sliced = sliced;
  return p;
}

// One instruction per task type, plus sliced and openable-parent variants.
std::vector<film::parsed_instruction> sample_instructions() {
  using T = film::task_type;
  return {
      instr(T::pick_and_place_simple, "Apple", "CounterTop"),
      instr(T::pick_and_place_simple, "Apple", "Fridge", nullptr, nullptr, true),
      instr(T::pick_two_obj_and_place, "Pillow", "Sofa"),
      instr(T::pick_two_obj_and_place, "Pencil", "Drawer"),
      instr(T::look_at_obj_in_light, "Book", nullptr, nullptr, "DeskLamp"),
      instr(T::pick_clean_then_place_in_recep, "Plate", "CounterTop"),
      instr(T::pick_clean_then_place_in_recep, "Apple", "CounterTop", nullptr, nullptr, true),
      instr(T::pick_heat_then_place_in_recep, "Potato", "CounterTop"),
      instr(T::pick_heat_then_place_in_recep, "Potato", "SinkBasin", nullptr, nullptr, true),
      instr(T::pick_cool_then_place_in_recep, "Apple", "CounterTop"),
      instr(T::pick_cool_then_place_in_recep, "Tomato", "Microwave", nullptr, nullptr, true),
      instr(T::pick_and_place_with_movable_recep, "Pencil", "Desk", "Mug"),
      instr(T::pick_and_place_with_movable_recep, "Apple", "CounterTop", "Bowl", nullptr, true),
  };
}

// ALFRED's actions (FILM_SPEC §6.2) and FILM's 0° no-op look (§5.5, dropped from the leaderboard list).
bool is_alfred_action(const film::action& a) {
  switch (a.kind) {
    case action_kind::move_ahead: return a.amount == 25;
    case action_kind::rotate_left:
    case action_kind::rotate_right: return a.amount == 90;
    case action_kind::look_up:
    case action_kind::look_down: return a.amount == 15 || a.amount == 0;
    case action_kind::stop: return false;  // never while running
    default: return film::is_interaction(a.kind) && a.amount == 0 && a.mask.empty();
  }
}

}  // namespace

TEST_CASE("automaton properties: sample instructions are valid templates", "[subtask]") {
  for (const auto& p : sample_instructions()) {
    INFO("type " << film::to_string(p.type) << " object " << film::alfred_class_name(p.object_target));
    CHECK(film::is_valid(p));
  }
}

TEST_CASE("automaton properties: random worlds never exceed the limits nor leave ALFRED's action set", "[subtask]") {
  const auto seed = film::testing::test_seed(424242);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_real_distribution<double> col(0.0, 299.0);
  const auto instructions = sample_instructions();
  std::size_t completed = 0, total_steps = 0;
  std::vector<std::size_t> reasons(film::decision_reason_count, 0);
  const int episodes = 300;
  for (int ep = 0; ep < episodes; ++ep) {
    film::automaton_config c;
    c.max_steps = 1 + static_cast<std::size_t>(u(g) * 400.0);
    c.max_failures = 1 + static_cast<std::size_t>(u(g) * 10.0);
    c.success = u(g) < 0.5 ? film::success_source::frame_change : film::success_source::environment;
    c.opposite_side_step = u(g) < 0.8;
    c.check_space_before_side_step = u(g) < 0.8;
    c.approach_seen_target_moves = u(g) < 0.5 ? 4 : 0;
    c.low_target_looks = u(g) < 0.5 ? 2 : 0;
    film::subtask_automaton a(c);
    const auto& ins = instructions[static_cast<std::size_t>(u(g) * static_cast<double>(instructions.size()))];
    const film::subtask_list list = film::expand(ins);
    const std::size_t setup = static_cast<std::size_t>(u(g) * static_cast<double>(c.max_steps));
    a.reset(list, setup);
    const double p_spot = u(g), p_visible = u(g), p_fail = 0.3 * u(g);
    INFO("episode " << ep << " type " << film::to_string(ins.type) << " max_steps " << c.max_steps << " max_failures "
                    << c.max_failures << " setup " << setup);
    std::size_t emitted = 0, stepped = 0, iterations = 0;
    while (a.status() == episode_status::running) {
      REQUIRE(++iterations < 20 * c.max_steps + 100);  // it terminates
      film::decision_facts f;
      f.target_on_map = u(g) < p_spot;
      const double r = u(g);
      f.target = r < p_visible ? film::testing::visible_at(col(g))
                               : r < 0.5 + 0.5 * p_visible ? film::testing::far_at(col(g)) : film::testing::absent();
      if (f.target.pixel_count > 0) f.target.mean_row_px = col(g);  // anywhere in the 300-px frame
      f.ahead_free = u(g) < 0.8;
      if (a.needs_plan(f)) f.plan = static_cast<planner_advice>(static_cast<int>(u(g) * 5.0));
      const film::automaton_step s = a.next(f);
      ++emitted;
      ++reasons[static_cast<std::size_t>(s.reason)];
      REQUIRE(is_alfred_action(s.act));
      REQUIRE(s.reason != decision_reason::episode_over);
      REQUIRE(s.subtask_index < list.size());
      if (film::is_interaction(s.act.kind)) {
        REQUIRE(s.act.kind == list[s.subtask_index].action);
        REQUIRE(s.target != film::no_class);
        REQUIRE(s.mask != film::mask_source::none);
      }
      film::action_outcome o;
      o.env_success = u(g) >= p_fail;
      o.frame_changed = s.act.amount != 0 || film::is_interaction(s.act.kind) ? u(g) < 0.85 : false;
      o.stepped = u(g) < 0.97;
      stepped += o.stepped ? 1 : 0;
      const film::outcome_report rep = a.observe(o);
      const auto& st = a.state();
      REQUIRE(st.steps_taken <= c.max_steps);
      REQUIRE(st.failures <= c.max_failures);
      REQUIRE(st.pointer < list.size());
      REQUIRE(st.side_step_phase >= 0);
      REQUIRE(st.side_step_phase <= 2);
      REQUIRE(st.look_down_up_left_phase >= 0);
      REQUIRE(st.look_down_up_left_phase <= 2);
      REQUIRE(st.look_down_up_left_used <= c.look_down_up_left_quota);
      REQUIRE(st.look_around_in_cycle < c.look_around_decisions);
      REQUIRE(st.horizon_deg >= c.min_horizon_deg);
      REQUIRE(st.horizon_deg <= c.max_horizon_deg);
      REQUIRE(rep.status == a.status());
    }
    const auto& st = a.state();
    REQUIRE(setup + stepped == st.steps_taken);
    if (a.status() == episode_status::step_limit) CHECK(st.steps_taken == c.max_steps);
    if (a.status() == episode_status::failure_limit) CHECK(st.failures == c.max_failures);
    if (a.status() == episode_status::completed) ++completed;
    for (int k = 0; k < 3; ++k) {
      const auto s = a.next({});
      CHECK(s.act.kind == action_kind::stop);
      CHECK(s.reason == decision_reason::episode_over);
    }
    total_steps += emitted;
  }
  // The random worlds exercise every kind of decision (goal_reset and the retry are rarer but occur).
  for (std::size_t r = 0; r + 1 < film::decision_reason_count; ++r) {
    INFO("reason " << film::to_string(static_cast<decision_reason>(r)));
    CHECK(reasons[r] > 0);
  }
  INFO("completed " << completed << " of " << episodes << ", " << total_steps << " actions");
  CHECK(completed > 0);
}

TEST_CASE("automaton properties: every template's subtask list is driven to completion by a scripted world", "[subtask]") {
  for (const auto& ins : sample_instructions()) {
    const film::subtask_list list = film::expand(ins);
    INFO("type " << film::to_string(ins.type) << " sliced " << ins.object_sliced << ", " << list.size() << " subtasks");
    film::subtask_automaton a;
    a.reset(list, 2);
    const auto run = film::testing::drive_scripted_world(a);
    CHECK(run.status == episode_status::completed);
    CHECK(run.interactions == list);  // each subtask's interaction exactly once, in order
    CHECK(a.state().failures == 0);
    for (std::size_t p = 0; p < list.size(); ++p) {
      // Consecutive subtasks (FILM_SPEC §4.4) run right after their predecessor, without navigating.
      const auto c = film::consecutive_interaction(list, p);
      CHECK(run.consecutive_targets[p] == c.target);
      CHECK(run.navigated_before[p] == !c.consecutive);
    }
  }
}
