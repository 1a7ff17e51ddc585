#include <film/sim/scene.hpp>
#include <film/sim/scene_json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/film_catch.hpp"
#include "test_scenes.hpp"

using Catch::Matchers::Contains;
namespace sim = film::sim;

TEST_CASE("sim scene: make_object_id follows ALFRED's format", "[sim][scene]") {
  CHECK(sim::make_object_id(film::alfred_class("Apple"), {-0.14, 0.96, 2.93}) == "Apple|-00.14|+00.96|+02.93");
  CHECK(sim::make_object_id(film::alfred_class("Fridge"), {12.345, 0.0, -0.004}) == "Fridge|+12.35|+00.00|+00.00");
}

TEST_CASE("sim scene: make_object fills ALFRED properties", "[sim][scene]") {
  const auto fridge = sim::make_object(film::alfred_class("Fridge"), {{0, 0, 0}, {1, 2, 1}});
  CHECK(fridge.openable);
  CHECK(fridge.holds == sim::holding::inside);
  CHECK_FALSE(fridge.pickupable);
  const auto mug = sim::make_object(film::alfred_class("Mug"), {{0, 0, 0}, {0.1, 0.1, 0.1}});
  CHECK(mug.pickupable);
  CHECK(mug.is_receptacle());
  CHECK(mug.dirtyable);
  const auto apple = sim::make_object(film::alfred_class("Apple"), {{0, 0, 0}, {0.1, 0.1, 0.1}});
  CHECK(apple.sliceable);
  CHECK_FALSE(apple.is_receptacle());
  const auto counter = sim::make_object(film::alfred_class("CounterTop"), {{0, 0, 0}, {1, 1, 1}});
  CHECK(counter.holds == sim::holding::on_top);
  CHECK(sim::make_object(film::alfred_class("Faucet"), {}).toggleable);
}

TEST_CASE("sim scene: the test kitchen validates and derives contents and ancestors", "[sim][scene]") {
  film::testing::kitchen_ids k{};
  sim::scene s = film::testing::make_kitchen(&k);
  REQUIRE_NOTHROW(sim::validate_scene(s));
  const auto on_table = s.contents(k.table);
  CHECK(on_table == std::vector<std::int32_t>{k.mug, k.lamp, k.plate});
  s.objects[static_cast<std::size_t>(k.apple)].parent = k.mug;
  CHECK(s.ancestors(k.apple) == std::vector<std::int32_t>{k.mug, k.table});
  CHECK(s.find("Sink|+01.55|+00.75|+01.45|SinkBasin") == k.sink);
  CHECK(s.find("nope") == -1);
  CHECK_THROWS_WITH(s.index_of("nope"), Contains("no object 'nope'"));
}

TEST_CASE("sim scene: validate_scene names the offending field", "[sim][scene]") {
  film::testing::kitchen_ids k{};
  const sim::scene base = film::testing::make_kitchen(&k);
  {
    auto s = base;
    s.objects[static_cast<std::size_t>(k.apple)].box.hi.x = 5.0;
    CHECK_THROWS_WITH(sim::validate_scene(s), Contains("outside the room bounds") && Contains("Apple|"));
  }
  {
    auto s = base;
    s.agent.yaw_deg = 45;
    CHECK_THROWS_WITH(sim::validate_scene(s), Contains("agent.yaw_deg 45"));
  }
  {
    auto s = base;
    s.agent.horizon_deg = 75;
    CHECK_THROWS_WITH(sim::validate_scene(s), Contains("agent.horizon_deg 75"));
  }
  {
    auto s = base;
    s.agent.x_m = 1.75;  // inside the counter's margin
    CHECK_THROWS_WITH(sim::validate_scene(s), Contains("not a free grid cell"));
  }
  {
    auto s = base;
    s.objects[static_cast<std::size_t>(k.mug)].parent = k.apple;
    CHECK_THROWS_WITH(sim::validate_scene(s), Contains("is not a receptacle"));
  }
  {
    auto s = base;
    s.objects[static_cast<std::size_t>(k.table)].parent = k.mug;
    CHECK_THROWS_WITH(sim::validate_scene(s), Contains("cycle"));
  }
  {
    auto s = base;
    s.objects[1].id = s.objects[0].id;
    CHECK_THROWS_WITH(sim::validate_scene(s), Contains("duplicate object id"));
  }
  {
    auto s = base;
    s.grid.free.pop_back();
    CHECK_THROWS_WITH(sim::validate_scene(s), Contains("grid.free has 224 entries"));
  }
}

TEST_CASE("sim scene json: round trip is exact", "[sim][scene][json]") {
  film::testing::kitchen_ids k{};
  sim::scene s = film::testing::make_kitchen(&k);
  s.objects[static_cast<std::size_t>(k.fridge)].is_open = true;
  s.heated.push_back(k.potato);
  s.goal.object_sliced = true;
  s.goal.steps = {"walk to the counter", "pick up the potato"};
  const auto j = sim::scene_to_json(s);
  const sim::scene back = sim::scene_from_json(j, "roundtrip");
  CHECK(back == s);
  CHECK(sim::scene_to_json(back).dump() == j.dump());
}

TEST_CASE("sim scene json: malformed documents name the source and field", "[sim][scene][json]") {
  const auto good = sim::scene_to_json(film::testing::make_kitchen());
  {
    auto j = good;
    j["objects"][1]["class"] = "Banana";
    CHECK_THROWS_WITH(sim::scene_from_json(j, "k.json"),
                      Contains("k.json") && Contains("/objects/1/class") && Contains("unknown class 'Banana'"));
  }
  {
    auto j = good;
    j["goal"]["steps"] = nlohmann::json::array({"walk to the sink", 3});
    CHECK_THROWS_WITH(sim::scene_from_json(j, "k.json"), Contains("/goal/steps/1") && Contains("must be a string"));
    j["goal"].erase("steps");  // optional: scenes written before steps existed still load
    CHECK(sim::scene_from_json(j, "k.json").goal.steps.empty());
  }
  {
    auto j = good;
    j["objects"][1].erase("box");
    CHECK_THROWS_WITH(sim::scene_from_json(j, "k.json"), Contains("/objects/1/box") && Contains("missing"));
  }
  {
    auto j = good;
    j["objects"][1]["parent"] = "Nothing|+0|+0|+0";
    CHECK_THROWS_WITH(sim::scene_from_json(j, "k.json"), Contains("/objects/1/parent") && Contains("unknown object"));
  }
  {
    auto j = good;
    j["grid"]["free"][2] = "0101";
    CHECK_THROWS_WITH(sim::scene_from_json(j, "k.json"), Contains("/grid/free/2"));
  }
  {
    auto j = good;
    j["agent"]["yaw"] = "north";
    CHECK_THROWS_WITH(sim::scene_from_json(j, "k.json"), Contains("/agent/yaw") && Contains("integer"));
  }
  {
    auto j = good;
    j["objects"][1]["box"]["hi"] = {9.0, 9.0, 9.0};
    CHECK_THROWS_WITH(sim::scene_from_json(j, "k.json"), Contains("outside the room") && Contains("k.json"));
  }
  {
    auto j = good;
    j["goal"]["task_type"] = "make_coffee";
    CHECK_THROWS_WITH(sim::scene_from_json(j, "k.json"), Contains("/goal/task_type"));
  }
}

TEST_CASE("sim scene json: save and load files and name bad files", "[sim][scene][json]") {
  const auto dir = std::filesystem::temp_directory_path();
  const auto path = (dir / "film_sim_test_scene.json").string();
  const sim::scene s = film::testing::make_kitchen();
  sim::save_scene(s, path);
  CHECK(sim::load_scene(path) == s);
  {
    std::ofstream f(path);
    f << "{ not json";
  }
  CHECK_THROWS_WITH(sim::load_scene(path), Contains(path) && Contains("malformed JSON"));
  std::filesystem::remove(path);
  CHECK_THROWS_WITH(sim::load_scene(path), Contains("cannot open") && Contains(path));
}
