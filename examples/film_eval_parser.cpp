// film_eval_parser: accuracy of film's statistical instruction parser on an ALFRED split
// (type accuracy, per-field accuracy, all-fields-correct, confusion table by type).
//
//   film_eval_parser --alfred ../shared/data/alfred --split valid_seen [--model data/language/alfred_parser.txt]
//                    [--film-predictions ../shared/data/film/film_instruction2params/instruction2_params_val_seen_916_noappended.json]
//                    [--steps] [--n-best K]
//
// The split's goals are read from <alfred>/json_2.1.0/<split>/**/traj_data.json. With --film-predictions, FILM's
// precomputed BERT predictions for the same sentences are scored side by side. With --steps the parser
// also reads each annotation's step-by-step instructions (high_descs; parse(goal, steps), FILM's
// "appended" setting) and the goal-only figures are printed too. With --n-best K, how often the gold
// tuple is among the parser's first 1, 2, 3, 5, 10, … (up to K) readings (film::evaluate_n_best()).
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <film/language/alfred_annotations.hpp>
#include <film/language/evaluation.hpp>
#include <film/language/film_predictions.hpp>
#include <film/language/parser.hpp>

namespace {

std::string short_type(film::task_type t) {
  constexpr const char* names[] = {"simple", "two", "look", "clean", "heat", "cool", "movable"};
  return names[static_cast<std::size_t>(t)];
}

void print_report(const char* title, const film::parser_evaluation& ev) {
  using F = film::parser_field;
  std::printf("%s: %zu sentences\n", title, ev.sentences);
  std::printf("  type accuracy      %6.2f%%\n", 100 * ev.accuracy(F::type));
  std::printf("  object_target      %6.2f%%\n", 100 * ev.accuracy(F::object));
  std::printf("  parent_target      %6.2f%%\n", 100 * ev.accuracy(F::parent));
  std::printf("  mrecep_target      %6.2f%%\n", 100 * ev.accuracy(F::mrecep));
  std::printf("  object_sliced      %6.2f%%\n", 100 * ev.accuracy(F::sliced));
  std::printf("  toggle_target      %6.2f%%\n", 100 * ev.accuracy(F::toggle));
  std::printf("  all fields correct %6.2f%%  (type, object, parent, mrecep, sliced; with toggle: %.2f%%)\n",
              100 * ev.all_fields_accuracy(),
              ev.sentences ? 100.0 * static_cast<double>(ev.all_six_correct) / static_cast<double>(ev.sentences) : 0.0);
  std::printf("  invalid parses     %zu\n", ev.invalid);
  std::printf("  confusion (rows gold, columns predicted):\n  %-9s", "");
  for (const auto t : film::all_task_types) std::printf("%8s", short_type(t).c_str());
  std::printf("\n");
  for (const auto g : film::all_task_types) {
    std::printf("  %-9s", short_type(g).c_str());
    for (const auto p : film::all_task_types)
      std::printf("%8zu", ev.confusion[static_cast<std::size_t>(g)][static_cast<std::size_t>(p)]);
    std::printf("\n");
  }
}

std::string describe(const film::parsed_instruction& p) {
  const auto n = [](film::class_id c) { return c == film::no_class ? std::string("-") : std::string(film::alfred_class_name(c)); };
  return short_type(p.type) + " O=" + n(p.object_target) + (p.object_sliced ? "(sliced)" : "") + " P=" + n(p.parent_target) +
         " M=" + n(p.mrecep_target) + " T=" + n(p.toggle_target);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Evaluate film's statistical instruction parser on an ALFRED split"};
  std::string alfred, split = "valid_seen", film_predictions, errors_path;
  std::string model = (std::filesystem::path(__FILE__).parent_path().parent_path() / "data/language/alfred_parser.txt").string();
  app.add_option("--alfred", alfred, "ALFRED data folder (with json_2.1.0/)")->required();
  app.add_option("--split", split, "split folder under json_2.1.0/")->capture_default_str();
  app.add_option("--model", model, "parser model file")->capture_default_str();
  app.add_option("--film-predictions", film_predictions, "FILM's instruction2params JSON for the same split");
  app.add_option("--errors", errors_path, "write the wrongly parsed sentences to this file");
  bool with_steps = false;
  app.add_flag("--steps", with_steps, "parse the goal with its step-by-step instructions (needs a model with a step model)");
  bool no_slice_rule = false, no_appliance_rule = false;
  app.add_flag("--no-step-slice-rule", no_slice_rule, "with --steps: without the slicing rule (film::step_rules::slicing)");
  app.add_flag("--no-step-appliance-rule", no_appliance_rule, "with --steps: without the appliance rule (film::step_rules::appliances)");
  std::size_t n_best = 0;
  app.add_option("--n-best", n_best, "also report how often the gold tuple is among the first K readings")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100}));
  CLI11_PARSE(app, argc, argv);
  try {
    const auto goals = film::read_alfred_goals(std::filesystem::path(alfred) / "json_2.1.0" / split);
    const auto t0 = std::chrono::steady_clock::now();
    auto parser = film::statistical_parser::load(model);
    parser.set_step_rules({.slicing = !no_slice_rule, .appliances = !no_appliance_rule});
    const auto t1 = std::chrono::steady_clock::now();
    std::printf("model %s: %zu features, %zu valid tuples, loaded in %.1f ms\n", model.c_str(), parser.feature_count(),
                parser.valid_tuple_count(), 1e3 * std::chrono::duration<double>(t1 - t0).count());
    if (with_steps && !parser.has_step_model())
      throw std::invalid_argument("--steps: model '" + model + "' has no step model (train it with film_train_parser --alfred)");
    const auto ev = with_steps ? film::evaluate_parser_with_steps(parser, goals) : film::evaluate_parser(parser, goals);
    const auto t2 = std::chrono::steady_clock::now();
    print_report(("film statistical parser on " + split + (with_steps ? " (goal + steps)" : "")).c_str(), ev);
    std::printf("  time per sentence  %.1f us (including normalisation)\n",
                1e6 * std::chrono::duration<double>(t2 - t1).count() / static_cast<double>(goals.size()));
    if (with_steps) print_report(("film statistical parser on " + split + " (goal only)").c_str(), film::evaluate_parser(parser, goals));
    if (n_best > 0) {
      const film::n_best_evaluation nb = film::evaluate_n_best(parser, goals, n_best, with_steps);
      std::printf("gold tuple (all five fields) among the first n readings%s:\n", with_steps ? " (goal + steps)" : "");
      constexpr std::array<std::size_t, 8> shown{1, 2, 3, 5, 10, 20, 50, 100};
      for (const std::size_t n : shown)
        if (n <= n_best) std::printf("  n = %-3zu %6.2f%%\n", n, 100 * nb.recall(n));
      if (std::find(shown.begin(), shown.end(), n_best) == shown.end())
        std::printf("  n = %-3zu %6.2f%%\n", n_best, 100 * nb.recall(n_best));
    }
    if (!errors_path.empty()) {
      std::ofstream out(errors_path);
      film::parser_workspace ws;
      const std::vector<std::string> no_steps;
      for (const auto& g : goals) {
        const auto p = parser.parse(g.text, with_steps ? g.steps : no_steps, ws);
        if (film::five_fields_correct(film::compare_fields(p, g.gold))) continue;
        out << g.text << "\n  gold " << describe(g.gold) << "\n  pred " << describe(p) << "  conf " << p.confidence << "\n";
        if (with_steps)
          for (const auto& st : g.steps) out << "    step: " << st << "\n";
      }
    }
    if (!film_predictions.empty()) {
      const auto film_table = film::film_prediction_parser::load(film_predictions);
      print_report(("FILM BERT predictions on " + split).c_str(), film::evaluate_parser(film_table, goals));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "film_eval_parser: %s\n", e.what());
    return 1;
  }
  return 0;
}
