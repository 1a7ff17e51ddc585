// colour_segmenter (film_eval --perception rgb): labelling one film::sim frame from its RGB alone,
// and building the look-up table (once per process for the default options; the second benchmark
// uses other options so that every iteration builds one).
#include <film/agent/colour_segmenter.hpp>
#include <film/sim/generator.hpp>
#include <film/sim/simulator.hpp>

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

namespace {

// A 300×300 frame of a procedural kitchen, looking 15° down (as the agent does at its start).
film::observation frame() {
  const auto ep = film::sim::generate_episode(21);
  film::sim::simulator env(ep.start);
  return env.step(film::action::look_down(15)).obs;
}

void bm_colour_segment(benchmark::State& state) {
  const film::observation o = frame();
  film::colour_segmenter seg;
  const std::size_t n = o.height_px * o.width_px;
  std::vector<std::int32_t> labels(n), ids(n);
  const film::segmentation_out out{film::make_view(labels.data(), o.height_px, o.width_px),
                                   film::make_view(ids.data(), o.height_px, o.width_px)};
  for (auto _ : state) {
    seg.segment(o, out);
    benchmark::DoNotOptimize(labels.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(bm_colour_segment)->Unit(benchmark::kMillisecond);

void bm_colour_table(benchmark::State& state) {
  film::colour_segmenter_options opt;
  opt.max_distance = 0.0601;  // not the default: no shared table, each construction builds one
  for (auto _ : state) {
    film::colour_segmenter seg(opt);
    benchmark::DoNotOptimize(&seg);
  }
}
BENCHMARK(bm_colour_table)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace
