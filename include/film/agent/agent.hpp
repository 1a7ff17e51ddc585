/// @file
/// film::agent — FILM's modular agent composed over pluggable backends (Min et al., "FILM:
/// Following Instructions in Language with Modular Methods", ICLR 2022, §4; FILM_SPEC §5.0).
///
/// One call of act() chooses one primitive action; observe() takes the environment's answer. In
/// between the agent never reads the simulator's pose: it integrates its own successful actions
/// (odometry, FILM_SPEC §1.7) and tracks its own camera horizon (§5.7). Per primitive action:
///
/// ```
///  observe(step)   success (frame change or env flag) → pose/horizon update → perceive
///                  (DepthEstimator, Segmenter) → project into the semantic map → agent marks
///  act()           goal: the current subtask's class region if it is on the map, else the search
///                  goal (SearchPolicy + coarse grid, resampled every 25 decisions) → planner verdict
///                  (navigator: traversability, FMM, short-term goal) when the automaton navigates →
///                  subtask automaton → the action, with the target mask for interactions
/// ```
///
/// Backends are stored by value (pass `std::ref`-like wrappers of your own to share them); nothing is
/// virtual on the hot path. The agent exposes its map, automaton state and a per-decision log.
/// Not thread-safe: one agent per episode thread.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <film/agent/presets.hpp>
#include <film/concepts/check.hpp>
#include <film/config.hpp>
#include <film/core/action.hpp>
#include <film/core/camera.hpp>
#include <film/core/errors.hpp>
#include <film/core/grid_geometry.hpp>
#include <film/core/observation.hpp>
#include <film/core/rng.hpp>
#include <film/core/task.hpp>
#include <film/core/vocabulary.hpp>
#include <film/eval/error_modes.hpp>
#include <film/language/templates.hpp>
#include <film/map/morphology.hpp>
#include <film/map/semantic_map.hpp>
#include <film/planning/navigator.hpp>
#include <film/projection/voxel_projector.hpp>
#include <film/search/coarse_grid.hpp>
#include <film/subtask/automaton.hpp>
#include <film/subtask/behaviours.hpp>

FILM_BEGIN_NAMESPACE

/// Where the search goal came from at a decision.
enum class goal_kind : std::uint8_t {
  object,  ///< the current subtask's class region on the map ("found")
  search,  ///< a search goal cell from the search policy
  none,    ///< no goal (the episode has not started or is over)
};

/// The goal kind's name ("object", "search", "none").
[[nodiscard]] constexpr std::string_view to_string(goal_kind g) noexcept {
  switch (g) {
    case goal_kind::object: return "object";
    case goal_kind::search: return "search";
    case goal_kind::none: break;
  }
  return "none";
}

/// One primitive action of the agent, for pictures and analysis (FILM's per-step log).
struct agent_log_entry {
  std::size_t decision = 0;            ///< decision counter (FILM's `steps`) when the action was chosen
  std::size_t subtask_index = 0;       ///< subtask pointer
  class_id target = no_class;          ///< the current subtask's class
  action_kind action = action_kind::stop;  ///< what was sent
  int amount = 0;                      ///< its amount (cm / degrees)
  decision_reason reason = decision_reason::navigate;  ///< why (the automaton's reason)
  goal_kind goal = goal_kind::none;    ///< what the agent was heading for
  cell goal_cell{-1, -1};              ///< a representative goal cell (search cell or region centre)
  cell short_term_goal{-1, -1};        ///< the planner's short-term goal when it was asked (map cell)
  nav_status planner_status = nav_status::no_goal;  ///< the planner's verdict when it was asked
  double goal_distance_cells = 0.0;    ///< the planner's FMM distance from the agent to its target, cells (+inf unreachable)
  std::size_t dilation_degree = 0;     ///< the planner's goal dilation degree after the decision (§2.7)
  pose2 pose;                          ///< the agent's odometry pose when the action was chosen
  bool target_on_map = false;          ///< the target class had a region on the map
  bool target_in_view = false;         ///< the target class was segmented in the frame
  bool env_success = false;            ///< the environment's success flag for the action
  bool success = false;                ///< the agent's success test (frame change or flag)
  std::string error;                   ///< the environment's error text when it failed
};

/// A reading of the instruction the agent keeps besides the one it follows
/// (agent_config::reparse_alternatives).
struct kept_reading {
  parsed_instruction reading;  ///< the parser's reading
  subtask_list subtasks;       ///< its expansion into FILM's template (FILM_SPEC §4.3)
};

/// A change of the agent's reading of the instruction (agent_config::reparse_alternatives).
struct reparse_record {
  std::size_t decision = 0;       ///< the automaton's decision counter at the change
  std::size_t subtasks_done = 0;  ///< subtasks of the instruction completed before it (kept)
  class_id missing = no_class;    ///< the target that was not found
  parsed_instruction from;        ///< the reading given up
  parsed_instruction to;          ///< the reading the episode goes on with
};

namespace detail {
/// True when `pred(j)` holds for the flat index j of cell `c` or of one of its 8 neighbours that
/// lie inside a `rows` × `cols` plane. Internal.
template <class Pred>
[[nodiscard]] bool any_in_neighbourhood(cell c, std::int64_t rows, std::int64_t cols, Pred&& pred) {
  for (std::int64_t r = std::max<std::int64_t>(c.row - 1, 0); r <= std::min<std::int64_t>(c.row + 1, rows - 1); ++r)
    for (std::int64_t cc = std::max<std::int64_t>(c.col - 1, 0); cc <= std::min<std::int64_t>(c.col + 1, cols - 1); ++cc)
      if (pred(static_cast<std::size_t>(r * cols + cc))) return true;
  return false;
}

/// Where the agent saw something (agent_config::place_second_with_first, exclude_placed_from_view):
/// map cells and, per cell, the range of heights its points had there. Internal.
struct seen_place {
  std::vector<std::uint8_t> cells;   ///< one map plane, 1 where something was seen
  std::vector<float> low_m, high_m;  ///< per set cell: lowest and highest point there, metres above the floor
  bool any = false;                  ///< some cell is set

  /// Clears the place to `plane` empty cells.
  void reset(std::size_t plane) {
    cells.assign(plane, 0);
    low_m.assign(plane, 0.0f);
    high_m.assign(plane, 0.0f);
    any = false;
  }
  /// Adds a point at height `z_m` (metres) in cell `j`.
  void add(std::size_t j, float z_m) noexcept {
    if (!cells[j]) low_m[j] = high_m[j] = z_m;
    low_m[j] = std::min(low_m[j], z_m);
    high_m[j] = std::max(high_m[j], z_m);
    cells[j] = 1;
    any = true;
  }
  /// Sets cell `j` for points at any height.
  void add_at_any_height(std::size_t j) noexcept {
    low_m[j] = -std::numeric_limits<float>::infinity();
    high_m[j] = std::numeric_limits<float>::infinity();
    cells[j] = 1;
    any = true;
  }
  /// Whether a point at height `z_m` in cell `c` lies within one cell (8-neighbourhood) of a set
  /// cell and within `tolerance_m` of the heights seen there. `cols` is the plane's row length.
  [[nodiscard]] bool near(cell c, float z_m, float tolerance_m, std::int64_t cols) const noexcept {
    const std::int64_t rows = static_cast<std::int64_t>(cells.size()) / cols;
    return any_in_neighbourhood(c, rows, cols, [&](std::size_t j) {
      return cells[j] && z_m >= low_m[j] - tolerance_m && z_m <= high_m[j] + tolerance_m;
    });
  }
};
}  // namespace detail

/// FILM's agent over a depth estimator D, a segmenter S, an instruction parser P and a search policy Q.
///
/// @tparam D a film::DepthEstimator, @tparam S a film::Segmenter, @tparam P a film::InstructionParser,
/// @tparam Q a film::SearchPolicy (its grid_size is the coarse grid's N).
template <class D, class S, class P, class Q>
  requires(check_depth_estimator<D>() && check_segmenter<S>() && check_instruction_parser<P>() &&
           check_search_policy<Q>())
class agent {
 public:
  /// The coarse grid side of the search policy.
  static constexpr std::size_t grid_size = Q::grid_size;

  /// Composes the agent; backends are moved in. @throws std::invalid_argument for a bad configuration.
  agent(D depth, S segmenter, P parser, Q policy, agent_config config = presets::film_alfred())
      : depth_(std::move(depth)),
        segmenter_(std::move(segmenter)),
        parser_(std::move(parser)),
        policy_(std::move(policy)),
        cfg_(std::move(config)),
        projector_(cfg_.projection),
        map_(cfg_.grid, {}),
        navigator_(cfg_.grid.rows(), cfg_.grid.cols(), cfg_.planning, cfg_.planner_seed),
        automaton_(cfg_.automaton),
        coarse_(cfg_.grid.rows()) {
    detail::require(cfg_.grid.rows() == cfg_.grid.cols(), "film::agent::agent(): the map must be square for the "
                    "coarse search grid, got ", cfg_.grid.rows(), " x ", cfg_.grid.cols());
    detail::require(cfg_.search_resample_decisions > 0, "film::agent::agent(): search_resample_decisions must be > 0");
    detail::require(cfg_.same_place_min_overlap >= 0.0 && cfg_.same_place_min_overlap <= 1.0,
                    "film::agent::agent(): same_place_min_overlap ", cfg_.same_place_min_overlap,
                    " must be in [0, 1]");
    detail::require(std::isfinite(cfg_.same_place_height_tolerance_m) && cfg_.same_place_height_tolerance_m >= 0.0,
                    "film::agent::agent(): same_place_height_tolerance_m ", cfg_.same_place_height_tolerance_m,
                    " must be finite and >= 0");
    const std::pair<const char*, const std::vector<class_id>*> lists[] = {
        {"search_inside_receptacles", &cfg_.search_inside_receptacles},
        {"failed_pickup_receptacles", &cfg_.failed_pickup_receptacles},
        {"search_inside_instances", &cfg_.search_inside_instances}};
    for (const auto& [name, list] : lists)
      for (const class_id r : *list)
        detail::require(r >= 0 && static_cast<std::size_t>(r) < vocabulary_size, "film::agent::agent(): ", name,
                        " holds class id ", r, ", not an ALFRED class id (0 to ", vocabulary_size - 1, ")");
  }

  /// Starts an episode on its first frame.
  /// @param first the environment's first observation (after reset()).
  /// @param goal_text the goal sentence (parsed with P unless `known` is given).
  /// @param known ground-truth task parameters ("gt language"); nullopt = use the parser.
  /// @param seed seeds the agent's random choices (initial search goal, wall goals).
  /// @param steps the step-by-step instructions (ALFRED's `high_descs`), read by a
  ///        StepAwareInstructionParser (FILM's "appended" setting); ignored by a goal-only parser
  ///        and when `known` is given.
  void begin_episode(const observation& first, std::string_view goal_text,
                     std::optional<parsed_instruction> known = std::nullopt, std::uint64_t seed = 0,
                     std::span<const std::string> steps = {}) {
    rng_.seed(seed);
    reparses_.clear();
    const std::vector<parsed_instruction> next_readings = read_instruction(goal_text, known, steps);
    used_parser_ = !known.has_value();
    log_.clear();
    decisions_log_.clear();
    auto list = try_expand(instruction_);
    valid_instruction_ = list.has_value();
    pose_ = cfg_.grid.start_pose();
    start_cell_ = cfg_.grid.to_cell(pose_);
    path_.assign(1, start_cell_);
    holding_ = false;
    open_mask_.clear();
    put_mask_.clear();
    put_target_mask_.clear();
    put_view_ = false;
    put_basin_centre_.reset();
    // Per-episode category set (FILM_SPEC §1.9) and class aliases (DeskLamp → FloorLamp, …).
    std::vector<class_id> cats = valid_instruction_ ? instruction_categories(instruction_) : std::vector<class_id>{};
    std::vector<class_id> map_cats = film_episode_categories(cats);
    policy_channels_ = fixed_channel_count + map_cats.size();  // the policy never sees the alternatives'
    keep_alternatives(next_readings, map_cats);
    map_.set_categories(std::move(map_cats));
    alias_.assign(vocabulary_size, no_class);
    for (std::size_t i = 0; i < vocabulary_size; ++i) alias_[i] = static_cast<class_id>(i);
    if (valid_instruction_)
      for (const auto& a : film_aliases(instruction_))
        if (a.from >= 0 && static_cast<std::size_t>(a.from) < vocabulary_size) alias_[static_cast<std::size_t>(a.from)] = a.to;
    label_lut_ = map_.category_lut(vocabulary_size);
    for (std::size_t i = 0; i < vocabulary_size; ++i)
      if (alias_[i] != static_cast<class_id>(i) && alias_[i] >= 0)
        label_lut_[i] = label_lut_[static_cast<std::size_t>(alias_[i])];
    deleted_.assign(map_.plane_size(), 0);
    placed_.reset(map_.plane_size());
    put_place_.reset(map_.plane_size());
    sighted_.assign(map_.plane_size(), 0);
    sighted_class_ = no_class;
    deleted_at_.reset();
    any_deleted_ = false;
    readmissions_ = 0;
    puts_done_ = 0;
    first_place_.reset(map_.plane_size());
    first_zone_.assign(map_.plane_size(), 0);
    first_class_ = no_class;
    restrict_first_ = false;
    hidden_put_ = false;
    hidden_zone_.assign(map_.plane_size(), 0);
    hidden_goal_.assign(map_.plane_size(), 0);
    hidden_goal_cells_.clear();
    held_class_ = put_class_ = put_receptacle_ = no_class;
    navigator_.reset();
    if (valid_instruction_) {
      automaton_.reset(std::move(*list));
    } else {
      automaton_ = subtask_automaton(cfg_.automaton);  // status completed: nothing to do
    }
    search_goal_ = random_cell();
    search_goal_status_ = goal_status::uniform_fallback;
    decisions_since_search_ = 0;
    first_goal_found_decision_.reset();
    unseen_decisions_ = inserted_decisions_ = failed_pickups_ = 0;
    searched_inside_.clear();
    open_classes_.clear();
    opened_to_search_ = no_class;
    inside_check_due_ = close_due_ = false;
    searched_.reset(map_.plane_size());
    last_searched_.reset(map_.plane_size());
    instance_opening_ = instance_opened_ = instance_closing_ = false;
    instance_target_ = no_class;
    instance_step_ = 0;
    instances_exhausted_.clear();
    perceive(first);
  }

  /// True when the episode is over for the agent (its subtasks are done or a limit was reached, or
  /// the instruction could not be expanded into subtasks).
  [[nodiscard]] bool done() const noexcept { return automaton_.status() != episode_status::running; }

  /// The next primitive action. Interactions carry the target mask of the current frame.
  /// @pre !done() (otherwise the stop token is returned).
  [[nodiscard]] action act() {
    if (done()) return action::stop();
    if (opens_to_search()) search_inside_receptacles();
    if (!alternatives_.empty()) reparse_if_target_missing();
    if (hidden_put_) advance_hidden_goal();
    update_first_receptacle_restriction();
    decision_facts facts = facts_for(automaton_.target_class());
    goal_kind goal = goal_kind::none;
    nav_decision step;
    if (automaton_.needs_plan(facts)) {
      goal = build_goal(facts.target_on_map);
      step = navigator_.next_action(map_.plane(index(channel::obstacle)), pose_, goal_view(),
                                                       goal == goal_kind::object);
      facts.plan = to_advice(step, goal == goal_kind::object);
    }
    facts.ahead_free = ahead_free();
    pending_ = automaton_.next(facts);
    action a = pending_.act;
    if (is_interaction(a.kind)) a = attach_mask(a.kind, pending_.target, pending_.mask);
    agent_log_entry e;
    e.decision = automaton_.state().decisions;
    e.subtask_index = pending_.subtask_index;
    e.target = automaton_.target_class();
    e.action = a.kind;
    e.amount = a.amount;
    e.reason = pending_.reason;
    e.goal = goal;
    e.goal_cell = goal == goal_kind::search ? search_goal_ : goal == goal_kind::object ? region_cell_ : cell{-1, -1};
    e.short_term_goal = goal == goal_kind::none ? cell{-1, -1} : step.short_term_goal;
    e.planner_status = step.status;
    e.goal_distance_cells = step.goal_distance_cells;
    e.dilation_degree = navigator_.dilation_degree();
    e.pose = pose_;
    e.target_on_map = facts.target_on_map;
    e.target_in_view = facts.target.pixel_count > 0;
    log_.push_back(e);
    if (facts.target_on_map && !first_goal_found_decision_) first_goal_found_decision_ = automaton_.state().decisions;
    target_on_map_ = facts.target_on_map;
    last_action_ = a;
    return a;
  }

  /// Takes the environment's answer to the last act(): updates success, pose, horizon, masks, the
  /// automaton, then perceives the new frame into the map.
  void observe(const step_result& r) {
    const bool changed = frame_changed(r.obs);
    bool mark_placed = false, mark_put = false, record_open_view = false;
    const outcome_report rep = automaton_.observe({r.success, changed, true});
    agent_log_entry& e = log_.back();
    e.env_success = r.success;
    e.success = rep.success;
    e.error = r.error;
    decisions_log_.push_back({static_cast<std::uint32_t>(e.subtask_index), e.target, e.target_on_map,
                              e.target_in_view, e.action, r.success, r.error});
    if (rep.success) apply_motion(last_action_);
    if (rep.success && last_action_.kind == action_kind::pickup_object) {
      holding_ = true;
      held_class_ = e.target;
      if (hidden_put_) mask_class_.reset();  // target_mask() reads hidden_put_
      hidden_put_ = false;
    }
    if (!r.success && last_action_.kind == action_kind::pickup_object) ++failed_pickups_;
    if (cfg_.place_second_with_first && rep.success && puts_done_ == 0 &&
        instruction_.type == task_type::pick_two_obj_and_place &&
        (last_action_.kind == action_kind::open_object ||
         (last_action_.kind == action_kind::put_object && first_class_ != e.target)))
      record_first_receptacle(e.target, last_action_.mask);  // the mask on the frame it was chosen on
    if (rep.success && last_action_.kind == action_kind::put_object) {
      holding_ = false;
      mark_placed = ++puts_done_ == 1 && instruction_.type == task_type::pick_two_obj_and_place;
      put_class_ = held_class_;
      put_receptacle_ = e.target;
      // Where the object appeared is needed by repick_from_state_receptacle and, for the first
      // put of pick_two_obj_and_place, by exclude_placed_from_view.
      mark_put = (cfg_.repick_from_state_receptacle && changes_state(put_receptacle_)) ||
                 (cfg_.exclude_placed_from_view && mark_placed);
      if (mark_put) {
        // No cells until mark_put_object() below (perceive() reads them): the last put's are stale.
        put_place_.reset(map_.plane_size());
        prev_labels_ = labels_;  // the frame the put was chosen on
        if (cfg_.put_cells_from_frame_change) put_before_rgb_ = prev_rgb_;
      }
      put_view_ = cfg_.pick_up_receptacle_put_into;
      if (put_view_) put_target_mask_ = last_action_.mask;  // the receptacle's pixels on the put's frame
      put_basin_centre_.reset();
      if (cfg_.faucet_nearest_put_basin && put_receptacle_ == sink_basin_id)
        put_basin_centre_ = mean_cell_of(last_action_.mask);  // labels_ and depth are still the put's frame's
      put_mask_.assign(r.obs.height_px * r.obs.width_px, 0);
      (void)put_mask_from_frames(prev_rgb_view(), r.obs.rgb_image(),
                                 make_view(put_mask_.data(), r.obs.height_px, r.obs.width_px), frame_ws_);
    }
    if (!is_interaction(last_action_.kind)) put_view_ = false;  // the view of the put is gone
    if (rep.success && last_action_.kind == action_kind::open_object) {
      open_mask_ = last_action_.mask;
      if (std::find(open_classes_.begin(), open_classes_.end(), e.target) == open_classes_.end()) open_classes_.push_back(e.target);
    }
    if (rep.success && last_action_.kind == action_kind::close_object)
      open_classes_.erase(std::remove(open_classes_.begin(), open_classes_.end(), e.target), open_classes_.end());
    if (rep.delete_nearest_goal_region) delete_nearest_region(automaton_.target_class());
    if (rep.completed_subtask && opened_to_search_ != no_class) {
      const subtask& done_st = automaton_.subtasks()[*rep.completed_subtask];
      if (automaton_.is_inserted(*rep.completed_subtask) && done_st.action == action_kind::open_object) {
        inside_check_due_ = true;  // once the frame inside is mapped: close again unless the target is there
        if (instance_opening_) {
          record_searched_instance(last_action_.mask);  // labels_ and depth are still the Open's frame's
          instance_opened_ = record_open_view = true;
        }
      } else if (done_st.action == action_kind::pickup_object && reopened_later(opened_to_search_))
        close_due_ = true;
    }
    if (rep.goal_changed) new_target();
    if ((opens_to_search() || !alternatives_.empty()) && rep.decision_complete && !rep.goal_changed) {
      // The map is as act() saw it, unless a look-around deletion just changed it.
      const bool on_map = rep.delete_nearest_goal_region ? region_on_map(automaton_.target_class()) : target_on_map_;
      if (!on_map) ++unseen_decisions_;
      ++inserted_decisions_;  // read only while the current subtask is an inserted one
    }
    if (rep.decision_complete && ++decisions_since_search_ >= cfg_.search_resample_decisions) {
      decisions_since_search_ = 0;
      resample_search_goal();
    }
    perceive(r.obs);
    if (record_open_view) record_opened_instance(opened_to_search_, last_action_.mask);
    // After the frame that shows the object on the receptacle is in the map (before it, the map
    // holds the object where it was picked up, so nothing near the receptacle would be marked).
    if (mark_put) {
      mark_put_object();
      if (cfg_.walk_around_hidden_put) record_hidden_put(last_action_.mask);
    }
    if (mark_placed) {
      if (cfg_.exclude_placed_from_view) placed_ = put_place_;  // exactly where it appeared
      else mark_placed_object();
    }
    if (mark_put || mark_placed) mask_class_.reset();  // target_mask() reads put_place_ and placed_
  }

  // ---- what the agent exposes ----

  /// The semantic map.
  [[nodiscard]] const semantic_map& map() const noexcept { return map_; }
  /// The navigation planner (its collision map, last traversable map, dilation degree, wall goal).
  [[nodiscard]] const navigator<>& planner() const noexcept { return navigator_; }
  /// The subtask automaton (its state, subtasks and status).
  [[nodiscard]] const subtask_automaton& automaton() const noexcept { return automaton_; }
  /// The instruction the episode runs on (parsed or given).
  [[nodiscard]] const parsed_instruction& instruction() const noexcept { return instruction_; }
  /// True when the instruction came from the parser (not ground truth).
  [[nodiscard]] bool used_parser() const noexcept { return used_parser_; }
  /// The parser's other readings the agent still keeps (agent_config::reparse_alternatives), most
  /// probable first.
  [[nodiscard]] const std::vector<kept_reading>& alternatives() const noexcept { return alternatives_; }
  /// The changes of reading made in this episode (agent_config::reparse_alternatives), in order.
  [[nodiscard]] const std::vector<reparse_record>& reparses() const noexcept { return reparses_; }
  /// True when the instruction expanded into subtasks (FILM_SPEC §4.3).
  [[nodiscard]] bool valid_instruction() const noexcept { return valid_instruction_; }
  /// The agent's odometry pose (map frame).
  [[nodiscard]] const pose2& pose() const noexcept { return pose_; }
  /// Cells visited, in order (for pictures).
  [[nodiscard]] const std::vector<cell>& path() const noexcept { return path_; }
  /// The current search goal cell.
  [[nodiscard]] cell search_goal() const noexcept { return search_goal_; }
  /// How the current search goal was drawn (e.g. `uniform_fallback` when the policy's grid had no
  /// usable mass on the explorable area; the initial random goal also reports `uniform_fallback`).
  [[nodiscard]] goal_status search_goal_status() const noexcept { return search_goal_status_; }
  /// The last search distribution (N × N, row-major), for pictures.
  [[nodiscard]] const std::array<float, grid_size * grid_size>& search_distribution() const noexcept { return dist_; }
  /// The coarse grid (exploration mask of the last resample).
  [[nodiscard]] const coarse_grid<grid_size>& search_grid() const noexcept { return coarse_; }
  /// One entry per primitive action.
  [[nodiscard]] const std::vector<agent_log_entry>& log() const noexcept { return log_; }
  /// The log in the form eval's error-mode classifier reads (one entry per primitive action).
  [[nodiscard]] const std::vector<decision_record>& decision_records() const noexcept { return decisions_log_; }
  /// Decision at which the current target was first on the map, if it was.
  [[nodiscard]] std::optional<std::size_t> first_goal_found_decision() const noexcept { return first_goal_found_decision_; }
  /// The configuration.
  [[nodiscard]] const agent_config& config() const noexcept { return cfg_; }
  /// The backends (for inspection).
  [[nodiscard]] const D& depth_estimator() const noexcept { return depth_; }
  [[nodiscard]] const S& segmenter() const noexcept { return segmenter_; }  ///< the segmenter
  [[nodiscard]] const P& parser() const noexcept { return parser_; }        ///< the instruction parser
  [[nodiscard]] const Q& search_policy() const noexcept { return policy_; } ///< the search policy

 private:
  static constexpr std::size_t vocabulary_size = alfred_class_count;

  // -- the instruction ----------------------------------------------------------------------
  /// instruction_ and, with agent_config::reparse_alternatives and a parser that ranks its
  /// readings, the parser's next readings (candidates for keep_alternatives()).
  [[nodiscard]] std::vector<parsed_instruction> read_instruction(std::string_view goal,
                                                                 const std::optional<parsed_instruction>& known,
                                                                 std::span<const std::string> steps) {
    std::vector<parsed_instruction> next;
    if (known) {
      instruction_ = *known;
      return next;
    }
    if constexpr (NBestInstructionParser<P>) {
      if (cfg_.reparse_alternatives > 0) {
        std::vector<parsed_instruction> ranked = parser_.parse_n_best(goal, steps, cfg_.reparse_alternatives + 1);
        if (!ranked.empty()) {
          instruction_ = ranked.front();
          next.assign(std::make_move_iterator(ranked.begin() + 1), std::make_move_iterator(ranked.end()));
          return next;
        }
      }
    }
    instruction_ = parse_instruction(parser_, goal, steps);
    return next;
  }
  /// alternatives_: the `candidates` that expand into subtasks and share the instruction's class
  /// aliases (the map's labels are aliased by them), none when the instruction itself does not
  /// expand; adds their categories to `map_cats` (after the instruction's).
  void keep_alternatives(const std::vector<parsed_instruction>& candidates, std::vector<class_id>& map_cats) {
    alternatives_.clear();
    if (!valid_instruction_) return;
    const std::vector<class_alias> aliases = film_aliases(instruction_);
    for (const parsed_instruction& c : candidates) {
      std::optional<subtask_list> l = try_expand(c);
      if (!l || film_aliases(c) != aliases) continue;
      for (const class_id k : instruction_categories(c))
        if (k >= 0 && std::find(map_cats.begin(), map_cats.end(), k) == map_cats.end()) map_cats.push_back(k);
      alternatives_.push_back({c, std::move(*l)});
    }
  }
  /// agent_config::reparse_alternatives, between decisions: when the current target has been off the
  /// map long enough, the first kept reading that continues the episode with another target that is
  /// on the map becomes the instruction.
  void reparse_if_target_missing() {
    if (unseen_decisions_ < cfg_.reparse_after_decisions || !automaton_.between_decisions()) return;
    const class_id missing = automaton_.target_class();
    const std::optional<std::size_t> done = automaton_.template_progress();
    if (!done || region_on_map(missing)) return;
    for (auto it = alternatives_.begin(); it != alternatives_.end(); ++it) {
      if (!automaton_.continues_with(it->subtasks)) continue;
      const class_id next = it->subtasks[*done].object;
      if (next == missing || !region_on_map(next)) continue;
      reparses_.push_back({automaton_.state().decisions, *done, missing, instruction_, it->reading});
      instruction_ = it->reading;
      automaton_.replace_template(std::move(it->subtasks));
      alternatives_.erase(it);
      policy_channels_ = map_.channels();  // the instruction's classes may lie among the added ones
      mask_class_.reset();                 // target_mask() reads instruction_
      new_target();
      return;
    }
  }

  // -- perception and mapping --------------------------------------------------------------
  void perceive(const observation& obs) {
    const std::size_t h = obs.height_px, w = obs.width_px, n = h * w;
    mask_class_.reset();
    depth_buf_.resize(n);
    labels_.resize(n);
    instances_.resize(n);
    depth_.estimate_depth(obs, make_view(depth_buf_.data(), h, w));
    segmenter_.segment(obs, {make_view(labels_.data(), h, w), make_view(instances_.data(), h, w)});
    for (auto& l : labels_) l = aliased(l);
    // FILM_SPEC §1.2: while holding an object, near pixels (the object itself) are not mapped.
    if (holding_)
      for (auto& d : depth_buf_)
        if (d < cfg_.held_object_near_m) d = std::numeric_limits<float>::quiet_NaN();
    frame_h_ = h;
    frame_w_ = w;
    if (camera_.width_px != w || camera_.height_px != h) camera_ = pinhole_camera::from_hfov(w, h, cfg_.hfov_deg);
    depth_frame f;
    f.depth = make_view(static_cast<const float*>(depth_buf_.data()), h, w);
    f.labels = make_view(static_cast<const std::int32_t*>(labels_.data()), h, w);
    f.camera = camera_;
    f.horizon_deg = automaton_.state().horizon_deg;
    f.label_to_category = label_lut_;
    (void)projector_.project(f, pose_, map_, proj_ws_);
    map_.mark_agent(pose_);
    project_target_in_view();
    prev_rgb_ = obs.rgb;
  }

  [[nodiscard]] bool frame_changed(const observation& now) {
    if (prev_rgb_.size() != now.rgb.size()) return true;
    return frame_change_success(prev_rgb_view(), now.rgb_image(), frame_ws_, cfg_.frame_change_px);
  }
  [[nodiscard]] rgb_view prev_rgb_view() const noexcept {
    return make_view(static_cast<const std::uint8_t*>(prev_rgb_.data()), frame_h_, frame_w_, std::size_t{3});
  }

  void apply_motion(const action& a) {
    switch (a.kind) {
      case action_kind::move_ahead: pose_ = apply_odometry(pose_, a.amount / 100.0, 0.0, 0.0); break;
      case action_kind::rotate_left: pose_ = apply_odometry(pose_, 0.0, 0.0, a.amount); break;
      case action_kind::rotate_right: pose_ = apply_odometry(pose_, 0.0, 0.0, -a.amount); break;
      default: return;
    }
    const cell c = cfg_.grid.clamp(cfg_.grid.to_cell(pose_));
    if (path_.empty() || !(path_.back() == c)) path_.push_back(c);
  }

  // -- facts and masks ---------------------------------------------------------------------
  /// target_mask(cls) of the current frame, computed once per frame and class (the sighting, the
  /// decision's facts and the interaction's mask read the same one). perceive() and every change of
  /// what target_mask() excludes (placed_, put_place_) make it stale.
  [[nodiscard]] const std::vector<std::uint8_t>& frame_target_mask(class_id cls) {
    if (!mask_class_ || *mask_class_ != cls) {
      target_mask(cls, mask_buf_);
      mask_class_ = cls;
    }
    return mask_buf_;
  }
  /// The mask of the largest instance of class `cls` in the current frame (FILM_SPEC §5.2).
  void target_mask(class_id cls, std::vector<std::uint8_t>& out) {
    const std::size_t n = labels_.size();
    out.assign(n, 0);
    if (cls < 0) return;
    const class_id want = aliased(cls);
    counts_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (labels_[i] != want || instances_[i] < 0) continue;
      const auto k = static_cast<std::size_t>(instances_[i]);
      if (k >= counts_.size()) counts_.resize(k + 1, 0);
      ++counts_[k];
    }
    if (counts_.empty()) return;
    if (cfg_.exclude_placed_from_view && puts_done_ > 0 && cls == instruction_.object_target &&
        instruction_.type == task_type::pick_two_obj_and_place)
      drop_placed_instances(want);
    if (repicks_changed_object(cls)) keep_instances_in_receptacle(want);
    if (hidden_repick(cls)) keep_instances_on(want, hidden_zone_);  // walk_around_hidden_put: only one in the receptacle
    if (restricts_to_first(cls)) keep_first_receptacle(want);
    if (put_view_ && !holding_ && cls == put_receptacle_) keep_most_overlapping(want, put_target_mask_);
    if (cls == faucet_id && put_basin_centre_) keep_nearest_instance(want, *put_basin_centre_);  // set by a SinkBasin put
    if (instance_opening_ && cls == opened_to_search_) drop_instances_at(want, searched_);  // search_inside_instances
    if (instance_closing_ && cls == automaton_.current_subtask().object) keep_instance_at(want, last_searched_, true);
    const auto best = static_cast<std::int32_t>(std::max_element(counts_.begin(), counts_.end()) - counts_.begin());
    if (counts_[static_cast<std::size_t>(best)] == 0) return;
    for (std::size_t i = 0; i < n; ++i) out[i] = (labels_[i] == want && instances_[i] == best) ? 1 : 0;
  }

  /// Calls `f(pixel index, map cell)` for every pixel of the current frame with a depth for which
  /// `keep(pixel index)` holds. The pixel's map point comes from its planar depth, the camera model,
  /// the tracked horizon and the odometry pose (the cell may be off the grid).
  template <class Keep, class F>
  void for_each_pixel_cell(Keep&& keep, F&& f) const {
    for_each_pixel_point(std::forward<Keep>(keep), [&](std::size_t i, cell c, double) { f(i, c); });
  }
  /// for_each_pixel_cell() with the point's height above the floor: `f(pixel index, map cell,
  /// height in metres)`.
  template <class Keep, class F>
  void for_each_pixel_point(Keep&& keep, F&& f) const {
    const std::size_t n = labels_.size(), w = frame_w_;
    const camera_tilt tilt(automaton_.state().horizon_deg, cfg_.projection.camera_height_m);
    const double t = deg_to_rad(pose_.theta_deg), ct = std::cos(t), st = std::sin(t);
    for (std::size_t i = 0; i < n; ++i) {
      if (!keep(i)) continue;
      const double d = depth_buf_[i];
      if (!(d >= 0.0)) continue;  // NaN: no point
      // Level agent frame (x right, y ahead), then the odometry pose.
      const camera_point p = tilt.apply(camera_.back_project(static_cast<double>(i / w), static_cast<double>(i % w), d));
      f(i, cfg_.grid.to_cell(pose_.x_m + p.y_m * ct + p.x_m * st, pose_.y_m + p.y_m * st - p.x_m * ct), p.z_m);
    }
  }
  /// for_each_pixel_point() over the pixels of the instances of label `want`: `f(instance, map
  /// cell, height in metres)`.
  template <class F>
  void for_each_instance_point(class_id want, F&& f) const {
    for_each_pixel_point([&](std::size_t i) { return labels_[i] == want && instances_[i] >= 0; },
                         [&](std::size_t i, cell c, double z) { f(static_cast<std::size_t>(instances_[i]), c, z); });
  }
  /// True when `c` or one of its 8 neighbours is set in `cells` (a map plane).
  [[nodiscard]] bool near_set(const std::vector<std::uint8_t>& cells, cell c) const noexcept {
    return detail::any_in_neighbourhood(c, static_cast<std::int64_t>(map_.rows()), static_cast<std::int64_t>(map_.cols()),
                                        [&](std::size_t j) { return cells[j] != 0; });
  }
  /// Per instance of label `want` in the frame: whether most of its pixels (with depth) lie within
  /// one cell of `cells`. Fills on_cells_ (indexed like counts_).
  void instances_on(class_id want, const std::vector<std::uint8_t>& cells) {
    hits_.assign(counts_.size(), 0);
    seen_.assign(counts_.size(), 0);
    for_each_instance_point(want, [&](std::size_t k, cell c, double) {
      ++seen_[k];
      hits_[k] += near_set(cells, c) ? 1 : 0;
    });
    on_cells_.assign(counts_.size(), 0);
    for (std::size_t k = 0; k < counts_.size(); ++k) on_cells_[k] = seen_[k] > 0 && 2 * hits_[k] > seen_[k];
  }
  /// agent_config::pick_up_receptacle_put_into: keeps (in counts_) only the instance of `want` with
  /// the most pixels in `mask` (a frame mask of the same view); FILM's rule when none has any.
  void keep_most_overlapping(class_id want, const std::vector<std::uint8_t>& mask) {
    if (counts_.empty()) return;
    const std::optional<std::size_t> best = most_overlapping_instance(want, mask);
    if (!best) return;
    for (std::size_t k = 0; k < counts_.size(); ++k)
      if (k != *best) counts_[k] = 0;
  }
  /// The instance of label `want` with the most pixels in `mask` (a frame mask of the current
  /// view; ties: the lowest instance), nullopt when none has any.
  [[nodiscard]] std::optional<std::size_t> most_overlapping_instance(class_id want, const std::vector<std::uint8_t>& mask) {
    if (mask.size() != labels_.size()) return std::nullopt;
    hits_.clear();
    for (std::size_t i = 0; i < labels_.size(); ++i) {
      if (mask[i] == 0 || labels_[i] != want || instances_[i] < 0) continue;
      const auto k = static_cast<std::size_t>(instances_[i]);
      if (k >= hits_.size()) hits_.resize(k + 1, 0);
      ++hits_[k];
    }
    if (hits_.empty()) return std::nullopt;
    return static_cast<std::size_t>(std::max_element(hits_.begin(), hits_.end()) - hits_.begin());
  }
  /// Per instance of label `want` in the frame: how many of its pixels (with depth) lie where
  /// `place` was seen (seen_place::near() with `same_place_height_tolerance_m`). Fills seen_ and
  /// hits_ (indexed like counts_).
  void place_hits(class_id want, const detail::seen_place& place) {
    hits_.assign(counts_.size(), 0);
    seen_.assign(counts_.size(), 0);
    const auto tol = static_cast<float>(cfg_.same_place_height_tolerance_m);
    const auto cols = static_cast<std::int64_t>(map_.cols());
    for_each_instance_point(want, [&](std::size_t k, cell c, double z) {
      ++seen_[k];
      hits_[k] += place.near(c, static_cast<float>(z), tol, cols) ? 1 : 0;
    });
  }
  /// Whether instance k (after place_hits()) has at least `same_place_min_overlap` of its pixels
  /// where the place was seen.
  [[nodiscard]] bool at_place(std::size_t k) const noexcept {
    return hits_[k] > 0 && static_cast<double>(hits_[k]) >= cfg_.same_place_min_overlap * static_cast<double>(seen_[k]);
  }
  /// The mean map cell (row, column) of the pixels of `mask` on the current frame that have a depth
  /// and project onto the grid; nullopt when none does.
  [[nodiscard]] std::optional<std::pair<double, double>> mean_cell_of(const std::vector<std::uint8_t>& mask) const {
    if (mask.size() != labels_.size()) return std::nullopt;
    double sr = 0.0, sc = 0.0;
    std::size_t n = 0;
    for_each_pixel_cell([&](std::size_t i) { return mask[i] != 0; },
                        [&](std::size_t, cell c) {
                          if (!map_.geometry().contains(c)) return;
                          sr += static_cast<double>(c.row), sc += static_cast<double>(c.col), ++n;
                        });
    if (n == 0) return std::nullopt;
    return std::pair{sr / static_cast<double>(n), sc / static_cast<double>(n)};
  }
  /// agent_config::faucet_nearest_put_basin: keeps (in counts_) only the instance of `want` whose
  /// pixels' mean map cell is nearest to `centre` (row, column); FILM's rule when no instance has
  /// a pixel with depth.
  void keep_nearest_instance(class_id want, std::pair<double, double> centre) {
    hits_.assign(counts_.size(), 0);
    sum_row_.assign(counts_.size(), 0.0);
    sum_col_.assign(counts_.size(), 0.0);
    for_each_instance_point(want, [&](std::size_t k, cell c, double) {
      ++hits_[k];
      sum_row_[k] += static_cast<double>(c.row);
      sum_col_[k] += static_cast<double>(c.col);
    });
    std::optional<std::size_t> best;
    double best_d2 = 0.0;
    for (std::size_t k = 0; k < counts_.size(); ++k) {
      if (counts_[k] == 0 || hits_[k] == 0) continue;
      const double n = static_cast<double>(hits_[k]);
      const double dr = sum_row_[k] / n - centre.first, dc = sum_col_[k] / n - centre.second;
      if (!best || dr * dr + dc * dc < best_d2) best = k, best_d2 = dr * dr + dc * dc;
    }
    if (!best) return;
    for (std::size_t k = 0; k < counts_.size(); ++k)
      if (k != *best) counts_[k] = 0;
  }
  /// agent_config::exclude_placed_from_view: drops (counts_[k] = 0) the instances of `want` that lie
  /// where the placed object appeared (at_place()). When it appeared nowhere in view (the put left
  /// it out of the frame), with agent_config::placed_unseen_on_first_receptacle, those lying on the
  /// first receptacle: most of their pixels within one cell of first_receptacle_region() (with
  /// place_second_with_first, which records where that receptacle was seen). Not for a drawer or
  /// cabinet: closed again after the put, it hides the object, and what stands on the furniture
  /// above it projects onto its cells.
  void drop_placed_instances(class_id want) {
    if (placed_.any) {
      place_hits(want, placed_);
      for (std::size_t k = 0; k < counts_.size(); ++k)
        if (at_place(k)) counts_[k] = 0;
      return;
    }
    // A receptacle FILM opens to place into is closed again (§4.3): what it holds is out of view.
    if (!cfg_.placed_unseen_on_first_receptacle || !first_place_.any || needs_open_to_place(first_class_) ||
        !first_receptacle_region())
      return;
    instances_on(want, first_region_);
    for (std::size_t k = 0; k < counts_.size(); ++k)
      if (on_cells_[k]) counts_[k] = 0;
  }
  /// The cells of the first receptacle's class on the map (its channel) 8-connected to where that
  /// receptacle was seen (first_zone_: first_place_'s cells and their neighbours): the whole table
  /// or counter top, of which the put's frame may have shown a corner. Into first_region_; false when the class has no channel.
  bool first_receptacle_region() {
    const auto ch = channel_for(first_class_);
    if (!ch) return false;
    const float* m = map_.channel_data(*ch);
    const std::size_t n = map_.plane_size(), cols = map_.cols();
    first_region_.assign(n, 0);
    fill_stack_.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (first_zone_[i] && m[i] > 0.0f) {
        first_region_[i] = 1;
        fill_stack_.push_back(i);
      }
    while (!fill_stack_.empty()) {
      const std::size_t i = fill_stack_.back();
      fill_stack_.pop_back();
      const std::size_t r = i / cols, c = i % cols;
      for (std::size_t rr = r > 0 ? r - 1 : r; rr <= std::min(r + 1, n / cols - 1); ++rr)
        for (std::size_t cc = c > 0 ? c - 1 : c; cc <= std::min(c + 1, cols - 1); ++cc) {
          const std::size_t j = rr * cols + cc;
          if (!first_region_[j] && m[j] > 0.0f) {
            first_region_[j] = 1;
            fill_stack_.push_back(j);
          }
        }
    }
    return true;
  }
  /// agent_config::repick_from_state_receptacle: whether a pickup of `cls` now takes the object
  /// whose state the last put changed (a heat, cool or clean task; pick_two_obj_and_place's second
  /// object is another instance, even when the first went into a fridge).
  [[nodiscard]] bool repicks_changed_object(class_id cls) const noexcept {
    const task_type t = instruction_.type;
    return cfg_.repick_from_state_receptacle && put_class_ >= 0 && cls == put_class_ && changes_state(put_receptacle_) &&
           (t == task_type::pick_heat_then_place_in_recep || t == task_type::pick_cool_then_place_in_recep ||
            t == task_type::pick_clean_then_place_in_recep);
  }
  /// agent_config::repick_from_state_receptacle: only the instances of `want` whose pixels mostly
  /// lie within one cell of where the put object appeared (put_place_'s cells). When it appeared
  /// somewhere but no instance in view lies there, none: another instance of the class has not
  /// changed state, so picking it up can only fail the goal (with learned perception the object is
  /// often missed on one frame and found on the next). With no such cells (the put left it out of
  /// view: walk_around_hidden_put), FILM's rule.
  void keep_instances_in_receptacle(class_id want) {
    if (put_place_.any) keep_instances_on(want, put_place_.cells);
  }
  /// Keeps (in counts_) only the instances of `want` that lie on `cells` (instances_on()); none
  /// when no instance does.
  void keep_instances_on(class_id want, const std::vector<std::uint8_t>& cells) {
    instances_on(want, cells);
    for (std::size_t k = 0; k < counts_.size(); ++k)
      if (!on_cells_[k]) counts_[k] = 0;
  }
  /// agent_config::place_second_with_first, while restricts_to_first(): keeps (in counts_) only the
  /// instance of `want` with the most pixels where the first receptacle was seen, if it is there
  /// (at_place()); none otherwise (the first receptacle is not in view: putting into another
  /// instance fails ALFRED's goal). Heights tell apart stacked shelves and drawers, which share
  /// their map cells.
  void keep_first_receptacle(class_id want) { keep_instance_at(want, first_place_, true); }
  /// Keeps (in counts_) only the instance of `want` with the most pixels where `place` was seen, if
  /// it is there (at_place()); otherwise none when `or_none`, else every instance (FILM's rule).
  void keep_instance_at(class_id want, const detail::seen_place& place, bool or_none) {
    place_hits(want, place);
    const auto best = static_cast<std::size_t>(std::max_element(hits_.begin(), hits_.end()) - hits_.begin());
    const bool found = at_place(best);
    if (!found && !or_none) return;
    for (std::size_t k = 0; k < counts_.size(); ++k)
      if (k != best || !found) counts_[k] = 0;
  }
  /// Drops (from counts_) the instances of `want` with at_place() on `place`.
  void drop_instances_at(class_id want, const detail::seen_place& place) {
    if (!place.any) return;
    place_hits(want, place);
    for (std::size_t k = 0; k < counts_.size(); ++k)
      if (at_place(k)) counts_[k] = 0;
  }
  /// agent_config::place_second_with_first: where the pixels of `mask` (the first receptacle's
  /// interaction mask, on the current frame) were seen, and, dilated by one cell, its cells' zone.
  void record_first_receptacle(class_id cls, const std::vector<std::uint8_t>& mask) {
    if (cls < 0 || mask.size() != labels_.size()) return;
    first_place_.reset(map_.plane_size());
    for_each_pixel_point([&](std::size_t i) { return mask[i] != 0; },
                         [&](std::size_t, cell c, double height_m) {
                           if (map_.geometry().contains(c)) first_place_.add(map_.geometry().index(c), static_cast<float>(height_m));
                         });
    first_class_ = first_place_.any ? cls : no_class;
    const std::size_t rows = map_.rows(), cols = map_.cols();
    dilate_square(make_view(static_cast<const std::uint8_t*>(first_place_.cells.data()), rows, cols),
                  make_view(first_zone_.data(), rows, cols), 3, morph_ws_);  // the cells and their 8 neighbours
  }
  /// Whether the goal region and target of class `cls` are restricted to the first receptacle now.
  [[nodiscard]] bool restricts_to_first(class_id cls) const noexcept { return restrict_first_ && cls == first_class_; }
  /// Once per decision: restrict after the first put while some of the class's region (FILM's
  /// rules: channel, sightings, minus deletions) lies in the first receptacle's zone.
  void update_first_receptacle_restriction() {
    const class_id cls = automaton_.target_class();
    const bool was = restrict_first_;
    restrict_first_ = false;
    if (cfg_.place_second_with_first && puts_done_ >= 1 && cls >= 0 && cls == first_class_) {
      const region_test in_region = region_of(cls);
      for (std::size_t i = 0; i < map_.plane_size() && !restrict_first_; ++i)
        restrict_first_ = first_zone_[i] && in_region(i);
    }
    if (restrict_first_ != was) mask_class_.reset();  // target_mask() reads restrict_first_
  }
  // The receptacles whose contents change state, as compile-time ids.
  static constexpr class_id sink_basin_id = *find_alfred_class("SinkBasin");
  static constexpr class_id microwave_id = *find_alfred_class("Microwave");
  static constexpr class_id fridge_id = *find_alfred_class("Fridge");
  static constexpr class_id faucet_id = *find_alfred_class("Faucet");
  /// The receptacles whose contents change state: SinkBasin (clean), Microwave (heat), Fridge (cool).
  [[nodiscard]] static bool changes_state(class_id c) noexcept {
    return c == sink_basin_id || c == microwave_id || c == fridge_id;
  }
  /// After a put into a state-changing receptacle (SinkBasin, Microwave, Fridge) or pick_two's
  /// first put, once the frame after the put is perceived: where the pixels segmented as the put
  /// object's class that were not that class in the frame before (prev_labels_) were seen — where
  /// the object appeared (put_place_). With agent_config::put_cells_from_frame_change, only those
  /// pixels whose colour changed too.
  void mark_put_object() {
    put_place_.reset(map_.plane_size());
    const class_id want = aliased(put_class_);
    if (prev_labels_.size() != labels_.size()) return;
    const auto mark = [&](std::size_t, cell c, double height_m) {
      if (map_.geometry().contains(c)) put_place_.add(map_.geometry().index(c), static_cast<float>(height_m));
    };
    // prev_rgb_ is the frame after the put here, put_before_rgb_ the one it was chosen on.
    const bool frames = cfg_.put_cells_from_frame_change && put_before_rgb_.size() == prev_rgb_.size();
    const auto changed = [&](std::size_t i) {
      return put_before_rgb_[3 * i] != prev_rgb_[3 * i] || put_before_rgb_[3 * i + 1] != prev_rgb_[3 * i + 1] ||
             put_before_rgb_[3 * i + 2] != prev_rgb_[3 * i + 2];
    };
    // A segmenter that missed an instance on the frame before (learned perception) makes it look
    // new; where the object appeared, the colour changed as well.
    for_each_pixel_point([&](std::size_t i) { return labels_[i] == want && prev_labels_[i] != want && (!frames || changed(i)); },
                         mark);
    // agent_config::put_cells_from_frame_change: the segmenter did not label the object where it
    // appeared (missed, eroded, mostly out of view); the pixels whose colour changed are where it is.
    if (!put_place_.any && frames) for_each_pixel_point(changed, mark);
  }


  /// agent_config::walk_around_hidden_put: after a put into a Fridge or Microwave whose object did
  /// not appear in view (put_place_ empty). The receptacle's centre C is the mean of its class's map
  /// cells within 1.5 m of the put mask's cells (its pixels, projected); the object is then looked
  /// for within 0.75 m of C (`hidden_zone_`), from three places around C at the agent's distance
  /// (at least 0.6 m): 90° to one side of where the agent stood at the put, 90° to the other, then
  /// opposite, in turn.
  void record_hidden_put(const std::vector<std::uint8_t>& mask) {
    static constexpr double centre_reach_cells = 30.0, zone_cells = 15.0;  // 1.5 m, 0.75 m
    hidden_put_ = false;
    const bool inside = put_receptacle_ == fridge_id || put_receptacle_ == microwave_id;
    if (!inside || mask.size() != labels_.size() || put_place_.any) return;
    double fr = 0, fc = 0;
    std::size_t fn = 0;
    for_each_pixel_cell([&](std::size_t i) { return mask[i] != 0; },
                        [&](std::size_t, cell c) {
                          if (!map_.geometry().contains(c)) return;
                          fr += c.row, fc += c.col, ++fn;
                        });
    if (fn == 0) return;
    fr /= static_cast<double>(fn), fc /= static_cast<double>(fn);
    double cr = 0, cc = 0;
    std::size_t cn = 0;
    if (const float* p = channel_or_null(put_receptacle_))
      for (std::size_t i = 0; i < map_.plane_size(); ++i) {
        const auto [r, c] = row_col(i);
        if (p[i] > 0.0f && std::hypot(r - fr, c - fc) <= centre_reach_cells) cr += r, cc += c, ++cn;
      }
    hidden_centre_r_ = cn > 0 ? cr / static_cast<double>(cn) : fr;
    hidden_centre_c_ = cn > 0 ? cc / static_cast<double>(cn) : fc;
    const cell at = map_.geometry().clamp(map_.geometry().to_cell(pose_));
    hidden_from_r_ = at.row - hidden_centre_r_;
    hidden_from_c_ = at.col - hidden_centre_c_;
    for (std::size_t i = 0; i < map_.plane_size(); ++i) {
      const auto [r, c] = row_col(i);
      hidden_zone_[i] = std::hypot(r - hidden_centre_r_, c - hidden_centre_c_) <= zone_cells ? 1 : 0;
    }
    hidden_side_ = 0;
    hidden_put_ = true;
    set_hidden_goal();
  }
  /// The goal disk (radius 2 cells) of the current side to look from (walk_around_hidden_put): the
  /// agent's offset from the receptacle's centre at the put, rotated by 90°, −90° or 180°.
  void set_hidden_goal() {
    static constexpr double min_distance_cells = 12.0, goal_radius_cells = 2.0;  // 0.6 m, 0.1 m
    static constexpr double turns[3][2] = {{0.0, 1.0}, {0.0, -1.0}, {-1.0, 0.0}};  // cos, sin of the rotation
    const double len = std::hypot(hidden_from_r_, hidden_from_c_), dist = std::max(len, min_distance_cells);
    const double ur = len > 0 ? hidden_from_r_ / len : 1.0, uc = len > 0 ? hidden_from_c_ / len : 0.0;
    const double co = turns[hidden_side_][0], si = turns[hidden_side_][1];
    const double gr = hidden_centre_r_ + dist * (co * ur - si * uc), gc = hidden_centre_c_ + dist * (si * ur + co * uc);
    for (const std::size_t i : hidden_goal_cells_) hidden_goal_[i] = 0;
    hidden_goal_cells_.clear();
    // The disk's bounding box, clamped to the map.
    const auto first = [](double centre) {
      return std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil(centre - goal_radius_cells)));
    };
    const auto last = [](double centre, std::size_t n) {
      return std::min<std::int64_t>(static_cast<std::int64_t>(n) - 1, static_cast<std::int64_t>(std::floor(centre + goal_radius_cells)));
    };
    for (std::int64_t r = first(gr); r <= last(gr, map_.rows()); ++r)
      for (std::int64_t c = first(gc); c <= last(gc, map_.cols()); ++c)
        if (std::hypot(static_cast<double>(r) - gr, static_cast<double>(c) - gc) <= goal_radius_cells) {
          const auto i = static_cast<std::size_t>(r) * map_.cols() + static_cast<std::size_t>(c);
          hidden_goal_[i] = 1;
          hidden_goal_cells_.push_back(i);
        }
  }
  /// Before each decision: once the current side's goal is deleted after a look-around that did not
  /// show the object, the next side; after the third, FILM's rules again.
  void advance_hidden_goal() {
    if (!hidden_repick(automaton_.target_class())) return;
    for (const std::size_t i : hidden_goal_cells_)
      if (!deleted_[i]) return;
    mask_class_.reset();
    if (++hidden_side_ >= 3) {
      hidden_put_ = false;
      return;
    }
    set_hidden_goal();
  }
  /// The row and column of map cell index `i`, as doubles.
  [[nodiscard]] std::pair<double, double> row_col(std::size_t i) const noexcept {
    return {static_cast<double>(i / map_.cols()), static_cast<double>(i % map_.cols())};
  }
  /// True while the pickup of the hidden put object keeps to its receptacle (walk_around_hidden_put).
  [[nodiscard]] bool hidden_repick(class_id cls) const noexcept { return hidden_put_ && cls >= 0 && cls == put_class_; }

  [[nodiscard]] decision_facts facts_for(class_id cls) {
    decision_facts f;
    f.target_on_map = region_on_map(cls);
    f.target = target_stats(frame_target_mask(cls));
    return f;
  }
  /// The automaton's mask facts of a target mask in the current frame; min_depth_m is the distance
  /// the visibility test (§5.2) compares, the capsule distance with visibility_capsule_distance.
  [[nodiscard]] mask_stats target_stats(const std::vector<std::uint8_t>& frame_mask) const {
    const auto mask = make_view(frame_mask.data(), frame_h_, frame_w_);
    const auto depth = make_view(static_cast<const float*>(depth_buf_.data()), frame_h_, frame_w_);
    mask_stats st = compute_mask_stats(mask, depth);
    if (cfg_.visibility_capsule_distance && st.pixel_count > 0)  // not FILM's test (agent_config)
      st.min_depth_m = min_capsule_distance(mask, depth, camera_, automaton_.state().horizon_deg,
                                            cfg_.projection.camera_height_m);
    return st;
  }

  [[nodiscard]] action attach_mask(action_kind kind, class_id cls, mask_source src) {
    const std::vector<std::uint8_t>* m = nullptr;
    if (src == mask_source::open_mask && !open_mask_.empty()) m = &open_mask_;
    else if (src == mask_source::put_mask && !put_mask_.empty()) m = &put_mask_;
    else m = &frame_target_mask(cls);
    return action::interact(kind, make_view(m->data(), frame_h_, frame_w_));
  }

  // -- agent_config::search_inside_receptacles (not FILM) -----------------------------------
  /// True when either search-inside trigger is configured.
  [[nodiscard]] bool opens_to_search() const noexcept {
    return !cfg_.search_inside_receptacles.empty() || !cfg_.failed_pickup_receptacles.empty() ||
           !cfg_.search_inside_instances.empty();
  }
  /// Between decisions: inserts the Close of the receptacle opened to search when it is due, or the
  /// Open of a receptacle to search when the current target has been missing long enough.
  void search_inside_receptacles() {
    if (!automaton_.between_decisions()) return;
    if (automaton_.is_inserted(automaton_.state().pointer) && inserted_decisions_ >= cfg_.search_inside_give_up_decisions) {
      if (automaton_.current_subtask().action == action_kind::open_object) {  // never opened
        if (instance_opening_) instances_exhausted_.push_back(opened_to_search_);  // none left within reach
        opened_to_search_ = no_class;
      }
      automaton_.drop_inserted_subtask();
      new_target();
      return;  // the resumed subtask may start with a horizon change: not between decisions any more
    }
    const subtask cur = automaton_.current_subtask();
    if (inside_check_due_) {  // the receptacle is open and its inside mapped
      inside_check_due_ = false;
      if (!region_on_map(cur.object)) close_due_ = true;
    }
    if (close_due_) {
      close_due_ = false;
      insert_subtask({opened_to_search_, action_kind::close_object, false});
      instance_closing_ = instance_opened_;  // close that instance, not another one in view
      instance_opened_ = false;
      opened_to_search_ = no_class;
      return;
    }
    if (opened_to_search_ != no_class) return;
    // Seen but not picked up: the target lies inside a closed receptacle whose region touches its own.
    const bool failed_inside = cfg_.search_inside_after_failed_pickups > 0 && cur.action == action_kind::pickup_object &&
                               failed_pickups_ >= cfg_.search_inside_after_failed_pickups && !hidden_repick(cur.object);
    if (!failed_inside) {
      if (cur.action != action_kind::pickup_object && cur.action != action_kind::slice_object &&
          cur.action != action_kind::put_object)
        return;
      if (region_on_map(cur.object)) return;
    }
    const auto try_open = [&](class_id r) {
      if (r == cur.object || !can_hold(r, cur.object) || !region_on_map(r)) return false;
      if (failed_inside && !regions_touch(cur.object, r)) return false;
      if (std::find(open_classes_.begin(), open_classes_.end(), r) != open_classes_.end()) return false;  // open already
      if (std::find(searched_inside_.begin(), searched_inside_.end(), r) != searched_inside_.end()) return false;
      searched_inside_.push_back(r);
      opened_to_search_ = r;
      insert_subtask({r, action_kind::open_object, true});
      return true;
    };
    if (failed_inside || unseen_decisions_ >= cfg_.search_inside_after_decisions)
      for (const class_id r : cfg_.search_inside_receptacles)
        if (try_open(r)) return;
    if (failed_inside) {
      for (const class_id r : cfg_.failed_pickup_receptacles)
        if (try_open(r)) return;
      return;
    }
    open_next_instance(cur);
  }
  /// agent_config::search_inside_instances: inserts the Open of the next instance to search for
  /// `cur`'s target, at once when an instance search for this subtask runs already.
  void open_next_instance(const subtask& cur) {
    if (cfg_.search_inside_instances.empty()) return;
    if (cur.action != action_kind::pickup_object && cur.action != action_kind::slice_object) return;
    if (cfg_.search_instances_below_failures > 0 && automaton_.state().failures >= cfg_.search_instances_below_failures)
      return;
    const std::optional<std::size_t> step = automaton_.template_progress();
    if (!step) return;
    const bool running = instance_target_ == cur.object && instance_step_ == *step;
    if (!running) {
      // With the parser's other readings kept, a reading that fits the scene is tried first (the
      // reparse runs after this in act(), at reparse_after_decisions).
      const std::size_t after = alternatives_.empty() ? cfg_.search_instances_after_decisions
                                                      : std::max(cfg_.search_instances_after_decisions, cfg_.reparse_after_decisions + 1);
      if (unseen_decisions_ < after) return;
      instance_target_ = cur.object;
      instance_step_ = *step;
      instances_exhausted_.clear();
    }
    for (const class_id r : cfg_.search_inside_instances) {
      if (r == cur.object || !can_hold(r, cur.object) || !region_on_map(r)) continue;
      if (std::find(instances_exhausted_.begin(), instances_exhausted_.end(), r) != instances_exhausted_.end()) continue;
      opened_to_search_ = r;
      insert_subtask({r, action_kind::open_object, true});
      instance_opening_ = true;
      return;
    }
  }
  /// agent_config::search_inside_instances: where the pixels of `mask` (the Open's interaction
  /// mask, on the frame it was chosen on) were seen, into the searched instances and the last one.
  void record_searched_instance(const std::vector<std::uint8_t>& mask) {
    last_searched_.reset(map_.plane_size());
    if (mask.size() == labels_.size()) add_searched_points([&](std::size_t i) { return mask[i] != 0; });
  }
  /// On the first frame after that Open: the same for the instance of `cls` that covers most of
  /// `mask` (the opened instance, its door and inside now in view, as later frames show it).
  void record_opened_instance(class_id cls, const std::vector<std::uint8_t>& mask) {
    if (cls < 0) return;
    const class_id want = aliased(cls);
    const std::optional<std::size_t> best = most_overlapping_instance(want, mask);
    if (!best) return;
    const auto k = static_cast<std::int32_t>(*best);
    add_searched_points([&](std::size_t i) { return labels_[i] == want && instances_[i] == k; });
  }
  /// Adds the points of the pixels for which `keep(pixel index)` holds to searched_ and last_searched_.
  template <class Keep>
  void add_searched_points(Keep&& keep) {
    for_each_pixel_point(std::forward<Keep>(keep), [&](std::size_t, cell c, double height_m) {
      if (!map_.geometry().contains(c)) return;
      const std::size_t j = map_.geometry().index(c);
      searched_.add(j, static_cast<float>(height_m));
      last_searched_.add(j, static_cast<float>(height_m));
    });
  }

  /// True when a subtask after the current one opens `r` (so it must be closed before).
  [[nodiscard]] bool reopened_later(class_id r) const {
    const auto& l = automaton_.subtasks();
    for (std::size_t i = automaton_.state().pointer; i < l.size(); ++i)
      if (l[i].object == r && l[i].action == action_kind::open_object) return true;
    return false;
  }

  void insert_subtask(const subtask& s) {
    automaton_.insert_subtask(s);
    new_target();
  }
  // The current subtask changed outside the automaton's own advance: as at a goal change.
  void new_target() {
    std::fill(deleted_.begin(), deleted_.end(), std::uint8_t{0});
    deleted_at_.reset();
    any_deleted_ = false;
    readmissions_ = 0;
    navigator_.new_goal();
    unseen_decisions_ = 0;
    inserted_decisions_ = 0;
    failed_pickups_ = 0;
    instance_opening_ = instance_closing_ = false;
    mask_class_.reset();  // target_mask() reads instance_opening_ and instance_closing_
  }

  // -- goals -------------------------------------------------------------------------------
  /// The map channel of class `cls` (through FILM's aliases), nullptr when it has none.
  [[nodiscard]] const float* channel_or_null(class_id cls) const {
    const auto ch = channel_for(cls);
    return ch ? map_.channel_data(*ch) : nullptr;
  }
  /// "Is map cell i in class cls's region", with what depends only on the class decided once, for
  /// the per-cell loops. The region: the class's channel cells, plus where it was seen as the
  /// current target (agent_config::target_sighting); minus cells deleted after a look-around
  /// (§1.11) and, while the object is the target, the placed first object of
  /// pick_two_obj_and_place; within the first receptacle's zone while that restriction holds.
  /// While a hidden put is repicked (agent_config::walk_around_hidden_put), the goal disk of the
  /// current side instead.
  struct region_test {
    const agent& self;
    const float* channel;  // nullptr when the class has no channel
    bool hidden, sighting, first_only, placed_out, opened_instance;
    /// True when no cell can be in the region (no channel, no sightings, no hidden repick, no
    /// instance opened to search being closed).
    [[nodiscard]] bool empty() const noexcept { return channel == nullptr && !sighting && !hidden && !opened_instance; }
    [[nodiscard]] bool operator()(std::size_t i) const noexcept {
      if (hidden) return self.hidden_goal_[i] != 0 && !self.deleted_[i];
      if (opened_instance) return self.last_searched_.cells[i] != 0;
      return ((channel != nullptr && channel[i] > 0.0f) || (sighting && self.sighted_[i] != 0)) && !self.deleted_[i] &&
             !(placed_out && self.placed_.cells[i]) && (!first_only || self.first_zone_[i]);
    }
  };
  [[nodiscard]] region_test region_of(class_id cls) const {
    return {*this,
            channel_or_null(cls),
            hidden_repick(cls),
            cfg_.target_sighting && cls == sighted_class_,
            restricts_to_first(cls),
            cls == instruction_.object_target,
            instance_closing_ && last_searched_.any && cls == automaton_.current_subtask().object};
  }
  /// True when a cell of `a`'s region has a cell of `b`'s region among its 8 neighbours or is one.
  [[nodiscard]] bool regions_touch(class_id a, class_id b) const {
    const region_test in_a = region_of(a), in_b = region_of(b);
    const auto rows = static_cast<std::int64_t>(map_.rows()), cols = static_cast<std::int64_t>(map_.cols());
    for (std::int64_t r = 0; r < rows; ++r)
      for (std::int64_t c = 0; c < cols; ++c) {
        if (!in_a(static_cast<std::size_t>(r * cols + c))) continue;
        for (std::int64_t dr = -1; dr <= 1; ++dr)
          for (std::int64_t dc = -1; dc <= 1; ++dc) {
            const std::int64_t rr = r + dr, cc = c + dc;
            if (rr >= 0 && cc >= 0 && rr < rows && cc < cols && in_b(static_cast<std::size_t>(rr * cols + cc)))
              return true;
          }
      }
    return false;
  }
  [[nodiscard]] bool region_on_map(class_id cls) const {
    const region_test in_region = region_of(cls);
    if (in_region.empty()) return false;
    for (std::size_t i = 0; i < map_.plane_size(); ++i)
      if (in_region(i)) return true;
    return false;
  }
  /// Once per frame, one projection of the current target's largest instance in view (its pixels
  /// projected by depth, camera and pose) serves two options:
  /// - agent_config::target_sighting: its map cells join the sighting plane, whatever FILM's height
  ///   band and point threshold let into the map (cleared when the target class changes);
  /// - agent_config::readmit_deleted_after_m: farther than that from the last deletion, its cells
  ///   are no longer deleted (at most readmit_deleted_limit times per target);
  /// - agent_config::readmit_deleted_when_visible: within the visibility distance, its cells are no
  ///   longer deleted (no limit, not counted).
  void project_target_in_view() {
    const class_id cls = automaton_.target_class();
    if (cls < 0) return;
    const bool sight = cfg_.target_sighting;
    const bool far_readmit = cfg_.readmit_deleted_after_m > 0.0 && deleted_at_ && readmissions_ < cfg_.readmit_deleted_limit &&
                             std::hypot(pose_.x_m - deleted_at_->x_m, pose_.y_m - deleted_at_->y_m) > cfg_.readmit_deleted_after_m;
    if (sight && cls != sighted_class_) {
      std::fill(sighted_.begin(), sighted_.end(), std::uint8_t{0});
      sighted_class_ = cls;
    }
    const bool may_be_visible = cfg_.readmit_deleted_when_visible && any_deleted_;
    if (!sight && !far_readmit && !may_be_visible) return;
    const std::vector<std::uint8_t>& mask = frame_target_mask(cls);
    const bool visible_readmit =
        may_be_visible && target_stats(mask).min_depth_m <= cfg_.automaton.visibility_distance_m;
    const bool readmit = far_readmit || visible_readmit;
    bool readmitted = false;
    for_each_pixel_cell([&](std::size_t i) { return mask[i] != 0; },
                        [&](std::size_t, cell c) {
                          if (!map_.geometry().contains(c)) return;
                          const std::size_t k = map_.geometry().index(c);
                          if (sight) sighted_[k] = 1;
                          if (readmit) {
                            readmitted = readmitted || deleted_[k] != 0;
                            deleted_[k] = 0;
                          }
                        });
    if (!readmitted || !far_readmit) return;
    ++readmissions_;
    deleted_at_.reset();
  }
  /// After the first put of pick_two_obj_and_place: the object's cells within
  /// exclude_placed_radius_cells of the receptacle's region are the placed object.
  void mark_placed_object() {
    const std::size_t radius = cfg_.exclude_placed_radius_cells;
    const auto och = channel_for(instruction_.object_target);
    const auto pch = channel_for(instruction_.parent_target);
    if (radius == 0 || !och || !pch) return;
    const std::size_t rows = map_.rows(), cols = map_.cols(), n = rows * cols;
    bin_.resize(n);
    dil_.resize(n);
    const float* pr = map_.channel_data(*pch);
    for (std::size_t i = 0; i < n; ++i) bin_[i] = pr[i] > 0.0f ? 1 : 0;
    dilate_disk(make_view(static_cast<const std::uint8_t*>(bin_.data()), rows, cols), make_view(dil_.data(), rows, cols),
                radius, morph_ws_);
    const float* ob = map_.channel_data(*och);
    for (std::size_t i = 0; i < n; ++i)
      if (ob[i] > 0.0f && dil_[i]) placed_.add_at_any_height(i);
  }
  [[nodiscard]] std::optional<std::size_t> channel_for(class_id cls) const {
    if (cls < 0) return std::nullopt;
    return map_.find_channel(aliased(cls));
  }
  /// `cls` through FILM's aliases (the label the segmentation and the map use for it); classes
  /// beyond ALFRED's vocabulary, and no_class, are their own.
  [[nodiscard]] class_id aliased(class_id cls) const noexcept {
    return cls >= 0 && static_cast<std::size_t>(cls) < vocabulary_size ? alias_[static_cast<std::size_t>(cls)] : cls;
  }

  /// Fills goal_ with the found region (FILM_SPEC §2.4) or the search goal cell.
  goal_kind build_goal(bool found) {
    goal_.assign(map_.plane_size(), 0);
    if (found) {
      const class_id cls = automaton_.target_class();
      const region_test in_region = region_of(cls);
      double sr = 0, sc = 0;
      std::size_t n = 0;
      for (std::size_t i = 0; i < map_.plane_size(); ++i)
        if (in_region(i)) {
          goal_[i] = 1;
          sr += static_cast<double>(i / map_.cols());
          sc += static_cast<double>(i % map_.cols());
          ++n;
        }
      region_cell_ = {static_cast<std::int32_t>(std::lround(sr / static_cast<double>(n))),
                      static_cast<std::int32_t>(std::lround(sc / static_cast<double>(n)))};
      return goal_kind::object;
    }
    goal_[cfg_.grid.index(search_goal_)] = 1;
    return goal_kind::search;
  }
  [[nodiscard]] const_mask_view goal_view() const noexcept {
    return make_view(static_cast<const std::uint8_t*>(goal_.data()), map_.rows(), map_.cols());
  }

  /// FILM_SPEC §5.5 SideStep (1): the two cells ahead of the agent (5 and 10 cm) are traversable in the
  /// planner's last traversable map (padded by planning.pad cells), and, with
  /// agent_config::ahead_free_uses_blocked_moves, no MoveAhead from here was blocked before.
  [[nodiscard]] bool ahead_free() const {
    if (cfg_.ahead_free_uses_blocked_moves && navigator_.move_blocked_before(pose_)) return false;
    const const_mask_view trav = navigator_.traversable();
    const auto pad = static_cast<std::int32_t>(cfg_.planning.pad);
    double ct = 0, st = 0;
    detail::cos_sin_deg(pose_.theta_deg, ct, st);
    for (int k = 1; k <= 2; ++k) {
      const double step_m = k * cfg_.grid.cell_size_m();
      const cell c = cfg_.grid.to_cell(pose_.x_m + step_m * ct, pose_.y_m + step_m * st);
      const std::int32_t r = c.row + pad, q = c.col + pad;
      if (r < 0 || q < 0 || static_cast<std::size_t>(r) >= trav.shape[0] || static_cast<std::size_t>(q) >= trav.shape[1])
        return false;
      if (trav(static_cast<std::size_t>(r), static_cast<std::size_t>(q)) == 0) return false;
    }
    return true;
  }

  [[nodiscard]] static planner_advice to_advice(const nav_decision& s, bool object_goal) {
    if (s.status == nav_status::reached || s.status == nav_status::no_goal)
      return object_goal && s.real_goal && s.status == nav_status::reached ? planner_advice::reached_target
                                                                          : planner_advice::reached_search_goal;
    switch (s.action) {
      case action_kind::rotate_left: return planner_advice::rotate_left;
      case action_kind::rotate_right: return planner_advice::rotate_right;
      default: return planner_advice::move_ahead;
    }
  }

  [[nodiscard]] cell random_cell() {
    return {static_cast<std::int32_t>(uniform_index(rng_, map_.rows())),
            static_cast<std::int32_t>(uniform_index(rng_, map_.cols()))};
  }

  /// FILM_SPEC §3.1, §3.3: a new search goal from the policy's distribution over the coarse grid.
  void resample_search_goal() {
    const class_id target = automaton_.target_class();
    (void)coarse_.compute_exploration_mask(map_.plane(index(channel::obstacle)), start_cell_);
    const bool small = std::find(film_small_objects().begin(), film_small_objects().end(), target) !=
                       film_small_objects().end();
    const bool use_policy = cfg_.use_search_policy && small && automaton_.state().steps_taken >= cfg_.policy_min_steps;
    auto grid = make_view(dist_.data(), grid_size, grid_size);
    if (use_policy) {
      policy_.predict_goal(
          map_.make_search_input(target, automaton_.state().decisions, automaton_.state().steps_taken, policy_channels_),
          grid);
    } else {
      std::fill(dist_.begin(), dist_.end(), 1.0f);  // uniform over the coarse mask (the sampler restricts)
    }
    const goal_sample g = coarse_.sample_goal(make_view(static_cast<const float*>(dist_.data()), grid_size, grid_size),
                                              rng_);
    search_goal_status_ = g.status;
    if (g.status != goal_status::empty_mask) search_goal_ = g.fine;
    automaton_.notify_new_search_goal();
    navigator_.new_goal();
  }

  /// FILM_SPEC §1.11: binarise the goal channel, dilate by disk(r), label 8-connected, and delete the
  /// component (background included, as FILM) whose mean cell is nearest the agent.
  void delete_nearest_region(class_id cls) {
    const region_test in_region = region_of(cls);
    if (in_region.empty()) return;
    const std::size_t rows = map_.rows(), cols = map_.cols(), n = rows * cols;
    bin_.resize(n);
    dil_.resize(n);
    lab_.resize(n);
    for (std::size_t i = 0; i < n; ++i) bin_[i] = in_region(i) ? 1 : 0;
    dilate_disk(make_view(static_cast<const std::uint8_t*>(bin_.data()), rows, cols), make_view(dil_.data(), rows, cols),
                cfg_.deletion_disk_radius_cells, morph_ws_);
    const std::size_t count = label_components(make_view(static_cast<const std::uint8_t*>(dil_.data()), rows, cols),
                                               make_view(lab_.data(), rows, cols), components_, morph_ws_);
    if (count == 0) return;
    const cell a = cfg_.grid.clamp(cfg_.grid.to_cell(pose_));
    std::size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < components_.size(); ++k) {
      const double dr = components_[k].row_mean - a.row, dc = components_[k].col_mean - a.col;
      const double d = dr * dr + dc * dc;
      if (d < best_d) {
        best_d = d;
        best = k;
      }
    }
    const auto label = static_cast<std::int32_t>(best + 1);
    for (std::size_t i = 0; i < n; ++i)
      if (lab_[i] == label) deleted_[i] = 1;
    deleted_at_ = pose_;
    any_deleted_ = true;
  }

  D depth_;
  S segmenter_;
  P parser_;
  Q policy_;
  agent_config cfg_;
  voxel_projector projector_;
  projection_workspace proj_ws_;
  semantic_map map_;
  navigator<> navigator_;
  subtask_automaton automaton_;
  coarse_grid<grid_size> coarse_;
  rng rng_;
  frame_change_workspace frame_ws_;
  morphology_workspace morph_ws_;
  pinhole_camera camera_;

  parsed_instruction instruction_;
  bool used_parser_ = false;
  // agent_config::reparse_alternatives: the kept readings and their subtasks, the changes made, and
  // how many map channels the search policy sees.
  std::vector<kept_reading> alternatives_;
  std::vector<reparse_record> reparses_;
  std::size_t policy_channels_ = static_cast<std::size_t>(-1);
  bool valid_instruction_ = false;
  pose2 pose_;
  cell start_cell_{0, 0};
  std::vector<cell> path_;
  bool holding_ = false;
  std::size_t frame_h_ = 0, frame_w_ = 0;
  std::vector<float> depth_buf_;
  std::vector<std::int32_t> labels_, instances_;
  std::vector<std::uint8_t> prev_rgb_, open_mask_, put_mask_;
  // agent_config::pick_up_receptacle_put_into: the last put's interaction mask, and whether the
  // agent still sees the view it was chosen on (no move, turn or look since).
  std::vector<std::uint8_t> put_target_mask_;
  bool put_view_ = false;
  std::vector<std::uint8_t> mask_buf_;     // frame_target_mask(): the mask of mask_class_ in this frame
  std::optional<class_id> mask_class_;     // nullopt: mask_buf_ is stale
  std::vector<std::size_t> counts_;
  std::vector<class_id> alias_;
  std::vector<std::int32_t> label_lut_;
  std::vector<std::uint8_t> deleted_, goal_, bin_, dil_;
  detail::seen_place placed_;    // pick_two's placed object (exclude_placed_from_view)
  detail::seen_place put_place_;  // where the last put object appeared: mark_put_object(); always one map plane
  std::vector<std::uint8_t> put_before_rgb_;  // the frame a put was chosen on (put_cells_from_frame_change)
  std::vector<std::uint8_t> sighted_;  // project_target_in_view(): cells where the target was seen
  std::optional<pose2> deleted_at_;    // where the last deletion was made (readmit_deleted_after_m)
  bool any_deleted_ = false;           // a cell of deleted_ was set since the target changed
  std::size_t readmissions_ = 0;       // project_target_in_view()'s readmissions since the target changed
  class_id sighted_class_ = no_class;
  std::vector<std::int32_t> prev_labels_;  // labels of the frame a put was chosen on
  class_id held_class_ = no_class, put_class_ = no_class, put_receptacle_ = no_class;  // last pickup / put
  std::vector<std::size_t> hits_, seen_;   // instances_on() scratch, per instance
  std::vector<double> sum_row_, sum_col_;  // keep_nearest_instance() scratch, per instance
  std::optional<std::pair<double, double>> put_basin_centre_;  // faucet_nearest_put_basin: the last put's SinkBasin (row, col)
  std::vector<std::uint8_t> on_cells_;
  std::size_t puts_done_ = 0;
  // agent_config::place_second_with_first: where the first receptacle was seen, its cells' zone, its
  // class, and whether they restrict the current decision (update_first_receptacle_restriction()).
  detail::seen_place first_place_;
  std::vector<std::uint8_t> first_zone_;
  std::vector<std::uint8_t> first_region_;  // first_receptacle_region()
  std::vector<std::size_t> fill_stack_;     // first_receptacle_region()'s flood fill
  class_id first_class_ = no_class;
  bool restrict_first_ = false;
  std::vector<std::int32_t> lab_;
  std::vector<component> components_;
  cell search_goal_{0, 0};
  cell region_cell_{-1, -1};
  goal_status search_goal_status_ = goal_status::uniform_fallback;
  std::size_t decisions_since_search_ = 0;
  std::array<float, grid_size * grid_size> dist_{};
  automaton_step pending_;
  action last_action_;
  std::vector<agent_log_entry> log_;
  std::vector<decision_record> decisions_log_;
  std::optional<std::size_t> first_goal_found_decision_;
  // agent_config::search_inside_receptacles: decisions of the current subtask with its target off the
  // map, the receptacles opened to search, the one still open, and the pending checks.
  bool target_on_map_ = false;  // the last act()'s fact for the current target
  std::size_t unseen_decisions_ = 0;
  // agent_config::walk_around_hidden_put: the put object is out of view in its receptacle; where
  // it may be seen (hidden_zone_), the side to look from (hidden_goal_, side hidden_side_ of 3),
  // the receptacle's centre and the agent's offset from it at the put.
  bool hidden_put_ = false;
  std::vector<std::uint8_t> hidden_zone_, hidden_goal_;
  std::vector<std::size_t> hidden_goal_cells_;  // the cells set in hidden_goal_
  double hidden_centre_r_ = 0, hidden_centre_c_ = 0, hidden_from_r_ = 0, hidden_from_c_ = 0;  // cells
  std::size_t hidden_side_ = 0;
  // agent_config::search_inside_after_failed_pickups: failed Pickups of the current subtask.
  std::size_t failed_pickups_ = 0;
  std::size_t inserted_decisions_ = 0;  // decisions of the current subtask (given up when inserted and too many)
  std::vector<class_id> searched_inside_;
  std::vector<class_id> open_classes_;  // classes the agent opened and has not closed since
  class_id opened_to_search_ = no_class;
  bool inside_check_due_ = false, close_due_ = false;
  // agent_config::search_inside_instances: where the instances opened to search were seen (all, and
  // the last one), whether the current subtask is an instance's inserted Open or Close, whether
  // that instance is open, which target and template step the search runs for, and the classes
  // whose Open was given up in it.
  detail::seen_place searched_, last_searched_;
  bool instance_opening_ = false, instance_opened_ = false, instance_closing_ = false;
  class_id instance_target_ = no_class;
  std::size_t instance_step_ = 0;
  std::vector<class_id> instances_exhausted_;
};

FILM_END_NAMESPACE
