/// @file
/// The perception-side tests of FILM's subtask automaton, as small pure functions over plain
/// facts: mask statistics, visibility (≤ 1.5 m) and centring ([65, 235] of 300 px) of a target mask
/// (FILM_SPEC §5.2), the side-step direction (§5.1 c), and interaction success from the change
/// between two RGB frames (the 100-px largest-changed-component rule, §5.6) with the put mask of
/// §5.8. Implements the deterministic policy of Min et al., "FILM: Following Instructions in
/// Language with Modular Methods", ICLR 2022, §4.4 and Appendix A.5.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <film/config.hpp>
#include <film/core/camera.hpp>
#include <film/core/errors.hpp>
#include <film/core/strided_view.hpp>

FILM_BEGIN_NAMESPACE

/// Statistics of the target mask in the current frame: all the automaton needs to know about it.
/// An empty mask has `pixel_count == 0` (the other fields are then ignored).
struct mask_stats {
  std::size_t pixel_count = 0;                                      ///< on-pixels of the mask
  double mean_col_px = 0.0;                                         ///< mean column of the on-pixels, px (0 = left edge)
  double min_depth_m = std::numeric_limits<double>::infinity();     ///< minimum planar depth over the on-pixels, metres (the agent may replace it by min_capsule_distance())
  double mean_row_px = 0.0;                                         ///< mean row of the on-pixels, px (0 = top edge; not in FILM's facts)
  friend bool operator==(const mask_stats&, const mask_stats&) = default;
};

/// The statistics of `mask` (H × W, non-zero = on) over `depth` (H × W planar depth in metres;
/// NaN = unknown, ignored in the minimum). An empty `depth` view leaves `min_depth_m` infinite.
/// @throws std::invalid_argument when depth is non-empty and its shape differs from the mask's.
/// Complexity: one pass over the mask; allocates nothing.
[[nodiscard]] inline mask_stats compute_mask_stats(const_mask_view mask, const_depth_view depth = {}) {
  const bool with_depth = !depth.empty();
  detail::require(!with_depth || (depth.shape[0] == mask.shape[0] && depth.shape[1] == mask.shape[1]),
                  "film::compute_mask_stats(): depth shape ", depth.shape[0], "x", depth.shape[1],
                  " differs from the mask shape ", mask.shape[0], "x", mask.shape[1]);
  mask_stats s;
  double col_sum = 0.0, row_sum = 0.0;
  for (std::size_t r = 0; r < mask.shape[0]; ++r) {
    for (std::size_t c = 0; c < mask.shape[1]; ++c) {
      if (mask(r, c) == 0) continue;
      ++s.pixel_count;
      col_sum += static_cast<double>(c);
      row_sum += static_cast<double>(r);
      if (with_depth) {
        const double d = depth(r, c);
        if (d < s.min_depth_m) s.min_depth_m = d;  // NaN compares false: ignored
      }
    }
  }
  if (s.pixel_count > 0) {
    s.mean_col_px = col_sum / static_cast<double>(s.pixel_count);
    s.mean_row_px = row_sum / static_cast<double>(s.pixel_count);
  }
  return s;
}

/// The smallest distance over the on-pixels of `mask` as ALFRED's (AI2-THOR's) visibility test
/// measures it: from the agent's vertical axis between the floor and the camera — horizontally for a
/// point between floor and camera height, otherwise to the nearest end of that segment. Each pixel's
/// point comes from its planar depth, the pinhole `camera` and the camera's pitch. Not FILM's test
/// (FILM compares the planar depth itself, §5.2); used with agent_config::visibility_capsule_distance.
/// @param depth H × W planar depth, metres (NaN ignored). @param horizon_deg camera pitch, degrees,
/// > 0 looks down. @param camera_height_m camera above the floor, metres.
/// @return metres; +inf for an empty mask. @throws std::invalid_argument for mismatched shapes or a
/// non-finite horizon or camera height (camera_tilt).
/// Complexity: one pass over the mask; allocates nothing.
[[nodiscard]] inline double min_capsule_distance(const_mask_view mask, const_depth_view depth, const pinhole_camera& camera,
                                                 double horizon_deg, double camera_height_m) {
  detail::require(depth.shape[0] == mask.shape[0] && depth.shape[1] == mask.shape[1],
                  "film::min_capsule_distance(): depth shape ", depth.shape[0], "x", depth.shape[1],
                  " differs from the mask shape ", mask.shape[0], "x", mask.shape[1]);
  const camera_tilt tilt(horizon_deg, camera_height_m);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t r = 0; r < mask.shape[0]; ++r)
    for (std::size_t c = 0; c < mask.shape[1]; ++c) {
      if (mask(r, c) == 0) continue;
      const double t = depth(r, c);
      if (!(t >= 0.0)) continue;  // NaN
      // Level agent frame: x right, y ahead along the floor, z above the floor.
      const camera_point p = tilt.apply(camera.back_project(static_cast<double>(r), static_cast<double>(c), t));
      const double off_axis = p.z_m > camera_height_m ? p.z_m - camera_height_m : (p.z_m < 0.0 ? -p.z_m : 0.0);
      best = std::min(best, std::sqrt(p.y_m * p.y_m + p.x_m * p.x_m + off_axis * off_axis));
    }
  return best;
}

/// FILM's visibility test (`is_visible_from_mask`, FILM_SPEC §5.2): the mask has at least one pixel
/// and the minimum depth over it is ≤ `max_distance_m` (FILM: 1.5 m, ALFRED's visibility distance).
[[nodiscard]] constexpr bool is_visible(const mask_stats& s, double max_distance_m = 1.5) noexcept {
  return s.pixel_count > 0 && s.min_depth_m <= max_distance_m;
}

/// FILM's centring test (`whether_center`, FILM_SPEC §5.2): the mask is non-empty and its mean
/// column lies in [min_col_px, max_col_px] (FILM: [65, 235] of a 300-px-wide frame).
[[nodiscard]] constexpr bool is_centred(const mask_stats& s, double min_col_px = 65.0, double max_col_px = 235.0) noexcept {
  return s.pixel_count > 0 && s.mean_col_px >= min_col_px && s.mean_col_px <= max_col_px;
}

/// A side-step direction (FILM_SPEC §5.1 c, §5.5).
enum class side : std::uint8_t {
  none,   ///< no side step
  left,   ///< step to the left: RotateLeft_90, MoveAhead_25, RotateRight_90
  right,  ///< step to the right: RotateRight_90, MoveAhead_25, RotateLeft_90
};

/// FILM's side-step direction toward a visible target (FILM_SPEC §5.1 c): mean column ≤ `left_max_col_px`
/// (100) → left, > `right_min_col_px` (200) → right, else none. Without a mask FILM's "direction" is
/// the frame centre (150), hence none.
[[nodiscard]] constexpr side side_step_toward(const mask_stats& s, double left_max_col_px = 100.0,
                                              double right_min_col_px = 200.0) noexcept {
  if (s.pixel_count == 0) return side::none;
  if (s.mean_col_px <= left_max_col_px) return side::left;
  if (s.mean_col_px > right_min_col_px) return side::right;
  return side::none;
}

namespace detail {
struct frame_change_access;
}  // namespace detail

/// Reusable buffers of the frame-change kernels: the runs of changed pixels, their union-find
/// forest, the component sizes and (on request) a label image, sized for the largest frame seen.
/// After the first call on a frame size the kernels allocate nothing. Not thread-safe: one
/// workspace per thread.
class frame_change_workspace {
 public:
  frame_change_workspace() = default;
  /// Pre-sizes the buffers for `height_px` × `width_px` frames.
  frame_change_workspace(std::size_t height_px, std::size_t width_px) { reserve(height_px, width_px); }
  /// Grows the buffers to hold `height_px` × `width_px` frames (never shrinks).
  void reserve(std::size_t height_px, std::size_t width_px) {
    const std::size_t max_runs = height_px * ((width_px + 1) / 2);
    runs_.reserve(max_runs);
    parent_.reserve(max_runs);
    run_label_.reserve(max_runs);
    sizes_.reserve(max_runs + 1);
    if (labels_.size() < height_px * width_px) labels_.resize(height_px * width_px);
  }
  /// The label image of the last label_changed_pixels() call: per pixel 0 = unchanged, k ≥ 1 =
  /// changed component k (8-connected, numbered in raster order of their first pixel), row-major.
  [[nodiscard]] const std::vector<std::int32_t>& labels() const noexcept { return labels_; }
  /// Pixel count of each component of the last call; entry 0 is the unchanged background.
  [[nodiscard]] const std::vector<std::size_t>& component_sizes() const noexcept { return sizes_; }

 private:
  struct run {
    std::uint32_t row, c0, c1;  // changed pixels [c0, c1) of one row
  };
  friend struct detail::frame_change_access;
  std::vector<run> runs_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::int32_t> run_label_;
  std::vector<std::size_t> sizes_;
  std::vector<std::int32_t> labels_;
  std::size_t cols_ = 0;
};

namespace detail {

/// Internal access to frame_change_workspace for the kernels below.
struct frame_change_access {
  using run = frame_change_workspace::run;

  static std::uint32_t find(std::uint32_t* parent, std::uint32_t i) noexcept {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];  // path halving
      i = parent[i];
    }
    return i;
  }

  // Runs of changed pixels, united across rows with 8-connectivity; labels in raster order.
  static void label_runs(rgb_view before, rgb_view after, frame_change_workspace& ws) {
    const std::size_t rows = before.shape[0], cols = before.shape[1];
    ws.reserve(rows, cols);
    ws.cols_ = cols;
    auto& runs = ws.runs_;
    auto& parent = ws.parent_;
    runs.clear();
    parent.clear();
    const bool contiguous = before.is_contiguous() && after.is_contiguous();
    std::size_t prev_begin = 0, prev_end = 0;
    for (std::size_t r = 0; r < rows; ++r) {
      const std::size_t cur_begin = runs.size();
      const std::uint8_t* FILM_RESTRICT a = contiguous ? before.data + r * cols * 3 : nullptr;
      const std::uint8_t* FILM_RESTRICT b = contiguous ? after.data + r * cols * 3 : nullptr;
      if (!contiguous || std::memcmp(a, b, cols * 3) != 0) {
        const auto changed = [&](std::size_t c) noexcept {
          if (contiguous)
            return ((a[3 * c] ^ b[3 * c]) | (a[3 * c + 1] ^ b[3 * c + 1]) | (a[3 * c + 2] ^ b[3 * c + 2])) != 0;
          return before(r, c, 0) != after(r, c, 0) || before(r, c, 1) != after(r, c, 1) ||
                 before(r, c, 2) != after(r, c, 2);
        };
        std::size_t j = prev_begin;
        for (std::size_t c = 0; c < cols;) {
          if (!changed(c)) {
            ++c;
            continue;
          }
          const std::size_t c0 = c;
          while (c < cols && changed(c)) ++c;
          const auto self = static_cast<std::uint32_t>(runs.size());
          runs.push_back({static_cast<std::uint32_t>(r), static_cast<std::uint32_t>(c0), static_cast<std::uint32_t>(c)});
          parent.push_back(self);
          // Runs of the previous row touching [c0 − 1, c] (8-connectivity).
          while (j < prev_end && runs[j].c1 < c0) ++j;
          for (std::size_t k = j; k < prev_end && runs[k].c0 <= c; ++k) {
            const std::uint32_t ra = find(parent.data(), static_cast<std::uint32_t>(k));
            const std::uint32_t rb = find(parent.data(), self);
            if (ra < rb)
              parent[rb] = ra;
            else if (rb < ra)
              parent[ra] = rb;
          }
        }
      }
      prev_begin = cur_begin;
      prev_end = runs.size();
    }
    // Labels: a root is the component's first run in raster order, so numbering roots in run
    // order numbers components by their first pixel, as a raster-scan labelling does.
    auto& label = ws.run_label_;
    auto& sizes = ws.sizes_;
    label.resize(runs.size());
    sizes.assign(1, 0);
    std::size_t changed_px = 0;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const std::uint32_t root = find(parent.data(), static_cast<std::uint32_t>(i));
      if (root == i) {
        label[i] = static_cast<std::int32_t>(sizes.size());
        sizes.push_back(0);
      } else {
        label[i] = label[root];
      }
      const std::size_t len = runs[i].c1 - runs[i].c0;
      sizes[static_cast<std::size_t>(label[i])] += len;
      changed_px += len;
    }
    sizes[0] = rows * cols - changed_px;
  }

  static void paint_labels(frame_change_workspace& ws, std::size_t rows) noexcept {
    std::int32_t* FILM_RESTRICT lab = ws.labels_.data();
    const std::size_t cols = ws.cols_;
    std::fill(lab, lab + rows * cols, 0);
    for (std::size_t i = 0; i < ws.runs_.size(); ++i) {
      const auto& rn = ws.runs_[i];
      std::fill(lab + rn.row * cols + rn.c0, lab + rn.row * cols + rn.c1, ws.run_label_[i]);
    }
  }

  [[nodiscard]] static const std::vector<run>& runs(const frame_change_workspace& ws) noexcept { return ws.runs_; }
  [[nodiscard]] static const std::vector<std::int32_t>& run_labels(const frame_change_workspace& ws) noexcept {
    return ws.run_label_;
  }
};

inline void require_same_frames(rgb_view before, rgb_view after, const char* fn) {
  require(before.shape == after.shape, "film::", fn, "(): frame shapes differ: ", before.shape[0], "x",
          before.shape[1], "x", before.shape[2], " vs ", after.shape[0], "x", after.shape[1], "x", after.shape[2]);
  require(before.shape[2] == 3, "film::", fn, "(): frames have ", before.shape[2], " channels, expected 3");
}
}  // namespace detail

/// Labels the pixels whose colour differs (in any channel) between two RGB frames into 8-connected
/// components, as scikit-image `label(connectivity=2)` does in FILM (FILM_SPEC §5.6), numbered in
/// raster order of their first pixel. Results are in `ws.labels()` and `ws.component_sizes()`;
/// `visit(label, size)` is called once per changed component in label order. Returns the number
/// of changed components.
/// @throws std::invalid_argument when the frames' shapes differ or are not H × W × 3.
/// Complexity: O(H·W) (identical rows are skipped with one memcmp each), run-based union-find;
/// allocates only when the workspace grows.
template <class F>
std::size_t label_changed_pixels(rgb_view before, rgb_view after, frame_change_workspace& ws, F&& visit) {
  detail::require_same_frames(before, after, "label_changed_pixels");
  detail::frame_change_access::label_runs(before, after, ws);
  detail::frame_change_access::paint_labels(ws, before.shape[0]);
  const auto& sizes = ws.component_sizes();
  for (std::size_t k = 1; k < sizes.size(); ++k) visit(k, sizes[k]);
  return sizes.size() - 1;
}

/// Pixel count of the largest 8-connected component of changed pixels between two RGB frames
/// (0 when nothing changed). FILM_SPEC §5.6. Does not fill `ws.labels()`.
/// @throws std::invalid_argument as label_changed_pixels().
[[nodiscard]] inline std::size_t largest_changed_component_px(rgb_view before, rgb_view after, frame_change_workspace& ws) {
  detail::require_same_frames(before, after, "largest_changed_component_px");
  detail::frame_change_access::label_runs(before, after, ws);
  const auto& sizes = ws.component_sizes();
  std::size_t best = 0;
  for (std::size_t k = 1; k < sizes.size(); ++k) best = sizes[k] > best ? sizes[k] : best;
  return best;
}

/// FILM's approximate action success (`CH._get_approximate_success`, FILM_SPEC §5.6): the largest
/// 8-connected component of changed pixels has more than `threshold_px` pixels (FILM: 100 for every
/// action — its 500-px clause for Open/Close is shadowed by the 100-px test). No-op looks, which
/// change nothing, are therefore unsuccessful.
/// @throws std::invalid_argument as label_changed_pixels().
[[nodiscard]] inline bool frame_change_success(rgb_view before, rgb_view after, frame_change_workspace& ws,
                                               std::size_t threshold_px = 100) {
  return largest_changed_component_px(before, after, ws) > threshold_px;
}

/// FILM's "put mask" after a successful PutObject (`diff_two_frames`, FILM_SPEC §5.8): the smallest
/// component with more than `threshold_px` pixels among the changed components **and** the unchanged
/// background (label 0), as FILM's labelling admits it; ties go to the lower label. Writes 1 into
/// `out` on that component's pixels and 0 elsewhere; returns its size in pixels (0 when no
/// candidate exceeds the threshold, `out` is then all 0). Does not fill `ws.labels()`.
/// @throws std::invalid_argument as label_changed_pixels(), or when `out` is not H × W.
inline std::size_t put_mask_from_frames(rgb_view before, rgb_view after, mask_view out, frame_change_workspace& ws,
                                        std::size_t threshold_px = 100) {
  detail::require_same_frames(before, after, "put_mask_from_frames");
  detail::require(out.shape[0] == before.shape[0] && out.shape[1] == before.shape[1],
                  "film::put_mask_from_frames(): out shape ", out.shape[0], "x", out.shape[1],
                  " differs from the frame shape ", before.shape[0], "x", before.shape[1]);
  detail::frame_change_access::label_runs(before, after, ws);
  const auto& sizes = ws.component_sizes();
  std::size_t best = sizes.size();
  for (std::size_t k = 0; k < sizes.size(); ++k)
    if (sizes[k] > threshold_px && (best == sizes.size() || sizes[k] < sizes[best])) best = k;
  const std::uint8_t background = best == 0 ? 1 : 0;
  for (std::size_t r = 0; r < out.shape[0]; ++r)
    for (std::size_t c = 0; c < out.shape[1]; ++c) out(r, c) = background;
  if (best == sizes.size()) return 0;
  const auto& runs = detail::frame_change_access::runs(ws);
  const auto& run_labels = detail::frame_change_access::run_labels(ws);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const bool on = best != 0 && run_labels[i] == static_cast<std::int32_t>(best);
    if (best != 0 && !on) continue;
    for (std::uint32_t c = runs[i].c0; c < runs[i].c1; ++c) out(runs[i].row, c) = on ? 1 : 0;
  }
  return sizes[best];
}

FILM_END_NAMESPACE
