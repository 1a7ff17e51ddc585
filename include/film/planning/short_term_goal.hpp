/// @file
/// FILM's goal map (FILM_SPEC §2.4), short-term goal with stop test (§2.5) and action rule (§2.6).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <film/config.hpp>
#include <film/core/action.hpp>
#include <film/core/errors.hpp>
#include <film/core/grid_geometry.hpp>
#include <film/core/strided_view.hpp>
#include <film/map/morphology.hpp>
#include <film/planning/traversability.hpp>

FILM_BEGIN_NAMESPACE

/// Scratch of `goal_map()`: labels and component list (reused; no allocation in steady state).
struct goal_workspace {
  std::vector<std::int32_t> labels;  ///< (H_p · W_p) component labels
  std::vector<component> components;  ///< components of the goal
  std::vector<std::uint8_t> tmp;      ///< (H_p · W_p) intermediate mask
};

/// FILM's FMM target (FILM_SPEC §2.4) on the padded grid. `goal` is the padded H_p×W_p goal mask.
/// A goal of more than one cell is replaced by the (rounded) centres of its 8-connected components;
/// with `degree` > 0 the result is cross-dilated by that degree; when `found` the original region is
/// added back. `out` = the target mask (H_p×W_p).
/// @return the number of target cells (0 = empty goal).
inline std::size_t goal_map(const_mask_view goal, std::size_t degree, bool found, const planning_config& cfg,
                            mask_view out, goal_workspace& gw, morphology_workspace& ws) {
  const std::size_t h = goal.shape[0], w = goal.shape[1];
  detail::require(out.shape == goal.shape, "film::goal_map(): out shape differs from goal shape");
  detail::require(h == 0 || w <= 1 || (goal.strides[1] == 1 && out.strides[1] == 1),
                  "film::goal_map(): column strides ", goal.strides[1], " and ", out.strides[1], ", expected 1");
  const auto row_in = [&](std::size_t r) { return goal.data + static_cast<std::ptrdiff_t>(r) * goal.strides[0]; };
  const auto row_out = [&](std::size_t r) { return out.data + static_cast<std::ptrdiff_t>(r) * out.strides[0]; };
  // Count the goal and find its bounding box: everything below happens inside the box grown by the
  // dilation's reach (clipped to the grid), which gives the same result as the whole grid.
  std::size_t count = 0, r0 = h, r1 = 0, c0 = w, c1 = 0;
  for (std::size_t r = 0; r < h; ++r) {
    const std::uint8_t* src = row_in(r);
    std::size_t k = 0;
    for (std::size_t c = 0; c < w; ++c) k += src[c] != 0;
    if (k == 0) continue;
    count += k;
    r0 = std::min(r0, r);
    r1 = r;
    std::size_t first = 0, last = w - 1;
    while (src[first] == 0) ++first;
    while (src[last] == 0) --last;
    c0 = std::min(c0, first);
    c1 = std::max(c1, last);
  }
  for (std::size_t r = 0; r < h; ++r) std::fill(row_out(r), row_out(r) + w, std::uint8_t{0});
  if (count == 0) return 0;
  const std::size_t reach = degree > 0 ? std::max(degree, cfg.goal_cross_half_thickness) : 0;
  const std::size_t br0 = r0 - std::min(r0, reach), br1 = std::min(h - 1, r1 + reach);
  const std::size_t bc0 = c0 - std::min(c0, reach), bc1 = std::min(w - 1, c1 + reach);
  const std::size_t bh = br1 - br0 + 1, bw = bc1 - bc0 + 1;
  const std::ptrdiff_t gi = static_cast<std::ptrdiff_t>(br0) * goal.strides[0] + static_cast<std::ptrdiff_t>(bc0);
  const const_mask_view g{goal.data + gi, {bh, bw}, goal.strides};
  const mask_view o{out.data + static_cast<std::ptrdiff_t>(br0) * out.strides[0] + static_cast<std::ptrdiff_t>(bc0),
                    {bh, bw}, out.strides};
  if (gw.tmp.size() < bh * bw) gw.tmp.resize(h * w);
  if (gw.labels.size() < bh * bw) gw.labels.resize(h * w);
  const mask_view tmp = make_view(gw.tmp.data(), bh, bw);
  if (count > 1) {
    std::fill(gw.tmp.begin(), gw.tmp.begin() + static_cast<std::ptrdiff_t>(bh * bw), std::uint8_t{0});
    (void)label_components(g, make_view(gw.labels.data(), bh, bw), gw.components, ws);
    for (const component& k : gw.components) {
      // Means over the box, shifted back to the grid (exact: integer sums, see docs/planning.md).
      const long r = std::clamp(std::lround(k.row_mean + static_cast<double>(br0)), 0L, static_cast<long>(h) - 1);
      const long c = std::clamp(std::lround(k.col_mean + static_cast<double>(bc0)), 0L, static_cast<long>(w) - 1);
      tmp(static_cast<std::size_t>(r) - br0, static_cast<std::size_t>(c) - bc0) = 1;
    }
  } else {
    for (std::size_t r = 0; r < bh; ++r)
      for (std::size_t c = 0; c < bw; ++c) tmp(r, c) = g(r, c) != 0;
  }
  if (degree > 0)
    dilate_cross(tmp, o, degree, ws, cfg.goal_cross_half_thickness);
  else
    for (std::size_t r = 0; r < bh; ++r)
      for (std::size_t c = 0; c < bw; ++c) o(r, c) = tmp(r, c);
  std::size_t n = 0;
  for (std::size_t r = 0; r < bh; ++r)
    for (std::size_t c = 0; c < bw; ++c) {
      if (found && g(r, c) != 0) o(r, c) = 1;
      n += o(r, c) != 0;
    }
  return n;
}

/// FILM's stop threshold in cells (FILM_SPEC §2.5): `max((stop − d)/cell, min_stop_cells)` with
/// d = heavy_dilation_stop_reduction_m when `degree >= heavy_dilation_degree`, else 0 (11 or 7 cells).
[[nodiscard]] inline double stop_threshold_cells(std::size_t degree, const planning_config& cfg) noexcept {
  const double d = degree >= cfg.heavy_dilation_degree ? cfg.heavy_dilation_stop_reduction_m : 0.0;
  return std::max((cfg.stop_distance_m - d) * 100.0 / (cfg.cell_size_m * 100.0), cfg.min_stop_cells);
}

/// `dist_mask(i, j) = max(step, √((i + 0.5 − step)² + (j + 0.5 − step)²))` of FILM's short-term-goal
/// window (FILM_SPEC §2.5; the +0.5 makes it slightly asymmetric), i, j ∈ [0, 2·step].
[[nodiscard]] inline double stg_dist_mask(std::size_t i, std::size_t j, std::size_t step) noexcept {
  const double s = static_cast<double>(step);
  const double di = static_cast<double>(i) + 0.5 - s, dj = static_cast<double>(j) + 0.5 - s;
  return std::max(s, std::sqrt(di * di + dj * dj));
}

/// The short-term goal and stop decision (FILM_SPEC §2.5).
struct stg_result {
  cell goal{};       ///< short-term goal, map cell (same frame as `agent`)
  bool stop = false;  ///< distance at the agent below the stop threshold
  double agent_distance = 0.0;  ///< distance at the agent, cells (+inf = unreachable)
};

/// FILM's short-term goal from a distance field: among the 9 candidates of the (2·step+1)² window
/// around `agent` (the centre, ±step along rows/cols, and the 4 corners), the one minimising
/// Δ = d − d(agent), candidates with Δ / dist_mask < reject_ratio rejected (set to +1); ties → first
/// in row-major order. Cells off the grid or unreachable count as `unreachable_value`. With
/// `planning_config::stg_window_fallback`, a centre win without stop falls back to the window's
/// lowest-distance cell whose Δ / dist_mask is not below reject_ratio (ties: first in row-major order).
/// @param distance callable `double(cell)`: the field (+inf = unreachable or blocked).
/// @param unreachable_value what FILM fills unreachable cells with (its field max + 1).
template <class Distance>
[[nodiscard]] stg_result short_term_goal(const Distance& distance, cell agent, std::size_t degree,
                                         double unreachable_value, const planning_config& cfg) {
  const auto step = static_cast<std::int32_t>(cfg.step_size);
  const auto value = [&](cell c) {
    const double v = distance(c);
    return std::isfinite(v) ? v : unreachable_value;
  };
  stg_result res;
  res.agent_distance = distance(agent);
  const double centre = value(agent);
  res.stop = centre < stop_threshold_cells(degree, cfg);
  double best = std::numeric_limits<double>::infinity();
  res.goal = agent;
  for (std::int32_t i = 0; i <= 2 * step; i += step)
    for (std::int32_t j = 0; j <= 2 * step; j += step) {
      const cell c{agent.row + i - step, agent.col + j - step};
      double delta = value(c) - centre;
      const double ratio = delta / stg_dist_mask(static_cast<std::size_t>(i), static_cast<std::size_t>(j), cfg.step_size);
      if (ratio < cfg.reject_ratio) delta = 1.0;
      if (delta < best) {
        best = delta;
        res.goal = c;
      }
    }
  if (cfg.stg_window_fallback && !res.stop && res.goal == agent) {
    double lowest = centre;  // the window cell of lowest distance, if any is lower than the agent's
    for (std::int32_t i = -step; i <= step; ++i)
      for (std::int32_t j = -step; j <= step; ++j) {
        const cell c{agent.row + i, agent.col + j};
        const double v = value(c);
        // FILM's rejection, as for the candidates: a drop steeper than reject_ratio per cell cannot be
        // walked (a goal cell behind the obstacle the agent faces).
        const double mask = stg_dist_mask(static_cast<std::size_t>(i + step), static_cast<std::size_t>(j + step), cfg.step_size);
        if (v < lowest && (v - centre) / mask >= cfg.reject_ratio) {
          lowest = v;
          res.goal = c;
        }
      }
  }
  return res;
}

/// The heading minus the direction from `agent` to `stg`, in degrees wrapped to (−180, 180] as FILM
/// wraps it (FILM_SPEC §2.6: `(angle_agent − angle_st_goal) % 360`, minus 360 above 180); > 0 = the
/// short-term goal lies to the right. Every action rule below reads this one angle.
/// @param theta_deg heading (0° = +col, 90° = +row).
[[nodiscard]] inline double relative_goal_deg(cell agent, double theta_deg, cell stg) noexcept {
  const double goal_deg = rad_to_deg(std::atan2(static_cast<double>(stg.row - agent.row),
                                                static_cast<double>(stg.col - agent.col)));
  const auto wrap = [](double a) {  // to (−180, 180]
    double x = std::fmod(a, 360.0);
    if (x <= -180.0) x += 360.0;
    if (x > 180.0) x -= 360.0;
    return x;
  };
  return wrap(wrap(theta_deg) - goal_deg);
}

/// FILM's action rule (FILM_SPEC §2.6): angle to the short-term goal vs the heading; more than
/// `turn_threshold_deg` to the left ⇒ rotate_left, to the right ⇒ rotate_right, else move_ahead.
/// @param theta_deg heading (0° = +col, 90° = +row).
[[nodiscard]] inline action_kind choose_action(cell agent, double theta_deg, cell stg, const planning_config& cfg) {
  const double rel = relative_goal_deg(agent, theta_deg, stg);
  if (rel > cfg.turn_threshold_deg) return action_kind::rotate_right;
  if (rel < -cfg.turn_threshold_deg) return action_kind::rotate_left;
  return action_kind::move_ahead;
}

/// Not in FILM (planning_config::avoid_blocked_moves): the action rule at a cell from which
/// MoveAheads were blocked along some of the four lattice headings (`blocked`: bit k set = the
/// heading 90·k degrees). Among the headings not blocked, the one nearest the short-term goal's
/// direction, if it is less than 90° off: move ahead when it is the current heading, else turn
/// toward it (for the opposite heading, to the side FILM's rule turns). FILM's ±45° rule would
/// turn back and forth between a blocked heading and this one. With nothing blocked, FILM's rule
/// exactly. When no such heading exists (or the short-term goal is the agent's cell), FILM's rule
/// (choose_action()), with a MoveAhead along a blocked heading replaced by a turn toward the goal's
/// side (right when it is straight ahead).
/// @param theta_deg heading, a multiple of 90° (0° = +col, 90° = +row).
[[nodiscard]] inline action_kind choose_action_avoiding(cell agent, double theta_deg, cell stg, unsigned blocked,
                                                        const planning_config& cfg) {
  const double rel = relative_goal_deg(agent, theta_deg, stg);
  const long h = ((std::lround(theta_deg / 90.0) % 4) + 4) % 4;
  const auto is_blocked = [&](int turn) { return ((blocked >> ((h + turn / 90 + 4) % 4)) & 1u) != 0; };
  if (blocked != 0 && stg != agent) {
    int best = 0;
    double best_off = std::numeric_limits<double>::infinity();
    for (const int turn : {0, 90, -90, 180}) {  // ties: the current heading, then left (> 0 = left)
      const double off = std::fabs(wrap_deg(rel + static_cast<double>(turn)));
      if (!is_blocked(turn) && off < best_off - 1e-9) best_off = off, best = turn;
    }
    if (best_off < 90.0 - 1e-9) {
      if (best == 0) return action_kind::move_ahead;
      if (best == 180) return rel >= 0 ? action_kind::rotate_right : action_kind::rotate_left;  // FILM's side
      return best > 0 ? action_kind::rotate_left : action_kind::rotate_right;
    }
  }
  const action_kind a = choose_action(agent, theta_deg, stg, cfg);
  if (a == action_kind::move_ahead && is_blocked(0)) return rel >= 0 ? action_kind::rotate_right : action_kind::rotate_left;
  return a;
}

FILM_END_NAMESPACE
