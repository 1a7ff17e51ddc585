/// @file
/// FILM's allocentric semantic map (FILM_SPEC §1.8–1.9; paper §4.2): one contiguous row-major
/// `C × rows × cols` float buffer. Channels 0–3 are fixed (obstacle, explored, current agent location,
/// visited), then one channel per category of the episode's category set, in the set's order.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <film/config.hpp>
#include <film/core/errors.hpp>
#include <film/core/grid_geometry.hpp>
#include <film/core/observation.hpp>
#include <film/core/storage.hpp>
#include <film/core/strided_view.hpp>
#include <film/core/vocabulary.hpp>

FILM_BEGIN_NAMESPACE

/// The fixed channels of a semantic map, in order (FILM_SPEC §1.9). Categories follow at
/// `fixed_channel_count`.
enum class channel : std::size_t {
  obstacle = 0,  ///< obstacle evidence in [0, 1] (planners threshold at 0.5)
  explored = 1,  ///< explored evidence in [0, 1]
  agent = 2,     ///< current agent location: a (2h+1)² block, cleared every step
  visited = 3,   ///< past agent locations, accumulated over the episode
};

/// Number of fixed channels; category k lives in channel `fixed_channel_count + k`.
inline constexpr std::size_t fixed_channel_count = 4;

/// Channel index of a fixed channel.
[[nodiscard]] constexpr std::size_t index(channel c) noexcept { return static_cast<std::size_t>(c); }

/// FILM's per-episode category set (`agent.reset_total_cat_new`, FILM_SPEC §1.9): Knife, SinkBasin, the
/// other 23 classes of `map_save_large_objects` in FILM's order, then each of the instruction's
/// categories not already present, in order. FILM's trailing "None" and padding channels are not
/// included (they are never written). The result has 25 + (new instruction categories) entries.
/// @param instruction_categories the task's categories (FILM_SPEC §4.5), any order, duplicates ignored.
/// @throws std::invalid_argument for a negative class id.
[[nodiscard]] inline std::vector<class_id> film_episode_categories(std::span<const class_id> instruction_categories) {
  std::vector<class_id> out;
  out.reserve(25 + instruction_categories.size());
  out.push_back(alfred_class("Knife"));
  out.push_back(alfred_class("SinkBasin"));
  for (class_id c : film_large_objects())
    if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  for (class_id c : instruction_categories) {
    detail::require(c >= 0, "film::film_episode_categories(): class id ", c, ", expected >= 0");
    if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  }
  return out;
}

/// A semantic map: `channels() = 4 + categories().size()` planes of `rows × cols` floats, one
/// contiguous row-major buffer (plane c starts at `data() + c · rows · cols`). Values are in [0, 1];
/// a freshly constructed or reset map is all zero.
///
/// The category ↔ channel mapping is explicit: category k (class id `categories()[k]`) is channel
/// `4 + k`; `channel_of(id)` finds it. Const members are safe for concurrent readers.
class semantic_map {
 public:
  /// FILM's map: 240 × 240 cells of 5 cm and no categories.
  semantic_map() : semantic_map(grid_geometry{}, {}) {}

  /// @param geometry grid size and cell size (FILM: 240 × 240, 0.05 m).
  /// @param categories class id of each category channel, in channel order (e.g. film_episode_categories()).
  /// @throws std::invalid_argument for a negative or repeated class id.
  semantic_map(const grid_geometry& geometry, std::vector<class_id> categories) : geometry_(geometry) {
    set_categories(std::move(categories));
  }

  /// Replaces the category set (a new episode) and zeroes the map. Reuses the buffer when it is large
  /// enough. @throws std::invalid_argument for a negative or repeated class id.
  void set_categories(std::vector<class_id> categories) {
    for (std::size_t k = 0; k < categories.size(); ++k) {
      detail::require(categories[k] >= 0, "film::semantic_map::set_categories(): class id ", categories[k],
                      " at position ", k, ", expected >= 0");
      for (std::size_t j = 0; j < k; ++j)
        detail::require(categories[j] != categories[k], "film::semantic_map::set_categories(): class id ",
                        categories[k], " repeated at positions ", j, " and ", k);
    }
    categories_ = std::move(categories);
    channel_classes_.assign(fixed_channel_count, no_class);
    channel_classes_.insert(channel_classes_.end(), categories_.begin(), categories_.end());
    const std::array<std::size_t, 3> shape{channels(), geometry_.rows(), geometry_.cols()};
    if (data_.shape() != shape) data_.resize(shape);
    reset();
  }

  /// Zeroes every channel (a new episode with the same categories).
  void reset() noexcept { std::fill(data_.begin(), data_.end(), 0.0f); }

  [[nodiscard]] const grid_geometry& geometry() const noexcept { return geometry_; }  ///< grid and cell size
  [[nodiscard]] std::size_t rows() const noexcept { return geometry_.rows(); }        ///< M_rows
  [[nodiscard]] std::size_t cols() const noexcept { return geometry_.cols(); }        ///< M_cols
  [[nodiscard]] std::size_t plane_size() const noexcept { return rows() * cols(); }   ///< cells per channel
  [[nodiscard]] std::size_t channels() const noexcept { return fixed_channel_count + categories_.size(); }  ///< C
  [[nodiscard]] std::size_t category_count() const noexcept { return categories_.size(); }  ///< C − 4
  /// Class id of each category channel, in channel order.
  [[nodiscard]] std::span<const class_id> categories() const noexcept { return categories_; }
  /// Class id of every channel (−1 = `no_class` for the four fixed ones), `channels()` entries.
  [[nodiscard]] std::span<const class_id> channel_classes() const noexcept { return channel_classes_; }

  /// Channel of class `id`, or nullopt when the class is not in this map's category set.
  [[nodiscard]] std::optional<std::size_t> find_channel(class_id id) const noexcept {
    const auto it = std::find(categories_.begin(), categories_.end(), id);
    if (it == categories_.end()) return std::nullopt;
    return fixed_channel_count + static_cast<std::size_t>(it - categories_.begin());
  }
  /// Channel of class `id`. @throws std::out_of_range when the class is not mapped.
  [[nodiscard]] std::size_t channel_of(class_id id) const {
    const auto c = find_channel(id);
    if (!c) detail::raise<std::out_of_range>("film::semantic_map::channel_of(): class ", id, " is not mapped (",
                                             categories_.size(), " categories)");
    return *c;
  }
  /// Class id of channel `c` (`no_class` for fixed channels). @throws std::out_of_range for c >= channels().
  [[nodiscard]] class_id class_of(std::size_t c) const {
    if (c >= channels()) detail::raise<std::out_of_range>("film::semantic_map::class_of(): channel ", c, ", map has ", channels());
    return channel_classes_[c];
  }
  /// A look-up table from class id to category index (−1 = not mapped), `size` entries (≥ every
  /// mapped id + 1): the `label_to_category` table of the projector for class-id label images.
  [[nodiscard]] std::vector<std::int32_t> category_lut(std::size_t size) const {
    std::vector<std::int32_t> lut(size, -1);
    for (std::size_t k = 0; k < categories_.size(); ++k)
      if (static_cast<std::size_t>(categories_[k]) < size) lut[static_cast<std::size_t>(categories_[k])] = static_cast<std::int32_t>(k);
    return lut;
  }

  /// The whole buffer, `channels() · rows() · cols()` floats.
  [[nodiscard]] float* data() noexcept { return data_.data(); }
  /// The whole buffer (read-only).
  [[nodiscard]] const float* data() const noexcept { return data_.data(); }
  /// First cell of channel `c`. @pre c < channels().
  [[nodiscard]] float* channel_data(std::size_t c) noexcept {
    FILM_ASSERT(c < channels(), "film::semantic_map::channel_data(): channel out of range");
    return data_.data() + c * plane_size();
  }
  /// First cell of channel `c` (read-only). @pre c < channels().
  [[nodiscard]] const float* channel_data(std::size_t c) const noexcept {
    FILM_ASSERT(c < channels(), "film::semantic_map::channel_data(): channel out of range");
    return data_.data() + c * plane_size();
  }
  /// First cell of a fixed channel.
  [[nodiscard]] float* channel_data(channel c) noexcept { return channel_data(index(c)); }
  /// First cell of a fixed channel (read-only).
  [[nodiscard]] const float* channel_data(channel c) const noexcept { return channel_data(index(c)); }

  /// Channel `c` as a (rows, cols) view. @pre c < channels().
  [[nodiscard]] strided_view<float, 2> plane(std::size_t c) noexcept { return make_view(channel_data(c), rows(), cols()); }
  /// Channel `c` as a read-only (rows, cols) view. @pre c < channels().
  [[nodiscard]] strided_view<const float, 2> plane(std::size_t c) const noexcept {
    return make_view(channel_data(c), rows(), cols());
  }
  /// Channel `c` as a row-major `Eigen::Map` (rows × cols). @pre c < channels().
  [[nodiscard]] auto eigen(std::size_t c) noexcept { return as_eigen(plane(c)); }
  /// Channel `c` as a read-only row-major `Eigen::Map`. @pre c < channels().
  [[nodiscard]] auto eigen(std::size_t c) const noexcept { return as_eigen(plane(c)); }
  /// The owning tensor, shape (C, rows, cols); use it for xtensor expressions.
  [[nodiscard]] const tensor_f<3>& tensor() const noexcept { return data_; }
  /// The whole map as a read-only view (C, rows, cols), e.g. for `search_input::map`.
  [[nodiscard]] ::film::map_view map_view() const noexcept {
    return make_view(static_cast<const float*>(data_.data()), channels(), rows(), cols());
  }
  /// The whole map as a writable view (C, rows, cols).
  [[nodiscard]] strided_view<float, 3> mutable_view() noexcept { return make_view(data_.data(), channels(), rows(), cols()); }

  /// What a SearchPolicy sees (FILM_SPEC §3): this map, its channel classes and the target.
  /// @param max_channels only the first min(max_channels, channels()) channels are shown (an agent
  ///        that maps classes the policy should not read, e.g. agent_config::reparse_alternatives).
  [[nodiscard]] search_input make_search_input(class_id target, std::size_t decision = 0, std::size_t env_steps = 0,
                                               std::size_t max_channels = static_cast<std::size_t>(-1)) const noexcept {
    const std::size_t shown = max_channels < channels() ? max_channels : channels();
    search_input in;
    in.map = make_view(static_cast<const float*>(data_.data()), shown, rows(), cols());
    in.channel_classes = channel_classes_.data();
    in.channel_count = shown;
    in.target = target;
    in.decision = decision;
    in.env_steps = env_steps;
    return in;
  }

  /// Element-wise max of this map and `other` (same shape), FILM's aggregation (FILM_SPEC §1.8).
  /// NaN in this map is replaced by the other value. @throws std::invalid_argument on shape mismatch
  /// or a non-contiguous `other`.
  void merge_max(::film::map_view other) {
    detail::require(other.shape[0] == channels() && other.shape[1] == rows() && other.shape[2] == cols(),
                    "film::semantic_map::merge_max(): other shape ", other.shape[0], "x", other.shape[1], "x",
                    other.shape[2], ", expected ", channels(), "x", rows(), "x", cols());
    detail::require(other.is_contiguous(), "film::semantic_map::merge_max(): other must be contiguous");
    const std::size_t n = data_.size();
    float* FILM_RESTRICT d = data_.data();
    const float* FILM_RESTRICT s = other.data;
    for (std::size_t i = 0; i < n; ++i) d[i] = d[i] > s[i] ? d[i] : s[i];
  }

  /// FILM's location marks (FILM_SPEC §1.9): clears the `agent` channel, then sets the block of rows
  /// r−half … r+half, cols c−half … c+half (clipped) to 1 in both `agent` and `visited`. FILM uses
  /// half = 2 every step (5 × 5) and half = 1 at episode start. A cell off the map only clears `agent`.
  void mark_agent(cell at, std::size_t half = 2) noexcept {
    float* cur = channel_data(channel::agent);
    float* vis = channel_data(channel::visited);
    std::fill(cur, cur + plane_size(), 0.0f);
    const auto h = static_cast<std::int64_t>(half);
    const std::int64_t r0 = std::max<std::int64_t>(0, at.row - h);
    const std::int64_t r1 = std::min<std::int64_t>(static_cast<std::int64_t>(rows()) - 1, at.row + h);
    const std::int64_t c0 = std::max<std::int64_t>(0, at.col - h);
    const std::int64_t c1 = std::min<std::int64_t>(static_cast<std::int64_t>(cols()) - 1, at.col + h);
    for (std::int64_t r = r0; r <= r1; ++r)
      for (std::int64_t c = c0; c <= c1; ++c) {
        const auto i = static_cast<std::size_t>(r) * cols() + static_cast<std::size_t>(c);
        cur[i] = 1.0f;
        vis[i] = 1.0f;
      }
  }
  /// mark_agent at the cell of `pose`.
  void mark_agent(const pose2& pose, std::size_t half = 2) noexcept { mark_agent(geometry_.to_cell(pose), half); }

 private:
  grid_geometry geometry_;
  std::vector<class_id> categories_;
  std::vector<class_id> channel_classes_;
  tensor_f<3> data_;
};

FILM_END_NAMESPACE
