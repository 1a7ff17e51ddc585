/// @file
/// The reusable state of the fast-marching solver: structure-of-arrays over a padded grid.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <film/config.hpp>
#include <film/core/errors.hpp>
#include <film/core/grid_geometry.hpp>
#include <film/fmm/queue.hpp>

FILM_BEGIN_NAMESPACE

namespace detail {
/// Cell states of the solver (the same four as scikit-fmm's marcher).
inline constexpr std::uint8_t fmm_far = 0;     ///< not yet reached
inline constexpr std::uint8_t fmm_narrow = 1;  ///< in the queue, tentative value
inline constexpr std::uint8_t fmm_frozen = 2;  ///< final value
inline constexpr std::uint8_t fmm_mask = 3;    ///< blocked, or the 2-cell padding border
/// Width of the blocked border around the grid: the second-order stencil looks two cells away,
/// so with this border the solver never tests bounds.
inline constexpr std::size_t fmm_border = 2;
}  // namespace detail

template <class Queue>
class fmm_workspace;

namespace detail {
template <class Queue, int Order, bool Speed>
struct fmm_marcher;
template <class Queue>
struct fmm_core;
template <class Queue, class Cursor>
struct march_commit;
}  // namespace detail

/// Caller-owned state of `fast_marching()` for one grid size: distances (double), cell states
/// (uint8), optional inverse squared speeds, query marks, the tie group and the queue, all over
/// the grid padded by a 2-cell blocked border (structure of arrays, no per-cell objects).
///
/// Construct once per map size and pass to every solve: a solve allocates nothing unless the
/// workspace is resized to a larger grid. After a solve, `value()` reads the result in O(1).
/// Not thread-safe: one workspace per concurrent solve.
/// @tparam Queue narrow-band queue policy: `heap_queue` (exact, 4-ary, the default),
///   `binary_heap_queue` (exact) or `untidy_queue` (O(1), approximate ordering), see
///   film/fmm/queue.hpp.
template <class Queue = heap_queue>
class fmm_workspace {
 public:
  /// An empty workspace; call `resize()` (or let `fast_marching()` reject it) before use.
  fmm_workspace() = default;
  /// A workspace for `rows × cols` grids. @throws std::invalid_argument if either is 0 or the
  /// padded grid has 2^32 cells or more.
  fmm_workspace(std::size_t rows, std::size_t cols) { resize(rows, cols); }

  /// Sets the grid size to `rows × cols` cells; allocates only when the padded grid grows.
  /// @throws std::invalid_argument if rows or cols is 0 or the padded grid has >= 2^32 cells.
  void resize(std::size_t rows, std::size_t cols) {
    detail::require(rows > 0 && cols > 0, "film::fmm_workspace::resize(): rows and cols must be > 0, got ", rows,
                    " x ", cols);
    const std::size_t pr = rows + 2 * detail::fmm_border;
    const std::size_t pc = cols + 2 * detail::fmm_border;
    detail::require(rows < (std::size_t{1} << 31) && cols < (std::size_t{1} << 31) &&
                        pr * pc < std::size_t{std::numeric_limits<std::uint32_t>::max()},
                    "film::fmm_workspace::resize(): grid ", rows, " x ", cols, " too large (padded size must be < 2^32)");
    rows_ = rows;
    cols_ = cols;
    stride_ = pc;
    const std::size_t n = pr * pc;
    if (dist_.size() < n) {
      dist_.resize(n);
      state_.resize(n, detail::fmm_mask);
      negative_.resize(n, 0);
      query_.resize(n, 0);
      group_.resize(n);
      if constexpr (Queue::exact) order_.resize(n);
    }
    std::fill(state_.begin(), state_.begin() + static_cast<std::ptrdiff_t>(n), detail::fmm_mask);
    queue_.reset(n, 1.0);
    last_ = {};
  }

  /// Number of grid rows.
  [[nodiscard]] std::size_t rows() const noexcept { return rows_; }
  /// Number of grid columns.
  [[nodiscard]] std::size_t cols() const noexcept { return cols_; }

  /// The last solve's value at (row, col): distance (or travel time) for a frozen cell, +inf for
  /// a cell that is blocked, unreachable, or was not reached before an early exit or the cap.
  /// @pre row < rows(), col < cols().
  [[nodiscard]] double value(std::size_t row, std::size_t col) const noexcept {
    FILM_ASSERT(row < rows_ && col < cols_, "film::fmm_workspace::value(): cell off the grid");
    const std::size_t p = index(row, col);
    return state_[p] == detail::fmm_frozen ? dist_[p] : std::numeric_limits<double>::infinity();
  }
  /// `value(c.row, c.col)`; +inf for a cell off the grid.
  [[nodiscard]] double value(cell c) const noexcept {
    if (c.row < 0 || c.col < 0 || static_cast<std::size_t>(c.row) >= rows_ || static_cast<std::size_t>(c.col) >= cols_)
      return std::numeric_limits<double>::infinity();
    return value(static_cast<std::size_t>(c.row), static_cast<std::size_t>(c.col));
  }
  /// True when the last solve froze (gave a final value to) (row, col). @pre on the grid.
  [[nodiscard]] bool frozen(std::size_t row, std::size_t col) const noexcept {
    return state_[index(row, col)] == detail::fmm_frozen;
  }

 private:
  template <class Q, int Order, bool Speed>
  friend struct detail::fmm_marcher;
  template <class Q>
  friend struct detail::fmm_core;
  template <class Q, class Cursor>
  friend struct detail::march_commit;

  [[nodiscard]] std::size_t index(std::size_t row, std::size_t col) const noexcept {
    return (row + detail::fmm_border) * stride_ + col + detail::fmm_border;
  }

  std::size_t rows_ = 0;
  std::size_t cols_ = 0;
  std::size_t stride_ = 0;
  std::vector<double> dist_;            // signed value of narrow and frozen cells
  std::vector<std::uint8_t> state_;     // detail::fmm_* states
  std::vector<std::uint8_t> negative_;  // phi fronts: 1 where phi <= epsilon (negative root)
  std::vector<std::uint8_t> query_;     // 1 at query cells during a solve, 0 otherwise
  std::vector<double> inv_speed2_;      // 1 / speed^2 (only sized when a speed field is used)
  std::vector<std::uint32_t> group_;    // cells frozen together (equal keys), one entry per cell
  std::vector<std::uint32_t> order_;    // exact queue: the group in which a frozen cell froze (0 = sources)
  std::uint32_t groups_ = 0;            // exact queue: groups frozen so far in this solve
  std::size_t frozen_lo_ = 0, frozen_hi_ = 0;  // exact queue: lowest / highest padded index frozen (lo > hi: none)
  Queue queue_;
  // What the last solve was, for fast_marching_resume(): it resumes only a solve from sources (no
  // phi, no speed, no heuristic) with the same options and the same sources (frozen at 0, as many).
  struct last_solve {
    bool resumable = false;
    int order = 0;
    double dx = 0.0, max_distance = 0.0;
    bool unblock_sources = false, skfmm_rule = false;
    std::size_t source_cells = 0;  // distinct source cells it froze at 0
  } last_;
  std::size_t source_cells_ = 0;  // the current solve's distinct source cells
};

FILM_END_NAMESPACE
