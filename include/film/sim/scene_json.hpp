/// @file
/// JSON (de)serialisation of film::sim scenes (nlohmann::json). Classes are stored by ALFRED name,
/// containment by objectId, the free grid as a string of '0'/'1' per row.
///
/// Format (all lengths metres, angles degrees):
/// ```json
/// {"format": "film.sim.scene/1", "name": "...", "bounds": {"lo": [x,y,z], "hi": [x,y,z]},
///  "structures": [{"kind": "wall", "box": {...}, "class": "Sofa" (optional)}],
///  "objects": [{"id": "Apple|...", "class": "Apple", "box": {...}, "pickupable": true,
///               "holds": "none|on_top|inside", "opening": "+y", "openable": false, "toggleable": false,
///               "sliceable": true, "dirtyable": false, "active": true, "open": false, "on": false,
///               "dirty": false, "hot": false, "cold": false, "sliced": false, "parent": "CounterTop|..." or null}],
///  "grid": {"x0": .., "z0": .., "cell": 0.25, "rows": R, "cols": C, "free": ["0110...", ...]},
///  "agent": {"x": .., "z": .., "yaw": 0, "horizon": 30, "camera_height": 1.5759, "held": null},
///  "camera": {"width": 300, "height": 300, "hfov": 60},
///  "goal": {"task_type": "pick_and_place_simple", "object_target": "Apple", "parent_target": "Fridge",
///           "mrecep_target": null, "toggle_target": null, "object_sliced": false, "sentence": "...",
///           "steps": ["..."] (optional), "expert_length": 42, "task_id": "..."},
///  "cleaned": [ids], "heated": [ids], "cooled": [ids]}
/// ```
/// Requires nlohmann_json (linked by film's tests and tools; users link it themselves).
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include <film/config.hpp>
#include <film/core/errors.hpp>
#include <film/core/task.hpp>
#include <film/core/vocabulary.hpp>
#include <film/sim/scene.hpp>

FILM_BEGIN_NAMESPACE

namespace sim {

/// Thrown for a malformed scene document; `what()` names the source and the field (a JSON pointer).
class scene_format_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

inline constexpr std::string_view scene_format = "film.sim.scene/1";

inline constexpr std::array<std::string_view, 6> face_names{"+x", "-x", "+y", "-y", "+z", "-z"};
inline constexpr std::array<std::string_view, 3> holding_names{"none", "on_top", "inside"};
inline constexpr std::array<std::string_view, 4> structure_names{"wall", "floor", "ceiling", "furniture"};

inline nlohmann::json to_json_vec(vec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); }
inline nlohmann::json to_json_box(const aabb& b) { return {{"lo", to_json_vec(b.lo)}, {"hi", to_json_vec(b.hi)}}; }
inline nlohmann::json class_or_null(class_id c) {
  return c == no_class ? nlohmann::json(nullptr) : nlohmann::json(std::string(alfred_class_name(c)));
}
inline nlohmann::json ids_of(const scene& s, const std::vector<std::int32_t>& idx) {
  auto a = nlohmann::json::array();
  for (std::int32_t i : idx) a.push_back(s.objects[static_cast<std::size_t>(i)].id);
  return a;
}

/// Reads fields with errors that name the source and the JSON pointer of the field.
struct json_reader {
  std::string source;

  [[noreturn]] void fail(const std::string& path, const std::string& msg) const {
    film::detail::raise<scene_format_error>("film::sim::scene_from_json(): ", source, ": field '", path, "' ", msg);
  }
  const nlohmann::json& at(const nlohmann::json& j, const std::string& path, const char* key) const {
    if (!j.is_object()) fail(path, "is not an object");
    const auto it = j.find(key);
    if (it == j.end()) fail(path + "/" + key, "is missing");
    return *it;
  }
  double number(const nlohmann::json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "must be a number");
    return j.get<double>();
  }
  double number(const nlohmann::json& j, const std::string& path, const char* key) const {
    return number(at(j, path, key), path + "/" + key);
  }
  long long integer(const nlohmann::json& j, const std::string& path, const char* key) const {
    const auto& v = at(j, path, key);
    if (!v.is_number_integer()) fail(path + "/" + key, "must be an integer");
    return v.get<long long>();
  }
  bool boolean(const nlohmann::json& j, const std::string& path, const char* key, bool dflt) const {
    const auto it = j.find(key);
    if (it == j.end()) return dflt;
    if (!it->is_boolean()) fail(path + "/" + key, "must be true or false");
    return it->get<bool>();
  }
  std::string string(const nlohmann::json& j, const std::string& path, const char* key) const {
    const auto& v = at(j, path, key);
    if (!v.is_string()) fail(path + "/" + key, "must be a string");
    return v.get<std::string>();
  }
  vec3 vec(const nlohmann::json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != 3) fail(path, "must be an array of 3 numbers");
    return {number(j[0], path + "/0"), number(j[1], path + "/1"), number(j[2], path + "/2")};
  }
  aabb box(const nlohmann::json& j, const std::string& path) const {
    aabb b{vec(at(j, path, "lo"), path + "/lo"), vec(at(j, path, "hi"), path + "/hi")};
    if (!b.valid()) fail(path, "has lo > hi");
    return b;
  }
  class_id cls(const nlohmann::json& v, const std::string& path, bool nullable) const {
    if (nullable && (v.is_null() || (v.is_string() && v.get<std::string>().empty()))) return no_class;
    if (!v.is_string()) fail(path, "must be a class name");
    const auto c = find_alfred_class(v.get<std::string>());
    if (!c) fail(path, "names an unknown class '" + v.get<std::string>() + "'");
    return *c;
  }
  template <std::size_t N>
  std::size_t pick(const nlohmann::json& v, const std::string& path, const std::array<std::string_view, N>& names) const {
    if (v.is_string())
      for (std::size_t k = 0; k < N; ++k)
        if (names[k] == v.get<std::string>()) return k;
    std::string allowed;
    for (auto n : names) allowed += (allowed.empty() ? "" : ", ") + std::string(n);
    fail(path, "must be one of " + allowed + ", got " + v.dump());
  }
  std::int32_t ref(const scene& s, const nlohmann::json& v, const std::string& path) const {
    if (v.is_null()) return -1;
    if (!v.is_string()) fail(path, "must be an objectId string or null");
    const std::int32_t i = s.find(v.get<std::string>());
    if (i < 0) fail(path, "names an unknown object '" + v.get<std::string>() + "'");
    return i;
  }
};

}  // namespace detail

/// Serialises a scene to JSON (format "film.sim.scene/1", see the file comment).
[[nodiscard]] inline nlohmann::json scene_to_json(const scene& s) {
  using nlohmann::json;
  json j;
  j["format"] = detail::scene_format;
  j["name"] = s.name;
  j["bounds"] = detail::to_json_box(s.bounds);
  auto st = json::array();
  for (const structure& x : s.structures) {
    json e{{"kind", detail::structure_names[static_cast<std::size_t>(x.kind)]}, {"box", detail::to_json_box(x.box)}};
    if (x.cls != no_class) e["class"] = alfred_class_name(x.cls);
    st.push_back(std::move(e));
  }
  j["structures"] = std::move(st);
  auto objs = json::array();
  for (const scene_object& o : s.objects) {
    objs.push_back({{"id", o.id},
                    {"class", alfred_class_name(o.cls)},
                    {"box", detail::to_json_box(o.box)},
                    {"pickupable", o.pickupable},
                    {"holds", detail::holding_names[static_cast<std::size_t>(o.holds)]},
                    {"opening", detail::face_names[static_cast<std::size_t>(o.opening)]},
                    {"openable", o.openable},
                    {"toggleable", o.toggleable},
                    {"sliceable", o.sliceable},
                    {"dirtyable", o.dirtyable},
                    {"active", o.active},
                    {"open", o.is_open},
                    {"on", o.is_on},
                    {"dirty", o.is_dirty},
                    {"hot", o.is_hot},
                    {"cold", o.is_cold},
                    {"sliced", o.is_sliced},
                    {"parent", o.parent < 0 ? json(nullptr) : json(s.objects[static_cast<std::size_t>(o.parent)].id)}});
  }
  j["objects"] = std::move(objs);
  auto rows = json::array();
  for (std::size_t r = 0; r < s.grid.rows; ++r) {
    std::string line(s.grid.cols, '0');
    for (std::size_t c = 0; c < s.grid.cols; ++c)
      if (s.grid.free[r * s.grid.cols + c] != 0) line[c] = '1';
    rows.push_back(std::move(line));
  }
  j["grid"] = {{"x0", s.grid.x0_m}, {"z0", s.grid.z0_m}, {"cell", s.grid.cell_m},
               {"rows", s.grid.rows}, {"cols", s.grid.cols}, {"free", std::move(rows)}};
  j["agent"] = {{"x", s.agent.x_m},
                {"z", s.agent.z_m},
                {"yaw", s.agent.yaw_deg},
                {"horizon", s.agent.horizon_deg},
                {"camera_height", s.agent.camera_height_m},
                {"held", s.agent.held < 0 ? json(nullptr) : json(s.objects[static_cast<std::size_t>(s.agent.held)].id)}};
  j["camera"] = {{"width", s.camera.width_px}, {"height", s.camera.height_px}, {"hfov", s.camera.hfov_deg}};
  j["goal"] = {{"task_type", to_string(s.goal.type)},
               {"object_target", detail::class_or_null(s.goal.object_target)},
               {"parent_target", detail::class_or_null(s.goal.parent_target)},
               {"mrecep_target", detail::class_or_null(s.goal.mrecep_target)},
               {"toggle_target", detail::class_or_null(s.goal.toggle_target)},
               {"object_sliced", s.goal.object_sliced},
               {"sentence", s.goal.sentence},
               {"steps", s.goal.steps},
               {"expert_length", s.goal.expert_length},
               {"task_id", s.goal.task_id}};
  j["cleaned"] = detail::ids_of(s, s.cleaned);
  j["heated"] = detail::ids_of(s, s.heated);
  j["cooled"] = detail::ids_of(s, s.cooled);
  return j;
}

/// Parses a scene from JSON and validates it (validate_scene).
/// @param j the document, @param source a name for error messages (e.g. the file path).
/// @throws scene_format_error naming `source` and the field's JSON pointer for a malformed document
/// (missing field, wrong type, unknown class, unknown objectId, grid row of the wrong length);
/// std::invalid_argument from validate_scene for an inconsistent scene (e.g. an object outside the room).
[[nodiscard]] inline scene scene_from_json(const nlohmann::json& j, std::string_view source = "<json>") {
  const detail::json_reader rd{std::string(source)};
  if (!j.is_object()) rd.fail("", "document is not a JSON object");
  if (const auto f = rd.string(j, "", "format"); f != detail::scene_format)
    rd.fail("/format", "is '" + f + "', expected '" + std::string(detail::scene_format) + "'");
  scene s;
  s.name = rd.string(j, "", "name");
  s.bounds = rd.box(rd.at(j, "", "bounds"), "/bounds");
  const auto& st = rd.at(j, "", "structures");
  if (!st.is_array()) rd.fail("/structures", "must be an array");
  for (std::size_t k = 0; k < st.size(); ++k) {
    const std::string p = "/structures/" + std::to_string(k);
    structure x;
    x.kind = static_cast<structure_kind>(rd.pick(rd.at(st[k], p, "kind"), p + "/kind", detail::structure_names));
    x.box = rd.box(rd.at(st[k], p, "box"), p + "/box");
    if (const auto it = st[k].find("class"); it != st[k].end()) x.cls = rd.cls(*it, p + "/class", true);
    s.structures.push_back(x);
  }
  const auto& objs = rd.at(j, "", "objects");
  if (!objs.is_array()) rd.fail("/objects", "must be an array");
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const std::string p = "/objects/" + std::to_string(i);
    const auto& e = objs[i];
    scene_object o;
    o.id = rd.string(e, p, "id");
    o.cls = rd.cls(rd.at(e, p, "class"), p + "/class", false);
    o.box = rd.box(rd.at(e, p, "box"), p + "/box");
    o.pickupable = rd.boolean(e, p, "pickupable", false);
    if (const auto it = e.find("holds"); it != e.end())
      o.holds = static_cast<holding>(rd.pick(*it, p + "/holds", detail::holding_names));
    if (const auto it = e.find("opening"); it != e.end())
      o.opening = static_cast<face>(rd.pick(*it, p + "/opening", detail::face_names));
    o.openable = rd.boolean(e, p, "openable", false);
    o.toggleable = rd.boolean(e, p, "toggleable", false);
    o.sliceable = rd.boolean(e, p, "sliceable", false);
    o.dirtyable = rd.boolean(e, p, "dirtyable", false);
    o.active = rd.boolean(e, p, "active", true);
    o.is_open = rd.boolean(e, p, "open", false);
    o.is_on = rd.boolean(e, p, "on", false);
    o.is_dirty = rd.boolean(e, p, "dirty", false);
    o.is_hot = rd.boolean(e, p, "hot", false);
    o.is_cold = rd.boolean(e, p, "cold", false);
    o.is_sliced = rd.boolean(e, p, "sliced", false);
    if (s.find(o.id) >= 0) rd.fail(p + "/id", "duplicates objectId '" + o.id + "'");
    s.objects.push_back(std::move(o));
  }
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const std::string p = "/objects/" + std::to_string(i);
    if (const auto it = objs[i].find("parent"); it != objs[i].end()) s.objects[i].parent = rd.ref(s, *it, p + "/parent");
  }
  const auto& g = rd.at(j, "", "grid");
  s.grid.x0_m = rd.number(g, "/grid", "x0");
  s.grid.z0_m = rd.number(g, "/grid", "z0");
  s.grid.cell_m = rd.number(g, "/grid", "cell");
  const long long rows = rd.integer(g, "/grid", "rows");
  const long long cols = rd.integer(g, "/grid", "cols");
  if (rows < 0) rd.fail("/grid/rows", "must be >= 0");
  if (cols < 0) rd.fail("/grid/cols", "must be >= 0");
  s.grid.rows = static_cast<std::size_t>(rows);
  s.grid.cols = static_cast<std::size_t>(cols);
  const auto& fr = rd.at(g, "/grid", "free");
  if (!fr.is_array() || fr.size() != s.grid.rows) rd.fail("/grid/free", "must be an array of `rows` strings");
  s.grid.free.assign(s.grid.rows * s.grid.cols, 0);
  for (std::size_t r = 0; r < s.grid.rows; ++r) {
    const std::string p = "/grid/free/" + std::to_string(r);
    if (!fr[r].is_string()) rd.fail(p, "must be a string of '0'/'1'");
    const auto line = fr[r].get<std::string>();
    if (line.size() != s.grid.cols) rd.fail(p, "has " + std::to_string(line.size()) + " characters, expected cols");
    for (std::size_t c = 0; c < s.grid.cols; ++c) {
      if (line[c] != '0' && line[c] != '1') rd.fail(p, "must contain only '0' and '1'");
      s.grid.free[r * s.grid.cols + c] = line[c] == '1' ? 1 : 0;
    }
  }
  const auto& a = rd.at(j, "", "agent");
  s.agent.x_m = rd.number(a, "/agent", "x");
  s.agent.z_m = rd.number(a, "/agent", "z");
  s.agent.yaw_deg = static_cast<int>(rd.integer(a, "/agent", "yaw"));
  s.agent.horizon_deg = static_cast<int>(rd.integer(a, "/agent", "horizon"));
  s.agent.camera_height_m = rd.number(a, "/agent", "camera_height");
  if (const auto it = a.find("held"); it != a.end()) s.agent.held = rd.ref(s, *it, "/agent/held");
  const auto& c = rd.at(j, "", "camera");
  const long long w = rd.integer(c, "/camera", "width");
  const long long h = rd.integer(c, "/camera", "height");
  if (w <= 0) rd.fail("/camera/width", "must be > 0");
  if (h <= 0) rd.fail("/camera/height", "must be > 0");
  s.camera.width_px = static_cast<std::size_t>(w);
  s.camera.height_px = static_cast<std::size_t>(h);
  s.camera.hfov_deg = rd.number(c, "/camera", "hfov");
  const auto& gl = rd.at(j, "", "goal");
  {
    const auto tt = rd.string(gl, "/goal", "task_type");
    const auto t = find_task_type(tt);
    if (!t) rd.fail("/goal/task_type", "names an unknown task type '" + tt + "'");
    s.goal.type = *t;
  }
  s.goal.object_target = rd.cls(rd.at(gl, "/goal", "object_target"), "/goal/object_target", true);
  s.goal.parent_target = rd.cls(rd.at(gl, "/goal", "parent_target"), "/goal/parent_target", true);
  s.goal.mrecep_target = rd.cls(rd.at(gl, "/goal", "mrecep_target"), "/goal/mrecep_target", true);
  s.goal.toggle_target = rd.cls(rd.at(gl, "/goal", "toggle_target"), "/goal/toggle_target", true);
  s.goal.object_sliced = rd.boolean(gl, "/goal", "object_sliced", false);
  s.goal.sentence = rd.string(gl, "/goal", "sentence");
  if (const auto it = gl.find("steps"); it != gl.end()) {
    if (!it->is_array()) rd.fail("/goal/steps", "must be an array of strings");
    for (std::size_t k = 0; k < it->size(); ++k) {
      if (!(*it)[k].is_string()) rd.fail("/goal/steps/" + std::to_string(k), "must be a string");
      s.goal.steps.push_back((*it)[k].get<std::string>());
    }
  }
  const long long el = rd.integer(gl, "/goal", "expert_length");
  if (el < 0) rd.fail("/goal/expert_length", "must be >= 0");
  s.goal.expert_length = static_cast<std::size_t>(el);
  if (const auto it = gl.find("task_id"); it != gl.end()) s.goal.task_id = rd.string(gl, "/goal", "task_id");
  const auto read_set = [&](const char* key, std::vector<std::int32_t>& out) {
    const auto it = j.find(key);
    if (it == j.end()) return;
    if (!it->is_array()) rd.fail(std::string("/") + key, "must be an array of objectIds");
    for (std::size_t k = 0; k < it->size(); ++k)
      out.push_back(rd.ref(s, (*it)[k], std::string("/") + key + "/" + std::to_string(k)));
  };
  read_set("cleaned", s.cleaned);
  read_set("heated", s.heated);
  read_set("cooled", s.cooled);
  try {
    validate_scene(s);
  } catch (const std::invalid_argument& e) {
    film::detail::raise<std::invalid_argument>(e.what(), " (in ", source, ")");
  }
  return s;
}

/// Writes `s` as JSON to `path` (indented). @throws std::runtime_error naming the file when it cannot be written.
inline void save_scene(const scene& s, const std::string& path) {
  std::ofstream f(path);
  if (!f) film::detail::raise<std::runtime_error>("film::sim::save_scene(): cannot open '", path, "' for writing");
  f << scene_to_json(s).dump(1) << '\n';
  if (!f) film::detail::raise<std::runtime_error>("film::sim::save_scene(): error writing '", path, "'");
}

/// Reads a scene from the JSON file `path`.
/// @throws std::runtime_error naming the file when it cannot be opened; scene_format_error naming the
/// file and the field for malformed JSON or fields; std::invalid_argument for an inconsistent scene.
[[nodiscard]] inline scene load_scene(const std::string& path) {
  std::ifstream f(path);
  if (!f) film::detail::raise<std::runtime_error>("film::sim::load_scene(): cannot open '", path, "'");
  nlohmann::json j;
  try {
    f >> j;
  } catch (const nlohmann::json::parse_error& e) {
    film::detail::raise<scene_format_error>("film::sim::load_scene(): ", path, ": malformed JSON: ", e.what());
  }
  return scene_from_json(j, path);
}

}  // namespace sim

FILM_END_NAMESPACE
