// Tutorial 06 — language: goal sentence -> task parameters (film's statistical parser, FILM's BERT
// stand-in) -> FILM's subtask templates (FILM_SPEC §4). docs/tutorials/06_language.md.
#include <film/language/parser.hpp>
#include <film/language/templates.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

namespace {
std::string name(film::class_id c) { return c == film::no_class ? "-" : std::string(film::alfred_class_name(c)); }
}  // namespace

int main() {
  // 1. The parser's model ships in data/language/ (docs/language.md says how to retrain it).
  const auto model = std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() /
                     "data/language/alfred_parser.txt";
  const film::statistical_parser parser = film::statistical_parser::load(model);
  film::parser_workspace ws;  // one per thread: parse(goal, ws) is const and thread-safe

  for (const char* goal : {"Put a chilled apple on the counter.", "Rinse off a mug and place it in the coffee maker.",
                           "Examine a pencil by the light of a desk lamp."}) {
    // 2. Parse: the type and the five arguments, with a confidence.
    const film::parsed_instruction p = parser.parse(goal, ws);
    std::printf("\"%s\"\n  type %s, object %s, parent %s, mrecep %s, toggle %s, sliced %d (confidence %.2f)\n", goal,
                std::string(film::to_string(p.type)).c_str(), name(p.object_target).c_str(),
                name(p.parent_target).c_str(), name(p.mrecep_target).c_str(), name(p.toggle_target).c_str(),
                p.object_sliced, p.confidence);
    // 3. Check, then expand FILM's template: (object, interaction) pairs; * = FILM's caution pointer.
    const film::instruction_error err = film::check_instruction(p);
    if (err != film::instruction_error::ok) {
      std::printf("  invalid: %s\n", std::string(film::to_string(err)).c_str());
      continue;
    }
    std::printf("  subtasks:");
    for (const film::subtask& s : film::expand(p))
      std::printf(" %s%s:%s", s.caution ? "*" : "", name(s.object).c_str(), std::string(film::to_string(s.action)).c_str());
    std::printf("\n  map categories added:");
    for (const film::class_id c : film::instruction_categories(p)) std::printf(" %s", name(c).c_str());
    std::printf("\n");
  }

  // 4. Parameters that cannot go together are reported, not expanded.
  film::parsed_instruction bad;
  bad.type = film::task_type::pick_and_place_simple;
  bad.object_target = film::alfred_class("Sofa");
  bad.parent_target = film::alfred_class("Fridge");
  std::printf("Sofa into Fridge: %s\n", std::string(film::to_string(film::check_instruction(bad))).c_str());

  // 5. The parser's other readings, most probable first, each with its probability among the valid
  //    tuples. An agent can go on with one when the first names a class it never finds
  //    (agent_config::reparse_alternatives, docs/agent.md).
  const char* ambiguous = "Put a clean spoon on the table.";
  std::printf("\"%s\", the three most probable readings:\n", ambiguous);
  for (const film::parsed_instruction& r : parser.parse_n_best(ambiguous, {}, 3, ws))
    std::printf("  %s, object %s, parent %s (%.3f)\n", std::string(film::to_string(r.type)).c_str(),
                name(r.object_target).c_str(), name(r.parent_target).c_str(), r.confidence);
  return 0;
}
