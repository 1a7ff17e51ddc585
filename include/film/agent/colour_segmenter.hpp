/// @file
/// A Segmenter that works from the RGB image alone: it inverts film::sim's flat shading by colour
/// look-up. It stands where a learned model (FILM's Mask R-CNNs, FILM_SPEC §1.10) stands in a real
/// deployment, and is what `film_eval --perception rgb` runs: labels come from pixels, not from the
/// simulator's instance buffer.
///
/// film::sim draws every pixel as `class_color(c) · light` (light in (0, 1] from the face orientation
/// and distance), brightened while an object is on. The ratio of a pixel's channels to its largest
/// channel is therefore (up to rounding) independent of the light: the segmenter compares that
/// chromaticity with the palette's (including the "on" colours of the classes film::sim can switch
/// on, and the structures' colours, which mean "no object") and keeps the nearest class when it is
/// close enough. Instances are the 4-connected regions of equal label. Confusions between classes
/// of similar hue, dark pixels and anti-aliasing-free edges between touching objects of one class
/// are its real failure modes.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <film/concepts/check.hpp>
#include <film/config.hpp>
#include <film/core/observation.hpp>
#include <film/core/vocabulary.hpp>
#include <film/sim/render.hpp>
#include <film/sim/scene.hpp>

FILM_BEGIN_NAMESPACE

/// Options of colour_segmenter.
struct colour_segmenter_options {
  double max_distance = 0.06;       ///< largest chromaticity distance accepted as a match (channels / max channel)
  std::uint8_t min_brightness = 24; ///< pixels whose brightest channel is below this are left unlabelled
};

/// RGB → class look-up segmenter over film::sim's palette (see the file comment). The 2^21-entry
/// look-up table over 7-bit colours (1 byte per entry) is built once per process (thread-safe) and
/// shared.
class colour_segmenter {
 public:
  explicit colour_segmenter(colour_segmenter_options options = {}) : opt_(options), lut_(table(options)) {}

  /// Labels every pixel of `obs.rgb` with a class id or −1, and numbers 4-connected equal-label
  /// regions as instances. @throws std::invalid_argument when the outputs do not have the frame's shape.
  void segment(const observation& obs, segmentation_out out) {
    const std::size_t h = obs.height_px, w = obs.width_px;
    detail::require(out.labels.shape[0] == h && out.labels.shape[1] == w && out.instances.shape[0] == h &&
                        out.instances.shape[1] == w,
                    "film::colour_segmenter::segment(): outputs must be ", h, " x ", w);
    labels_.resize(h * w);
    const std::uint8_t* px = obs.rgb.data();
    for (std::size_t i = 0; i < h * w; ++i, px += 3) {
      const std::uint8_t m = std::max({px[0], px[1], px[2]});
      labels_[i] = m < opt_.min_brightness ? no_class : (*lut_)[key(px[0], px[1], px[2])];
    }
    // Instances: 4-connected regions of one label (flood fill with an explicit stack).
    inst_.assign(h * w, -1);
    stack_.clear();
    std::int32_t next = 0;
    for (std::size_t s = 0; s < h * w; ++s) {
      if (labels_[s] < 0 || inst_[s] >= 0) continue;
      const class_id l = labels_[s];
      inst_[s] = next;
      stack_.push_back(s);
      while (!stack_.empty()) {
        const std::size_t i = stack_.back();
        stack_.pop_back();
        const std::size_t r = i / w, c = i % w;
        const auto visit = [&](std::size_t j) {
          if (labels_[j] == l && inst_[j] < 0) {
            inst_[j] = next;
            stack_.push_back(j);
          }
        };
        if (r > 0) visit(i - w);
        if (r + 1 < h) visit(i + w);
        if (c > 0) visit(i - 1);
        if (c + 1 < w) visit(i + 1);
      }
      ++next;
    }
    for (std::size_t r = 0; r < h; ++r)
      for (std::size_t c = 0; c < w; ++c) {
        out.labels(r, c) = labels_[r * w + c];
        out.instances(r, c) = inst_[r * w + c];
      }
  }

 private:
  // Bits kept per channel. With 6, the rounding of dim colours moved their chromaticity onto a
  // neighbour's (a lit Faucet at 40 % light read as an ArmChair).
  static constexpr std::size_t bits = 7;
  [[nodiscard]] static std::size_t key(std::uint8_t r, std::uint8_t g, std::uint8_t b) noexcept {
    return (static_cast<std::size_t>(r >> (8 - bits)) << (2 * bits)) | (static_cast<std::size_t>(g >> (8 - bits)) << bits) |
           static_cast<std::size_t>(b >> (8 - bits));
  }
  struct entry {
    std::array<double, 3> chroma;
    class_id cls;  // no_class for structures
  };
  [[nodiscard]] static std::array<double, 3> chroma(double r, double g, double b) noexcept {
    const double m = std::max({r, g, b, 1e-9});
    return {r / m, g / m, b / m};
  }
  // One byte per entry (class ids fit: 115 classes, −1 = none): 2 MB at 7 bits per channel.
  using table_entry = std::int8_t;
  static_assert(alfred_class_count <= 127, "film::colour_segmenter: class ids must fit its 1-byte table");
  [[nodiscard]] static std::vector<table_entry> build(const colour_segmenter_options& opt) {
    std::vector<entry> palette;
    for (std::size_t c = 0; c < alfred_class_count; ++c) {
      const auto cls = static_cast<class_id>(c);
      const auto col = sim::class_color(cls);
      palette.push_back({chroma(col[0], col[1], col[2]), cls});
      // The lit colour only for classes film::sim can switch on: the lit variant of a class that
      // never lights up only steals pixels of the classes near it (a lit Apple is nearly a Spatula).
      sim::scene_object on = sim::make_object(cls, sim::aabb{});
      if (!on.toggleable) continue;
      on.is_on = true;
      const auto lit = sim::state_color(on);
      palette.push_back({chroma(lit[0], lit[1], lit[2]), cls});
    }
    for (const auto k : {sim::structure_kind::wall, sim::structure_kind::floor, sim::structure_kind::ceiling,
                         sim::structure_kind::furniture}) {
      const auto col = sim::detail::structure_color(k);
      palette.push_back({chroma(col[0], col[1], col[2]), no_class});
    }
    std::vector<table_entry> lut(std::size_t{1} << (3 * bits), static_cast<table_entry>(no_class));
    const double step = 256.0 / static_cast<double>(1u << bits);
    for (std::size_t k = 0; k < lut.size(); ++k) {
      const double r = (static_cast<double>(k >> (2 * bits)) + 0.5) * step;
      const double g = (static_cast<double>((k >> bits) & ((1u << bits) - 1)) + 0.5) * step;
      const double b = (static_cast<double>(k & ((1u << bits) - 1)) + 0.5) * step;
      const auto q = chroma(r, g, b);
      double best = std::numeric_limits<double>::infinity();
      class_id cls = no_class;
      for (const auto& e : palette) {
        const double d = std::abs(q[0] - e.chroma[0]) + std::abs(q[1] - e.chroma[1]) + std::abs(q[2] - e.chroma[2]);
        if (d < best) {
          best = d;
          cls = e.cls;
        }
      }
      lut[k] = static_cast<table_entry>(best <= opt.max_distance * 3.0 ? cls : no_class);
    }
    return lut;
  }
  [[nodiscard]] static std::shared_ptr<const std::vector<table_entry>> table(const colour_segmenter_options& opt) {
    // The table for the default options is built once per process (thread-safe static), and only
    // when it is used; other options build their own.
    if (opt.max_distance != colour_segmenter_options{}.max_distance)
      return std::make_shared<const std::vector<table_entry>>(build(opt));
    static const auto shared = std::make_shared<const std::vector<table_entry>>(build(colour_segmenter_options{}));
    return shared;
  }

  colour_segmenter_options opt_;
  std::shared_ptr<const std::vector<table_entry>> lut_;
  std::vector<class_id> labels_;
  std::vector<std::int32_t> inst_;
  std::vector<std::size_t> stack_;
};

static_assert(check_segmenter<colour_segmenter>());

FILM_END_NAMESPACE
