// Tests of film::sim::import_alfred on the real ALFRED sample and on malformed inputs.
#include <film/sim/alfred_import.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "support/data.hpp"
#include "support/film_catch.hpp"

namespace fs = std::filesystem;

namespace {
std::vector<fs::path> all_trajectories(const fs::path& alfred) {
  std::vector<fs::path> out;
  for (const char* split : {"train", "valid_seen"}) {
    const fs::path d = alfred / "json_2.1.0" / split;
    if (!fs::is_directory(d)) continue;
    for (const auto& task : fs::directory_iterator(d))
      for (const auto& trial : fs::directory_iterator(task.path()))
        if (fs::exists(trial.path() / "traj_data.json")) out.push_back(trial.path() / "traj_data.json");
  }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

TEST_CASE("alfred_import: every trajectory of the sample imports into a valid scene", "[sim_episodes][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  const auto trajs = all_trajectories(*alfred);
  REQUIRE(trajs.size() > 1000);
  std::size_t missing = 0;
  for (const auto& t : trajs) {
    INFO(t.string());
    const auto ep = film::sim::import_alfred(t, *alfred / "layouts");
    REQUIRE(ep.expert.size() == ep.start.goal.expert_length);
    for (const auto& st : ep.expert) {
      // Every object the expert addresses exists, except slices created by SliceObject.
      for (const auto* id : {&st.object_id, &st.receptacle_id})
        if (!id->empty() && id->find("Sliced") == std::string::npos && ep.start.find(*id) < 0) {
          UNSCOPED_INFO("missing " << *id);
          ++missing;
        }
    }
  }
  CHECK(missing == 0);
}

namespace {
// A copy of one real trajectory, modified by `edit`, written to a temporary folder.
fs::path write_variant(const fs::path& src, const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
  std::ifstream in(src);
  nlohmann::json j = nlohmann::json::parse(in);
  edit(j);
  const fs::path dir = fs::temp_directory_path() / ("film_sim_episodes_" + name) / "task" / "trial";
  fs::create_directories(dir);
  std::ofstream(dir / "traj_data.json") << j.dump();
  return dir / "traj_data.json";
}
std::string import_error(const fs::path& traj, const fs::path& layouts) {
  try {
    (void)film::sim::import_alfred(traj, layouts);
  } catch (const film::sim::episode_format_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("alfred_import: the start pose, goal and objects come from the trajectory", "[sim_episodes][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  const auto trajs = all_trajectories(*alfred);
  REQUIRE(!trajs.empty());
  std::ifstream in(trajs.front());
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto ep = film::sim::import_alfred(trajs.front(), *alfred / "layouts");
  const auto& init = j["scene"]["init_action"];
  CHECK_THAT(ep.start.agent.x_m, Catch::Matchers::WithinAbs(init["x"].get<double>(), 1e-9));
  CHECK_THAT(ep.start.agent.z_m, Catch::Matchers::WithinAbs(init["z"].get<double>(), 1e-9));
  CHECK(ep.start.agent.yaw_deg == init["rotation"].get<int>());
  CHECK(ep.start.agent.horizon_deg == init["horizon"].get<int>());
  CHECK(ep.start.goal.sentence == j["turk_annotations"]["anns"][0]["task_desc"].get<std::string>());
  CHECK(ep.start.goal.steps == j["turk_annotations"]["anns"][0]["high_descs"].get<std::vector<std::string>>());
  CHECK(!ep.start.goal.steps.empty());
  CHECK(to_string(ep.start.goal.type) == j["task_type"].get<std::string>());
  CHECK(ep.start.goal.expert_length == j["plan"]["low_actions"].size());
  // Every recorded pose is an object bottom-centred at that position.
  for (const auto& p : j["scene"]["object_poses"]) {
    const film::sim::vec3 pos{p["position"]["x"].get<double>(), p["position"]["y"].get<double>(), p["position"]["z"].get<double>()};
    const std::string cls = p["objectName"].get<std::string>().substr(0, p["objectName"].get<std::string>().find('_'));
    bool found = false;
    for (const auto& o : ep.start.objects) {
      const auto c = o.box.center();
      found = found || (film::alfred_class_name(o.cls) == cls && std::abs(c.x - pos.x) < 1e-9 && std::abs(c.z - pos.z) < 1e-9 &&
                        std::abs(o.box.lo.y - pos.y) < 1e-9);
    }
    INFO(p.dump());
    CHECK(found);
  }
  // Every reachable position of the layout is free.
  const auto pts = xt::load_npy<double>((*alfred / "layouts" / (j["scene"]["floor_plan"].get<std::string>() + "-layout.npy")).string());
  for (std::size_t i = 0; i < pts.shape()[0]; ++i) CHECK(ep.start.grid.is_free_at(pts(i, 0), pts(i, 1)));
}

TEST_CASE("alfred_import: malformed input names the file and the field", "[sim_episodes][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  const auto trajs = all_trajectories(*alfred);
  REQUIRE(!trajs.empty());
  const fs::path layouts = *alfred / "layouts";
  using Catch::Matchers::Contains;

  {  // malformed JSON
    const fs::path dir = fs::temp_directory_path() / "film_sim_episodes_bad" / "task" / "trial";
    fs::create_directories(dir);
    std::ofstream(dir / "traj_data.json") << "{\"task_type\": ";
    const std::string e = import_error(dir / "traj_data.json", layouts);
    CHECK_THAT(e, Contains("traj_data.json") && Contains("malformed JSON"));
  }
  {  // unknown class in an object pose
    const auto t = write_variant(trajs.front(), "cls", [](nlohmann::json& j) { j["scene"]["object_poses"][0]["objectName"] = "Unicorn_1234"; });
    const std::string e = import_error(t, layouts);
    CHECK_THAT(e, Contains(t.string()) && Contains("scene.object_poses[0].objectName") && Contains("Unicorn"));
  }
  {  // unknown task type, missing field
    const auto t = write_variant(trajs.front(), "type", [](nlohmann::json& j) { j["task_type"] = "juggle"; });
    CHECK_THAT(import_error(t, layouts), Contains("task_type") && Contains("juggle"));
    const auto t2 = write_variant(trajs.front(), "missing", [](nlohmann::json& j) { j["scene"].erase("init_action"); });
    CHECK_THAT(import_error(t2, layouts), Contains("scene.init_action") && Contains("missing"));
  }
  {  // missing layout files
    const auto t = write_variant(trajs.front(), "plan", [](nlohmann::json& j) { j["scene"]["floor_plan"] = "FloorPlan9999"; });
    CHECK_THAT(import_error(t, layouts), Contains("scene.floor_plan") && Contains("FloorPlan9999-layout.npy"));
  }
  {  // an object outside the room
    const auto t = write_variant(trajs.front(), "outside", [](nlohmann::json& j) { j["scene"]["object_poses"][1]["position"]["x"] = 40.0; });
    CHECK_THAT(import_error(t, layouts), Contains("scene.object_poses[1].position") && Contains("outside the room"));
  }
  {  // an unknown action and a malformed objectId
    const auto t = write_variant(trajs.front(), "action", [](nlohmann::json& j) { j["plan"]["low_actions"][0]["api_action"]["action"] = "Fly"; });
    CHECK_THAT(import_error(t, layouts), Contains("plan.low_actions[0].api_action.action") && Contains("Fly"));
    const auto t2 = write_variant(trajs.front(), "oid", [](nlohmann::json& j) {
      for (auto& a : j["plan"]["low_actions"])
        if (a["api_action"].contains("objectId")) { a["api_action"]["objectId"] = "Apple|nope"; break; }
    });
    CHECK_THAT(import_error(t2, layouts), Contains("objectId") && Contains("Apple|nope"));
  }
}

TEST_CASE("alfred_import: objectIds parse into class and position", "[sim_episodes]") {
  const auto a = film::sim::parse_object_id("Apple|-00.14|+00.96|+02.93");
  REQUIRE(a);
  CHECK(a->first == film::alfred_class("Apple"));
  CHECK_THAT(a->second.x, Catch::Matchers::WithinAbs(-0.14, 1e-12));
  CHECK_THAT(a->second.z, Catch::Matchers::WithinAbs(2.93, 1e-12));
  const auto b = film::sim::parse_object_id("Sink|+00.50|+00.66|+02.76|SinkBasin");
  REQUIRE(b);
  CHECK(b->first == film::alfred_class("SinkBasin"));
  const auto c = film::sim::parse_object_id("Apple|+01.23|+01.07|+03.51|AppleSliced_2");
  REQUIRE(c);
  CHECK(c->first == film::alfred_class("AppleSliced"));
  CHECK(!film::sim::parse_object_id("Apple|1|2"));
  CHECK(!film::sim::parse_object_id("Apple|a|b|c"));
  CHECK(film::sim::parse_object_id("Unicorn|+00.00|+00.00|+00.00")->first == film::no_class);
}
