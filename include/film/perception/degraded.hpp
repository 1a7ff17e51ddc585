/// @file
/// Degraded perception: ground truth with documented, seeded failure modes of learned perception,
/// so that ablations like FILM's Table 2 (gt vs learned depth and segmentation) can be run in the
/// simulator, and the error modes of FILM's Table 3 (objects not found, interaction failures) arise
/// for the reasons FILM reports: depth noise growing with distance, small or far objects missed,
/// label confusions, masks eroded at their borders.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

#include <film/concepts/check.hpp>
#include <film/config.hpp>
#include <film/core/errors.hpp>
#include <film/core/observation.hpp>
#include <film/core/rng.hpp>
#include <film/core/vocabulary.hpp>
#include <film/perception/ground_truth.hpp>

FILM_BEGIN_NAMESPACE

/// The knobs of degraded_perception. Defaults are moderate; set a knob to 0 to switch it off.
struct degraded_perception_config {
  // Depth.
  double depth_noise_base_m = 0.01;   ///< σ of the Gaussian depth noise at 0 m, metres
  double depth_noise_per_m = 0.02;    ///< σ grows by this many metres per metre of depth: σ = base + per_m · d
  double depth_dropout = 0.0;         ///< probability that a pixel's depth is lost (NaN)
  double depth_max_m = 10.0;          ///< depths beyond this become NaN (metres)
  // Segmentation: which instances are detected at all.
  double miss_probability = 0.02;        ///< any instance is missed with this probability
  std::size_t small_object_px = 150;     ///< an instance with fewer visible pixels is "small" …
  double small_miss_probability = 0.3;   ///< … and is also missed with this probability
  double far_m = 3.0;                    ///< an instance whose nearest pixel is farther than this (metres) is "far" …
  double far_miss_probability = 0.3;     ///< … and is also missed with this probability
  // Segmentation: labels and masks of detected instances.
  double confusion_probability = 0.02;   ///< a detected instance gets a wrong class with this probability
  std::size_t erosion_px = 1;            ///< detected masks lose pixels within this Chebyshev distance of their border
  std::uint64_t seed = 0;                ///< seeds all draws; the same seed and frames give the same output
};

/// Ground truth degraded by the knobs of degraded_perception_config. A DepthEstimator and a
/// Segmenter. Draws are made once per frame and per instance from a film::rng seeded by `seed`,
/// so results are reproducible. Confusions replace a small object's class by another of FILM's 73
/// small-object classes and a large object's by another of its 24 large ones (FILM runs one
/// detector per group). Not thread-safe (holds the generator and per-frame workspace).
class degraded_perception {
 public:
  /// @throws std::invalid_argument when a probability is outside [0, 1] or a distance is negative.
  explicit degraded_perception(degraded_perception_config config = {}) : cfg_(config), gen_(config.seed) {
    const auto prob = [](double p, const char* name) {
      detail::require(p >= 0.0 && p <= 1.0, "film::degraded_perception: ", name, " must be in [0, 1], got ", p);
    };
    prob(cfg_.depth_dropout, "depth_dropout");
    prob(cfg_.miss_probability, "miss_probability");
    prob(cfg_.small_miss_probability, "small_miss_probability");
    prob(cfg_.far_miss_probability, "far_miss_probability");
    prob(cfg_.confusion_probability, "confusion_probability");
    detail::require(cfg_.depth_noise_base_m >= 0.0 && cfg_.depth_noise_per_m >= 0.0 && cfg_.depth_max_m > 0.0 &&
                        cfg_.far_m >= 0.0,
                    "film::degraded_perception: noise terms, far_m must be >= 0 and depth_max_m > 0");
  }

  /// The configuration.
  [[nodiscard]] const degraded_perception_config& config() const noexcept { return cfg_; }

  /// Ground-truth depth plus Gaussian noise of σ = base + per_m · d, dropout and a range limit.
  /// @throws std::invalid_argument as ground_truth_perception::estimate_depth.
  void estimate_depth(const observation& obs, depth_view out) {
    ground_truth_perception{}.estimate_depth(obs, out);
    constexpr float nan = std::numeric_limits<float>::quiet_NaN();
    for (std::size_t r = 0; r < out.shape[0]; ++r)
      for (std::size_t c = 0; c < out.shape[1]; ++c) {
        float& d = out(r, c);
        if (std::isnan(d)) continue;
        if (cfg_.depth_dropout > 0.0 && uniform_unit(gen_) < cfg_.depth_dropout) {
          d = nan;
          continue;
        }
        const double sigma = cfg_.depth_noise_base_m + cfg_.depth_noise_per_m * d;
        const double noisy = sigma > 0.0 ? d + sigma * normal() : d;
        d = (noisy > cfg_.depth_max_m || noisy <= 0.0) ? nan : static_cast<float>(noisy);
      }
  }

  /// Ground-truth instances with missed detections, confusions and eroded masks.
  /// @throws std::invalid_argument as ground_truth_perception::segment.
  void segment(const observation& obs, segmentation_out out) {
    ground_truth_perception{}.segment(obs, out);
    const std::size_t h = obs.height_px, w = obs.width_px, n = obs.instance_classes.size();
    // Per-instance statistics of this frame: visible pixels and nearest depth.
    pixels_.assign(n, 0);
    nearest_m_.assign(n, std::numeric_limits<double>::infinity());
    const bool depth = obs.has_depth();
    for (std::size_t r = 0; r < h; ++r)
      for (std::size_t c = 0; c < w; ++c) {
        const auto k = out.instances(r, c);
        if (k < 0) continue;
        ++pixels_[static_cast<std::size_t>(k)];
        if (depth) {
          const double d = obs.depth_m[r * w + c];
          if (d < nearest_m_[static_cast<std::size_t>(k)]) nearest_m_[static_cast<std::size_t>(k)] = d;
        }
      }
    // One draw per visible instance, in instance order (reproducible).
    keep_.assign(n, 0);
    label_.assign(n, no_class);
    for (std::size_t k = 0; k < n; ++k) {
      if (pixels_[k] == 0) continue;
      double p_detect = 1.0 - cfg_.miss_probability;
      if (pixels_[k] < cfg_.small_object_px) p_detect *= 1.0 - cfg_.small_miss_probability;
      if (nearest_m_[k] > cfg_.far_m) p_detect *= 1.0 - cfg_.far_miss_probability;
      const double u_detect = uniform_unit(gen_);
      const double u_confuse = uniform_unit(gen_);
      const std::uint64_t pick = gen_();
      if (u_detect >= p_detect) continue;
      keep_[k] = 1;
      label_[k] = obs.instance_classes[k];
      if (u_confuse < cfg_.confusion_probability) label_[k] = confused(label_[k], pick);
    }
    // Erosion: a pixel survives when every pixel of the image within erosion_px (Chebyshev) has its
    // instance. O(H·W·(2·erosion_px + 1)²), once per frame.
    const auto e = static_cast<std::ptrdiff_t>(cfg_.erosion_px);
    border_.assign(h * w, 0);
    for (std::size_t r = 0; r < h && e > 0; ++r)
      for (std::size_t c = 0; c < w; ++c) {
        const auto k = out.instances(r, c);
        if (k < 0) continue;
        bool edge = false;
        for (std::ptrdiff_t dr = -e; dr <= e && !edge; ++dr)
          for (std::ptrdiff_t dc = -e; dc <= e && !edge; ++dc) {
            const auto rr = static_cast<std::ptrdiff_t>(r) + dr, cc = static_cast<std::ptrdiff_t>(c) + dc;
            if (rr < 0 || cc < 0 || rr >= static_cast<std::ptrdiff_t>(h) || cc >= static_cast<std::ptrdiff_t>(w)) continue;
            edge = out.instances(static_cast<std::size_t>(rr), static_cast<std::size_t>(cc)) != k;
          }
        border_[r * w + c] = edge ? 1 : 0;
      }
    for (std::size_t r = 0; r < h; ++r)
      for (std::size_t c = 0; c < w; ++c) {
        const auto k = out.instances(r, c);
        if (k < 0) continue;
        const bool drop = !keep_[static_cast<std::size_t>(k)] || (cfg_.erosion_px > 0 && border_[r * w + c]);
        out.instances(r, c) = drop ? -1 : k;
        out.labels(r, c) = drop ? -1 : label_[static_cast<std::size_t>(k)];
      }
  }

 private:
  // Box–Muller on film::rng: identical on every platform. Each pair of uniforms gives two
  // independent normals (cos and sin); the second is kept for the next call, which halves the
  // uniforms and transcendental calls per frame (the per-pixel noise dominated a frame's cost).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform_unit(gen_);
    const double u2 = uniform_unit(gen_);
    const double radius = std::sqrt(-2.0 * std::log(u1)), angle = 2.0 * std::numbers::pi * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }
  [[nodiscard]] static class_id confused(class_id truth, std::uint64_t pick) {
    const auto small = film_small_objects();
    const auto large = film_large_objects();
    const bool is_small = std::find(small.begin(), small.end(), truth) != small.end();
    const std::span<const class_id> group = is_small ? small : large;
    // Any other member of the group, chosen by `pick`.
    const std::size_t n = group.size();
    const auto self = std::find(group.begin(), group.end(), truth);
    const std::size_t skip = self == group.end() ? n : static_cast<std::size_t>(self - group.begin());
    std::size_t i = static_cast<std::size_t>(pick % (skip == n ? n : n - 1));
    if (skip != n && i >= skip) ++i;
    return group[i];
  }

  degraded_perception_config cfg_;
  rng gen_;
  double spare_ = 0.0;     // the second normal of the last Box–Muller pair
  bool has_spare_ = false; // spare_ is unused
  std::vector<std::size_t> pixels_;
  std::vector<double> nearest_m_;
  std::vector<std::uint8_t> keep_;
  std::vector<class_id> label_;
  std::vector<std::uint8_t> border_;
};

static_assert(check_depth_estimator<degraded_perception>());
static_assert(check_segmenter<degraded_perception>());

FILM_END_NAMESPACE
