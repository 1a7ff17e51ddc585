/// @file
/// The error modes of the FILM paper's Table 3 (Min et al., ICLR 2022, §5.2 and Appendix A.6), the
/// per-decision episode log the agent fills, and the classifier that assigns every failed episode to
/// exactly one mode.
///
/// The paper classifies a failed episode by the error that occurs "earliest" in the pipeline:
/// language processing, then locating the goal object (not found / inside a closed receptacle), then
/// interaction, then navigation (collisions), and everything else is "others". classify_episode()
/// implements exactly that precedence over plain data, so any agent (not only film's) can be analysed.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <film/config.hpp>
#include <film/core/action.hpp>
#include <film/core/errors.hpp>
#include <film/core/task.hpp>
#include <film/core/vocabulary.hpp>
#include <film/language/templates.hpp>

FILM_BEGIN_NAMESPACE

/// Why an episode failed: the six modes of the FILM paper's Table 3, plus `success`.
/// Enumerators are in the paper's table order; precedence is documented at classify_episode().
enum class error_mode : std::uint8_t {
  success,                      ///< the episode succeeded (no error)
  goal_object_not_found,        ///< (1) the failing subtask's target was never located
  interaction_failure,          ///< (3) the target was located but an interaction on it failed
  collision,                    ///< (4) navigation failed: repeated blocked MoveAheads
  object_in_closed_receptacle,  ///< (2) never located because it lies inside a closed receptacle
  language_processing_error,    ///< (5) the instruction was parsed into the wrong task/arguments
  other,                        ///< (6) loops, mixed failures, wrong success detection, …
};

/// Number of error_mode values (7, including `success`).
inline constexpr std::size_t error_mode_count = 7;

/// All error modes in enumeration order (`success` first, then the paper's Table 3 order).
inline constexpr std::array<error_mode, error_mode_count> all_error_modes{
    error_mode::success,         error_mode::goal_object_not_found,       error_mode::interaction_failure,
    error_mode::collision,       error_mode::object_in_closed_receptacle, error_mode::language_processing_error,
    error_mode::other};

namespace detail {
inline constexpr std::array<std::string_view, error_mode_count> error_mode_names{
    "success",   "goal_object_not_found",       "interaction_failure",      "collision",
    "object_in_closed_receptacle", "language_processing_error", "other"};
inline constexpr std::array<std::string_view, error_mode_count> error_mode_titles{
    "Success",    "Goal object not found",       "Interaction failures",     "Collisions",
    "Object in closed receptacle", "Language processing error", "Others"};
}  // namespace detail

/// Machine name of an error mode, e.g. "goal_object_not_found" (the key used in JSON reports).
[[nodiscard]] constexpr std::string_view to_string(error_mode m) noexcept {
  return detail::error_mode_names[static_cast<std::size_t>(m)];
}
/// The paper's row title of an error mode, e.g. "Goal object not found" (Table 3).
[[nodiscard]] constexpr std::string_view error_mode_title(error_mode m) noexcept {
  return detail::error_mode_titles[static_cast<std::size_t>(m)];
}
/// The error mode named `name` (machine name), or nullopt.
[[nodiscard]] constexpr std::optional<error_mode> find_error_mode(std::string_view name) noexcept {
  for (std::size_t i = 0; i < error_mode_count; ++i)
    if (detail::error_mode_names[i] == name) return all_error_modes[i];
  return std::nullopt;
}
/// The error mode named `name`. @throws std::out_of_range naming the unknown string.
[[nodiscard]] inline error_mode parse_error_mode(std::string_view name) {
  if (const auto m = find_error_mode(name)) return *m;
  detail::raise<std::out_of_range>("film::parse_error_mode(): unknown error mode '", name, "'");
}

/// How an episode ended (FILM_SPEC §5.9).
enum class episode_end : std::uint8_t {
  subtasks_done,  ///< the agent believes its last subtask succeeded (FILM's normal end)
  step_limit,     ///< steps_taken reached the episode length limit (1000)
  failure_limit,  ///< the failure counter reached max_fails (10)
  stopped,        ///< the agent stopped for another reason (e.g. no valid plan, explicit stop)
};

/// Machine name of an episode_end, e.g. "failure_limit".
[[nodiscard]] constexpr std::string_view to_string(episode_end e) noexcept {
  constexpr std::array<std::string_view, 4> names{"subtasks_done", "step_limit", "failure_limit", "stopped"};
  return names[static_cast<std::size_t>(e)];
}

/// What the agent records at one decision (one call of its decide/act step). Plain data: the agent
/// appends one entry per decision; nothing here is computed by the library.
struct decision_record {
  std::uint32_t subtask_index = 0;     ///< index of the current subtask in the agent's subtask list
  class_id target = no_class;          ///< the current subtask's target class (ALFRED vocabulary)
  bool target_on_map = false;          ///< the target's category has at least one cell on the semantic map
  bool target_in_view = false;         ///< the target class appears in this decision's segmentation
  action_kind action = action_kind::stop;  ///< the action sent (for macros: the last simulator action)
  bool action_success = true;          ///< the simulator's success flag for that action (lastActionSuccess)
  std::string error_text;              ///< the simulator's error message when `!action_success` (ALFRED text)
  friend bool operator==(const decision_record&, const decision_record&) = default;
};

/// Everything classify_episode() needs about one episode: the agent's per-decision log and the
/// ground-truth facts only the environment knows.
struct episode_log {
  std::vector<decision_record> decisions;  ///< one entry per decision, in order
  std::uint32_t subtask_count = 0;         ///< length of the agent's subtask list (0 = the parse gave nothing)
  episode_end end = episode_end::stopped;  ///< how the episode ended
  bool success = false;                    ///< the environment's goal test (satisfied == total)

  /// Ground-truth task parameters (ALFRED's pddl_params), when known (train/valid episodes).
  std::optional<parsed_instruction> ground_truth_params;
  /// The parameters the agent's instruction parser produced (absent = the agent used ground truth);
  /// after a change of reading, the last reading the agent followed.
  std::optional<parsed_instruction> parsed_params;
  /// When the agent changed its reading of the instruction (agent_config::reparse_alternatives): its
  /// first reading, the target of that reading it had not found, and the decision of the change.
  struct reading_change {
    parsed_instruction first;     ///< the reading the episode began with
    class_id missing = no_class;  ///< its target that was not on the map
    std::size_t decision = 0;     ///< the agent's decision counter at the change
  };
  /// The first change of reading, if there was one.
  std::optional<reading_change> first_reading_change;

  /// Ground truth from the environment at the end of the episode: the classes of which every
  /// instance lies inside a closed receptacle (e.g. all Apples in a closed Fridge). Only the classes
  /// that were subtask targets need to be listed.
  std::vector<class_id> classes_in_closed_receptacles;
};

/// Thresholds of classify_episode(). Defaults are film's documented choices (the paper gives none).
struct error_mode_rules {
  /// Blocked MoveAheads during the failing subtask from which the failure counts as a collision
  /// failure. FILM's planner marks a blocked cell and replans, so a bump or two is routine; five
  /// on one subtask means navigation itself failed (half of ALFRED's 10-failure budget).
  std::uint32_t min_collisions = 5;
  /// Failed interactions during the failing subtask from which it counts as an interaction failure.
  std::uint32_t min_interaction_failures = 1;
};

/// The outcome of classify_episode(): the mode and a one-line human-readable reason.
struct error_diagnosis {
  error_mode mode = error_mode::other;  ///< the assigned mode
  std::string details;                  ///< e.g. "subtask 2/5 (PutObject Fridge): 3 failed interactions, last 'Object not visible'"
};

/// Compares the fields of two task parameter sets that define the task (type, the four targets and
/// `object_sliced`; the parser's confidence is ignored).
[[nodiscard]] constexpr bool same_task_params(const parsed_instruction& a, const parsed_instruction& b) noexcept {
  return a.type == b.type && a.object_target == b.object_target && a.parent_target == b.parent_target &&
         a.mrecep_target == b.mrecep_target && a.toggle_target == b.toggle_target &&
         a.object_sliced == b.object_sliced;
}

/// True when two parameter sets give FILM's agent the same task: same_task_params() after FILM's
/// aliases, i.e. parent Sink/Bathtub read as SinkBasin/BathtubBasin (normalize_instruction()) and
/// DeskLamp read as FloorLamp (FILM's look_at_obj_in_light template toggles FloorLamp, DeskLamp
/// aliased to it, FILM_SPEC §4.3). A parse that differs from the ground truth only there makes the
/// agent act exactly as with the ground truth, so it is no language error.
[[nodiscard]] constexpr bool same_task_for_film(const parsed_instruction& a, const parsed_instruction& b) noexcept {
  const auto as_film_reads = [](parsed_instruction p) {
    p = normalize_instruction(p);
    if (p.toggle_target == template_classes::desk_lamp) p.toggle_target = template_classes::floor_lamp;
    return p;
  };
  return same_task_params(as_film_reads(a), as_film_reads(b));
}

namespace detail {
inline std::string class_label(class_id c) {
  if (c >= 0 && static_cast<std::size_t>(c) < alfred_class_count) return std::string(alfred_class_name(c));
  return c == no_class ? std::string("none") : "class " + std::to_string(c);
}
}  // namespace detail

/// True when the episode's first goal object was found: a decision of subtask 0 had its target on
/// the map or in view, or the agent got past subtask 0. This is the FILM paper's "% 1st Goal Found"
/// (Tables 5–6), its proxy for how well the search policy finds the first, usually small, object.
/// Complexity O(decisions). Thread-safe (pure function).
[[nodiscard]] inline bool first_goal_found(const episode_log& log) noexcept {
  for (const decision_record& d : log.decisions)
    if (d.subtask_index > 0 || d.target_on_map || d.target_in_view) return true;
  return false;
}

/// Assigns an episode to one error mode of the FILM paper's Table 3.
///
/// Let F, the *failing subtask*, be the subtask of the last decision (`decisions.back().subtask_index`)
/// and X its target class. Over the decisions whose target is X: *located* ⇔ some decision had
/// `target_on_map` or `target_in_view`; *failed interactions* = decisions with an interaction action
/// and `!action_success` during F; *collisions* = decisions with MoveAhead and `!action_success`
/// during F. The first rule that applies wins (the paper's "earlier error" order, Appendix A.6):
///  1. `success` → error_mode::success.
///  2. both parameter sets are present and differ as FILM reads them (same_task_for_film()) →
///     language_processing_error, unless the agent began with a right reading and gave it up
///     (`first_reading_change`): then its missing target was not found — it is in
///     `classes_in_closed_receptacles` → object_in_closed_receptacle, else goal_object_not_found;
///     also language_processing_error when `subtask_count == 0` or the log is empty (nothing was
///     attempted).
///  3. X was never located: X ∈ `classes_in_closed_receptacles` → object_in_closed_receptacle,
///     else goal_object_not_found.
///  4. failed interactions ≥ `rules.min_interaction_failures` → interaction_failure.
///  5. collisions ≥ `rules.min_collisions` → collision.
///  6. otherwise → other (loops, step limit with nothing failing, a mixture of failures, or the agent
///     believed it had finished when the goal test disagreed).
///
/// @param log the episode's log and ground-truth facts. @param rules thresholds of rules 4 and 5.
/// @return the mode and a one-line reason naming the subtask, the target and the counts.
/// @throws std::invalid_argument when a decision's subtask index is ≥ `subtask_count`.
/// Complexity O(decisions). Thread-safe (pure function).
[[nodiscard]] inline error_diagnosis classify_episode(const episode_log& log, const error_mode_rules& rules = {}) {
  for (std::size_t i = 0; i < log.decisions.size(); ++i)
    detail::require(log.decisions[i].subtask_index < log.subtask_count, "film::classify_episode(): decision ", i,
                    " has subtask_index ", log.decisions[i].subtask_index, ", expected < subtask_count ",
                    log.subtask_count);
  if (log.success) return {error_mode::success, "goal conditions satisfied"};

  const std::string ended = std::string(" (ended: ") + std::string(to_string(log.end)) + ")";
  if (log.ground_truth_params && log.parsed_params && !same_task_for_film(*log.ground_truth_params, *log.parsed_params)) {
    const auto& g = *log.ground_truth_params;
    const auto& p = *log.parsed_params;
    std::string d = "parsed ";
    d += to_string(p.type);
    d += "(" + detail::class_label(p.object_target) + (p.object_sliced ? " sliced" : "") + ", " +
         detail::class_label(p.parent_target) + ", " + detail::class_label(p.mrecep_target) + ", " +
         detail::class_label(p.toggle_target) + ")";
    d += ", ground truth ";
    d += to_string(g.type);
    d += "(" + detail::class_label(g.object_target) + (g.object_sliced ? " sliced" : "") + ", " +
         detail::class_label(g.parent_target) + ", " + detail::class_label(g.mrecep_target) + ", " +
         detail::class_label(g.toggle_target) + ")";
    if (const auto& c = log.first_reading_change; c && same_task_for_film(c->first, g)) {
      const bool hidden = std::find(log.classes_in_closed_receptacles.begin(), log.classes_in_closed_receptacles.end(),
                                    c->missing) != log.classes_in_closed_receptacles.end();
      return {hidden ? error_mode::object_in_closed_receptacle : error_mode::goal_object_not_found,
              "the right reading's target " + detail::class_label(c->missing) + " was not on the map by decision " +
                  std::to_string(c->decision) + "; the agent went on with another reading: " + d + ended};
    }
    return {error_mode::language_processing_error, d + ended};
  }
  if (log.subtask_count == 0 || log.decisions.empty())
    return {error_mode::language_processing_error,
            log.subtask_count == 0 ? "no subtasks" + ended : "no decisions" + ended};

  const decision_record& last = log.decisions.back();
  const std::uint32_t f = last.subtask_index;
  const class_id x = last.target;
  bool located = false;
  std::uint32_t failed_interactions = 0;
  std::uint32_t collisions = 0;
  const decision_record* last_failed_interaction = nullptr;
  for (const decision_record& d : log.decisions) {
    if (d.target == x && (d.target_on_map || d.target_in_view)) located = true;
    if (d.subtask_index != f || d.action_success) continue;
    if (is_interaction(d.action)) {
      ++failed_interactions;
      last_failed_interaction = &d;
    } else if (d.action == action_kind::move_ahead) {
      ++collisions;
    }
  }
  const std::string where = "subtask " + std::to_string(f + 1) + "/" + std::to_string(log.subtask_count) + " (" +
                            std::string(to_string(last.action)) + ", target " + detail::class_label(x) + ")";
  if (!located) {
    const bool enclosed = std::find(log.classes_in_closed_receptacles.begin(), log.classes_in_closed_receptacles.end(),
                                    x) != log.classes_in_closed_receptacles.end();
    return {enclosed ? error_mode::object_in_closed_receptacle : error_mode::goal_object_not_found,
            where + (enclosed ? ": target never located, inside a closed receptacle" : ": target never located") + ended};
  }
  if (failed_interactions >= rules.min_interaction_failures && failed_interactions > 0) {
    std::string d = where + ": " + std::to_string(failed_interactions) + " failed interaction(s), last " +
                    std::string(to_string(last_failed_interaction->action));
    if (!last_failed_interaction->error_text.empty()) d += " '" + last_failed_interaction->error_text + "'";
    return {error_mode::interaction_failure, d + ended};
  }
  if (collisions >= rules.min_collisions && collisions > 0)
    return {error_mode::collision, where + ": " + std::to_string(collisions) + " blocked MoveAhead(s)" + ended};
  return {error_mode::other, where + ": located, " + std::to_string(failed_interactions) + " failed interaction(s), " +
                                 std::to_string(collisions) + " collision(s)" + ended};
}

FILM_END_NAMESPACE
