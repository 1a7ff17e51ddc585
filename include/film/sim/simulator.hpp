/// @file
/// film::sim::simulator — the embedded ALFRED stand-in as a film::Environment: ALFRED's action
/// set with its preconditions and state changes over a film::sim::scene, rendered by
/// film::sim::renderer (FILM_SPEC §5.3–5.4, §5.9, §6.1–6.4).
///
/// Rules (all distances metres, angles degrees):
/// - `MoveAhead_k`: k/25 steps of 0.25 m along the yaw; each step must land on a free cell of the
///   scene's free_grid, else the action fails and the agent stays where it was.
/// - `RotateLeft/Right_k`: yaw ∓/± k (multiples of 90); always succeeds.
/// - `LookUp/Down_k`: horizon ∓/± k; fails when the result leaves [−30, 60]. `_0` is a no-op success.
/// - Interactions with a mask choose their target as ALFRED does (§5.3): per instance in the current
///   instance frame, IoU = |mask ∩ instance| / |mask ∪ instance|, sorted descending, dropping the
///   held object and structures, keeping pickupable/receptacle/openable/toggleable/sliceable
///   objects; none → "Bad interact mask". `execute()` names the target by objectId instead (for
///   replaying ALFRED's expert `low_actions`).
/// - Every interaction target must be visible: it has pixels in the current frame and the nearest
///   of them is within 1.5 m of the agent's vertical axis (floor to camera height) — AI2-THOR's
///   `visibility_distance`, measured like its visibility capsule (see nearest_distance()).
/// - Pickup: target pickupable, hand empty; the object (with anything inside it) leaves its receptacle.
/// - Put: an object in hand, target a receptacle that accepts it (film::can_hold, §6.2; knives go
///   anywhere, as in ALFRED's expert plans) and is open if it is openable and not a Box
///   (film::needs_open_to_place: THOR puts into closed Boxes); the held object is placed there (with its contents) at the free spot nearest to the
///   surface's centre, or at the centre when the receptacle is crowded (forceAction=True).
/// - Open/Close: target openable and closed/open. Closing a Fridge cools its contents.
/// - ToggleOn/Off: target toggleable and off/on. A Microwave switched on heats its contents; a Faucet
///   switched on cleans the contents of the nearest visible SinkBasin (§6.4; ALFRED's empty-receptacle
///   reset quirk is an option, see simulator_options::empty_receptacle_resets_set).
/// - Slice: the held object's class name contains "Knife" (Knife, ButterKnife, §5.4), target
///   sliceable and not yet sliced; the object is replaced by slices `<id>|<Class>Sliced_<k>`,
///   k = 1 … slice_count(class).
/// Error texts start with the action's API name, e.g. "PickupObject: Apple|… is not visible".
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <film/config.hpp>
#include <film/core/action.hpp>
#include <film/core/errors.hpp>
#include <film/core/observation.hpp>
#include <film/core/vocabulary.hpp>
#include <film/sim/goals.hpp>
#include <film/sim/render.hpp>
#include <film/sim/scene.hpp>

FILM_BEGIN_NAMESPACE

namespace sim {

/// Options of the simulator.
struct simulator_options {
  double visibility_distance_m = sim::visibility_distance_m;  ///< interaction reach, metres (ALFRED 1.5)
  bool require_visibility = true;  ///< check visibility of interaction targets (off: diagnostics only)
  /// Measure the visibility distance from the camera (Euclidean) instead of AI2-THOR's capsule
  /// around the agent's vertical axis (floor to camera height), which is the default.
  bool visibility_from_camera = false;
  std::size_t max_steps = 1000;    ///< `done` once this many steps were taken (0 = never)
  std::size_t max_fails = 10;      ///< `done` once this many actions failed (0 = never)
  std::size_t slices = 0;          ///< pieces of a sliced object; 0 = ALFRED's per class (see slice_count)
  bool render_rgb = true;          ///< fill observation::rgb (else zeros)
  /// ALFRED's quirk (FILM_SPEC §6.4, §9.12): closing/toggling an *empty* receptacle resets the
  /// cooled/heated/cleaned set. Off by default: ALFRED's own validated expert plans close the
  /// emptied fridge after taking the cooled object out and still succeed, so THOR does not report
  /// the empty list as None there (21 of 251 valid_seen replays fail with the quirk on).
  bool empty_receptacle_resets_set = false;
  /// Draw what closed receptacles hold where it sticks out of their boxes (`build_geometry()`'s
  /// `draw_shut_in`), as film::sim did before the nineteenth session: a target can then be seen,
  /// but not picked up, inside a closed receptacle (as behind a see-through door). Off by default:
  /// AI2-THOR's doors hide what is inside.
  bool draw_shut_in = false;
};

/// Number of pieces AI2-THOR cuts a sliceable class into, as seen in ALFRED's expert plans
/// (slice ids `<Class>Sliced_<k>` are numbered from 1; the counts cover every index in the ALFRED
/// sample: Apple 3, Bread 10, Lettuce 7, Potato 8, Tomato 7; others 3).
[[nodiscard]] inline std::size_t slice_count(class_id c) {
  const std::string_view n = alfred_class_name(c);
  if (n == "Bread") return 10;
  if (n == "Potato") return 8;
  if (n == "Lettuce" || n == "Tomato") return 7;
  return 3;
}

/// The embedded simulator: an Environment over one scene (FILM_SPEC §5.9 episode semantics).
///
/// `reset()` restores the scene given at construction and returns the first frame (its `note` is
/// the goal sentence); `step()` executes one action. The current state is `state()`.
/// Not thread-safe; use one simulator per thread.
class simulator {
 public:
  /// @param s the episode (validated with validate_scene). @throws std::invalid_argument for an invalid scene.
  explicit simulator(scene s, simulator_options opt = {}) : start_(std::move(s)), opt_(opt), renderer_(start_.camera) {
    validate_scene(start_);
    film::detail::require(opt_.slices <= 64, "film::sim::simulator::simulator(): slices must be <= 64, got ", opt_.slices);
    reset_state();
  }

  /// Restores the start state and returns the first observation (note = goal sentence).
  [[nodiscard]] observation reset() {
    observation o;
    reset(o);
    return o;
  }
  /// reset() into a caller-owned observation, reusing its buffers (no allocation once sized).
  void reset(observation& out) {
    reset_state();
    fill_observation(out);
    out.note = state_.goal.sentence;
  }

  /// Executes one action; interactions use the action's mask (FILM_SPEC §5.3).
  /// @throws std::invalid_argument when an interaction's mask is not of the frame's size.
  [[nodiscard]] step_result step(const action& a) {
    step_result r;
    step(a, r);
    return r;
  }
  /// step() into a caller-owned result, reusing its buffers: the allocation-free path for loops
  /// (the by-value step() spends most of its time allocating and copying the 1 MB frame).
  void step(const action& a, step_result& out) { finish(run(a), out); }

  /// Executes an interaction on the object with objectId `target_id` (for PutObject: the
  /// receptacle, ALFRED's `receptacleObjectId`). Unknown ids fail with an error text, as in THOR.
  [[nodiscard]] step_result execute(action_kind kind, std::string_view target_id) {
    step_result r;
    execute(kind, target_id, r);
    return r;
  }
  /// execute() into a caller-owned result.
  void execute(action_kind kind, std::string_view target_id, step_result& out) {
    if (!is_interaction(kind)) return finish(run(action{kind, default_amount(kind), 0, 0, {}}), out);
    const std::int32_t t = state_.find(target_id);
    if (t < 0) return finish({false, std::string(to_string(kind)) + ": unknown object '" + std::string(target_id) + "'"}, out);
    finish(interact(kind, t), out);
  }

  /// The current scene state.
  [[nodiscard]] const scene& state() const noexcept { return state_; }
  /// The scene as given at construction (the episode's start).
  [[nodiscard]] const scene& start() const noexcept { return start_; }
  /// Steps taken since reset().
  [[nodiscard]] std::size_t steps() const noexcept { return steps_; }
  /// Failed steps since reset().
  [[nodiscard]] std::size_t failures() const noexcept { return fails_; }
  /// The options.
  [[nodiscard]] const simulator_options& options() const noexcept { return opt_; }
  /// The instance image of the current frame (H·W, −1 = none).
  [[nodiscard]] const std::vector<std::int32_t>& instance_frame() const noexcept { return inst_; }
  /// The depth image of the current frame (H·W metres, NaN = none).
  [[nodiscard]] const std::vector<float>& depth_frame() const noexcept { return depth_; }

  /// ALFRED's goal conditions of the current state (FILM_SPEC §6.5), visibility as is_visible().
  [[nodiscard]] goal_status goals() const {
    return goal_conditions(state_, [this](std::int32_t i) { return is_visible(i); });
  }

  /// True when object `i` is visible now: it has pixels in the current frame and the nearest of
  /// them is within the visibility distance (see nearest_distance()).
  [[nodiscard]] bool is_visible(std::int32_t i) const noexcept {
    return nearest_distance(i) <= opt_.visibility_distance_m;
  }
  /// Distance from the agent to the nearest pixel of object `i` in the current frame, metres;
  /// +inf when it has no pixel. Measured as AI2-THOR's visibility capsule does: to the agent's
  /// vertical axis between the floor and the camera (so horizontally for points below the camera),
  /// or from the camera itself when simulator_options::visibility_from_camera is set.
  [[nodiscard]] double nearest_distance(std::int32_t i) const noexcept {
    double best = std::numeric_limits<double>::infinity();
    const std::size_t w = state_.camera.width_px;
    const camera_pose pose = camera_of(state_.agent);
    for (std::size_t p = 0; p < inst_.size(); ++p) {
      if (inst_[p] != i) continue;
      const vec3 d = renderer_.ray_direction(pose, static_cast<double>(p / w), static_cast<double>(p % w));
      const double t = static_cast<double>(depth_[p]);
      if (opt_.visibility_from_camera) {
        best = std::min(best, t * std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z));
        continue;
      }
      const double y = pose.position.y + t * d.y;
      const double above = y > pose.position.y ? y - pose.position.y : (y < 0.0 ? -y : 0.0);
      best = std::min(best, std::hypot(t * d.x, t * d.z, above));
    }
    return best;
  }

 private:
  static int default_amount(action_kind k) noexcept {
    switch (k) {
      case action_kind::move_ahead: return 25;
      case action_kind::rotate_left:
      case action_kind::rotate_right: return 90;
      case action_kind::look_up:
      case action_kind::look_down: return 15;
      default: return 0;
    }
  }

  void reset_state() {
    state_ = start_;
    steps_ = fails_ = 0;
    const std::size_t n = state_.camera.width_px * state_.camera.height_px;
    depth_.assign(n, 0.0f);
    inst_.assign(n, -1);
    cat_.assign(n, -1);
    rgb_.assign(3 * n, 0);
    build_geometry(state_, geo_, opt_.draw_shut_in);
    render();
  }

  void render() {
    renderer_.render(geo_, camera_of(state_.agent),
                     {depth_.data(), inst_.data(), cat_.data(), opt_.render_rgb ? rgb_.data() : nullptr});
  }

  void fill_observation(observation& o) const {
    o.height_px = state_.camera.height_px;
    o.width_px = state_.camera.width_px;
    o.rgb.assign(rgb_.begin(), rgb_.end());
    o.depth_m.assign(depth_.begin(), depth_.end());
    o.instance_ids.assign(inst_.begin(), inst_.end());
    o.instance_classes.assign(geo_.instance_classes.begin(), geo_.instance_classes.end());
    o.horizon_deg = static_cast<double>(state_.agent.horizon_deg);
    o.note.reset();
  }

  /// What one action did.
  struct outcome {
    bool ok = false;
    std::string error;
    bool done = false;
  };

  outcome run(const action& a) {
    if (is_interaction(a.kind)) {
      film::detail::require(a.mask_rows == state_.camera.height_px && a.mask_cols == state_.camera.width_px,
                            "film::sim::simulator::step(): mask of ", a.mask_rows, " x ", a.mask_cols,
                            " does not match the frame ", state_.camera.height_px, " x ", state_.camera.width_px);
      const std::int32_t target = select_target(a.mask);
      if (target < 0) return {false, "Bad interact mask"};
      return interact(a.kind, target);
    }
    return navigate(a);
  }

  void finish(outcome oc, step_result& r) {
    ++steps_;
    if (!oc.ok) ++fails_;
    fill_observation(r.obs);
    r.success = oc.ok;
    r.error = oc.ok ? std::string{} : std::move(oc.error);
    r.done = oc.done || (opt_.max_steps > 0 && steps_ >= opt_.max_steps) || (opt_.max_fails > 0 && fails_ >= opt_.max_fails);
  }

  outcome navigate(const action& a) {
    agent_state& ag = state_.agent;
    switch (a.kind) {
      case action_kind::move_ahead: {
        if (a.amount < 0 || a.amount % 25 != 0)
          return {false, "MoveAhead: amount " + std::to_string(a.amount) + " is not a multiple of 25 cm"};
        const free_grid& g = state_.grid;
        auto [row, col] = g.cell_of(ag.x_m, ag.z_m);
        const int y = ag.yaw_deg;
        const std::int64_t dc = y == 90 ? 1 : (y == 270 ? -1 : 0), dr = y == 0 ? 1 : (y == 180 ? -1 : 0);
        for (int k = 0; k < a.amount / 25; ++k) {
          if (!g.is_free(row + dr, col + dc))
            return {false, "MoveAhead: blocked, (" + fmt(g.x_of(col + dc)) + ", " + fmt(g.z_of(row + dr)) +
                               ") is not a free position"};
          row += dr, col += dc;
        }
        ag.x_m = g.x_of(col);
        ag.z_m = g.z_of(row);
        render();
        return {true, {}};
      }
      case action_kind::rotate_left:
      case action_kind::rotate_right: {
        if (a.amount % 90 != 0)
          return {false, std::string(to_string(a.kind)) + ": " + std::to_string(a.amount) + " is not a multiple of 90 degrees"};
        const int d = a.kind == action_kind::rotate_right ? a.amount : -a.amount;
        ag.yaw_deg = (((ag.yaw_deg + d) % 360) + 360) % 360;
        render();
        return {true, {}};
      }
      case action_kind::look_up:
      case action_kind::look_down: {
        const int h = ag.horizon_deg + (a.kind == action_kind::look_down ? a.amount : -a.amount);
        if (h < min_horizon_deg || h > max_horizon_deg)
          return {false, std::string(to_string(a.kind)) + ": horizon " + std::to_string(h) + " is outside [" +
                           std::to_string(min_horizon_deg) + ", " + std::to_string(max_horizon_deg) + "]"};
        ag.horizon_deg = h;
        render();
        return {true, {}};
      }
      case action_kind::stop: return {true, {}, true};
      default: return {false, "unsupported action"};
    }
  }

  static std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
  }

  /// ALFRED's mask → object rule (FILM_SPEC §5.3). Returns −1 when nothing qualifies.
  [[nodiscard]] std::int32_t select_target(const std::vector<std::uint8_t>& mask) const {
    const std::size_t n_obj = state_.objects.size();
    std::vector<std::size_t> inter(n_obj, 0), area(n_obj, 0);
    std::size_t mask_area = 0;
    for (std::size_t p = 0; p < inst_.size(); ++p) {
      const bool m = mask[p] != 0;
      mask_area += m;
      const std::int32_t id = inst_[p];
      if (id < 0 || static_cast<std::size_t>(id) >= n_obj) continue;
      ++area[static_cast<std::size_t>(id)];
      inter[static_cast<std::size_t>(id)] += m;
    }
    std::int32_t best = -1;
    double best_iou = 0.0;
    for (std::size_t i = 0; i < n_obj; ++i) {
      if (inter[i] == 0 || static_cast<std::int32_t>(i) == state_.agent.held) continue;
      const scene_object& o = state_.objects[i];
      if (!(o.pickupable || o.is_receptacle() || o.openable || o.toggleable || o.sliceable)) continue;
      const double iou = static_cast<double>(inter[i]) / static_cast<double>(area[i] + mask_area - inter[i]);
      if (iou > best_iou) best_iou = iou, best = static_cast<std::int32_t>(i);
    }
    return best;
  }

  scene_object& obj(std::int32_t i) noexcept { return state_.objects[static_cast<std::size_t>(i)]; }

  outcome interact(action_kind kind, std::int32_t t) {
    const std::string name(to_string(kind));
    scene_object& o = obj(t);
    const auto fail = [&](const std::string& why) { return outcome{false, name + ": " + why}; };
    if (!o.active) return fail(o.id + " no longer exists");
    if (opt_.require_visibility && !is_visible(t)) {
      const double d = nearest_distance(t);
      return fail(o.id + " is not visible" + (std::isfinite(d) ? " (nearest pixel at " + fmt(d) + " m)" : " (not in view)"));
    }
    agent_state& ag = state_.agent;
    switch (kind) {
      case action_kind::pickup_object: {
        if (!o.pickupable) return fail(o.id + " is not pickupable");
        if (ag.held >= 0) return fail("hand is not empty, holding " + obj(ag.held).id);
        if (const std::int32_t c = state_.shut_in_by(t); c >= 0) return fail(o.id + " is inside the closed " + obj(c).id);
        o.parent = -1;
        ag.held = t;
        break;
      }
      case action_kind::put_object: {
        if (ag.held < 0) return fail("nothing in hand");
        const scene_object& h = obj(ag.held);
        if (!o.is_receptacle()) return fail(o.id + " is not a receptacle");
        if (!accepts(o, h)) return fail(h.id + " cannot be placed in " + o.id);
        if (o.openable && !o.is_open && needs_open_to_place(o.cls)) return fail(o.id + " is closed");
        if (const std::int32_t c = state_.shut_in_by(t); c >= 0)  // a receptacle shut in another
          return fail(o.id + " is inside the closed " + obj(c).id);
        std::int32_t anc = t;
        for (; anc >= 0 && anc != ag.held; anc = obj(anc).parent) {}
        if (anc == ag.held) return fail(o.id + " is inside the held " + h.id);
        place(ag.held, t);
        obj(ag.held).parent = t;
        ag.held = -1;
        break;
      }
      case action_kind::open_object:
      case action_kind::close_object: {
        const bool open = kind == action_kind::open_object;
        if (!o.openable) return fail(o.id + " is not openable");
        if (o.is_open == open) return fail(o.id + (open ? " is already open" : " is already closed"));
        o.is_open = open;
        if (!open && o.cls == alfred_class("Fridge")) update_set(state_.cooled, t, &scene_object::is_cold);
        break;
      }
      case action_kind::toggle_object_on:
      case action_kind::toggle_object_off: {
        const bool on = kind == action_kind::toggle_object_on;
        if (!o.toggleable) return fail(o.id + " is not toggleable");
        if (o.is_on == on) return fail(o.id + (on ? " is already on" : " is already off"));
        o.is_on = on;
        if (on && o.cls == alfred_class("Microwave")) update_set(state_.heated, t, &scene_object::is_hot);
        if (on && o.cls == alfred_class("Faucet")) {
          const std::int32_t basin = nearest_visible_basin(t);
          if (basin >= 0) {
            update_set(state_.cleaned, basin, nullptr);
            for (std::int32_t c : state_.inside(basin)) obj(c).is_dirty = false;
          }
        }
        break;
      }
      case action_kind::slice_object: {
        if (ag.held < 0 || alfred_class_name(obj(ag.held).cls).find("Knife") == std::string_view::npos)
          return fail("a knife must be held to slice");
        if (!o.sliceable) return fail(o.id + " is not sliceable");
        if (o.is_sliced) return fail(o.id + " is already sliced");
        slice(t);
        break;
      }
      default: return fail("not an interaction");
    }
    build_geometry(state_, geo_, opt_.draw_shut_in);
    render();
        return {true, {}};
  }

  /// Whether receptacle `r` takes object `o`: ALFRED's compatibility table (film::can_hold), plus
  /// knives anywhere — ALFRED's validated expert plans put the Knife/ButterKnife down in Fridges,
  /// Microwaves, Cabinets and GarbageCans after slicing, which THOR accepts (forceAction=True).
  [[nodiscard]] static bool accepts(const scene_object& r, const scene_object& o) {
    return can_hold(r.cls, o.cls) || alfred_class_name(o.cls).find("Knife") != std::string_view::npos;
  }

  /// ALFRED's bookkeeping (§6.4): set ∪= contents of r; an empty receptacle resets the set (quirk).
  void update_set(std::vector<std::int32_t>& set, std::int32_t r, bool scene_object::*flag) {
    const auto c = state_.inside(r);
    if (c.empty() && opt_.empty_receptacle_resets_set) {
      set.clear();
      return;
    }
    for (std::int32_t i : c) {
      if (std::find(set.begin(), set.end(), i) == set.end()) set.push_back(i);
      if (flag != nullptr) obj(i).*flag = true;
    }
  }

  [[nodiscard]] std::int32_t nearest_visible_basin(std::int32_t faucet) const {
    const class_id basin = alfred_class("SinkBasin");
    const vec3 f = state_.objects[static_cast<std::size_t>(faucet)].box.center();
    std::int32_t best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < state_.objects.size(); ++i) {
      const scene_object& o = state_.objects[i];
      if (o.cls != basin || !o.active) continue;
      if (opt_.require_visibility && !is_visible(static_cast<std::int32_t>(i))) continue;
      const vec3 c = o.box.center();
      const double d = std::hypot(c.x - f.x, c.y - f.y, c.z - f.z);
      if (d < best_d) best_d = d, best = static_cast<std::int32_t>(i);
    }
    return best;
  }

  /// Moves object `i` and everything inside it by `d`.
  void translate(std::int32_t i, vec3 d) {
    scene_object& o = obj(i);
    o.box.lo = {o.box.lo.x + d.x, o.box.lo.y + d.y, o.box.lo.z + d.z};
    o.box.hi = {o.box.hi.x + d.x, o.box.hi.y + d.y, o.box.hi.z + d.z};
    for (std::size_t k = 0; k < state_.objects.size(); ++k)
      if (state_.objects[k].parent == i) translate(static_cast<std::int32_t>(k), d);
  }

  /// Places object `h` on/in receptacle `r`: the free spot nearest to the surface's centre, on a
  /// 2.5 cm lattice, not overlapping the receptacle's other contents; when nothing fits, at the
  /// centre (PutObject is sent with forceAction=True, FILM_SPEC §5.4).
  void place(std::int32_t h, std::int32_t r) {
    const aabb rb = obj(r).box;
    const vec3 hs = obj(h).box.size();
    aabb area = rb;  // where the object's footprint may go
    double floor_y = rb.hi.y;
    if (obj(r).holds == holding::inside) {
      const vec3 sz = rb.size();
      const double t = std::min({0.02, sz.x / 4, sz.y / 4, sz.z / 4});
      area = {{rb.lo.x + t, rb.lo.y + t, rb.lo.z + t}, {rb.hi.x - t, rb.hi.y - t, rb.hi.z - t}};
      floor_y = area.lo.y;
    }
    const auto others = state_.contents(r);
    const vec3 c = area.center();
    const double sx = std::max(0.0, area.size().x - hs.x), sz = std::max(0.0, area.size().z - hs.z);
    const double step = 0.025;
    const int nx = static_cast<int>(sx / step), nz = static_cast<int>(sz / step);
    double best_d = std::numeric_limits<double>::infinity();
    vec3 best{};
    for (int ix = -nx / 2; ix <= nx / 2; ++ix)
      for (int iz = -nz / 2; iz <= nz / 2; ++iz) {
        const vec3 p{c.x + ix * step, floor_y + hs.y / 2, c.z + iz * step};
        const aabb cand = aabb::from_center(p, hs);
        bool clear = true;
        for (std::int32_t k : others)
          if (k != h && cand.overlaps(obj(k).box)) {
            clear = false;
            break;
          }
        if (!clear) continue;
        const double d = std::hypot(p.x - c.x, p.z - c.z);
        if (d < best_d) best_d = d, best = p;
      }
    if (!std::isfinite(best_d)) best = {c.x, floor_y + hs.y / 2, c.z};  // crowded: ALFRED's forceAction puts it anyway
    const vec3 cur = obj(h).box.center();
    translate(h, {best.x - cur.x, best.y - cur.y, best.z - cur.z});
  }

  /// Replaces object `t` by `opt_.slices` slices along its longest horizontal axis.
  void slice(std::int32_t t) {
    obj(t).is_sliced = true;
    const auto sliced = sliced_class(obj(t).cls);
    if (!sliced) return;  // e.g. Egg: ALFRED has no sliced class; it stays whole but counts as sliced
    obj(t).active = false;
    const scene_object whole = obj(t);
    const vec3 sz = whole.box.size();
    const bool along_x = sz.x >= sz.z;
    const std::size_t n = opt_.slices > 0 ? opt_.slices : slice_count(whole.cls);
    for (std::size_t k = 0; k < n; ++k) {
      aabb b = whole.box;
      const double a0 = static_cast<double>(k) / static_cast<double>(n), a1 = static_cast<double>(k + 1) / static_cast<double>(n);
      if (along_x) {
        b.lo.x = whole.box.lo.x + a0 * sz.x;
        b.hi.x = whole.box.lo.x + a1 * sz.x;
      } else {
        b.lo.z = whole.box.lo.z + a0 * sz.z;
        b.hi.z = whole.box.lo.z + a1 * sz.z;
      }
      scene_object s = make_object(*sliced, b, whole.id + "|" + std::string(alfred_class_name(*sliced)) + "_" + std::to_string(k + 1));
      s.pickupable = true;
      s.sliceable = false;
      s.is_sliced = true;
      s.parent = whole.parent;
      state_.objects.push_back(std::move(s));
    }
  }

  scene start_;
  scene state_;
  simulator_options opt_;
  renderer renderer_;
  render_geometry geo_;
  std::vector<float> depth_;
  std::vector<std::int32_t> inst_, cat_;
  std::vector<std::uint8_t> rgb_;
  std::size_t steps_ = 0, fails_ = 0;
};

}  // namespace sim

FILM_END_NAMESPACE
