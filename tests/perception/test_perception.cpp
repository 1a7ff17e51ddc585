#include <film/perception/degraded.hpp>
#include <film/perception/ground_truth.hpp>
#include <film/testing/conformance.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "support/data.hpp"
#include "support/film_catch.hpp"

namespace {

// A frame of `tiles` square instances of side `tile` px each, at constant depth `depth_m`.
film::observation tiled_frame(std::size_t h, std::size_t w, std::size_t tile, float depth_m) {
  film::observation o;
  o.height_px = h;
  o.width_px = w;
  o.rgb.assign(h * w * 3, 0);
  o.depth_m.assign(h * w, depth_m);
  o.instance_ids.assign(h * w, -1);
  const std::size_t per_row = w / tile;
  for (std::size_t r = 0; r < (h / tile) * tile; ++r)
    for (std::size_t c = 0; c < per_row * tile; ++c) o.instance_ids[r * w + c] = static_cast<std::int32_t>((r / tile) * per_row + c / tile);
  const auto n = (h / tile) * per_row;
  const auto small = film::film_small_objects();
  for (std::size_t k = 0; k < n; ++k) o.instance_classes.push_back(small[k % small.size()]);
  return o;
}

struct buffers {
  std::vector<float> depth;
  std::vector<std::int32_t> labels, instances;
  explicit buffers(const film::observation& o)
      : depth(o.height_px * o.width_px), labels(o.height_px * o.width_px), instances(o.height_px * o.width_px) {}
  film::depth_view d(const film::observation& o) { return film::make_view(depth.data(), o.height_px, o.width_px); }
  film::segmentation_out s(const film::observation& o) {
    return {film::make_view(labels.data(), o.height_px, o.width_px), film::make_view(instances.data(), o.height_px, o.width_px)};
  }
};

film::degraded_perception_config all_off() {
  film::degraded_perception_config c;
  c.depth_noise_base_m = c.depth_noise_per_m = 0.0;
  c.depth_dropout = c.miss_probability = c.small_miss_probability = c.far_miss_probability = c.confusion_probability = 0.0;
  c.erosion_px = 0;
  return c;
}

}  // namespace

TEST_CASE("ground_truth_perception: copies depth and maps instances to their classes", "[perception]") {
  auto o = tiled_frame(20, 30, 10, 1.5f);
  o.instance_ids[0] = -1;
  buffers b(o);
  film::ground_truth_perception gt;
  gt.estimate_depth(o, b.d(o));
  gt.segment(o, b.s(o));
  CHECK(b.depth == o.depth_m);
  CHECK(b.instances == o.instance_ids);
  CHECK(b.labels[0] == -1);
  CHECK(b.labels[5] == o.instance_classes[0]);
  CHECK(b.labels[25 * 1 + 10 * 30] == o.instance_classes[3 + 2]);  // row 10, col 25: tile (1, 2)
  CHECK(film::testing::check_depth_conformance(gt, o).empty());
  CHECK(film::testing::check_segmenter_conformance(gt, o).empty());
}

TEST_CASE("ground_truth_perception: an instance without a class (wall, floor) is written as no instance", "[perception]") {
  auto o = tiled_frame(20, 30, 10, 1.5f);
  o.instance_classes[1] = -1;  // tile 1 is a wall: an instance id, but no class
  buffers b(o);
  film::ground_truth_perception gt;
  gt.segment(o, b.s(o));
  CHECK(b.labels[10] == -1);
  CHECK(b.instances[10] == -1);
  CHECK(b.instances[5] == o.instance_ids[5]);
  CHECK(film::testing::check_segmenter_conformance(gt, o).empty());
}

TEST_CASE("ground_truth_perception: missing side channels and bad shapes are specific errors", "[perception]") {
  auto o = tiled_frame(20, 30, 10, 1.5f);
  buffers b(o);
  film::ground_truth_perception gt;
  std::vector<float> small(10);
  CHECK_THROWS_WITH(gt.estimate_depth(o, film::make_view(small.data(), 2, 5)), Catch::Matchers::Contains("output is 2 x 5 but the frame is 20 x 30"));
  auto no_depth = o;
  no_depth.depth_m.clear();
  CHECK_THROWS_WITH(gt.estimate_depth(no_depth, b.d(o)), Catch::Matchers::Contains("no ground-truth depth"));
  auto bad = o;
  bad.instance_classes.resize(2);
  CHECK_THROWS_WITH(gt.segment(bad, b.s(o)), Catch::Matchers::Contains("has no class"));
}

TEST_CASE("degraded_perception: with every knob off it is the ground truth", "[perception]") {
  const auto o = tiled_frame(40, 60, 10, 2.0f);
  buffers a(o), b(o);
  film::degraded_perception deg(all_off());
  film::ground_truth_perception gt;
  deg.estimate_depth(o, a.d(o));
  deg.segment(o, a.s(o));
  gt.estimate_depth(o, b.d(o));
  gt.segment(o, b.s(o));
  CHECK(a.depth == b.depth);
  CHECK(a.labels == b.labels);
  CHECK(a.instances == b.instances);
}

TEST_CASE("degraded_perception: depth noise has sigma = base + per_m * depth", "[perception]") {
  const auto seed = film::testing::test_seed(11);
  INFO("seed " << seed);
  auto cfg = all_off();
  cfg.depth_noise_base_m = 0.01;
  cfg.depth_noise_per_m = 0.02;
  cfg.seed = seed;
  film::degraded_perception deg(cfg);
  for (float d : {1.0f, 3.0f}) {
    const auto o = tiled_frame(300, 300, 300, d);
    buffers b(o);
    deg.estimate_depth(o, b.d(o));
    double sum = 0, sq = 0;
    for (float v : b.depth) {
      sum += v;
      sq += (v - d) * (v - d);
    }
    const double n = static_cast<double>(b.depth.size());
    const double sigma = 0.01 + 0.02 * d;
    CHECK(std::abs(sum / n - d) < 5.0 * sigma / std::sqrt(n));
    CHECK(std::abs(std::sqrt(sq / n) - sigma) < 0.02 * sigma);
  }
}

TEST_CASE("degraded_perception: the noise of neighbouring pixels is uncorrelated (both Box-Muller halves are used)", "[perception]") {
  const auto seed = film::testing::test_seed(12);
  INFO("seed " << seed);
  auto cfg = all_off();
  cfg.depth_noise_base_m = 0.05;
  cfg.seed = seed;
  film::degraded_perception deg(cfg);
  const auto o = tiled_frame(300, 300, 300, 2.0f);
  buffers b(o);
  deg.estimate_depth(o, b.d(o));
  // Pixels are drawn in row-major order, so pixels 2k and 2k + 1 share one Box-Muller pair.
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i + 1 < b.depth.size(); i += 2) {
    const double x = b.depth[i] - 2.0, y = b.depth[i + 1] - 2.0;
    sxy += x * y;
    sxx += x * x;
    syy += y * y;
  }
  const double pairs = static_cast<double>(b.depth.size() / 2);
  const double corr = sxy / std::sqrt(sxx * syy);
  CHECK(std::abs(corr) < 5.0 / std::sqrt(pairs));
  CHECK(std::abs(std::sqrt(sxx / pairs) - 0.05) < 0.02 * 0.05);  // the cos half has sigma 0.05
  CHECK(std::abs(std::sqrt(syy / pairs) - 0.05) < 0.02 * 0.05);  // the sin half too
}

TEST_CASE("degraded_perception: dropout and range limit produce NaN", "[perception]") {
  auto cfg = all_off();
  cfg.depth_dropout = 0.25;
  cfg.seed = film::testing::test_seed(3);
  INFO("seed " << cfg.seed);
  film::degraded_perception deg(cfg);
  const auto o = tiled_frame(200, 200, 200, 1.0f);
  buffers b(o);
  deg.estimate_depth(o, b.d(o));
  const auto nan = std::count_if(b.depth.begin(), b.depth.end(), [](float v) { return std::isnan(v); });
  CHECK(std::abs(static_cast<double>(nan) / 40000.0 - 0.25) < 0.01);
  auto far = all_off();
  far.depth_max_m = 0.5;
  film::degraded_perception clip(far);
  clip.estimate_depth(o, b.d(o));
  CHECK(std::all_of(b.depth.begin(), b.depth.end(), [](float v) { return std::isnan(v); }));
}

TEST_CASE("degraded_perception: small and far instances are missed at the configured rates", "[perception]") {
  const auto seed = film::testing::test_seed(5);
  INFO("seed " << seed);
  auto cfg = all_off();
  cfg.miss_probability = 0.02;
  cfg.small_object_px = 150;       // 10 x 10 tiles are small
  cfg.small_miss_probability = 0.3;
  cfg.far_m = 3.0;
  cfg.far_miss_probability = 0.5;
  cfg.seed = seed;
  film::degraded_perception deg(cfg);
  for (const auto& [depth, expected] : {std::pair{2.0f, 1.0 - 0.98 * 0.7}, std::pair{4.0f, 1.0 - 0.98 * 0.7 * 0.5}}) {
    const auto o = tiled_frame(300, 300, 10, depth);  // 900 instances
    buffers b(o);
    deg.segment(o, b.s(o));
    std::vector<char> seen(900, 0);
    for (auto k : b.instances)
      if (k >= 0) seen[static_cast<std::size_t>(k)] = 1;
    const double missed = 1.0 - static_cast<double>(std::count(seen.begin(), seen.end(), 1)) / 900.0;
    CAPTURE(depth, missed, expected);
    CHECK(std::abs(missed - expected) < 0.06);  // 4 binomial standard deviations at n = 900
  }
}

TEST_CASE("degraded_perception: erosion removes a border of erosion_px, not at the image edge", "[perception]") {
  film::observation o;
  o.height_px = o.width_px = 40;
  o.rgb.assign(40 * 40 * 3, 0);
  o.depth_m.assign(40 * 40, 1.0f);
  o.instance_ids.assign(40 * 40, -1);
  o.instance_classes = {film::alfred_class("Apple"), film::alfred_class("Fridge")};
  for (std::size_t r = 10; r < 30; ++r)
    for (std::size_t c = 10; c < 30; ++c) o.instance_ids[r * 40 + c] = 0;  // 20 x 20 apple
  for (std::size_t r = 0; r < 40; ++r)
    for (std::size_t c = 0; c < 5; ++c) o.instance_ids[r * 40 + c] = 1;  // fridge on the left edge, 5 wide
  for (std::size_t e : {1u, 2u}) {
    auto cfg = all_off();
    cfg.erosion_px = e;
    film::degraded_perception deg(cfg);
    buffers b(o);
    deg.segment(o, b.s(o));
    const auto apple = std::count(b.instances.begin(), b.instances.end(), 0);
    const auto fridge = std::count(b.instances.begin(), b.instances.end(), 1);
    CHECK(apple == static_cast<long>((20 - 2 * e) * (20 - 2 * e)));
    CHECK(fridge == static_cast<long>(40 * (5 - e)));  // eroded only on its right side (next to background)
    for (std::size_t i = 0; i < b.labels.size(); ++i) REQUIRE((b.labels[i] == -1) == (b.instances[i] == -1));
  }
}

TEST_CASE("degraded_perception: confusions stay within the detector's group and are seeded", "[perception]") {
  auto cfg = all_off();
  cfg.confusion_probability = 1.0;
  cfg.seed = film::testing::test_seed(9);
  INFO("seed " << cfg.seed);
  auto o = tiled_frame(100, 100, 10, 1.0f);
  film::degraded_perception a(cfg), b(cfg);
  buffers ba(o), bb(o);
  a.segment(o, ba.s(o));
  b.segment(o, bb.s(o));
  CHECK(ba.labels == bb.labels);
  const auto small = film::film_small_objects();
  for (std::size_t i = 0; i < ba.labels.size(); ++i) {
    const auto k = static_cast<std::size_t>(o.instance_ids[i]);
    REQUIRE(ba.labels[i] != o.instance_classes[k]);
    REQUIRE(std::find(small.begin(), small.end(), ba.labels[i]) != small.end());
  }
  cfg.seed += 1;
  film::degraded_perception c(cfg);
  buffers bc(o);
  c.segment(o, bc.s(o));
  CHECK(bc.labels != ba.labels);
  CHECK(film::testing::check_segmenter_conformance(c, o).empty());
}

TEST_CASE("degraded_perception: bad knobs are rejected with their name", "[perception]") {
  film::degraded_perception_config c;
  c.miss_probability = 1.5;
  CHECK_THROWS_WITH(film::degraded_perception(c), Catch::Matchers::Contains("miss_probability must be in [0, 1], got 1.5"));
}
