// The obviously-correct goal map (FILM_SPEC §2.4) over the whole grid: the reference of
// film::goal_map's bounding-box version (tests/planning/test_fast_paths.cpp).
#pragma once

#include <film/planning.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace film::testing {

inline std::size_t reference_goal_map(const_mask_view goal, std::size_t degree, bool found, const planning_config& cfg,
                                      mask_view out) {
  const std::size_t h = goal.shape[0], w = goal.shape[1];
  morphology_workspace ws;
  std::vector<std::uint8_t> tmp_buf(h * w, 0);
  std::vector<std::int32_t> labels(h * w, 0);
  std::vector<component> comps;
  const mask_view tmp = make_view(tmp_buf.data(), h, w);
  std::size_t count = 0;
  for (std::size_t r = 0; r < h; ++r)
    for (std::size_t c = 0; c < w; ++c) count += goal(r, c) != 0;
  if (count > 1) {
    (void)label_components(goal, make_view(labels.data(), h, w), comps, ws);
    for (const component& k : comps) {
      const auto r = static_cast<std::size_t>(std::clamp(std::lround(k.row_mean), 0L, static_cast<long>(h) - 1));
      const auto c = static_cast<std::size_t>(std::clamp(std::lround(k.col_mean), 0L, static_cast<long>(w) - 1));
      tmp(r, c) = 1;
    }
  } else {
    for (std::size_t r = 0; r < h; ++r)
      for (std::size_t c = 0; c < w; ++c) tmp(r, c) = goal(r, c) != 0;
  }
  if (degree > 0)
    dilate_cross(tmp, out, degree, ws, cfg.goal_cross_half_thickness);
  else
    for (std::size_t r = 0; r < h; ++r)
      for (std::size_t c = 0; c < w; ++c) out(r, c) = tmp(r, c);
  std::size_t n = 0;
  for (std::size_t r = 0; r < h; ++r)
    for (std::size_t c = 0; c < w; ++c) {
      if (found && goal(r, c) != 0) out(r, c) = 1;
      n += out(r, c) != 0;
    }
  return n;
}

}  // namespace film::testing
