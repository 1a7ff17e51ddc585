/// @file
/// Depth image → point cloud in FILM's level agent frame (FILM_SPEC §1.2–1.3): pinhole back-projection,
/// camera tilt (horizon, looking down positive) and camera height. The projector fuses these steps
/// into its binning loop; this header exposes them for users who want the points themselves.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <film/config.hpp>
#include <film/core/camera.hpp>
#include <film/core/errors.hpp>
#include <film/core/grid_geometry.hpp>
#include <film/core/strided_view.hpp>

FILM_BEGIN_NAMESPACE

/// A point cloud as structure of arrays, level agent frame, metres. Reuse one object across frames:
/// `make_point_cloud` only allocates when a frame has more points than any before.
struct point_cloud {
  std::vector<float> x_m;        ///< right of the camera
  std::vector<float> y_m;        ///< forward along the floor
  std::vector<float> z_m;        ///< height above the floor
  std::vector<std::int32_t> row; ///< source pixel row
  std::vector<std::int32_t> col; ///< source pixel column
  std::size_t size = 0;          ///< number of valid points (the vectors may be longer)
  std::size_t dropped = 0;       ///< pixels skipped for NaN, ±inf, zero or negative depth
};

/// Back-projects every `step`-th pixel (rows and columns `offset`, `offset + step`, …) of `depth` with
/// the intrinsics `camera` of the *full* image, tilts and lifts the points (FILM_SPEC §1.3).
/// FILM maps 300² frames with step 2, offset 1 (§1.2). Pixels with NaN, ±inf or non-positive depth
/// are skipped and counted in `out.dropped`.
/// @param depth (H, W) planar depth, metres. @param camera intrinsics with width W, height H.
/// @throws std::invalid_argument when the camera does not match the image or step/offset are invalid.
inline void make_point_cloud(const_depth_view depth, const pinhole_camera& camera, const camera_tilt& tilt,
                             point_cloud& out, std::size_t step = 1, std::size_t offset = 0) {
  detail::require(camera.height_px == depth.shape[0] && camera.width_px == depth.shape[1],
                  "film::make_point_cloud(): camera is ", camera.height_px, "x", camera.width_px,
                  " but depth is ", depth.shape[0], "x", depth.shape[1]);
  detail::require(step > 0 && offset < step, "film::make_point_cloud(): step ", step, " offset ", offset,
                  ", expected step > 0 and offset < step");
  const std::size_t h = depth.shape[0] > offset ? (depth.shape[0] - offset + step - 1) / step : 0;
  const std::size_t w = depth.shape[1] > offset ? (depth.shape[1] - offset + step - 1) / step : 0;
  if (out.x_m.size() < h * w) {
    out.x_m.resize(h * w);
    out.y_m.resize(h * w);
    out.z_m.resize(h * w);
    out.row.resize(h * w);
    out.col.resize(h * w);
  }
  out.size = 0;
  out.dropped = 0;
  for (std::size_t i = 0; i < h; ++i) {
    const std::size_t r = offset + i * step;
    for (std::size_t j = 0; j < w; ++j) {
      const std::size_t c = offset + j * step;
      const double d = depth(r, c);
      if (!(d > 0.0) || !std::isfinite(d)) {
        ++out.dropped;
        continue;
      }
      const camera_point p = tilt.apply(camera.back_project(static_cast<double>(r), static_cast<double>(c), d));
      out.x_m[out.size] = static_cast<float>(p.x_m);
      out.y_m[out.size] = static_cast<float>(p.y_m);
      out.z_m[out.size] = static_cast<float>(p.z_m);
      out.row[out.size] = static_cast<std::int32_t>(r);
      out.col[out.size] = static_cast<std::int32_t>(c);
      ++out.size;
    }
  }
}

FILM_END_NAMESPACE
