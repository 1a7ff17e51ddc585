// The error-mode classifier: one case per rule of classify_episode() and the precedence between them
// (FILM paper Table 3 and Appendix A.6: the "earlier" error wins).
#include <film/eval/error_modes.hpp>

#include "support/film_catch.hpp"

using Catch::Matchers::Contains;
using film::action_kind;
using film::decision_record;
using film::episode_end;
using film::episode_log;
using film::error_mode;

namespace {
const film::class_id apple = film::alfred_class("Apple");
const film::class_id fridge = film::alfred_class("Fridge");
const film::class_id counter = film::alfred_class("CounterTop");

decision_record step(std::uint32_t subtask, film::class_id target, action_kind a, bool ok = true, bool on_map = false,
                     bool in_view = false, std::string text = {}) {
  decision_record d;
  d.subtask_index = subtask;
  d.target = target;
  d.action = a;
  d.action_success = ok;
  d.target_on_map = on_map;
  d.target_in_view = in_view;
  d.error_text = std::move(text);
  return d;
}

film::parsed_instruction params(film::task_type t, film::class_id obj, film::class_id parent) {
  film::parsed_instruction p;
  p.type = t;
  p.object_target = obj;
  p.parent_target = parent;
  return p;
}

// An episode of 3 subtasks (pick Apple, put in Fridge, …) that located the Apple and picked it up,
// then navigates towards subtask 1 (target Fridge) with the given decisions appended.
episode_log base_log(std::vector<decision_record> tail) {
  episode_log log;
  log.subtask_count = 3;
  log.end = episode_end::step_limit;
  log.decisions = {step(0, apple, action_kind::rotate_left), step(0, apple, action_kind::move_ahead, true, true),
                   step(0, apple, action_kind::pickup_object, true, true, true)};
  for (auto& d : tail) log.decisions.push_back(std::move(d));
  return log;
}
}  // namespace

TEST_CASE("error modes: names round-trip and titles follow Table 3", "[eval][error_modes]") {
  for (const auto m : film::all_error_modes) CHECK(film::parse_error_mode(film::to_string(m)) == m);
  CHECK(film::error_mode_title(error_mode::goal_object_not_found) == "Goal object not found");
  CHECK(film::error_mode_title(error_mode::other) == "Others");
  CHECK_THROWS_WITH(film::parse_error_mode("bogus"), Contains("unknown error mode 'bogus'"));
}

TEST_CASE("error modes: a successful episode is success whatever its log says", "[eval][error_modes]") {
  auto log = base_log({step(1, fridge, action_kind::move_ahead, false)});
  log.success = true;
  log.ground_truth_params = params(film::task_type::pick_and_place_simple, apple, fridge);
  log.parsed_params = params(film::task_type::pick_and_place_simple, apple, counter);
  CHECK(film::classify_episode(log).mode == error_mode::success);
}

TEST_CASE("error modes: wrong parse is a language error and precedes everything else", "[eval][error_modes]") {
  // Also 10 collisions and a never-located target: language comes "earlier" (Appendix A.6).
  std::vector<decision_record> tail;
  for (int i = 0; i < 10; ++i) tail.push_back(step(1, fridge, action_kind::move_ahead, false));
  auto log = base_log(tail);
  log.ground_truth_params = params(film::task_type::pick_and_place_simple, apple, fridge);
  log.parsed_params = params(film::task_type::pick_and_place_simple, apple, counter);
  const auto d = film::classify_episode(log);
  CHECK(d.mode == error_mode::language_processing_error);
  CHECK_THAT(d.details, Contains("CounterTop") && Contains("Fridge"));
  // The parser's confidence is not part of the parse.
  log.parsed_params = log.ground_truth_params;
  log.parsed_params->confidence = 0.3;
  CHECK(film::classify_episode(log).mode != error_mode::language_processing_error);
  // A wrong task type alone, or a wrong sliced flag alone, is a language error.
  log.parsed_params = log.ground_truth_params;
  log.parsed_params->type = film::task_type::pick_cool_then_place_in_recep;
  CHECK(film::classify_episode(log).mode == error_mode::language_processing_error);
  log.parsed_params = log.ground_truth_params;
  log.parsed_params->object_sliced = true;
  CHECK(film::classify_episode(log).mode == error_mode::language_processing_error);
  // What FILM's templates do not read is no language error: the lamp (DeskLamp is aliased to
  // FloorLamp) and Sink for SinkBasin as the parent.
  log.parsed_params = log.ground_truth_params;
  log.parsed_params->parent_target = film::alfred_class("Sink");
  log.ground_truth_params->parent_target = film::alfred_class("SinkBasin");
  CHECK(film::classify_episode(log).mode != error_mode::language_processing_error);
  {
    auto look = log;
    look.ground_truth_params = params(film::task_type::look_at_obj_in_light, apple, film::no_class);
    look.ground_truth_params->toggle_target = film::alfred_class("DeskLamp");
    look.parsed_params = look.ground_truth_params;
    look.parsed_params->toggle_target = film::alfred_class("FloorLamp");
    CHECK(film::classify_episode(look).mode != error_mode::language_processing_error);
    look.parsed_params->object_target = fridge;  // but a wrong object still is
    CHECK(film::classify_episode(look).mode == error_mode::language_processing_error);
  }
  // Without ground truth (tests splits) or without a parser, no language error can be decided.
  log.parsed_params->object_sliced = true;
  log.ground_truth_params.reset();
  CHECK(film::classify_episode(log).mode != error_mode::language_processing_error);
}

TEST_CASE("error modes: an empty subtask list is a language error", "[eval][error_modes]") {
  episode_log log;
  log.subtask_count = 0;
  CHECK(film::classify_episode(log).mode == error_mode::language_processing_error);
}

TEST_CASE("error modes: a target never located is goal object not found", "[eval][error_modes]") {
  auto log = base_log({step(1, fridge, action_kind::rotate_left), step(1, fridge, action_kind::move_ahead),
                       step(1, fridge, action_kind::move_ahead, false)});
  const auto d = film::classify_episode(log);
  CHECK(d.mode == error_mode::goal_object_not_found);
  CHECK_THAT(d.details, Contains("subtask 2/3") && Contains("Fridge") && Contains("step_limit"));
  // It still is when the earlier subtask's Apple was seen (the failing target is the Fridge).
  CHECK(log.decisions[2].target_in_view);
}

TEST_CASE("error modes: never located and enclosed is object in closed receptacle", "[eval][error_modes]") {
  episode_log log;
  log.subtask_count = 2;
  log.decisions = {step(0, apple, action_kind::rotate_left), step(0, apple, action_kind::move_ahead)};
  log.classes_in_closed_receptacles = {counter};
  CHECK(film::classify_episode(log).mode == error_mode::goal_object_not_found);  // another class is enclosed
  log.classes_in_closed_receptacles = {apple};
  CHECK(film::classify_episode(log).mode == error_mode::object_in_closed_receptacle);
  // Once located (seen on the map or in a frame), the closed receptacle no longer decides.
  log.decisions[1].target_on_map = true;
  CHECK(film::classify_episode(log).mode == error_mode::other);
}

TEST_CASE("error modes: located then failed interactions is interaction failure", "[eval][error_modes]") {
  auto log = base_log({step(1, fridge, action_kind::move_ahead, true, true),
                       step(1, fridge, action_kind::open_object, false, true, true, "Object not visible"),
                       step(1, fridge, action_kind::move_ahead, false, true)});
  log.end = episode_end::failure_limit;
  const auto d = film::classify_episode(log);
  CHECK(d.mode == error_mode::interaction_failure);
  CHECK_THAT(d.details, Contains("1 failed interaction") && Contains("OpenObject") && Contains("Object not visible"));
  // Failed interactions of an earlier, finished subtask do not count.
  auto earlier = base_log({step(1, fridge, action_kind::move_ahead, true, true)});
  earlier.decisions.insert(earlier.decisions.begin(), step(0, apple, action_kind::pickup_object, false, true, true));
  CHECK(film::classify_episode(earlier).mode == error_mode::other);
  // The threshold is configurable.
  film::error_mode_rules rules;
  rules.min_interaction_failures = 2;
  CHECK(film::classify_episode(log, rules).mode == error_mode::other);
}

TEST_CASE("error modes: interaction precedes collisions, collisions need the threshold", "[eval][error_modes]") {
  std::vector<decision_record> tail{step(1, fridge, action_kind::move_ahead, true, true)};
  for (int i = 0; i < 4; ++i) tail.push_back(step(1, fridge, action_kind::move_ahead, false, true));
  auto log = base_log(tail);
  CHECK(film::classify_episode(log).mode == error_mode::other);  // 4 < 5 collisions
  log.decisions.push_back(step(1, fridge, action_kind::move_ahead, false, true));
  const auto d = film::classify_episode(log);
  CHECK(d.mode == error_mode::collision);  // 5 collisions
  CHECK_THAT(d.details, Contains("5 blocked MoveAhead"));
  // A failed rotation or look is not a collision.
  auto turns = base_log({step(1, fridge, action_kind::move_ahead, true, true)});
  for (int i = 0; i < 6; ++i) turns.decisions.push_back(step(1, fridge, action_kind::rotate_left, false, true));
  CHECK(film::classify_episode(turns).mode == error_mode::other);
  // Add one failed interaction: it is the "earlier" error.
  log.decisions.push_back(step(1, fridge, action_kind::open_object, false, true, true));
  CHECK(film::classify_episode(log).mode == error_mode::interaction_failure);
  film::error_mode_rules rules;
  rules.min_collisions = 3;
  CHECK(film::classify_episode(base_log({step(1, fridge, action_kind::move_ahead, false, true),
                                         step(1, fridge, action_kind::move_ahead, false, true),
                                         step(1, fridge, action_kind::move_ahead, false, true)}),
                                rules)
            .mode == error_mode::collision);
}

TEST_CASE("error modes: located without failures is other", "[eval][error_modes]") {
  auto log = base_log({step(1, fridge, action_kind::move_ahead, true, true), step(1, fridge, action_kind::rotate_left, true, true)});
  log.end = episode_end::subtasks_done;
  const auto d = film::classify_episode(log);
  CHECK(d.mode == error_mode::other);
  CHECK_THAT(d.details, Contains("subtasks_done"));
}

TEST_CASE("error modes: a subtask index outside the list is rejected", "[eval][error_modes]") {
  auto log = base_log({step(7, fridge, action_kind::move_ahead)});
  CHECK_THROWS_WITH(film::classify_episode(log),
                    Contains("film::classify_episode(): decision 3 has subtask_index 7, expected < subtask_count 3"));
}

TEST_CASE("error modes: first goal found follows subtask 0", "[eval][error_modes]") {
  episode_log log;
  log.subtask_count = 3;
  CHECK_FALSE(film::first_goal_found(log));
  log.decisions = {step(0, apple, action_kind::rotate_left), step(0, apple, action_kind::move_ahead)};
  CHECK_FALSE(film::first_goal_found(log));
  log.decisions[1].target_in_view = true;
  CHECK(film::first_goal_found(log));
  log.decisions[1].target_in_view = false;
  log.decisions[0].target_on_map = true;
  CHECK(film::first_goal_found(log));
  log.decisions[0].target_on_map = false;
  log.decisions.push_back(step(1, fridge, action_kind::move_ahead));  // got past subtask 0
  CHECK(film::first_goal_found(log));
}

TEST_CASE("error modes: a right first reading given up for a wrong one is its target not found", "[eval][error_modes]") {
  // The agent began with the right reading (apple into the fridge), did not find the fridge, and
  // went on with a reading whose counter it found (agent_config::reparse_alternatives).
  auto log = base_log({step(1, counter, action_kind::move_ahead, true, true)});
  log.ground_truth_params = params(film::task_type::pick_and_place_simple, apple, fridge);
  log.parsed_params = params(film::task_type::pick_and_place_simple, apple, counter);
  log.first_reading_change = episode_log::reading_change{*log.ground_truth_params, fridge, 412};
  auto d = film::classify_episode(log);
  CHECK(d.mode == error_mode::goal_object_not_found);
  CHECK_THAT(d.details, Contains("the right reading's target Fridge was not on the map by decision 412") &&
                            Contains("parsed pick_and_place_simple(Apple, CounterTop"));
  log.classes_in_closed_receptacles = {fridge};  // the missing target was shut away
  CHECK(film::classify_episode(log).mode == error_mode::object_in_closed_receptacle);
  // A wrong first reading given up for another wrong one stays a language error …
  log.first_reading_change->first = params(film::task_type::pick_and_place_simple, apple, film::alfred_class("Drawer"));
  CHECK(film::classify_episode(log).mode == error_mode::language_processing_error);
  // … and a change to the right reading is judged as any right parse.
  log.parsed_params = log.ground_truth_params;
  CHECK(film::classify_episode(log).mode != error_mode::language_processing_error);
}
