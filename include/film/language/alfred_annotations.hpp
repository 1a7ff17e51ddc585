/// @file
/// Reading ALFRED goal annotations with their ground-truth `pddl_params` (FILM_SPEC §6.7) for
/// training and evaluating instruction parsers. Needs nlohmann_json (an optional dependency of film:
/// include this header only where it is available).
#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include <film/config.hpp>
#include <film/core/errors.hpp>
#include <film/core/task.hpp>
#include <film/core/vocabulary.hpp>
#include <film/language/parser.hpp>

FILM_BEGIN_NAMESPACE

namespace detail {
[[nodiscard]] inline class_id pddl_class(const nlohmann::json& params, const char* field, const std::string& where) {
  const auto it = params.find(field);
  if (it == params.end() || it->is_null()) return no_class;
  if (!it->is_string()) raise<std::runtime_error>("film::read_alfred_goals(): ", where, ": pddl_params.", field, " is not a string");
  const auto& s = it->get_ref<const std::string&>();
  if (s.empty()) return no_class;
  if (const auto id = find_alfred_class(s)) return *id;
  raise<std::runtime_error>("film::read_alfred_goals(): ", where, ": pddl_params.", field, " '", s, "' is not an ALFRED class");
}

// Appends one labelled_goal per annotation of a trajectory record (train_annotations line or traj_data).
inline void append_goals(const nlohmann::json& j, const std::string& where, std::vector<labelled_goal>& out) {
  try {
    parsed_instruction g;
    const auto type_name = j.at("task_type").get<std::string>();
    const auto t = find_task_type(type_name);
    if (!t) raise<std::runtime_error>("film::read_alfred_goals(): ", where, ": task_type '", type_name, "' is unknown");
    g.type = *t;
    const auto& params = j.at("pddl_params");
    g.object_target = pddl_class(params, "object_target", where);
    g.parent_target = pddl_class(params, "parent_target", where);
    g.mrecep_target = pddl_class(params, "mrecep_target", where);
    g.toggle_target = pddl_class(params, "toggle_target", where);
    if (const auto s = params.find("object_sliced"); s != params.end() && !s->is_null())
      g.object_sliced = s->is_boolean() ? s->get<bool>() : s->get<int>() != 0;
    const auto& anns = j.contains("anns") ? j.at("anns") : j.at("turk_annotations").at("anns");
    const std::string task = j.contains("task") ? j.at("task").get<std::string>() : where;
    for (const auto& a : anns) {
      labelled_goal lg{a.at("task_desc").get<std::string>(), g, task};
      if (const auto h = a.find("high_descs"); h != a.end())
        for (const auto& step : *h) lg.steps.push_back(step.get<std::string>());
      out.push_back(std::move(lg));
    }
  } catch (const nlohmann::json::exception& e) {
    raise<std::runtime_error>("film::read_alfred_goals(): ", where, ": ", e.what());
  }
}
}  // namespace detail

/// Reads ALFRED goal sentences and their ground truth from `path`, which is either
/// - a JSON-lines file with one trajectory per line (`task_type`, `pddl_params`, `anns[].task_desc`,
///   e.g. `train_annotations.jsonl`), or
/// - a folder searched recursively for ALFRED `traj_data.json` files (`task_type`, `pddl_params`,
///   `turk_annotations.anns[].task_desc`), visited in sorted path order.
/// An annotation's `high_descs` (step-by-step instructions), when present, become labelled_goal::steps.
/// One labelled_goal per annotation, in file order. Empty pddl strings become no_class.
/// @throws std::runtime_error naming the file (and line) and the field for unreadable or malformed data.
[[nodiscard]] inline std::vector<labelled_goal> read_alfred_goals(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  std::vector<labelled_goal> out;
  if (fs::is_directory(path)) {
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(path))
      if (e.is_regular_file() && e.path().filename() == "traj_data.json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      std::ifstream in(f);
      if (!in) detail::raise<std::runtime_error>("film::read_alfred_goals(): cannot open '", f.string(), "'");
      nlohmann::json j;
      try {
        in >> j;
      } catch (const nlohmann::json::exception& e) {
        detail::raise<std::runtime_error>("film::read_alfred_goals(): ", f.string(), ": ", e.what());
      }
      const auto rel = fs::relative(f.parent_path(), path).generic_string();
      if (!j.contains("task")) j["task"] = rel;
      detail::append_goals(j, f.string(), out);
    }
    if (files.empty()) detail::raise<std::runtime_error>("film::read_alfred_goals(): no traj_data.json under '", path.string(), "'");
    return out;
  }
  std::ifstream in(path);
  if (!in) detail::raise<std::runtime_error>("film::read_alfred_goals(): cannot open '", path.string(), "'");
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path.string() + " line " + std::to_string(line_no);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      detail::raise<std::runtime_error>("film::read_alfred_goals(): ", where, ": ", e.what());
    }
    detail::append_goals(j, where, out);
  }
  return out;
}

FILM_END_NAMESPACE
