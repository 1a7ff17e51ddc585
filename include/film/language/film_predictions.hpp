/// @file
/// FILM's own language module as an InstructionParser: a lookup table of FILM's precomputed BERT
/// predictions (`instruction2_params_*.json`, FILM_SPEC §4.2). FILM does not run BERT during
/// evaluation; it looks the normalised goal sentence up in these tables (`read_test_dict`). With
/// this backend the composed agent follows exactly the parses FILM followed, so an evaluation can
/// separate what film's parser costs from what FILM's costs.
///
/// Requires nlohmann_json (linked by film's tools and tests; users link it themselves).
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>

#include <nlohmann/json.hpp>

#include <film/config.hpp>
#include <film/core/errors.hpp>
#include <film/core/task.hpp>
#include <film/core/vocabulary.hpp>
#include <film/language/detail/text.hpp>

FILM_BEGIN_NAMESPACE

/// FILM's precomputed instruction predictions, keyed by FILM's instruction key (film_instruction_key()).
/// Models InstructionParser. Values follow FILM's pickles: `task_type` is FILM's integer label,
/// `object_target` / `parent_target` / `mrecep_target` an ALFRED class name or null, `sliced` 0/1.
/// FILM's BERT predicts no lamp: look_at_obj_in_light parses get `FloorLamp`, the class FILM's
/// template uses for every lamp (FILM_SPEC §4.3).
class film_prediction_parser {
 public:
  /// An empty table (every sentence is unknown).
  film_prediction_parser() = default;

  /// Reads one of FILM's `instruction2_params_*.json` files.
  /// @throws std::runtime_error naming the file and the entry/field when the file cannot be read,
  ///         is not a JSON object, or an entry has a missing or malformed field (unknown class,
  ///         type label outside 0–6).
  [[nodiscard]] static film_prediction_parser load(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) detail::raise<std::runtime_error>("film::film_prediction_parser::load(): cannot open '", path.string(), "'");
    nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
    if (doc.is_discarded() || !doc.is_object())
      detail::raise<std::runtime_error>("film::film_prediction_parser::load(): ", path.string(),
                                        ": not a JSON object of sentence → prediction");
    film_prediction_parser out;
    out.table_.reserve(doc.size());
    for (const auto& item : doc.items()) {
      // Named references, not a structured binding: the lambdas below capture them, which C++20
      // allows for bindings but clang before 16 rejects.
      const std::string& key = item.key();
      const nlohmann::json& v = item.value();
      const auto fail = [&](std::string_view field, std::string_view what) {
        detail::raise<std::runtime_error>("film::film_prediction_parser::load(): ", path.string(), ": entry '", key,
                                          "': field '", field, "' ", what);
      };
      if (!v.is_object()) fail("", "is not an object");
      const auto cls = [&](const char* field) -> class_id {
        const auto it = v.find(field);
        if (it == v.end()) fail(field, "is missing");
        if (it->is_null()) return no_class;
        if (!it->is_string()) fail(field, "must be a class name or null");
        const auto name = it->get<std::string>();
        if (name.empty()) return no_class;
        const auto c = find_alfred_class(name);
        if (!c) fail(field, "names an unknown class '" + name + "'");
        return *c;
      };
      const auto label = [&](const char* field) -> int {
        const auto it = v.find(field);
        if (it == v.end()) fail(field, "is missing");
        if (!it->is_number_integer()) fail(field, "must be an integer");
        return it->get<int>();
      };
      parsed_instruction p;
      const int type = label("task_type");
      if (type < 0 || type >= static_cast<int>(task_type_count)) fail("task_type", "must be in [0, 6]");
      p.type = from_film_type_label(type);
      p.object_target = cls("object_target");
      p.parent_target = cls("parent_target");
      p.mrecep_target = cls("mrecep_target");
      p.object_sliced = label("sliced") != 0;
      if (p.type == task_type::look_at_obj_in_light) p.toggle_target = alfred_class("FloorLamp");
      p.confidence = 1.0;
      out.table_.insert_or_assign(film_instruction_key(key), p);
    }
    return out;
  }

  /// FILM's prediction for `goal` (looked up by its instruction key). A sentence missing from the
  /// table gives a default parse with confidence 0 (FILM itself would stop with a KeyError).
  [[nodiscard]] parsed_instruction parse(std::string_view goal) const {
    const auto it = table_.find(film_instruction_key(goal));
    if (it != table_.end()) return it->second;
    parsed_instruction none;
    none.confidence = 0.0;
    return none;
  }

  /// True when `goal`'s instruction key is in the table.
  [[nodiscard]] bool contains(std::string_view goal) const { return table_.contains(film_instruction_key(goal)); }
  /// Number of sentences in the table.
  [[nodiscard]] std::size_t size() const noexcept { return table_.size(); }

 private:
  std::unordered_map<std::string, parsed_instruction> table_;
};

FILM_END_NAMESPACE
