/// @file
/// Imports a real ALFRED episode (`traj_data.json` + ALFRED's `gen/layouts`) as a film::sim scene
/// (FILM_SPEC §6.3, §6.7; issue 7 item 5).
///
/// What comes from where:
/// - **free space**: the floor plan's reachable positions (`FloorPlanN-layout.npy`, float64 N×2,
///   (x, z) on the 0.25 m grid). ALFRED's layouts are a conservative subset of where the agent can
///   stand: in 609 of the 1,051 trajectories of the development sample the expert's recorded
///   moves (and the `GotoLocation` targets of `plan.high_pddl`) leave it. With
///   `import_options::add_expert_path` (default) the cells the recorded plan walks through are
///   added, since the recording proves them reachable.
/// - **receptacles and fixed objects**: at the positions encoded in their objectIds
///   (`Type|±xx.xx|±yy.yy|±zz.zz`), collected from `FloorPlanN-openable.json`, from every
///   `objectId` / `receptacleObjectId` of `plan.low_actions` and from the receptacles named in
///   `plan.high_pddl` (`coordinateReceptacleObjectId`), with class-typical sizes
///   (`detail::episode_class_sizes`). Boxes are shrunk away from free cells so the agent never
///   stands inside furniture, on-top receptacles are lowered under the objects that rest on them,
///   and openable ones open towards the interaction pose of the openable file. Every sink basin
///   has a faucet: a plan names only the one the expert used, so a basin without a Faucet nearby
///   gets one behind it (`import_options::add_missing_faucets`). A fixed box that reaches down
///   into a fridge's or microwave's box stands on its top instead, a table recorded in its lower
///   half goes under it (`import_options::uncover_appliances`).
/// - **objects**: one per entry of `scene.object_poses`, bottom-centred at the recorded position,
///   with class-typical sizes; their objectIds are formatted from the position (AI2-THOR's
///   rounding differs from printf's in the last digit for ~0.5% of ids, so an expert id within
///   6 mm of a pose of its class names that object). Each object's parent is the receptacle it
///   rests on or lies in, by geometry.
/// - **state**: `object_toggles` (isOn per class), `dirty_and_empty` (dirtyable objects start dirty).
/// - **agent**: `init_action` (x, z, rotation, horizon); **goal**: `task_type`, `pddl_params`,
///   the chosen annotation's `task_desc` and `high_descs` (step-by-step instructions, optional), expert length = `plan.low_actions` size.
///
/// Requires nlohmann_json and xtensor's xnpy (both used by film's tools and tests).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <film/config.hpp>
#include <film/core/action.hpp>
#include <film/core/errors.hpp>
#include <film/core/task.hpp>
#include <film/core/vocabulary.hpp>
#include <film/sim/detail/episodes_sizes.hpp>
#include <film/sim/scene.hpp>

#include <nlohmann/json.hpp>
#if __has_include(<xtensor/io/xnpy.hpp>)
#include <xtensor/io/xnpy.hpp>
#else
#include <xtensor/xnpy.hpp>
#endif

FILM_BEGIN_NAMESPACE

namespace sim {

/// Thrown for a malformed or inconsistent episode file: `what()` names the file and the field.
class episode_format_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One recorded expert step of `plan.low_actions` (FILM_SPEC §6.2): the action and, for
/// interactions, the objectIds it addresses.
struct expert_step {
  action_kind kind = action_kind::stop;  ///< the action
  std::string object_id;                 ///< `api_action.objectId` (interactions), else empty
  std::string receptacle_id;             ///< `api_action.receptacleObjectId` (PutObject), else empty
  friend bool operator==(const expert_step&, const expert_step&) = default;
};

/// An imported episode: the scene (start state and goal) and the expert's recorded actions.
struct alfred_episode {
  scene start;                     ///< the scene at the start of the episode
  std::vector<expert_step> expert; ///< `plan.low_actions`, in order
  std::string task;                ///< `<task folder>/<trial>` (ALFRED's split-file `task`)
  std::string source;              ///< the traj_data.json path
};

/// Options of import_alfred().
struct import_options {
  /// Add the cells the expert's recorded moves pass through to the free space (see the file comment).
  bool add_expert_path = true;
  /// Which `turk_annotations.anns[]` entry gives the goal sentence.
  std::size_t annotation = 0;
  /// Objects whose recorded position is farther than this from every free cell (in x or z) are
  /// "outside the room", metres.
  double max_outside_m = 3.0;
  /// Clearance kept between furniture boxes and the centres of free cells, metres.
  double agent_clearance_m = 0.15;
  /// Give every blocked cell a visible box (see detail::add_blocked_cell_fillers): in AI2-THOR a
  /// position the layout leaves out is blocked by geometry the agent sees (a wall, a sofa, a table
  /// that is not an ALFRED object of the episode); without it film::sim blocks the agent by
  /// invisible walls. false = only the imported objects and the room's outer walls are drawn.
  bool fill_blocked_cells = true;
  /// Height of a blocked cell's box when nothing constrains it, metres (furniture height; lowered
  /// under any recorded object over the cell and never above a receptacle it overlaps).
  double blocked_cell_height_m = 0.75;
  /// Blocked cells are filled over the free grid's extent plus this many cells on each side (the
  /// outer walls stand 0.5 m = 2 cells beyond the grid).
  std::size_t blocked_cell_margin = 2;
  /// Clearance between a blocked cell's box and the centres of its free 4-neighbours, metres: the
  /// radius of the agent's capsule with which AI2-THOR computes reachable positions (0.2 m assumed),
  /// the nearest an obstacle can be to a reachable position.
  double blocked_cell_clearance_m = 0.20;
  /// Give a sink basin that has no Faucet within `faucet_search_m` a faucet behind it (AI2-THOR
  /// has one per sink; the plan names only the one the expert used). See import_alfred().
  bool add_missing_faucets = true;
  /// A basin with a Faucet closer than this (horizontally, recorded positions) has its faucet, metres.
  double faucet_search_m = 0.6;
  /// Horizontal distance of an added faucet from its basin's recorded position, metres (ALFRED's
  /// recorded faucets lie 0.15–0.27 m behind their basin's).
  double faucet_offset_m = 0.2;
  /// Height of an added faucet above its basin's recorded position, metres (recorded: 0.11–0.13).
  double faucet_rise_m = 0.12;
  /// Lift a fixed box that reaches down into a Fridge's or Microwave's box onto its top, or put a
  /// table recorded in its lower half under it (see import_alfred()): with class-typical sizes a
  /// wall cabinet or shelf above one, or the table it stands on, would cover its door. Objects
  /// inside the appliance's box then lower no on-top receptacle around them (it would be left as a
  /// slab inside the appliance).
  bool uncover_appliances = true;
  /// Split the boxes of door twins (see import_alfred()): two openable receptacles of one class
  /// that hold objects inside (the two doors of a double cabinet) whose recorded positions lie
  /// within `door_twin_distance_m` of each other horizontally and vertically get one half each of
  /// their nearly coinciding class-sized boxes, side by side along their front.
  bool split_door_twins = true;
  /// Distance (horizontal, and vertical) under which two recorded positions are door twins, metres.
  double door_twin_distance_m = 0.1;
};

namespace detail {

/// Reads fields of an episode document with errors naming the file and the field.
struct episode_reader {
  std::string file;
  [[noreturn]] void fail(const std::string& field, const std::string& msg) const {
    film::detail::raise<episode_format_error>("film::sim::import_alfred(): ", file, ": field '", field, "' ", msg);
  }
  const nlohmann::json& at(const nlohmann::json& j, const std::string& path, const char* key) const {
    if (!j.is_object()) fail(path, "is not an object");
    const auto it = j.find(key);
    if (it == j.end()) fail(path.empty() ? std::string(key) : path + "." + key, "is missing");
    return *it;
  }
  static std::string join(const std::string& path, const char* key) { return path.empty() ? std::string(key) : path + "." + key; }
  double number(const nlohmann::json& j, const std::string& path, const char* key) const {
    const auto& v = at(j, path, key);
    if (!v.is_number()) fail(join(path, key), "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(join(path, key), "must be finite");
    return d;
  }
  std::string string(const nlohmann::json& j, const std::string& path, const char* key) const {
    const auto& v = at(j, path, key);
    if (!v.is_string()) fail(join(path, key), "must be a string");
    return v.get<std::string>();
  }
  const nlohmann::json& array(const nlohmann::json& j, const std::string& path, const char* key) const {
    const auto& v = at(j, path, key);
    if (!v.is_array()) fail(join(path, key), "must be an array");
    return v;
  }
  class_id cls(std::string_view name, const std::string& field) const {
    const auto c = find_alfred_class(name);
    if (!c) fail(field, "names an unknown class '" + std::string(name) + "'");
    return *c;
  }
};

inline nlohmann::json read_json_file(const std::filesystem::path& p, std::string_view what) {
  std::ifstream in(p);
  if (!in)
    film::detail::raise<episode_format_error>("film::sim::import_alfred(): cannot open ", what, " '", p.string(), "'");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    film::detail::raise<episode_format_error>("film::sim::import_alfred(): ", p.string(), ": malformed JSON: ", e.what());
  }
}

/// A parsed objectId: class, encoded position, the full id. Slices (`…|AppleSliced_0`) and basins
/// (`Sink|…|SinkBasin`) have five parts: the class is then the last part (without `_k`).
struct parsed_object_id {
  class_id cls = no_class;
  vec3 position;
  bool slice = false;  ///< a slice created by SliceObject (not part of the start scene)
};

inline std::optional<parsed_object_id> parse_object_id(std::string_view id) {
  std::array<std::string_view, 5> parts{};
  std::size_t n = 0;
  std::size_t start = 0;
  while (n < parts.size()) {
    const std::size_t bar = id.find('|', start);
    parts[n++] = id.substr(start, bar == std::string_view::npos ? std::string_view::npos : bar - start);
    if (bar == std::string_view::npos) break;
    start = bar + 1;
  }
  if (n != 4 && n != 5) return std::nullopt;
  if (n == 5 && id.find('|', start) != std::string_view::npos) return std::nullopt;
  std::array<double, 3> xyz{};
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string s(parts[k + 1]);
    char* end = nullptr;
    xyz[k] = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size()) return std::nullopt;
  }
  std::string_view cls_name = parts[0];
  bool slice = false;
  if (n == 5) {
    cls_name = parts[4];
    if (const auto us = cls_name.find('_'); us != std::string_view::npos) {
      cls_name = cls_name.substr(0, us);
      slice = true;
    }
  }
  const auto c = find_alfred_class(cls_name);
  if (!c) return parsed_object_id{no_class, {xyz[0], xyz[1], xyz[2]}, slice};
  return parsed_object_id{*c, {xyz[0], xyz[1], xyz[2]}, slice};
}

/// The class-typical box of class `cls` whose recorded position (pivot) is `p`.
inline aabb box_at_pivot(class_id cls, vec3 p) {
  const episode_class_size s = episode_size_of(cls);
  double lo_y = std::max(p.y, 0.0);  // a few ids lie below the floor (e.g. bathtub basins)
  double hi_y = lo_y + s.sy_m;
  switch (s.pivot) {
    case episode_pivot::bottom: break;
    case episode_pivot::top: lo_y = p.y - s.sy_m; hi_y = p.y; break;
    case episode_pivot::centre: lo_y = p.y - s.sy_m / 2; hi_y = p.y + s.sy_m / 2; break;
    case episode_pivot::top_to_floor: lo_y = std::min(0.0, p.y - 0.05); hi_y = p.y; break;
    case episode_pivot::on_floor: lo_y = 0.0; hi_y = s.sy_m; break;
    case episode_pivot::raised: lo_y = std::max(0.0, p.y) + raised_base_m; hi_y = lo_y + s.sy_m; break;
  }
  return {{p.x - s.sx_m / 2, lo_y, p.z - s.sz_m / 2}, {p.x + s.sx_m / 2, hi_y, p.z + s.sz_m / 2}};
}

inline action_kind expert_action_kind(std::string_view api, const episode_reader& rd, const std::string& field) {
  if (api == "MoveAhead") return action_kind::move_ahead;
  if (api == "RotateLeft") return action_kind::rotate_left;
  if (api == "RotateRight") return action_kind::rotate_right;
  if (api == "LookUp") return action_kind::look_up;
  if (api == "LookDown") return action_kind::look_down;
  if (api == "PickupObject") return action_kind::pickup_object;
  if (api == "PutObject") return action_kind::put_object;
  if (api == "OpenObject") return action_kind::open_object;
  if (api == "CloseObject") return action_kind::close_object;
  if (api == "ToggleObjectOn") return action_kind::toggle_object_on;
  if (api == "ToggleObjectOff") return action_kind::toggle_object_off;
  if (api == "SliceObject") return action_kind::slice_object;
  rd.fail(field, "names an unknown action '" + std::string(api) + "'");
}

/// Shrinks the horizontal extent of `b` so that no free-cell centre lies within `clear_m` of it,
/// keeping `keep` (the recorded position) inside; boxes entirely above `top_free_m` are left alone.
inline void shrink_from_free_cells(aabb& b, vec3 keep, const free_grid& g, double clear_m) {
  for (std::size_t r = 0; r < g.rows; ++r)
    for (std::size_t c = 0; c < g.cols; ++c) {
      if (g.free[r * g.cols + c] == 0) continue;
      const double x = g.x_of(static_cast<std::int64_t>(c));
      const double z = g.z_of(static_cast<std::int64_t>(r));
      if (x <= b.lo.x - clear_m || x >= b.hi.x + clear_m || z <= b.lo.z - clear_m || z >= b.hi.z + clear_m) continue;
      // Candidate cuts: move one side to leave clear_m between it and the cell centre.
      std::array<double, 4> loss{b.hi.x - (x - clear_m), (x + clear_m) - b.lo.x, b.hi.z - (z - clear_m),
                                 (z + clear_m) - b.lo.z};
      std::array<bool, 4> ok{x - clear_m >= keep.x, x + clear_m <= keep.x, z - clear_m >= keep.z, z + clear_m <= keep.z};
      int best = -1;
      for (int k = 0; k < 4; ++k)
        if (ok[static_cast<std::size_t>(k)] && (best < 0 || loss[static_cast<std::size_t>(k)] < loss[static_cast<std::size_t>(best)]))
          best = k;
      if (best == 0) b.hi.x = x - clear_m;
      else if (best == 1) b.lo.x = x + clear_m;
      else if (best == 2) b.hi.z = z - clear_m;
      else if (best == 3) b.lo.z = z + clear_m;
      // best < 0: the recorded position itself is next to a free cell; leave the box as it is.
    }
  // Never collapse below 2 cm around the recorded position.
  b.lo.x = std::min(b.lo.x, keep.x - 0.01);
  b.hi.x = std::max(b.hi.x, keep.x + 0.01);
  b.lo.z = std::min(b.lo.z, keep.z - 0.01);
  b.hi.z = std::max(b.hi.z, keep.z + 0.01);
}

inline bool footprint_contains(const aabb& b, double x, double z, double tol) {
  return x >= b.lo.x - tol && x <= b.hi.x + tol && z >= b.lo.z - tol && z <= b.hi.z + tol;
}

/// Fills cells that ALFRED's layout blocks with visible boxes (`structure_kind::furniture`, no
/// class), so that the simulator never blocks the agent where it sees free floor: AI2-THOR's
/// reachable positions leave a cell out because something is there. A blocked cell (not free, on
/// the grid's extent plus `margin` cells) gets a box over its 0.25 m square, cut back to `clear_m`
/// from the centres of free 4-neighbours, unless its centre already lies in the footprint of an
/// imported receptacle or structure. The box stands on the floor; its top is `height_m`, lowered
/// below the bottom of a recorded object over the cell (no box when that is under 0.15 m: nothing
/// is moved or buried), to the top of any on-top receptacle within 0.25 m and below the bottom of
/// any recorded object within 0.5 m, but not under 0.15 m for these two (so no object is hidden
/// behind a box taller than what it rests on, and the cell stays visibly blocked), and to 0 (no
/// box) within 0.3 m of a receptacle that holds objects inside (a cabinet, drawer or fridge front
/// stays open to view). Runs of equal boxes along a row are merged. Objects `0 … n_fixed − 1` of `s` are the fixed receptacles, the rest the movable objects.
inline void add_blocked_cell_fillers(scene& s, std::size_t n_fixed, double height_m, std::size_t margin, double clear_m) {
  const free_grid& g = s.grid;
  const double half = g.cell_m / 2, near_inside = 0.3, near_object = 0.5, near_receptacle = 0.25,
               min_top = 0.15;
  const auto m = static_cast<std::int64_t>(margin);
  const auto overlaps = [](const aabb& b, double x0, double x1, double z0, double z1, double gap) {
    return b.lo.x < x1 + gap && b.hi.x > x0 - gap && b.lo.z < z1 + gap && b.hi.z > z0 - gap;
  };
  const std::size_t n_structures = s.structures.size();
  for (std::int64_t r = -m; r < static_cast<std::int64_t>(g.rows) + m; ++r) {
    std::optional<structure> run;
    const auto flush = [&] {
      if (run) s.structures.push_back(*run);
      run.reset();
    };
    for (std::int64_t c = -m; c < static_cast<std::int64_t>(g.cols) + m; ++c) {
      if (g.is_free(r, c)) {
        flush();
        continue;
      }
      const double cx = g.x_of(c), cz = g.z_of(r);
      bool covered = false;
      for (std::size_t i = 0; i < n_fixed && !covered; ++i)
        covered = s.objects[i].box.hi.y > 0.1 && footprint_contains(s.objects[i].box, cx, cz, 0.0);
      for (std::size_t i = 0; i < n_structures && !covered; ++i)
        covered = s.structures[i].kind == structure_kind::furniture && footprint_contains(s.structures[i].box, cx, cz, 0.0);
      // The square, cut back from free neighbours, and kept inside the outer walls (the grid's extent
      // plus `margin` cells, cell centres included).
      const double x0 = std::max(g.is_free(r, c - 1) ? g.x_of(c - 1) + clear_m : cx - half, g.x_of(-m));
      const double x1 = std::min(g.is_free(r, c + 1) ? g.x_of(c + 1) - clear_m : cx + half,
                                 g.x_of(static_cast<std::int64_t>(g.cols) - 1 + m));
      const double z0 = std::max(g.is_free(r - 1, c) ? g.z_of(r - 1) + clear_m : cz - half, g.z_of(-m));
      const double z1 = std::min(g.is_free(r + 1, c) ? g.z_of(r + 1) - clear_m : cz + half,
                                 g.z_of(static_cast<std::int64_t>(g.rows) - 1 + m));
      double top = height_m;
      for (std::size_t i = 0; i < s.objects.size() && !covered; ++i) {
        const scene_object& o = s.objects[i];
        if (i >= n_fixed) {
          if (overlaps(o.box, x0, x1, z0, z1, 0.0)) top = std::min(top, o.box.lo.y - 0.01);
          else if (overlaps(o.box, x0, x1, z0, z1, near_object)) top = std::min(top, std::max(min_top, o.box.lo.y - 0.01));
        } else if (o.holds == holding::inside) {
          if (overlaps(o.box, x0, x1, z0, z1, near_inside)) top = std::min(top, o.box.lo.y);
        } else if (overlaps(o.box, x0, x1, z0, z1, near_receptacle)) {
          top = std::min(top, std::max(min_top, o.box.hi.y));
        }
      }
      if (covered || top < min_top || x1 <= x0 || z1 <= z0) {
        flush();
        continue;
      }
      if (run && std::abs(run->box.lo.z - z0) < 1e-9 && std::abs(run->box.hi.z - z1) < 1e-9 &&
          std::abs(run->box.hi.y - top) < 1e-9 && std::abs(run->box.hi.x - x0) < 1e-9) {
        run->box.hi.x = x1;
        continue;
      }
      flush();
      run = structure{structure_kind::furniture, {{x0, 0.0, z0}, {x1, top, z1}}, no_class};
    }
    flush();
  }
}

}  // namespace detail

/// The objectId of a layout or trajectory as (class, position), or nullopt when it is not of the
/// form `Type|±x|±y|±z` (or `…|SinkBasin`, `…|AppleSliced_k`). Unknown classes give `no_class`.
[[nodiscard]] inline std::optional<std::pair<class_id, vec3>> parse_object_id(std::string_view id) {
  const auto p = detail::parse_object_id(id);
  if (!p) return std::nullopt;
  return std::pair<class_id, vec3>{p->cls, p->position};
}

/// Imports one ALFRED trajectory as a film::sim episode (see the file comment for the rules).
/// @param traj_path `…/json_2.1.0/<split>/<task>/<trial>/traj_data.json`
/// @param layouts_dir ALFRED's `gen/layouts` folder (`FloorPlanN-layout.npy`, `-openable.json`)
/// @throws episode_format_error naming the file and the field for malformed JSON, a missing field,
///         an unknown class or action, a missing layout file, or an object outside the room.
/// @throws std::invalid_argument from validate_scene() if the built scene is inconsistent.
[[nodiscard]] inline alfred_episode import_alfred(const std::filesystem::path& traj_path,
                                                  const std::filesystem::path& layouts_dir,
                                                  const import_options& opt = {}) {
  namespace fs = std::filesystem;
  using detail::episode_reader;
  const episode_reader rd{traj_path.string()};
  const nlohmann::json doc = detail::read_json_file(traj_path, "trajectory");

  alfred_episode ep;
  ep.source = traj_path.string();
  ep.task = traj_path.parent_path().parent_path().filename().string() + "/" + traj_path.parent_path().filename().string();
  scene& s = ep.start;

  // --- goal ---
  const std::string type_name = rd.string(doc, "", "task_type");
  const auto type = find_task_type(type_name);
  if (!type) rd.fail("task_type", "names an unknown task type '" + type_name + "'");
  goal_spec& goal = s.goal;
  goal.type = *type;
  const auto& pp = rd.at(doc, "", "pddl_params");
  const auto opt_cls = [&](const char* key) -> class_id {
    const std::string v = rd.string(pp, "pddl_params", key);
    return v.empty() ? no_class : rd.cls(v, std::string("pddl_params.") + key);
  };
  goal.object_target = opt_cls("object_target");
  goal.parent_target = opt_cls("parent_target");
  goal.mrecep_target = opt_cls("mrecep_target");
  goal.toggle_target = opt_cls("toggle_target");
  {
    const auto& sl = rd.at(pp, "pddl_params", "object_sliced");
    if (!sl.is_boolean()) rd.fail("pddl_params.object_sliced", "must be true or false");
    goal.object_sliced = sl.get<bool>();
  }
  goal.task_id = rd.string(doc, "", "task_id");
  {
    const auto& anns = rd.array(rd.at(doc, "", "turk_annotations"), "turk_annotations", "anns");
    if (anns.empty()) rd.fail("turk_annotations.anns", "is empty");
    const std::size_t k = std::min(opt.annotation, anns.size() - 1);
    const std::string ann = "turk_annotations.anns[" + std::to_string(k) + "]";
    goal.sentence = rd.string(anns[k], ann, "task_desc");
    if (anns[k].is_object() && anns[k].contains("high_descs")) {
      const auto& steps = rd.array(anns[k], ann, "high_descs");
      for (std::size_t i = 0; i < steps.size(); ++i) {
        if (!steps[i].is_string()) rd.fail(ann + ".high_descs[" + std::to_string(i) + "]", "must be a string");
        goal.steps.push_back(steps[i].get<std::string>());
      }
    }
  }

  // --- expert actions ---
  const auto& plan = rd.at(doc, "", "plan");
  const auto& lows = rd.array(plan, "plan", "low_actions");
  ep.expert.reserve(lows.size());
  for (std::size_t i = 0; i < lows.size(); ++i) {
    const std::string f = "plan.low_actions[" + std::to_string(i) + "].api_action";
    const auto& api = rd.at(lows[i], "plan.low_actions[" + std::to_string(i) + "]", "api_action");
    expert_step st;
    st.kind = detail::expert_action_kind(rd.string(api, f, "action"), rd, f + ".action");
    if (is_interaction(st.kind)) st.object_id = rd.string(api, f, "objectId");
    if (st.kind == action_kind::put_object) st.receptacle_id = rd.string(api, f, "receptacleObjectId");
    ep.expert.push_back(std::move(st));
  }
  goal.expert_length = ep.expert.size();

  // --- scene header and start pose ---
  const auto& sc = rd.at(doc, "", "scene");
  const std::string floor_plan = rd.string(sc, "scene", "floor_plan");
  s.name = floor_plan;
  const auto& init = rd.at(sc, "scene", "init_action");
  const double ax = rd.number(init, "scene.init_action", "x");
  const double az = rd.number(init, "scene.init_action", "z");
  const double rot = rd.number(init, "scene.init_action", "rotation");
  const double hor = rd.number(init, "scene.init_action", "horizon");
  const int yaw = static_cast<int>(std::lround(rot / 90.0)) * 90 % 360;
  if (std::abs(rot - std::round(rot / 90.0) * 90.0) > 1e-6)
    rd.fail("scene.init_action.rotation", "is " + std::to_string(rot) + ", expected a multiple of 90");
  s.agent.yaw_deg = (yaw + 360) % 360;
  s.agent.horizon_deg = static_cast<int>(std::lround(hor));
  if (s.agent.horizon_deg < min_horizon_deg || s.agent.horizon_deg > max_horizon_deg || s.agent.horizon_deg % 15 != 0)
    rd.fail("scene.init_action.horizon", "is " + std::to_string(hor) + ", expected a multiple of 15 in [-30, 60]");

  // --- free space ---
  const fs::path layout_npy = layouts_dir / (floor_plan + "-layout.npy");
  const fs::path openable_json = layouts_dir / (floor_plan + "-openable.json");
  if (!fs::exists(layout_npy))
    film::detail::raise<episode_format_error>("film::sim::import_alfred(): ", traj_path.string(), ": field 'scene.floor_plan' ",
                                              floor_plan, ": missing layout file '", layout_npy.string(), "'");
  if (!fs::exists(openable_json))
    film::detail::raise<episode_format_error>("film::sim::import_alfred(): ", traj_path.string(), ": field 'scene.floor_plan' ",
                                              floor_plan, ": missing layout file '", openable_json.string(), "'");
  std::vector<std::array<std::int64_t, 2>> cells;  // (x, z) in grid units of 0.25 m
  {
    xt::xarray<double> pts;
    try {
      pts = xt::load_npy<double>(layout_npy.string());
    } catch (const std::exception& e) {
      film::detail::raise<episode_format_error>("film::sim::import_alfred(): ", layout_npy.string(), ": malformed .npy: ", e.what());
    }
    if (pts.dimension() != 2 || pts.shape()[1] != 2 || pts.shape()[0] == 0)
      film::detail::raise<episode_format_error>("film::sim::import_alfred(): ", layout_npy.string(),
                                                ": expected a non-empty N x 2 array of (x, z) positions");
    for (std::size_t i = 0; i < pts.shape()[0]; ++i)
      cells.push_back({std::llround(pts(i, 0) / step_size_m), std::llround(pts(i, 1) / step_size_m)});
  }
  const std::array<std::int64_t, 2> start_cell{std::llround(ax / step_size_m), std::llround(az / step_size_m)};
  cells.push_back(start_cell);
  if (opt.add_expert_path) {
    auto c = start_cell;
    int y = s.agent.yaw_deg;
    for (const auto& st : ep.expert) {
      if (st.kind == action_kind::rotate_left) y = (y + 270) % 360;
      else if (st.kind == action_kind::rotate_right) y = (y + 90) % 360;
      else if (st.kind == action_kind::move_ahead) {
        c[0] += y == 90 ? 1 : y == 270 ? -1 : 0;
        c[1] += y == 0 ? 1 : y == 180 ? -1 : 0;
        cells.push_back(c);
      }
    }
  }
  {
    std::int64_t x0 = cells[0][0], x1 = x0, z0 = cells[0][1], z1 = z0;
    for (const auto& c : cells) {
      x0 = std::min(x0, c[0]); x1 = std::max(x1, c[0]);
      z0 = std::min(z0, c[1]); z1 = std::max(z1, c[1]);
    }
    free_grid& g = s.grid;
    g.cell_m = step_size_m;
    g.x0_m = static_cast<double>(x0) * step_size_m;
    g.z0_m = static_cast<double>(z0) * step_size_m;
    g.cols = static_cast<std::size_t>(x1 - x0 + 1);
    g.rows = static_cast<std::size_t>(z1 - z0 + 1);
    g.free.assign(g.rows * g.cols, 0);
    for (const auto& c : cells) g.free[static_cast<std::size_t>(c[1] - z0) * g.cols + static_cast<std::size_t>(c[0] - x0)] = 1;
  }
  s.agent.x_m = s.grid.x_of(start_cell[0] - std::llround(s.grid.x0_m / step_size_m));
  s.agent.z_m = s.grid.z_of(start_cell[1] - std::llround(s.grid.z0_m / step_size_m));
  const double gx_lo = s.grid.x0_m, gx_hi = s.grid.x_of(static_cast<std::int64_t>(s.grid.cols) - 1);
  const double gz_lo = s.grid.z0_m, gz_hi = s.grid.z_of(static_cast<std::int64_t>(s.grid.rows) - 1);
  const auto check_inside = [&](vec3 p, const std::string& file, const std::string& field) {
    if (p.x < gx_lo - opt.max_outside_m || p.x > gx_hi + opt.max_outside_m || p.z < gz_lo - opt.max_outside_m ||
        p.z > gz_hi + opt.max_outside_m || p.y < -1.0 || p.y > 5.0)
      film::detail::raise<episode_format_error>("film::sim::import_alfred(): ", file, ": field '", field, "' position (", p.x,
                                                ", ", p.y, ", ", p.z, ") is outside the room (free space x ", gx_lo, "..",
                                                gx_hi, ", z ", gz_lo, "..", gz_hi, ")");
  };

  // --- fixed objects and receptacles from objectIds ---
  struct fixed_entry {
    std::string id;
    class_id cls;
    vec3 pivot;
    std::optional<std::array<double, 2>> open_pose;  // interaction pose (x, z) of the openable file
    std::optional<double> floor_y = std::nullopt;     // a basin's floor height from the plan, metres
  };
  std::vector<fixed_entry> fixed;
  const auto add_fixed = [&](const std::string& id, const std::string& file, const std::string& field) {
    for (const auto& f : fixed)
      if (f.id == id) return;
    const auto p = detail::parse_object_id(id);
    if (!p) film::detail::raise<episode_format_error>("film::sim::import_alfred(): ", file, ": field '", field, "' '", id,
                                                      "' is not an objectId Type|x|y|z");
    if (p->cls == no_class)
      film::detail::raise<episode_format_error>("film::sim::import_alfred(): ", file, ": field '", field, "' '", id,
                                                "' names an unknown class");
    if (p->slice) return;
    check_inside(p->position, file, field);
    fixed.push_back({id, p->cls, p->position, std::nullopt, std::nullopt});
  };
  {
    const nlohmann::json openable = detail::read_json_file(openable_json, "layout file");
    if (!openable.is_object())
      film::detail::raise<episode_format_error>("film::sim::import_alfred(): ", openable_json.string(), ": expected an object");
    for (auto it = openable.begin(); it != openable.end(); ++it) {
      add_fixed(it.key(), openable_json.string(), it.key());
      const auto& v = it.value();
      if (!v.is_array() || v.size() != 4 || !v[0].is_number() || !v[1].is_number())
        film::detail::raise<episode_format_error>("film::sim::import_alfred(): ", openable_json.string(), ": field '", it.key(),
                                                  "' must be [x, z, rotation, horizon]");
      for (auto& f : fixed)
        if (f.id == it.key()) f.open_pose = std::array<double, 2>{v[0].get<double>(), v[1].get<double>()};
    }
  }

  // --- objects from object_poses ---
  struct posed {
    class_id cls;
    vec3 p;
  };
  std::vector<posed> poses;
  {
    const auto& arr = rd.array(sc, "scene", "object_poses");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string f = "scene.object_poses[" + std::to_string(i) + "]";
      const std::string nm = rd.string(arr[i], f, "objectName");
      const auto us = nm.find('_');
      const class_id c = rd.cls(std::string_view(nm).substr(0, us), f + ".objectName");
      const auto& pos = rd.at(arr[i], f, "position");
      const vec3 p{rd.number(pos, f + ".position", "x"), rd.number(pos, f + ".position", "y"),
                   rd.number(pos, f + ".position", "z")};
      check_inside(p, traj_path.string(), f + ".position");
      poses.push_back({c, p});
    }
  }

  // Expert-referenced ids: movable objects map to poses, the rest become fixed entries.
  std::vector<std::string> pose_ids(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) pose_ids[i] = make_object_id(poses[i].cls, poses[i].p);
  const auto bind_expert_id = [&](const std::string& id, const std::string& field) {
    const auto p = detail::parse_object_id(id);
    if (!p || p->cls == no_class) {
      if (!p) rd.fail(field, "'" + id + "' is not an objectId Type|x|y|z");
      rd.fail(field, "'" + id + "' names an unknown class");
    }
    if (p->slice) return;
    for (const auto& pid : pose_ids)
      if (pid == id) return;
    // AI2-THOR rounds some coordinates differently from printf: accept a pose of the class within 6 mm.
    for (std::size_t i = 0; i < poses.size(); ++i)
      if (poses[i].cls == p->cls && std::abs(poses[i].p.x - p->position.x) <= 0.006 &&
          std::abs(poses[i].p.y - p->position.y) <= 0.006 && std::abs(poses[i].p.z - p->position.z) <= 0.006) {
        pose_ids[i] = id;
        return;
      }
    add_fixed(id, traj_path.string(), field);
  };
  for (std::size_t i = 0; i < ep.expert.size(); ++i) {
    const std::string f = "plan.low_actions[" + std::to_string(i) + "].api_action.";
    if (!ep.expert[i].object_id.empty()) bind_expert_id(ep.expert[i].object_id, f + "objectId");
    if (!ep.expert[i].receptacle_id.empty()) bind_expert_id(ep.expert[i].receptacle_id, f + "receptacleObjectId");
  }
  // Receptacles named by the high-level plan (the receptacle an object was picked from).
  if (const auto hp = plan.find("high_pddl"); hp != plan.end() && hp->is_array()) {
    for (std::size_t i = 0; i < hp->size(); ++i) {
      const auto& h = (*hp)[i];
      const auto pa = h.find("planner_action");
      if (pa == h.end() || !pa->is_object()) continue;
      const auto cr = pa->find("coordinateReceptacleObjectId");
      if (cr == pa->end() || !cr->is_array() || cr->size() != 2 || !(*cr)[0].is_string() || !(*cr)[1].is_array() ||
          (*cr)[1].size() != 6)
        continue;
      const std::string f = "plan.high_pddl[" + std::to_string(i) + "].planner_action.coordinateReceptacleObjectId";
      const class_id c = rd.cls((*cr)[0].get<std::string>(), f);
      if (is_movable_receptacle(c) || !is_receptacle(c)) continue;
      const auto& v = (*cr)[1];
      for (std::size_t k = 0; k < 6; ++k)
        if (!v[k].is_number()) rd.fail(f, "must hold 6 numbers");
      // Grid units of 0.25 m: [x, x, z, z, y, y].
      const vec3 p{v[0].get<double>() * step_size_m, v[4].get<double>() * step_size_m, v[2].get<double>() * step_size_m};
      const std::string id = make_object_id(c, p);
      if (c == alfred_class("SinkBasin") || c == alfred_class("BathtubBasin")) {
        // The basin of `Sink|…|SinkBasin` carries its sink's position; the plan gives the basin's
        // own height (where objects lie in it): record it on the basin within 0.3 m.
        bool merged = false;
        for (auto& fe : fixed)
          if (fe.cls == c && std::hypot(fe.pivot.x - p.x, fe.pivot.z - p.z) < 0.3) {
            fe.floor_y = std::min(fe.floor_y.value_or(p.y), p.y);
            merged = true;
          }
        if (merged) continue;
      }
      bool known = false;
      for (const auto& fe : fixed)
        known = known || (fe.cls == c && std::abs(fe.pivot.x - p.x) < 0.011 && std::abs(fe.pivot.y - p.y) < 0.011 &&
                          std::abs(fe.pivot.z - p.z) < 0.011);
      if (!known) add_fixed(id, traj_path.string(), f);
    }
  }
  // Sink basins need their sink; a faucet's basin is looked up by the simulator among the basins.
  {
    const std::size_t n = fixed.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (fixed[i].cls != alfred_class("SinkBasin")) continue;
      const auto bar = fixed[i].id.rfind('|');
      const std::string sink_id = fixed[i].id.substr(0, bar);
      bool have = false;
      for (const auto& f : fixed) have = have || f.id == sink_id;
      if (!have) fixed.push_back({sink_id, alfred_class("Sink"), fixed[i].pivot, std::nullopt, std::nullopt});
    }
  }
  // Every sink basin has its faucet, as in AI2-THOR. The plan names only the faucet the expert used,
  // so the other basin of a double sink (a bathroom's second sink, ...) would have none, and an agent
  // that puts the object there could only toggle the other sink's faucet, which cleans the other
  // basin. A missing faucet (none within import_options::faucet_search_m of the basin) is placed
  // behind the basin — away from the nearest reachable cell, the side the agent works from — at
  // `faucet_offset_m` from the basin's recorded position and `faucet_rise_m` above it.
  if (opt.add_missing_faucets) {
    const class_id faucet = alfred_class("Faucet");
    const std::size_t n = fixed.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (fixed[i].cls != alfred_class("SinkBasin")) continue;
      const vec3 b = fixed[i].pivot;
      bool have = false;
      for (const auto& f : fixed)
        have = have || (f.cls == faucet && std::hypot(f.pivot.x - b.x, f.pivot.z - b.z) < opt.faucet_search_m);
      if (have) continue;
      double best = std::numeric_limits<double>::infinity(), fx = b.x, fz = b.z;
      for (std::size_t r = 0; r < s.grid.rows; ++r)
        for (std::size_t c = 0; c < s.grid.cols; ++c) {
          if (s.grid.free[r * s.grid.cols + c] == 0) continue;
          const double x = s.grid.x_of(static_cast<std::int64_t>(c)), z = s.grid.z_of(static_cast<std::int64_t>(r));
          const double d = std::hypot(x - b.x, z - b.z);
          if (d < best) best = d, fx = x, fz = z;
        }
      if (!std::isfinite(best)) continue;  // no free cell at all: nobody could use the faucet anyway
      const double dx = b.x - fx, dz = b.z - fz;  // from the agent's side towards the back of the basin
      const bool along_x = std::abs(dx) >= std::abs(dz);
      const vec3 p{b.x + (along_x ? std::copysign(opt.faucet_offset_m, dx) : 0.0), b.y + opt.faucet_rise_m,
                   b.z + (along_x ? 0.0 : std::copysign(opt.faucet_offset_m, dz))};
      fixed.push_back({make_object_id(faucet, p), faucet, p, std::nullopt, std::nullopt});
    }
  }

  // --- build the objects ---
  const std::size_t n_fixed = fixed.size();
  for (const auto& f : fixed) {
    scene_object o = make_object(f.cls, detail::box_at_pivot(f.cls, f.pivot), f.id);
    o.pickupable = false;
    if (f.floor_y) o.box.lo.y = std::min(o.box.lo.y, std::max(0.0, *f.floor_y - 0.02));
    if (o.holds == holding::inside && o.openable && f.open_pose) {
      const double dx = (*f.open_pose)[0] - f.pivot.x, dz = (*f.open_pose)[1] - f.pivot.z;
      o.opening = std::abs(dx) >= std::abs(dz) ? (dx > 0 ? face::pos_x : face::neg_x) : (dz > 0 ? face::pos_z : face::neg_z);
    }
    if (f.cls != alfred_class("SinkBasin"))  // the basin lies in its sink, inside the counter's footprint
      detail::shrink_from_free_cells(o.box, f.pivot, s.grid, opt.agent_clearance_m);
    s.objects.push_back(std::move(o));
  }
  // Door twins: AI2-THOR records the two doors of a double cabinet as two Cabinet objects whose
  // positions lie a few centimetres apart (FloorPlan403: Cabinet|-01.40|+00.43|+02.87 and
  // Cabinet|-01.36|+00.43|+02.87; 50 such pairs in 27 scenes of the data folder), so their class-sized
  // boxes nearly coincide: whichever box is nearer the eye shows the whole front, and an agent that
  // comes back to "the same cabinet" from another side takes the other door. Each twin gets the half
  // of the pair's extent along the front on the side of its interaction pose (the openable file:
  // where ALFRED's expert stood to open it), or of its position when the poses do not differ there.
  if (opt.split_door_twins)
    for (std::size_t i = 0; i < n_fixed; ++i)
      for (std::size_t j = i + 1; j < n_fixed; ++j) {
        auto& a = s.objects[i];
        auto& b = s.objects[j];
        if (a.cls != b.cls || !a.openable || !b.openable || a.holds != holding::inside || b.holds != holding::inside)
          continue;
        const vec3 pa = fixed[i].pivot, pb = fixed[j].pivot;
        if (std::hypot(pa.x - pb.x, pa.z - pb.z) >= opt.door_twin_distance_m || std::abs(pa.y - pb.y) >= opt.door_twin_distance_m)
          continue;
        const bool along_x = a.opening == face::pos_z || a.opening == face::neg_z;  // the front runs along x
        const auto coord = [along_x](vec3 v) { return along_x ? v.x : v.z; };
        double ka = coord(pa), kb = coord(pb);
        if (fixed[i].open_pose && fixed[j].open_pose) {
          const double oa = (*fixed[i].open_pose)[along_x ? 0 : 1], ob = (*fixed[j].open_pose)[along_x ? 0 : 1];
          if (std::abs(oa - ob) > 0.01) ka = oa, kb = ob;
        }
        auto& lo_box = ka <= kb ? a.box : b.box;
        auto& hi_box = ka <= kb ? b.box : a.box;
        double& lo_min = along_x ? lo_box.lo.x : lo_box.lo.z;
        double& lo_max = along_x ? lo_box.hi.x : lo_box.hi.z;
        double& hi_min = along_x ? hi_box.lo.x : hi_box.lo.z;
        double& hi_max = along_x ? hi_box.hi.x : hi_box.hi.z;
        const double from = std::min(lo_min, hi_min), to = std::max(lo_max, hi_max), mid = (from + to) / 2;
        lo_min = from;
        lo_max = mid;
        hi_min = mid;
        hi_max = to;
      }
  for (std::size_t i = 0; i < poses.size(); ++i) {
    bool dup = false;
    for (const auto& o : s.objects) dup = dup || o.id == pose_ids[i];
    if (dup) continue;  // two identical objects recorded at the same place
    scene_object o = make_object(poses[i].cls, detail::box_at_pivot(poses[i].cls, poses[i].p), pose_ids[i]);
    o.pickupable = true;
    if (o.cls == alfred_class("Laptop")) o.openable = o.is_open = true;  // AI2-THOR laptops open and close (lid)
    s.objects.push_back(std::move(o));
  }
  // Sink basins belong to their sink.
  for (std::size_t i = 0; i < n_fixed; ++i)
    if (s.objects[i].cls == alfred_class("SinkBasin")) {
      const auto sink = s.find(s.objects[i].id.substr(0, s.objects[i].id.rfind('|')));
      // The basin sits in the sink: the sink is a counter segment whose top is the basin's rim.
      if (sink >= 0) {
        auto& sk = s.objects[static_cast<std::size_t>(sink)];
        sk.holds = holding::none;  // the basin holds the objects
        sk.box.hi.y = s.objects[i].box.lo.y;
        sk.box.lo.y = sk.box.hi.y - 0.06;
      }
    }

  // Lower on-top receptacles under the objects that rest on them, then assign parents by geometry.
  // What lies in a fridge or a microwave rests there, not on a box the appliance's cuts below
  // (uncover_appliances) will move: FloorPlan3's SideTable, whose class-sized box reaches up
  // through the microwave, would otherwise be lowered to a slab under the mug inside it, left
  // inside the microwave's box, covering its floor.
  const auto is_appliance = [](const scene_object& o) {  // the receptacles uncover_appliances keeps clear
    return o.cls == alfred_class("Fridge") || o.cls == alfred_class("Microwave");
  };
  const auto in_appliance = [&](vec3 c) {
    for (std::size_t m = 0; m < n_fixed && opt.uncover_appliances; ++m)
      if (is_appliance(s.objects[m]) && s.objects[m].box.contains(c)) return true;
    return false;
  };
  for (std::size_t r = 0; r < n_fixed; ++r) {
    auto& R = s.objects[r];
    if (R.holds != holding::on_top) continue;
    const vec3 pv = fixed[r].pivot;
    for (std::size_t i = n_fixed; i < s.objects.size(); ++i) {
      const auto& O = s.objects[i];
      const vec3 c = O.box.center();
      if (!detail::footprint_contains(R.box, c.x, c.z, 0.0) || in_appliance(c)) continue;
      const bool slab = detail::episode_size_of(R.cls).pivot == detail::episode_pivot::top;
      // A slab (counter, shelf) may sit up to 0.4 m above what rests on it (its id's position is
      // not always its surface); furniture standing on the floor carries what is above its base.
      const bool rests = slab ? O.box.lo.y >= pv.y - 0.4 : O.box.lo.y >= R.box.lo.y + 0.05;
      if (!rests || O.box.lo.y >= R.box.hi.y) continue;
      const double th = R.box.size().y;  // lower the surface; a slab keeps its thickness
      R.box.hi.y = O.box.lo.y;
      R.box.lo.y = slab ? std::max(0.0, O.box.lo.y - th) : std::min(R.box.lo.y, O.box.lo.y - 0.02);
    }
  }
  for (std::size_t i = n_fixed; i < s.objects.size(); ++i) {
    auto& O = s.objects[i];
    const vec3 c = O.box.center();
    std::int32_t best = -1;
    double best_area = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < s.objects.size(); ++r) {
      if (r == i) continue;
      const auto& R = s.objects[r];
      if (!R.is_receptacle() || !can_hold(R.cls, O.cls)) continue;
      bool in = false;
      if (R.holds == holding::on_top)
        in = detail::footprint_contains(R.box, c.x, c.z, 0.02) && std::abs(O.box.lo.y - R.box.hi.y) <= 0.08;
      else
        in = detail::footprint_contains(R.box, c.x, c.z, 0.02) && O.box.lo.y >= R.box.lo.y - 0.05 && O.box.lo.y <= R.box.hi.y;
      if (!in) continue;
      // Movable receptacles are themselves placed: never make one the parent of a larger object.
      if (R.pickupable && (R.box.size().x < O.box.size().x * 0.8 || R.parent == static_cast<std::int32_t>(i))) continue;
      const double area = R.box.size().x * R.box.size().z;
      if (area < best_area) {
        best_area = area;
        best = static_cast<std::int32_t>(r);
      }
    }
    O.parent = best;
  }
  // Break any containment cycle among movable receptacles (keep the first link).
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    std::int32_t p = s.objects[i].parent;
    for (std::size_t hops = 0; p >= 0; ++hops) {
      if (p == static_cast<std::int32_t>(i) || hops > s.objects.size()) {
        s.objects[i].parent = -1;
        break;
      }
      p = s.objects[static_cast<std::size_t>(p)].parent;
    }
  }

  // Nothing of the room may hide an object where it was recorded: a basin reaches down to what
  // lies in it (its sink slab below it), and a fixed box that swallows an object's centre without
  // being its container is lowered under it (when the object is in its upper half) or cut back
  // horizontally (keeping the box's recorded position inside it).
  for (std::size_t i = n_fixed; i < s.objects.size(); ++i) {
    const auto& O = s.objects[i];
    if (O.parent < 0) continue;
    auto& P = s.objects[static_cast<std::size_t>(O.parent)];
    if (P.holds == holding::inside && !P.pickupable && O.box.lo.y < P.box.lo.y) P.box.lo.y = O.box.lo.y - 0.01;
  }
  for (std::size_t r = 0; r < n_fixed; ++r)
    if (s.objects[r].cls == alfred_class("SinkBasin") || s.objects[r].cls == alfred_class("BathtubBasin")) {
      const auto& basin = s.objects[r];
      const auto holder = s.find(basin.id.substr(0, basin.id.rfind('|')));
      if (holder >= 0 && s.objects[static_cast<std::size_t>(holder)].box.hi.y > basin.box.lo.y) {
        auto& h = s.objects[static_cast<std::size_t>(holder)].box;
        h.hi.y = std::max(0.0, basin.box.lo.y);
        h.lo.y = std::min(h.lo.y, h.hi.y);
      }
    }
  // Counter slabs and other fixed boxes never cover a basin's opening.
  for (std::size_t r = 0; r < n_fixed; ++r) {
    if (s.objects[r].cls != alfred_class("SinkBasin") && s.objects[r].cls != alfred_class("BathtubBasin")) continue;
    const aabb basin = s.objects[r].box;
    for (std::size_t k = 0; k < n_fixed; ++k) {
      auto& C = s.objects[k];
      if (k == r || C.box.hi.y <= basin.lo.y + 1e-9 || C.box.lo.y >= basin.hi.y + 0.3) continue;
      if (!(C.box.lo.x < basin.hi.x && basin.lo.x < C.box.hi.x && C.box.lo.z < basin.hi.z && basin.lo.z < C.box.hi.z)) continue;
      if (C.box.size().x * C.box.size().z < basin.size().x * basin.size().z * 0.5) continue;  // a faucet, a soap dish…
      const vec3 pv = fixed[k].pivot;
      const std::array<double, 4> loss{C.box.hi.x - basin.lo.x, basin.hi.x - C.box.lo.x, C.box.hi.z - basin.lo.z, basin.hi.z - C.box.lo.z};
      const std::array<bool, 4> ok{basin.lo.x > pv.x, basin.hi.x < pv.x, basin.lo.z > pv.z, basin.hi.z < pv.z};
      int best = -1;
      for (int q = 0; q < 4; ++q)
        if (ok[static_cast<std::size_t>(q)] && (best < 0 || loss[static_cast<std::size_t>(q)] < loss[static_cast<std::size_t>(best)])) best = q;
      if (best == 0) C.box.hi.x = basin.lo.x;
      else if (best == 1) C.box.lo.x = basin.hi.x;
      else if (best == 2) C.box.hi.z = basin.lo.z;
      else if (best == 3) C.box.lo.z = basin.hi.z;
      else {  // the box's own position is over the basin: put it under the basin
        C.box.hi.y = std::max(0.0, basin.lo.y);
        C.box.lo.y = std::min(C.box.lo.y, C.box.hi.y);
      }
    }
  }
  for (std::size_t i = n_fixed; i < s.objects.size(); ++i) {
    const vec3 c = s.objects[i].box.center();
    const double o_lo = s.objects[i].box.lo.y;
    for (std::size_t r = 0; r < n_fixed; ++r) {
      auto& R = s.objects[r];
      if (!R.box.contains(c)) continue;
      bool container = false;  // R holds the object (directly or through others)
      for (std::int32_t p = s.objects[i].parent; p >= 0 && !container; p = s.objects[static_cast<std::size_t>(p)].parent)
        container = p == static_cast<std::int32_t>(r);
      if (container && R.holds == holding::inside) continue;
      if (o_lo >= R.box.lo.y + 0.5 * R.box.size().y) {
        R.box.hi.y = o_lo;
        continue;
      }
      const vec3 pv = fixed[r].pivot;
      const std::array<double, 4> loss{R.box.hi.x - s.objects[i].box.lo.x, s.objects[i].box.hi.x - R.box.lo.x,
                                       R.box.hi.z - s.objects[i].box.lo.z, s.objects[i].box.hi.z - R.box.lo.z};
      const std::array<bool, 4> ok{s.objects[i].box.lo.x > pv.x, s.objects[i].box.hi.x < pv.x, s.objects[i].box.lo.z > pv.z,
                                   s.objects[i].box.hi.z < pv.z};
      int best = -1;
      for (int k = 0; k < 4; ++k)
        if (ok[static_cast<std::size_t>(k)] && (best < 0 || loss[static_cast<std::size_t>(k)] < loss[static_cast<std::size_t>(best)]))
          best = k;
      if (best == 0) R.box.hi.x = s.objects[i].box.lo.x;
      else if (best == 1) R.box.lo.x = s.objects[i].box.hi.x;
      else if (best == 2) R.box.hi.z = s.objects[i].box.lo.z;
      else if (best == 3) R.box.lo.z = s.objects[i].box.hi.z;
    }
  }

  // Nothing stands in a fridge's or microwave's box: with class-typical sizes a wall cabinet or a
  // shelf above one would cover its door, and the agent could never see it from where the expert
  // opened it. The box above stands on the appliance; when that would leave something it holds
  // below its bottom, the appliance's top is cut back under it instead. A table recorded in the
  // appliance's lower half is what the appliance stands on (FloorPlan3's SideTable under the
  // microwave, recorded at 1.24 m): it goes under it.
  for (std::size_t m = 0; m < n_fixed && opt.uncover_appliances; ++m) {
    if (!is_appliance(s.objects[m])) continue;
    for (std::size_t k = 0; k < n_fixed; ++k) {
      aabb& M = s.objects[m].box;
      aabb& C = s.objects[k].box;
      if (k == m || !C.overlaps(M) || !(C.lo.y > M.lo.y && C.hi.y > M.hi.y)) continue;  // reaches down into M
      bool holds_below = false;
      for (std::size_t i = n_fixed; i < s.objects.size(); ++i)
        holds_below = holds_below || (s.objects[i].parent == static_cast<std::int32_t>(k) && s.objects[i].box.lo.y < M.hi.y);
      if (holds_below) {
        M.hi.y = C.lo.y;
      } else if (s.objects[k].holds == holding::on_top && C.lo.y < M.lo.y + 0.5 * M.size().y) {
        // A table whose recorded base lies in the appliance's lower half: the appliance stands on it.
        const double h = C.size().y;
        C.hi.y = M.lo.y;
        C.lo.y = std::max(0.0, M.lo.y - h);
      } else {
        C.lo.y = M.hi.y;
      }
    }
  }

  // --- state ---
  {
    const auto& tg = rd.array(sc, "scene", "object_toggles");
    for (std::size_t i = 0; i < tg.size(); ++i) {
      const std::string f = "scene.object_toggles[" + std::to_string(i) + "]";
      const class_id c = rd.cls(rd.string(tg[i], f, "objectType"), f + ".objectType");
      const auto& on = rd.at(tg[i], f, "isOn");
      if (!on.is_boolean()) rd.fail(f + ".isOn", "must be true or false");
      for (auto& o : s.objects)
        if (o.cls == c && o.toggleable) o.is_on = on.get<bool>();
    }
    const auto de = sc.find("dirty_and_empty");
    if (de != sc.end() && de->is_boolean() && de->get<bool>())
      for (auto& o : s.objects)
        if (o.dirtyable) o.is_dirty = true;
  }

  // Bases under raised boxes (a fridge's compartment stands on its base).
  for (std::size_t i = 0; i < n_fixed; ++i)
    if (detail::episode_size_of(s.objects[i].cls).pivot == detail::episode_pivot::raised) {
      const aabb& o = s.objects[i].box;
      s.structures.push_back({structure_kind::furniture, {{o.lo.x, 0.0, o.lo.z}, {o.hi.x, o.lo.y, o.hi.z}}, s.objects[i].cls});
    }

  if (opt.fill_blocked_cells)
    detail::add_blocked_cell_fillers(s, n_fixed, opt.blocked_cell_height_m, opt.blocked_cell_margin,
                                     opt.blocked_cell_clearance_m);

  // --- room: bounds, floor, ceiling and walls around everything ---
  aabb b{{gx_lo - 0.5, 0.0, gz_lo - 0.5}, {gx_hi + 0.5, 3.0, gz_hi + 0.5}};
  for (const auto& o : s.objects) {
    b.lo.x = std::min(b.lo.x, o.box.lo.x - 0.05); b.hi.x = std::max(b.hi.x, o.box.hi.x + 0.05);
    b.lo.y = std::min(b.lo.y, o.box.lo.y);        b.hi.y = std::max(b.hi.y, o.box.hi.y + 0.2);
    b.lo.z = std::min(b.lo.z, o.box.lo.z - 0.05); b.hi.z = std::max(b.hi.z, o.box.hi.z + 0.05);
  }
  const double t = 0.05;
  b.lo.x -= t; b.hi.x += t; b.lo.z -= t; b.hi.z += t; b.lo.y -= t; b.hi.y += t;
  s.bounds = b;
  s.structures.push_back({structure_kind::floor, {{b.lo.x, b.lo.y, b.lo.z}, {b.hi.x, b.lo.y + t, b.hi.z}}, no_class});
  s.structures.push_back({structure_kind::ceiling, {{b.lo.x, b.hi.y - t, b.lo.z}, {b.hi.x, b.hi.y, b.hi.z}}, no_class});
  s.structures.push_back({structure_kind::wall, {{b.lo.x, b.lo.y, b.lo.z}, {b.lo.x + t, b.hi.y, b.hi.z}}, no_class});
  s.structures.push_back({structure_kind::wall, {{b.hi.x - t, b.lo.y, b.lo.z}, {b.hi.x, b.hi.y, b.hi.z}}, no_class});
  s.structures.push_back({structure_kind::wall, {{b.lo.x, b.lo.y, b.lo.z}, {b.hi.x, b.hi.y, b.lo.z + t}}, no_class});
  s.structures.push_back({structure_kind::wall, {{b.lo.x, b.lo.y, b.hi.z - t}, {b.hi.x, b.hi.y, b.hi.z}}, no_class});

  validate_scene(s);
  return ep;
}

/// One episode of an ALFRED split: a trajectory and one of its annotations (ALFRED's split files
/// list (task, repeat_idx) pairs; every annotation is an episode).
struct alfred_split_entry {
  std::filesystem::path trajectory;  ///< the `traj_data.json` file
  std::size_t annotation = 0;        ///< index into its `turk_annotations.anns[]` (import_options::annotation)
};

/// The `traj_data.json` files of `<alfred>/json_2.1.0/<split>/<task>/<trial>/`, sorted by path.
/// @throws std::invalid_argument naming the folder when `<alfred>/json_2.1.0/<split>` is not a folder.
[[nodiscard]] inline std::vector<std::filesystem::path> alfred_split_trajectories(const std::filesystem::path& alfred,
                                                                                  std::string_view split) {
  namespace fs = std::filesystem;
  const fs::path dir = alfred / "json_2.1.0" / fs::path(split);
  film::detail::require(fs::is_directory(dir), "film::sim::alfred_split_trajectories(): no split folder '", dir.string(),
                        "' (expected <alfred>/json_2.1.0/<split>/<task>/<trial>/traj_data.json)");
  std::vector<fs::path> out;
  for (const auto& task : fs::directory_iterator(dir))
    if (task.is_directory())
      for (const auto& trial : fs::directory_iterator(task.path()))
        if (fs::exists(trial.path() / "traj_data.json")) out.push_back(trial.path() / "traj_data.json");
  std::sort(out.begin(), out.end());
  return out;
}

/// Every episode of an ALFRED split: each annotation of each trajectory of
/// alfred_split_trajectories(), in that order. A trajectory whose annotations cannot be read counts
/// as one episode (import_alfred() then reports what is wrong with it).
/// @throws std::invalid_argument as alfred_split_trajectories().
[[nodiscard]] inline std::vector<alfred_split_entry> list_alfred_split(const std::filesystem::path& alfred,
                                                                      std::string_view split) {
  std::vector<alfred_split_entry> out;
  for (const auto& t : alfred_split_trajectories(alfred, split)) {
    std::ifstream in(t);
    const auto j = nlohmann::json::parse(in, nullptr, false);
    std::size_t anns = 1;
    if (!j.is_discarded() && j.is_object() && j.contains("turk_annotations") && j["turk_annotations"].is_object() &&
        j["turk_annotations"].contains("anns") && j["turk_annotations"]["anns"].is_array())
      anns = std::max<std::size_t>(1, j["turk_annotations"]["anns"].size());
    for (std::size_t a = 0; a < anns; ++a) out.push_back({t, a});
  }
  return out;
}

}  // namespace sim

FILM_END_NAMESPACE
