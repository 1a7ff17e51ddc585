// Scripted scenarios for every rule and macro of FILM's subtask automaton (FILM_SPEC §5.1–§5.9,
// §4.4, §2.6, §1.11). The expected sequences are written from the spec, not from the code.
#include <film/subtask/automaton.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "harness.hpp"
#include "support/film_catch.hpp"

using film::action_kind;
using film::decision_reason;
using film::episode_status;
using film::mask_source;
using film::planner_advice;
using film::testing::driver;
using film::testing::st;
using film::testing::visible_at;
using film::testing::absent;
using film::testing::far_at;
using film::testing::ok_outcome;
using film::testing::unchanged_outcome;
using film::testing::failed_outcome;
using Catch::Matchers::Contains;
using strings = std::vector<std::string>;

TEST_CASE("automaton: follows the planner, then interacts once the target is spotted and visible", "[subtask]") {
  driver d({st("Apple", action_kind::pickup_object)});
  d.f.plan = planner_advice::move_ahead;
  REQUIRE(d.a.needs_plan(d.f));
  auto s = d.act();
  CHECK(s.act.label() == "MoveAhead_25");
  CHECK(s.reason == decision_reason::navigate);
  CHECK(s.starts_decision);
  d.f.plan = planner_advice::rotate_right;
  CHECK(d.act().act.label() == "RotateRight_90");
  // Seen in the frame but 3 m away: not visible, keep navigating.
  d.f.target_on_map = true;
  d.f.target = far_at(150);
  REQUIRE(d.a.needs_plan(d.f));
  d.f.plan = planner_advice::rotate_left;
  CHECK(d.act().act.label() == "RotateLeft_90");
  // Visible (≤ 1.5 m) and on the map: a non-caution subtask executes without stop or centring.
  d.f.target = visible_at(20);
  CHECK_FALSE(d.a.needs_plan(d.f));
  s = d.act();
  CHECK(s.act.kind == action_kind::pickup_object);
  CHECK(s.reason == decision_reason::interact);
  CHECK(s.target == film::alfred_class("Apple"));
  CHECK(s.mask == mask_source::target_class);
  CHECK(s.act.mask.empty());
  CHECK(d.last_report().completed_subtask == std::size_t{0});
  CHECK(d.a.status() == episode_status::completed);
  const auto stop = d.a.next(d.f);
  CHECK(stop.act.kind == action_kind::stop);
  CHECK(stop.reason == decision_reason::episode_over);
}

TEST_CASE("automaton: visible but not on the map does not execute", "[subtask]") {
  driver d({st("Apple", action_kind::pickup_object)});
  d.f.plan = planner_advice::move_ahead;
  d.act();
  d.f.target = visible_at(150);
  d.f.target_on_map = false;
  CHECK(d.a.needs_plan(d.f));
  CHECK(d.act().reason == decision_reason::navigate);
}

TEST_CASE("automaton: target visible but off-centre to the left gives a left side step, then the caution interaction", "[subtask]") {
  driver d({st("CounterTop", action_kind::put_object, true)});
  d.f.target_on_map = true;
  d.f.target = visible_at(40);
  d.f.plan = planner_advice::reached_target;
  // A caution subtask does not execute before stop, even if visible and centred… here it is off-centre.
  REQUIRE(d.a.needs_plan(d.f));
  auto s = d.act();
  CHECK(s.act.label() == "RotateLeft_90");
  CHECK(s.reason == decision_reason::side_step);
  CHECK(d.a.state().stop_output);
  CHECK(d.a.state().side_step_phase == 1);
  d.f.plan.reset();
  CHECK_FALSE(d.a.needs_plan(d.f));
  s = d.act();
  CHECK(s.act.label() == "MoveAhead_25");
  CHECK(s.starts_decision);  // each SideStep phase is its own decision
  CHECK(d.act().act.label() == "RotateRight_90");
  CHECK(d.a.state().side_step_phase == 0);
  CHECK(d.a.state().last_side_steps[0] == film::side_step_entry::left);
  d.f.target = visible_at(150);  // now centred
  s = d.act();
  CHECK(s.act.kind == action_kind::put_object);
  CHECK(s.reason == decision_reason::interact);
  CHECK(d.a.status() == episode_status::completed);
}

TEST_CASE("automaton: target off-centre to the right gives a right side step; centred gives the no-op LookUp_0", "[subtask]") {
  driver d({st("CounterTop", action_kind::put_object, true)});
  d.f.target_on_map = true;
  d.f.target = visible_at(260);
  d.f.plan = planner_advice::reached_target;
  CHECK(d.run(3) == strings{"RotateRight_90", "MoveAhead_25", "RotateLeft_90"});
  d.f.target = visible_at(150);
  d.f.target_on_map = false;  // not spotted: cannot execute, the approach continues
  const auto s = d.act(unchanged_outcome);
  CHECK(s.act.label() == "LookUp_0");
  CHECK(s.reason == decision_reason::centred_wait);
}

TEST_CASE("automaton: a caution subtask needs stop and centring before executing", "[subtask]") {
  driver d({st("CounterTop", action_kind::put_object, true)});
  d.f.target_on_map = true;
  d.f.target = visible_at(150);
  d.f.plan = planner_advice::move_ahead;
  d.act();
  CHECK(d.a.needs_plan(d.f));  // visible and centred, but stop not yet output
  d.f.plan = planner_advice::reached_target;
  CHECK(d.act(unchanged_outcome).reason == decision_reason::centred_wait);
  d.f.target = visible_at(250);  // visible but off-centre: no execution, side step instead
  CHECK(d.act().reason == decision_reason::side_step);
}

TEST_CASE("automaton: Open fails, then MoveBehind backs up in five steps; consecutive Put and Close use the open mask", "[subtask]") {
  driver d({st("Fridge", action_kind::open_object, true), st("Fridge", action_kind::put_object),
            st("Fridge", action_kind::close_object)});
  d.f.target_on_map = true;
  d.f.target = visible_at(150);
  d.f.plan = planner_advice::reached_target;
  CHECK(d.act(unchanged_outcome).reason == decision_reason::centred_wait);
  auto s = d.act(failed_outcome);
  REQUIRE(s.act.kind == action_kind::open_object);
  CHECK(d.a.state().failures == 1);
  CHECK(d.a.state().pointer == 0);
  const auto macro = d.run(5);
  CHECK(macro == strings{"RotateLeft_90", "RotateLeft_90", "MoveAhead_25", "RotateLeft_90", "RotateLeft_90"});
  CHECK(d.steps[2].starts_decision);
  for (std::size_t i = 2; i < 7; ++i) {
    CHECK(d.steps[i].reason == decision_reason::move_behind);
    if (i > 2) CHECK_FALSE(d.steps[i].starts_decision);
    CHECK(d.reports[i].decision_complete == (i == 6));
  }
  s = d.act();
  CHECK(s.act.kind == action_kind::open_object);
  CHECK(d.last_report().completed_subtask == std::size_t{0});
  CHECK(d.last_report().goal_changed);
  CHECK(d.a.state().consecutive);
  d.f = {};  // consecutive: no facts needed, no planner
  CHECK_FALSE(d.a.needs_plan(d.f));
  s = d.act();
  CHECK(s.act.kind == action_kind::put_object);
  CHECK(s.reason == decision_reason::consecutive_interact);
  CHECK(s.mask == mask_source::open_mask);
  CHECK(s.target == film::alfred_class("Fridge"));
  s = d.act();
  CHECK(s.act.kind == action_kind::close_object);
  CHECK(s.mask == mask_source::open_mask);
  CHECK(d.a.status() == episode_status::completed);
}

TEST_CASE("automaton: Close fails, then MoveBehind", "[subtask]") {
  driver d({st("Drawer", action_kind::close_object, true)});
  d.f.target_on_map = true;
  d.f.target = visible_at(150);
  d.f.plan = planner_advice::reached_target;
  d.act(unchanged_outcome);
  REQUIRE(d.act(failed_outcome).act.kind == action_kind::close_object);
  CHECK(d.act().reason == decision_reason::move_behind);
}

TEST_CASE("automaton: a successful Open does not trigger MoveBehind at the next approach", "[subtask]") {
  driver d({st("Cabinet", action_kind::open_object, true), st("CounterTop", action_kind::put_object, true)});
  d.f.target_on_map = true;
  d.f.target = visible_at(150);
  d.f.plan = planner_advice::reached_target;
  d.act(unchanged_outcome);
  REQUIRE(d.act().act.kind == action_kind::open_object);
  REQUIRE_FALSE(d.a.state().consecutive);  // Open → Put of another object: navigate
  d.f.target = visible_at(40);
  const auto s = d.act();  // planner says reached: approach in the same decision
  CHECK(s.reason == decision_reason::side_step);
}

TEST_CASE("automaton: a failed PickupObject does not trigger MoveBehind", "[subtask]") {
  driver d({st("Apple", action_kind::pickup_object, true)});
  d.f.target_on_map = true;
  d.f.target = visible_at(150);
  d.f.plan = planner_advice::reached_target;
  d.act(unchanged_outcome);
  REQUIRE(d.act(failed_outcome).act.kind == action_kind::pickup_object);
  const auto s = d.act(unchanged_outcome);
  CHECK(s.reason == decision_reason::centred_wait);
}

TEST_CASE("automaton: a blocked side step fails, is rotated back toward, then MoveUntilVisible", "[subtask]") {
  driver d({st("CounterTop", action_kind::put_object, true)});
  d.f.target_on_map = true;
  d.f.target = visible_at(250);
  d.f.plan = planner_advice::reached_target;
  CHECK(d.act().act.label() == "RotateRight_90");
  d.f.ahead_free = false;
  const auto blocked = d.act(unchanged_outcome);
  CHECK(blocked.act.label() == "LookDown_0");
  CHECK_FALSE(d.a.state().side_step_success);
  CHECK(d.act().act.label() == "RotateLeft_90");
  d.f.ahead_free = true;
  auto s = d.act();
  CHECK(s.act.label() == "RotateRight_90");
  CHECK(s.reason == decision_reason::rotate_back);
  d.f.target = absent();
  s = d.act();
  CHECK(s.act.label() == "RotateLeft_90");
  CHECK(s.reason == decision_reason::move_until_visible);
}

TEST_CASE("automaton: even with free space, a side step whose MoveAhead fails counts as failed", "[subtask]") {
  driver d({st("CounterTop", action_kind::put_object, true)});
  d.f.target_on_map = true;
  d.f.target = visible_at(30);
  d.f.plan = planner_advice::reached_target;
  d.act();
  CHECK(d.act(failed_outcome).act.label() == "MoveAhead_25");
  d.act();
  CHECK(d.act().reason == decision_reason::rotate_back);
  CHECK(d.steps.back().act.label() == "RotateLeft_90");
}

TEST_CASE("automaton: after L, R, L side steps the next step goes the opposite way and waives centring", "[subtask]") {
  driver d({st("CounterTop", action_kind::put_object, true)});
  d.f.target_on_map = true;
  d.f.plan = planner_advice::reached_target;
  d.f.target = visible_at(40);
  CHECK(d.run(3) == strings{"RotateLeft_90", "MoveAhead_25", "RotateRight_90"});
  d.f.target = visible_at(260);
  CHECK(d.run(3) == strings{"RotateRight_90", "MoveAhead_25", "RotateLeft_90"});
  d.f.target = visible_at(40);
  CHECK(d.run(3) == strings{"RotateLeft_90", "MoveAhead_25", "RotateRight_90"});
  // History L, R, L: the target is still left, but the step goes right.
  CHECK(d.run(3) == strings{"RotateRight_90", "MoveAhead_25", "RotateLeft_90"});
  CHECK(d.a.state().opposite_side_step);
  // At its completion the centring requirement is dropped: off-centre, it executes.
  const auto s = d.act();
  CHECK(s.act.kind == action_kind::put_object);
}

TEST_CASE("automaton: two alternating side steps are not enough for the opposite rule", "[subtask]") {
  driver d({st("CounterTop", action_kind::put_object, true)});
  d.f.target_on_map = true;
  d.f.plan = planner_advice::reached_target;
  d.f.target = visible_at(260);
  d.run(3);  // history R
  d.f.target = visible_at(40);
  d.run(3);  // history L, R, none
  CHECK(d.act().act.label() == "RotateLeft_90");
  CHECK_FALSE(d.a.state().opposite_side_step);
}

TEST_CASE("automaton: a decision without a side step breaks the alternation", "[subtask]") {
  driver d({st("CounterTop", action_kind::put_object, true)});
  d.f.target_on_map = true;
  d.f.plan = planner_advice::reached_target;
  d.f.target = visible_at(40);
  d.run(3);  // L
  d.f.target = visible_at(150);
  d.f.target_on_map = false;
  CHECK(d.act(film::testing::unchanged_outcome).reason == decision_reason::centred_wait);  // pushes "none"
  d.f.target_on_map = true;
  d.f.target = visible_at(260);
  d.run(3);  // R
  d.f.target = visible_at(40);
  d.run(3);  // L: history L, R, none
  CHECK(d.act().act.label() == "RotateLeft_90");
}

TEST_CASE("automaton: without the opposite rule, the fourth step goes toward the target", "[subtask]") {
  film::automaton_config c;
  c.opposite_side_step = false;
  driver d({st("CounterTop", action_kind::put_object, true)}, c);
  d.f.target_on_map = true;
  d.f.plan = planner_advice::reached_target;
  for (double col : {40.0, 260.0, 40.0}) {
    d.f.target = visible_at(col);
    d.run(3);
  }
  CHECK(d.act().act.label() == "RotateLeft_90");
}

TEST_CASE("automaton: LookDownUpLeft at a search goal, four per search goal, then RotateLeft_90", "[subtask]") {
  driver d({st("Apple", action_kind::pickup_object)});
  d.f.plan = planner_advice::reached_search_goal;
  for (int routine = 0; routine < 4; ++routine) {
    INFO("routine " << routine);
    auto s = d.act(unchanged_outcome);  // A: already at 45 → no-op
    CHECK(s.act.label() == "LookUp_0");
    CHECK(s.reason == decision_reason::look_down_up_left);
    CHECK_FALSE(d.a.needs_plan(d.f));
    CHECK(d.run(3) == strings{"LookUp_15", "LookUp_15", "LookUp_15"});  // B: to 0
    CHECK(d.a.state().horizon_deg == 0.0);
    CHECK(d.run(4) == strings{"LookDown_15", "LookDown_15", "LookDown_15", "RotateLeft_90"});  // C
    CHECK(d.a.state().horizon_deg == 45.0);
    CHECK(d.a.needs_plan(d.f));
  }
  auto s = d.act();
  CHECK(s.act.label() == "RotateLeft_90");
  CHECK(s.reason == decision_reason::search_goal_rotate);
  d.a.notify_new_search_goal();
  s = d.act(unchanged_outcome);
  CHECK(s.reason == decision_reason::look_down_up_left);
}

TEST_CASE("automaton: set_back_to_angle stops at the first failed look", "[subtask]") {
  driver d({st("Apple", action_kind::pickup_object)});
  d.f.plan = planner_advice::reached_search_goal;
  d.act(unchanged_outcome);
  CHECK(d.act().act.label() == "LookUp_15");
  CHECK(d.act(unchanged_outcome).act.label() == "LookUp_15");  // fails: horizon stays at 30
  CHECK(d.last_report().decision_complete);
  CHECK(d.a.state().horizon_deg == 30.0);
  // C from 30: one LookDown_15, then the rotation.
  CHECK(d.run(2) == strings{"LookDown_15", "RotateLeft_90"});
  CHECK(d.a.state().horizon_deg == 45.0);
}

TEST_CASE("automaton: 12 look-around decisions without success give up, release stop and request the deletion", "[subtask]") {
  driver d({st("Apple", action_kind::pickup_object)});
  d.f.target_on_map = true;
  d.f.target = absent();
  d.f.plan = planner_advice::reached_target;
  const strings rotate{"RotateLeft_90"};
  const strings rotate_and_up{"RotateLeft_90", "LookUp_15", "LookUp_15", "LookUp_15", "LookUp_0"};
  const strings down{"LookDown_15", "LookDown_15", "LookDown_15"};
  const std::vector<strings> expected{rotate, rotate, rotate, rotate, rotate_and_up, down,
                                      rotate_and_up, down, rotate_and_up, down, rotate_and_up, down};
  for (std::size_t k = 0; k < expected.size(); ++k) {
    INFO("look-around decision " << k + 1);
    const auto got = d.run(static_cast<int>(expected[k].size()));
    CHECK(got == expected[k]);
    CHECK(d.steps[d.steps.size() - expected[k].size()].starts_decision);
    CHECK(d.steps.back().reason == decision_reason::move_until_visible);
    CHECK(d.last_report().decision_complete);
    CHECK(d.last_report().delete_nearest_goal_region == (k + 1 == expected.size()));
    if (k + 1 < expected.size()) CHECK_FALSE(d.a.needs_plan(d.f));
  }
  for (std::size_t i = 0; i + 1 < d.reports.size(); ++i) CHECK_FALSE(d.reports[i].delete_nearest_goal_region);
  CHECK(d.a.state().look_around_cycles == 1);
  CHECK_FALSE(d.a.state().stop_output);
  CHECK(d.a.needs_plan(d.f));  // planning resumes
  d.f.plan = planner_advice::move_ahead;
  CHECK(d.act().reason == decision_reason::navigate);
  CHECK(d.a.state().look_around_cycles == 0);  // any other decision resets the cycle counters
}

TEST_CASE("automaton: an interrupted look-around restarts its 12-decision count", "[subtask]") {
  driver d({st("Apple", action_kind::pickup_object, true)});
  d.f.target_on_map = true;
  d.f.target = absent();
  d.f.plan = planner_advice::reached_target;
  d.run(4);  // four look-around rotations
  CHECK(d.a.state().look_around_in_cycle == 4);
  d.f.target = visible_at(150);  // visible and centred (but no longer on the map): a no-op decision
  d.f.target_on_map = false;
  CHECK(d.act(unchanged_outcome).reason == decision_reason::centred_wait);
  CHECK(d.a.state().look_around_in_cycle == 0);
}

TEST_CASE("automaton: looking for a FloorLamp to switch on requests a deletion at every look-around decision", "[subtask]") {
  driver d({st("FloorLamp", action_kind::toggle_object_on)});
  d.f.target_on_map = true;
  d.f.plan = planner_advice::reached_target;
  d.act();
  CHECK(d.last_report().delete_nearest_goal_region);
  d.act();
  CHECK(d.last_report().delete_nearest_goal_region);

  driver other({st("DeskLamp", action_kind::toggle_object_on)});
  other.f.target_on_map = true;
  other.f.plan = planner_advice::reached_target;
  other.act();
  CHECK_FALSE(other.last_report().delete_nearest_goal_region);
}

TEST_CASE("automaton: a failed consecutive PickupObject is retried at once with the put mask", "[subtask]") {
  driver d({st("Apple", action_kind::pickup_object), st("Microwave", action_kind::open_object),
            st("Apple", action_kind::pickup_object)});
  d.f.target_on_map = true;
  d.f.target = visible_at(150);
  d.f.plan = planner_advice::move_ahead;
  d.act();
  REQUIRE(d.act().act.kind == action_kind::pickup_object);
  CHECK(d.last_report().goal_changed);
  CHECK_FALSE(d.a.state().consecutive);  // Pickup → Open is not consecutive: navigate to the microwave
  CHECK(d.a.target_class() == film::alfred_class("Microwave"));
  CHECK(d.a.needs_plan(d.f));
  d.act();  // planner step; Microwave visible and spotted → execute (non-caution)
  REQUIRE(d.act().act.kind == action_kind::open_object);
  REQUIRE(d.a.state().consecutive);
  CHECK(d.a.state().consecutive_target == film::alfred_class("Apple"));
  auto s = d.act(failed_outcome);
  CHECK(s.act.kind == action_kind::pickup_object);
  CHECK(s.reason == decision_reason::consecutive_interact);
  CHECK(s.target == film::alfred_class("Apple"));
  CHECK(s.mask == mask_source::target_class);
  CHECK_FALSE(d.last_report().decision_complete);
  s = d.act();
  CHECK(s.act.kind == action_kind::pickup_object);
  CHECK(s.reason == decision_reason::consecutive_retry);
  CHECK(s.mask == mask_source::put_mask);
  CHECK_FALSE(s.starts_decision);
  CHECK(d.a.status() == episode_status::completed);
}

TEST_CASE("automaton: a consecutive interaction that fails is retried through navigation", "[subtask]") {
  driver d({st("Apple", action_kind::pickup_object), st("Microwave", action_kind::open_object),
            st("Apple", action_kind::pickup_object)});
  d.f.target_on_map = true;
  d.f.target = visible_at(150);
  d.f.plan = planner_advice::move_ahead;
  d.act();
  d.act();
  d.act();
  d.act();  // Open succeeded
  REQUIRE(d.a.state().consecutive);
  d.act(failed_outcome);  // consecutive pickup
  d.act(failed_outcome);  // put-mask retry
  CHECK(d.last_report().decision_complete);
  CHECK(d.a.state().pointer == 2);
  CHECK_FALSE(d.a.state().consecutive);
  d.f.target = absent();
  CHECK(d.a.needs_plan(d.f));
  CHECK(d.act().reason == decision_reason::navigate);
}

TEST_CASE("automaton: a successful consecutive pickup needs no retry", "[subtask]") {
  film::automaton_config c;
  driver d({st("Apple", action_kind::pickup_object), st("Microwave", action_kind::open_object),
            st("Apple", action_kind::pickup_object)}, c);
  d.f.target_on_map = true;
  d.f.target = visible_at(150);
  d.f.plan = planner_advice::move_ahead;
  d.run(4);
  CHECK(d.act().reason == decision_reason::consecutive_interact);
  CHECK(d.last_report().decision_complete);
  CHECK(d.a.status() == episode_status::completed);
}

TEST_CASE("automaton: after a subtask succeeds away from 45 degrees, the goal reset looks back to 45", "[subtask]") {
  driver d({st("Apple", action_kind::pickup_object), st("CounterTop", action_kind::put_object, true)});
  d.f.target_on_map = true;
  d.f.target = absent();
  d.f.plan = planner_advice::reached_target;
  d.run(4);      // look-around rotations at 45
  d.run(5);      // rotation + look up to 0 + no-op
  REQUIRE(d.a.state().horizon_deg == 0.0);
  d.f.target = visible_at(150);
  REQUIRE(d.act().act.kind == action_kind::pickup_object);
  CHECK(d.last_report().goal_changed);
  CHECK(d.a.state().pointer == 1);
  d.f.plan.reset();
  CHECK_FALSE(d.a.needs_plan(d.f));
  for (int i = 0; i < 3; ++i) {
    const auto s = d.act();
    CHECK(s.act.label() == "LookDown_15");
    CHECK(s.reason == decision_reason::goal_reset);
    CHECK_FALSE(s.starts_decision);
    CHECK(s.subtask_index == 1);
  }
  CHECK(d.a.state().horizon_deg == 45.0);
  CHECK_FALSE(d.a.state().stop_output);
  CHECK(d.a.needs_plan(d.f));
}

TEST_CASE("automaton: looks are clamped to no-ops at the horizon limits", "[subtask]") {
  film::automaton_config c;
  c.start_horizon_deg = 0.0;
  c.look_around_horizon_deg = -30;  // asks for looks above the horizon
  driver d({st("Apple", action_kind::pickup_object)}, c);
  d.f.plan = planner_advice::reached_search_goal;
  CHECK(d.run(3) == strings{"LookDown_15", "LookDown_15", "LookDown_15"});  // A: 0 → 45
  CHECK(d.run(3) == strings{"LookUp_15", "LookUp_15", "LookUp_15"});        // B: 45 → 0 …
  const auto s = d.act(unchanged_outcome);                                    // … then clamped
  CHECK(s.act.label() == "LookUp_0");
  CHECK(d.last_report().decision_complete);  // the clamped look failed: the routine stops
  CHECK(d.a.state().horizon_deg == 0.0);
}

TEST_CASE("automaton: with the environment's flag as success source, an unchanged frame still succeeds", "[subtask]") {
  film::automaton_config c;
  c.success = film::success_source::environment;
  driver d({st("Apple", action_kind::pickup_object)}, c);
  d.f.target_on_map = true;
  d.f.target = visible_at(150);
  d.f.plan = planner_advice::move_ahead;
  d.act();
  d.act(unchanged_outcome);
  CHECK(d.a.status() == episode_status::completed);

  driver frames({st("Apple", action_kind::pickup_object)});
  frames.f = d.f;
  frames.act();
  frames.act(unchanged_outcome);
  CHECK(frames.a.status() == episode_status::running);
}

TEST_CASE("automaton: ten failed actions end the episode", "[subtask]") {
  driver d({st("Apple", action_kind::pickup_object)});
  d.f.plan = planner_advice::move_ahead;
  for (int i = 0; i < 9; ++i) d.act(failed_outcome);
  CHECK(d.a.status() == episode_status::running);
  d.act(failed_outcome);
  CHECK(d.a.status() == episode_status::failure_limit);
  CHECK(d.last_report().status == episode_status::failure_limit);
  const auto s = d.a.next(d.f);
  CHECK(s.act.kind == action_kind::stop);
  CHECK(s.reason == decision_reason::episode_over);
  CHECK(d.a.state().failures == 10);
}

TEST_CASE("automaton: the step budget includes setup steps and cuts a macro short", "[subtask]") {
  film::automaton_config c;
  c.max_steps = 8;
  driver d({st("Fridge", action_kind::open_object, true)}, c);
  d.a.reset({st("Fridge", action_kind::open_object, true)}, 2);
  d.f.target_on_map = true;
  d.f.target = visible_at(150);
  d.f.plan = planner_advice::reached_target;
  d.act(unchanged_outcome);  // step 3
  d.act(failed_outcome);     // step 4: Open fails
  d.run(3);                  // steps 5–7: the first three of MoveBehind's five
  CHECK(d.a.status() == episode_status::running);
  d.act();                   // step 8: the budget is spent, although the macro has one more step
  CHECK(d.last_report().status == episode_status::step_limit);
  CHECK(d.a.state().steps_taken == 8);
  CHECK(d.a.next(d.f).act.kind == action_kind::stop);
}

TEST_CASE("automaton: steps without a simulator step do not count toward the budget", "[subtask]") {
  film::automaton_config c;
  c.max_steps = 3;
  driver d({st("Apple", action_kind::pickup_object)}, c);
  d.f.plan = planner_advice::move_ahead;
  d.act({false, false, false});
  d.act({false, false, false});
  d.act({false, false, false});
  CHECK(d.a.status() == episode_status::running);
  CHECK(d.a.state().failures == 3);
  d.act();
  d.act();
  d.act();
  CHECK(d.a.status() == episode_status::step_limit);
}

TEST_CASE("automaton: misuse and bad configuration raise specific errors", "[subtask]") {
  film::subtask_automaton a;
  CHECK(a.status() == episode_status::idle);
  CHECK(a.next({}).reason == decision_reason::episode_over);  // before reset(): nothing to do
  CHECK_THROWS_AS(a.observe({}), std::logic_error);
  CHECK_THROWS_WITH(a.reset({}), Contains("film::subtask_automaton::reset(): subtasks is empty"));
  CHECK_THROWS_WITH(a.reset({film::subtask{film::alfred_class("Apple"), action_kind::move_ahead, false}}),
                    Contains("subtasks[0].action 'MoveAhead' is not an interaction"));
  CHECK_THROWS_WITH(a.reset({st("Apple", action_kind::pickup_object)}, 1000),
                    Contains("steps_taken 1000 must be < config.max_steps 1000"));
  a.reset({st("Apple", action_kind::pickup_object)});
  film::decision_facts f;  // the planner's verdict is missing
  CHECK_THROWS_WITH(a.next(f), Contains("facts.plan is empty"));
  f.plan = planner_advice::move_ahead;
  (void)a.next(f);
  CHECK_THROWS_WITH(a.next(f), Contains("has not been observed"));
  (void)a.observe({});
  CHECK_THROWS_WITH(a.observe({}), Contains("no action is awaiting"));

  film::automaton_config c;
  c.max_failures = 0;
  CHECK_THROWS_WITH(film::subtask_automaton(c), Contains("config.max_failures 0 must be > 0"));
  c = {};
  c.centre_min_col_px = 240;
  CHECK_THROWS_WITH(film::subtask_automaton(c), Contains("config.centre_min_col_px 240"));
  c = {};
  c.low_target_min_row_px = -1.0;
  CHECK_THROWS_WITH(film::subtask_automaton(c), Contains("config.low_target_min_row_px -1 must be finite and >= 0"));
  c = {};
  c.move_until_visible_period = 7;
  CHECK_THROWS_WITH(film::subtask_automaton(c), Contains("move_until_visible_period 7"));
}

TEST_CASE("automaton: reason names", "[subtask]") {
  CHECK(film::to_string(decision_reason::move_until_visible) == "move_until_visible");
  CHECK(film::to_string(decision_reason::approach_seen_target) == "approach_seen_target");
  CHECK(film::to_string(decision_reason::look_down_at_target) == "look_down_at_target");
  CHECK(film::to_string(decision_reason::interact) == "interact");
  CHECK(film::to_string(decision_reason::episode_over) == "episode_over");
  CHECK(film::to_string(decision_reason::consecutive_retry) == "consecutive_retry");
  CHECK(film::to_string(episode_status::failure_limit) == "failure_limit");
}

namespace {
// A caution Put whose target stays visible off-centre whichever way the agent faces, with both
// side steps blocked (as next to a wall in a corner): FILM's approach loops side step, rotate back.
void blocked_both_sides(driver& d) {
  d.f.target_on_map = true;
  d.f.plan = planner_advice::reached_target;
  d.f.ahead_free = false;
  d.f.target = visible_at(260);
}
}  // namespace

TEST_CASE("automaton: with both side steps blocked FILM's approach never executes the caution interaction", "[subtask]") {
  driver d({st("CounterTop", action_kind::put_object, true)});
  blocked_both_sides(d);
  for (int i = 0; i < 60; ++i) {
    const auto s = d.act();
    REQUIRE(s.act.kind != action_kind::put_object);
    CHECK(s.reason != decision_reason::move_until_visible);  // the target is visible all along
  }
  CHECK(d.a.state().failed_side_steps > 10);
}

TEST_CASE("automaton: waive_centring_after_failed_side_steps executes off-centre after two failed side steps", "[subtask]") {
  film::automaton_config c;
  c.waive_centring_after_failed_side_steps = 2;
  driver d({st("CounterTop", action_kind::put_object, true)}, c);
  blocked_both_sides(d);
  // Side step right: rotate, blocked no-op, rotate back; still off-centre: no execution yet.
  CHECK(d.run(3) == strings{"RotateRight_90", "LookDown_0", "RotateLeft_90"});
  CHECK(d.a.state().failed_side_steps == 1);
  // b. rotate back toward the failed step; then the target (off-centre left now) gets a left side step.
  CHECK(d.act().reason == decision_reason::rotate_back);
  d.f.target = visible_at(40);
  CHECK(d.run(3) == strings{"RotateLeft_90", "LookDown_0", "RotateRight_90"});
  CHECK(d.a.state().failed_side_steps == 2);
  // The second failed side step waives centring: the off-centre target is put on at once.
  const auto s = d.act();
  CHECK(s.act.kind == action_kind::put_object);
  CHECK(s.reason == decision_reason::interact);
}

TEST_CASE("automaton: a successful side step resets the failed-side-step count", "[subtask]") {
  film::automaton_config c;
  c.waive_centring_after_failed_side_steps = 2;
  driver d({st("CounterTop", action_kind::put_object, true)}, c);
  blocked_both_sides(d);
  d.run(3);  // failed right step
  CHECK(d.a.state().failed_side_steps == 1);
  CHECK(d.act().reason == decision_reason::rotate_back);
  d.f.ahead_free = true;
  d.f.target = visible_at(40);
  CHECK(d.run(3) == strings{"RotateLeft_90", "MoveAhead_25", "RotateRight_90"});
  CHECK(d.a.state().failed_side_steps == 0);
  d.f.ahead_free = false;
  CHECK(d.act().reason == decision_reason::side_step);  // still off-centre: no execution
}

namespace {
// Target statistics visible at the centre column with mean row `row` px (of 300).
film::mask_stats visible_at_row(double row) {
  film::mask_stats m = visible_at(150);
  m.mean_row_px = row;
  return m;
}
// Drives `d` (target not in view, the planner at the target) through MoveUntilVisible until the
// camera is level (its second half looks at 0°); returns whether it got there.
bool look_around_until_level(driver& d) {
  d.f.target_on_map = true;
  d.f.target = absent();
  d.f.plan = planner_advice::reached_target;
  for (int k = 0; k < 60; ++k) {
    d.act();
    if (std::abs(d.a.state().horizon_deg) < 1.0 && d.a.between_decisions()) return true;
  }
  return false;
}
}  // namespace

TEST_CASE("automaton: low_target_looks looks down at a target at the bottom of the frame before interacting", "[subtask]") {
  for (const bool on : {false, true}) {
    INFO("low_target_looks " << (on ? 2 : 0));
    film::automaton_config c;
    c.low_target_looks = on ? 2 : 0;
    driver d({st("Microwave", action_kind::open_object)}, c);
    REQUIRE(look_around_until_level(d));
    d.f.target = visible_at_row(280);  // came into view at the bottom edge
    auto s = d.act();
    if (!on) {  // FILM: opens at once, with the camera level
      CHECK(s.reason == decision_reason::interact);
      continue;
    }
    CHECK(s.reason == decision_reason::look_down_at_target);
    CHECK(s.act.label() == "LookDown_15");
    CHECK(d.a.state().horizon_deg == Approx(15.0));
    d.f.target = visible_at_row(240);  // still low: the second look
    s = d.act();
    CHECK(s.reason == decision_reason::look_down_at_target);
    CHECK(d.a.state().horizon_deg == Approx(30.0));
    CHECK(d.a.state().low_target_looks == 2);
    d.f.target = visible_at_row(230);  // the subtask's looks are spent: the interaction
    s = d.act();
    CHECK(s.reason == decision_reason::interact);
    CHECK(s.act.kind == action_kind::open_object);
  }
  // Not below the navigation horizon (45°, where the episode starts), not for a target higher up.
  film::automaton_config c;
  c.low_target_looks = 2;
  driver d({st("Microwave", action_kind::open_object)}, c);
  d.f.target_on_map = true;
  d.f.plan = planner_advice::move_ahead;
  CHECK(d.act().reason == decision_reason::navigate);
  d.f.target = visible_at_row(280);
  CHECK(d.a.state().horizon_deg == Approx(45.0));
  CHECK(d.act().reason == decision_reason::interact);
  driver e({st("Microwave", action_kind::open_object)}, c);
  REQUIRE(look_around_until_level(e));
  e.f.target = visible_at_row(200);
  CHECK(e.act().reason == decision_reason::interact);
}

TEST_CASE("automaton: approach_seen_target_moves walks toward a centred target out of reach, then looks around", "[subtask]") {
  // FILM's rule: reached, the target in view 3 m away is not visible, so the look-around starts.
  driver film({st("SideTable", action_kind::put_object, true)});
  film.f.target_on_map = true;
  film.f.target = far_at(150);
  film.f.plan = planner_advice::reached_target;
  CHECK(film.act().reason == decision_reason::move_until_visible);

  film::automaton_config c;
  c.approach_seen_target_moves = 2;
  driver d({st("SideTable", action_kind::put_object, true)}, c);
  d.f.target_on_map = true;
  d.f.target = far_at(150);
  d.f.plan = planner_advice::reached_target;
  for (std::size_t k = 1; k <= 2; ++k) {
    INFO("approach move " << k);
    const auto s = d.act();
    CHECK(s.act.label() == "MoveAhead_25");
    CHECK(s.reason == decision_reason::approach_seen_target);
    CHECK(d.a.state().approach_moves == k);
    CHECK(d.a.state().look_around_in_cycle == 0);  // not a look-around decision: no deletion counts
    CHECK_FALSE(d.last_report().delete_nearest_goal_region);
  }
  CHECK(d.act().reason == decision_reason::move_until_visible);  // the subtask's moves are spent

  // A blocked approach move ends them at once.
  driver b({st("SideTable", action_kind::put_object, true)}, c);
  b.f.target_on_map = true;
  b.f.target = far_at(150);
  b.f.plan = planner_advice::reached_target;
  CHECK(b.act(failed_outcome).reason == decision_reason::approach_seen_target);
  CHECK(b.act().reason == decision_reason::move_until_visible);
  CHECK(b.a.state().approach_moves == 2);

  // Not off-centre, not when the cells ahead are blocked, not when nothing is in view.
  for (int k = 0; k < 3; ++k) {
    INFO("case " << k);
    driver e({st("SideTable", action_kind::put_object, true)}, c);
    e.f.target_on_map = true;
    e.f.plan = planner_advice::reached_target;
    e.f.target = k == 0 ? far_at(20) : k == 1 ? far_at(150) : absent();
    e.f.ahead_free = k != 1;
    CHECK(e.act().reason == decision_reason::move_until_visible);
    CHECK(e.a.state().approach_moves == 0);
  }
}

TEST_CASE("automaton: an inserted subtask runs first, and FILM's consecutive rules read the template", "[subtask]") {
  driver d({st("Apple", action_kind::pickup_object), st("Microwave", action_kind::open_object),
            st("Apple", action_kind::pickup_object)});
  REQUIRE(d.a.between_decisions());
  d.a.insert_subtask(st("Fridge", action_kind::open_object));
  REQUIRE(d.a.subtasks().size() == 4);
  CHECK(d.a.state().pointer == 0);
  CHECK(d.a.target_class() == film::alfred_class("Fridge"));
  CHECK(d.a.is_inserted(0));
  CHECK_FALSE(d.a.is_inserted(1));
  d.f.target_on_map = true;
  d.f.target = visible_at(150);
  d.f.plan = planner_advice::move_ahead;
  d.act();
  auto s = d.act();  // visible and on the map: the inserted Open executes
  REQUIRE(s.act.kind == action_kind::open_object);
  CHECK(s.target == film::alfred_class("Fridge"));
  CHECK(d.last_report().completed_subtask == std::size_t{0});
  CHECK(d.last_report().goal_changed);
  // FILM's rule on the current list would run the pickup at once after an Open (open_then_pickup)…
  REQUIRE(film::consecutive_interaction(d.a.subtasks(), 1).consecutive);
  // …but the Open was not in the template: the pickup navigates and executes on its own.
  CHECK_FALSE(d.a.state().consecutive);
  CHECK(d.a.target_class() == film::alfred_class("Apple"));
  d.act();
  s = d.act();
  REQUIRE(s.act.kind == action_kind::pickup_object);
  CHECK(s.reason == decision_reason::interact);
  d.act();
  REQUIRE(d.act().act.kind == action_kind::open_object);  // the template's Microwave
  // Template neighbours keep FILM's rule, with the template's manipulated object (its first
  // subtask, Apple; the current list's first is the inserted Fridge).
  REQUIRE(d.a.state().consecutive);
  CHECK(d.a.state().consecutive_target == film::alfred_class("Apple"));
  s = d.act();
  CHECK(s.reason == decision_reason::consecutive_interact);
  CHECK(s.target == film::alfred_class("Apple"));
  CHECK(d.a.status() == episode_status::completed);
}

TEST_CASE("automaton: an inserted subtask that is given up leaves the template as it was", "[subtask]") {
  driver d({st("Apple", action_kind::pickup_object), st("CounterTop", action_kind::put_object, true)});
  CHECK_THROWS_WITH(d.a.drop_inserted_subtask(), Contains("is from the template"));
  d.a.insert_subtask(st("Fridge", action_kind::open_object, true));
  d.f.target_on_map = false;
  d.f.plan = planner_advice::move_ahead;
  for (int i = 0; i < 3; ++i) CHECK(d.act().reason == decision_reason::navigate);  // looking for the fridge
  REQUIRE(d.a.between_decisions());
  d.a.drop_inserted_subtask();
  REQUIRE(d.a.subtasks().size() == 2);
  CHECK(d.a.state().pointer == 0);
  CHECK(d.a.target_class() == film::alfred_class("Apple"));
  CHECK_FALSE(d.a.is_inserted(0));
  CHECK_FALSE(d.a.state().stop_output);
  d.f.target_on_map = true;
  d.f.target = visible_at(150);
  d.act();
  const auto s = d.act();
  CHECK(s.act.kind == action_kind::pickup_object);
  CHECK(s.target == film::alfred_class("Apple"));
}

TEST_CASE("automaton: insert_subtask is refused inside a decision and for a non-interaction", "[subtask]") {
  driver d({st("Apple", action_kind::pickup_object)});
  CHECK_THROWS_WITH(d.a.insert_subtask(st("Fridge", action_kind::move_ahead)), Contains("is not an interaction"));
  d.f.plan = planner_advice::move_ahead;
  (void)d.a.next(d.f);  // awaiting its outcome
  CHECK_FALSE(d.a.between_decisions());
  CHECK_THROWS_AS(d.a.insert_subtask(st("Fridge", action_kind::open_object)), std::logic_error);
  CHECK(d.a.subtasks().size() == 1);
}

TEST_CASE("automaton: replace_template keeps the completed subtasks and goes on with the new list", "[subtask]") {
  // Pick up an apple, then put it on a dining table; the table is never found, the counter is.
  driver d({st("Apple", action_kind::pickup_object), st("DiningTable", action_kind::put_object, true)});
  const film::subtask_list counter{st("Apple", action_kind::pickup_object), st("CounterTop", action_kind::put_object, true)};
  const film::subtask_list other_object{st("Egg", action_kind::pickup_object), st("CounterTop", action_kind::put_object, true)};
  CHECK(d.a.template_progress() == std::size_t{0});
  CHECK(d.a.continues_with(other_object));  // nothing done yet: any list continues
  d.f.target_on_map = true;
  d.f.target = visible_at(150);
  d.f.plan = planner_advice::move_ahead;
  d.act();
  REQUIRE(d.act().act.kind == action_kind::pickup_object);
  REQUIRE(d.a.target_class() == film::alfred_class("DiningTable"));
  d.f.target_on_map = false;
  d.f.target = absent();
  for (int i = 0; i < 4; ++i) d.act();  // searching for the table
  const std::size_t steps = d.a.state().steps_taken, decisions = d.a.state().decisions;
  const double horizon = d.a.state().horizon_deg;
  REQUIRE(d.a.between_decisions());
  CHECK(d.a.template_progress() == std::size_t{1});
  CHECK_FALSE(d.a.continues_with(other_object));  // the apple is held: the list must begin with its pickup
  CHECK_FALSE(d.a.continues_with({st("Apple", action_kind::pickup_object)}));  // nothing left to do
  REQUIRE(d.a.continues_with(counter));
  d.a.replace_template(counter);
  CHECK(d.a.subtasks() == counter);
  CHECK(d.a.state().pointer == 1);
  CHECK(d.a.target_class() == film::alfred_class("CounterTop"));
  CHECK(d.a.state().steps_taken == steps);  // the episode's counters go on
  CHECK(d.a.state().decisions == decisions);
  CHECK(d.a.state().horizon_deg == horizon);
  d.f.target_on_map = true;
  d.f.target = visible_at(150);
  film::automaton_step s;
  d.f.plan = planner_advice::reached_target;
  for (int i = 0; i < 10 && !is_interaction(s.act.kind); ++i) s = d.act();  // back to its horizon, then the put
  CHECK(s.act.kind == action_kind::put_object);
  CHECK(s.target == film::alfred_class("CounterTop"));
  CHECK(d.a.status() == episode_status::completed);
}

TEST_CASE("automaton: replace_template keeps an inserted subtask already done and refuses during a detour", "[subtask]") {
  driver d({st("Apple", action_kind::pickup_object), st("DiningTable", action_kind::put_object, true)});
  d.a.insert_subtask(st("Fridge", action_kind::open_object));
  CHECK_FALSE(d.a.template_progress().has_value());
  CHECK_FALSE(d.a.continues_with({st("Apple", action_kind::pickup_object)}));
  CHECK_THROWS_WITH(d.a.replace_template({st("Apple", action_kind::pickup_object)}), Contains("does not continue"));
  d.f.target_on_map = true;
  d.f.target = visible_at(150);
  d.f.plan = planner_advice::move_ahead;
  d.act();
  REQUIRE(d.act().act.kind == action_kind::open_object);  // the inserted Open is done; the apple is current
  const film::subtask_list l{st("Apple", action_kind::pickup_object), st("CounterTop", action_kind::put_object, true)};
  REQUIRE(d.a.continues_with(l));
  d.a.replace_template(l);
  REQUIRE(d.a.subtasks().size() == 3);
  CHECK(d.a.subtasks()[0] == st("Fridge", action_kind::open_object));
  CHECK(d.a.is_inserted(0));
  CHECK(d.a.subtasks()[2] == st("CounterTop", action_kind::put_object, true));
  CHECK(d.a.target_class() == film::alfred_class("Apple"));
  CHECK_THROWS_WITH(d.a.replace_template({st("Apple", action_kind::move_ahead)}), Contains("is not an interaction"));
  (void)d.a.next(d.f);  // a decision in progress
  CHECK_FALSE(d.a.continues_with(l));
  CHECK_THROWS_AS(d.a.replace_template(l), std::logic_error);
}
