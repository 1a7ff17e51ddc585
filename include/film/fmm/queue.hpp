/// @file
/// Priority-queue policies of the fast-marching solver (film/fmm/fast_marching.hpp).
///
/// A queue policy holds the narrow band: cells (`std::uint32_t` indices into the solver's padded
/// grid) keyed by a non-negative `double`. The solver needs
/// `reset(cells, key_step)`, `push(cell, key)`, `update(cell, key)` (set the key of a queued cell,
/// up or down, as scikit-fmm's `heap::set` does), `pop(key&) -> cell`, `empty()`, and, when
/// `exact` is true, `top_key()`. Both policies allocate only when `reset` is given more cells than
/// ever before, so a reused workspace allocates nothing in steady state.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <film/config.hpp>

FILM_BEGIN_NAMESPACE

/// Exact binary min-heap with back pointers (decrease- and increase-key in O(log n)).
///
/// Pops cells in exact key order; with it `fast_marching` reproduces scikit-fmm to rounding
/// (ties are frozen as a group, see fast_marching.hpp). Cost O(log n) per operation.
class binary_heap_queue {
 public:
  /// True: `pop` always returns a minimum key, `top_key()` is available.
  static constexpr bool exact = true;

  /// Empties the queue and makes room for cell indices `< cells`. `key_step` is unused.
  void reset(std::size_t cells, double /*key_step*/) {
    if (pos_.size() < cells) pos_.resize(cells);
    if (heap_.capacity() < cells) heap_.reserve(cells);
    heap_.clear();
  }
  /// True when no cell is queued.
  [[nodiscard]] bool empty() const noexcept { return heap_.empty(); }
  /// Number of queued cells.
  [[nodiscard]] std::size_t size() const noexcept { return heap_.size(); }
  /// Smallest key. @pre !empty().
  [[nodiscard]] double top_key() const noexcept { return heap_.front().key; }

  /// Queues `cell` (not already queued) with `key`. Does not allocate after `reset`.
  void push(std::uint32_t cell, double key) noexcept {
    FILM_ASSERT(heap_.size() < heap_.capacity(), "film::binary_heap_queue::push(): over capacity");
    heap_.push_back({key, cell});
    sift_up(heap_.size() - 1);
  }
  /// Sets the key of the queued `cell` to `key` (larger or smaller).
  void update(std::uint32_t cell, double key) noexcept {
    const std::size_t i = pos_[cell];
    FILM_ASSERT(i < heap_.size() && heap_[i].cell == cell, "film::binary_heap_queue::update(): cell not queued");
    const double old = heap_[i].key;
    heap_[i].key = key;
    if (key < old)
      sift_up(i);
    else
      sift_down(i);
  }
  /// Removes a cell of minimum key and returns it; its key goes to `key`. @pre !empty().
  std::uint32_t pop(double& key) noexcept {
    const entry top = heap_.front();
    key = top.key;
    const entry last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) {
      heap_.front() = last;
      pos_[last.cell] = 0;
      sift_down(0);
    }
    return top.cell;
  }

 private:
  struct entry {
    double key;
    std::uint32_t cell;
  };
  void sift_up(std::size_t i) noexcept {
    const entry e = heap_[i];
    while (i > 0) {
      const std::size_t parent = (i - 1) / 2;
      if (!(e.key < heap_[parent].key)) break;
      heap_[i] = heap_[parent];
      pos_[heap_[i].cell] = static_cast<std::uint32_t>(i);
      i = parent;
    }
    heap_[i] = e;
    pos_[e.cell] = static_cast<std::uint32_t>(i);
  }
  void sift_down(std::size_t i) noexcept {
    const std::size_t n = heap_.size();
    const entry e = heap_[i];
    for (;;) {
      std::size_t child = 2 * i + 1;
      if (child >= n) break;
      if (child + 1 < n && heap_[child + 1].key < heap_[child].key) ++child;
      if (!(heap_[child].key < e.key)) break;
      heap_[i] = heap_[child];
      pos_[heap_[i].cell] = static_cast<std::uint32_t>(i);
      i = child;
    }
    heap_[i] = e;
    pos_[e.cell] = static_cast<std::uint32_t>(i);
  }

  std::vector<entry> heap_;
  std::vector<std::uint32_t> pos_;
};

/// The untidy priority queue of Yatziv, Bartesaghi and Sapiro (2006, "O(N) implementation of the
/// fast marching algorithm", J. Comput. Phys. 212): a circular array of buckets of width
/// `key_step / buckets_per_step`, each an intrusive doubly linked list. Every operation is O(1).
///
/// Cells whose keys fall in the same bucket come out in arbitrary (LIFO) order, so the solver may
/// freeze a cell up to one bucket width early; the resulting distance error is O(bucket width) and
/// is measured against scikit-fmm in tests/fmm and docs/fmm.md. A key beyond the ring's span (more
/// than `span_steps` key steps above the current bucket) is clamped into the last bucket of the
/// ring; keys below the current bucket go into the current bucket.
/// @tparam BucketsPerStep buckets per key step (the largest key increase of one freeze, e.g. one
///   cell edge divided by the slowest speed). Larger is more exact and scans more empty buckets.
template <std::size_t BucketsPerStep = 32>
class basic_untidy_queue {
  static_assert(BucketsPerStep >= 1, "film::basic_untidy_queue: BucketsPerStep must be >= 1");

 public:
  /// False: cells of one bucket come out in arbitrary order (`top_key()` is not provided).
  static constexpr bool exact = false;
  /// The ring spans this many key steps ahead of the current bucket.
  static constexpr std::size_t span_steps = 4;

  /// Empties the queue for cell indices `< cells`; bucket width = `key_step / BucketsPerStep`.
  /// @pre key_step > 0 and finite.
  void reset(std::size_t cells, double key_step) {
    if (node_.size() < cells) node_.resize(cells);
    std::size_t want = 1;
    while (want < BucketsPerStep * span_steps + 2) want *= 2;
    if (head_.size() != want) head_.assign(want, nil);
    else
      for (auto& h : head_) h = nil;  // cheap: a few hundred entries
    mask_ = want - 1;
    inv_width_ = static_cast<double>(BucketsPerStep) / key_step;
    current_ = 0;
    size_ = 0;
  }
  /// "No cell" in the bucket lists.
  static constexpr std::uint32_t nil = std::numeric_limits<std::uint32_t>::max();

  /// A queued cell's list links and ring slot, together so one cache line serves an update.
  /// The slot (bucket index modulo the ring size) identifies the bucket: every queued cell's
  /// bucket lies in [current, current + ring size - 2], where slots are unique.
  struct node {
    std::uint32_t next;
    std::uint32_t prev;
    std::uint32_t slot;
  };

  /// The queue's state as raw pointers and scalars, for a marching loop that keeps it in
  /// registers (`detail::fmm_core::fast_march`): take it with `cursor()`, use it instead of the
  /// queue, give it back with `commit()`. The member functions below work through it too.
  struct ring {
    std::uint32_t* head;
    node* nodes;
    std::uint64_t mask;
    double inv_width;
    std::uint64_t current;
    std::size_t size;

    [[nodiscard]] bool empty() const noexcept { return size == 0; }
    void push(std::uint32_t cell, double key) noexcept {
      link(cell, bucket_of(key));
      ++size;
    }
    void update(std::uint32_t cell, double key) noexcept {
      const std::uint64_t b = bucket_of(key);
      if ((b & mask) == nodes[cell].slot) return;
      unlink(cell);
      link(cell, b);
    }
    std::uint32_t pop(double& key) noexcept {
      while (head[current & mask] == nil) ++current;
      const std::uint32_t c = head[current & mask];
      unlink(c);
      --size;
      key = static_cast<double>(current) / inv_width;
      return c;
    }
    [[nodiscard]] std::uint64_t bucket_of(double key) const noexcept {
      const double q = key * inv_width;
      const std::uint64_t last = current + mask - 1;  // keep one slot free behind current
      if (!(q < static_cast<double>(last))) return last;
      const auto b = static_cast<std::uint64_t>(q);
      return b < current ? current : b;
    }
    void link(std::uint32_t cell, std::uint64_t b) noexcept {
      const auto slot = static_cast<std::uint32_t>(b & mask);
      std::uint32_t& h = head[slot];
      nodes[cell] = {h, nil, slot};
      if (h != nil) nodes[h].prev = cell;
      h = cell;
    }
    void unlink(std::uint32_t cell) noexcept {
      const node e = nodes[cell];
      if (e.prev != nil)
        nodes[e.prev].next = e.next;
      else
        head[e.slot] = e.next;
      if (e.next != nil) nodes[e.next].prev = e.prev;
    }
  };
  /// The queue's state for a marching loop; valid until the next `reset` or member call.
  [[nodiscard]] ring cursor() noexcept {
    return {head_.data(), node_.data(), mask_, inv_width_, current_, size_};
  }
  /// Takes back the state of a cursor obtained from `cursor()`.
  void commit(const ring& r) noexcept {
    current_ = r.current;
    size_ = r.size;
  }

  /// True when no cell is queued.
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  /// Number of queued cells.
  [[nodiscard]] std::size_t size() const noexcept { return size_; }

  /// Queues `cell` (not already queued) with `key` (>= 0).
  void push(std::uint32_t cell, double key) noexcept {
    ring r = cursor();
    r.push(cell, key);
    commit(r);
  }
  /// Moves the queued `cell` to the bucket of `key`.
  void update(std::uint32_t cell, double key) noexcept {
    ring r = cursor();
    r.update(cell, key);
  }
  /// Removes some cell of the lowest non-empty bucket; `key` gets the bucket's lower edge.
  /// @pre !empty().
  std::uint32_t pop(double& key) noexcept {
    ring r = cursor();
    const std::uint32_t c = r.pop(key);
    commit(r);
    return c;
  }

 private:
  std::vector<std::uint32_t> head_;
  std::vector<node> node_;
  std::uint64_t mask_ = 0;
  double inv_width_ = 1.0;
  std::uint64_t current_ = 0;
  std::size_t size_ = 0;
};

/// The default untidy queue: 32 buckets per key step.
using untidy_queue = basic_untidy_queue<32>;

FILM_END_NAMESPACE
