// film_parse: goal sentences on stdin (one per line) → one JSON object per line with ALFRED's
// pddl_params field names and values ("" for none) and the parser's confidence.
//
//   echo "Put a chilled apple in the microwave." | film_parse [--model data/language/alfred_parser.txt]
//   {"task_type":"pick_cool_then_place_in_recep","object_target":"Apple","parent_target":"Microwave",
//    "mrecep_target":"","toggle_target":"","object_sliced":false,"confidence":0.97}
//
// With --jsonl each input line is a JSON object {"goal": "...", "steps": ["...", ...]} (steps
// optional): the goal is parsed with its step-by-step instructions (statistical_parser::parse(goal,
// steps)); without the flag every line is a goal sentence (the goal-only parse).
//
// With --n-best K (K > 1) each output object also holds "alternatives": the next K - 1 most probable
// valid parses, best first, in the same fields (statistical_parser::parse_n_best()).
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <film/language/parser.hpp>

int main(int argc, char** argv) {
  CLI::App app{"Parse ALFRED goal sentences (stdin, one per line) into task type and arguments (JSON lines)"};
  std::string model = (std::filesystem::path(__FILE__).parent_path().parent_path() / "data/language/alfred_parser.txt").string();
  bool with_goal = false, jsonl = false;
  std::size_t n_best = 1;
  app.add_option("--model", model, "parser model file")->capture_default_str();
  app.add_flag("--echo", with_goal, "also output the input sentence as \"goal\"");
  app.add_flag("--jsonl", jsonl, "input lines are JSON objects {\"goal\": ..., \"steps\": [...]}");
  app.add_option("--n-best", n_best, "also output the next K - 1 most probable parses as \"alternatives\"")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    auto parser = film::statistical_parser::load(model);
    const auto name = [](film::class_id c) {
      return c == film::no_class ? std::string() : std::string(film::alfred_class_name(c));
    };
    const auto put_fields = [&](nlohmann::ordered_json& j, const film::parsed_instruction& p) {
      j["task_type"] = std::string(film::to_string(p.type));
      j["object_target"] = name(p.object_target);
      j["parent_target"] = name(p.parent_target);
      j["mrecep_target"] = name(p.mrecep_target);
      j["toggle_target"] = name(p.toggle_target);
      j["object_sliced"] = p.object_sliced;
      j["confidence"] = p.confidence;
    };
    film::parser_workspace ws;
    std::string line, goal;
    std::vector<std::string> steps;
    std::size_t line_no = 0;
    while (std::getline(std::cin, line)) {
      ++line_no;
      goal = line;
      steps.clear();
      if (jsonl) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        const auto in = nlohmann::json::parse(line, nullptr, false);
        const auto bad = [&](const char* what) {
          throw std::invalid_argument("stdin line " + std::to_string(line_no) + ": " + what + ", got '" + line + "'");
        };
        if (!in.is_object() || !in.contains("goal") || !in["goal"].is_string())
          bad("expected a JSON object with a string \"goal\"");
        goal = in["goal"].get<std::string>();
        if (const auto s = in.find("steps"); s != in.end()) {
          if (!s->is_array()) bad("expected \"steps\" to be an array of strings");
          for (const auto& st : *s) {
            if (!st.is_string()) bad("expected \"steps\" to be an array of strings");
            steps.push_back(st.get<std::string>());
          }
        }
      }
      const auto parses = parser.parse_n_best(goal, steps, n_best, ws);
      nlohmann::ordered_json j;
      if (with_goal) j["goal"] = goal;
      put_fields(j, parses.front());
      if (n_best > 1) {
        j["alternatives"] = nlohmann::ordered_json::array();
        for (std::size_t i = 1; i < parses.size(); ++i) put_fields(j["alternatives"].emplace_back(), parses[i]);
      }
      // Invalid UTF-8 in the input is replaced, never thrown on.
      std::cout << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "film_parse: %s\n", e.what());
    return 1;
  }
  return 0;
}
