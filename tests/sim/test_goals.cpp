#include <film/sim/goals.hpp>

#include <cstdint>

#include "support/film_catch.hpp"
#include "test_scenes.hpp"

namespace sim = film::sim;
using film::alfred_class;
using film::task_type;

namespace {
const auto always = [](std::int32_t) { return true; };
const auto never = [](std::int32_t) { return false; };
sim::scene_object& at(sim::scene& s, std::int32_t i) { return s.objects[static_cast<std::size_t>(i)]; }
std::int32_t add_slice(sim::scene& s, std::int32_t whole, int k, std::int32_t parent) {
  sim::scene_object o = sim::make_object(alfred_class("AppleSliced"), at(s, whole).box,
                                         at(s, whole).id + "|AppleSliced_" + std::to_string(k));
  o.pickupable = true;
  o.parent = parent;
  s.objects.push_back(o);
  return static_cast<std::int32_t>(s.objects.size() - 1);
}
}  // namespace

TEST_CASE("sim goals: pick_and_place_simple, plain and sliced", "[sim][goals]") {
  film::testing::kitchen_ids k{};
  sim::scene s = film::testing::make_kitchen(&k);  // Apple -> DiningTable
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{0, 1});
  at(s, k.apple).parent = k.table;
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{1, 1});
  CHECK(sim::goal_conditions(s, always).success());
  s.goal.object_sliced = true;  // now "AppleSliced": the whole apple no longer counts
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{0, 2});
  at(s, k.apple).active = false;
  add_slice(s, k.apple, 0, k.counter);
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{1, 2});
  add_slice(s, k.apple, 1, k.table);
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{2, 2});
}

TEST_CASE("sim goals: pick_two_obj_and_place counts up to two in the same receptacle", "[sim][goals]") {
  film::testing::kitchen_ids k{};
  sim::scene s = film::testing::make_kitchen(&k);
  s.goal.type = task_type::pick_two_obj_and_place;
  s.goal.object_target = alfred_class("Mug");
  s.goal.parent_target = alfred_class("DiningTable");
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{1, 2});  // the mug already stands on the table
  sim::scene_object mug2 = at(s, k.mug);
  mug2.id = "Mug|+01.50|+00.95|-00.20";
  mug2.parent = k.counter;
  s.objects.push_back(mug2);
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{1, 2});
  s.objects.back().parent = k.table;
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{2, 2});
  sim::scene_object mug3 = mug2;
  mug3.id = "Mug|+01.60|+00.95|-00.20";
  s.objects.push_back(mug3);
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{2, 2});  // capped at 2
}

TEST_CASE("sim goals: look_at_obj_in_light needs the object in hand and a visible lamp that is on", "[sim][goals]") {
  film::testing::kitchen_ids k{};
  sim::scene s = film::testing::make_kitchen(&k);
  s.goal.type = task_type::look_at_obj_in_light;
  s.goal.object_target = alfred_class("Apple");
  s.goal.parent_target = film::no_class;
  s.goal.toggle_target = alfred_class("DeskLamp");
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{0, 2});
  at(s, k.apple).parent = -1;
  s.agent.held = k.apple;
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{1, 2});
  at(s, k.lamp).is_on = true;
  CHECK(sim::goal_conditions(s, never) == sim::goal_status{1, 2});
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{2, 2});
}

TEST_CASE("sim goals: heat, cool and clean use the simulator's sets", "[sim][goals]") {
  film::testing::kitchen_ids k{};
  for (task_type t : {task_type::pick_heat_then_place_in_recep, task_type::pick_cool_then_place_in_recep,
                      task_type::pick_clean_then_place_in_recep}) {
    INFO(film::to_string(t));
    sim::scene s = film::testing::make_kitchen(&k);
    s.goal.type = t;
    s.goal.object_target = alfred_class("Apple");
    s.goal.parent_target = alfred_class("DiningTable");
    auto& set = t == task_type::pick_heat_then_place_in_recep ? s.heated
                : t == task_type::pick_cool_then_place_in_recep ? s.cooled
                                                                 : s.cleaned;
    CHECK(sim::goal_conditions(s, always) == sim::goal_status{0, 3});
    set.push_back(k.apple);
    CHECK(sim::goal_conditions(s, always) == sim::goal_status{1, 3});
    at(s, k.apple).parent = k.table;
    CHECK(sim::goal_conditions(s, always) == sim::goal_status{3, 3});
    set.clear();
    CHECK(sim::goal_conditions(s, always) == sim::goal_status{1, 3});
  }
}

TEST_CASE("sim goals: substring matching lets Knife match ButterKnife", "[sim][goals]") {
  film::testing::kitchen_ids k{};
  sim::scene s = film::testing::make_kitchen(&k);
  s.goal.object_target = alfred_class("Knife");
  s.goal.parent_target = alfred_class("DiningTable");
  at(s, k.knife).id = "ButterKnife|+01.42|+00.91|-00.60";
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{0, 1});
  at(s, k.knife).parent = k.table;
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{1, 1});
}

TEST_CASE("sim goals: pick_and_place_with_movable_recep, nested containment counts", "[sim][goals]") {
  film::testing::kitchen_ids k{};
  sim::scene s = film::testing::make_kitchen(&k);
  s.goal.type = task_type::pick_and_place_with_movable_recep;
  s.goal.object_target = alfred_class("Apple");
  s.goal.mrecep_target = alfred_class("Plate");
  s.goal.parent_target = alfred_class("CounterTop");
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{0, 3});
  at(s, k.apple).parent = k.plate;  // apple on the plate, plate on the table
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{1, 3});
  at(s, k.plate).parent = k.counter;
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{3, 3});
  at(s, k.apple).parent = k.table;
  CHECK(sim::goal_conditions(s, always) == sim::goal_status{1, 3});
}
