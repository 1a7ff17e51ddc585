/// @file
/// FILM's navigation configuration, traversable map (FILM_SPEC §2.2) and collision strip (§2.3).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <film/config.hpp>
#include <film/core/errors.hpp>
#include <film/core/grid_geometry.hpp>
#include <film/core/strided_view.hpp>
#include <film/map/morphology.hpp>

FILM_BEGIN_NAMESPACE

/// Every number of FILM's deterministic navigation (FILM_SPEC §2, Table 0), as named fields.
struct planning_config {
  double cell_size_m = 0.05;             ///< map resolution (Table 0: 5 cm)
  float obstacle_threshold = 0.5f;       ///< §2.2.1: obstacle where the channel value > this (rint)
  std::size_t obstacle_dilation = 4;     ///< §2.2.2: edge of the square dilation of obstacles, cells
  std::size_t agent_clearance = 1;       ///< §2.2.6: (2k+1)² block around the agent forced traversable
  std::size_t pad = 1;                   ///< §2.2.7: traversable border added around the map, cells
  std::size_t border_dilation = 1;       ///< §2.2.8: disk radius dilating the non-traversable set, cells
  double collision_threshold_m = 0.20;   ///< §2.3: a MoveAhead that moved less than this collided
  double collision_same_pose_m = 0.05;   ///< §2.3: |Δx|, |Δy| below this ⇒ the strip widens
  std::size_t collision_width = 5;       ///< §2.3: initial / reset strip width, cells
  std::size_t collision_width_step = 5;  ///< §2.3: widening per repeated collision, cells
  std::size_t collision_width_max = 15;  ///< §2.3: cap of the strip width, cells
  std::size_t collision_depth = 2;       ///< §2.3: strip depth (i ∈ {0, 1}), cells
  std::size_t collision_offset = 4;      ///< §2.3: strip starts this many cells ahead of the agent
  std::size_t goal_cross_half_thickness = 2;  ///< §2.4: cross dilation bands are 2·2+1 = 5 cells wide
  std::size_t step_size = 5;             ///< §2.5: short-term-goal look-ahead (window ±5), cells
  double stop_distance_m = 0.55;         ///< §2.5: stop when the goal distance is below this
  double heavy_dilation_stop_reduction_m = 0.2;  ///< §2.5: subtracted from the stop distance ...
  std::size_t heavy_dilation_degree = 6;  ///< §2.5: ... when the goal dilation degree is at least this
  double min_stop_cells = 0.2;           ///< §2.5: lower bound of the stop threshold, cells
  double reject_ratio = -1.5;            ///< §2.5: candidates with Δ/dist_mask below this are rejected
  double turn_threshold_deg = 45.0;      ///< §2.6: |relative angle| above this ⇒ turn 90°
  std::size_t max_goal_dilation = 60;    ///< §2.7: growing goal dilation stops below this degree
  bool semantic_policy = true;           ///< §2.7: FILM's published runs use the semantic policy
  int fmm_order = 2;                     ///< §2.5: scikit-fmm's default order, as FILM calls it
  /// Not in FILM (off by default): after a MoveAhead that collided, a short-term goal at exactly
  /// ±turn_threshold_deg (a diagonal of the 0.25 m lattice) makes the agent turn toward it instead of
  /// bumping again. FILM's strict `> 45` keeps moving ahead there and can stay stuck (docs/planning.md).
  bool turn_on_blocked_diagonal = false;
  /// Not in FILM (off by default): when none of the 9 short-term-goal candidates improves on the
  /// agent's own cell and the stop test fails (the path leaves the 0.25 m lattice through a gap
  /// between candidates), the cell of lowest distance in the whole (2·step+1)² window becomes the
  /// short-term goal. FILM keeps the agent's cell as the goal, which makes the action rule turn to
  /// heading 0° and can loop (docs/planning.md). With exit_at_agent_level off the navigator then queries the whole window.
  bool stg_window_fallback = false;
  /// Not a FILM rule, a speed-up with identical decisions (on by default): `navigator` keeps the last
  /// distance field and reuses it when the FMM target is the same, the short-term-goal candidates were
  /// frozen by that solve and no cell whose traversability changed since lies within 2 cells of a cell
  /// at or below the candidates' largest distance (FMM values up to a level depend only on cells up
  /// to that level). tests/planning compares decisions with and without it on random episodes.
  bool reuse_distance_field = true;
  /// Not a FILM rule, a speed-up with identical decisions (on by default): when the field cannot be
  /// reused, the solve resumes the last one (`fast_marching_resume()`: the values frozen before the
  /// first cell within 2 cells of a changed one are kept, and the march goes on from there) instead of
  /// starting from the target. Same values bit for bit; what an agent whose map grows near it saves
  /// is the part of the field between the target and the changes. Needs the exact queue.
  bool resume_distance_field = true;
  /// Not a FILM rule, a speed-up with identical decisions (on by default): the FMM solve's only query
  /// is the agent's cell, with `fmm_options::complete_query_level`, instead of the 9 short-term-goal
  /// candidates (or the whole window with stg_window_fallback). §2.5 compares each candidate with the
  /// agent's distance d: only candidates at or below d can win or be rejected, and the solve freezes
  /// exactly those; the others are above d whatever their value. The march stops at the agent's
  /// level instead of the window's farthest candidate (up to ~7 cells further). With a blocked agent
  /// cell (agent_clearance = 0) the candidates are queried as before.
  bool exit_at_agent_level = true;
  /// Not a FILM rule, a speed-up with identical decisions (on by default): while the §2.7 dilation
  /// fallback grows the goal, a degree whose target has no cell in or 4-adjacent to the agent's
  /// 4-connected traversable region is unreachable (the march spreads exactly over 4-connected
  /// traversable cells from the unblocked goal cells), so its FMM solve is skipped.
  bool skip_unreachable_solves = true;
  /// Not in FILM (0 = off, FILM). When the goal is still unreachable after the §2.7 growing goal
  /// dilation, before FILM's wall goal: the navigator rebuilds the traversable map with the obstacles
  /// dilated by a square of this edge (cells, < obstacle_dilation) instead of obstacle_dilation,
  /// forgets the collision strips marked so far (§2.3: FILM never clears them within an episode; new
  /// collisions are marked again), and tries the goal again from dilation degree 0. It keeps the
  /// relaxed map until the goal changes
  /// (navigator::new_goal()). FILM's 4×4 dilation (20 cm) can close the gaps of a tight room — the agent
  /// is then boxed in by its own map (every goal unreachable, every wall goal at its own cell), and so
  /// can the collision strips.
  std::size_t relaxed_obstacle_dilation = 0;
  /// Not in FILM (0 = off, FILM: the relaxed map and the square goal are tried only once the cross
  /// fails at every degree up to max_goal_dilation). When a *found* target is still unreachable at
  /// this cross-dilation degree, the navigator first tries relaxed_obstacle_dilation's map (degrees 0
  /// to this one; kept until the goal changes, as there), then square_goal_fallback's square (on the
  /// configured map), before growing the cross further; when neither reaches the target, the
  /// configured map, its collision strips and the degree are restored and §2.7 goes on from this
  /// degree as without the option. Why: at degree d the agent stops up to about d · cell + 0.35 m
  /// from the object's centre, along one arm of the cross; past the automaton's visibility distance
  /// (1.5 m) it cannot interact from there, while a gap the 4×4 obstacle dilation closes, or an
  /// approach diagonal from the object, may be a few cells away (docs/planning.md: valid_seen
  /// episode 66 stopped 2.4 m from a floor lamp at degree 48). Cells of cross dilation; needs
  /// relaxed_obstacle_dilation or square_goal_fallback, and < max_goal_dilation − 1.
  std::size_t early_fallback_degree = 0;
  /// Not in FILM (false = FILM). FILM handles an unreachable goal (§2.7) only after the first
  /// decision of an episode; at the first one the agent's distance is the filled value (field max + 1),
  /// which passes the stop test whenever the goal's reachable field is small, so an object seen in the
  /// first frame but unreachable is "reached" where the agent stands: the look-around fails and the
  /// object's region is deleted before the agent ever went toward it. true: §2.7 from the first decision.
  bool fallback_from_first_decision = false;
  /// Not in FILM (false = FILM). The navigator remembers every MoveAhead that was blocked (agent cell
  /// and heading) and never issues it again from the same cell and heading. At such a cell the
  /// action comes from choose_action_avoiding(): the unblocked heading nearest the short-term goal
  /// if it is less than 90° off, else a turn toward the goal's side (right when it is straight
  /// ahead); a vetoed move marks its collision strip again (§2.3, current width). The simulator is
  /// deterministic, so the repeated move would fail again and count toward ALFRED's 10-failure
  /// limit; FILM's strips alone do not stop it once relaxed_obstacle_dilation has forgotten them, or
  /// when the short-term goal lies beside a strip. In film+ since the eleventh session
  /// (docs/planning.md).
  bool avoid_blocked_moves = false;
  /// Not in FILM (false = as relaxed_obstacle_dilation says). With avoid_blocked_moves: when the
  /// relaxed map forgets the collision strips, the strip of every MoveAhead remembered as blocked
  /// is marked again at the initial collision_width (FILM's widening, up to collision_width_max, is
  /// what closes a room's gaps; a move known to be blocked stays blocked). Without it, a planner
  /// that entered the relaxed map routes the agent through a move it will not issue again: the
  /// veto turns the agent away there, the strip marked then makes the goal unreachable, and after
  /// the next goal change (a new search goal every 25 decisions, §3.1) the relaxed retry forgets
  /// it again, a cycle that lasts until the step limit. When those strips shrink the agent's
  /// 4-connected traversable region to less than `boxed_in_area_m2` (they box it in where the map's
  /// obstacles close the other ways out, which the relaxed map is there to open), they are
  /// forgotten too, as without the option (docs/planning.md).
  bool relaxed_keeps_blocked_moves = false;
  /// relaxed_keeps_blocked_moves: a region smaller than this boxes the agent in, m² (1 m² = 400 cells of 5 cm).
  double boxed_in_area_m2 = 1.0;
  /// Not in FILM (false = FILM). Under heavy goal dilation (degree ≥ heavy_dilation_degree) §2.5
  /// stops only 0.35 m from the dilated goal. Next to a counter or sink the agent often cannot get
  /// that close: it stands 0.35–0.55 m away, the short-term goal is a goal cell straight ahead (goal
  /// cells are unblocked, so the collision strip cannot divert it) and the same MoveAhead is blocked
  /// until ALFRED's 10-failure limit ends the episode (docs/history/agent.md, ninth session). true: after a
  /// blocked MoveAhead toward a found object, the stop test uses the unreduced stop_distance_m.
  bool stop_when_blocked_near_goal = false;
  /// Not in FILM (0 = off, FILM). §2.7 grows a *cross* around the goal's centres: its arms run
  /// along rows and columns only, so a found object whose reachable approach lies diagonally from it
  /// (a microwave in a counter corner, seen across the counter) stays unreachable at every degree and
  /// FILM wanders wall goals until the step limit (docs/history/agent.md, ninth session). With k > 0, when the
  /// cross fails up to max_goal_dilation (and the relaxed map, if on, fails too), the target becomes
  /// the found region dilated by a square of half-width 1, 2, … k cells, the first that the agent can
  /// reach; it is kept until the goal changes. The stop test is then the heavy-dilation one (§2.5),
  /// so the agent stops up to k · cell + 0.35 m from the object. FILM's wall goal follows if none is.
  std::size_t square_goal_fallback = 0;

  /// @throws std::invalid_argument naming the first field out of range.
  void validate() const {
    detail::require(std::isfinite(cell_size_m) && cell_size_m > 0, "film::planning_config::validate(): cell_size_m ",
                    cell_size_m, " must be finite and > 0");
    detail::require(obstacle_dilation >= 1, "film::planning_config::validate(): obstacle_dilation 0, expected >= 1");
    detail::require(relaxed_obstacle_dilation < obstacle_dilation,
                    "film::planning_config::validate(): relaxed_obstacle_dilation ", relaxed_obstacle_dilation,
                    " must be < obstacle_dilation ", obstacle_dilation, " (0 = off)");
    detail::require(early_fallback_degree == 0 ||
                        ((relaxed_obstacle_dilation > 0 || square_goal_fallback > 0) &&
                         early_fallback_degree + 1 < max_goal_dilation),
                    "film::planning_config::validate(): early_fallback_degree ", early_fallback_degree,
                    " needs relaxed_obstacle_dilation or square_goal_fallback > 0 (they are ", relaxed_obstacle_dilation,
                    ", ", square_goal_fallback, ") and must be < max_goal_dilation - 1 = ",
                    max_goal_dilation > 0 ? max_goal_dilation - 1 : 0, " (0 = off)");
    detail::require(step_size >= 1, "film::planning_config::validate(): step_size 0, expected >= 1");
    detail::require(collision_width >= 1 && collision_width <= collision_width_max,
                    "film::planning_config::validate(): collision_width ", collision_width, " must be in [1, ",
                    collision_width_max, "]");
    detail::require(stop_distance_m > 0, "film::planning_config::validate(): stop_distance_m ", stop_distance_m,
                    " must be > 0");
    detail::require(fmm_order == 1 || fmm_order == 2, "film::planning_config::validate(): fmm_order ", fmm_order,
                    " must be 1 or 2");
    detail::require(std::isfinite(boxed_in_area_m2) && boxed_in_area_m2 >= 0,
                    "film::planning_config::validate(): boxed_in_area_m2 ", boxed_in_area_m2, " must be finite and >= 0");
    detail::require(!relaxed_keeps_blocked_moves || avoid_blocked_moves,
                    "film::planning_config::validate(): relaxed_keeps_blocked_moves needs avoid_blocked_moves (the "
                    "navigator remembers blocked moves only with it)");
    detail::require(turn_threshold_deg > 0 && turn_threshold_deg < 180,
                    "film::planning_config::validate(): turn_threshold_deg ", turn_threshold_deg, " must be in (0, 180)");
  }
};

namespace detail {

/// The traversable map composed from the general morphology kernels (`dilate_square`, `dilate_disk`):
/// the obviously-correct version of `traversable_map`, used for configurations the row kernel does
/// not cover and as the reference of its tests. Shapes are checked by the caller.
inline void traversable_map_kernels(strided_view<const float, 2> obstacle, const_mask_view collision,
                                    const_mask_view visited,
                            cell agent, const planning_config& cfg, mask_view scratch, mask_view out,
                            morphology_workspace& ws) {
  const std::size_t h = obstacle.shape[0], w = obstacle.shape[1], p = cfg.pad;
  // Steps 1-2 in the interior of `scratch` (the border stays obstacle-free: FILM pads after dilating).
  for (std::size_t r = 0; r < out.shape[0]; ++r)
    for (std::size_t c = 0; c < out.shape[1]; ++c) scratch(r, c) = 0;
  for (std::size_t r = 0; r < h; ++r)
    for (std::size_t c = 0; c < w; ++c) scratch(r + p, c + p) = obstacle(r, c) > cfg.obstacle_threshold ? 1 : 0;
  // Dilate only the map part (a view of the interior), then build traversability.
  mask_view inner{scratch.data + static_cast<std::ptrdiff_t>(p) * scratch.strides[0] + static_cast<std::ptrdiff_t>(p),
                  {h, w}, scratch.strides};
  mask_view outer{out.data + static_cast<std::ptrdiff_t>(p) * out.strides[0] + static_cast<std::ptrdiff_t>(p), {h, w},
                  out.strides};
  dilate_square(inner, outer, cfg.obstacle_dilation, ws);  // outer = dilated obstacles
  const cell a{std::clamp<std::int32_t>(agent.row, 0, static_cast<std::int32_t>(h) - 1),
               std::clamp<std::int32_t>(agent.col, 0, static_cast<std::int32_t>(w) - 1)};
  const auto k = static_cast<std::int32_t>(cfg.agent_clearance);
  for (std::size_t r = 0; r < h; ++r)
    for (std::size_t c = 0; c < w; ++c) {
      bool t = outer(r, c) == 0;
      if (collision.data != nullptr && collision(r, c) != 0) t = false;
      if (visited.data != nullptr && visited(r, c) != 0) t = true;
      const auto dr = static_cast<std::int32_t>(r) - a.row, dc = static_cast<std::int32_t>(c) - a.col;
      if (dr >= -k && dr <= k && dc >= -k && dc <= k) t = true;
      inner(r, c) = t ? 0 : 1;  // scratch now holds the non-traversable set
    }
  // Step 7: the border of scratch is already 0 (traversable). Step 8.
  dilate_disk(scratch, out, cfg.border_dilation, ws);
  for (std::size_t r = 0; r < out.shape[0]; ++r)
    for (std::size_t c = 0; c < out.shape[1]; ++c) out(r, c) = out(r, c) != 0 ? 0 : 1;
}


/// The traversable map in contiguous row passes over bytes (auto-vectorised at -O3): threshold, the
/// square as `obstacle_dilation` shifted ORs per row and per column, the collision / visited / agent
/// rules, then the disk as shifted ORs of its rows. The same result as `traversable_map_kernels`
/// (tests/planning check it on random maps). @pre unit column strides, shapes checked by the caller.
inline void traversable_map_rows(strided_view<const float, 2> obstacle, const_mask_view collision,
                                 const_mask_view visited, cell agent, const planning_config& cfg, mask_view scratch,
                                 mask_view out, morphology_workspace& ws) {
  const std::size_t h = obstacle.shape[0], w = obstacle.shape[1], p = cfg.pad;
  const std::size_t hp = h + 2 * p, wp = w + 2 * p;
  ws.reserve(hp, wp);
  const std::size_t before = (cfg.obstacle_dilation - 1) / 2, after = cfg.obstacle_dilation / 2;
  std::uint8_t* FILM_RESTRICT hd = ws.mask.data();  // h × w: obstacles dilated along rows
  const auto row_of = [](auto view, std::size_t r) {
    return view.data + static_cast<std::ptrdiff_t>(r) * view.strides[0];
  };
  // dst[c] |= src[c + d] for every d in [−lo, hi] with c + d inside [0, n).
  const auto or_shifts = [](std::uint8_t* FILM_RESTRICT dst, const std::uint8_t* FILM_RESTRICT src, std::size_t n,
                            std::size_t lo, std::size_t hi) {
    for (std::size_t d = 1; d <= lo && d < n; ++d)
      for (std::size_t c = d; c < n; ++c) dst[c] = static_cast<std::uint8_t>(dst[c] | src[c - d]);
    for (std::size_t d = 1; d <= hi && d < n; ++d)
      for (std::size_t c = 0; c + d < n; ++c) dst[c] = static_cast<std::uint8_t>(dst[c] | src[c + d]);
  };
  // Steps 1-2a: threshold (into out's interior, free until step 8) and the square's row reach.
  for (std::size_t r = 0; r < h; ++r) {
    const float* FILM_RESTRICT src = row_of(obstacle, r);
    std::uint8_t* FILM_RESTRICT ob = row_of(out, r + p) + p;
    const float thr = cfg.obstacle_threshold;
    for (std::size_t c = 0; c < w; ++c) ob[c] = src[c] > thr ? 1 : 0;
    std::uint8_t* FILM_RESTRICT dst = hd + r * w;
    std::copy(ob, ob + w, dst);
    or_shifts(dst, ob, w, before, after);
  }
  // Steps 2b-6: the square's column reach, collisions blocked, visited cells free, into scratch's
  // interior (scratch = the blocked set); the border stays free (step 7).
  for (std::size_t r = 0; r < p; ++r) {
    std::fill(row_of(scratch, r), row_of(scratch, r) + wp, std::uint8_t{0});
    std::fill(row_of(scratch, hp - 1 - r), row_of(scratch, hp - 1 - r) + wp, std::uint8_t{0});
  }
  for (std::size_t r = 0; r < h; ++r) {
    std::uint8_t* FILM_RESTRICT row = row_of(scratch, r + p);
    std::fill(row, row + p, std::uint8_t{0});
    std::fill(row + p + w, row + wp, std::uint8_t{0});
    std::uint8_t* FILM_RESTRICT b = row + p;
    const std::size_t r0 = r >= before ? r - before : 0, r1 = std::min(h - 1, r + after);
    std::copy(hd + r0 * w, hd + r0 * w + w, b);
    for (std::size_t q = r0 + 1; q <= r1; ++q) {
      const std::uint8_t* FILM_RESTRICT s = hd + q * w;
      for (std::size_t c = 0; c < w; ++c) b[c] = static_cast<std::uint8_t>(b[c] | s[c]);
    }
    if (collision.data != nullptr) {
      const std::uint8_t* FILM_RESTRICT k = row_of(collision, r);
      for (std::size_t c = 0; c < w; ++c) b[c] = static_cast<std::uint8_t>(b[c] | (k[c] != 0));
    }
    if (visited.data != nullptr) {
      const std::uint8_t* FILM_RESTRICT v = row_of(visited, r);
      for (std::size_t c = 0; c < w; ++c) b[c] = static_cast<std::uint8_t>(b[c] & (v[c] == 0));
    }
  }
  const auto k = static_cast<std::int64_t>(cfg.agent_clearance);
  const std::int64_t ar = std::clamp<std::int64_t>(agent.row, 0, static_cast<std::int64_t>(h) - 1);
  const std::int64_t ac = std::clamp<std::int64_t>(agent.col, 0, static_cast<std::int64_t>(w) - 1);
  const std::int64_t r_end = std::min<std::int64_t>(static_cast<std::int64_t>(h) - 1, ar + k);
  const std::int64_t c_end = std::min<std::int64_t>(static_cast<std::int64_t>(w) - 1, ac + k);
  for (std::int64_t r = std::max<std::int64_t>(0, ar - k); r <= r_end; ++r)
    for (std::int64_t c = std::max<std::int64_t>(0, ac - k); c <= c_end; ++c)
      row_of(scratch, static_cast<std::size_t>(r) + p)[static_cast<std::size_t>(c) + p] = 0;
  // Step 8: the disk of radius R is, per row offset dr, a row reach of floor(sqrt(R² − dr²)).
  const auto rad = static_cast<std::int64_t>(cfg.border_dilation);
  for (std::size_t r = 0; r < hp; ++r) {
    std::uint8_t* FILM_RESTRICT o = row_of(out, r);
    std::fill(o, o + wp, std::uint8_t{0});
    for (std::int64_t dr = -rad; dr <= rad; ++dr) {
      const std::int64_t q = static_cast<std::int64_t>(r) + dr;
      if (q < 0 || q >= static_cast<std::int64_t>(hp)) continue;
      std::int64_t reach = 0;
      while ((reach + 1) * (reach + 1) + dr * dr <= rad * rad) ++reach;
      const std::uint8_t* FILM_RESTRICT s = row_of(scratch, static_cast<std::size_t>(q));
      for (std::size_t c = 0; c < wp; ++c) o[c] = static_cast<std::uint8_t>(o[c] | s[c]);
      or_shifts(o, s, wp, static_cast<std::size_t>(reach), static_cast<std::size_t>(reach));
    }
    for (std::size_t c = 0; c < wp; ++c) o[c] = static_cast<std::uint8_t>(o[c] == 0);
  }
}

}  // namespace detail

/// FILM's traversable map (FILM_SPEC §2.2), padded: `out` is (H + 2·pad) × (W + 2·pad), 1 = traversable.
///  1. obstacle where `obstacle(r, c) > obstacle_threshold`; 2. dilated by a square of
///  `obstacle_dilation` (scipy's origin for even sizes); 3. traversable = not dilated; 4. collision
///  cells blocked; 5. visited cells traversable; 6. the (2·agent_clearance+1)² block around `agent`
///  traversable; 7. a `pad`-cell traversable border; 8. the non-traversable set dilated by a disk
///  of `border_dilation` and complemented.
/// @param obstacle H×W obstacle channel (values in [0, 1]). @param collision H×W mask or empty.
/// @param visited H×W mask or empty. @param agent the agent's cell (unpadded, clipped to the map).
/// @param scratch H_p×W_p scratch mask. @param ws morphology scratch.
/// @throws std::invalid_argument for mismatched shapes.
/// Runs in row passes whose cost grows with `obstacle_dilation` and `border_dilation`² (FILM's 4 and 1:
/// about a dozen passes over the map); views with a column stride other than 1 or dilations above 8
/// use the general morphology kernels (same result).
inline void traversable_map(strided_view<const float, 2> obstacle, const_mask_view collision, const_mask_view visited,
                            cell agent, const planning_config& cfg, mask_view scratch, mask_view out,
                            morphology_workspace& ws) {
  const std::size_t h = obstacle.shape[0], w = obstacle.shape[1], p = cfg.pad;
  detail::require(out.shape[0] == h + 2 * p && out.shape[1] == w + 2 * p, "film::traversable_map(): out has shape ",
                  out.shape[0], " x ", out.shape[1], ", expected ", h + 2 * p, " x ", w + 2 * p);
  detail::require(scratch.shape == out.shape, "film::traversable_map(): scratch shape differs from out");
  detail::require(collision.data == nullptr || (collision.shape[0] == h && collision.shape[1] == w),
                  "film::traversable_map(): collision has shape ", collision.shape[0], " x ", collision.shape[1],
                  ", expected ", h, " x ", w);
  detail::require(visited.data == nullptr || (visited.shape[0] == h && visited.shape[1] == w),
                  "film::traversable_map(): visited has shape ", visited.shape[0], " x ", visited.shape[1],
                  ", expected ", h, " x ", w);
  const auto unit = [](auto view) { return view.data == nullptr || view.shape[1] <= 1 || view.strides[1] == 1; };
  if (unit(obstacle) && unit(collision) && unit(visited) && unit(scratch) && unit(out) && cfg.obstacle_dilation <= 8 &&
      cfg.border_dilation <= 8)
    detail::traversable_map_rows(obstacle, collision, visited, agent, cfg, scratch, out, ws);
  else
    detail::traversable_map_kernels(obstacle, collision, visited, agent, cfg, scratch, out, ws);
}

/// FILM's collision strip (FILM_SPEC §2.3) after a MoveAhead from `before` that ended at `after`:
/// when the agent moved less than `collision_threshold_m`, marks a `collision_depth`-cell-deep,
/// `width`-cell-wide strip starting `collision_offset` cells ahead of `before`, centred on its heading.
/// @param width the strip width in cells (the caller tracks FILM's widening, see
///   `next_collision_width`). @param collision H×W mask, updated in place.
/// @return true when a collision was recorded.
inline bool mark_collision(const pose2& before, const pose2& after, std::size_t width, const planning_config& cfg,
                           mask_view collision) {
  const double moved = std::hypot(after.x_m - before.x_m, after.y_m - before.y_m);
  if (!(moved < cfg.collision_threshold_m)) return false;
  const double t = deg_to_rad(before.theta_deg);
  const double s = cfg.cell_size_m;
  const auto h = static_cast<long>(collision.shape[0]), w = static_cast<long>(collision.shape[1]);
  const auto half = static_cast<long>(width / 2);
  for (std::size_t i = 0; i < cfg.collision_depth; ++i)
    for (std::size_t j = 0; j < width; ++j) {
      const double fi = static_cast<double>(i + cfg.collision_offset);
      const double fj = static_cast<double>(static_cast<long>(j) - half);
      const double wx = before.x_m + s * (fi * std::cos(t) + fj * std::sin(t));
      const double wy = before.y_m + s * (fi * std::sin(t) - fj * std::cos(t));
      const long r = std::clamp(std::lround(wy / s), 0L, h - 1);
      const long c = std::clamp(std::lround(wx / s), 0L, w - 1);
      collision(static_cast<std::size_t>(r), static_cast<std::size_t>(c)) = 1;
    }
  return true;
}

/// FILM's strip width for the next collision (FILM_SPEC §2.3): +step (capped) when the agent did not
/// move at all (|Δx|, |Δy| < collision_same_pose_m), else back to the initial width.
[[nodiscard]] inline std::size_t next_collision_width(std::size_t width, const pose2& before, const pose2& after,
                                                      const planning_config& cfg) noexcept {
  if (std::fabs(before.x_m - after.x_m) < cfg.collision_same_pose_m &&
      std::fabs(before.y_m - after.y_m) < cfg.collision_same_pose_m)
    return std::min(width + cfg.collision_width_step, cfg.collision_width_max);
  return cfg.collision_width;
}

FILM_END_NAMESPACE
