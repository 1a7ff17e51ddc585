// Morphology benchmarks on FILM's 240² map and a 960² map: dilation by FILM's 4×4 square (§2.2),
// disk(4) (§1.11), the cross of degree 10 (§2.4), 8-connected labelling; the naive offset-list
// dilation of tests/map/reference_morphology.hpp side by side. Run from a Release build.
#include <film/map/morphology.hpp>

#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <vector>

#include "../../tests/map/reference_morphology.hpp"

namespace {

namespace ref = film::testing::reference;

/// A room-like mask: about 4 % of the cells on (4.1 % at 240² and 960²), in short wall segments.
ref::mask make_mask(std::size_t n) {
  ref::mask m(n, n);
  std::mt19937_64 g(7);
  for (std::size_t k = 0; k < n * n / 300; ++k) {
    const std::size_t r = g() % n, c = g() % n, len = 3 + g() % 20;
    const bool horiz = g() % 2 == 0;
    for (std::size_t i = 0; i < len; ++i) {
      const std::size_t rr = horiz ? r : (r + i) % n, cc = horiz ? (c + i) % n : c;
      m.at(rr, cc) = 1;
    }
  }
  return m;
}

enum op { square4, disk4, cross10, label };

void bm_morphology(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto which = static_cast<op>(state.range(1));
  const ref::mask in = make_mask(n);
  ref::mask out(n, n);
  std::vector<std::int32_t> labels(n * n);
  std::vector<film::component> comps;
  film::morphology_workspace ws;
  const film::const_mask_view iv = film::make_view(in.v.data(), n, n);
  const film::mask_view ov = film::make_view(out.v.data(), n, n);
  for (auto _ : state) {
    switch (which) {
      case square4: film::dilate_square(iv, ov, 4, ws); break;
      case disk4: film::dilate_disk(iv, ov, 4, ws); break;
      case cross10: film::dilate_cross(iv, ov, 10, ws); break;
      case label: benchmark::DoNotOptimize(film::label_components(iv, film::make_view(labels.data(), n, n), comps, ws)); break;
    }
    benchmark::DoNotOptimize(out.v.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n * n));
}

void bm_naive_dilation(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const ref::mask in = make_mask(n);
  const auto offsets = state.range(1) == 0 ? ref::square_offsets(4) : ref::disk_offsets(4);
  for (auto _ : state) benchmark::DoNotOptimize(ref::dilate_offsets(in, offsets).v.data());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n * n));
}

}  // namespace

// op: 0 square(4), 1 disk(4), 2 cross(10), 3 label
BENCHMARK(bm_morphology)->ArgNames({"n", "op"})->ArgsProduct({{240, 960}, {0, 1, 2, 3}})->Unit(benchmark::kMicrosecond);
// 0 square(4), 1 disk(4)
BENCHMARK(bm_naive_dilation)->ArgNames({"n", "elem"})->ArgsProduct({{240, 960}, {0, 1}})->Unit(benchmark::kMicrosecond);
