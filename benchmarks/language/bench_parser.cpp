// Per-sentence cost of film's statistical instruction parser (normalisation + features + joint
// decoding), goal only and goal + step-by-step instructions, the decoder alone, template expansion,
// and loading the shipped model.
// The sentences are ALFRED-style goals and steps typed here (no data folder needed).
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include <film/language/parser.hpp>
#include <film/language/templates.hpp>

namespace {

std::filesystem::path model_path() {
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "data" / "language" / "alfred_parser.txt";
}

const std::vector<std::string>& sentences() {
  static const std::vector<std::string> s{
      "Put a chilled apple on the counter.",
      "Place a heated mug of coffee in the cabinet to the left of the stove.",
      "Examine the alarm clock under the light of the desk lamp.",
      "Put two pencils in the top drawer of the desk.",
      "Rinse off a butter knife and put it on the dining table.",
      "Put a slice of tomato in a pan and place the pan on the counter.",
      "Move the remote control from the couch to the coffee table.",
      "put a cold slice of lettuce in the garbage can"};
  return s;
}

// Step-by-step instructions in ALFRED's style (4–12 steps each), paired with sentences() in order.
const std::vector<std::vector<std::string>>& steps() {
  static const std::vector<std::vector<std::string>> s{
      {"Turn around and walk to the counter.", "Pick up the apple on the counter.", "Turn left and walk to the fridge.",
       "Open the fridge, put the apple inside, close the door, open it again and take the apple out.",
       "Turn around and walk back to the counter.", "Put the apple on the counter to the right of the bread."},
      {"Walk forward to the coffee maker.", "Pick up the mug from the coffee maker.", "Turn right and go to the microwave.",
       "Heat the mug in the microwave and take it out again.", "Turn left and go to the cabinet left of the stove.",
       "Open the cabinet, put the mug inside and close it."},
      {"Go to the desk.", "Pick up the alarm clock from the desk.", "Turn on the lamp on the desk."},
      {"Turn left and walk to the desk.", "Pick up the pencil on the desk.", "Open the top drawer of the desk.",
       "Put the pencil in the drawer and close it.", "Pick up the other pencil from the desk.",
       "Put the pencil in the top drawer and close it."},
      {"Walk to the counter by the sink.", "Pick up the butter knife on the counter.", "Turn left to the sink.",
       "Put the knife in the sink, turn the water on and off, and take the knife.", "Turn around and go to the table.",
       "Put the knife on the dining table."},
      {"Go to the counter.", "Pick up the knife.", "Go to the tomato on the table.", "Slice the tomato.",
       "Go to the counter.", "Put the knife down.", "Go to the table.", "Pick up a slice of tomato.", "Go to the stove.",
       "Put the tomato slice in the pan.", "Pick up the pan.", "Turn around and put the pan on the counter."},
      {"Walk to the couch.", "Pick up the remote control from the couch.", "Turn around and go to the coffee table.",
       "Put the remote on the coffee table."},
      {"Go to the fridge.", "Take the lettuce out of the fridge.", "Go to the counter.", "Cut the lettuce with the knife.",
       "Put the knife down and pick up a slice.", "Chill the slice in the fridge.", "Go to the garbage can.",
       "Drop the slice into the garbage can."}};
  return s;
}

const film::statistical_parser& parser() {
  static const film::statistical_parser p = film::statistical_parser::load(model_path());
  return p;
}

void bm_parse_sentence(benchmark::State& state) {
  const auto& p = parser();
  film::parser_workspace ws;
  std::size_t i = 0;
  for (auto _ : state) {
    auto r = p.parse(sentences()[i++ % sentences().size()], ws);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(bm_parse_sentence);

void bm_parse_with_steps(benchmark::State& state) {
  const auto& p = parser();
  film::parser_workspace ws;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % sentences().size();
    auto r = p.parse(sentences()[k], steps()[k], ws);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(bm_parse_with_steps);

void bm_field_scores_only(benchmark::State& state) {
  const auto& p = parser();
  film::parser_workspace ws;
  std::size_t i = 0;
  for (auto _ : state) {
    p.field_log_probabilities(sentences()[i++ % sentences().size()], ws);
    benchmark::DoNotOptimize(ws.scores.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(bm_field_scores_only);

void bm_expand(benchmark::State& state) {
  film::parsed_instruction x;
  x.type = film::task_type::pick_heat_then_place_in_recep;
  x.object_target = film::alfred_class("Apple");
  x.parent_target = film::alfred_class("Fridge");
  x.object_sliced = true;
  for (auto _ : state) {
    auto l = film::expand(x);
    benchmark::DoNotOptimize(l.data());
  }
}
BENCHMARK(bm_expand);

void bm_load_model(benchmark::State& state) {
  for (auto _ : state) {
    auto p = film::statistical_parser::load(model_path());
    benchmark::DoNotOptimize(p.feature_count());
  }
}
BENCHMARK(bm_load_model)->Unit(benchmark::kMillisecond);

}  // namespace
