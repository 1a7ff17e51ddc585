/// @file
/// Ground-truth perception: a DepthEstimator and a Segmenter that read the simulator's side channels
/// of a film::observation (planar depth, instance ids and the class of each instance). The "gt depth /
/// gt segmentation" rows of FILM's Table 2 use these.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include <film/concepts/check.hpp>
#include <film/config.hpp>
#include <film/core/errors.hpp>
#include <film/core/observation.hpp>

FILM_BEGIN_NAMESPACE

namespace detail {
inline void require_same_shape(const observation& obs, std::size_t rows, std::size_t cols, const char* who) {
  require(rows == obs.height_px && cols == obs.width_px, who, ": output is ", rows, " x ", cols,
          " but the frame is ", obs.height_px, " x ", obs.width_px);
}
}  // namespace detail

/// Perception that returns the simulator's ground truth unchanged. Stateless; safe to share.
struct ground_truth_perception {
  /// Copies `obs.depth_m` (metres, planar) into `out`.
  /// @throws std::invalid_argument when the observation carries no ground-truth depth or `out`'s
  /// shape is not the frame's.
  void estimate_depth(const observation& obs, depth_view out) const {
    detail::require_same_shape(obs, out.shape[0], out.shape[1], "film::ground_truth_perception::estimate_depth()");
    detail::require(obs.has_depth(), "film::ground_truth_perception::estimate_depth(): the observation has no "
                                     "ground-truth depth (depth_m is empty); use a DepthEstimator that works from RGB");
    const auto in = obs.depth_image();
    for (std::size_t r = 0; r < out.shape[0]; ++r)
      for (std::size_t c = 0; c < out.shape[1]; ++c) out(r, c) = in(r, c);
  }

  /// Writes the instance ids and the class of each instance (−1 where there is none). Instances whose
  /// class is −1 (the simulator's walls and floor) are written as instance −1 too, as the Segmenter
  /// contract asks (no instance without a label).
  /// @throws std::invalid_argument when the observation carries no ground-truth instances, an instance
  /// id has no class in `obs.instance_classes`, or the output shapes are not the frame's.
  void segment(const observation& obs, segmentation_out out) const {
    detail::require_same_shape(obs, out.labels.shape[0], out.labels.shape[1], "film::ground_truth_perception::segment()");
    detail::require_same_shape(obs, out.instances.shape[0], out.instances.shape[1], "film::ground_truth_perception::segment()");
    detail::require(obs.has_instances(), "film::ground_truth_perception::segment(): the observation has no "
                                         "ground-truth instances (instance_ids is empty)");
    const auto ids = obs.instance_image();
    const std::size_t n_classes = obs.instance_classes.size();
    for (std::size_t r = 0; r < obs.height_px; ++r)
      for (std::size_t c = 0; c < obs.width_px; ++c) {
        const std::int32_t k = ids(r, c);
        if (k < 0) {
          out.labels(r, c) = -1;
          out.instances(r, c) = -1;
          continue;
        }
        if (static_cast<std::size_t>(k) >= n_classes)
          detail::raise<std::invalid_argument>("film::ground_truth_perception::segment(): instance id ", k, " at (", r,
                                               ", ", c, ") has no class (instance_classes has ", n_classes, " entries)");
        const class_id label = obs.instance_classes[static_cast<std::size_t>(k)];
        out.labels(r, c) = label;
        out.instances(r, c) = label < 0 ? -1 : k;  // walls, floor: no class, so no instance (Segmenter contract)
      }
  }
};

static_assert(check_depth_estimator<ground_truth_perception>());
static_assert(check_segmenter<ground_truth_perception>());

FILM_END_NAMESPACE
