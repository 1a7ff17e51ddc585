// Tests of film/subtask/behaviours.hpp: mask statistics, visibility and centring (FILM_SPEC §5.2),
// side-step direction (§5.1 c), frame-change success and the put mask (§5.6, §5.8) against a
// breadth-first reference on random frames.
#include <film/subtask/behaviours.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "reference_frame_change.hpp"
#include "support/data.hpp"
#include "support/film_catch.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

namespace {

struct frame_pair {
  int rows, cols;
  std::vector<std::uint8_t> a, b;
  [[nodiscard]] film::rgb_view va() const { return film::make_view(a.data(), rows, cols, 3); }
  [[nodiscard]] film::rgb_view vb() const { return film::make_view(b.data(), rows, cols, 3); }
};

// Random frames whose differences come in blobs of random size, so components of every size occur.
frame_pair random_frames(std::mt19937& g, int rows, int cols) {
  frame_pair f{rows, cols, {}, {}};
  const auto n = static_cast<std::size_t>(rows * cols * 3);
  f.a.resize(n);
  std::uniform_int_distribution<int> byte(0, 255);
  for (auto& v : f.a) v = static_cast<std::uint8_t>(byte(g));
  f.b = f.a;
  std::uniform_int_distribution<int> blobs(0, 12), rr(0, rows - 1), cc(0, cols - 1), ext(0, 14), ch(0, 2);
  const int nb = blobs(g);
  for (int k = 0; k < nb; ++k) {
    const int r0 = rr(g), c0 = cc(g), h = ext(g), w = ext(g);
    for (int r = r0; r < std::min(rows, r0 + h); ++r)
      for (int c = c0; c < std::min(cols, c0 + w); ++c) {
        if (byte(g) < 40) continue;  // holes, so blobs split and touch diagonally
        const auto i = static_cast<std::size_t>((r * cols + c) * 3 + ch(g));
        f.b[i] = static_cast<std::uint8_t>(f.b[i] ^ 0x5a);
      }
  }
  // A few isolated single-pixel changes.
  for (int k = 0; k < 5; ++k) {
    const auto i = static_cast<std::size_t>((rr(g) * cols + cc(g)) * 3);
    f.b[i] = static_cast<std::uint8_t>(f.b[i] + 1);
  }
  return f;
}

}  // namespace

TEST_CASE("compute_mask_stats: pixel count, mean column and row, and minimum depth over the mask", "[subtask]") {
  std::vector<std::uint8_t> m(4 * 5, 0);
  std::vector<float> d(4 * 5, 9.0f);
  m[0 * 5 + 1] = 1;  // col 1, depth 2.0
  m[2 * 5 + 4] = 7;  // col 4, depth 0.75
  m[3 * 5 + 4] = 1;  // col 4, depth NaN (ignored)
  d[0 * 5 + 1] = 2.0f;
  d[2 * 5 + 4] = 0.75f;
  d[3 * 5 + 4] = std::numeric_limits<float>::quiet_NaN();
  d[1 * 5 + 1] = 0.1f;  // outside the mask
  const auto s = film::compute_mask_stats(film::make_view(static_cast<const std::uint8_t*>(m.data()), 4, 5),
                                          film::make_view(static_cast<const float*>(d.data()), 4, 5));
  CHECK(s.pixel_count == 3);
  CHECK_THAT(s.mean_col_px, WithinAbs(3.0, 1e-12));
  CHECK_THAT(s.mean_row_px, WithinAbs((0.0 + 2.0 + 3.0) / 3.0, 1e-12));
  CHECK_THAT(s.min_depth_m, WithinAbs(0.75, 1e-6));

  const auto no_depth = film::compute_mask_stats(film::make_view(static_cast<const std::uint8_t*>(m.data()), 4, 5));
  CHECK(std::isinf(no_depth.min_depth_m));
  CHECK_FALSE(film::is_visible(no_depth));

  std::vector<float> bad(3 * 5, 1.0f);
  CHECK_THROWS_WITH(film::compute_mask_stats(film::make_view(static_cast<const std::uint8_t*>(m.data()), 4, 5),
                                             film::make_view(static_cast<const float*>(bad.data()), 3, 5)),
                    Contains("film::compute_mask_stats(): depth shape 3x5"));
}

TEST_CASE("is_visible and is_centred: FILM's 1.5 m and 65..235 px rules, boundaries included", "[subtask]") {
  film::mask_stats s{10, 150.0, 1.5};
  CHECK(film::is_visible(s));
  s.min_depth_m = 1.5000001;
  CHECK_FALSE(film::is_visible(s));
  s.min_depth_m = 0.2;
  s.pixel_count = 0;
  CHECK_FALSE(film::is_visible(s));  // no mask, not visible
  CHECK_FALSE(film::is_centred(s));
  s.pixel_count = 1;
  s.mean_col_px = 65.0;
  CHECK(film::is_centred(s));
  s.mean_col_px = 64.99;
  CHECK_FALSE(film::is_centred(s));
  s.mean_col_px = 235.0;
  CHECK(film::is_centred(s));
  s.mean_col_px = 235.01;
  CHECK_FALSE(film::is_centred(s));
}

TEST_CASE("side_step_toward: left at <= 100 px, right above 200 px, none in between or without a mask", "[subtask]") {
  film::mask_stats s{5, 100.0, 1.0};
  CHECK(film::side_step_toward(s) == film::side::left);
  s.mean_col_px = 100.5;
  CHECK(film::side_step_toward(s) == film::side::none);
  s.mean_col_px = 200.0;
  CHECK(film::side_step_toward(s) == film::side::none);
  s.mean_col_px = 200.5;
  CHECK(film::side_step_toward(s) == film::side::right);
  s.pixel_count = 0;
  s.mean_col_px = 10.0;
  CHECK(film::side_step_toward(s) == film::side::none);
}

TEST_CASE("frame_change_success: the largest 8-connected changed component must exceed 100 px", "[subtask]") {
  const int rows = 30, cols = 40;
  std::vector<std::uint8_t> a(static_cast<std::size_t>(rows * cols * 3), 10), b = a;
  film::frame_change_workspace ws;
  auto va = film::make_view(static_cast<const std::uint8_t*>(a.data()), rows, cols, 3);
  auto vb = film::make_view(static_cast<const std::uint8_t*>(b.data()), rows, cols, 3);
  CHECK(film::largest_changed_component_px(va, vb, ws) == 0);
  CHECK_FALSE(film::frame_change_success(va, vb, ws));
  // A 10x10 block: exactly 100 px, not > 100.
  for (int r = 0; r < 10; ++r)
    for (int c = 0; c < 10; ++c) b[static_cast<std::size_t>((r * cols + c) * 3 + 2)] = 11;
  CHECK(film::largest_changed_component_px(va, vb, ws) == 100);
  CHECK_FALSE(film::frame_change_success(va, vb, ws));
  // One pixel touching the block diagonally joins it (8-connectivity).
  b[static_cast<std::size_t>((10 * cols + 10) * 3)] = 0;
  CHECK(film::largest_changed_component_px(va, vb, ws) == 101);
  CHECK(film::frame_change_success(va, vb, ws));
  // A separate 60-px blob elsewhere does not add up.
  for (int r = 20; r < 26; ++r)
    for (int c = 20; c < 30; ++c) b[static_cast<std::size_t>((r * cols + c) * 3 + 1)] = 99;
  CHECK(film::largest_changed_component_px(va, vb, ws) == 101);
  CHECK(ws.component_sizes().size() == 3);
  CHECK(ws.component_sizes()[0] == static_cast<std::size_t>(rows * cols - 161));

  std::vector<std::uint8_t> small(static_cast<std::size_t>(rows * (cols - 1) * 3), 0);
  CHECK_THROWS_WITH(film::frame_change_success(va, film::make_view(static_cast<const std::uint8_t*>(small.data()), rows, cols - 1, 3), ws),
                    Contains("frame shapes differ"));
}

TEST_CASE("label_changed_pixels: matches the breadth-first reference on random frames", "[subtask]") {
  const auto seed = film::testing::test_seed(20261214);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  film::frame_change_workspace ws;
  std::uniform_int_distribution<int> dim(1, 48);
  for (int trial = 0; trial < 60; ++trial) {
    const int rows = dim(g), cols = dim(g);
    INFO("trial " << trial << " frame " << rows << "x" << cols);
    const frame_pair f = random_frames(g, rows, cols);
    const auto ref = film::testing::reference::label_changes(f.a, f.b, rows, cols);
    std::vector<std::size_t> visited;
    const std::size_t n = film::label_changed_pixels(f.va(), f.vb(), ws, [&](std::size_t lab, std::size_t size) {
      CHECK(lab == visited.size() + 1);
      visited.push_back(size);
    });
    REQUIRE(n + 1 == ref.sizes.size());
    REQUIRE(ws.component_sizes() == ref.sizes);
    for (std::size_t i = 0; i < ref.labels.size(); ++i) REQUIRE(ws.labels()[i] == ref.labels[i]);
    CHECK(film::largest_changed_component_px(f.va(), f.vb(), ws) == film::testing::reference::largest_changed(ref));

    // Put mask: smallest > 100 px component, background included.
    std::vector<std::uint8_t> out(static_cast<std::size_t>(rows * cols), 7);
    const std::size_t thr = static_cast<std::size_t>(trial % 3 == 0 ? 100 : trial % 3 == 1 ? 5 : 0);
    const std::size_t px = film::put_mask_from_frames(f.va(), f.vb(), film::make_view(out.data(), rows, cols), ws, thr);
    const int best = film::testing::reference::put_component(ref, thr);
    CHECK(px == (best < 0 ? 0 : ref.sizes[static_cast<std::size_t>(best)]));
    for (std::size_t i = 0; i < out.size(); ++i) REQUIRE(out[i] == (best >= 0 && ref.labels[i] == best ? 1 : 0));
  }
}

TEST_CASE("label_changed_pixels: strided (non-contiguous) views give the same result", "[subtask]") {
  const auto seed = film::testing::test_seed(77);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  const int rows = 25, cols = 31;
  const frame_pair f = random_frames(g, rows, cols);
  // Same frames embedded in wider buffers (row stride 3·(cols+4)).
  const int wide = cols + 4;
  std::vector<std::uint8_t> a(static_cast<std::size_t>(rows * wide * 3), 0), b = a;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols * 3; ++c) {
      a[static_cast<std::size_t>(r * wide * 3 + c)] = f.a[static_cast<std::size_t>(r * cols * 3 + c)];
      b[static_cast<std::size_t>(r * wide * 3 + c)] = f.b[static_cast<std::size_t>(r * cols * 3 + c)];
    }
  film::rgb_view va = film::make_view(static_cast<const std::uint8_t*>(a.data()), rows, wide, 3);
  film::rgb_view vb = film::make_view(static_cast<const std::uint8_t*>(b.data()), rows, wide, 3);
  va.shape[1] = vb.shape[1] = static_cast<std::size_t>(cols);
  REQUIRE_FALSE(va.is_contiguous());
  film::frame_change_workspace ws;
  film::label_changed_pixels(va, vb, ws, [](std::size_t, std::size_t) {});
  const auto ref = film::testing::reference::label_changes(f.a, f.b, rows, cols);
  CHECK(ws.component_sizes() == ref.sizes);
}

TEST_CASE("min_capsule_distance: distances to the agent's vertical axis, by hand", "[subtask]") {
  const auto cam = film::pinhole_camera::from_hfov(3, 3, 90.0);  // f = 1.5 px, centre pixel (1, 1)
  std::vector<std::uint8_t> m(9, 0);
  std::vector<float> d(9, std::numeric_limits<float>::quiet_NaN());
  const auto mask = film::make_view(static_cast<const std::uint8_t*>(m.data()), std::size_t{3}, std::size_t{3});
  const auto depth = film::make_view(static_cast<const float*>(d.data()), std::size_t{3}, std::size_t{3});
  CHECK(std::isinf(film::min_capsule_distance(mask, depth, cam, 45.0, 1.55)));  // empty mask
  m[4] = 1;  // the centre pixel: the point lies on the optical axis at its depth
  d[4] = 1.2f;
  CHECK_THAT(film::min_capsule_distance(mask, depth, cam, 0.0, 1.55), WithinAbs(1.2, 1e-6));  // level: horizontal
  CHECK_THAT(film::min_capsule_distance(mask, depth, cam, 45.0, 1.55), WithinAbs(1.2 * std::sqrt(0.5), 1e-6));
  CHECK_THAT(film::min_capsule_distance(mask, depth, cam, 90.0, 1.55), WithinAbs(0.0, 1e-6));  // straight down, above the floor
  d[4] = 2.0f;  // straight down 2 m from a camera at 1.55 m: 0.45 m below the floor
  CHECK_THAT(film::min_capsule_distance(mask, depth, cam, 90.0, 1.55), WithinAbs(0.45, 1e-6));
  d[4] = 1.0f;  // looking 30 degrees up: 0.5 m above the camera, 0.866 m ahead
  CHECK_THAT(film::min_capsule_distance(mask, depth, cam, -30.0, 1.55), WithinAbs(1.0, 1e-6));
  m[4] = 0;
  m[5] = 1;  // row 1, column 2: one focal length / 1.5 to the right at depth 1 (level camera)
  d[5] = 1.0f;
  CHECK_THAT(film::min_capsule_distance(mask, depth, cam, 0.0, 1.55), WithinAbs(std::sqrt(1.0 + 1.0 / 2.25), 1e-6));
  m[3] = 1;  // a NaN depth is ignored
  CHECK_THAT(film::min_capsule_distance(mask, depth, cam, 0.0, 1.55), WithinAbs(std::sqrt(1.0 + 1.0 / 2.25), 1e-6));
  const std::vector<float> wrong(4, 1.0f);
  CHECK_THROWS_AS(film::min_capsule_distance(mask, film::make_view(wrong.data(), std::size_t{2}, std::size_t{2}), cam, 0.0, 1.55),
                  std::invalid_argument);
}
