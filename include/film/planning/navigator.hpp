/// @file
/// FILM's deterministic navigator (FILM_SPEC §2): one object per episode holding the collision map,
/// visited cells, goal dilation degree and wall goal; `next_action()` runs §2.2–2.7 per decision.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <film/config.hpp>
#include <film/core/action.hpp>
#include <film/core/errors.hpp>
#include <film/core/grid_geometry.hpp>
#include <film/core/rng.hpp>
#include <film/core/strided_view.hpp>
#include <film/fmm/fast_marching.hpp>
#include <film/map/morphology.hpp>
#include <film/planning/short_term_goal.hpp>
#include <film/planning/traversability.hpp>

FILM_BEGIN_NAMESPACE

/// What a navigation decision means.
enum class nav_status : std::uint8_t {
  moving,                ///< an action toward the goal
  reached,               ///< within the stop distance of the goal (action = stop)
  unreachable_fallback,  ///< the goal was unreachable: dilated goal or a wall goal is being pursued
  no_goal,               ///< the goal map is empty (action = stop; the caller must choose a goal)
};

/// The status's name ("moving", "reached", "unreachable_fallback", "no_goal").
[[nodiscard]] constexpr std::string_view to_string(nav_status s) noexcept {
  switch (s) {
    case nav_status::moving: return "moving";
    case nav_status::reached: return "reached";
    case nav_status::unreachable_fallback: return "unreachable_fallback";
    case nav_status::no_goal: break;
  }
  return "no_goal";
}

/// One decision of `navigator::next_action`.
struct nav_decision {
  action_kind action = action_kind::stop;  ///< move_ahead, rotate_left, rotate_right or stop
  nav_status status = nav_status::no_goal;
  cell short_term_goal{};                  ///< the chosen short-term goal (map cell)
  double goal_distance_cells = 0.0;        ///< FMM distance from the agent to the target (+inf unreachable)
  bool real_goal = true;                   ///< false while a wall goal replaces the goal (§2.7)
};

/// FILM's navigation planner (FILM_SPEC §2). Sized once for an H×W map; allocates nothing per
/// decision after the first. Not thread-safe (one per agent).
/// @tparam Queue FMM queue policy; the exact heap (default) reproduces scikit-fmm as FILM calls it.
template <class Queue = heap_queue>
class navigator {
 public:
  /// @param rows map rows (FILM: 240). @param cols map columns (FILM: 240). @param cfg validated configuration.
  /// @param seed seed of the wall-goal draws (FILM seeds NumPy with the step count; see docs/planning.md).
  /// @throws std::invalid_argument for an invalid configuration or an empty map.
  navigator(std::size_t rows, std::size_t cols, planning_config cfg = {}, std::uint64_t seed = 1)
      : cfg_(cfg), rows_(rows), cols_(cols), rng_(seed) {
    cfg_.validate();
    detail::require(rows > 0 && cols > 0, "film::navigator::navigator(): map ", rows, " x ", cols, " is empty");
    prow_ = rows + 2 * cfg_.pad;
    pcol_ = cols + 2 * cfg_.pad;
    collision_.assign(rows * cols, 0);
    if (cfg_.early_fallback_degree > 0) saved_collision_.reserve(rows * cols);  // try_early_fallbacks()
    visited_.assign(rows * cols, 0);
    trav_.assign(prow_ * pcol_, 0);
    field_trav_.assign(prow_ * pcol_, 0);
    field_target_.assign(prow_ * pcol_, 0);
    region_mark_.assign(prow_ * pcol_, 0);
    scratch_.assign(prow_ * pcol_, 0);
    goal_pad_.assign(prow_ * pcol_, 0);
    target_.assign(prow_ * pcol_, 0);
    labels_.assign(prow_ * pcol_, 0);
    ws_.resize(prow_, pcol_);
    mws_.reserve(prow_, pcol_);
    sources_.reserve(prow_ * pcol_);
    region_.reserve(prow_ * pcol_);
    reset();
  }

  /// Starts a new episode: clears collisions, visited cells, dilation degree and wall goal.
  void reset() {
    std::fill(collision_.begin(), collision_.end(), std::uint8_t{0});
    std::fill(visited_.begin(), visited_.end(), std::uint8_t{0});
    degree_ = 0;
    square_ = 0;
    wall_goal_.reset();
    relaxed_ = false;
    blocked_.clear();
    collision_width_ = cfg_.collision_width;
    last_pose_.reset();
    last_action_ = action_kind::stop;
    decisions_ = 0;
    field_valid_ = false;
    sources_.clear();
    agent_p_ = {};
  }
  /// Call when the goal changes (a new search goal or subtask, FILM_SPEC §2.4): resets the dilation
  /// degree, forgets the wall goal and returns to the configured obstacle dilation
  /// (planning_config::relaxed_obstacle_dilation).
  void new_goal() noexcept {
    degree_ = 0;
    square_ = 0;
    wall_goal_.reset();
    relaxed_ = false;
  }

  /// One decision (FILM_SPEC §2.3–2.7).
  /// @param obstacle H×W obstacle channel in [0, 1]. @param pose agent pose (map frame, metres, degrees).
  /// @param goal H×W goal mask (nonzero = goal). @param found true for a seen object region, false for
  ///   a search goal. @throws std::invalid_argument for mismatched shapes.
  nav_decision next_action(strided_view<const float, 2> obstacle, const pose2& pose, const_mask_view goal,
                           bool found = true) {
    detail::require(obstacle.shape[0] == rows_ && obstacle.shape[1] == cols_, "film::navigator::next_action(): obstacle has shape ",
                    obstacle.shape[0], " x ", obstacle.shape[1], ", expected ", rows_, " x ", cols_);
    detail::require(goal.shape[0] == rows_ && goal.shape[1] == cols_, "film::navigator::next_action(): goal has shape ",
                    goal.shape[0], " x ", goal.shape[1], ", expected ", rows_, " x ", cols_);
    const grid_geometry geo(rows_, cols_, cfg_.cell_size_m);
    const cell agent = geo.clamp(geo.to_cell(pose));
    const mask_view coll = make_view(collision_.data(), rows_, cols_);
    bool collided = false;
    // §2.3: collision strip after a blocked MoveAhead.
    if (last_pose_ && last_action_ == action_kind::move_ahead) {
      collision_width_ = next_collision_width(collision_width_, *last_pose_, pose, cfg_);
      collided = mark_collision(*last_pose_, pose, collision_width_, cfg_, coll);
      if (collided && cfg_.avoid_blocked_moves) remember_blocked_move(*last_pose_, geo);
    }
    visited_[static_cast<std::size_t>(agent.row) * cols_ + static_cast<std::size_t>(agent.col)] = 1;
    ++decisions_;
    // §2.2: traversable map (padded).
    build_traversable(obstacle, agent);
    const auto p = static_cast<std::int32_t>(cfg_.pad);
    const cell agent_p{agent.row + p, agent.col + p};
    agent_p_ = agent_p;
    // §2.4: padded goal.
    std::fill(goal_pad_.begin(), goal_pad_.end(), std::uint8_t{0});
    std::size_t goal_cells = 0;
    for (std::size_t r = 0; r < rows_; ++r) {
      std::uint8_t* FILM_RESTRICT dst = goal_pad_.data() + (r + cfg_.pad) * pcol_ + cfg_.pad;
      if (goal.strides[1] == 1) {
        const std::uint8_t* FILM_RESTRICT src = goal.data + static_cast<std::ptrdiff_t>(r) * goal.strides[0];
        for (std::size_t c = 0; c < cols_; ++c) dst[c] = src[c] != 0;
      } else {
        for (std::size_t c = 0; c < cols_; ++c) dst[c] = goal(r, c) != 0;
      }
      for (std::size_t c = 0; c < cols_; ++c) goal_cells += dst[c];
    }
    nav_decision out;
    if (goal_cells == 0 && !wall_goal_) {
      out.status = nav_status::no_goal;
      out.short_term_goal = agent;
      finish(pose, out.action);
      return out;
    }
    bool fallback = false;
    double d_agent = solve_target(found, agent_p);
    // §2.7: unreachable goal ⇒ growing dilation, then a wall goal.
    if (!std::isfinite(d_agent) && (decisions_ > 1 || cfg_.fallback_from_first_decision)) {
      fallback = true;
      if (!wall_goal_ && (found || cfg_.semantic_policy)) {
        // The relaxed map failed at degrees 0 to this one in this decision (early_fallback_degree).
        std::size_t relaxed_failed_to = 0;
        if (found && cfg_.early_fallback_degree > 0 && !relaxed_ && square_ == 0 &&
            degree_ < cfg_.early_fallback_degree) {
          d_agent = grow_target(degree_, cfg_.early_fallback_degree, found, agent_p);
          if (!std::isfinite(d_agent)) {
            d_agent = try_early_fallbacks(obstacle, agent, agent_p);
            if (!std::isfinite(d_agent) && cfg_.relaxed_obstacle_dilation > 0) relaxed_failed_to = cfg_.early_fallback_degree;
          }
        }
        if (!std::isfinite(d_agent)) d_agent = grow_goal_dilation(found, agent_p);
        // Not in FILM (planning_config::relaxed_obstacle_dilation): retry on thinner obstacles.
        if (!std::isfinite(d_agent) && cfg_.relaxed_obstacle_dilation > 0 && !relaxed_) {
          enter_relaxed(obstacle, agent, agent_p);
          degree_ = relaxed_failed_to;
          d_agent = solve_target(found, agent_p);
          if (!std::isfinite(d_agent)) d_agent = grow_goal_dilation(found, agent_p);
        }
        // Not in FILM (planning_config::square_goal_fallback): a square around the found region.
        if (!std::isfinite(d_agent) && found && cfg_.square_goal_fallback > 0) d_agent = grow_square_goal(agent_p);
      }
      if (!std::isfinite(d_agent)) {
        degree_ = 0;
        pick_wall_goal(agent_p);
        d_agent = solve_target(false, agent_p);
      }
    }
    out.real_goal = !wall_goal_.has_value();
    // §2.5: short-term goal over the distance field (unreachable = field max + 1, as FILM fills it).
    const double fill = last_.max_value + 1.0;
    stg_result stg = short_term_goal([&](cell c) { return ws_.value(c); }, agent_p, stop_degree(), fill, cfg_);
    // Not in FILM (planning_config::stop_when_blocked_near_goal): blocked within the unreduced stop distance.
    if (cfg_.stop_when_blocked_near_goal && collided && !stg.stop && found && out.real_goal &&
        d_agent < stop_threshold_cells(0, cfg_))
      stg.stop = true;
    out.goal_distance_cells = d_agent;
    out.short_term_goal = {stg.goal.row - p, stg.goal.col - p};
    if (stg.stop) {
      out.action = action_kind::stop;
      out.status = nav_status::reached;
    } else {
      out.action = choose_action(agent_p, pose.theta_deg, stg.goal, cfg_);
      if (cfg_.turn_on_blocked_diagonal && collided && out.action == action_kind::move_ahead && stg.goal != agent_p) {
        const double rel = relative_goal_deg(agent_p, pose.theta_deg, stg.goal);
        if (std::fabs(std::fabs(rel) - cfg_.turn_threshold_deg) < 1e-9)
          out.action = rel > 0 ? action_kind::rotate_right : action_kind::rotate_left;
      }
      if (cfg_.avoid_blocked_moves) {
        const unsigned blocked = blocked_headings(pose, geo);
        if (blocked != 0) {
          const bool blocked_here = (blocked & heading_bit(pose)) != 0;
          if (blocked_here && out.action == action_kind::move_ahead) ++vetoed_;
          out.action = choose_action_avoiding(agent_p, pose.theta_deg, stg.goal, blocked, cfg_);
          if (blocked_here && out.action != action_kind::move_ahead) mark_collision(pose, pose, collision_width_, cfg_, coll);
        }
      }
      out.status = fallback || !out.real_goal ? nav_status::unreachable_fallback : nav_status::moving;
    }
    finish(pose, out.action);
    return out;
  }

  /// MoveAheads replaced by a turn since construction because they had been blocked from the same
  /// cell and heading (planning_config::avoid_blocked_moves).
  [[nodiscard]] std::size_t vetoed_moves() const noexcept { return vetoed_; }
  /// Whether a MoveAhead from `pose` (map frame, metres, degrees: its cell and heading) was blocked
  /// before in this episode; always false without planning_config::avoid_blocked_moves, which
  /// keeps that memory.
  [[nodiscard]] bool move_blocked_before(const pose2& pose) const {
    return (blocked_headings(pose, grid_geometry(rows_, cols_, cfg_.cell_size_m)) & heading_bit(pose)) != 0;
  }

  /// True while the traversable map uses planning_config::relaxed_obstacle_dilation (until the
  /// goal changes).
  [[nodiscard]] bool relaxed() const noexcept { return relaxed_; }
  /// Current goal dilation degree (FILM_SPEC §2.7).
  [[nodiscard]] std::size_t dilation_degree() const noexcept { return degree_; }
  /// Half-width of the square around the found region that replaced the cross (cells; 0 = none,
  /// planning_config::square_goal_fallback).
  [[nodiscard]] std::size_t square_goal() const noexcept { return square_; }
  /// The wall goal in map cells, if one replaces the goal (FILM_SPEC §2.7).
  [[nodiscard]] std::optional<cell> wall_goal() const noexcept {
    if (!wall_goal_) return std::nullopt;
    const auto p = static_cast<std::int32_t>(cfg_.pad);
    return cell{wall_goal_->row - p, wall_goal_->col - p};
  }
  /// The episode's collision map (H×W, 1 = collision cell).
  [[nodiscard]] const_mask_view collision_map() const noexcept { return make_view(collision_.data(), rows_, cols_); }
  /// The last traversable map ((H + 2·pad) × (W + 2·pad), 1 = traversable).
  [[nodiscard]] const_mask_view traversable() const noexcept { return make_view(trav_.data(), prow_, pcol_); }
  /// The target cells (FMM sources) of the last solve or field reuse, in the padded coordinates
  /// of traversable(); with traversable() and agent_cell() the last FMM problem of the decision
  /// (benchmarks/fmm/record_fmm_problems.cpp records them). Empty after reset(); left as they were by a decision without a goal.
  [[nodiscard]] std::span<const cell> fmm_sources() const noexcept { return sources_; }
  /// The agent's cell at the last decision, in the padded coordinates of traversable().
  [[nodiscard]] cell agent_cell() const noexcept { return agent_p_; }
  /// The configuration.
  [[nodiscard]] const planning_config& config() const noexcept { return cfg_; }
  /// FMM solves run so far (since construction), and distance fields reused instead of a solve
  /// (`planning_config::reuse_distance_field`).
  [[nodiscard]] std::size_t fmm_solves() const noexcept { return solves_; }
  /// Distance fields reused instead of a solve since construction.
  [[nodiscard]] std::size_t field_reuses() const noexcept { return reuses_; }
  /// Found targets reached on the relaxed map instead of a cross grown past
  /// `planning_config::early_fallback_degree`, since construction.
  [[nodiscard]] std::size_t early_relaxed_maps() const noexcept { return early_relaxed_; }
  /// Found targets reached through the square goal instead of a cross grown past
  /// `planning_config::early_fallback_degree`, since construction.
  [[nodiscard]] std::size_t early_square_goals() const noexcept { return early_square_; }
  /// Solves of the dilation fallback skipped as unreachable (`planning_config::skip_unreachable_solves`).
  [[nodiscard]] std::size_t skipped_solves() const noexcept { return skipped_; }
  /// Solves (counted in fmm_solves()) that resumed the previous one and kept some of its values
  /// (`planning_config::resume_distance_field`).
  [[nodiscard]] std::size_t resumed_solves() const noexcept { return resumes_; }

 private:
  // A blocked MoveAhead: the agent's cell and its heading in whole degrees in [0, 360) (the key),
  // and the pose it was issued from (planning_config::relaxed_keeps_blocked_moves marks its strip).
  struct blocked_move {
    cell at;
    int heading_deg;
    pose2 from;
  };
  // The heading in whole degrees in [0, 360).
  [[nodiscard]] static int heading_key(const pose2& pose) {
    const int h = static_cast<int>(std::lround(pose.theta_deg)) % 360;
    return h < 0 ? h + 360 : h;
  }
  void remember_blocked_move(const pose2& pose, const grid_geometry& geo) {
    const cell at = geo.clamp(geo.to_cell(pose));
    const int heading = heading_key(pose);
    if (std::none_of(blocked_.begin(), blocked_.end(),
                     [&](const blocked_move& b) { return b.at == at && b.heading_deg == heading; }))
      blocked_.push_back({at, heading, pose});
  }
  // The bit of blocked_headings() for the pose's heading; 0 off the four lattice headings.
  [[nodiscard]] static unsigned heading_bit(const pose2& pose) {
    const int h = heading_key(pose);
    return h % 90 == 0 ? 1u << static_cast<unsigned>(h / 90) : 0u;
  }
  // planning_config::avoid_blocked_moves: bit k set when a MoveAhead along heading 90·k degrees
  // was blocked from the agent's cell (choose_action_avoiding()).
  [[nodiscard]] unsigned blocked_headings(const pose2& pose, const grid_geometry& geo) const {
    const cell at = geo.clamp(geo.to_cell(pose));
    unsigned out = 0;
    for (const blocked_move& b : blocked_)
      if (b.at == at && b.heading_deg % 90 == 0) out |= 1u << static_cast<unsigned>(b.heading_deg / 90);
    return out;
  }

  void finish(const pose2& pose, action_kind a) {
    last_pose_ = pose;
    last_action_ = a;
  }

  // planning_config::relaxed_keeps_blocked_moves, on the relaxed map just built without strips:
  // marks the strips of the remembered blocked moves again (initial width) and rebuilds, unless
  // they box the agent in: its 4-connected region shrinks, to less than planning_config::boxed_in_area_m2.
  void keep_blocked_strips(strided_view<const float, 2> obstacle, cell agent, cell agent_p) {
    // With agent_clearance = 0 the agent's own cell can be blocked: no region to measure, and the
    // strips stay forgotten.
    if (trav_[static_cast<std::size_t>(agent_p.row) * pcol_ + static_cast<std::size_t>(agent_p.col)] == 0) return;
    mark_agent_region(agent_p);
    const std::size_t free_region = region_.size();
    const mask_view coll = make_view(collision_.data(), rows_, cols_);
    for (const blocked_move& b : blocked_) (void)mark_collision(b.from, b.from, cfg_.collision_width, cfg_, coll);
    build_traversable(obstacle, agent);
    mark_agent_region(agent_p);
    const double area_m2 = static_cast<double>(region_.size()) * cfg_.cell_size_m * cfg_.cell_size_m;
    if (area_m2 >= cfg_.boxed_in_area_m2 || region_.size() == free_region) return;
    std::fill(collision_.begin(), collision_.end(), std::uint8_t{0});  // they box the agent in
    build_traversable(obstacle, agent);
  }

  // planning_config::relaxed_obstacle_dilation: the relaxed map replaces the configured one until
  // the goal changes, without the collision strips marked so far (and with the remembered blocked
  // moves' strips, planning_config::relaxed_keeps_blocked_moves).
  void enter_relaxed(strided_view<const float, 2> obstacle, cell agent, cell agent_p) {
    relaxed_ = true;
    std::fill(collision_.begin(), collision_.end(), std::uint8_t{0});  // strips marked so far
    build_traversable(obstacle, agent);
    if (cfg_.relaxed_keeps_blocked_moves && !blocked_.empty()) keep_blocked_strips(obstacle, agent, agent_p);
  }

  // planning_config::early_fallback_degree: the found target is unreachable up to that degree on
  // the configured map. Tries the relaxed map at degrees 0 to it, then the square goal; returns the
  // agent's distance to the first that reaches it, or, with the configured map, its strips and the
  // degree restored, +inf.
  double try_early_fallbacks(strided_view<const float, 2> obstacle, cell agent, cell agent_p) {
    double d_agent = std::numeric_limits<double>::infinity();
    if (cfg_.relaxed_obstacle_dilation > 0) {
      const std::size_t degree = degree_;
      saved_collision_.assign(collision_.begin(), collision_.end());
      enter_relaxed(obstacle, agent, agent_p);
      degree_ = 0;
      d_agent = solve_target(true, agent_p);
      if (!std::isfinite(d_agent)) d_agent = grow_target(degree_, cfg_.early_fallback_degree, true, agent_p);
      if (std::isfinite(d_agent)) {
        ++early_relaxed_;
        return d_agent;
      }
      relaxed_ = false;
      std::copy(saved_collision_.begin(), saved_collision_.end(), collision_.begin());
      build_traversable(obstacle, agent);
      degree_ = degree;
    }
    if (cfg_.square_goal_fallback > 0) {
      d_agent = grow_square_goal(agent_p);
      if (std::isfinite(d_agent)) ++early_square_;
    }
    return d_agent;
  }

  // §2.2: the padded traversable map into trav_, with the configured obstacle dilation or, while
  // relaxed_, planning_config::relaxed_obstacle_dilation.
  void build_traversable(strided_view<const float, 2> obstacle, cell agent) {
    planning_config c = cfg_;
    if (relaxed_) c.obstacle_dilation = cfg_.relaxed_obstacle_dilation;
    traversable_map(obstacle, make_view(static_cast<const std::uint8_t*>(collision_.data()), rows_, cols_),
                    make_view(static_cast<const std::uint8_t*>(visited_.data()), rows_, cols_), agent, c,
                    make_view(scratch_.data(), prow_, pcol_), make_view(trav_.data(), prow_, pcol_), mws_);
  }

  // §2.7: grows the goal dilation degree until the agent can reach the target or the degree reaches
  // max_goal_dilation; returns the agent's distance (+inf = still unreachable).
  double grow_goal_dilation(bool found, cell agent_p) {
    if (square_ > 0) return std::numeric_limits<double>::infinity();  // the cross failed already
    return grow_target(degree_, cfg_.max_goal_dilation > 0 ? cfg_.max_goal_dilation - 1 : 0, found, agent_p);
  }

  // planning_config::square_goal_fallback: grows the square around the found region from the
  // current half-width until the agent can reach it; returns the agent's distance (+inf = none).
  double grow_square_goal(cell agent_p) {
    const double d_agent = grow_target(square_, cfg_.square_goal_fallback, true, agent_p);
    if (!std::isfinite(d_agent)) square_ = 0;  // FILM's wall goal follows
    return d_agent;
  }

  // Increments `step` (the dilation degree or the square's half-width) up to `limit` until the agent
  // can reach build_target()'s target; returns the agent's distance (+inf = still unreachable). A
  // target that does not touch the agent's 4-connected region cannot be reachable, so its solve is
  // skipped (planning_config::skip_unreachable_solves; a blocked agent cell solves every step).
  double grow_target(std::size_t& step, std::size_t limit, bool found, cell agent_p) {
    const std::size_t ai = static_cast<std::size_t>(agent_p.row) * pcol_ + static_cast<std::size_t>(agent_p.col);
    const bool skip = cfg_.skip_unreachable_solves && trav_[ai] != 0;
    if (skip) mark_agent_region(agent_p);
    double d_agent = std::numeric_limits<double>::infinity();
    while (!std::isfinite(d_agent) && step < limit) {
      ++step;
      build_target(found);
      if (skip && !target_touches_region()) {
        ++skipped_;
        continue;
      }
      d_agent = solve(agent_p);
    }
    return d_agent;
  }

  // The degree of §2.5's stop test: a square target counts as a heavy dilation.
  [[nodiscard]] std::size_t stop_degree() const noexcept {
    return square_ > 0 ? std::max(degree_, cfg_.heavy_dilation_degree) : degree_;
  }

  // Builds the FMM target (goal map, square or wall goal), solves with early exit at the agent's
  // level (or at the short-term-goal candidates), returns the distance at the agent (+inf = unreachable).
  double solve_target(bool found, cell agent_p) {
    build_target(found);
    return solve(agent_p);
  }

  // The FMM target (target_) and its cells (sources_).
  void build_target(bool found) {
    const mask_view target = make_view(target_.data(), prow_, pcol_);
    if (wall_goal_ && !found) {
      std::fill(target_.begin(), target_.end(), std::uint8_t{0});
      target(static_cast<std::size_t>(wall_goal_->row), static_cast<std::size_t>(wall_goal_->col)) = 1;
    } else if (square_ > 0 && found) {  // planning_config::square_goal_fallback
      dilate_square(make_view(static_cast<const std::uint8_t*>(goal_pad_.data()), prow_, pcol_), target, 2 * square_ + 1,
                    mws_);
    } else {
      (void)goal_map(make_view(static_cast<const std::uint8_t*>(goal_pad_.data()), prow_, pcol_), degree_, found, cfg_,
                     target, gws_, mws_);
    }
    sources_.clear();
    for (std::size_t i = 0; i < target_.size(); i += 8) {
      std::uint64_t word = 0;
      const std::size_t len = std::min<std::size_t>(8, target_.size() - i);
      std::memcpy(&word, target_.data() + i, len);
      if (word == 0) continue;  // most of the target is empty
      for (std::size_t j = i; j < i + len; ++j)
        if (target_[j] != 0)
          sources_.push_back({static_cast<std::int32_t>(j / pcol_), static_cast<std::int32_t>(j % pcol_)});
    }
  }

  // Solves for the target of build_target() (or reuses the field), returns the agent's distance.
  double solve(cell agent_p) {
    queries_.clear();
    const bool at_level = cfg_.exit_at_agent_level &&
                          trav_[static_cast<std::size_t>(agent_p.row) * pcol_ + static_cast<std::size_t>(agent_p.col)] != 0;
    if (at_level) {
      queries_.push_back(agent_p);  // and every cell up to its level (planning_config::exit_at_agent_level)
    } else {
      const auto s = static_cast<std::int32_t>(cfg_.step_size);
      const std::int32_t q_step = cfg_.stg_window_fallback ? 1 : s;  // the whole window, or the 9 candidates
      for (std::int32_t i = -s; i <= s; i += q_step)
        for (std::int32_t j = -s; j <= s; j += q_step) {
          const cell c{agent_p.row + i, agent_p.col + j};
          if (c.row >= 0 && c.col >= 0 && static_cast<std::size_t>(c.row) < prow_ &&
              static_cast<std::size_t>(c.col) < pcol_)
            queries_.push_back(c);
        }
    }
    if (cfg_.reuse_distance_field && field_reusable(agent_p)) {
      ++reuses_;
      return ws_.value(agent_p);
    }
    fmm_problem pb;
    pb.traversable = make_view(static_cast<const std::uint8_t*>(trav_.data()), prow_, pcol_);
    pb.sources = sources_;
    pb.queries = queries_;
    fmm_options opt;
    opt.order = cfg_.fmm_order;
    opt.unblock_sources = true;  // FILM's phi[goal] = 0 unmasks goal cells (§2.5)
    opt.complete_query_level = at_level;
    // planning_config::resume_distance_field: a resume costs passes over the rows the last solve
    // froze (about 10 µs more than a fresh march of ~900 cells at 242², docs/fmm.md "Resuming a
    // solve"), so it pays after solves of a few thousand cells; the last solve's size stands for this one's.
    if constexpr (Queue::exact) {
      const bool resume = cfg_.resume_distance_field && last_.frozen >= prow_ * pcol_ / 32;
      last_ = resume ? fast_marching_resume(pb, opt, ws_) : fast_marching(pb, opt, ws_);
    } else {
      last_ = fast_marching(pb, opt, ws_);
    }
    if (last_.kept > 0) ++resumes_;
    ++solves_;
    // What the field in ws_ was computed on (field_reusable() compares the next problem with it).
    field_trav_ = trav_;
    field_target_ = target_;
    field_valid_ = last_.status == fmm_status::complete || last_.status == fmm_status::queries_frozen;
    field_complete_ = last_.status == fmm_status::complete;
    return ws_.value(agent_p);
  }

  // True when a fresh solve on (trav_, target_) would give the field in ws_ at every query cell and
  // the same decision (see planning_config::reuse_distance_field). The exact-heap march freezes cells
  // in groups of increasing value, each computed from frozen cells at most 2 steps away along the axes;
  // values already frozen never change and do not depend on where the march stops. So a fresh march
  // repeats the cached one up to the first group holding a cell within 2 cells (Chebyshev) of a cell
  // whose traversability changed; if every query froze before that (value below all such cells), the
  // query values are the same. A query left at +inf (unreachable, or a blocked agent cell) also makes
  // the fill value (field max + 1) matter: then only a complete, unchanged field is reused. With a
  // finite value at the agent the fill cannot win (docs/planning.md).
  [[nodiscard]] bool field_reusable(cell agent_p) const {
    if (!field_valid_ || target_ != field_target_) return false;
    double level = 0.0;
    for (const cell& q : queries_) {
      const auto i = static_cast<std::size_t>(q.row) * pcol_ + static_cast<std::size_t>(q.col);
      if (trav_[i] != field_trav_[i]) return false;
      const double v = ws_.value(q);
      if (std::isinf(v)) {
        if (trav_[i] == 0 && q != agent_p) continue;  // blocked in both fields: +inf either way
        if (!field_complete_) return false;
        level = v;  // the whole field must be unchanged
      } else if (v > level) {
        level = v;
      }
    }
    const auto changed_near = [&](std::size_t i) {
      const auto r = static_cast<std::int64_t>(i / pcol_), c = static_cast<std::int64_t>(i % pcol_);
      for (std::int64_t dr = -2; dr <= 2; ++dr)
        for (std::int64_t dc = -2; dc <= 2; ++dc) {
          const cell y{static_cast<std::int32_t>(r + dr), static_cast<std::int32_t>(c + dc)};
          if (ws_.value(y) <= level) return true;  // off the grid: +inf
        }
      return false;
    };
    // Word-wise scan for changed cells (most words are equal).
    const std::size_t n = trav_.size();
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t a = 0, b = 0;
      std::memcpy(&a, trav_.data() + i, 8);
      std::memcpy(&b, field_trav_.data() + i, 8);
      if (a == b) continue;
      for (std::size_t j = i; j < i + 8; ++j)
        if (trav_[j] != field_trav_[j] && changed_near(j)) return false;
    }
    for (; i < n; ++i)
      if (trav_[i] != field_trav_[i] && changed_near(i)) return false;
    return true;
  }

  // region_mark_ = 1 on the agent's 4-connected traversable region (the cells a march from the
  // region can reach) and on the cells 4-adjacent to it (a target cell there, even blocked, is an
  // unblocked source next to the region). @pre the agent's cell is traversable.
  void mark_agent_region(cell agent_p) {
    std::fill(region_mark_.begin(), region_mark_.end(), std::uint8_t{0});
    region_.clear();
    const auto idx = [&](cell c) { return static_cast<std::size_t>(c.row) * pcol_ + static_cast<std::size_t>(c.col); };
    region_.push_back(agent_p);
    region_mark_[idx(agent_p)] = 2;  // 2 = in the region, 1 = next to it
    for (std::size_t k = 0; k < region_.size(); ++k) {
      const cell c = region_[k];
      const cell next[4] = {{c.row - 1, c.col}, {c.row + 1, c.col}, {c.row, c.col - 1}, {c.row, c.col + 1}};
      for (const cell& n : next) {
        const bool inside = n.row >= 0 && n.col >= 0 && static_cast<std::size_t>(n.row) < prow_ &&
                            static_cast<std::size_t>(n.col) < pcol_;
        if (!inside) continue;
        std::uint8_t& m = region_mark_[idx(n)];
        if (m == 2) continue;
        if (trav_[idx(n)] != 0) {
          m = 2;
          region_.push_back(n);
        } else {
          m = 1;
        }
      }
    }
  }
  [[nodiscard]] bool target_touches_region() const {
    for (const cell& c : sources_)
      if (region_mark_[static_cast<std::size_t>(c.row) * pcol_ + static_cast<std::size_t>(c.col)] != 0) return true;
    return false;
  }

  // §2.7: a uniformly random cell of the agent's 8-connected traversable region.
  void pick_wall_goal(cell agent_p) {
    const auto labels = make_view(labels_.data(), prow_, pcol_);
    (void)label_components(make_view(static_cast<const std::uint8_t*>(trav_.data()), prow_, pcol_), labels, comps_, mws_);
    const std::int32_t mine = labels(static_cast<std::size_t>(agent_p.row), static_cast<std::size_t>(agent_p.col));
    region_.clear();
    for (std::size_t r = 0; r < prow_; ++r)
      for (std::size_t c = 0; c < pcol_; ++c)
        if (mine != 0 && labels(r, c) == mine) region_.push_back({static_cast<std::int32_t>(r), static_cast<std::int32_t>(c)});
    wall_goal_ = region_.empty() ? agent_p : region_[uniform_index(rng_, region_.size())];
  }

  planning_config cfg_;
  std::size_t rows_, cols_, prow_ = 0, pcol_ = 0;
  rng rng_;
  std::vector<std::uint8_t> collision_, visited_, trav_, scratch_, goal_pad_, target_;
  std::vector<std::int32_t> labels_;
  std::vector<component> comps_;
  std::vector<cell> sources_, queries_, region_;
  fmm_workspace<Queue> ws_;
  morphology_workspace mws_;
  goal_workspace gws_;
  fmm_result last_{};
  std::vector<std::uint8_t> field_trav_, field_target_;  // what the field in ws_ was solved on
  bool field_valid_ = false;
  bool field_complete_ = false;  // the field in ws_ is a complete march (no early exit)
  std::size_t solves_ = 0, reuses_ = 0, skipped_ = 0, resumes_ = 0;
  std::vector<std::uint8_t> region_mark_;  // mark_agent_region()
  std::size_t degree_ = 0;
  std::size_t square_ = 0;  // planning_config::square_goal_fallback: the square's half-width (0 = FILM's cross)
  bool relaxed_ = false;  // planning_config::relaxed_obstacle_dilation in force (until new_goal())
  std::vector<std::uint8_t> saved_collision_;  // try_early_fallbacks(): the strips to restore
  std::size_t early_relaxed_ = 0;              // planning_config::early_fallback_degree: relaxed maps kept
  std::size_t early_square_ = 0;               // ... and square goals kept
  std::vector<blocked_move> blocked_;  // planning_config::avoid_blocked_moves: this episode's blocked moves
  std::size_t vetoed_ = 0;
  std::optional<cell> wall_goal_;
  cell agent_p_{};  // the agent's padded cell at the last decision (agent_cell())
  std::size_t collision_width_ = 5;
  std::optional<pose2> last_pose_;
  action_kind last_action_ = action_kind::stop;
  std::size_t decisions_ = 0;
};

FILM_END_NAMESPACE
