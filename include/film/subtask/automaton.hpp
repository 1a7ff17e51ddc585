/// @file
/// FILM's deterministic policy as a pure state machine: the subtask automaton (FILM_SPEC §5; Min et
/// al., "FILM: Following Instructions in Language with Modular Methods", ICLR 2022, §4.4 and A.5).
///
/// The automaton walks an episode's subtask list (film/language/templates.hpp) and decides, one
/// primitive action at a time, what the agent does next: follow the planner, approach a found
/// target (side step, move behind, rotate back, look around), look down/up/left at a search goal, or
/// interact. It sees the world only through plain facts (is the target on the map, its mask
/// statistics in the frame, whether the cells ahead are free, the planner's verdict) and the outcome
/// of each action (environment flag, frame change). It owns no map, no planner and no image: it
/// emits requests ("delete the nearest goal region", "the goal changed") for the agent to apply.
///
/// One call cycle per primitive action:
/// ```
/// film::subtask_automaton a;                       // FILM's defaults
/// a.reset(film::expand(instruction));              // once per episode
/// while (a.status() == film::episode_status::running) {
///   film::decision_facts f;                        // about a.target_class() in the current frame
///   f.target_on_map = ...; f.target = film::compute_mask_stats(mask, depth); f.ahead_free = ...;
///   if (a.needs_plan(f)) f.plan = planner_verdict();   // only when navigating
///   const film::automaton_step s = a.next(f);      // s.act (+ the mask of s.target for interactions)
///   const auto r = env.step(with_mask(s));
///   const film::outcome_report rep = a.observe({r.success, film::frame_change_success(prev, now, ws)});
///   if (rep.delete_nearest_goal_region) map.delete_nearest_region(a.target_class());
///   if (rep.goal_changed) { /* reset the goal's deletion mask, wall goal, dilation */ }
/// }
/// ```
/// Differences from FILM's code, all deliberate: the step and failure limits are checked after
/// every primitive action (FILM checks after each decision and can overshoot inside a macro), so the
/// automaton never emits more than `max_steps` actions; and the approach after a failed interaction
/// uses the current frame's mask (FILM reuses the mask computed before the interaction).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <film/config.hpp>
#include <film/core/action.hpp>
#include <film/core/errors.hpp>
#include <film/core/vocabulary.hpp>
#include <film/language/task.hpp>
#include <film/language/templates.hpp>
#include <film/subtask/behaviours.hpp>
#include <film/subtask/detail/program.hpp>

FILM_BEGIN_NAMESPACE

/// Where the automaton takes "the last action succeeded" from (FILM_SPEC §5.6).
enum class success_source : std::uint8_t {
  frame_change,  ///< FILM's `approx_last_action_success`: the frame changed (frame_change_success())
  environment,   ///< the environment's own flag (ALFRED's lastActionSuccess)
};

/// The planner's verdict for one navigation decision (FILM_SPEC §2.6).
enum class planner_advice : std::uint8_t {
  move_ahead,           ///< MoveAhead_25 toward the short-term goal
  rotate_left,          ///< RotateLeft_90
  rotate_right,         ///< RotateRight_90
  reached_target,       ///< stop at a real, found goal object: the approach starts
  reached_search_goal,  ///< stop at a search goal or a wall goal: look down/up/left, then rotate
};

/// Why the automaton emitted an action.
enum class decision_reason : std::uint8_t {
  navigate,              ///< the planner's action (§2.6)
  look_down_up_left,     ///< LookDownUpLeft at a search goal (§5.5)
  search_goal_rotate,    ///< at a search goal with the LookDownUpLeft quota spent: RotateLeft_90 (§2.6)
  side_step,             ///< SideStep toward an off-centre visible target (§5.1 c, §5.5)
  centred_wait,          ///< target visible and centred (or opposite without direction): no-op LookUp_0 (§5.1 c)
  move_behind,           ///< after a failed Open/Close: back up 25 cm (§5.1 a, §5.5)
  rotate_back,           ///< after a failed side step: rotate toward its direction (§5.1 b)
  move_until_visible,    ///< target not visible: look around (§5.1 d, §5.5)
  approach_seen_target,  ///< target in view but too far: MoveAhead toward it (not in FILM, automaton_config)
  look_down_at_target,   ///< target at the bottom of the frame before an interaction: LookDown (not in FILM, automaton_config)
  interact,              ///< the execute flag was set: the current subtask's interaction (§5.1 step 4)
  consecutive_interact,  ///< the next subtask right after the previous one, without navigating (§4.4)
  consecutive_retry,     ///< a failed consecutive PickupObject retried with the put mask (§4.4)
  goal_reset,            ///< after a subtask change: back to the navigation horizon (§5.5 goal change)
  episode_over,          ///< completed or a limit reached: the stop token (no simulator step)
};

/// Number of decision reasons.
inline constexpr std::size_t decision_reason_count = 15;

/// A short name of a decision reason, e.g. "move_until_visible".
[[nodiscard]] constexpr std::string_view to_string(decision_reason r) noexcept {
  constexpr std::array<std::string_view, decision_reason_count> names{
      "navigate",         "look_down_up_left",  "search_goal_rotate",   "side_step",         "centred_wait",
      "move_behind",      "rotate_back",        "move_until_visible",   "approach_seen_target", "look_down_at_target",
      "interact",         "consecutive_interact", "consecutive_retry",  "goal_reset",        "episode_over"};
  return names[static_cast<std::size_t>(r)];
}

/// Where an episode stands (FILM_SPEC §5.9).
enum class episode_status : std::uint8_t {
  running,        ///< still acting
  completed,      ///< the last subtask succeeded
  step_limit,     ///< `max_steps` simulator steps taken
  failure_limit,  ///< `max_failures` failed actions
  idle,           ///< no episode: reset() has not been called
};

/// A short name of an episode status, e.g. "step_limit".
[[nodiscard]] constexpr std::string_view to_string(episode_status s) noexcept {
  constexpr std::array<std::string_view, 5> names{"running", "completed", "step_limit", "failure_limit", "idle"};
  return names[static_cast<std::size_t>(s)];
}

/// The automaton's parameters, with FILM's published values (FILM_SPEC Table 0, §5).
struct automaton_config {
  std::size_t max_steps = 1000;        ///< episode step budget (README runs; `arguments.py` default is 500), §5.9
  std::size_t max_failures = 10;       ///< failed actions that end the episode, §5.9
  success_source success = success_source::frame_change;  ///< source of "the action succeeded", §5.6
  double visibility_distance_m = 1.5;  ///< `stricter_visibility`: max min-depth over the mask, metres, §5.2
  double centre_min_col_px = 65.0;     ///< centred ⇔ mean mask column ≥ this, px (300-px frame), §5.2
  double centre_max_col_px = 235.0;    ///< … and ≤ this, px, §5.2
  double side_step_left_max_col_px = 100.0;   ///< mean column ≤ this → side step left, px, §5.1 c
  double side_step_right_min_col_px = 200.0;  ///< mean column > this → side step right, px, §5.1 c
  int navigation_horizon_deg = 45;     ///< horizon for navigation and interaction, degrees (down > 0), §5.7
  int look_around_horizon_deg = 0;     ///< horizon of the look-around (MoveUntilVisible, LookDownUpLeft B), §5.5
  int horizon_tolerance_deg = 5;       ///< "≈" for horizons, degrees, §5.5 and §5.7
  int look_step_deg = 15;              ///< one look action, degrees (ALFRED's AGENT_HORIZON_ADJ)
  bool clamp_looks = true;             ///< LookUp at ≈min / LookDown at ≈max becomes a 0° no-op, §5.7
  int min_horizon_deg = 0;             ///< lowest horizon FILM looks to (straight ahead), degrees
  int max_horizon_deg = 90;            ///< highest horizon (straight down), degrees
  double start_horizon_deg = 45.0;     ///< tracked horizon at episode start (teleport 30 + setup LookDown_15), §5.7
  std::size_t look_down_up_left_quota = 4;    ///< LookDownUpLeft routines per search goal, §2.6
  std::size_t look_around_decisions = 12;     ///< consecutive MoveUntilVisible decisions that exhaust a cycle, §5.5
  std::size_t move_until_visible_period = 8;  ///< MoveUntilVisible counter modulus; the second half also looks at 0°, §5.5
  bool release_after_look_around = true;      ///< `delete_from_map_after_move_until_visible`: release stop and delete the region, §1.11
  bool delete_lamp_while_cycling = true;      ///< also delete at every look-around decision for (FloorLamp, ToggleObjectOn), §1.11
  bool check_space_before_side_step = true;   ///< `check_before_sidestep`: move only if the cells ahead are free, §5.5
  bool opposite_side_step = true;             ///< step the opposite way after L,R,L / R,L,R, §5.1 c
  bool rotate_after_failed_side_step = true;  ///< §5.1 b
  bool use_caution_pointers = true;           ///< caution subtasks need stop + centred, §4.3 and §5.1
  bool consecutive_interactions = true;       ///< FILM_SPEC §4.4
  bool retry_pickup_with_put_mask = true;     ///< a failed consecutive PickupObject is retried once with the put mask, §4.4
  /// Not in FILM (0 = off, FILM's rule): after this many consecutive failed side steps for the
  /// current subtask, the execute flag at the end of the next failed side step is evaluated without
  /// the centring requirement (as after an "opposite" side step, §5.1 c). With both sides blocked,
  /// FILM's approach repeats side step → fail → rotate back → side step the other way until the step
  /// limit: the rotate-back decision pushes no side-step entry, so the L,R,L rule never fires.
  std::size_t waive_centring_after_failed_side_steps = 0;
  /// Not in FILM (0 = off, FILM's rule). During the approach, when the target is in view and
  /// centred (§5.2) but farther than the visibility distance, and the two cells ahead are free
  /// (decision_facts::ahead_free), MoveAhead_25 toward it instead of a MoveUntilVisible step, at most
  /// this many times per subtask. FILM's planner stops at the dilated goal (§2.7), which for a
  /// receptacle its obstacle dilation hides (a side table between a bed and a wall) can be 2 m from
  /// it: the look-around there sees the target out of reach, deletes its region (§1.11), and after a
  /// few such visits the target is gone from the map for the rest of the episode. A blocked move
  /// ends the subtask's approach moves.
  std::size_t approach_seen_target_moves = 0;
  /// Not in FILM (0 = off, FILM's rule). When the execute flag is set and the target's mask lies in
  /// the bottom of the frame (mean row ≥ `low_target_min_row_px`), LookDown by `look_step_deg`
  /// first — never below `navigation_horizon_deg`, at most this many times per subtask — and
  /// evaluate the flag again. FILM's look-around (MoveUntilVisible) leaves the camera level where a
  /// low receptacle came into view at the frame's bottom edge; opened from there, what the agent puts
  /// into it lands below the frame, and the Pickup after heating finds no mask.
  std::size_t low_target_looks = 0;
  double low_target_min_row_px = 225.0;  ///< "bottom of the frame": mean mask row ≥ this, px (300-px frame)
};

/// What the agent knows at a decision, about the current goal class (target_class()) in the
/// current frame. Each call of next() gets fresh facts.
struct decision_facts {
  bool target_on_map = false;   ///< the goal class has a (non-deleted) region on the semantic map ("goal spotted")
  mask_stats target;            ///< the goal class's mask in the current frame (compute_mask_stats())
  bool ahead_free = true;       ///< the two cells ahead of the agent are traversable (5 and 10 cm), §5.5 SideStep
  std::optional<planner_advice> plan;  ///< the planner's verdict; required when needs_plan() is true
};

/// The outcome of the last action the automaton emitted.
struct action_outcome {
  bool env_success = true;    ///< the environment's flag; false counts toward `max_failures`
  bool frame_changed = true;  ///< FILM's approximate success (frame_change_success(), §5.6)
  bool stepped = true;        ///< a simulator step happened (counts toward `max_steps`); false e.g. for a bad mask
};

/// One primitive action chosen by the automaton, and why.
struct automaton_step {
  action act;                           ///< kind and amount; interactions carry no mask (the agent attaches it)
  decision_reason reason = decision_reason::episode_over;  ///< why
  class_id target = no_class;           ///< interactions: the class whose mask to attach; else the goal class
  mask_source mask = mask_source::none; ///< interactions: which mask to attach
  bool starts_decision = false;         ///< the first primitive of a new decision (FILM's decision counter)
  std::size_t subtask_index = 0;        ///< the subtask pointer when the action was chosen
};

/// What the automaton concluded from an action's outcome.
struct outcome_report {
  bool success = false;                        ///< the action's success, per `automaton_config::success`
  bool decision_complete = false;              ///< that was the decision's last primitive
  std::optional<std::size_t> completed_subtask;  ///< index of the subtask that just succeeded
  bool goal_changed = false;                   ///< the pointer moved: reset the goal's deletion mask, wall goal, dilation
  bool delete_nearest_goal_region = false;     ///< FILM_SPEC §1.11: delete the goal region nearest to the agent
  episode_status status = episode_status::running;  ///< the episode's status after this outcome
};

/// Side-step history entries (FILM's `last_three_sidesteps`, FILM_SPEC §5.5).
enum class side_step_entry : std::uint8_t { none, left, right, rotate_left, rotate_right };

/// The automaton's complete state, for logging and error analysis. Names follow FILM's fields.
struct automaton_state {
  std::size_t pointer = 0;                   ///< current subtask index (`list_of_actions_pointer`)
  episode_status status = episode_status::running;  ///< episode status
  std::size_t steps_taken = 0;               ///< simulator steps so far (`steps_taken`)
  std::size_t failures = 0;                  ///< failed actions so far (`fails`)
  std::size_t decisions = 0;                 ///< decisions started so far (FILM's `steps`)
  double horizon_deg = 45.0;                 ///< tracked camera horizon, degrees, down > 0 (`camera_horizon`)
  bool last_success = true;                  ///< success of the last primitive (`last_success`)
  std::optional<action_kind> last_interaction;  ///< the last decision's interaction, if it was one (`last_action_ogn`)
  bool stop_output = false;                  ///< stop has been output for this subtask (`prev_number_action == 0`)
  bool execute = false;                      ///< the execute flag (`execute_interaction`)
  bool evaluate_execute = false;             ///< the flag is due for evaluation from the next facts
  bool evaluate_without_centring = false;    ///< … with the centring requirement waived (opposite side step)
  bool consecutive = false;                  ///< a consecutive interaction is pending (§4.4)
  class_id consecutive_target = no_class;    ///< its target class
  int side_step_phase = 0;                   ///< 0 none, 1 = move next, 2 = rotate back next (`side_step_order`)
  side side_step_dir = side::none;           ///< direction of the side step in progress (`step_dir`)
  bool side_step_success = true;             ///< success of the last side step (`prev_sidestep_success`)
  bool opposite_side_step = false;           ///< the current side step is an "opposite" one (`opp_side_step`)
  std::array<side_step_entry, 3> last_side_steps{};  ///< most recent first (`last_three_sidesteps`)
  side rotated_after_side_step = side::none; ///< the previous decision rotated back this way (`rotate_aftersidestep`)
  std::size_t failed_side_steps = 0;         ///< consecutive failed side steps for this subtask (not in FILM)
  std::size_t approach_moves = 0;            ///< approach_seen_target moves for this subtask (not in FILM)
  std::size_t low_target_looks = 0;          ///< look_down_at_target looks for this subtask (not in FILM)
  int look_down_up_left_phase = 0;           ///< 0 none, 1 = B next, 2 = C next (`lookDownUpLeft_count`)
  std::size_t look_down_up_left_used = 0;    ///< routines used for the current search goal (`action_5_count`)
  std::size_t move_until_visible_order = 0;  ///< MoveUntilVisible counter (`move_until_visible_order`)
  std::size_t look_around_in_cycle = 0;      ///< consecutive MoveUntilVisible decisions (`mvb_num_in_cycle`)
  std::size_t look_around_cycles = 0;        ///< exhausted cycles for this goal (`mvb_which_cycle`)
  decision_reason decision = decision_reason::navigate;  ///< reason of the decision in progress or last made
  std::size_t decision_step = 0;             ///< primitives emitted in that decision
  bool awaiting_outcome = false;             ///< next() emitted an action whose outcome is not yet observed
};

/// FILM's subtask automaton (FILM_SPEC §5.0–§5.9, §4.4, §2.6, §1.11). See the file comment for the
/// call cycle. Copyable; allocates only in reset() (the subtask list) and insert_subtask(). Not thread-safe; const
/// members are safe for concurrent readers.
class subtask_automaton {
 public:
  /// An automaton with FILM's defaults. Call reset() before the first decision.
  subtask_automaton() : subtask_automaton(automaton_config{}) {}

  /// An automaton with `config`.
  /// @throws std::invalid_argument naming the first bad field (zero limits, inverted ranges, …).
  explicit subtask_automaton(const automaton_config& config) : cfg_(config) {
    constexpr const char* fn = "film::subtask_automaton::subtask_automaton(): ";
    detail::require(cfg_.max_steps > 0, fn, "config.max_steps ", cfg_.max_steps, " must be > 0");
    detail::require(cfg_.max_failures > 0, fn, "config.max_failures ", cfg_.max_failures, " must be > 0");
    detail::require(cfg_.visibility_distance_m > 0.0, fn, "config.visibility_distance_m ", cfg_.visibility_distance_m,
                    " must be > 0");
    detail::require(cfg_.centre_min_col_px <= cfg_.centre_max_col_px, fn, "config.centre_min_col_px ",
                    cfg_.centre_min_col_px, " must be <= centre_max_col_px ", cfg_.centre_max_col_px);
    detail::require(cfg_.side_step_left_max_col_px <= cfg_.side_step_right_min_col_px, fn,
                    "config.side_step_left_max_col_px ", cfg_.side_step_left_max_col_px,
                    " must be <= side_step_right_min_col_px ", cfg_.side_step_right_min_col_px);
    detail::require(cfg_.look_step_deg > 0, fn, "config.look_step_deg ", cfg_.look_step_deg, " must be > 0");
    detail::require(cfg_.horizon_tolerance_deg >= 0, fn, "config.horizon_tolerance_deg ", cfg_.horizon_tolerance_deg,
                    " must be >= 0");
    detail::require(cfg_.min_horizon_deg < cfg_.max_horizon_deg, fn, "config.min_horizon_deg ", cfg_.min_horizon_deg,
                    " must be < max_horizon_deg ", cfg_.max_horizon_deg);
    detail::require(cfg_.look_around_decisions > 0, fn, "config.look_around_decisions ", cfg_.look_around_decisions,
                    " must be > 0");
    detail::require(cfg_.move_until_visible_period >= 2 && cfg_.move_until_visible_period % 2 == 0, fn,
                    "config.move_until_visible_period ", cfg_.move_until_visible_period, " must be even and >= 2");
    detail::require(std::isfinite(cfg_.low_target_min_row_px) && cfg_.low_target_min_row_px >= 0.0, fn,
                    "config.low_target_min_row_px ", cfg_.low_target_min_row_px, " must be finite and >= 0");
    s_.status = episode_status::idle;  // nothing to do before reset()
  }

  /// Starts an episode with `subtasks` (from film::expand()).
  /// @param steps_taken simulator steps already spent by the episode setup (FILM: 2), counted
  ///        toward `max_steps`.
  /// @throws std::invalid_argument when the list is empty, a subtask's action is not an
  ///         interaction, or steps_taken ≥ max_steps.
  void reset(subtask_list subtasks, std::size_t steps_taken = 0) {
    constexpr const char* fn = "film::subtask_automaton::reset(): ";
    detail::require(!subtasks.empty(), fn, "subtasks is empty, expected at least one subtask");
    for (std::size_t i = 0; i < subtasks.size(); ++i)
      detail::require(is_interaction(subtasks[i].action), fn, "subtasks[", i, "].action '",
                      to_string(subtasks[i].action), "' is not an interaction");
    detail::require(steps_taken < cfg_.max_steps, fn, "steps_taken ", steps_taken, " must be < config.max_steps ",
                    cfg_.max_steps);
    subtasks_ = std::move(subtasks);
    template_ = subtasks_;
    template_index_.resize(subtasks_.size());
    for (std::size_t i = 0; i < subtasks_.size(); ++i) template_index_[i] = i;
    s_ = automaton_state{};
    s_.horizon_deg = cfg_.start_horizon_deg;
    s_.steps_taken = steps_taken;
    prog_.clear();
    goal_reset_ = false;
    scratch_ = {};
  }

  /// The parameters.
  [[nodiscard]] const automaton_config& config() const noexcept { return cfg_; }
  /// The episode's subtasks.
  [[nodiscard]] const subtask_list& subtasks() const noexcept { return subtasks_; }
  /// The full state, for logging.
  [[nodiscard]] const automaton_state& state() const noexcept { return s_; }
  /// The episode status.
  [[nodiscard]] episode_status status() const noexcept { return s_.status; }
  /// The current subtask. @pre reset() was called.
  [[nodiscard]] const subtask& current_subtask() const noexcept { return subtasks_[s_.pointer]; }
  /// The goal class: the class whose map region and frame mask the facts must describe.
  [[nodiscard]] class_id target_class() const noexcept {
    return subtasks_.empty() ? no_class : subtasks_[s_.pointer].object;
  }

  /// True when the next call of next() will follow the planner, so `facts.plan` must be set.
  /// (The planner is needed only while navigating to the goal: not during macros, approach,
  /// interactions.)
  [[nodiscard]] bool needs_plan(const decision_facts& facts) const noexcept {
    if (s_.status != episode_status::running || s_.awaiting_outcome || prog_.active()) return false;
    if (s_.side_step_phase != 0 || s_.look_down_up_left_phase != 0 || s_.consecutive) return false;
    const bool ex = s_.evaluate_execute ? execute_due(facts, s_.evaluate_without_centring) : s_.execute;
    return !ex && !s_.stop_output;
  }

  /// True when no decision is in progress (no macro, side step, look-around, consecutive
  /// interaction or unobserved action), so insert_subtask() and drop_inserted_subtask() may be called.
  [[nodiscard]] bool between_decisions() const noexcept {
    return s_.status == episode_status::running && !s_.awaiting_outcome && !prog_.active() && s_.side_step_phase == 0 &&
           s_.look_down_up_left_phase == 0 && !s_.consecutive;
  }

  /// Not in FILM: inserts `s` before the current subtask and makes it the current one, for an
  /// agent's detour that FILM's templates do not plan (e.g. opening a receptacle to search inside
  /// it, agent_config::search_inside_receptacles). The pointer stays, so the interrupted subtask
  /// follows `s`. The per-subtask state is reset as at a subtask change (stop flag, execute flag,
  /// look-around counters; the horizon goes back to the navigation horizon), and FILM's
  /// consecutive-interaction rules (§4.4), which read the template's order, apply only between two
  /// adjacent subtasks of the original list: the subtask after an inserted one, and an inserted
  /// one, always navigate. is_inserted() tells them apart.
  /// @throws std::logic_error unless between_decisions(); std::invalid_argument when `s.action`
  ///         is not an interaction.
  void insert_subtask(const subtask& s) {
    constexpr const char* fn = "film::subtask_automaton::insert_subtask(): ";
    if (!between_decisions()) detail::raise<std::logic_error>(fn, "a decision is in progress (between_decisions() is false)");
    detail::require(is_interaction(s.action), fn, "s.action '", to_string(s.action), "' is not an interaction");
    const auto at = static_cast<std::ptrdiff_t>(s_.pointer);
    subtasks_.insert(subtasks_.begin() + at, s);
    template_index_.insert(template_index_.begin() + at, not_in_template);
    start_subtask();
  }

  /// Not in FILM: gives up the current subtask, which must have been inserted (an agent's detour
  /// that does not succeed); the subtask after it becomes current, with the per-subtask state reset
  /// as at a subtask change.
  /// @throws std::logic_error unless between_decisions() and is_inserted() of the current subtask.
  void drop_inserted_subtask() {
    constexpr const char* fn = "film::subtask_automaton::drop_inserted_subtask(): ";
    if (!between_decisions()) detail::raise<std::logic_error>(fn, "a decision is in progress (between_decisions() is false)");
    if (!is_inserted(s_.pointer))
      detail::raise<std::logic_error>(fn, "the current subtask ", s_.pointer, " is from the template, not inserted");
    const auto at = static_cast<std::ptrdiff_t>(s_.pointer);
    subtasks_.erase(subtasks_.begin() + at);
    template_index_.erase(template_index_.begin() + at);
    start_subtask();
  }

  /// The number of template subtasks (the list given to reset() or replace_template()) completed so
  /// far, or nullopt while the current subtask is an inserted one (then the count is ambiguous).
  /// @pre reset() was called.
  [[nodiscard]] std::optional<std::size_t> template_progress() const noexcept {
    if (subtasks_.empty() || is_inserted(s_.pointer)) return std::nullopt;
    return template_index_[s_.pointer] + (s_.status == episode_status::completed ? 1 : 0);
  }

  /// True when replace_template(`l`) may be called now: between_decisions(), the current subtask is
  /// from the template, and `l` begins with the template subtasks completed so far (same objects,
  /// actions and caution flags) and has at least one more.
  [[nodiscard]] bool continues_with(const subtask_list& l) const noexcept {
    if (!between_decisions()) return false;
    const std::optional<std::size_t> done = template_progress();
    if (!done || l.size() <= *done) return false;
    return std::equal(l.begin(), l.begin() + static_cast<std::ptrdiff_t>(*done), template_.begin());
  }

  /// Not in FILM: the rest of the episode follows the template `l` instead (an agent that changes
  /// its reading of the instruction, agent_config::reparse_alternatives). The subtasks already
  /// completed stay (they are a prefix of `l`, continues_with()); the current subtask becomes
  /// `l[template_progress()]`, with the per-subtask state reset as at a subtask change, and the
  /// counters (steps, failures, decisions) and the horizon go on.
  /// @throws std::logic_error unless continues_with(l); std::invalid_argument when a subtask's
  ///         action in `l` is not an interaction.
  void replace_template(subtask_list l) {
    constexpr const char* fn = "film::subtask_automaton::replace_template(): ";
    for (std::size_t i = 0; i < l.size(); ++i)
      detail::require(is_interaction(l[i].action), fn, "l[", i, "].action '", to_string(l[i].action),
                      "' is not an interaction");
    if (!continues_with(l))
      detail::raise<std::logic_error>(fn, "the list does not continue the episode (a decision in progress, an inserted "
                                      "current subtask, or a list that does not begin with the ",
                                      template_progress().value_or(0), " completed subtasks)");
    const std::size_t done = *template_progress();
    subtasks_.resize(s_.pointer);  // what is behind the pointer stays (completed, inserted or not)
    template_index_.resize(s_.pointer);
    for (std::size_t i = done; i < l.size(); ++i) {
      subtasks_.push_back(l[i]);
      template_index_.push_back(i);
    }
    template_ = std::move(l);
    start_subtask();
  }

  /// True when subtask `i` was added by insert_subtask() (not from the template). @pre i < subtasks().size().
  [[nodiscard]] bool is_inserted(std::size_t i) const noexcept { return template_index_[i] == not_in_template; }

  /// Called when the agent samples a new search goal (FILM: every 25 decisions): the
  /// LookDownUpLeft quota starts afresh (FILM_SPEC §2.6 `newly_goal_set`).
  void notify_new_search_goal() noexcept { s_.look_down_up_left_used = 0; }

  /// The next primitive action. When the episode is over, returns the stop token with reason
  /// `episode_over` (and expects no outcome).
  /// @throws std::logic_error when the previous action's outcome was not observed.
  /// @throws std::invalid_argument when the planner's verdict is needed (needs_plan()) but absent.
  [[nodiscard]] automaton_step next(const decision_facts& facts) {
    if (s_.awaiting_outcome)
      detail::raise<std::logic_error>("film::subtask_automaton::next(): the outcome of the previous action '",
                                      to_string(last_.act.kind), "' (amount ", last_.act.amount,
                                      ") has not been observed (call observe() first)");
    if (!facts.plan && needs_plan(facts))  // checked before any change of state
      detail::raise<std::invalid_argument>(
          "film::subtask_automaton::next(): facts.plan is empty, expected the planner's verdict (needs_plan() is true)");
    automaton_step out;
    out.subtask_index = s_.pointer;
    out.target = target_class();
    if (s_.status != episode_status::running) {
      out.act = action::stop();
      out.reason = decision_reason::episode_over;
      return out;
    }
    if (!prog_.active()) {
      start_decision(facts);
      out.starts_decision = true;
    }
    FILM_ASSERT(prog_.active(), "film::subtask_automaton: a decision produced no action");
    emit(prog_.current(), facts, out);
    out.reason = s_.decision;
    out.subtask_index = s_.pointer;
    ++s_.decision_step;
    s_.awaiting_outcome = true;
    last_ = out;
    return out;
  }

  /// Records the outcome of the action last returned by next(), and concludes the decision when
  /// it was its last primitive: subtask success and advancement, consecutive interactions, goal
  /// change, look-around bookkeeping and the episode limits.
  /// @throws std::logic_error when no action is awaiting its outcome.
  outcome_report observe(const action_outcome& outcome) {
    if (!s_.awaiting_outcome)
      detail::raise<std::logic_error>("film::subtask_automaton::observe(): no action is awaiting its outcome");
    s_.awaiting_outcome = false;
    outcome_report rep;
    const bool ok = cfg_.success == success_source::frame_change ? outcome.frame_changed : outcome.env_success;
    rep.success = ok;
    if (outcome.stepped) ++s_.steps_taken;
    if (!outcome.env_success) ++s_.failures;
    const action& a = last_.act;
    if (ok && a.kind == action_kind::look_down) s_.horizon_deg += a.amount;
    if (ok && a.kind == action_kind::look_up) s_.horizon_deg -= a.amount;

    detail::op& o = prog_.current();
    bool op_ok = ok;
    if (o.kind == detail::op_kind::side_step_move) {
      op_ok = ok && a.kind == action_kind::move_ahead;  // the blocked no-op counts as failed
      s_.side_step_success = op_ok;
    }
    s_.last_success = op_ok;
    advance_op(o, op_ok);
    if (is_interaction(a.kind)) scratch_.interaction_ok = op_ok;
    // Skip finished ops, and the put-mask retry unless the consecutive pickup failed.
    while (prog_.active()) {
      const detail::op& c = prog_.current();
      if (!c.finished && !(c.kind == detail::op_kind::retry_pickup && scratch_.interaction_ok)) break;
      ++prog_.index;
    }

    if (!prog_.active()) {
      rep.decision_complete = true;
      if (goal_reset_) {
        goal_reset_ = false;
      } else {
        end_decision(rep);
      }
    }
    // Limits (FILM_SPEC §5.9); completion takes precedence.
    if (s_.status == episode_status::running) {
      if (s_.failures >= cfg_.max_failures)
        s_.status = episode_status::failure_limit;
      else if (s_.steps_taken >= cfg_.max_steps)
        s_.status = episode_status::step_limit;
    }
    if (s_.status != episode_status::running) prog_.clear();
    rep.status = s_.status;
    return rep;
  }

 private:
  // Per-decision scratch (FILM's locals of plan_act_and_preprocess).
  struct decision_scratch {
    bool moved_until_visible = false;
    side side_stepped = side::none;
    side rotate_dir = side::none;
    bool interaction = false;     // an interaction decision (execute or consecutive)
    bool side_step_branch = false;  // a side-step continuation decision (leaves last_interaction alone)
    bool delete_region = false;
    bool interaction_ok = false;  // success of the decision's last interaction
  };

  [[nodiscard]] bool caution(std::size_t p) const noexcept { return cfg_.use_caution_pointers && subtasks_[p].caution; }

  [[nodiscard]] bool execute_due(const decision_facts& f, bool waive_centring) const noexcept {
    const bool visible = is_visible(f.target, cfg_.visibility_distance_m);
    if (!caution(s_.pointer)) return f.target_on_map && visible;
    const bool centred = waive_centring || is_centred(f.target, cfg_.centre_min_col_px, cfg_.centre_max_col_px);
    return f.target_on_map && visible && s_.stop_output && centred;
  }

  // automaton_config::low_target_looks: the target lies in the bottom of the frame, and a look down
  // stays within the navigation horizon.
  [[nodiscard]] bool looks_down_at_target(const decision_facts& f) const noexcept {
    return s_.low_target_looks < cfg_.low_target_looks && f.target.pixel_count > 0 &&
           f.target.mean_row_px >= cfg_.low_target_min_row_px &&
           detail::horizon_int(s_.horizon_deg) + cfg_.look_step_deg <= cfg_.navigation_horizon_deg;
  }

  [[nodiscard]] bool near_deg(int target) const noexcept {  // FILM: abs(int(h) − t) < 5
    return std::abs(detail::horizon_int(s_.horizon_deg) - target) < cfg_.horizon_tolerance_deg;
  }
  [[nodiscard]] bool off_deg(int target) const noexcept {  // FILM: abs(int(h) − t) > 5
    return std::abs(detail::horizon_int(s_.horizon_deg) - target) > cfg_.horizon_tolerance_deg;
  }

  void push_side_history(side_step_entry e) noexcept {
    s_.last_side_steps[2] = s_.last_side_steps[1];
    s_.last_side_steps[1] = s_.last_side_steps[0];
    s_.last_side_steps[0] = e;
  }
  [[nodiscard]] static side_step_entry entry_of(side d) noexcept {
    return d == side::left ? side_step_entry::left : d == side::right ? side_step_entry::right : side_step_entry::none;
  }
  [[nodiscard]] static detail::op rotate_toward(side d) noexcept {
    return detail::op::fixed_action(d == side::left ? action_kind::rotate_left : action_kind::rotate_right, 90);
  }
  [[nodiscard]] static side opposite(side d) noexcept {
    return d == side::left ? side::right : d == side::right ? side::left : side::none;
  }
  [[nodiscard]] static detail::op noop() noexcept { return detail::op::fixed_action(action_kind::look_up, 0); }

  void begin(decision_reason r) noexcept {
    prog_.clear();
    s_.decision = r;
    s_.decision_step = 0;
  }

  // §5.1: one decision's priority.
  void start_decision(const decision_facts& f) {
    ++s_.decisions;
    scratch_ = {};
    if (s_.evaluate_execute) {
      s_.execute = execute_due(f, s_.evaluate_without_centring);
      s_.evaluate_execute = false;
      s_.evaluate_without_centring = false;
    }
    if (s_.side_step_phase == 1) {  // §5.5 SideStep (1)
      scratch_.side_step_branch = true;
      begin(decision_reason::side_step);
      prog_.push(detail::op::move_if_free());
      s_.side_step_phase = 2;
      s_.execute = false;
      return;
    }
    if (s_.side_step_phase == 2) {  // §5.5 SideStep (2): rotate back; then the execute flag is evaluated
      scratch_.side_step_branch = true;
      begin(decision_reason::side_step);
      prog_.push(rotate_toward(opposite(s_.side_step_dir)));
      s_.side_step_phase = 0;
      scratch_.side_stepped = s_.side_step_dir;
      s_.evaluate_execute = true;
      s_.failed_side_steps = s_.side_step_success ? 0 : s_.failed_side_steps + 1;
      const std::size_t waive_after = cfg_.waive_centring_after_failed_side_steps;
      s_.evaluate_without_centring = s_.opposite_side_step || (waive_after > 0 && s_.failed_side_steps >= waive_after);
      return;
    }
    if (s_.look_down_up_left_phase == 1) {  // §5.5 LookDownUpLeft B
      begin(decision_reason::look_down_up_left);
      prog_.push(detail::op::look(cfg_.look_around_horizon_deg));
      s_.look_down_up_left_phase = 2;
      s_.execute = false;
      return;
    }
    if (s_.look_down_up_left_phase == 2) {  // §5.5 LookDownUpLeft C
      begin(decision_reason::look_down_up_left);
      prog_.push(detail::op::look(cfg_.navigation_horizon_deg));
      prog_.push(detail::op::fixed_action(action_kind::rotate_left, 90));
      s_.look_down_up_left_phase = 0;
      s_.execute = false;
      return;
    }
    if (s_.consecutive) {  // §4.4
      scratch_.interaction = true;
      begin(decision_reason::consecutive_interact);
      const subtask& cur = subtasks_[s_.pointer];
      mask_source m = mask_source::target_class;
      if (cur.action == action_kind::close_object ||
          (cur.action == action_kind::put_object && s_.pointer > 0 &&
           subtasks_[s_.pointer - 1].action == action_kind::open_object))
        m = mask_source::open_mask;
      prog_.push(detail::op::interaction(cur.action, s_.consecutive_target, m));
      if (cur.action == action_kind::pickup_object && cfg_.retry_pickup_with_put_mask)
        prog_.push(detail::op::interaction(cur.action, s_.consecutive_target, mask_source::put_mask, true));
      s_.consecutive = false;
      s_.execute = false;
      return;
    }
    if (s_.execute && looks_down_at_target(f)) {  // not in FILM (automaton_config::low_target_looks)
      ++s_.low_target_looks;
      begin(decision_reason::look_down_at_target);
      prog_.push(detail::op::look(detail::horizon_int(s_.horizon_deg) + cfg_.look_step_deg));
      s_.execute = false;
      s_.evaluate_execute = true;
      return;
    }
    if (s_.execute) {  // §5.1 step 4
      scratch_.interaction = true;
      begin(decision_reason::interact);
      const subtask& cur = subtasks_[s_.pointer];
      prog_.push(detail::op::interaction(cur.action, cur.object, mask_source::target_class));
      s_.execute = false;
      return;
    }
    navigate(f);
  }

  // §5.1 step 5 and §2.6.
  void navigate(const decision_facts& f) {
    s_.evaluate_execute = true;
    s_.evaluate_without_centring = false;
    if (!s_.stop_output) {
      FILM_ASSERT(f.plan.has_value(), "film::subtask_automaton: navigation without the planner's verdict");
      switch (f.plan.value_or(planner_advice::rotate_left)) {
        case planner_advice::move_ahead:
          begin(decision_reason::navigate);
          prog_.push(detail::op::fixed_action(action_kind::move_ahead, 25));
          return;
        case planner_advice::rotate_left:
          begin(decision_reason::navigate);
          prog_.push(detail::op::fixed_action(action_kind::rotate_left, 90));
          return;
        case planner_advice::rotate_right:
          begin(decision_reason::navigate);
          prog_.push(detail::op::fixed_action(action_kind::rotate_right, 90));
          return;
        case planner_advice::reached_search_goal:
          if (s_.look_down_up_left_used < cfg_.look_down_up_left_quota) {
            ++s_.look_down_up_left_used;
            begin(decision_reason::look_down_up_left);
            prog_.push(detail::op::look(cfg_.navigation_horizon_deg));  // A: to 45 (or a no-op)
            s_.look_down_up_left_phase = 1;
          } else {
            begin(decision_reason::search_goal_rotate);
            prog_.push(detail::op::fixed_action(action_kind::rotate_left, 90));
          }
          return;
        case planner_advice::reached_target:
          s_.stop_output = true;  // action 0: approach in this same decision
          break;
      }
    }
    approach(f);
  }

  // §5.1 5a–d.
  void approach(const decision_facts& f) {
    const bool open_close = s_.last_interaction == action_kind::open_object ||
                            s_.last_interaction == action_kind::close_object;
    const side_step_entry last = s_.last_side_steps[0];
    if (open_close && !s_.last_success) {  // a. MoveBehind
      begin(decision_reason::move_behind);
      prog_.push(detail::op::fixed_action(action_kind::rotate_left, 90));
      prog_.push(detail::op::fixed_action(action_kind::rotate_left, 90));
      prog_.push(detail::op::fixed_action(action_kind::move_ahead, 25));
      prog_.push(detail::op::fixed_action(action_kind::rotate_left, 90));
      prog_.push(detail::op::fixed_action(action_kind::rotate_left, 90));
      return;
    }
    if (cfg_.rotate_after_failed_side_step && (last == side_step_entry::left || last == side_step_entry::right) &&
        !s_.side_step_success) {  // b. rotate back toward the failed side step
      const side d = last == side_step_entry::left ? side::left : side::right;
      begin(decision_reason::rotate_back);
      prog_.push(rotate_toward(d));
      push_side_history(d == side::left ? side_step_entry::rotate_left : side_step_entry::rotate_right);
      scratch_.rotate_dir = d;
      return;
    }
    if (is_visible(f.target, cfg_.visibility_distance_m)) {  // c. side step toward the target
      side d = side_step_toward(f.target, cfg_.side_step_left_max_col_px, cfg_.side_step_right_min_col_px);
      using E = side_step_entry;
      const auto& h = s_.last_side_steps;
      const bool alternating = (h[0] == E::left && h[1] == E::right && h[2] == E::left) ||
                               (h[0] == E::right && h[1] == E::left && h[2] == E::right);
      s_.opposite_side_step = cfg_.opposite_side_step && alternating;
      if (s_.opposite_side_step) d = opposite(d);
      if (d == side::none) {
        begin(decision_reason::centred_wait);
        prog_.push(noop());
        return;
      }
      begin(decision_reason::side_step);  // SideStep (0)
      prog_.push(rotate_toward(d));
      push_side_history(entry_of(d));
      s_.side_step_dir = d;
      s_.side_step_phase = 1;
      return;
    }
    // Not in FILM (automaton_config::approach_seen_target_moves): walk toward a target out of reach;
    // a blocked move ends the subtask's approach moves (the simulator would block it again).
    if (s_.decision == decision_reason::approach_seen_target && !s_.last_success)
      s_.approach_moves = cfg_.approach_seen_target_moves;
    if (s_.approach_moves < cfg_.approach_seen_target_moves && f.target.pixel_count > 0 && f.ahead_free &&
        is_centred(f.target, cfg_.centre_min_col_px, cfg_.centre_max_col_px)) {
      ++s_.approach_moves;
      begin(decision_reason::approach_seen_target);
      prog_.push(detail::op::fixed_action(action_kind::move_ahead, 25));
      return;
    }
    // d. MoveUntilVisible
    scratch_.moved_until_visible = true;
    begin(decision_reason::move_until_visible);
    const int nav = cfg_.navigation_horizon_deg;
    if (s_.rotated_after_side_step != side::none && near_deg(cfg_.look_around_horizon_deg)) {
      prog_.push(detail::op::look(nav));
    } else {
      s_.move_until_visible_order %= cfg_.move_until_visible_period;
      if (near_deg(nav)) {
        prog_.push(detail::op::fixed_action(action_kind::rotate_left, 90));
        if (s_.move_until_visible_order >= cfg_.move_until_visible_period / 2) {
          prog_.push(detail::op::look(cfg_.look_around_horizon_deg));
          prog_.push(noop());
        }
        ++s_.move_until_visible_order;
      } else {
        prog_.push(detail::op::look(nav));
      }
    }
    if (++s_.look_around_in_cycle == cfg_.look_around_decisions) {  // cycle exhausted (§5.5, §1.11)
      ++s_.look_around_cycles;
      s_.look_around_in_cycle = 0;
      if (cfg_.release_after_look_around) {
        s_.stop_output = false;
        scratch_.delete_region = true;
      }
    }
  }

  // Turns the current op into a primitive action.
  void emit(detail::op& o, const decision_facts& f, automaton_step& out) {
    switch (o.kind) {
      case detail::op_kind::fixed:
        out.act = action{o.act, o.amount, 0, 0, {}};
        break;
      case detail::op_kind::side_step_move:
        out.act = (!cfg_.check_space_before_side_step || f.ahead_free) ? action::move_ahead() : action::look_down(0);
        break;
      case detail::op_kind::interact:
      case detail::op_kind::retry_pickup:
        out.act = action{o.act, 0, 0, 0, {}};
        out.target = o.target;
        out.mask = o.mask;
        if (o.kind == detail::op_kind::retry_pickup) s_.decision = decision_reason::consecutive_retry;
        break;
      case detail::op_kind::look_to:
        out.act = look_action(o);
        break;
    }
    if (cfg_.clamp_looks) {
      const int h = detail::horizon_int(s_.horizon_deg);
      if (out.act.kind == action_kind::look_up && std::abs(h - cfg_.min_horizon_deg) < cfg_.horizon_tolerance_deg)
        out.act.amount = 0;
      if (out.act.kind == action_kind::look_down && std::abs(h - cfg_.max_horizon_deg) < cfg_.horizon_tolerance_deg)
        out.act.amount = 0;
    }
  }

  // FILM's set_back_to_angle (§5.5), one primitive at a time.
  [[nodiscard]] action look_action(detail::op& o) const noexcept {
    if (!o.started) {
      o.started = true;
      const int h0 = detail::horizon_int(s_.horizon_deg);
      const int delta = h0 - o.target_deg;
      const int mag = std::abs(delta);
      if (mag <= cfg_.horizon_tolerance_deg) {
        o.dir = 0;
      } else {
        o.dir = delta > 0 ? -1 : +1;
        o.n15 = mag / cfg_.look_step_deg;
        o.remainder = mag - cfg_.look_step_deg * o.n15;
        o.in_remainder = o.n15 == 0;
      }
    }
    if (o.dir == 0) return action::look_up(0);
    const int amount = o.in_remainder ? o.remainder : cfg_.look_step_deg;
    return o.dir > 0 ? action::look_down(amount) : action::look_up(amount);
  }

  // Progress of the current op after its primitive's outcome.
  void advance_op(detail::op& o, bool ok) const noexcept {
    if (o.kind != detail::op_kind::look_to) {
      o.finished = true;
      return;
    }
    if (o.dir == 0 || o.in_remainder) {
      o.finished = true;
      return;
    }
    ++o.done15;
    if (!ok) {  // look_no_repeat: stop early
      o.finished = true;
      return;
    }
    if (o.done15 < o.n15) return;
    // All 15° looks done: the remainder only if still off by more than the tolerance.
    if (off_deg(o.target_deg))
      o.in_remainder = true;
    else
      o.finished = true;
  }

  // FILM's post-decision bookkeeping (`plan_act_and_preprocess` tail and `main`).
  void end_decision(outcome_report& rep) {
    const subtask& cur = subtasks_[s_.pointer];
    if (!scratch_.moved_until_visible) {
      s_.look_around_in_cycle = 0;
      s_.look_around_cycles = 0;
    }
    bool del = scratch_.delete_region;
    if (cfg_.delete_lamp_while_cycling && s_.look_around_in_cycle != 0 && cur.object == template_classes::floor_lamp &&
        cur.action == action_kind::toggle_object_on)
      del = true;
    rep.delete_nearest_goal_region = del;
    s_.rotated_after_side_step = scratch_.rotate_dir;
    if (s_.side_step_phase == 0 && scratch_.side_stepped == side::none) {
      s_.side_step_success = true;
      push_side_history(side_step_entry::none);
    }
    if (scratch_.interaction) {
      s_.last_interaction = cur.action;
    } else if (!scratch_.side_step_branch) {
      s_.last_interaction.reset();
    }
    if (scratch_.interaction && scratch_.interaction_ok) complete_subtask(rep);
  }

  // FILM main: pointer advance, consecutive decision, reset_goal (§5.0 step 7, §5.5 goal change).
  void complete_subtask(outcome_report& rep) {
    rep.completed_subtask = s_.pointer;
    if (s_.pointer + 1 == subtasks_.size()) {
      s_.status = episode_status::completed;
      return;
    }
    ++s_.pointer;
    rep.goal_changed = true;
    // FILM's rules on the template: only for two subtasks adjacent in it (nothing inserted).
    const std::size_t ti = template_index_[s_.pointer], tp = template_index_[s_.pointer - 1];
    const consecutive_decision c =
        ti != not_in_template && tp != not_in_template && tp + 1 == ti ? consecutive_interaction(template_, ti) : consecutive_decision{};
    s_.consecutive = cfg_.consecutive_interactions && c.consecutive;
    s_.consecutive_target = s_.consecutive ? c.target : no_class;
    start_subtask();
  }

  // The per-subtask state of a new current subtask (reset_goal); unless it runs as a consecutive
  // interaction, the horizon goes back to the navigation horizon first.
  void start_subtask() {
    s_.stop_output = false;
    s_.look_around_in_cycle = 0;
    s_.look_around_cycles = 0;
    s_.failed_side_steps = 0;
    s_.approach_moves = 0;
    s_.low_target_looks = 0;
    s_.execute = false;
    s_.evaluate_execute = false;
    if (off_deg(cfg_.navigation_horizon_deg) && !s_.consecutive) {
      begin(decision_reason::goal_reset);
      prog_.push(detail::op::look(cfg_.navigation_horizon_deg));
      goal_reset_ = true;
    }
  }

  static constexpr std::size_t not_in_template = static_cast<std::size_t>(-1);

  automaton_config cfg_;
  subtask_list subtasks_;
  subtask_list template_;                    // the list given to reset() (FILM's rules read it)
  std::vector<std::size_t> template_index_;  // per subtask: its index in template_, or not_in_template
  automaton_state s_;
  detail::program prog_;
  decision_scratch scratch_;
  automaton_step last_;
  bool goal_reset_ = false;  // the program is the goal-reset look, not a decision
};

FILM_END_NAMESPACE
