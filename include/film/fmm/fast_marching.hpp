/// @file
/// The fast marching method (Sethian 1996, "A fast marching level set method for monotonically
/// advancing fronts", PNAS 93) on a 2-D grid with a 4-neighbour stencil, first- and second-order
/// upwind schemes, obstacle mask, optional speed field, early exit and a distance cap.
///
/// FILM calls scikit-fmm's `skfmm.distance` (order 2) on its 242² traversable map at every
/// decision (FILM_SPEC §2.5). With an exact queue (`heap_queue`, `binary_heap_queue`) this solver
/// reproduces scikit-fmm's scheme (the quadratic update, its order-2 fallback, the "jump" update of
/// the cell two steps away, the freezing of equal keys as one group, the `narrow` cap), so its
/// values agree with scikit-fmm to rounding; tests/fmm/skfmm_oracle.py checks this on real floor
/// plans.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <limits>
#include <optional>
#include <span>
#include <utility>

#include <film/config.hpp>
#include <film/core/errors.hpp>
#include <film/core/grid_geometry.hpp>
#include <film/core/strided_view.hpp>
#include <film/fmm/queue.hpp>
#include <film/fmm/workspace.hpp>

FILM_BEGIN_NAMESPACE

/// How a solve ended.
enum class fmm_status : std::uint8_t {
  complete,        ///< every reachable cell has its final value
  queries_frozen,  ///< early exit: every (traversable) query cell has its final value
  capped,          ///< stopped at `fmm_options::max_distance` (cells beyond are +inf)
  no_source,       ///< nothing to march from: no source on a traversable cell / no zero contour of phi
};

/// Solver settings.
struct fmm_options {
  /// Upwind scheme: 1 (first order) or 2 (second order where the second upwind neighbour is
  /// frozen and monotone, first order otherwise — scikit-fmm's rule; its default and FILM's).
  int order = 2;
  /// Cell edge length, in the distance unit of the result (1 = cells, 0.05 = metres on FILM's map).
  double dx = 1.0;
  /// Distance cap (the same unit as the result): the march stops when the smallest queued value
  /// exceeds it, like scikit-fmm's `narrow`; +inf = no cap. Must be > 0.
  double max_distance = std::numeric_limits<double>::infinity();
  /// FMM*: order the queue by value + straight-line lower bound to the query cells' bounding
  /// box (A*-like), so an early exit freezes only a narrow band toward the queries. Values are then
  /// approximate (cells can freeze before a cheaper upwind neighbour); see docs/fmm.md for the
  /// measured error. Requires query cells.
  bool heuristic = false;
  /// Weight w in (0, 1] of the FMM* lower bound (key = value + w · straight-line bound). Smaller w
  /// freezes more cells and is more exact; w → 0 is plain FMM order. docs/fmm.md lists the trade-off.
  double heuristic_weight = 0.5;
  /// Treat source cells as traversable even where the mask or a zero speed blocks them, as FILM's
  /// masked-array assignment `phi[goal] = 0` does (FILM_SPEC §2.5). When false such sources are ignored.
  bool unblock_sources = false;
  /// Second-order monotonicity test of scikit-fmm (true, the default): the second upwind
  /// neighbour d2 is used when `(d2 <= d1 && d1 >= 0) || (d2 >= d1 && d1 <= 0)`. When the first
  /// neighbour is a source (d1 == 0) this accepts any d2 >= 0, which lowers the value of a cell
  /// next to a source whose far side froze first (multi-cell goals; cells of one bucket with the
  /// untidy queue). scikit-fmm also keeps d2 of the first direction when the second direction
  /// wins without a usable second neighbour. false: the textbook rule — d2 always belongs to d1's
  /// direction and the test follows the cell's own sign (`d2 <= d1` outside the front, `d2 >= d1`
  /// inside); results then differ from scikit-fmm near such cells. Use false with `untidy_queue`.
  bool skfmm_rule = true;
  /// Early exit at the queries' level (false: stop as soon as the last query cell freezes). true:
  /// once every query cell is frozen, go on until every cell whose value is not above the largest
  /// query value L is frozen (the sublevel set {u ≤ L}), stopping at the first queue entry above L
  /// (with the untidy queues: the first bucket whose lower edge is above L). A decision that compares
  /// other cells' values with a query's — FILM's short-term goal compares its 9 candidates with the
  /// agent's cell — then needs only that cell as query: cells left unfrozen (+inf in the workspace)
  /// are known to be above L. Not with `heuristic` (its keys are not values).
  bool complete_query_level = false;
};

/// One problem for `fast_marching()`. Every view is H×W (the workspace's size) or empty.
/// Exactly one of `sources` and `phi` is used: `phi` when it is non-empty.
struct fmm_problem {
  /// Traversable mask, nonzero = traversable; empty = every cell traversable.
  const_mask_view traversable{};
  /// Speed per cell (> 0, finite); 0 = blocked; empty = unit speed. With a speed field the result
  /// is travel time (distance / speed), unsigned.
  strided_view<const double, 2> speed{};
  /// Cells at distance 0.
  std::span<const cell> sources{};
  /// A level-set function (scikit-fmm's `phi`): the result is the signed distance to its zero
  /// contour, linearly interpolated between cells of opposite sign; cells with phi == 0 are at 0.
  strided_view<const double, 2> phi{};
  /// Early exit: stop once all traversable query cells are frozen. Empty = solve everything.
  std::span<const cell> queries{};
};

/// What a solve did.
struct fmm_result {
  fmm_status status = fmm_status::no_source;
  std::size_t frozen = 0;     ///< cells with a final (finite) value
  std::size_t unreached = 0;  ///< traversable cells left at +inf (unreachable, or beyond an early exit/cap)
  std::size_t blocked = 0;    ///< blocked cells (+inf)
  double max_value = 0.0;     ///< largest |value| among frozen cells (FILM fills unreachable cells with this + 1)
  /// Cells whose values fast_marching_resume() kept from the workspace's previous solve (0: the
  /// march started from the sources).
  std::size_t kept = 0;
};

namespace detail {

/// A queue without `cursor()`: its member functions in the cursor's shape. Internal.
template <class Queue>
struct member_cursor {
  Queue& queue;
  [[nodiscard]] bool empty() const noexcept { return queue.empty(); }
  [[nodiscard]] double top_key() const noexcept { return queue.top_key(); }
  void push(std::uint32_t cell, double key) noexcept { queue.push(cell, key); }
  void update(std::uint32_t cell, double key) noexcept { queue.update(cell, key); }
  void lower(std::uint32_t cell, double old_key, double new_key) noexcept { queue.lower(cell, old_key, new_key); }
  std::uint32_t pop(double& key) noexcept { return queue.pop(key); }
};
/// The queue's cursor (its state in locals), or its member functions. Internal.
template <class Queue>
auto queue_cursor(Queue& queue) noexcept {
  if constexpr (requires { queue.cursor(); })
    return queue.cursor();
  else
    return member_cursor<Queue>{queue};
}
/// Hands a cursor's state back to its queue (nothing to do for `member_cursor`). Internal.
template <class Queue, class Cursor>
void queue_commit(Queue& queue, const Cursor& cursor) noexcept {
  if constexpr (requires { queue.commit(cursor); }) queue.commit(cursor);
}

/// Hands a march's locals back when it returns: the queue's cursor, the frozen count and
/// largest value, and (exact queue) the freezing-order counters. Internal.
template <class Queue, class Cursor>
struct march_commit {
  fmm_workspace<Queue>& ws;
  Cursor& cursor;
  std::size_t& frozen_out;
  const std::size_t& frozen;
  double& max_value_out;
  const double& max_value;
  const std::uint32_t& groups;
  const std::size_t& frozen_lo;
  const std::size_t& frozen_hi;
  ~march_commit() {
    queue_commit(ws.queue_, cursor);
    frozen_out = frozen;
    max_value_out = max_value;
    ws.groups_ = groups;
    ws.frozen_lo_ = frozen_lo;
    ws.frozen_hi_ = frozen_hi;
  }
};

/// The marching loop for one (queue, order, speed) combination. Internal.
template <class Queue, int Order, bool Speed>
struct fmm_marcher {
  fmm_workspace<Queue>& ws;
  const fmm_options& opt;
  double idx2;           // 1 / dx^2
  bool signed_front;     // negative_ is meaningful
  bool heuristic;
  bool skfmm_rule;
  double h_scale = 0.0;  // dx / max speed
  double level = std::numeric_limits<double>::infinity();  // complete_query_level: stop above this key
  std::int64_t q_rmin = 0, q_rmax = 0, q_cmin = 0, q_cmax = 0;

  static constexpr double max_double = std::numeric_limits<double>::max();

  /// scikit-fmm's point update of cell `p` from the frozen cells among `s` (states) and `d`
  /// (values); 0 = no real root. At order 2 a negative discriminant falls back to the first-order
  /// update, as scikit-fmm does.
  [[nodiscard]] double update(const std::uint8_t* FILM_RESTRICT s, const double* FILM_RESTRICT d,
                              std::size_t p) const noexcept {
    if constexpr (Order == 2) {
      const double v = update_order<2>(s, d, p);
      return v != 0.0 ? v : update_order<1>(s, d, p);
    } else {
      return update_order<1>(s, d, p);
    }
  }
  /// The same on the workspace's arrays.
  [[nodiscard]] double update(std::size_t p) const noexcept { return update(ws.state_.data(), ws.dist_.data(), p); }

  template <int O>
  [[nodiscard]] double update_order(const std::uint8_t* FILM_RESTRICT s, const double* FILM_RESTRICT d,
                                    std::size_t p) const noexcept {
    const std::ptrdiff_t offs[2] = {static_cast<std::ptrdiff_t>(ws.stride_), 1};
    double a = 0.0, b = 0.0, c = 0.0;
    const bool negative = signed_front && ws.negative_[p] != 0;
    for (std::ptrdiff_t off : offs) {
      double v1 = max_double;
      double v2 = max_double;
      for (std::ptrdiff_t j = -1; j <= 1; j += 2) {
        const std::size_t n = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(p) + j * off);
        if (s[n] != fmm_frozen) continue;
        const double dn = d[n];
        if (!(std::fabs(dn) < std::fabs(v1))) continue;
        v1 = dn;
        if (!skfmm_rule) v2 = max_double;  // textbook: v2 belongs to v1's direction
        if constexpr (O == 2) {
          // Like scikit-fmm, v2 is not reset when the other direction later wins without a
          // usable second neighbour.
          const std::size_t n2 = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(p) + 2 * j * off);
          if (s[n2] == fmm_frozen) {
            const double d2 = d[n2];
            const bool monotone = skfmm_rule ? ((d2 <= v1 && v1 >= 0.0) || (d2 >= v1 && v1 <= 0.0))
                                             : (negative ? d2 >= v1 : d2 <= v1);
            if (monotone) v2 = d2;
          }
        }
      }
      if (O == 2 && v2 < max_double) {
        constexpr double aa = 9.0 / 4.0;
        constexpr double one_third = 1.0 / 3.0;
        const double tp = one_third * (4 * v1 - v2);
        a += idx2 * aa;
        b -= idx2 * 2 * aa * tp;
        c += idx2 * aa * (tp * tp);
      } else if (v1 < max_double) {
        a += idx2;
        b -= idx2 * 2 * v1;
        c += idx2 * (v1 * v1);
      }
    }
    if constexpr (Speed)
      c -= ws.inv_speed2_[p];
    else
      c -= 1.0;
    const double det = b * b - 4 * a * c;
    if (!(det > 0.0)) return 0.0;
    if (negative) return (-b - std::sqrt(det)) / 2.0 / a;
    return (-b + std::sqrt(det)) / 2.0 / a;
  }

  [[nodiscard]] double key(double value, std::size_t p) const noexcept {
    const double v = std::fabs(value);
    if (!heuristic) return v;
    const auto r = static_cast<std::int64_t>(p / ws.stride_) - static_cast<std::int64_t>(fmm_border);
    const auto c = static_cast<std::int64_t>(p % ws.stride_) - static_cast<std::int64_t>(fmm_border);
    const std::int64_t dr = r < q_rmin ? q_rmin - r : (r > q_rmax ? r - q_rmax : 0);
    const std::int64_t dc = c < q_cmin ? q_cmin - c : (c > q_cmax ? c - q_cmax : 0);
    return v + h_scale * std::sqrt(static_cast<double>(dr * dr + dc * dc));
  }

  /// Runs the march from the frozen cells already in the workspace. Returns the status.
  /// The workspace's arrays, the queue's state (its cursor) and the counters live in locals and
  /// are handed back on return: a state byte store would otherwise make the compiler reload every
  /// array pointer from the workspace.
  fmm_status march(std::size_t& frozen_out, std::size_t queries_left, double& max_value_out) noexcept {
    auto q = queue_cursor(ws.queue_);
    std::size_t frozen = frozen_out;
    double max_value = max_value_out;
    std::uint32_t groups = ws.groups_;
    std::size_t frozen_lo = ws.frozen_lo_, frozen_hi = ws.frozen_hi_;
    const march_commit<Queue, decltype(q)> commit{ws, q, frozen_out, frozen, max_value_out, max_value,
                                                  groups, frozen_lo, frozen_hi};
    std::uint8_t* FILM_RESTRICT st = ws.state_.data();
    double* FILM_RESTRICT d = ws.dist_.data();
    std::uint32_t* FILM_RESTRICT order = Queue::exact ? ws.order_.data() : nullptr;
    // The group of cells frozen together, in the workspace's buffer of one entry per cell (a
    // group never holds a cell twice): no vector growth test on the march's path.
    std::uint32_t* FILM_RESTRICT group = ws.group_.data();
    const std::uint8_t* FILM_RESTRICT qm = ws.query_.data();
    const std::ptrdiff_t offs[4] = {-static_cast<std::ptrdiff_t>(ws.stride_), static_cast<std::ptrdiff_t>(ws.stride_),
                                    -1, 1};
    const double cap = opt.max_distance;
    // The queued cell n's value becomes dn: any key change for the exact queue; for the untidy
    // ones only a lower value (the untidy queue may freeze a cell slightly above a queued
    // neighbour, and recomputing from it must not raise that neighbour).
    const auto requeue = [&](std::size_t n, double dn) noexcept {
      if (dn == 0.0) return;
      if constexpr (Queue::exact) {
        q.update(static_cast<std::uint32_t>(n), key(dn, n));
      } else {
        if (!(std::fabs(dn) < std::fabs(d[n]))) return;
        q.lower(static_cast<std::uint32_t>(n), key(d[n], n), key(dn, n));
      }
      d[n] = dn;
    };
    while (!q.empty()) {
      double k = 0.0;
      const std::uint32_t p = q.pop(k);
      const double v = std::fabs(d[p]);
      if (k > level) {  // complete_query_level: every cell up to the queries' level is frozen
        st[p] = fmm_far;
        return fmm_status::queries_frozen;
      }
      if (v > cap) {
        st[p] = fmm_far;  // back out of the band; reported as +inf
        return fmm_status::capped;
      }
      std::size_t group_size = 0;
      st[p] = fmm_frozen;
      group[group_size++] = p;
      if constexpr (Queue::exact) {
        // scikit-fmm freezes every cell whose key equals the popped one before updating any
        // neighbour, which makes the result independent of the heap's tie order.
        while (!q.empty() && q.top_key() == k) {
          double k2 = 0.0;
          const std::uint32_t p2 = q.pop(k2);
          st[p2] = fmm_frozen;
          group[group_size++] = p2;
        }
        ++groups;  // the freezing order, for fast_marching_resume()
      }
      bool done = false;
      for (std::size_t i = 0; i < group_size; ++i) {
        const std::uint32_t g = group[i];
        if constexpr (Queue::exact) {
          order[g] = groups;
          frozen_lo = g < frozen_lo ? g : frozen_lo;  // the rows fast_marching_resume() visits
          frozen_hi = g > frozen_hi ? g : frozen_hi;
        }
        const double vg = std::fabs(d[g]);
        if (vg > max_value) max_value = vg;
        if (qm[g] != 0 && --queries_left == 0) done = true;
      }
      frozen += group_size;
      if (done) {
        if (!opt.complete_query_level) return fmm_status::queries_frozen;
        level = max_value;  // not below any query's value
      }
      for (std::size_t i = 0; i < group_size; ++i) {
        const auto g = static_cast<std::ptrdiff_t>(group[i]);
        for (std::ptrdiff_t off : offs) {
          const auto n = static_cast<std::size_t>(g + off);
          const std::uint8_t sn = st[n];
          if (sn == fmm_narrow) {
            requeue(n, update(st, d, n));
          } else if (sn == fmm_far) {
            const double dn = update(st, d, n);
            if (dn != 0.0) {
              d[n] = dn;
              st[n] = fmm_narrow;
              q.push(static_cast<std::uint32_t>(n), key(dn, n));
            }
          } else if (Order == 2 && sn == fmm_frozen) {
            // The second-order stencil of the cell two steps away now includes g: update it.
            const auto n2 = static_cast<std::size_t>(g + 2 * off);
            if (st[n2] == fmm_narrow) requeue(n2, update(st, d, n2));
          }
        }
      }
    }
    return fmm_status::complete;
  }
};

/// Number of `fmm_mask` cells among `s[0, n)`, with byte-sized partial sums (gcc vectorises them).
inline std::size_t count_blocked(const std::uint8_t* FILM_RESTRICT s, std::size_t n) noexcept {
  std::size_t count = 0;
  for (std::size_t c0 = 0; c0 < n; c0 += 255) {
    const std::size_t e = n - c0 < 255 ? n : c0 + 255;
    std::uint8_t part = 0;
    for (std::size_t c = c0; c < e; ++c) part = static_cast<std::uint8_t>(part + (s[c] == fmm_mask));
    count += part;
  }
  return count;
}

/// States of one contiguous mask row: `s[c] = fmm_far` where `m[c] != 0`, else `fmm_mask`; returns
/// the number of `fmm_mask` cells, so the set-up does not read the states a second time to count
/// them. On x86-64, 16 cells per step with SSE2 (part of the base instruction set): gcc 12 does
/// not vectorise the byte loop at -O2, where it took 28.6 µs per 240² solve against 3.7 µs at -O3
/// (thirteenth session, docs/fmm.md). Elsewhere the byte loop with byte-sized partial sums.
inline std::size_t mask_states(const std::uint8_t* FILM_RESTRICT m, std::uint8_t* FILM_RESTRICT s,
                               std::size_t n) noexcept {
  static_assert(fmm_far == 0 && fmm_mask == 3, "the branch-free state below");
  std::size_t count = 0, c = 0;
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128(), three = _mm_set1_epi8(static_cast<char>(fmm_mask));
  while (c + 16 <= n) {
    __m128i blocked = zero;  // per byte: blocked cells seen, at most 255 steps
    for (int k = 0; k < 255 && c + 16 <= n; ++k, c += 16) {
      const __m128i is_zero = _mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(m + c)), zero);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(s + c), _mm_and_si128(is_zero, three));
      blocked = _mm_sub_epi8(blocked, is_zero);  // is_zero is −1 per blocked byte
    }
    const __m128i sums = _mm_sad_epu8(blocked, zero);  // the bytes summed per 64-bit half
    count += static_cast<std::size_t>(_mm_cvtsi128_si32(sums)) +
             static_cast<std::size_t>(_mm_cvtsi128_si32(_mm_unpackhi_epi64(sums, sums)));
  }
#endif
  for (std::size_t c0 = c; c0 < n; c0 += 255) {
    const std::size_t e = n - c0 < 255 ? n : c0 + 255;
    std::uint8_t part = 0;
    for (c = c0; c < e; ++c) {
      const auto b = static_cast<std::uint8_t>(m[c] == 0);
      s[c] = static_cast<std::uint8_t>(b * 3);
      part = static_cast<std::uint8_t>(part + b);
    }
    count += part;
  }
  return count;
}

/// out[c] = frozen ? dist[c] : +inf for one contiguous row of n cells, 32 cells at a time: a block
/// of frozen cells only is a plain copy, one without frozen cells a fill (the common cases on
/// rooms: large reached, blocked or unreached areas), a mixed block a branch-free select on the
/// bits (vectorised by gcc; a fixed trip count, so no loop prologue).
inline void copy_frozen(const std::uint8_t* FILM_RESTRICT s, const double* FILM_RESTRICT d, double* FILM_RESTRICT out,
                        std::size_t n) noexcept {
  constexpr double inf = std::numeric_limits<double>::infinity();
  constexpr std::uint64_t inf_bits = std::bit_cast<std::uint64_t>(inf);
  constexpr std::uint64_t ones = 0x0101010101010101ull;
  constexpr std::size_t block = 32;
  const auto select = [&](std::size_t c) {
    const std::uint64_t keep = std::uint64_t{0} - static_cast<std::uint64_t>(s[c] == fmm_frozen);
    out[c] = std::bit_cast<double>((std::bit_cast<std::uint64_t>(d[c]) & keep) | (inf_bits & ~keep));
  };
  std::size_t c = 0;
  for (; c + block <= n; c += block) {
    // Per word of eight states: z has a zero byte per frozen cell (exact zero-byte test).
    bool all = true, none = true;
    for (std::size_t w = 0; w < block; w += 8) {
      std::uint64_t x = 0;
      std::memcpy(&x, s + c + w, 8);
      const std::uint64_t z = x ^ (ones * fmm_frozen);
      all = all && z == 0;
      none = none && ((z - ones) & ~z & (ones << 7)) == 0;
    }
    if (all) {
      std::memcpy(out + c, d + c, block * sizeof(double));
    } else if (none) {
      for (std::size_t k = 0; k < block; ++k) out[c + k] = inf;
    } else {
      for (std::size_t k = 0; k < block; ++k) select(c + k);
    }
  }
  for (; c < n; ++c) select(c);
}

template <class View>
inline void require_shape(const View& v, const char* name, std::size_t rows, std::size_t cols) {
  require(v.shape[0] == rows && v.shape[1] == cols, "film::fast_marching(): ", name, " has shape ", v.shape[0], " x ",
          v.shape[1], ", expected ", rows, " x ", cols, " (the workspace's size)");
}

/// Setup and dispatch of a solve (befriended by the workspace). Internal.
template <class Queue>
struct fmm_core {
  /// The untidy queue's march (sources, unit speed, textbook order-2 rule): the same scheme as
  /// `fmm_marcher::march` with raw pointers, closed-form updates and no recomputation of a
  /// neighbour whose upwind stencil did not change. Values are final in the same sense as
  /// `march` with this queue (each cell freezes at most one bucket early).
  template <int Order, bool Heuristic>
  static fmm_status fast_march(fmm_marcher<Queue, Order, false>& m, std::size_t& frozen_out, std::size_t queries_left,
                               double& max_value_out) noexcept {
    auto& ws = m.ws;
    auto q = ws.queue_.cursor();  // the queue's state in locals (registers), committed on return
    // The counters in locals too (through the references they were read-modify-writes in memory).
    std::size_t frozen = frozen_out;
    double max_value = max_value_out;
    const std::uint32_t groups = ws.groups_;  // exact queue only: kept as they are
    const std::size_t frozen_lo = ws.frozen_lo_, frozen_hi = ws.frozen_hi_;
    const march_commit<Queue, decltype(q)> commit{ws, q, frozen_out, frozen, max_value_out, max_value,
                                                  groups, frozen_lo, frozen_hi};
    std::uint8_t* FILM_RESTRICT st = ws.state_.data();
    double* FILM_RESTRICT d = ws.dist_.data();
    const std::uint8_t* FILM_RESTRICT qm = ws.query_.data();
    const auto stride = static_cast<std::ptrdiff_t>(ws.stride_);
    const std::ptrdiff_t offs[4] = {-stride, stride, -1, 1};
    const std::int64_t drs[4] = {-1, 1, 0, 0};
    const std::int64_t dcs[4] = {0, 0, -1, 1};
    static constexpr double inf = std::numeric_limits<double>::infinity();
    const double h = m.opt.dx;  // unit speed: one cell edge costs dx
    const double two_h2 = 2.0 * h * h;
    const double cap = m.opt.max_distance;
    double level = m.level;  // complete_query_level: stop at the first bucket above this
    constexpr bool heuristic = Heuristic;  // a template parameter: no dead row/col arithmetic
    const auto fv = [st, d](std::ptrdiff_t i) noexcept { return st[i] == fmm_frozen ? d[i] : inf; };
    // First order from the smaller frozen neighbour per axis (inf = none): the quadratic's root
    // in closed form, or the one-axis value when the other axis is too far behind to be upwind.
    const auto solve1 = [h, two_h2](double vx, double vy) noexcept {
      const double lo = vx < vy ? vx : vy;
      const double diff = (vx < vy ? vy : vx) - lo;
      if (!(diff < h)) return lo + h;
      return lo + 0.5 * (diff + std::sqrt(two_h2 - diff * diff));
    };
    // Order 2, one axis: t = v1 (weight 1) or, when the second upwind neighbour is frozen and not
    // above v1, t = (4 v1 - v2) / 3 (weight 9/4); weight 0 when the axis has no frozen neighbour.
    struct axis_term {
      double v1, t, w;
    };
    const auto term = [](double v1, double v2) noexcept {
      const bool second = v1 < inf && v2 <= v1;
      return axis_term{v1, second ? (4.0 * v1 - v2) * (1.0 / 3.0) : v1, v1 < inf ? (second ? 9.0 / 4.0 : 1.0) : 0.0};
    };
    // The same for a frozen v1 (< inf).
    const auto term_known = [](double v1, double v2) noexcept {
      const bool second = v2 <= v1;
      return axis_term{v1, second ? (4.0 * v1 - v2) * (1.0 / 3.0) : v1, second ? 9.0 / 4.0 : 1.0};
    };
    const auto axis = [&](std::ptrdiff_t n, std::ptrdiff_t ax) noexcept {
      const double a = fv(n - ax), b = fv(n + ax);
      return a <= b ? term(a, fv(n - 2 * ax)) : term(b, fv(n + 2 * ax));
    };
    // Order 2 from both axes: the quadratic solved relative to the smaller t (no cancellation at
    // large distances); one axis: t + h / sqrt(w); no real root: first order, as in `update()`.
    // `known`: x.w > 0 (x is the axis of a frozen neighbour), one test less.
    const auto combine = [h, h2 = h * h, &solve1]<bool known = false>(axis_term x, axis_term y) noexcept {
      const double lo = x.t < y.t ? x.t : y.t;
      if (known ? y.w == 0.0 : x.w == 0.0 || y.w == 0.0)
        return lo + ((known ? x.w : x.w + y.w) == 1.0 ? h : h * (2.0 / 3.0));
      // Relative to lo one axis has e = 0; with wh the other axis's weight, wl lo's and wa = wh + wl
      // the root is lo + e wh / wa + sqrt(h^2 / wa - e^2 wh wl / wa^2). The three weight factors
      // come from a table (wh, wl in {1, 9/4}): no division, and the dependency chain from the
      // neighbours' values to the root is e, e^2, one multiply, one subtract, the square root and
      // one add (the term lo + e wh / wa is computed alongside).
      struct factors {
        double high, cross, inv;  // wh / wa, wh wl / wa^2, 1 / wa
      };
      static constexpr factors f[4] = {{1.0 / 2.0, 1.0 / 4.0, 1.0 / 2.0},
                                       {4.0 / 13.0, 36.0 / 169.0, 4.0 / 13.0},
                                       {9.0 / 13.0, 36.0 / 169.0, 4.0 / 13.0},
                                       {1.0 / 2.0, 1.0 / 4.0, 2.0 / 9.0}};
      const bool x_low = x.t < y.t;
      const double diff = x.t - y.t;  // e^2 = diff^2: no fabs on the chain to the square root
      const double e = std::fabs(diff);
      const double wh = x_low ? y.w : x.w;
      const double wl = x_low ? x.w : y.w;
      const factors& k = f[2 * static_cast<int>(wh > 1.0) + static_cast<int>(wl > 1.0)];
      const double r = h2 * k.inv - diff * diff * k.cross;  // = discriminant / wa^2
      if (r > 0.0) return (lo + e * k.high) + std::sqrt(r);
      return solve1(x.v1, y.v1);
    };
    // The value of n from its frozen neighbours (any stencil).
    const auto value_at = [&](std::ptrdiff_t n) noexcept {
      if constexpr (Order == 1)
        return solve1(std::min(fv(n - stride), fv(n + stride)), std::min(fv(n - 1), fv(n + 1)));
      else
        return combine(axis(n, stride), axis(n, 1));
    };
    // The same when the neighbour p = n - off just froze at vp and is n's smaller neighbour on that
    // axis (the caller checked the cell beyond n): that axis needs no search.
    // `other` is the offset along the other axis.
    const auto value_from = [&](std::ptrdiff_t n, std::ptrdiff_t off, std::ptrdiff_t other, double vp) noexcept {
      if constexpr (Order == 1) {
        (void)off;
        return solve1(vp, std::min(fv(n - other), fv(n + other)));
      } else {
        return combine.template operator()<true>(term_known(vp, fv(n - 2 * off)), axis(n, other));
      }
    };
    // The value of a far cell n reached from p = n - off at vp: every freeze turns all its far
    // neighbours narrow, so p is n's only frozen neighbour.
    const auto value_reached = [&](std::ptrdiff_t n, std::ptrdiff_t off, double vp) noexcept {
      if constexpr (Order == 1) {
        (void)n, (void)off;
        return vp + h;
      } else {
        const double v2 = fv(n - 2 * off);
        return v2 <= vp ? (4.0 * vp - v2) * (1.0 / 3.0) + h * (2.0 / 3.0) : vp + h;
      }
    };
    // FMM*'s term of the key (the weighted straight-line bound to the queries' bounding box).
    const auto bound = [&](std::int64_t r, std::int64_t c) noexcept {
      const std::int64_t dr = r < m.q_rmin ? m.q_rmin - r : (r > m.q_rmax ? r - m.q_rmax : 0);
      const std::int64_t dc = c < m.q_cmin ? m.q_cmin - c : (c > m.q_cmax ? c - m.q_cmax : 0);
      return m.h_scale * std::sqrt(static_cast<double>(dr * dr + dc * dc));
    };
    const auto key = [&](double v, std::int64_t r, std::int64_t c) noexcept {
      if constexpr (!heuristic) {
        (void)r, (void)c;
        return v;
      } else {
        return v + bound(r, c);
      }
    };
    const auto lower = [&](std::ptrdiff_t n, double dn, std::int64_t r, std::int64_t c) noexcept {
      const double old = d[n];
      if (dn < old) {  // the untidy queue never raises a tentative value (see `march`)
        d[n] = dn;
        if constexpr (!heuristic) {
          (void)r, (void)c;
          q.lower(static_cast<std::uint32_t>(n), old, dn);
        } else {
          const double b = bound(r, c);
          q.lower(static_cast<std::uint32_t>(n), old + b, dn + b);
        }
      }
    };
    while (!q.empty()) {
      double k = 0.0;
      const std::uint32_t p = q.pop(k);
      const double vg = d[p];
      if (k > level) {  // the bucket's lower edge: every cell up to the queries' level is frozen
        st[p] = fmm_far;
        return fmm_status::queries_frozen;
      }
      if (vg > cap) {
        st[p] = fmm_far;  // back out of the band; reported as +inf
        return fmm_status::capped;
      }
      st[p] = fmm_frozen;
      ++frozen;
      max_value = vg > max_value ? vg : max_value;
      // queries_left is 0 once the queries are done or without queries: no query-mark load then.
      if (queries_left != 0 && qm[p] != 0 && --queries_left == 0) {
        if (!m.opt.complete_query_level) return fmm_status::queries_frozen;
        level = max_value;  // not below any query's value
      }
      std::int64_t r = 0, c = 0;
      if constexpr (heuristic) {
        r = static_cast<std::int64_t>(p / ws.stride_) - static_cast<std::int64_t>(fmm_border);
        c = static_cast<std::int64_t>(p % ws.stride_) - static_cast<std::int64_t>(fmm_border);
      }
      const auto pp = static_cast<std::ptrdiff_t>(p);
#pragma GCC unroll 4
      for (int dir = 0; dir < 4; ++dir) {
        const std::ptrdiff_t off = offs[dir];
        const std::ptrdiff_t n = pp + off;
        const std::uint8_t sn = st[n];
        if (sn == fmm_far) {
          const double dn = value_reached(n, off, vg);
          d[n] = dn;
          st[n] = fmm_narrow;
          q.push(static_cast<std::uint32_t>(n), key(dn, r + drs[dir], c + dcs[dir]));
        } else if (sn == fmm_narrow) {
          // p changes n's stencil only if it is now n's smaller neighbour on this axis.
          const std::ptrdiff_t o = n + off;
          if (st[o] == fmm_frozen && d[o] <= vg) continue;
          lower(n, value_from(n, off, dir < 2 ? 1 : stride, vg), r + drs[dir], c + dcs[dir]);
        } else if (Order == 2 && sn == fmm_frozen) {
          // p is now the second upwind neighbour of the narrow cell two steps away, through n:
          // it matters only if p is not above n (rare: p froze after n, out of order inside
          // one bucket) and n is that cell's upwind neighbour.
          const double dnf = d[n];
          const std::ptrdiff_t n2 = n + off;
          if (vg > dnf || st[n2] != fmm_narrow) continue;
          const std::ptrdiff_t o = n2 + off;
          if (st[o] == fmm_frozen && d[o] < dnf) continue;
          lower(n2, value_at(n2), r + 2 * drs[dir], c + 2 * dcs[dir]);
        }
      }
    }
    return fmm_status::complete;
  }

/// Marks the traversable query cells (each once); returns how many.
static std::size_t mark_queries(const fmm_problem& pb, fmm_workspace<Queue>& ws) noexcept {
  std::size_t n = 0;
  for (const cell& c : pb.queries) {
    const std::size_t p = ws.index(static_cast<std::size_t>(c.row), static_cast<std::size_t>(c.col));
    if (ws.state_[p] == fmm_mask || ws.query_[p] != 0) continue;
    ws.query_[p] = 1;
    ++n;
  }
  return n;
}
/// Clears the query marks (they are 0 outside a solve).
static void clear_queries(const fmm_problem& pb, fmm_workspace<Queue>& ws) noexcept {
  for (const cell& c : pb.queries) ws.query_[ws.index(static_cast<std::size_t>(c.row), static_cast<std::size_t>(c.col))] = 0;
}

/// The march from the band in the queue (run(), resume()): queries already frozen (sources, or
/// cells kept by a resume) count as done; with complete_query_level and every query done, the
/// march goes on up to their level. `max_value` holds the largest frozen |value| so far.
template <int Order, bool Speed>
static fmm_status march_from_band(fmm_marcher<Queue, Order, Speed>& m, const fmm_problem& pb, const fmm_options& opt,
                                  std::size_t& frozen, std::size_t queries_left, double& max_value) {
  auto& ws = m.ws;
  const std::uint8_t* FILM_RESTRICT st = ws.state_.data();
  const double* FILM_RESTRICT dist = ws.dist_.data();
  std::size_t already = 0;
  double already_level = 0.0;  // the largest |value| among them
  for (const cell& c : pb.queries) {
    const std::size_t p = ws.index(static_cast<std::size_t>(c.row), static_cast<std::size_t>(c.col));
    if (ws.query_[p] == 1 && st[p] == fmm_frozen) {
      ws.query_[p] = 2;  // counted once
      ++already;
      already_level = std::max(already_level, std::fabs(dist[p]));
    }
  }
  if (queries_left > 0 && already == queries_left && opt.complete_query_level) {
    m.level = already_level;  // every query is already final: march up to their level
    queries_left = already = 0;
  }
  if (queries_left > 0 && already == queries_left) return fmm_status::queries_frozen;
  if constexpr (!Queue::exact && !Speed && requires(Queue& qq) { qq.commit(qq.cursor()); }) {
    if (pb.phi.data == nullptr && !opt.skfmm_rule)
      return opt.heuristic ? fast_march<Order, true>(m, frozen, queries_left - already, max_value)
                           : fast_march<Order, false>(m, frozen, queries_left - already, max_value);
  }
  return m.march(frozen, queries_left - already, max_value);
}

template <int Order, bool Speed>
static fmm_result run(const fmm_problem& pb, const fmm_options& opt, fmm_workspace<Queue>& ws, double min_speed,
                   double max_speed, std::size_t blocked) {
  const std::size_t rows = ws.rows_, cols = ws.cols_, stride = ws.stride_;
  fmm_marcher<Queue, Order, Speed> m{ws, opt, 1.0 / opt.dx / opt.dx, pb.phi.data != nullptr, opt.heuristic,
                                    opt.skfmm_rule};
  std::uint8_t* FILM_RESTRICT st = ws.state_.data();
  double* FILM_RESTRICT dist = ws.dist_.data();
  fmm_result res;
  std::size_t frozen = 0;

  // Sources / phi front.
  ws.groups_ = 0;
  ws.frozen_lo_ = ws.state_.size();
  ws.frozen_hi_ = 0;
  if (pb.phi.data == nullptr) {
    for (const cell& c : pb.sources) {
      const std::size_t p = ws.index(static_cast<std::size_t>(c.row), static_cast<std::size_t>(c.col));
      if (st[p] == fmm_mask) {
        if (!opt.unblock_sources) continue;
        if constexpr (Speed) ws.inv_speed2_[p] = 1.0 / (max_speed * max_speed);
        --blocked;  // now a traversable source
      }
      if (st[p] != fmm_frozen) ++frozen;
      st[p] = fmm_frozen;
      dist[p] = 0.0;
      if constexpr (Queue::exact) {
        ws.order_[p] = 0;
        ws.frozen_lo_ = std::min(ws.frozen_lo_, p);
        ws.frozen_hi_ = std::max(ws.frozen_hi_, p);
      }
    }
    ws.source_cells_ = frozen;  // distinct source cells (fast_marching_resume() checks its sources against it)
  } else {
    const auto& phi = pb.phi;
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < cols; ++c) {
        const std::size_t p = ws.index(r, c);
        const double v = phi(r, c);
        ws.negative_[p] = v > std::numeric_limits<double>::epsilon() ? 0 : 1;
        if (st[p] != fmm_mask && v == 0.0) {
          st[p] = fmm_frozen;
          dist[p] = 0.0;
          ++frozen;
        }
      }
    const std::ptrdiff_t offs[2] = {static_cast<std::ptrdiff_t>(stride), 1};
    const double dxs[2] = {opt.dx, opt.dx};
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t c = 0; c < cols; ++c) {
        const std::size_t p = ws.index(r, c);
        if (st[p] != fmm_far) continue;
        const double vi = phi(r, c);
        double ld[2] = {0.0, 0.0};
        bool borders = false;
        for (std::size_t dim = 0; dim < 2; ++dim)
          for (std::ptrdiff_t j = -1; j <= 1; j += 2) {
            const std::size_t n = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(p) + j * offs[dim]);
            if (st[n] == fmm_mask) continue;
            const std::size_t nr = dim == 0 ? static_cast<std::size_t>(static_cast<std::ptrdiff_t>(r) + j) : r;
            const std::size_t nc = dim == 1 ? static_cast<std::size_t>(static_cast<std::ptrdiff_t>(c) + j) : c;
            const double vn = phi(nr, nc);
            if (vi * vn < 0.0) {
              borders = true;
              const double dd = dxs[dim] * vi / (vi - vn);
              if (ld[dim] == 0.0 || ld[dim] > dd) ld[dim] = dd;
            }
          }
        if (!borders) continue;
        double dsum = 0.0;
        for (double l : ld)
          if (l > 0.0) dsum += 1 / l / l;
        double dv = vi < 0.0 ? -std::sqrt(1 / dsum) : std::sqrt(1 / dsum);
        if constexpr (Speed) dv = std::fabs(dv * std::sqrt(ws.inv_speed2_[p]));  // distance -> time
        dist[p] = dv;
        st[p] = fmm_frozen;
        ++frozen;
      }
    if constexpr (Speed) m.signed_front = false;
  }

  // Queries.
  std::size_t queries_left = mark_queries(pb, ws);
  if (opt.heuristic) {
    m.h_scale = opt.heuristic_weight * opt.dx / max_speed;
    m.q_rmin = m.q_cmin = std::numeric_limits<std::int64_t>::max();
    m.q_rmax = m.q_cmax = std::numeric_limits<std::int64_t>::min();
    for (const cell& c : pb.queries) {
      m.q_rmin = std::min<std::int64_t>(m.q_rmin, c.row);
      m.q_rmax = std::max<std::int64_t>(m.q_rmax, c.row);
      m.q_cmin = std::min<std::int64_t>(m.q_cmin, c.col);
      m.q_cmax = std::max<std::int64_t>(m.q_cmax, c.col);
    }
  }

  if (frozen == 0) {
    res.status = fmm_status::no_source;
  } else {
    // Initial narrow band, in index order like scikit-fmm (the order does not change the values).
    const double key_step = (opt.dx / min_speed) * (opt.heuristic ? 2.0 : 1.0);
    if constexpr (requires { ws.queue_.reset(std::size_t{}, 1.0, st, fmm_frozen); })
      ws.queue_.reset(ws.state_.size(), key_step, st, fmm_frozen);  // pops skip frozen cells
    else
      ws.queue_.reset(ws.state_.size(), key_step);
    const std::ptrdiff_t offs4[4] = {-static_cast<std::ptrdiff_t>(stride), static_cast<std::ptrdiff_t>(stride), -1, 1};
    const auto seed_band = [&](std::size_t p) {
      if (st[p] != fmm_far) return;
      for (std::ptrdiff_t off : offs4)
        if (st[static_cast<std::size_t>(static_cast<std::ptrdiff_t>(p) + off)] == fmm_frozen) {
          st[p] = fmm_narrow;
          const double d = m.update(p);
          dist[p] = d;
          ws.queue_.push(static_cast<std::uint32_t>(p), m.key(d, p));
          return;
        }
    };
    if (pb.phi.data == nullptr) {
      for (const cell& c : pb.sources) {
        const std::size_t p = ws.index(static_cast<std::size_t>(c.row), static_cast<std::size_t>(c.col));
        if (st[p] != fmm_frozen) continue;
        for (std::ptrdiff_t off : offs4) seed_band(static_cast<std::size_t>(static_cast<std::ptrdiff_t>(p) + off));
      }
    } else {
      for (std::size_t r = 0; r < rows; ++r)
        for (std::size_t c = 0; c < cols; ++c) seed_band(ws.index(r, c));
    }
    double max_value = 0.0;
    res.status = march_from_band(m, pb, opt, frozen, queries_left, max_value);
    res.max_value = max_value;
  }

  // Clear the query marks; the counts follow from the set-up pass and the march (no pass over
  // the grid, so an early exit costs only the cells it touched plus the mask pass).
  clear_queries(pb, ws);
  res.frozen = frozen;
  res.blocked = blocked;
  res.unreached = rows * cols - blocked - frozen;
  return res;
}

/// The argument checks of a solve (every one throws std::invalid_argument naming the argument).
static void check(const fmm_problem& problem, const fmm_options& options, const fmm_workspace<Queue>& ws,
                  strided_view<double, 2> out) {
  const std::size_t rows = ws.rows(), cols = ws.cols();
  detail::require(rows > 0, "film::fast_marching(): the workspace is empty (construct it with rows, cols)");
  detail::require(options.order == 1 || options.order == 2, "film::fast_marching(): options.order ", options.order,
                  " must be 1 or 2");
  detail::require(std::isfinite(options.dx) && options.dx > 0.0, "film::fast_marching(): options.dx ", options.dx,
                  " must be finite and > 0");
  detail::require(options.max_distance > 0.0, "film::fast_marching(): options.max_distance ", options.max_distance,
                  " must be > 0 (+inf = no cap)");
  detail::require(!options.heuristic || (options.heuristic_weight > 0.0 && options.heuristic_weight <= 1.0),
                  "film::fast_marching(): options.heuristic_weight ", options.heuristic_weight, " must be in (0, 1]");
  detail::require(!options.heuristic || !options.complete_query_level,
                  "film::fast_marching(): options.complete_query_level cannot be combined with options.heuristic "
                  "(FMM* keys are not values)");
  detail::require(!options.heuristic || !problem.queries.empty(),
                  "film::fast_marching(): options.heuristic needs query cells (problem.queries is empty)");
  const grid_geometry g(rows, cols, 1.0);
  for (const cell& c : problem.sources)
    detail::require(g.contains(c), "film::fast_marching(): source (", c.row, ", ", c.col, ") is off the ", rows,
                    " x ", cols, " grid");
  for (const cell& c : problem.queries)
    detail::require(g.contains(c), "film::fast_marching(): query (", c.row, ", ", c.col, ") is off the ", rows,
                    " x ", cols, " grid");
  if (problem.traversable.data != nullptr) detail::require_shape(problem.traversable, "traversable", rows, cols);
  if (problem.speed.data != nullptr) detail::require_shape(problem.speed, "speed", rows, cols);
  if (problem.phi.data != nullptr) detail::require_shape(problem.phi, "phi", rows, cols);
  if (out.data != nullptr) detail::require_shape(out, "out", rows, cols);
}

static fmm_result solve(const fmm_problem& problem, const fmm_options& options, fmm_workspace<Queue>& ws,
                         strided_view<double, 2> out) {
  check(problem, options, ws, out);
  const std::size_t rows = ws.rows(), cols = ws.cols();
  ws.last_ = {};
  // Cell states from the mask (and speed); the padding border stays blocked.
  std::uint8_t* FILM_RESTRICT st = ws.state_.data();
  const bool speed = problem.speed.data != nullptr;
  if (speed && ws.inv_speed2_.size() < ws.state_.size()) ws.inv_speed2_.resize(ws.state_.size());
  double min_speed = 1.0, max_speed = 1.0;
  if (speed) {
    min_speed = std::numeric_limits<double>::infinity();
    max_speed = 0.0;
  }
  std::size_t blocked = 0;
  for (std::size_t r = 0; r < rows; ++r) {
    std::uint8_t* FILM_RESTRICT srow = st + ws.index(r, 0);
    bool counted = false;  // blocked cells of this row already counted
    if (problem.traversable.data != nullptr) {
      const std::uint8_t* FILM_RESTRICT m =
          problem.traversable.data + static_cast<std::ptrdiff_t>(r) * problem.traversable.strides[0];
      const std::ptrdiff_t ms = problem.traversable.strides[1];
      if (ms == 1 && !speed) {  // contiguous rows: states and count in one vectorisable pass
        blocked += detail::mask_states(m, srow, cols);
        counted = true;
      } else if (ms == 1) {
        for (std::size_t c = 0; c < cols; ++c) srow[c] = static_cast<std::uint8_t>((m[c] == 0) * 3);
      } else {
        for (std::size_t c = 0; c < cols; ++c)
          srow[c] = m[static_cast<std::ptrdiff_t>(c) * ms] != 0 ? detail::fmm_far : detail::fmm_mask;
      }
    } else {
      for (std::size_t c = 0; c < cols; ++c) srow[c] = detail::fmm_far;
    }
    if (speed) {
      double* inv = ws.inv_speed2_.data() + ws.index(r, 0);
      for (std::size_t c = 0; c < cols; ++c) {
        const double f = problem.speed(r, c);
        if (!(f >= 0.0) || !std::isfinite(f)) {
          for (std::size_t rr = 0; rr < rows; ++rr)  // leave the workspace consistent
            for (std::size_t cc = 0; cc < cols; ++cc) st[ws.index(rr, cc)] = detail::fmm_mask;
          detail::raise<std::invalid_argument>("film::fast_marching(): speed(", r, ", ", c, ") = ", f,
                                               " must be finite and >= 0 (0 = blocked)");
        }
        if (f == 0.0) {
          srow[c] = detail::fmm_mask;
        } else if (srow[c] != detail::fmm_mask) {
          inv[c] = 1.0 / (f * f);
          min_speed = f < min_speed ? f : min_speed;
          max_speed = f > max_speed ? f : max_speed;
        }
      }
    }
    if (!counted) blocked += detail::count_blocked(srow, cols);
    if (problem.phi.data != nullptr)
      for (std::size_t c = 0; c < cols; ++c)
        if (std::isnan(problem.phi(r, c)))
          detail::raise<std::invalid_argument>("film::fast_marching(): phi(", r, ", ", c, ") is NaN");
  }
  if (!(min_speed < std::numeric_limits<double>::infinity())) min_speed = max_speed = 1.0;  // nothing traversable

  fmm_result res;
  if (options.order == 1)
    res = speed ? run<1, true>(problem, options, ws, min_speed, max_speed, blocked)
                : run<1, false>(problem, options, ws, min_speed, max_speed, blocked);
  else
    res = speed ? run<2, true>(problem, options, ws, min_speed, max_speed, blocked)
                : run<2, false>(problem, options, ws, min_speed, max_speed, blocked);
  if (problem.phi.data == nullptr && !speed && !options.heuristic)
    ws.last_ = {true, options.order, options.dx, options.max_distance, options.unblock_sources, options.skfmm_rule,
                ws.source_cells_};
  copy_out(ws, out);
  return res;
}

/// out[r, c] = the workspace's value (frozen) or +inf, for a non-empty `out`.
static void copy_out(const fmm_workspace<Queue>& ws, strided_view<double, 2> out) {
  const std::size_t rows = ws.rows(), cols = ws.cols();
  const std::uint8_t* FILM_RESTRICT st = ws.state_.data();
  if (out.data != nullptr) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < rows; ++r) {
      const std::size_t p0 = ws.index(r, 0);
      const std::uint8_t* FILM_RESTRICT srow = st + p0;
      const double* FILM_RESTRICT drow = ws.dist_.data() + p0;
      double* FILM_RESTRICT o = out.data + static_cast<std::ptrdiff_t>(r) * out.strides[0];
      const std::ptrdiff_t os = out.strides[1];
      if (os == 1) {
        detail::copy_frozen(srow, drow, o, cols);
      } else {
        for (std::size_t c = 0; c < cols; ++c)
          o[static_cast<std::ptrdiff_t>(c) * os] = srow[c] == detail::fmm_frozen ? drow[c] : inf;
      }
    }
  }
}

/// The grid rows [begin, end) holding the exact march's frozen cells (fmm_workspace::frozen_lo_/hi_).
static std::pair<std::size_t, std::size_t> frozen_rows(const fmm_workspace<Queue>& ws) noexcept {
  if (ws.frozen_lo_ > ws.frozen_hi_) return {0, 0};
  return {ws.frozen_lo_ / ws.stride_ - fmm_border, ws.frozen_hi_ / ws.stride_ - fmm_border + 1};
}

/// fast_marching_resume(): see there. Exact queue only: the cells keep the group in which they
/// froze (fmm_workspace::order_), and the kept part of the march is cut by that order, not by value
/// (rounding lets an update give a cell a value an ulp below a group that froze before it).
static fmm_result resume(const fmm_problem& problem, const fmm_options& options, fmm_workspace<Queue>& ws,
                         strided_view<double, 2> out) {
  static_assert(Queue::exact,
                "film::fast_marching_resume() needs an exact queue (heap_queue, binary_heap_queue)");
  check(problem, options, ws, out);
  const auto& last = ws.last_;
  if (!last.resumable || problem.traversable.data == nullptr || problem.traversable.strides[1] != 1 ||
      problem.phi.data != nullptr || problem.speed.data != nullptr || options.heuristic || options.order != last.order ||
      options.dx != last.dx || options.max_distance != last.max_distance ||
      options.unblock_sources != last.unblock_sources || options.skfmm_rule != last.skfmm_rule)
    return solve(problem, options, ws, out);
  const std::size_t rows = ws.rows(), cols = ws.cols();
  const auto stride = static_cast<std::ptrdiff_t>(ws.stride_);
  const std::uint8_t* FILM_RESTRICT st = ws.state_.data();
  const double* FILM_RESTRICT dist = ws.dist_.data();
  const std::uint32_t* FILM_RESTRICT order = ws.order_.data();
  // The sources must be the last solve's: frozen at 0, as many distinct cells as it froze (query
  // marks as scratch).
  std::size_t distinct = 0;
  bool same_sources = true;
  for (const cell& c : problem.sources) {
    const std::size_t p = ws.index(static_cast<std::size_t>(c.row), static_cast<std::size_t>(c.col));
    if (st[p] != fmm_frozen || dist[p] != 0.0) {
      same_sources = false;
      break;
    }
    distinct += ws.query_[p] == 0;
    ws.query_[p] = 1;
  }
  for (const cell& c : problem.sources)
    ws.query_[ws.index(static_cast<std::size_t>(c.row), static_cast<std::size_t>(c.col))] = 0;
  if (!same_sources || distinct == 0 || distinct != last.source_cells) return solve(problem, options, ws, out);
  // The cells whose traversability changed, and the first group that froze a cell within 2 cells
  // (Chebyshev) of one: a march from the same sources on the new mask repeats the last one up to
  // that group (the update of a cell reads its neighbours up to 2 cells away along the axes), so
  // every cell frozen before it keeps its value.
  // Only rows within 2 of the last solve's frozen rows can hold such a cell.
  std::uint32_t cut = std::numeric_limits<std::uint32_t>::max();
  const auto [frozen_begin, frozen_end] = frozen_rows(ws);
  for (std::size_t r = frozen_begin < 2 ? 0 : frozen_begin - 2; r < std::min(rows, frozen_end + 2); ++r) {
    const std::uint8_t* FILM_RESTRICT m =
        problem.traversable.data + static_cast<std::ptrdiff_t>(r) * problem.traversable.strides[0];
    const std::uint8_t* FILM_RESTRICT s = st + ws.index(r, 0);
    unsigned any = 0;  // was blocked == is traversable now, for some cell (vectorised)
    for (std::size_t c = 0; c < cols; ++c) any |= static_cast<unsigned>((s[c] == fmm_mask) == (m[c] != 0));
    if (any == 0) continue;
    for (std::size_t c = 0; c < cols; ++c) {
      if ((s[c] == fmm_mask) != (m[c] != 0)) continue;
      const std::size_t p = ws.index(r, c);
      if (options.unblock_sources && st[p] == fmm_frozen && dist[p] == 0.0) continue;  // a source: traversable in both
      for (std::ptrdiff_t dr = -2; dr <= 2; ++dr)
        for (std::ptrdiff_t dc = -2; dc <= 2; ++dc) {
          const auto q = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(p) + dr * stride + dc);
          if (st[q] == fmm_frozen && order[q] < cut) cut = order[q];
        }
    }
  }
  if (cut == 0) return solve(problem, options, ws, out);
  const std::optional<fmm_result> res =
      options.order == 1 ? resume_march<1>(problem, options, ws, cut) : resume_march<2>(problem, options, ws, cut);
  if (!res) return solve(problem, options, ws, out);
  copy_out(ws, out);
  return *res;
}

/// The march of resume() from the cells that froze before group `cut`; nullopt if the band cannot
/// be rebuilt (then the workspace must be solved afresh).
template <int Order>
static std::optional<fmm_result> resume_march(const fmm_problem& problem, const fmm_options& options,
                                              fmm_workspace<Queue>& ws, std::uint32_t cut) {
  const std::size_t rows = ws.rows(), cols = ws.cols();
  const auto stride = static_cast<std::ptrdiff_t>(ws.stride_);
  std::uint8_t* FILM_RESTRICT st = ws.state_.data();
  double* FILM_RESTRICT dist = ws.dist_.data();
  const std::uint32_t* FILM_RESTRICT order = ws.order_.data();
  const auto mask_row = [&](std::size_t r) {
    return problem.traversable.data + static_cast<std::ptrdiff_t>(r) * problem.traversable.strides[0];
  };
  fmm_marcher<Queue, Order, false> m{ws, options, 1.0 / options.dx / options.dx, false, false, options.skfmm_rule};
  // When every query that is traversable now froze before the cut, an early exit stops at the
  // group that froze the last of them: keep the groups before it (and the sources), and the march
  // freezes that group again.
  if (!problem.queries.empty()) {
    bool all_kept = true;
    std::size_t counted = 0;
    std::uint32_t last_group = 0;
    for (const cell& c : problem.queries) {
      const auto r = static_cast<std::size_t>(c.row), cc = static_cast<std::size_t>(c.col);
      const std::size_t p = ws.index(r, cc);
      const bool source = options.unblock_sources && st[p] == fmm_frozen && dist[p] == 0.0;
      if (mask_row(r)[cc] == 0 && !source) continue;  // blocked now: not a query
      ++counted;
      if (st[p] == fmm_frozen && order[p] < cut)
        last_group = std::max(last_group, order[p]);
      else
        all_kept = false;
    }
    if (counted > 0 && all_kept) cut = std::max<std::uint32_t>(last_group, 1);
  }
  // Keep those cells (the sources have group 0); every other cell takes its state from the new mask
  // (rows without a frozen cell in one vectorised pass).
  std::size_t kept = 0, blocked = 0;
  double max_value = 0.0;
  std::uint32_t groups = 0;
  std::size_t kept_rows_begin = rows, kept_rows_end = 0;
  const auto [frozen_begin, frozen_end] = frozen_rows(ws);
  for (std::size_t r = 0; r < rows; ++r) {
    const std::uint8_t* FILM_RESTRICT mr = mask_row(r);
    const std::size_t p0 = ws.index(r, 0);
    if (r < frozen_begin || r >= frozen_end) {
      blocked += mask_states(mr, st + p0, cols);
      continue;
    }
    std::uint8_t* FILM_RESTRICT s = st + p0;
    const double* FILM_RESTRICT d = dist + p0;
    const std::uint32_t* FILM_RESTRICT o = order + p0;
    std::size_t row_kept = 0, row_blocked = 0;
    for (std::size_t c = 0; c < cols; ++c) {
      const bool keep = s[c] == fmm_frozen && o[c] < cut;
      row_kept += keep;
      row_blocked += !keep && mr[c] == 0;
      s[c] = keep ? fmm_frozen : (mr[c] != 0 ? fmm_far : fmm_mask);
    }
    blocked += row_blocked;
    if (row_kept == 0) continue;
    kept += row_kept;
    kept_rows_begin = std::min(kept_rows_begin, r);
    kept_rows_end = r + 1;
    for (std::size_t c = 0; c < cols; ++c)
      if (s[c] == fmm_frozen) {
        max_value = std::max(max_value, std::fabs(d[c]));
        groups = std::max(groups, o[c]);
      }
  }
  ws.groups_ = groups;
  ws.frozen_lo_ = ws.index(kept_rows_begin, 0);  // the kept rows (the sources are kept: never empty)
  ws.frozen_hi_ = ws.index(kept_rows_end - 1, cols - 1);
  // The band as the fresh march has it before group `cut`: every cell next to a kept one, with
  // update() from the kept cells. (The march keeps a cell's previous value when an update has no
  // real root, so the band's value is its last update that had one; with unit speed a cell next
  // to a frozen one always has a root — one axis always does, and two frozen neighbours of a cell
  // that froze after both differ by less than the √2·h that would leave none — so this is a
  // safety net: the resume gives up and a full solve follows.)
  ws.queue_.reset(ws.state_.size(), options.dx);
  const std::size_t band_begin = kept_rows_begin == 0 ? 0 : kept_rows_begin - 1;
  const std::size_t band_end = std::min(rows, kept_rows_end + 1);
  for (std::size_t r = band_begin; r < band_end; ++r) {
    const std::size_t p0 = ws.index(r, 0);
    const std::uint8_t* FILM_RESTRICT s = st + p0;
    unsigned any = 0;  // a far cell next to a frozen one in this row (vectorised)
    for (std::size_t c = 0; c < cols; ++c) {
      const std::ptrdiff_t i = static_cast<std::ptrdiff_t>(c);
      const bool next = s[i - 1] == fmm_frozen || s[i + 1] == fmm_frozen || s[i - stride] == fmm_frozen ||
                        s[i + stride] == fmm_frozen;
      any |= static_cast<unsigned>(s[i] == fmm_far && next);
    }
    if (any == 0) continue;
    for (std::size_t c = 0; c < cols; ++c) {
      const std::ptrdiff_t i = static_cast<std::ptrdiff_t>(c);
      if (s[i] != fmm_far || !(s[i - 1] == fmm_frozen || s[i + 1] == fmm_frozen || s[i - stride] == fmm_frozen ||
                               s[i + stride] == fmm_frozen))
        continue;
      const std::size_t p = p0 + c;
      const double v = m.update(p);
      if (v == 0.0) return std::nullopt;
      st[p] = fmm_narrow;
      dist[p] = v;
      ws.queue_.push(static_cast<std::uint32_t>(p), std::fabs(v));
    }
  }
  const std::size_t queries_left = mark_queries(problem, ws);
  std::size_t frozen = kept;
  fmm_result res;
  res.status = march_from_band(m, problem, options, frozen, queries_left, max_value);
  res.max_value = max_value;
  clear_queries(problem, ws);
  res.frozen = frozen;
  res.kept = kept;
  res.blocked = blocked;
  res.unreached = rows * cols - blocked - frozen;
  return res;
}
};

}  // namespace detail

/// Solves the eikonal equation |∇T| = 1/F on the workspace's grid (Sethian 1996): T = 0 on the
/// sources (or the zero contour of `phi`), marching outward through traversable cells only.
///
/// @param problem mask, speed, sources or phi, query cells (all views H×W = the workspace's size).
/// @param options order, dx, cap, heuristic, source unblocking.
/// @param ws the workspace (its size defines H×W); holds the result afterwards (`ws.value(r, c)`).
/// @param out optional H×W output (any strides): the value per cell, +inf where blocked,
///   unreachable, or not reached before an early exit or the cap. Empty = do not copy.
/// @return status and counts. `fmm_status::no_source` when there is no source on a traversable
///   cell (or phi has no zero contour); then every value is +inf.
/// @throws std::invalid_argument for order not 1 or 2, dx or max_distance not finite/positive,
///   an empty workspace, a view whose shape is not H×W, a source or query cell off the grid, a
///   NaN, negative or infinite speed, a NaN phi, or `heuristic` without queries.
/// Complexity: O(N log N) with the exact heaps, O(N) with `untidy_queue`; allocates nothing
/// after the first solve on a workspace of this size. Not thread-safe on one workspace.
template <class Queue>
fmm_result fast_marching(const fmm_problem& problem, const fmm_options& options, fmm_workspace<Queue>& ws,
                         strided_view<double, 2> out = {}) {
  return detail::fmm_core<Queue>::solve(problem, options, ws, out);
}

/// The same result as `fast_marching(problem, options, ws, out)`, bit for bit, computed from the
/// solve the workspace holds when that was a solve of the same sources with the same options on a
/// traversable mask that differs in some cells: the cells frozen before the first group that froze
/// a cell within 2 cells of a changed one keep their values, and the march goes on from there in
/// the new mask. An agent whose map changes near it while its target stays (FILM re-plans at every
/// decision) re-marches only the part of the field beyond what changed. Falls back to a full solve
/// when the workspace holds no such solve (other sources or options, no source, a phi, speed or
/// heuristic solve, an empty or not row-contiguous mask, a change next to a source);
/// `fmm_result::kept` counts the values kept (0 after a full solve).
/// Exact queues only (`heap_queue`, `binary_heap_queue`: a compile-time error otherwise).
/// docs/fmm.md, "Resuming a solve".
/// @throws std::invalid_argument as fast_marching().
/// Complexity: passes over the rows the last solve froze (changed cells, kept cells, band), the
/// vectorised mask pass over the others, and the march of the cells not kept; allocates nothing
/// after the first solve on a workspace of this size.
template <class Queue>
fmm_result fast_marching_resume(const fmm_problem& problem, const fmm_options& options, fmm_workspace<Queue>& ws,
                                strided_view<double, 2> out = {}) {
  return detail::fmm_core<Queue>::resume(problem, options, ws, out);
}

FILM_END_NAMESPACE
