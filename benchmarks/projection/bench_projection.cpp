// Projector benchmarks (FILM_SPEC §1): the full per-frame update (point cloud + binning +
// registration + max merge) at frames 150², 300², 600², with 8, 32 and 128 categories, at yaw 0 and
// 30° (and FILM's benchmark pose 6.37 m, 5.79 m, 37°). Scene: a floor and a wall 3 m ahead seen at
// horizon 30°, a third of the pixels labelled (blocks of categories). Run from a Release build.
#include <film/projection/voxel_projector.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace {

struct scene {
  std::size_t n;
  std::vector<float> depth;
  std::vector<std::int32_t> labels;
  film::depth_frame frame;
  scene(std::size_t size, std::size_t K) : n(size), depth(size * size), labels(size * size, -1) {
    const auto cam = film::pinhole_camera::from_hfov(size, size, 60.0);
    const film::camera_tilt tilt(30.0, 1.55);
    for (std::size_t r = 0; r < size; ++r) {
      const double zr = (cam.cy_px - static_cast<double>(r)) / cam.fy_px;
      const double fwd = tilt.cos_a - tilt.sin_a * zr, up = tilt.sin_a + tilt.cos_a * zr;
      const double wall = 3.0 / fwd;
      const double floor = up < 0 ? -1.55 / up : 1e9;
      for (std::size_t c = 0; c < size; ++c) {
        depth[r * size + c] = static_cast<float>(std::min(wall, floor));
        if (r % 90 < 30) labels[r * size + c] = static_cast<std::int32_t>((c * 16 / size + r / 90) % K);
      }
    }
    frame.depth = film::make_view(static_cast<const float*>(depth.data()), size, size);
    frame.labels = film::make_view(static_cast<const std::int32_t*>(labels.data()), size, size);
    frame.camera = cam;
    frame.horizon_deg = 30.0;
  }
};

void bm_project(benchmark::State& state) {
  const auto size = static_cast<std::size_t>(state.range(0));
  const auto K = static_cast<std::size_t>(state.range(1));
  const double yaw = static_cast<double>(state.range(2));
  const scene s(size, K);
  std::vector<film::class_id> cats(K);
  for (std::size_t k = 0; k < K; ++k) cats[k] = static_cast<film::class_id>(k);
  film::semantic_map map(film::grid_geometry{}, cats);
  film::projection_workspace ws;
  const film::voxel_projector proj;
  const film::pose2 pose = yaw == 37 ? film::pose2{6.37, 5.79, 37.0} : film::pose2{6.0, 6.0, yaw};
  std::size_t used = 0;
  for (auto _ : state) {
    const auto st = proj.project(s.frame, pose, map, ws);
    used = st.points_used;
    benchmark::DoNotOptimize(map.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(size * size));
  state.counters["points_used"] = static_cast<double>(used);
  state.counters["ns_per_point"] = benchmark::Counter(static_cast<double>(size * size),
                                                      benchmark::Counter::kIsIterationInvariantRate |
                                                          benchmark::Counter::kInvert);
}

void bm_project_egocentric(benchmark::State& state) {
  const auto size = static_cast<std::size_t>(state.range(0));
  const auto K = static_cast<std::size_t>(state.range(1));
  const scene s(size, K);
  std::vector<float> out((2 + K) * 100 * 100);
  film::projection_workspace ws;
  const film::voxel_projector proj;
  for (auto _ : state) {
    benchmark::DoNotOptimize(proj.project_egocentric(s.frame, 0.05, film::make_view(out.data(), 2 + K, 100, 100), ws));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(size * size));
}

}  // namespace

BENCHMARK(bm_project)
    ->ArgNames({"frame", "K", "yaw"})
    ->ArgsProduct({{150, 300, 600}, {8, 32, 128}, {0, 30}})
    ->Args({150, 30, 37})
    ->Args({300, 30, 37})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(bm_project_egocentric)->ArgNames({"frame", "K"})->Args({150, 30})->Args({300, 30})->Unit(benchmark::kMicrosecond);
