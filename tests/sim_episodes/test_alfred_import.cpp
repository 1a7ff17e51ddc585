// Tests of film::sim::import_alfred on the real ALFRED sample and on malformed inputs.
#include <film/sim/alfred_import.hpp>
#include <film/sim/simulator.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "support/data.hpp"
#include "support/film_catch.hpp"
#include "support/scratch_dir.hpp"

namespace fs = std::filesystem;

namespace {
std::vector<fs::path> all_trajectories(const fs::path& alfred) {
  std::vector<fs::path> out;
  for (const char* split : {"train", "valid_seen"}) {
    if (!fs::is_directory(alfred / "json_2.1.0" / split)) continue;
    const auto t = film::sim::alfred_split_trajectories(alfred, split);
    out.insert(out.end(), t.begin(), t.end());
  }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

TEST_CASE("alfred_import: a split's episodes are every annotation of every trajectory, in path order", "[sim_episodes]") {
  const film::testing::scratch_dir tmp("alfred_import", "split");
  const auto write = [&](const std::string& rel, const std::string& text) {
    fs::create_directories((tmp.path / rel).parent_path());
    std::ofstream(tmp.path / rel) << text;
  };
  const std::string root = "json_2.1.0/valid_seen/";
  write(root + "pick_two-B/trial_2/traj_data.json", R"({"turk_annotations": {"anns": [{}, {}, {}]}})");
  write(root + "pick_two-B/trial_1/traj_data.json", R"({"turk_annotations": {"anns": [{}]}})");
  write(root + "look_at-A/trial_9/traj_data.json", "{ not json");  // one episode; import_alfred() reports it
  write(root + "look_at-A/trial_8/notes.txt", "no trajectory here");
  write(root + "stray_file.json", "{}");  // not a task folder
  const auto trajs = film::sim::alfred_split_trajectories(tmp.path, "valid_seen");
  REQUIRE(trajs.size() == 3);
  CHECK(trajs[0] == tmp.path / root / "look_at-A/trial_9/traj_data.json");
  CHECK(trajs[1] == tmp.path / root / "pick_two-B/trial_1/traj_data.json");
  CHECK(trajs[2] == tmp.path / root / "pick_two-B/trial_2/traj_data.json");
  const auto eps = film::sim::list_alfred_split(tmp.path, "valid_seen");
  REQUIRE(eps.size() == 5);
  CHECK(eps[0].trajectory == trajs[0]);
  CHECK(eps[0].annotation == 0);
  CHECK(eps[1].trajectory == trajs[1]);
  for (std::size_t k = 0; k < 3; ++k) {
    CHECK(eps[2 + k].trajectory == trajs[2]);
    CHECK(eps[2 + k].annotation == k);
  }
  REQUIRE_THROWS_AS(film::sim::list_alfred_split(tmp.path, "valid_unseen"), std::invalid_argument);
  REQUIRE_THROWS_WITH(film::sim::list_alfred_split(tmp.path, "valid_unseen"),
                      Catch::Matchers::Contains("no split folder") && Catch::Matchers::Contains("valid_unseen"));
}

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

namespace {
// Horizontal distance between two recorded positions (the ids' pivots), metres.
double planar(film::sim::vec3 a, film::sim::vec3 b) { return std::hypot(a.x - b.x, a.z - b.z); }
film::sim::vec3 pivot_of(const film::sim::scene_object& o) { return film::sim::parse_object_id(o.id)->second; }
}  // namespace

TEST_CASE("alfred_import: every sink basin has a faucet behind it that cleans that basin", "[sim_episodes][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  const film::class_id basin = film::alfred_class("SinkBasin"), faucet = film::alfred_class("Faucet");
  const film::sim::import_options opt;
  film::sim::import_options without = opt;
  without.add_missing_faucets = false;
  std::size_t basins = 0, bare_without_faucet = 0, added = 0, checked_cleaning = 0;
  const auto faucet_near = [&](const film::sim::scene& s, film::sim::vec3 p) {
    for (const auto& o : s.objects)
      if (o.cls == faucet && planar(pivot_of(o), p) < opt.faucet_search_m) return true;
    return false;
  };
  for (const auto& t : all_trajectories(*alfred)) {
    INFO(t.string());
    const auto ep = film::sim::import_alfred(t, *alfred / "layouts", opt);
    const auto bare = film::sim::import_alfred(t, *alfred / "layouts", without);
    for (const auto& b : ep.start.objects)
      if (b.cls == basin) {
        ++basins;
        CHECK(faucet_near(ep.start, pivot_of(b)));
        bare_without_faucet += faucet_near(bare.start, pivot_of(b)) ? 0 : 1;
      }
    for (const auto& f : ep.start.objects) {
      if (f.cls != faucet || bare.start.find(f.id) >= 0) continue;  // recorded by the plan
      ++added;
      // Added for one basin, at faucet_offset_m behind it: farther than the basin from every free cell.
      const auto fp = pivot_of(f);
      std::int32_t own = -1;
      for (std::size_t k = 0; k < ep.start.objects.size(); ++k)
        if (ep.start.objects[k].cls == basin && std::abs(planar(pivot_of(ep.start.objects[k]), fp) - opt.faucet_offset_m) < 1e-6)
          own = static_cast<std::int32_t>(k);
      REQUIRE(own >= 0);
      const auto& b = ep.start.objects[static_cast<std::size_t>(own)];
      const auto bp = pivot_of(b);
      double df = 1e9, db = 1e9;
      const auto& g = ep.start.grid;
      for (std::size_t r = 0; r < g.rows; ++r)
        for (std::size_t c = 0; c < g.cols; ++c)
          if (g.free[r * g.cols + c] != 0) {
            const film::sim::vec3 p{g.x_of(static_cast<std::int64_t>(c)), 0.0, g.z_of(static_cast<std::int64_t>(r))};
            df = std::min(df, planar(p, fp));
            db = std::min(db, planar(p, bp));
          }
      CHECK(df > db);
      // Toggling it on cleans what lies in its own basin (interactions without the visibility test).
      if (checked_cleaning >= 20) continue;
      film::sim::simulator_options so;
      so.require_visibility = false;
      film::sim::simulator sim(ep.start, so);
      std::string id;
      for (const auto& o : ep.start.objects)
        if (id.empty() && o.pickupable && film::can_hold(basin, o.cls) && o.parent >= 0 &&
            !ep.start.objects[static_cast<std::size_t>(o.parent)].openable)
          id = o.id;
      if (id.empty() || !sim.execute(film::action_kind::pickup_object, id).success) continue;
      REQUIRE(sim.execute(film::action_kind::put_object, b.id).success);
      REQUIRE(sim.execute(film::action_kind::toggle_object_on, f.id).success);
      const auto& cl = sim.state().cleaned;
      CHECK(std::find(cl.begin(), cl.end(), sim.state().find(id)) != cl.end());
      ++checked_cleaning;
    }
  }
  UNSCOPED_INFO("sink basins " << basins << " (" << bare_without_faucet << " without a faucet when none is added), faucets added "
                << added << ", cleaning checked " << checked_cleaning);
  CHECK(basins > 100);
  CHECK(bare_without_faucet > 0);  // the case exists: plans name only the faucet they use
  CHECK(added > 0);
  CHECK(checked_cleaning > 0);
}

TEST_CASE("alfred_import: no fixed box reaches down into a fridge or a microwave", "[sim_episodes][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  const film::class_id fridge = film::alfred_class("Fridge"), microwave = film::alfred_class("Microwave");
  film::sim::import_options without;
  without.uncover_appliances = false;
  // Boxes that overlap an appliance's box with their bottom inside it (the door covered from above).
  const auto covering = [&](const film::sim::scene& s) {
    std::size_t n = 0;
    for (const auto& m : s.objects) {
      if (m.cls != fridge && m.cls != microwave) continue;
      for (const auto& c : s.objects) {
        if (&c == &m || c.pickupable) continue;
        const auto &M = m.box, &C = c.box;
        if (C.overlaps(M) && C.lo.y > M.lo.y && C.hi.y > M.hi.y) {
          UNSCOPED_INFO(m.id << " covered by " << c.id);
          ++n;
        }
      }
    }
    return n;
  };
  std::size_t with_count = 0, without_count = 0, appliances = 0;
  for (const auto& t : all_trajectories(*alfred)) {
    INFO(t.string());
    const auto ep = film::sim::import_alfred(t, *alfred / "layouts");
    for (const auto& o : ep.start.objects) appliances += (o.cls == fridge || o.cls == microwave) ? 1 : 0;
    with_count += covering(ep.start);
    without_count += covering(film::sim::import_alfred(t, *alfred / "layouts", without).start);
  }
  UNSCOPED_INFO("fridges and microwaves " << appliances << "; covered from above without the option " << without_count);
  CHECK(appliances > 100);
  CHECK(without_count > 0);  // the case exists (e.g. FloorPlan3's SideTable over the microwave)
  CHECK(with_count == 0);
}

TEST_CASE("alfred_import: FloorPlan3's microwave stands on its table, whatever it holds", "[sim_episodes][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  // FloorPlan3's microwave stands on a SideTable recorded at 1.24 m, in the microwave's lower half
  // (class-sized 0.65 m tall from there, the table covered the microwave's door). Where a
  // trajectory records a mug in the microwave, the mug once lowered the table to a 6.5 cm slab
  // under it, inside the microwave's box, which covered the microwave's floor: a slice put in there
  // was never seen again (train 1765-1767, 1873-1875). In every FloorPlan3 trajectory the table now
  // stands under the microwave, clear of its box.
  std::size_t scenes = 0, with_contents = 0;
  for (const auto& t : all_trajectories(*alfred)) {
    const auto ep = film::sim::import_alfred(t, *alfred / "layouts");
    if (ep.start.name != "FloorPlan3") continue;
    INFO(t.string());
    const film::sim::scene_object* table = nullptr;
    const film::sim::scene_object* oven = nullptr;
    for (const auto& o : ep.start.objects) {
      if (o.id == "SideTable|+01.02|+01.24|+00.87") table = &o;
      if (o.id == "Microwave|+01.16|+01.19|+00.85") oven = &o;
    }
    REQUIRE(table != nullptr);
    REQUIRE(oven != nullptr);
    ++scenes;
    for (const auto& o : ep.start.objects)
      if (o.parent >= 0 && &ep.start.objects[static_cast<std::size_t>(o.parent)] == oven) {
        ++with_contents;
        break;
      }
    CHECK_FALSE(table->box.overlaps(oven->box));
    CHECK(table->box.hi.y <= oven->box.lo.y + 1e-9);
  }
  UNSCOPED_INFO("FloorPlan3 trajectories " << scenes << ", with something in the microwave " << with_contents);
  CHECK(scenes > 5);
  CHECK(with_contents > 0);  // the case the rule is about
}

TEST_CASE("alfred_import: the two doors of a double cabinet get one half each of its front (split_door_twins)",
          "[sim_episodes][data]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  film::sim::import_options without;
  without.split_door_twins = false;
  // Openable receptacles of one class whose boxes share more than half of the smaller's volume.
  const auto coinciding = [](const film::sim::scene& s, bool show) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.objects.size(); ++i)
      for (std::size_t j = i + 1; j < s.objects.size(); ++j) {
        const auto &a = s.objects[i], &b = s.objects[j];
        if (a.cls != b.cls || !a.openable || !b.openable || a.pickupable || b.pickupable) continue;
        const double ix = std::min(a.box.hi.x, b.box.hi.x) - std::max(a.box.lo.x, b.box.lo.x);
        const double iy = std::min(a.box.hi.y, b.box.hi.y) - std::max(a.box.lo.y, b.box.lo.y);
        const double iz = std::min(a.box.hi.z, b.box.hi.z) - std::max(a.box.lo.z, b.box.lo.z);
        if (ix <= 0 || iy <= 0 || iz <= 0) continue;
        const auto vol = [](const film::sim::aabb& q) { return q.size().x * q.size().y * q.size().z; };
        if (ix * iy * iz > 0.5 * std::min(vol(a.box), vol(b.box))) {
          if (show) UNSCOPED_INFO(a.id << " and " << b.id);
          ++n;
        }
      }
    return n;
  };
  // FloorPlan403's double cabinet under the sinks: the pivots 4 cm apart, and the door ALFRED's
  // expert opened from x = -1.5 is the left one although its pivot lies to the right.
  const auto traj = *alfred / "json_2.1.0/train/pick_two_obj_and_place-Candle-None-Cabinet-403/"
                              "trial_T20190909_065744_416414/traj_data.json";
  REQUIRE(std::filesystem::exists(traj));
  const auto ep = film::sim::import_alfred(traj, *alfred / "layouts");
  const auto& left = ep.start.objects[static_cast<std::size_t>(ep.start.index_of("Cabinet|-01.36|+00.43|+02.87"))];
  const auto& right = ep.start.objects[static_cast<std::size_t>(ep.start.index_of("Cabinet|-01.40|+00.43|+02.87"))];
  CHECK(left.box.hi.x == right.box.lo.x);  // side by side, the pair's extent split in the middle
  CHECK(left.box.lo.x < -1.6);
  CHECK(right.box.hi.x > -1.2);
  std::size_t with_count = 0, without_count = 0;
  for (const auto& t : all_trajectories(*alfred)) {
    with_count += coinciding(film::sim::import_alfred(t, *alfred / "layouts").start, true);
    without_count += coinciding(film::sim::import_alfred(t, *alfred / "layouts", without).start, false);
  }
  UNSCOPED_INFO("coinciding pairs over the sample's trajectories: " << without_count << " without the split, "
                << with_count << " with it");
  CHECK(without_count > 100);
  CHECK(with_count * 4 < without_count);
}
