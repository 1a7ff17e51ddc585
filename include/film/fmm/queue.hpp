/// @file
/// Priority-queue policies of the fast-marching solver (film/fmm/fast_marching.hpp).
///
/// A queue policy holds the narrow band: cells (`std::uint32_t` indices into the solver's padded
/// grid) keyed by a non-negative `double`. The solver needs
/// `reset(cells, key_step)`, `push(cell, key)`, `pop(key&) -> cell`, `empty()`, and, when `exact`
/// is true, `update(cell, key)` (set the key of a queued cell, up or down, as scikit-fmm's
/// `heap::set` does) and `top_key()`; when it is false, `lower(cell, old_key, new_key)` (keys only
/// go down). A queue that has `reset(cells, key_step, state, done)` is given the solver's cell
/// states and skips cells that are `done` (final) when popping. A queue may also offer
/// `cursor()` and `commit(cursor)`: a copy of its state in plain pointers and counters with the same
/// operations, which the marching loops keep in registers and hand back when they return (the
/// loops use the member functions of a queue without one). The policies here allocate only when
/// `reset` is given more cells than ever before, so a reused workspace allocates nothing in steady
/// state.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <film/config.hpp>

FILM_BEGIN_NAMESPACE

/// Exact `Arity`-ary min-heap with back pointers (decrease- and increase-key in O(log n)).
///
/// Pops cells in exact key order; with it `fast_marching` reproduces scikit-fmm to rounding
/// (ties are frozen as a group, see fast_marching.hpp, so the heap's shape does not change any
/// value). Cost O(log n) per operation. `heap_queue` (4-ary, the solver's default) and
/// `binary_heap_queue` give the same values bit for bit; the 4-ary heap is 14–23 % faster on full
/// fields and up to 22 % slower on early exits that keep a band of a few dozen cells (docs/fmm.md,
/// "The exact heaps").
template <std::size_t Arity>
class basic_heap_queue {
  static_assert(Arity >= 2, "film::basic_heap_queue: Arity must be >= 2");

  struct entry {
    double key;
    std::uint32_t cell;
  };

 public:
  /// True: `pop` always returns a minimum key, `top_key()` is available.
  static constexpr bool exact = true;
  /// Children per node.
  static constexpr std::size_t arity = Arity;
  /// From this many queued cells on, a sift down picks the smallest child without a branch (a
  /// heap of arity 3 or more always does).
  static constexpr std::size_t branchless_from = Arity == 2 ? 128 : 0;

  /// Empties the queue and makes room for cell indices `< cells`. `key_step` is unused.
  /// Allocates only when `cells` exceeds every earlier call.
  void reset(std::size_t cells, double /*key_step*/) {
    if (pos_.size() < cells) pos_.resize(cells);
    if (heap_.size() < cells) heap_.resize(cells);
    size_ = 0;
  }
  /// True when no cell is queued.
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  /// Number of queued cells.
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  /// Smallest key. @pre !empty().
  [[nodiscard]] double top_key() const noexcept { return heap_[0].key; }

  /// The heap as raw pointers and its size, for a marching loop that keeps them in registers
  /// (`cursor()`, `commit()`): the same operations as the member functions.
  struct heap_cursor {
    entry* heap;
    std::uint32_t* pos;
    std::size_t size;

    [[nodiscard]] bool empty() const noexcept { return size == 0; }
    [[nodiscard]] double top_key() const noexcept { return heap[0].key; }
    /// Queues `cell` (not already queued) with `key`.
    [[gnu::always_inline]] void push(std::uint32_t cell, double key) noexcept {
      sift_up(size++, entry{key, cell});
    }
    /// Sets the key of the queued `cell` to `key` (larger or smaller).
    [[gnu::always_inline]] void update(std::uint32_t cell, double key) noexcept {
      const std::size_t i = pos[cell];
      FILM_ASSERT(i < size && heap[i].cell == cell, "film::basic_heap_queue::update(): cell not queued");
      if (key < heap[i].key)
        sift_up(i, entry{key, cell});
      else
        sift_down(i, entry{key, cell});
    }
    /// Removes a cell of minimum key and returns it; its key goes to `key`. @pre !empty().
    [[gnu::always_inline]] std::uint32_t pop(double& key) noexcept {
      const entry top = heap[0];
      key = top.key;
      --size;
      if (size != 0) sift_down(0, heap[size]);
      return top.cell;
    }
    /// Moves `e` up from the hole at `i` to its place.
    void sift_up(std::size_t i, entry e) noexcept {
      while (i > 0) {
        const std::size_t parent = (i - 1) / Arity;
        if (!(e.key < heap[parent].key)) break;
        heap[i] = heap[parent];
        pos[heap[i].cell] = static_cast<std::uint32_t>(i);
        i = parent;
      }
      heap[i] = e;
      pos[e.cell] = static_cast<std::uint32_t>(i);
    }
    /// Moves `e` down from the hole at `i` to its place.
    void sift_down(std::size_t i, entry e) noexcept {
      for (;;) {
        std::size_t best = Arity * i + 1;  // the first child; the first of equal keys wins
        if (best >= size) break;
        if constexpr (Arity == 2) {
          if (best + 1 < size) {
            // In a wide band which child is smaller is a coin toss: no branch on it there. In a
            // small heap the branch is cheaper (the predictor learns it; docs/fmm.md).
            if (size > branchless_from)
              best += heap[best + 1].key < heap[best].key ? 1 : 0;
            else if (heap[best + 1].key < heap[best].key)
              ++best;
          }
        } else {
          const std::size_t end = best + Arity < size ? best + Arity : size;
          double best_key = heap[best].key;
          for (std::size_t j = best + 1; j < end; ++j) {  // no branch on which child is smallest
            const double k = heap[j].key;
            const bool lower = k < best_key;
            best = lower ? j : best;
            best_key = lower ? k : best_key;
          }
        }
        if (!(heap[best].key < e.key)) break;
        heap[i] = heap[best];
        pos[heap[i].cell] = static_cast<std::uint32_t>(i);
        i = best;
      }
      heap[i] = e;
      pos[e.cell] = static_cast<std::uint32_t>(i);
    }
  };
  /// The queue's state for a marching loop; valid until the next `reset` or member call.
  [[nodiscard]] heap_cursor cursor() noexcept { return heap_cursor{heap_.data(), pos_.data(), size_}; }
  /// Takes back the state of a cursor obtained from `cursor()`.
  void commit(const heap_cursor& c) noexcept { size_ = c.size; }

  /// Queues `cell` (not already queued) with `key`. Does not allocate after `reset`.
  void push(std::uint32_t cell, double key) noexcept {
    FILM_ASSERT(size_ < heap_.size(), "film::basic_heap_queue::push(): over capacity");
    auto r = cursor();
    r.push(cell, key);
    commit(r);
  }
  /// Sets the key of the queued `cell` to `key` (larger or smaller).
  void update(std::uint32_t cell, double key) noexcept { cursor().update(cell, key); }
  /// Removes a cell of minimum key and returns it; its key goes to `key`. @pre !empty().
  std::uint32_t pop(double& key) noexcept {
    auto r = cursor();
    const std::uint32_t c = r.pop(key);
    commit(r);
    return c;
  }

 private:
  std::vector<entry> heap_;  // heap_[0, size_): the heap; sized once per grid size
  std::vector<std::uint32_t> pos_;
  std::size_t size_ = 0;
};

/// The solver's default exact queue: a 4-ary heap.
using heap_queue = basic_heap_queue<4>;
/// The exact binary heap (scikit-fmm's own structure; same values as `heap_queue`).
using binary_heap_queue = basic_heap_queue<2>;

namespace detail {
/// `push`, `lower` and `pop` as member functions of a queue with a register cursor
/// (`Derived::cursor()` / `commit()`): each takes the cursor, calls it and commits. Internal.
template <class Derived>
struct ring_queue_members {
  /// Queues `cell` with `key` (>= 0); see the queue's `ring::push`.
  void push(std::uint32_t cell, double key) noexcept {
    auto& q = static_cast<Derived&>(*this);
    auto r = q.cursor();
    r.push(cell, key);
    q.commit(r);
  }
  /// Lowers the queued `cell`'s key from `old_key` (its last key) to `new_key`; see `ring::lower`.
  void lower(std::uint32_t cell, double old_key, double new_key) noexcept {
    auto& q = static_cast<Derived&>(*this);
    auto r = q.cursor();
    r.lower(cell, old_key, new_key);
    q.commit(r);
  }
  /// Removes some cell of the lowest non-empty bucket; `key` gets the bucket's lower edge.
  /// @pre the queue is not empty.
  std::uint32_t pop(double& key) noexcept {
    auto& q = static_cast<Derived&>(*this);
    auto r = q.cursor();
    const std::uint32_t c = r.pop(key);
    q.commit(r);
    return c;
  }
};
}  // namespace detail

/// The untidy priority queue of Yatziv, Bartesaghi and Sapiro (2006, "O(N) implementation of the
/// fast marching algorithm", J. Comput. Phys. 212): a circular array of buckets of width
/// `key_step / BucketsPerStep`, each a singly linked LIFO list of entries with lazy deletion.
/// Every operation is O(1) amortised.
///
/// Moving a cell to a lower bucket pushes a new entry and leaves the old one behind (no unlink, no
/// back pointers); each queued cell remembers the ring slot of its newest entry, and `pop` drops
/// entries that do not match it. Entries live in one pool of `cells + cells / 4 + ring size`
/// slots, recycled through a free list; when the pool runs out, the ring is compacted (stale
/// entries dropped), which leaves at most one entry per queued cell, so the pool never grows
/// beyond its size at `reset` and a reused queue allocates nothing.
///
/// Cells whose keys fall in the same bucket come out in arbitrary (LIFO) order, so the solver may
/// freeze a cell up to one bucket width early; the resulting distance error is O(bucket width) and
/// is measured against scikit-fmm in tests/fmm and docs/fmm.md. A key beyond the ring's span (more
/// than `span_steps` key steps above the current bucket) is clamped into the last bucket of the
/// ring; keys below the current bucket go into the current bucket. Keys are only ever lowered by
/// `update` in the solver (a raised key would also work: the cell simply moves).
/// @tparam BucketsPerStep buckets per key step (the largest key increase of one freeze, e.g. one
///   cell edge divided by the slowest speed). Larger is more exact and scans more empty buckets.
template <std::size_t BucketsPerStep = 32>
class basic_untidy_queue : public detail::ring_queue_members<basic_untidy_queue<BucketsPerStep>> {
  static_assert(BucketsPerStep >= 1, "film::basic_untidy_queue: BucketsPerStep must be >= 1");

 public:
  /// False: cells of one bucket come out in arbitrary order (`top_key()` is not provided).
  static constexpr bool exact = false;
  /// Buckets per key step (the template argument).
  static constexpr std::size_t buckets_per_step = BucketsPerStep;
  /// The ring spans this many key steps ahead of the current bucket.
  static constexpr std::size_t span_steps = 4;
  /// Number of buckets in the ring (a power of two; one slot stays free behind the current one).
  static constexpr std::size_t ring_size = [] {
    std::size_t want = 1;
    while (want < BucketsPerStep * span_steps + 2) want *= 2;
    return want;
  }();
  static_assert(ring_size < 0xFFFF, "film::basic_untidy_queue: too many buckets for 16-bit slots");
  /// "No entry" in the bucket lists and the free list.
  static constexpr std::uint32_t nil = std::numeric_limits<std::uint32_t>::max();
  /// Slot of a cell that is not queued.
  static constexpr std::uint16_t no_slot = 0xFFFF;

  /// One bucket-list entry: the cell and the next entry of the same bucket (or of the free list).
  struct entry {
    std::uint32_t cell;
    std::uint32_t next;
  };

  /// Empties the queue for cell indices `< cells`; bucket width = `key_step / BucketsPerStep`.
  /// Allocates only when `cells` exceeds every earlier call; otherwise O(entries left queued).
  /// @pre key_step > 0 and finite.
  void reset(std::size_t cells, double key_step) {
    if (slot_.size() < cells) {
      slot_.assign(cells, no_slot);
      const std::size_t cap = cells + cells / 4 + ring_size;
      capacity_ = static_cast<std::uint32_t>(cap < nil ? cap : nil - 1);
      pool_.resize(capacity_);
      used_ = 0;
      free_ = nil;
      head_.fill(nil);
    } else {
      for (auto& h : head_) {  // give the entries left queued back to the free list
        for (std::uint32_t e = h; e != nil;) {
          const std::uint32_t next = pool_[e].next;
          pool_[e].next = free_;
          free_ = e;
          e = next;
        }
        h = nil;
      }
    }
    inv_width_ = static_cast<double>(BucketsPerStep) / key_step;
    width_ = key_step / static_cast<double>(BucketsPerStep);
    current_ = 0;
    size_ = 0;
  }

  /// The queue's state as raw pointers and scalars, for a marching loop that keeps it in
  /// registers (`detail::fmm_core::fast_march`): take it with `cursor()`, use it instead of the
  /// queue, give it back with `commit()`. The member functions below work through it too.
  struct ring {
    std::uint32_t* head;
    entry* pool;
    std::uint16_t* slot;  // per cell: ring slot of its newest entry, no_slot when not queued
    std::int64_t current;  // signed: one-instruction conversions to and from double on x86-64
    std::size_t size;
    double inv_width;
    double width;
    std::uint32_t free;
    std::uint32_t used;
    std::uint32_t capacity;
    double limit;  // static_cast<double>(last_bucket()), updated when `current` moves

    static constexpr std::int64_t mask = ring_size - 1;

    /// The highest bucket a key can go to (one slot stays free behind `current`).
    [[nodiscard]] std::int64_t last_bucket() const noexcept { return current + mask - 1; }

    [[nodiscard]] bool empty() const noexcept { return size == 0; }
    /// Queues `cell` (not queued) with `key`.
    void push(std::uint32_t cell, double key) noexcept {
      add(cell, static_cast<std::uint16_t>(bucket_of(key) & mask));
      ++size;
    }
    /// Moves the queued `cell` to the bucket of `key` (a new entry; the old one goes stale).
    void update(std::uint32_t cell, double key) noexcept {
      const auto s = static_cast<std::uint16_t>(bucket_of(key) & mask);
      if (slot[cell] != s) add(cell, s);
    }
    /// `update(cell, new_key)` (the old key is not needed here; the signature is the array queue's).
    void lower(std::uint32_t cell, double /*old_key*/, double new_key) noexcept { update(cell, new_key); }
    /// Removes a cell of the lowest non-empty bucket (skipping stale entries); `key` gets the
    /// bucket's lower edge. @pre !empty().
    std::uint32_t pop(double& key) noexcept {
      for (;;) {
        auto s = static_cast<std::size_t>(current & mask);
        while (head[s] == nil) {
          s = static_cast<std::size_t>(++current & mask);
          limit = static_cast<double>(last_bucket());
        }
        const std::uint32_t e = head[s];
        const entry en = pool[e];
        head[s] = en.next;
        pool[e].next = free;
        free = e;
        if (slot[en.cell] == s) {
          slot[en.cell] = no_slot;
          --size;
          key = static_cast<double>(current) * width;
          return en.cell;
        }
      }
    }
    [[nodiscard]] std::int64_t bucket_of(double key) const noexcept {
      const double q = key * inv_width;
      if (!(q < limit)) return last_bucket();
      const auto b = static_cast<std::int64_t>(q);  // q >= 0: truncation = floor
      return b < current ? current : b;
    }
    void add(std::uint32_t cell, std::uint16_t s) noexcept {
      std::uint32_t e = free;
      if (e != nil) {
        free = pool[e].next;
      } else if (used < capacity) {
        e = used++;
      } else {
        compact();
        e = free;
        FILM_ASSERT(e != nil, "film::basic_untidy_queue: entry pool exhausted after compaction");
        free = pool[e].next;
      }
      pool[e] = {cell, head[s]};
      head[s] = e;
      slot[cell] = s;
    }
    /// Drops every stale entry (at most one entry per queued cell remains, in the same order).
    void compact() noexcept {
      for (std::size_t s = 0; s < ring_size; ++s) {
        std::uint32_t* link = head + s;
        for (std::uint32_t e = *link; e != nil;) {
          const std::uint32_t next = pool[e].next;
          if (slot[pool[e].cell] == s) {
            *link = e;
            link = &pool[e].next;
          } else {
            pool[e].next = free;
            free = e;
          }
          e = next;
        }
        *link = nil;
      }
    }
  };
  /// The queue's state for a marching loop; valid until the next `reset` or member call.
  [[nodiscard]] ring cursor() noexcept {
    ring r{head_.data(), pool_.data(), slot_.data(), current_, size_, inv_width_, width_, free_, used_, capacity_, 0.0};
    r.limit = static_cast<double>(r.last_bucket());
    return r;
  }
  /// Takes back the state of a cursor obtained from `cursor()`.
  void commit(const ring& r) noexcept {
    current_ = r.current;
    size_ = r.size;
    free_ = r.free;
    used_ = r.used;
  }

  /// True when no cell is queued.
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  /// Number of queued cells.
  [[nodiscard]] std::size_t size() const noexcept { return size_; }

  /// Moves the queued `cell` to the bucket of `key`.
  void update(std::uint32_t cell, double key) noexcept {
    ring r = cursor();
    r.update(cell, key);
    commit(r);
  }

 private:
  std::array<std::uint32_t, ring_size> head_{};
  std::vector<entry> pool_;
  std::vector<std::uint16_t> slot_;
  double inv_width_ = 1.0;
  double width_ = 1.0;
  std::int64_t current_ = 0;
  std::size_t size_ = 0;
  std::uint32_t free_ = nil;
  std::uint32_t used_ = 0;
  std::uint32_t capacity_ = 0;
};

/// The untidy queue of `basic_untidy_queue` with cheaper buckets: each bucket is a stack of 4-byte
/// cell indices stored in 64-byte blocks (15 cells and a link to the next older block), so a push
/// is one store and a pop one load; there is no per-cell slot, no entry node and no entry free
/// list. Stale entries are detected by the solver's cell states: the queue reads a state array
/// given to `reset` and drops a popped entry whose cell is already `done` (final).
///
/// Contract (what the fast-marching solver does): a cell is pushed at most once between two
/// `reset`s, and after `pop` returns it the caller marks it `done` before the next `pop` (or
/// stops using the queue until `reset`); keys are only lowered, through `lower(cell, old_key,
/// new_key)` with the key the cell was last given. `lower` adds an entry only when the bucket
/// changes, so a cell's entries lie in strictly decreasing buckets and its newest entry is the
/// first to come out; the older ones then find it `done`. Pop order is therefore the same as
/// `basic_untidy_queue`'s (lowest bucket, LIFO inside it; tests/fmm/test_queue.cpp checks it
/// against a model), and the solver's values are bit-identical.
///
/// Storage: `2 · ring size + (cells + cells / 4) / 15` blocks (about 5.3 bytes per cell, against
/// 10 for `basic_untidy_queue`) plus a 1-bit-per-cell mark used only by compaction: when no block
/// is free, every bucket is compacted in place (entries of `done` cells and older entries of queued
/// cells dropped, order kept), which leaves at most one entry per queued cell. So the storage
/// never grows after the first `reset` at this size and a reused queue allocates nothing.
/// A key more than `span_steps` key steps above the current bucket is clamped into the ring's last
/// bucket, as in `basic_untidy_queue`; the cell may then come out of the bucket it was first
/// clamped to (the solver's keys never go that far: one freeze raises a key by at most one step).
/// @tparam BucketsPerStep buckets per key step, as in `basic_untidy_queue`.
template <std::size_t BucketsPerStep = 32>
class basic_untidy_array_queue : public detail::ring_queue_members<basic_untidy_array_queue<BucketsPerStep>> {
  static_assert(BucketsPerStep >= 1, "film::basic_untidy_array_queue: BucketsPerStep must be >= 1");

 public:
  /// False: cells of one bucket come out in arbitrary order (`top_key()` is not provided).
  static constexpr bool exact = false;
  /// Buckets per key step (the template argument).
  static constexpr std::size_t buckets_per_step = BucketsPerStep;
  /// The ring spans this many key steps ahead of the current bucket.
  static constexpr std::size_t span_steps = 4;
  /// Number of buckets in the ring (a power of two; one slot stays free behind the current one).
  static constexpr std::size_t ring_size = basic_untidy_queue<BucketsPerStep>::ring_size;
  /// Entries per block: the first of the block's 16 words links to the next older block.
  static constexpr std::uint32_t block_cells = 15;
  /// "No block" in the links and the free list.
  static constexpr std::uint32_t nil = std::numeric_limits<std::uint32_t>::max();

  /// Empties the queue for cell indices `< cells`; bucket width = `key_step / BucketsPerStep`.
  /// `state` (indexed by cell) is read by `pop`, which drops entries of cells whose state is
  /// `done`; it must stay valid while the queue is used (`state` may be null if nothing is
  /// pushed before the next `reset`). Allocates only when `cells` exceeds every earlier call,
  /// otherwise O(ring size). @pre key_step > 0 and finite.
  void reset(std::size_t cells, double key_step, const std::uint8_t* state, std::uint8_t done) {
    if (cells_ < cells) {
      cells_ = cells;
      const std::size_t blocks = 2 * ring_size + (cells + cells / 4) / block_cells + 1;
      FILM_ASSERT(blocks * 16 < nil, "film::basic_untidy_array_queue::reset(): too many cells");
      capacity_ = static_cast<std::uint32_t>(blocks);
      pool_.assign(blocks * 16, 0);
      mark_.assign((cells + 63) / 64, 0);
    }
    for (std::size_t s = 0; s < ring_size; ++s) {
      top_[s] = static_cast<std::uint32_t>(16 * s + 1);
      pool_[16 * s] = nil;  // the home block of bucket s is block s; it links to nothing
    }
    free_ = nil;
    used_ = static_cast<std::uint32_t>(ring_size);
    inv_width_ = static_cast<double>(BucketsPerStep) / key_step;
    width_ = key_step / static_cast<double>(BucketsPerStep);
    current_ = 0;
    size_ = 0;
    state_ = state;
    done_ = done;
  }
  /// `reset(cells, key_step, nullptr, 0)`: sizes the storage (nothing may be pushed until the
  /// next `reset` with a state array).
  void reset(std::size_t cells, double key_step) { reset(cells, key_step, nullptr, 0); }

  /// The queue's state as raw pointers and scalars, for a marching loop that keeps it in
  /// registers (see `basic_untidy_queue::ring`).
  struct ring {
    std::uint32_t* top;  // per bucket: position after its newest entry in `pool`
    std::uint32_t* pool;
    const std::uint8_t* state;
    basic_untidy_array_queue* queue;  // the block allocator (rare paths, in memory)
    std::int64_t current;
    std::size_t size;
    double inv_width;
    double width;
    double limit;  // static_cast<double>(last_bucket())
    std::uint8_t done;

    static constexpr std::int64_t mask = ring_size - 1;

    [[nodiscard]] std::int64_t last_bucket() const noexcept { return current + mask - 1; }
    [[nodiscard]] bool empty() const noexcept { return size == 0; }
    /// Queues `cell` (never queued since `reset`) with `key`.
    [[gnu::always_inline]] void push(std::uint32_t cell, double key) noexcept {
      add(cell, static_cast<std::size_t>(bucket_of(key) & mask));
      ++size;
    }
    /// The queued `cell`'s key goes from `old_key` (the key it was last given) down to
    /// `new_key`: a new entry when the bucket is lower (the old entry goes stale).
    [[gnu::always_inline]] void lower(std::uint32_t cell, double old_key, double new_key) noexcept {
      const std::int64_t b = bucket_of(new_key);
      if (b < bucket_of(old_key)) add(cell, static_cast<std::size_t>(b & mask));
    }
    /// Removes a cell of the lowest non-empty bucket (skipping entries of `done` cells); `key`
    /// gets the bucket's lower edge. @pre !empty().
    [[gnu::always_inline]] std::uint32_t pop(double& key) noexcept {
      for (;;) {
        auto s = static_cast<std::size_t>(current & mask);
        while (top[s] == 16 * s + 1) {
          s = static_cast<std::size_t>(++current & mask);
          limit = static_cast<double>(last_bucket());
        }
        std::uint32_t t = top[s];
        if ((t & 15) == 1) t = queue->drop_block(t);  // the head block is empty, not the home block
        --t;
        top[s] = t;
        const std::uint32_t cell = pool[t];
        if (state[cell] != done) {
          --size;
          key = static_cast<double>(current) * width;
          return cell;
        }
      }
    }
    [[gnu::always_inline]] std::int64_t bucket_of(double key) const noexcept {
      const double q = key * inv_width;
      if (!(q < limit)) return last_bucket();
      const auto b = static_cast<std::int64_t>(q);  // q >= 0: truncation = floor
      return b < current ? current : b;
    }
    [[gnu::always_inline]] void add(std::uint32_t cell, std::size_t s) noexcept {
      std::uint32_t t = top[s];
      if ((t & 15) == 0) t = queue->new_block(s, t, current);  // the head block is full
      pool[t] = cell;
      top[s] = t + 1;
    }
  };
  /// The queue's state for a marching loop; valid until the next `reset` or member call.
  [[nodiscard]] ring cursor() noexcept {
    ring r{top_.data(), pool_.data(), state_, this, current_, size_, inv_width_, width_, 0.0, done_};
    r.limit = static_cast<double>(r.last_bucket());
    return r;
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

  /// Number of compactions since construction (for tests and measurements).
  [[nodiscard]] std::size_t compactions() const noexcept { return compactions_; }
  // push, lower, pop: detail::ring_queue_members (pop skips cells whose state is `done`).

 private:
  /// Frees the empty head block that ends at t (the bucket goes on in the next older block);
  /// returns the position after that block's last entry.
  std::uint32_t drop_block(std::uint32_t t) noexcept {
    const std::uint32_t b = t >> 4;
    const std::uint32_t older = pool_[16 * b];
    pool_[16 * b] = free_;
    free_ = b;
    return 16 * older + 16;
  }
  /// A fresh head block for bucket s, whose full head block ends at t; returns its first entry
  /// (or, after a compaction, the position after the bucket's newest entry).
  [[gnu::noinline]] std::uint32_t new_block(std::size_t s, std::uint32_t t, std::int64_t current) noexcept {
    if (free_ == nil && used_ == capacity_) {
      compact(current);
      t = top_[s];
      if ((t & 15) != 0) return t;  // room in the compacted head block
      FILM_ASSERT(free_ != nil || used_ < capacity_, "film::basic_untidy_array_queue: no block after compaction");
    }
    std::uint32_t b = free_;
    if (b != nil)
      free_ = pool_[16 * b];
    else
      b = used_++;
    pool_[16 * b] = (t - 1) >> 4;
    return 16 * b + 1;
  }
  /// Keeps, per queued cell, only its entry in the lowest bucket (each bucket in place, in
  /// order); frees the blocks left empty.
  [[gnu::cold]] void compact(std::int64_t current) noexcept {
    constexpr auto mask = static_cast<std::int64_t>(ring_size - 1);
    std::uint32_t* pool = pool_.data();
    for (std::int64_t i = 0; i < mask; ++i) {  // buckets from the lowest
      const auto s = static_cast<std::size_t>((current + i) & mask);
      const auto home = static_cast<std::uint32_t>(s);
      const std::uint32_t head_end = top_[s];
      if (head_end == 16 * home + 1) continue;
      const std::uint32_t head = (head_end - 1) >> 4;
      // Reverse the links (home -> ... -> head), so the entries can be read oldest first.
      std::uint32_t prev = nil;
      for (std::uint32_t b = head;;) {
        const std::uint32_t older = pool[16 * b];
        pool[16 * b] = prev;
        if (b == home) break;
        prev = b;
        b = older;
      }
      // Keep the entries of queued cells not seen in a lower bucket, packed from the home
      // block's first entry; the writer never passes the reader.
      std::uint32_t w = 16 * home + 1, wb = home;
      for (std::uint32_t b = home;;) {
        const std::uint32_t end = b == head ? head_end : 16 * b + 16;
        for (std::uint32_t r = 16 * b + 1; r < end; ++r) {
          const std::uint32_t cell = pool[r];
          std::uint64_t& word = mark_[cell >> 6];
          const std::uint64_t bit = std::uint64_t{1} << (cell & 63);
          if (state_[cell] == done_ || (word & bit) != 0) continue;
          word |= bit;
          if ((w & 15) == 0) {
            wb = pool[16 * wb];  // forward link, still intact
            w = 16 * wb + 1;
          }
          pool[w++] = cell;
        }
        if (b == head) break;
        b = pool[16 * b];
      }
      // Free the blocks after wb; restore the links head -> ... -> home on the rest.
      for (std::uint32_t b = pool[16 * wb]; b != nil;) {
        const std::uint32_t next = pool[16 * b];
        pool[16 * b] = free_;
        free_ = b;
        b = next;
      }
      prev = nil;
      for (std::uint32_t b = home;;) {
        const std::uint32_t next = pool[16 * b];
        pool[16 * b] = prev;
        if (b == wb) break;
        prev = b;
        b = next;
      }
      top_[s] = w;
    }
    std::fill(mark_.begin(), mark_.end(), std::uint64_t{0});
    ++compactions_;
  }

  std::array<std::uint32_t, ring_size> top_{};
  std::vector<std::uint32_t> pool_;
  std::vector<std::uint64_t> mark_;
  std::size_t compactions_ = 0;
  const std::uint8_t* state_ = nullptr;
  double inv_width_ = 1.0;
  double width_ = 1.0;
  std::int64_t current_ = 0;
  std::size_t size_ = 0;
  std::size_t cells_ = 0;
  std::uint32_t free_ = nil;
  std::uint32_t used_ = 0;
  std::uint32_t capacity_ = 0;
  std::uint8_t done_ = 0;
};

/// The untidy queue with linked entries and per-cell slots: 32 buckets per key step.
using untidy_linked_queue = basic_untidy_queue<32>;
/// The default untidy queue: array buckets, 64 buckets per key step (measured in docs/fmm.md:
/// 2-5 % faster than 32 on most grids and far closer to the exact order; with 32 buckets it pops
/// in exactly `untidy_linked_queue`'s order).
using untidy_queue = basic_untidy_array_queue<64>;

FILM_END_NAMESPACE
