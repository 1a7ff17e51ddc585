// film_prediction_parser: FILM's precomputed BERT predictions as an InstructionParser.
#include <film/concepts/check.hpp>
#include <film/language/alfred_annotations.hpp>
#include <film/language/film_predictions.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/data.hpp"
#include "support/film_catch.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

static_assert(film::check_instruction_parser<film::film_prediction_parser>());

namespace {
fs::path write_table(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("film_predictions_" + name + ".json");
  std::ofstream(p) << text;
  return p;
}
std::string load_error(const fs::path& p) {
  try {
    (void)film::film_prediction_parser::load(p);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("film_prediction_parser: looks the normalised goal up and maps FILM's fields", "[language][film_predictions]") {
  const auto p = write_table("good", R"({
    " put the spray bottle on the back of the toilet": {"mrecep_target": null, "object_target": "SprayBottle",
        "parent_target": "Toilet", "sliced": 0, "task_type": 2},
    "carry a cd while turning on a lamp": {"mrecep_target": null, "object_target": "CD", "parent_target": null,
        "sliced": 0, "task_type": 5},
    "put a slice of apple in a bowl in the fridge": {"mrecep_target": "Bowl", "object_target": "Apple",
        "parent_target": "Fridge", "sliced": 1, "task_type": 1}})");
  const auto t = film::film_prediction_parser::load(p);
  CHECK(t.size() == 3);
  // FILM's key: lower case, punctuation removed, spaces kept.
  const auto a = t.parse(" Put the spray bottle on the back of the toilet.");
  CHECK(a.type == film::from_film_type_label(2));
  CHECK(a.object_target == film::alfred_class("SprayBottle"));
  CHECK(a.parent_target == film::alfred_class("Toilet"));
  CHECK(a.mrecep_target == film::no_class);
  CHECK_FALSE(a.object_sliced);
  CHECK(a.confidence == 1.0);
  const auto look = t.parse("Carry a CD while turning on a lamp!");
  CHECK(look.type == film::task_type::look_at_obj_in_light);
  CHECK(look.toggle_target == film::alfred_class("FloorLamp"));  // FILM's template lamp
  const auto m = t.parse("put a slice of apple in a bowl in the fridge");
  CHECK(m.mrecep_target == film::alfred_class("Bowl"));
  CHECK(m.object_sliced);
  // Unknown sentences: a default parse with confidence 0, never a throw.
  CHECK_FALSE(t.contains("heat a potato"));
  CHECK(t.parse("heat a potato").confidence == 0.0);
  CHECK(t.parse("").confidence == 0.0);
}

TEST_CASE("film_prediction_parser: malformed tables name the file, the entry and the field", "[language][film_predictions]") {
  CHECK_THAT(load_error(fs::temp_directory_path() / "film_no_such_table.json"), Contains("cannot open"));
  const auto not_object = write_table("array", "[1, 2]");
  CHECK_THAT(load_error(not_object), Contains(not_object.string()) && Contains("not a JSON object"));
  const auto bad_class = write_table("class", R"({"x y": {"mrecep_target": null, "object_target": "Banana",
      "parent_target": null, "sliced": 0, "task_type": 0}})");
  CHECK_THAT(load_error(bad_class), Contains(bad_class.string()) && Contains("entry 'x y'") &&
                                        Contains("'object_target'") && Contains("unknown class 'Banana'"));
  const auto bad_label = write_table("label", R"({"x": {"mrecep_target": null, "object_target": "Apple",
      "parent_target": null, "sliced": 0, "task_type": 9}})");
  CHECK_THAT(load_error(bad_label), Contains("'task_type'") && Contains("[0, 6]"));
  const auto missing = write_table("missing", R"({"x": {"object_target": "Apple", "parent_target": null,
      "sliced": 0, "task_type": 0}})");
  CHECK_THAT(load_error(missing), Contains("'mrecep_target'") && Contains("missing"));
}

TEST_CASE("film_prediction_parser: FILM's valid_seen tables cover every valid_seen goal", "[language][film_predictions][data]") {
  const auto film = film::testing::film_data_dir();
  FILM_REQUIRE_DATA(film, "FILM data (instruction2params)");
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  const auto goals = film::read_alfred_goals(*alfred / "json_2.1.0" / "valid_seen");
  REQUIRE(goals.size() == 820);
  for (const char* name : {"instruction2_params_val_seen_appended.json", "instruction2_params_val_seen_916_noappended.json"}) {
    INFO(name);
    const auto t = film::film_prediction_parser::load(*film / "film_instruction2params" / name);
    std::size_t missing = 0;
    for (const auto& g : goals) missing += t.contains(g.text) ? 0 : 1;
    CHECK(missing == 0);
  }
}
