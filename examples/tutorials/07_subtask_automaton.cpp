// Tutorial 07 — the subtask automaton (FILM_SPEC §5): it turns FILM's subtask list into primitive
// actions, one call per action, from the facts the agent gives it (is the target on the map, its mask
// in the frame, the planner's verdict). Here a tiny scripted world: each goal is two planner steps
// away, then the target fills the frame centre 1 m ahead; the first PutObject fails once.
// docs/tutorials/07_subtask_automaton.md shows the trace.
#include <film/language/templates.hpp>
#include <film/subtask.hpp>

#include <cstdio>
#include <string>

int main() {
  film::parsed_instruction p;
  p.type = film::task_type::pick_and_place_simple;
  p.object_target = film::alfred_class("Apple");
  p.parent_target = film::alfred_class("Fridge");
  film::subtask_automaton a;            // FILM's limits: 1000 steps, 10 failures
  a.reset(film::expand(p), /*setup steps already taken=*/1);

  int steps_to_goal = 2;
  bool put_failed_once = false;
  std::printf("%4s %3s %-22s %-14s %s\n", "step", "sub", "reason", "action", "outcome");
  while (a.status() == film::episode_status::running) {
    // 1. Facts about the current subtask's target (the agent computes them from its map and frame).
    film::decision_facts f;
    f.target_on_map = true;
    const bool arrived = steps_to_goal == 0;
    if (arrived) f.target = film::mask_stats{2500, 150.0, 1.0};  // pixels, mean column (of 300), min depth m
    if (a.needs_plan(f)) f.plan = arrived ? film::planner_advice::reached_target : film::planner_advice::move_ahead;

    // 2. The next primitive, and why.
    const film::automaton_step s = a.next(f);
    if (s.reason == film::decision_reason::navigate && steps_to_goal > 0) --steps_to_goal;

    // 3. Execute it (scripted) and report the outcome: env flag, frame changed, a step happened.
    bool ok = true;
    if (s.act.kind == film::action_kind::put_object && !put_failed_once) {
      ok = false;
      put_failed_once = true;
    }
    const film::outcome_report rep = a.observe({ok, ok, true});
    std::string note = ok ? "ok" : "failed";
    if (rep.completed_subtask) note += ", subtask " + std::to_string(*rep.completed_subtask) + " done";
    if (rep.goal_changed) {
      note += ", next goal";
      steps_to_goal = 2;
    }
    std::printf("%4zu %3zu %-22s %-14s %s\n", a.state().steps_taken, s.subtask_index,
                std::string(film::to_string(s.reason)).c_str(), s.act.label().c_str(), note.c_str());
  }
  std::printf("status %s after %zu steps, %zu failures\n", std::string(film::to_string(a.status())).c_str(),
              a.state().steps_taken, a.state().failures);
  return a.status() == film::episode_status::completed ? 0 : 1;
}
