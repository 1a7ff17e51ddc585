/// @file
/// The pinhole camera model of FILM's mapper (FILM_SPEC §1.3).
#pragma once

#include <cmath>
#include <cstddef>

#include <film/config.hpp>
#include <film/core/errors.hpp>
#include <film/core/grid_geometry.hpp>

FILM_BEGIN_NAMESPACE

/// A point in the camera frame of FILM's mapper, metres: x to the right, y forward along the
/// optical axis, z up (FILM_SPEC §1.3; *not* the OpenCV convention).
struct camera_point {
  double x_m = 0.0;  ///< right
  double y_m = 0.0;  ///< forward (planar depth)
  double z_m = 0.0;  ///< up
};

/// Pinhole intrinsics, pixels. Square pixels are not required. Row 0 is the top of the image.
struct pinhole_camera {
  std::size_t width_px = 0;   ///< image width W
  std::size_t height_px = 0;  ///< image height H
  double fx_px = 0.0;         ///< horizontal focal length
  double fy_px = 0.0;         ///< vertical focal length
  double cx_px = 0.0;         ///< principal point column
  double cy_px = 0.0;         ///< principal point row

  /// FILM's camera: `f = (W/2) / tan(hfov/2)` for both axes, principal point at
  /// ((W−1)/2, (H−1)/2). For W = H = 150, hfov = 60° this gives f = 129.9038 px, c = 74.5 px.
  /// @param width_px W > 0, @param height_px H > 0, @param hfov_deg horizontal field of view in
  /// degrees, in (0, 180). @throws std::invalid_argument for values out of range.
  [[nodiscard]] static pinhole_camera from_hfov(std::size_t width_px, std::size_t height_px, double hfov_deg) {
    detail::require(width_px > 0 && height_px > 0,
                    "film::pinhole_camera::from_hfov(): image size must be > 0, got ", width_px, " x ", height_px);
    detail::require(std::isfinite(hfov_deg) && hfov_deg > 0.0 && hfov_deg < 180.0,
                    "film::pinhole_camera::from_hfov(): hfov_deg must be in (0, 180), got ", hfov_deg);
    const double f = (static_cast<double>(width_px) / 2.0) / std::tan(deg_to_rad(hfov_deg) / 2.0);
    return {width_px, height_px, f, f, (static_cast<double>(width_px) - 1.0) / 2.0,
            (static_cast<double>(height_px) - 1.0) / 2.0};
  }

  /// The exact camera of the image made by keeping every `step`-th pixel starting at `offset`
  /// in both axes (FILM keeps pixels 1, 3, …, 299 of a 300² frame: step 2, offset 1, FILM_SPEC §1.2).
  /// Note FILM itself uses `from_hfov(150, 150, 60)` for that image, whose principal point differs
  /// by a quarter pixel from the exact one returned here.
  /// @throws std::invalid_argument when step is 0 or offset >= step.
  [[nodiscard]] pinhole_camera strided(std::size_t step, std::size_t offset) const {
    detail::require(step > 0 && offset < step, "film::pinhole_camera::strided(): need step > 0 and offset < step, got step ",
                    step, ", offset ", offset);
    const auto n = [&](std::size_t len) { return len > offset ? (len - offset + step - 1) / step : 0; };
    const double s = static_cast<double>(step);
    const double o = static_cast<double>(offset);
    return {n(width_px), n(height_px), fx_px / s, fy_px / s, (cx_px - o) / s, (cy_px - o) / s};
  }

  /// Back-projects pixel (row, col) with planar depth `depth_m` into the camera frame:
  /// `x = (col − cx)·d/fx`, `y = d`, `z = (cy − row)·d/fy` (FILM_SPEC §1.3).
  [[nodiscard]] camera_point back_project(double row, double col, double depth_m) const noexcept {
    return {(col - cx_px) * depth_m / fx_px, depth_m, (cy_px - row) * depth_m / fy_px};
  }

  /// Horizontal field of view in degrees implied by fx and the width.
  [[nodiscard]] double hfov_deg() const noexcept {
    return rad_to_deg(2.0 * std::atan((static_cast<double>(width_px) / 2.0) / fx_px));
  }

  friend bool operator==(const pinhole_camera&, const pinhole_camera&) = default;
};

/// The camera tilt of FILM's mapper (FILM_SPEC §1.3): a rotation about the camera's x axis (right) by
/// a = −horizon, then a lift by the camera height. Maps a camera-frame point (x right, y forward,
/// z up) to the *level agent frame*: x right, y forward along the floor, z up from the floor.
struct camera_tilt {
  double cos_a = 1.0;       ///< cos(−horizon)
  double sin_a = 0.0;       ///< sin(−horizon)
  double height_m = 1.55;   ///< camera height above the floor, metres

  /// @param horizon_deg camera pitch in degrees, positive = looking down (FILM's tracked horizon).
  /// @param camera_height_m camera height above the floor in metres (FILM: 1.55).
  /// Like FILM, a tilt with |a| ≤ 0.001 rad is treated as none. @throws std::invalid_argument for
  /// non-finite arguments.
  camera_tilt(double horizon_deg, double camera_height_m) : height_m(camera_height_m) {
    detail::require(std::isfinite(horizon_deg), "film::camera_tilt::camera_tilt(): horizon_deg ", horizon_deg,
                    ", expected finite");
    detail::require(std::isfinite(camera_height_m), "film::camera_tilt::camera_tilt(): camera_height_m ",
                    camera_height_m, ", expected finite");
    const double a = deg_to_rad(-horizon_deg);
    if (std::abs(a) > 0.001) {
      cos_a = std::cos(a);
      sin_a = std::sin(a);
    }
  }
  /// Level-agent-frame point of a camera-frame point: `y' = cos a·y − sin a·z`, `z' = sin a·y + cos a·z + h`.
  [[nodiscard]] camera_point apply(const camera_point& p) const noexcept {
    return {p.x_m, cos_a * p.y_m - sin_a * p.z_m, sin_a * p.y_m + cos_a * p.z_m + height_m};
  }
};

FILM_END_NAMESPACE
