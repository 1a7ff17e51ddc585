/// @file
/// Running one episode: any film::Environment with any agent (run_episode), and a film::sim episode
/// measured as ALFRED measures it (evaluate_sim_episode: goal conditions, SR/GC/PLW inputs, the
/// error mode of FILM's Table 3).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include <film/agent/agent.hpp>
#include <film/concepts/check.hpp>
#include <film/config.hpp>
#include <film/core/action.hpp>
#include <film/core/task.hpp>
#include <film/eval/error_modes.hpp>
#include <film/eval/metrics.hpp>
#include <film/sim/scene.hpp>
#include <film/sim/simulator.hpp>

FILM_BEGIN_NAMESPACE

/// What run_episode() observed.
struct episode_trace {
  std::size_t steps = 0;          ///< simulator steps (including FILM's setup LookDown_15)
  std::size_t env_failures = 0;   ///< steps the environment reported as failed
  episode_status status = episode_status::running;  ///< the agent's final status
  bool env_done = false;          ///< the environment ended the episode
};

/// Options of run_episode().
struct run_options {
  /// FILM's episode setup (FILM_SPEC §5.9): after the teleport to horizon 30 it looks down 15° so the
  /// agent starts at its navigation horizon 45. Set false for environments that start at 45.
  bool setup_look_down = true;
  std::size_t max_steps = 1000;   ///< hard cap on simulator steps (the automaton's own limit applies too)
  /// Called before each of the agent's actions is sent, with the action's index in the episode
  /// (0 = the first action after the setup look, as in agent::log()), the observation the agent
  /// chose it on, and the action (an interaction with its mask). For pictures and debugging
  /// (`film_eval --frames`); empty = not called. It must not keep the observation's reference.
  std::function<void(std::size_t index, const observation& seen, const action& act)> before_step;
};

/// Runs one episode of `a` in `env`: reset, FILM's setup look, then act/step/observe until the agent
/// is done or the environment ends the episode.
/// @param goal_text the goal sentence, @param known ground-truth parameters ("gt language") or nullopt.
/// @param seed the agent's seed for this episode.
/// @param steps the step-by-step instructions given to the agent's parser (agent::begin_episode()).
template <class E, class Agent>
  requires(check_environment<E>())
episode_trace run_episode(E& env, Agent& a, std::string_view goal_text, std::optional<parsed_instruction> known,
                          std::uint64_t seed, const run_options& opt = {}, std::span<const std::string> steps = {}) {
  episode_trace t;
  observation first = env.reset();
  if (opt.setup_look_down) {
    step_result setup = env.step(action::look_down(15));
    ++t.steps;
    if (!setup.success) ++t.env_failures;
    first = std::move(setup.obs);
  }
  a.begin_episode(first, goal_text, std::move(known), seed, steps);
  step_result r;
  const observation* seen = &first;  // the frame the next action is chosen on (opt.before_step)
  for (std::size_t index = 0; !a.done() && t.steps < opt.max_steps; ++index) {
    const action act = a.act();
    if (act.kind == action_kind::stop) break;
    if (opt.before_step) opt.before_step(index, *seen, act);
    r = env.step(act);
    seen = &r.obs;
    ++t.steps;
    if (!r.success) ++t.env_failures;
    a.observe(r);
    if (r.done) {
      t.env_done = true;
      break;
    }
  }
  t.status = a.automaton().status();
  return t;
}

/// Options of evaluate_sim_episode().
struct sim_episode_options {
  bool ground_truth_language = true;  ///< give the agent the episode's pddl parameters (else: its parser)
  bool step_instructions = false;     ///< give the parser the goal's step-by-step instructions too (goal_spec::steps)
  run_options run;                    ///< episode loop options
  sim::simulator_options simulator;   ///< the simulator's options
  error_mode_rules rules;             ///< error-mode thresholds
};

/// The ground-truth task parameters of a film::sim episode's goal, as a parsed instruction
/// ("gt language").
[[nodiscard]] inline parsed_instruction instruction_of(const sim::goal_spec& g) {
  parsed_instruction p;
  p.type = g.type;
  p.object_target = g.object_target;
  p.parent_target = g.parent_target;
  p.mrecep_target = g.mrecep_target;
  p.toggle_target = g.toggle_target;
  p.object_sliced = g.object_sliced;
  return p;
}

namespace detail {

/// Classes of which every active instance lies (directly or through its parents) inside a closed
/// openable receptacle (FILM's "object in closed receptacle" error mode).
inline std::vector<class_id> classes_hidden_in_closed(const sim::scene& s, const subtask_list& subtasks) {
  std::vector<class_id> out;
  for (const auto& st : subtasks) {
    if (std::find(out.begin(), out.end(), st.object) != out.end()) continue;
    bool any = false, all_hidden = true;
    for (const auto& o : s.objects) {
      if (!o.active || o.cls != st.object) continue;
      any = true;
      bool hidden = false;
      for (std::int32_t p = o.parent; p >= 0; p = s.objects[static_cast<std::size_t>(p)].parent) {
        const auto& r = s.objects[static_cast<std::size_t>(p)];
        if (r.openable && !r.is_open) {
          hidden = true;
          break;
        }
      }
      all_hidden = all_hidden && hidden;
    }
    if (any && all_hidden) out.push_back(st.object);
  }
  return out;
}
}  // namespace detail

/// Runs `a` on a film::sim episode and measures it as ALFRED does (FILM_SPEC §6.5–6.6): goal
/// conditions of the final state, steps T, expert length L*, and the error mode (FILM's Table 3).
/// @param start the episode's scene (with its goal), @param a the agent (reused across episodes).
template <class Agent>
episode_result evaluate_sim_episode(const sim::scene& start, Agent& a, std::uint64_t seed,
                                    const sim_episode_options& opt = {}) {
  sim::simulator env(start, opt.simulator);
  const auto gt = instruction_of(start.goal);
  const episode_trace t =
      run_episode(env, a, start.goal.sentence, opt.ground_truth_language ? std::optional(gt) : std::nullopt, seed, opt.run,
                  opt.step_instructions ? std::span<const std::string>(start.goal.steps) : std::span<const std::string>{});
  const sim::goal_status g = env.goals();
  episode_result r;
  r.id = start.goal.task_id.empty() ? start.name : start.goal.task_id;
  r.type = start.goal.type;
  r.satisfied = static_cast<std::uint32_t>(g.satisfied);
  r.total = static_cast<std::uint32_t>(std::max<std::size_t>(1, g.total));
  r.success = g.success();
  r.steps = static_cast<std::uint32_t>(t.steps);
  r.expert_length = static_cast<std::uint32_t>(start.goal.expert_length);
  r.failures = static_cast<std::uint32_t>(t.env_failures);
  r.seed = seed;

  episode_log log;
  log.decisions = a.decision_records();
  log.subtask_count = static_cast<std::uint32_t>(a.automaton().subtasks().size());
  switch (t.status) {
    case episode_status::completed: log.end = episode_end::subtasks_done; break;
    case episode_status::step_limit: log.end = episode_end::step_limit; break;
    case episode_status::failure_limit: log.end = episode_end::failure_limit; break;
    default: log.end = episode_end::stopped; break;
  }
  log.success = r.success;
  log.ground_truth_params = gt;
  if (a.used_parser()) log.parsed_params = a.instruction();
  subtask_list targets = a.automaton().subtasks();
  if constexpr (requires { a.reparses(); }) {  // agent_config::reparse_alternatives
    if (a.used_parser() && !a.reparses().empty()) {
      const reparse_record& c = a.reparses().front();
      log.first_reading_change = episode_log::reading_change{c.from, c.missing, c.decision};
      targets.push_back({c.missing});  // is the missing target hidden in a closed receptacle?
    }
  }
  log.classes_in_closed_receptacles = detail::classes_hidden_in_closed(env.state(), targets);
  const error_diagnosis d = classify_episode(log, opt.rules);
  r.mode = d.mode;
  r.details = d.details;
  if (const auto f = a.first_goal_found_decision()) r.extra["first_goal_found_decision"] = static_cast<double>(*f);
  r.extra["first_goal_found"] = first_goal_found(log) ? 1.0 : 0.0;  // the paper's "% 1st Goal Found" (Tables 5-6)
  r.extra["decisions"] = static_cast<double>(a.automaton().state().decisions);
  if constexpr (requires { a.reparses(); }) {  // agent_config::reparse_alternatives: only when it changed the reading
    if (!a.reparses().empty()) {
      r.extra["reparses"] = static_cast<double>(a.reparses().size());
      r.extra["first_reparse_decision"] = static_cast<double>(a.reparses().front().decision);
    }
  }
  return r;
}

FILM_END_NAMESPACE
