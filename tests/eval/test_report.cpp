// JSON lines, report.json and the text tables.
#include <film/eval/report.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/film_catch.hpp"
#include "support/scratch_dir.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using film::episode_result;
using film::error_mode;
using film::task_type;

namespace {
episode_result sample(std::size_t index, task_type t, std::uint32_t sat, std::uint32_t tot) {
  episode_result r;
  r.index = index;
  r.id = "valid_seen/trial_" + std::to_string(index) + ":0";
  r.type = t;
  r.satisfied = sat;
  r.total = tot;
  r.success = sat == tot;
  r.steps = 120;
  r.expert_length = 48;
  r.failures = 2;
  r.mode = r.success ? error_mode::success : error_mode::goal_object_not_found;
  r.details = "subtask 1/4 \"quoted\" \n newline";
  r.seed = 0xfedcba9876543210ULL;
  r.extra = {{"first_goal_found", 1.0}, {"room_area_m2", 23.5}};
  return r;
}

// Every scratch folder of this file: <temp>/film_test_eval_report_<pid>_<name>.
struct scratch_dir : film::testing::scratch_dir {
  explicit scratch_dir(const std::string& name) : film::testing::scratch_dir("eval_report", name) {}
};
void write_text(const std::filesystem::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << s;
}
}  // namespace

TEST_CASE("report: an episode result survives a JSON round trip", "[eval][report]") {
  const auto r = sample(3, task_type::pick_two_obj_and_place, 1, 2);
  const auto j = film::to_json(r);
  CHECK(j.at("task_type") == "pick_two_obj_and_place");
  CHECK(j.at("error_mode") == "goal_object_not_found");
  CHECK_THAT(j.at("metrics").at("plw_pc").get<double>(), WithinAbs(0.5 * 0.4 * 48, 1e-12));
  const auto back = film::episode_result_from_json(nlohmann::json::parse(j.dump()));
  CHECK(back == r);
}

TEST_CASE("report: malformed episode JSON names the field", "[eval][report]") {
  auto j = film::to_json(sample(0, task_type::pick_and_place_simple, 1, 1));
  auto bad = j;
  bad.erase("steps");
  CHECK_THROWS_WITH(film::episode_result_from_json(bad), Contains("missing field 'steps'"));
  bad = j;
  bad["steps"] = -3;
  CHECK_THROWS_WITH(film::episode_result_from_json(bad), Contains("field 'steps'"));
  bad = j;
  bad["task_type"] = "make_coffee";
  CHECK_THROWS_WITH(film::episode_result_from_json(bad), Contains("unknown task type 'make_coffee'"));
  bad = j;
  bad["error_mode"] = "gremlins";
  CHECK_THROWS_WITH(film::episode_result_from_json(bad), Contains("unknown error mode 'gremlins'"));
  bad = j;
  bad["extra"]["x"] = "text";
  CHECK_THROWS_WITH(film::episode_result_from_json(bad), Contains("field 'extra.x'"));
  bad = j;
  bad["satisfied"] = 0;  // success true but 0 of 1
  CHECK_THROWS_AS(film::episode_result_from_json(bad), std::invalid_argument);
}

TEST_CASE("report: JSONL reader names file and line of a malformed line", "[eval][report]") {
  const scratch_dir scratch("malformed");
  const auto p = scratch.path / "malformed.jsonl";
  const std::string good0 = film::to_json(sample(0, task_type::pick_and_place_simple, 1, 1)).dump();
  const std::string good1 = film::to_json(sample(1, task_type::pick_and_place_simple, 0, 1)).dump();
  write_text(p, good0 + "\n{\"index\": 1, oops\n" + good1 + "\n");
  CHECK_THROWS_WITH(film::read_episodes_jsonl(p), Contains(p.string() + ":2:"));
  write_text(p, good0 + "\n\n" + "{\"index\": 2}\n");
  CHECK_THROWS_WITH(film::read_episodes_jsonl(p), Contains(p.string() + ":3:") && Contains("missing field 'id'"));
  write_text(p, good0 + "\n" + good0 + "\n");
  CHECK_THROWS_WITH(film::read_episodes_jsonl(p), Contains(":2: duplicate episode index 0"));
}

TEST_CASE("report: JSONL reader drops an interrupted last line", "[eval][report]") {
  const scratch_dir scratch("truncated");
  const auto p = scratch.path / "truncated.jsonl";
  const std::string good0 = film::to_json(sample(0, task_type::pick_and_place_simple, 1, 1)).dump();
  const std::string good1 = film::to_json(sample(1, task_type::pick_and_place_simple, 0, 1)).dump();
  write_text(p, good0 + "\n" + good1.substr(0, good1.size() / 2));
  auto f = film::read_episodes_jsonl(p);
  CHECK(f.episodes.size() == 1);
  CHECK(f.truncated_tail);
  CHECK(f.valid_bytes == good0.size() + 1);
  // A complete last line without its newline is kept.
  write_text(p, good0 + "\n" + good1);
  f = film::read_episodes_jsonl(p);
  CHECK(f.episodes.size() == 2);
  CHECK_FALSE(f.truncated_tail);
  CHECK(f.missing_final_newline);
  CHECK(f.lines == std::vector<std::size_t>{1, 2});
  // A missing file is an empty suite.
  CHECK(film::read_episodes_jsonl(scratch.path / "absent.jsonl").episodes.empty());
}

TEST_CASE("report: report.json layout", "[eval][report]") {
  film::metrics_accumulator acc;
  acc.add(sample(0, task_type::pick_and_place_simple, 1, 1));
  acc.add(sample(1, task_type::pick_and_place_simple, 0, 1));
  acc.add(sample(2, task_type::look_at_obj_in_light, 1, 2));
  const auto rep = film::make_report(acc, {{"perception", "gt"}, {"threads", 2}});
  CHECK(rep.at("episodes") == 3);
  const auto& o = rep.at("overall");
  CHECK_THAT(o.at("SR").get<double>(), WithinAbs(1.0 / 3.0, 1e-15));
  CHECK_THAT(o.at("GC").get<double>(), WithinAbs(2.0 / 4.0, 1e-15));
  CHECK_THAT(o.at("PLWSR").get<double>(), WithinAbs(0.4 * 48 / 144.0, 1e-15));
  CHECK_THAT(o.at("PLWGC").get<double>(), WithinAbs((0.4 * 48 + 0.5 * 0.4 * 48) / 144.0, 1e-15));
  CHECK(rep.at("by_task_type").size() == 2);
  CHECK_THAT(rep.at("by_task_type").at("pick_and_place_simple").at("SR").get<double>(), WithinAbs(0.5, 1e-15));
  CHECK(rep.at("by_task_type").at("look_at_obj_in_light").at("episodes") == 1);
  CHECK(rep.at("error_modes").at("success") == 1);
  CHECK(rep.at("error_modes").at("goal_object_not_found") == 2);
  CHECK(rep.at("error_modes").at("collision") == 0);
  CHECK(rep.at("config").at("perception") == "gt");
  // Undefined metrics are null, not NaN (which JSON cannot hold).
  const auto empty = film::make_report(film::metrics_accumulator{});
  CHECK(empty.at("overall").at("SR").is_null());
  // write_report writes the same document.
  const scratch_dir scratch("report");
  const auto p = scratch.path / "report.json";
  film::write_report(p, acc, {{"perception", "gt"}, {"threads", 2}});
  std::ifstream in(p);
  CHECK(nlohmann::json::parse(in) == rep);
}

TEST_CASE("report: text tables follow the paper's Tables 4 and 3", "[eval][report]") {
  film::metrics_accumulator acc;
  acc.add(sample(0, task_type::pick_and_place_simple, 1, 1));
  acc.add(sample(1, task_type::pick_and_place_simple, 0, 1));
  acc.add(sample(2, task_type::look_at_obj_in_light, 1, 2));
  std::ostringstream t4;
  film::print_metrics_table(t4, acc);
  const std::string s = t4.str();
  INFO(s);
  CHECK_THAT(s, Contains("Task type        Episodes      GC      SR   PLWGC   PLWSR"));
  CHECK_THAT(s, Contains("Overall                 3   50.00   33.33"));
  CHECK_THAT(s, Contains("Pick & Place            2   50.00   50.00   20.00   20.00"));
  CHECK_THAT(s, Contains("Examine                 1   50.00    0.00   20.00    0.00"));
  CHECK_THAT(s, Contains("Stack & Place           0       -       -       -       -"));
  CHECK(s.find("Examine") < s.find("Pick & Place"));  // Table 4 order
  std::ostringstream t3;
  film::print_error_mode_table(t3, acc);
  const std::string e = t3.str();
  INFO(e);
  CHECK_THAT(e, Contains("Goal object not found                2       100.00"));
  CHECK_THAT(e, Contains("Collisions                           0         0.00"));
  CHECK_THAT(e, Contains("Failed episodes                      2  (of 3 episodes)"));
}

TEST_CASE("report: an episode log survives a JSON round trip and classifies the same", "[eval][report]") {
  const auto apple = film::alfred_class("Apple");
  const auto fridge = film::alfred_class("Fridge");
  film::episode_log log;
  log.subtask_count = 3;
  log.end = film::episode_end::failure_limit;
  log.ground_truth_params = film::parsed_instruction{task_type::pick_cool_then_place_in_recep, apple, fridge,
                                                     film::no_class, film::no_class, true, 1.0};
  log.parsed_params = log.ground_truth_params;
  log.parsed_params->confidence = 0.75;
  log.classes_in_closed_receptacles = {apple, 200};  // 200: a user-added class id
  film::decision_record d;
  d.subtask_index = 1;
  d.target = fridge;
  d.target_on_map = true;
  d.action = film::action_kind::open_object;
  d.action_success = false;
  d.error_text = "Object not visible";
  log.decisions = {d, d};
  log.decisions[0].action = film::action_kind::move_ahead;
  log.decisions[0].action_success = true;
  log.decisions[0].error_text.clear();
  const auto j = film::to_json(log);
  CHECK(j.at("ground_truth_params").at("object_target") == "Apple");
  CHECK(j.at("ground_truth_params").at("mrecep_target") == "");
  CHECK(j.at("decisions").at(1).at("action") == "OpenObject");
  const auto back = film::episode_log_from_json(nlohmann::json::parse(j.dump()));
  CHECK(back.decisions == log.decisions);
  CHECK(back.subtask_count == 3);
  CHECK(back.end == film::episode_end::failure_limit);
  CHECK(back.ground_truth_params == log.ground_truth_params);
  CHECK(back.parsed_params == log.parsed_params);
  CHECK(back.classes_in_closed_receptacles == log.classes_in_closed_receptacles);
  CHECK(film::classify_episode(back).mode == film::classify_episode(log).mode);
  CHECK(film::classify_episode(back).mode == error_mode::interaction_failure);
  log.parsed_params.reset();
  CHECK_FALSE(film::episode_log_from_json(film::to_json(log)).parsed_params.has_value());

  auto bad = j;
  bad["decisions"][1]["action"] = "Teleport";
  CHECK_THROWS_WITH(film::episode_log_from_json(bad), Contains("decisions[1]: ") && Contains("unknown action 'Teleport'"));
  bad = j;
  bad["decisions"][0].erase("ok");
  CHECK_THROWS_WITH(film::episode_log_from_json(bad), Contains("decisions[0]: missing field 'ok'"));
  bad = j;
  bad["parsed_params"]["parent_target"] = "Fridgeroo";
  CHECK_THROWS_WITH(film::episode_log_from_json(bad), Contains("field 'parsed_params': field 'parent_target': unknown class 'Fridgeroo'"));
  bad = j;
  bad["end"] = "exploded";
  CHECK_THROWS_WITH(film::episode_log_from_json(bad), Contains("unknown episode end 'exploded'"));
}
