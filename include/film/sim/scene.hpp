/// @file
/// film::sim's scene model: a room of axis-aligned boxes in ALFRED world coordinates, the
/// interactive objects with their AI2-THOR-like state, the agent's free-space grid, the agent and
/// the episode's goal (FILM_SPEC §5.9, §6.1–6.5).
///
/// ## Conventions (read this first)
/// - **World frame** = AI2-THOR's: metres, **y up**, x and z horizontal. The agent's yaw follows
///   AI2-THOR: yaw 0° faces **+z**, 90° faces **+x**, 180° faces −z, 270° faces −x (a right turn adds
///   90°). The camera horizon is positive **looking down** (ALFRED: 30 = looking 30° below level).
/// - Every solid thing is an axis-aligned box (`aabb`, `lo <= hi` componentwise).
/// - Objects are addressed by their **index** in `scene::objects` (stable for the lifetime of the
///   scene; slicing appends slices and deactivates the whole object, it never reorders). The
///   index is also the object's instance id in rendered frames. Structures (walls, floor, ceiling,
///   non-interactive furniture) get instance ids `objects.size() + k`.
/// - `scene_object::id` is an ALFRED-style objectId `Type|±xx.xx|±yy.yy|±zz.zz`
///   (e.g. `Apple|-00.14|+00.96|+02.93`, FILM_SPEC §6.3); slices are `<parentId>|AppleSliced_<k>`,
///   sink basins `Sink|…|SinkBasin`. ALFRED's goal conditions match object ids by **substring**
///   (FILM_SPEC §6.5), so generated scenes must follow this format (see `make_object_id`).
/// - Containment is stored once, as `scene_object::parent` (the index of the receptacle the object
///   is directly in or on, −1 for none); `scene::contents()` derives ALFRED's
///   `receptacleObjectIds` and `scene::ancestors()` its `parentReceptacles`.
///
/// The structs are plain aggregates: build them field by field, then call `validate_scene()`.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <film/config.hpp>
#include <film/core/errors.hpp>
#include <film/core/task.hpp>
#include <film/core/vocabulary.hpp>

FILM_BEGIN_NAMESPACE

namespace sim {

/// A point or vector in the world frame, metres (y up).
struct vec3 {
  double x = 0.0;  ///< x, metres
  double y = 0.0;  ///< y (up), metres
  double z = 0.0;  ///< z, metres
  friend bool operator==(const vec3&, const vec3&) = default;
};

/// An axis-aligned box in the world frame, metres. Valid when `lo <= hi` on every axis.
struct aabb {
  vec3 lo;  ///< minimum corner
  vec3 hi;  ///< maximum corner

  /// A box from its centre and full extents (size), metres.
  [[nodiscard]] static aabb from_center(vec3 center, vec3 size) noexcept {
    return {{center.x - size.x / 2, center.y - size.y / 2, center.z - size.z / 2},
            {center.x + size.x / 2, center.y + size.y / 2, center.z + size.z / 2}};
  }
  /// Centre of the box.
  [[nodiscard]] vec3 center() const noexcept { return {(lo.x + hi.x) / 2, (lo.y + hi.y) / 2, (lo.z + hi.z) / 2}; }
  /// Full extents.
  [[nodiscard]] vec3 size() const noexcept { return {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}; }
  /// True when lo <= hi on every axis and all coordinates are finite.
  [[nodiscard]] bool valid() const noexcept {
    return std::isfinite(lo.x) && std::isfinite(lo.y) && std::isfinite(lo.z) && std::isfinite(hi.x) &&
           std::isfinite(hi.y) && std::isfinite(hi.z) && lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z;
  }
  /// True when `p` lies in the closed box.
  [[nodiscard]] bool contains(vec3 p) const noexcept {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
  }
  /// True when `b` lies in this box, with a tolerance of `tol_m` metres on every side.
  [[nodiscard]] bool contains(const aabb& b, double tol_m = 0.0) const noexcept {
    return b.lo.x >= lo.x - tol_m && b.lo.y >= lo.y - tol_m && b.lo.z >= lo.z - tol_m && b.hi.x <= hi.x + tol_m &&
           b.hi.y <= hi.y + tol_m && b.hi.z <= hi.z + tol_m;
  }
  /// True when the interiors of the two boxes overlap.
  [[nodiscard]] bool overlaps(const aabb& b) const noexcept {
    return lo.x < b.hi.x && b.lo.x < hi.x && lo.y < b.hi.y && b.lo.y < hi.y && lo.z < b.hi.z && b.lo.z < hi.z;
  }
  friend bool operator==(const aabb&, const aabb&) = default;
};

/// A face of a box, named by its outward normal.
enum class face : std::uint8_t { pos_x, neg_x, pos_y, neg_y, pos_z, neg_z };

/// How a receptacle holds objects.
enum class holding : std::uint8_t {
  none,    ///< not a receptacle
  on_top,  ///< objects stand on the box's top face (CounterTop, Table, Shelf, Sofa, …); rendered solid
  inside,  ///< objects lie inside the box (Fridge, Drawer, SinkBasin, Bowl, …); rendered as a shell
           ///< open on `scene_object::opening`, or solid while an openable one is closed
};

/// The kind of a structure (non-interactive geometry).
enum class structure_kind : std::uint8_t { wall, floor, ceiling, furniture };

/// Non-interactive geometry: walls, floor, ceiling and furniture that is not an ALFRED object.
struct structure {
  structure_kind kind = structure_kind::wall;  ///< what it is (sets its colour)
  aabb box;                                    ///< its box, metres
  class_id cls = no_class;                     ///< its class when it has one (else no_class)
  friend bool operator==(const structure&, const structure&) = default;
};

/// An interactive object or receptacle, with the properties and state AI2-THOR tracks
/// (an ALFRED receptacle such as a Fridge and a small object such as an Apple are both objects;
/// movable receptacles such as a Mug are pickupable *and* receptacles).
struct scene_object {
  std::string id;          ///< ALFRED objectId, e.g. "Apple|-00.14|+00.96|+02.93" (unique in the scene)
  class_id cls = no_class; ///< class (ALFRED vocabulary id)
  aabb box;                ///< current box, metres (moves with pickup/put)

  // --- properties (fixed) ---
  bool pickupable = false;            ///< can be picked up
  holding holds = holding::none;      ///< receptacle kind (none = not a receptacle)
  face opening = face::pos_y;         ///< the open face of an `inside` receptacle (its door side)
  bool openable = false;              ///< can be opened/closed (Fridge, Cabinet, Drawer, Microwave, Safe, Box)
  bool toggleable = false;            ///< can be toggled on/off (Faucet, Microwave, DeskLamp, FloorLamp, …)
  bool sliceable = false;             ///< can be sliced with a knife (Apple, Bread, Lettuce, Potato, Tomato, Egg)
  bool dirtyable = false;             ///< can be dirty/cleaned (Plate, Mug, …)

  // --- state ---
  bool active = true;   ///< false once sliced (replaced by its slices): not rendered, not interactable
  bool is_open = false; ///< open (openable only)
  bool is_on = false;   ///< toggled on (toggleable only)
  bool is_dirty = false;///< dirty (dirtyable only)
  bool is_hot = false;  ///< heated in a microwave (informational; goals use scene::heated)
  bool is_cold = false; ///< cooled in a fridge (informational; goals use scene::cooled)
  bool is_sliced = false; ///< has been sliced (whole object) / is a slice (slices)
  std::int32_t parent = -1; ///< index of the receptacle the object is directly in/on, −1 = none

  /// True when the object is a receptacle.
  [[nodiscard]] bool is_receptacle() const noexcept { return holds != holding::none; }
  friend bool operator==(const scene_object&, const scene_object&) = default;
};

/// The agent's free-space grid (ALFRED's reachable positions, 0.25 m grid).
/// Cell (row, col) has its centre at `(x0_m + col·cell_m, z0_m + row·cell_m)`: **rows run along +z,
/// columns along +x**. `free[row·cols + col] != 0` means the agent may stand there.
struct free_grid {
  double x0_m = 0.0;    ///< x of the centre of column 0, metres
  double z0_m = 0.0;    ///< z of the centre of row 0, metres
  double cell_m = 0.25; ///< cell edge, metres (ALFRED's gridSize)
  std::size_t rows = 0; ///< cells along z
  std::size_t cols = 0; ///< cells along x
  std::vector<std::uint8_t> free; ///< rows · cols flags, non-zero = reachable

  /// The cell whose centre is nearest to (x_m, z_m); may be off the grid (then `contains` is false).
  [[nodiscard]] std::array<std::int64_t, 2> cell_of(double x_m, double z_m) const noexcept {
    return {static_cast<std::int64_t>(std::llround((z_m - z0_m) / cell_m)),
            static_cast<std::int64_t>(std::llround((x_m - x0_m) / cell_m))};
  }
  /// True when (row, col) is on the grid.
  [[nodiscard]] bool contains(std::int64_t row, std::int64_t col) const noexcept {
    return row >= 0 && col >= 0 && static_cast<std::size_t>(row) < rows && static_cast<std::size_t>(col) < cols;
  }
  /// True when (row, col) is on the grid and free.
  [[nodiscard]] bool is_free(std::int64_t row, std::int64_t col) const noexcept {
    return contains(row, col) && free[static_cast<std::size_t>(row) * cols + static_cast<std::size_t>(col)] != 0;
  }
  /// True when the cell nearest to (x_m, z_m) is free and (x_m, z_m) is within 1 cm of its centre.
  [[nodiscard]] bool is_free_at(double x_m, double z_m) const noexcept {
    const auto [r, c] = cell_of(x_m, z_m);
    const double dx = x_m - (x0_m + static_cast<double>(c) * cell_m);
    const double dz = z_m - (z0_m + static_cast<double>(r) * cell_m);
    return is_free(r, c) && std::abs(dx) < 0.01 && std::abs(dz) < 0.01;
  }
  /// World x of the centre of column `col`, metres.
  [[nodiscard]] double x_of(std::int64_t col) const noexcept { return x0_m + static_cast<double>(col) * cell_m; }
  /// World z of the centre of row `row`, metres.
  [[nodiscard]] double z_of(std::int64_t row) const noexcept { return z0_m + static_cast<double>(row) * cell_m; }
  friend bool operator==(const free_grid&, const free_grid&) = default;
};

/// The camera: pinhole, square pixels, `f = (W/2)/tan(hfov/2)` (as film::pinhole_camera::from_hfov).
struct camera_spec {
  std::size_t width_px = 300;   ///< W (ALFRED: 300)
  std::size_t height_px = 300;  ///< H (ALFRED: 300)
  double hfov_deg = 60.0;       ///< horizontal field of view, degrees (ALFRED: 60)
  friend bool operator==(const camera_spec&, const camera_spec&) = default;
};

/// The agent's state.
struct agent_state {
  double x_m = 0.0;              ///< world x, metres (a free_grid cell centre)
  double z_m = 0.0;              ///< world z, metres
  int yaw_deg = 0;               ///< 0, 90, 180 or 270; 0 faces +z, 90 faces +x
  int horizon_deg = 30;          ///< camera pitch, degrees, > 0 looks down; in [min_horizon, max_horizon]
  double camera_height_m = 1.5759; ///< camera height above the floor (y = 0), metres
  std::int32_t held = -1;        ///< index of the held object, −1 = empty hand
  friend bool operator==(const agent_state&, const agent_state&) = default;
};

/// Horizon limits of the ALFRED agent, degrees (FILM_SPEC §6.1: expert plans reach −30 … 60).
inline constexpr int min_horizon_deg = -30;
/// See min_horizon_deg.
inline constexpr int max_horizon_deg = 60;
/// ALFRED's visibility distance for interactions, metres (FILM_SPEC §6.1).
inline constexpr double visibility_distance_m = 1.5;
/// ALFRED's grid step, metres.
inline constexpr double step_size_m = 0.25;

/// The episode's goal: ALFRED's task type and `pddl_params`, the goal sentence (and step-by-step
/// instructions when known) and the expert length.
struct goal_spec {
  task_type type = task_type::pick_and_place_simple; ///< task type
  class_id object_target = no_class;  ///< the object class (unsliced, as in pddl_params)
  class_id parent_target = no_class;  ///< the final receptacle class (no_class for look_at_obj_in_light)
  class_id mrecep_target = no_class;  ///< the movable receptacle class (movable-recep tasks)
  class_id toggle_target = no_class;  ///< the lamp class (look_at_obj_in_light)
  bool object_sliced = false;         ///< the object must be sliced
  std::string sentence;               ///< the goal instruction (ALFRED's task_desc)
  std::vector<std::string> steps;     ///< the step-by-step instructions (ALFRED's high_descs); may be empty
  std::size_t expert_length = 0;      ///< L*: number of expert low-level actions (FILM_SPEC §6.6)
  std::string task_id;                ///< free identifier (ALFRED's task path, or "gen-<seed>")
  friend bool operator==(const goal_spec&, const goal_spec&) = default;
};

/// A complete episode: room geometry, objects, free space, agent, camera and goal, plus the
/// simulator's state-change bookkeeping (ALFRED's cleaned/heated/cooled object sets, FILM_SPEC §6.4).
struct scene {
  std::string name;                   ///< e.g. "FloorPlan1" or "gen-kitchen-42"
  aabb bounds;                        ///< the room's extent, metres; everything lies inside it
  std::vector<structure> structures;  ///< walls, floor, ceiling, furniture
  std::vector<scene_object> objects;  ///< interactive objects (index = instance id)
  free_grid grid;                     ///< where the agent may stand
  agent_state agent;                  ///< the agent (start state in a stored scene)
  camera_spec camera;                 ///< the camera
  goal_spec goal;                     ///< the task
  std::vector<std::int32_t> cleaned;  ///< indices of objects in ALFRED's cleaned set
  std::vector<std::int32_t> heated;   ///< indices of objects in ALFRED's heated set
  std::vector<std::int32_t> cooled;   ///< indices of objects in ALFRED's cooled set

  /// Indices of the active objects directly in/on receptacle `r` (ALFRED's receptacleObjectIds).
  [[nodiscard]] std::vector<std::int32_t> contents(std::int32_t r) const {
    std::vector<std::int32_t> out;
    for (std::size_t i = 0; i < objects.size(); ++i)
      if (objects[i].active && objects[i].parent == r) out.push_back(static_cast<std::int32_t>(i));
    return out;
  }
  /// Indices of every receptacle that contains object `o`, directly or through others, nearest
  /// first (AI2-THOR's parentReceptacles).
  [[nodiscard]] std::vector<std::int32_t> ancestors(std::int32_t o) const {
    std::vector<std::int32_t> out;
    for (std::int32_t p = objects[static_cast<std::size_t>(o)].parent; p >= 0 && out.size() <= objects.size();
         p = objects[static_cast<std::size_t>(p)].parent)
      out.push_back(p);
    return out;
  }
  /// Indices of the active objects in/on receptacle `r` directly or through other receptacles
  /// (a Mug in a Fridge is in the Fridge: AI2-THOR's receptacle trigger boxes hold both).
  /// This is what the rules and the goal conditions mean by "in R".
  [[nodiscard]] std::vector<std::int32_t> inside(std::int32_t r) const {
    std::vector<std::int32_t> out;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (!objects[i].active) continue;
      std::size_t hops = 0;
      for (std::int32_t p = objects[i].parent; p >= 0 && hops <= objects.size(); p = objects[static_cast<std::size_t>(p)].parent, ++hops)
        if (p == r) {
          out.push_back(static_cast<std::int32_t>(i));
          break;
        }
    }
    return out;
  }
  /// True when object `o` is held by the agent or lies in/on the held object.
  [[nodiscard]] bool is_carried(std::int32_t o) const noexcept {
    std::size_t hops = 0;
    for (std::int32_t p = o; p >= 0 && hops <= objects.size(); p = objects[static_cast<std::size_t>(p)].parent, ++hops)
      if (p == agent.held) return true;
    return false;
  }
  /// The nearest closed receptacle that shuts object `o` in, or −1: an openable receptacle that holds
  /// objects inside (a Fridge, Cabinet, Drawer, Microwave, Safe or Box), closed, that contains `o`
  /// directly or through others. AI2-THOR neither shows nor lets the agent reach such objects (the
  /// door hides them), also where an imported box with a class-typical size would let part of the
  /// object stick out.
  [[nodiscard]] std::int32_t shut_in_by(std::int32_t o) const noexcept {
    std::size_t hops = 0;
    for (std::int32_t p = objects[static_cast<std::size_t>(o)].parent; p >= 0 && hops <= objects.size();
         p = objects[static_cast<std::size_t>(p)].parent, ++hops) {
      const scene_object& r = objects[static_cast<std::size_t>(p)];
      if (r.holds == holding::inside && r.openable && !r.is_open) return p;
    }
    return -1;
  }
  /// True when object `o` is shut in a closed receptacle (shut_in_by()).
  [[nodiscard]] bool is_shut_in(std::int32_t o) const noexcept { return shut_in_by(o) >= 0; }
  /// Index of the object with objectId `id`, or −1.
  [[nodiscard]] std::int32_t find(std::string_view id) const noexcept {
    for (std::size_t i = 0; i < objects.size(); ++i)
      if (objects[i].id == id) return static_cast<std::int32_t>(i);
    return -1;
  }
  /// Index of the object with objectId `id`. @throws std::out_of_range naming the id.
  [[nodiscard]] std::int32_t index_of(std::string_view id) const {
    const std::int32_t i = find(id);
    if (i < 0) detail::raise<std::out_of_range>("film::sim::scene::index_of(): no object '", id, "' in scene '", name, "'");
    return i;
  }
  friend bool operator==(const scene&, const scene&) = default;
};

/// An ALFRED-style objectId for class `cls` at `p`: `Type|±xx.xx|±yy.yy|±zz.zz`
/// (two decimals, sign always printed, at least two integer digits), e.g. `Apple|-00.14|+00.96|+02.93`.
[[nodiscard]] inline std::string make_object_id(class_id cls, vec3 p) {
  std::string s(alfred_class_name(cls));
  const auto coord = [&s](double v) {
    char buf[32];
    const double r = std::round(v * 100.0) / 100.0;
    std::snprintf(buf, sizeof buf, "|%c%05.2f", r < 0 ? '-' : '+', std::abs(r));
    s += buf;
  };
  coord(p.x);
  coord(p.y);
  coord(p.z);
  return s;
}

/// Fills an object's fixed properties from ALFRED's class lists (pickupable = not a fixed
/// receptacle; openable, toggleable, sliceable, dirtyable, receptacle kind and opening face
/// from the class; Laptops are openable and start open, as in THOR). Use as a starting point; any field may be overridden afterwards.
/// Toggleable appliances (not in ALFRED's Toggleable list): Faucet, Microwave, Toaster, CoffeeMachine,
/// StoveKnob, LightSwitch, Television, Laptop, DeskLamp, FloorLamp.
[[nodiscard]] inline scene_object make_object(class_id cls, aabb box, std::string id = {}) {
  scene_object o;
  o.cls = cls;
  o.box = box;
  o.id = id.empty() ? make_object_id(cls, box.center()) : std::move(id);
  const std::string_view n = alfred_class_name(cls);
  const auto any_of = [n](std::initializer_list<std::string_view> names) {
    for (auto x : names)
      if (x == n) return true;
    return false;
  };
  // Laptops open and close in THOR (ALFRED's expert plans close them before picking them up),
  // though they are not in ALFRED's OPENABLE_CLASS_LIST; THOR's scenes start them open.
  o.openable = is_openable(cls) || n == "Laptop";
  o.is_open = n == "Laptop";
  o.toggleable = is_toggle_target(cls) || any_of({"Faucet", "Microwave", "Toaster", "CoffeeMachine", "StoveKnob",
                                                  "LightSwitch", "Television", "Laptop"});
  o.sliceable = is_sliceable(cls);
  o.dirtyable = any_of({"Bowl", "Cup", "Mug", "Pan", "Plate", "Pot", "Cloth"});
  if (is_receptacle(cls)) {
    const bool inside = o.openable || any_of({"SinkBasin", "BathtubBasin", "Bowl", "Cup", "Mug", "Pot", "Pan",
                                              "GarbageCan", "LaundryHamper", "Box", "Cart"});
    o.holds = inside ? holding::inside : holding::on_top;
    o.opening = face::pos_y;
  }
  // Pickupable: ALFRED's small objects and movable receptacles; fixed receptacles and appliances are not.
  const bool fixed = (is_receptacle(cls) && !is_movable_receptacle(cls)) ||
                     any_of({"Faucet", "StoveKnob", "LightSwitch", "Television", "FloorLamp", "Window", "Blinds",
                             "Curtains", "Mirror", "Painting", "Poster", "ShowerDoor", "ShowerGlass", "Chair",
                             "HousePlant", "LaundryHamperLid", "PaintingHanger", "Sink", "Bathtub"});
  o.pickupable = !fixed;
  return o;
}

namespace detail {
inline void check_box(const aabb& b, const std::string& what, const scene& s) {
  film::detail::require(b.valid(), "film::sim::validate_scene(): ", what, " has an invalid box (lo > hi or not finite) in scene '",
                        s.name, "'");
  film::detail::require(s.bounds.contains(b, 1e-6), "film::sim::validate_scene(): ", what, " box [", b.lo.x, ", ", b.lo.y,
                        ", ", b.lo.z, "] – [", b.hi.x, ", ", b.hi.y, ", ", b.hi.z, "] is outside the room bounds of scene '",
                        s.name, "'");
}
}  // namespace detail

/// Checks a scene's invariants: valid boxes inside `bounds`, known classes, unique non-empty ids,
/// parents that are receptacles (no cycles), a held object that is pickupable and has no parent,
/// a grid with rows·cols flags and a positive cell size, the agent on a free cell with yaw in
/// {0, 90, 180, 270} and horizon in [−30, 60], a camera of positive size with hfov in (0, 180),
/// and bookkeeping indices in range.
/// @throws std::invalid_argument naming the offending field and value.
inline void validate_scene(const scene& s) {
  using film::detail::require;
  require(s.bounds.valid(), "film::sim::validate_scene(): bounds invalid in scene '", s.name, "'");
  for (std::size_t k = 0; k < s.structures.size(); ++k)
    detail::check_box(s.structures[k].box, "structures[" + std::to_string(k) + "]", s);
  const auto n = static_cast<std::int32_t>(s.objects.size());
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const scene_object& o = s.objects[i];
    const std::string what = "objects[" + std::to_string(i) + "] '" + o.id + "'";
    require(!o.id.empty(), "film::sim::validate_scene(): objects[", i, "].id is empty");
    require(o.cls >= 0 && static_cast<std::size_t>(o.cls) < alfred_class_count, "film::sim::validate_scene(): ", what,
            ".cls ", o.cls, " is not an ALFRED class id");
    if (static_cast<std::int32_t>(i) != s.agent.held) detail::check_box(o.box, what, s);
    require(o.parent >= -1 && o.parent < n, "film::sim::validate_scene(): ", what, ".parent ", o.parent,
            " is not an object index");
    if (o.parent >= 0)
      require(s.objects[static_cast<std::size_t>(o.parent)].is_receptacle(), "film::sim::validate_scene(): ", what,
              ".parent '", s.objects[static_cast<std::size_t>(o.parent)].id, "' is not a receptacle");
    std::int32_t p = o.parent;
    for (std::int32_t hops = 0; p >= 0; ++hops) {
      require(hops <= n && p != static_cast<std::int32_t>(i), "film::sim::validate_scene(): ", what,
              ".parent chain has a cycle");
      p = s.objects[static_cast<std::size_t>(p)].parent;
    }
    for (std::size_t j = 0; j < i; ++j)
      require(s.objects[j].id != o.id, "film::sim::validate_scene(): duplicate object id '", o.id, "'");
  }
  const free_grid& g = s.grid;
  require(std::isfinite(g.cell_m) && g.cell_m > 0.0, "film::sim::validate_scene(): grid.cell_m ", g.cell_m, " must be > 0");
  require(g.free.size() == g.rows * g.cols, "film::sim::validate_scene(): grid.free has ", g.free.size(),
          " entries, expected rows·cols = ", g.rows * g.cols);
  const agent_state& a = s.agent;
  require(a.yaw_deg == 0 || a.yaw_deg == 90 || a.yaw_deg == 180 || a.yaw_deg == 270,
          "film::sim::validate_scene(): agent.yaw_deg ", a.yaw_deg, " is not 0, 90, 180 or 270");
  require(a.horizon_deg >= min_horizon_deg && a.horizon_deg <= max_horizon_deg && a.horizon_deg % 15 == 0,
          "film::sim::validate_scene(): agent.horizon_deg ", a.horizon_deg, " is not a multiple of 15 in [-30, 60]");
  require(g.is_free_at(a.x_m, a.z_m), "film::sim::validate_scene(): agent position (", a.x_m, ", ", a.z_m,
          ") is not a free grid cell centre");
  require(std::isfinite(a.camera_height_m) && a.camera_height_m > 0.0, "film::sim::validate_scene(): agent.camera_height_m ",
          a.camera_height_m, " must be > 0");
  require(a.held >= -1 && a.held < n, "film::sim::validate_scene(): agent.held ", a.held, " is not an object index");
  if (a.held >= 0) {
    const scene_object& h = s.objects[static_cast<std::size_t>(a.held)];
    require(h.pickupable && h.parent == -1, "film::sim::validate_scene(): agent.held '", h.id,
            "' must be pickupable and have no parent");
  }
  require(s.camera.width_px > 0 && s.camera.height_px > 0, "film::sim::validate_scene(): camera size ", s.camera.width_px,
          " x ", s.camera.height_px, " must be > 0");
  require(s.camera.hfov_deg > 0.0 && s.camera.hfov_deg < 180.0, "film::sim::validate_scene(): camera.hfov_deg ",
          s.camera.hfov_deg, " must be in (0, 180)");
  for (const auto* set : {&s.cleaned, &s.heated, &s.cooled})
    for (std::int32_t i : *set)
      require(i >= 0 && i < n, "film::sim::validate_scene(): state set entry ", i, " is not an object index");
}

}  // namespace sim

FILM_END_NAMESPACE
