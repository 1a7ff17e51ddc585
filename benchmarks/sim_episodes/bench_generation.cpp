// Episode generation time of the procedural generator (per room type and size) and ALFRED import
// time (when FILM_ALFRED_DATA is set).
#include <film/sim/alfred_import.hpp>
#include <film/sim/generator.hpp>

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

void bm_generate(benchmark::State& state) {
  film::sim::generator_options opt;
  opt.room = static_cast<film::sim::room_type>(state.range(0));
  opt.size = state.range(1) == 0 ? film::sim::room_size::small : film::sim::room_size::large;
  opt.task = opt.room == film::sim::room_type::kitchen ? film::task_type::pick_heat_then_place_in_recep
                                                         : film::task_type::pick_and_place_simple;
  // verify:1 (the default) replays each candidate's oracle plan in the simulator; verify:0 times
  // the layout, task and plan alone.
  opt.verify_with_simulator = state.range(2) != 0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    auto ep = film::sim::generate_episode(seed++, opt);
    benchmark::DoNotOptimize(ep.start.objects.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(bm_generate)
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1}, {1, 0}})
    ->ArgNames({"room", "large", "verify"})
    ->Unit(benchmark::kMillisecond);

void bm_import(benchmark::State& state) {
  const char* root = std::getenv("FILM_ALFRED_DATA");
  if (root == nullptr) {
    state.SkipWithError("FILM_ALFRED_DATA not set");
    return;
  }
  namespace fs = std::filesystem;
  fs::path traj;
  for (const auto& task : fs::directory_iterator(fs::path(root) / "json_2.1.0" / "valid_seen")) {
    for (const auto& trial : fs::directory_iterator(task.path())) traj = trial.path() / "traj_data.json";
    break;
  }
  for (auto _ : state) {
    auto ep = film::sim::import_alfred(traj, fs::path(root) / "layouts");
    benchmark::DoNotOptimize(ep.start.objects.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(bm_import)->Unit(benchmark::kMillisecond);

}  // namespace
