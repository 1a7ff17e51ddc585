// The stock perception backends on one film::sim frame: ground truth, and degraded_perception with
// its default knobs and with parts of it off (no depth noise, no erosion), so the page can say what
// each part of a degraded frame costs. One 300×300 frame of a procedural kitchen, 15° down (the
// colour segmenter's benchmark frame).
#include <film/perception/degraded.hpp>
#include <film/perception/ground_truth.hpp>
#include <film/sim/generator.hpp>
#include <film/sim/simulator.hpp>

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

namespace {

film::observation frame() {
  const auto ep = film::sim::generate_episode(21);
  film::sim::simulator env(ep.start);
  return env.step(film::action::look_down(15)).obs;
}

// 0 ground truth, 1 degraded (defaults), 2 degraded without depth noise, 3 degraded without erosion.
film::degraded_perception_config config(long variant) {
  film::degraded_perception_config c;
  if (variant == 2) c.depth_noise_base_m = c.depth_noise_per_m = 0.0;
  if (variant == 3) c.erosion_px = 0;
  return c;
}

// Times `call(backend)`: the ground truth for variant 0, else degraded_perception(config(variant)).
template <class Call>
void time_backend(benchmark::State& state, Call&& call) {
  film::ground_truth_perception gt;
  film::degraded_perception degraded(config(state.range(0)));
  for (auto _ : state) {
    if (state.range(0) == 0)
      call(gt);
    else
      call(degraded);
  }
}

void bm_estimate_depth(benchmark::State& state) {
  const film::observation o = frame();
  std::vector<float> depth(o.height_px * o.width_px);
  const film::depth_view out = film::make_view(depth.data(), o.height_px, o.width_px);
  time_backend(state, [&](auto& backend) {
    backend.estimate_depth(o, out);
    benchmark::DoNotOptimize(depth.data());
  });
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(depth.size()));
}
BENCHMARK(bm_estimate_depth)->ArgName("variant")->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void bm_segment(benchmark::State& state) {
  const film::observation o = frame();
  const std::size_t n = o.height_px * o.width_px;
  std::vector<std::int32_t> labels(n), ids(n);
  const film::segmentation_out out{film::make_view(labels.data(), o.height_px, o.width_px),
                                   film::make_view(ids.data(), o.height_px, o.width_px)};
  time_backend(state, [&](auto& backend) {
    backend.segment(o, out);
    benchmark::DoNotOptimize(labels.data());
  });
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(bm_segment)->ArgName("variant")->Args({0})->Args({1})->Args({3})->Unit(benchmark::kMillisecond);

}  // namespace
