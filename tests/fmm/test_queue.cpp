// The queues against plain models of their contracts. The untidy queues (lazy deletion): a pop
// returns a cell of the lowest occupied bucket, the one that entered that bucket last (LIFO), and
// the pool's compaction keeps that order. The exact heap: a pop returns a minimum key.
#include <film/fmm/queue.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "support/data.hpp"
#include "support/film_catch.hpp"

namespace {

struct model_cell {
  bool queued = false;
  std::uint64_t bucket = 0;  // absolute bucket index
  std::uint64_t seq = 0;     // when the cell entered that bucket
};

// The model's bucket of `key` (current bucket `current`, `inv_width` buckets per key unit): keys
// below the current bucket go into it, keys beyond the ring into its last bucket.
template <class Queue>
std::uint64_t model_bucket(double key, std::uint64_t current, double inv_width) {
  const double b = std::floor(key * inv_width);
  const std::uint64_t last = current + Queue::ring_size - 2;
  if (b < static_cast<double>(current)) return current;
  if (!(b < static_cast<double>(last))) return last;
  return static_cast<std::uint64_t>(b);
}

// The cell the model pops: lowest bucket, the newest arrival inside it.
std::size_t model_pop(const std::vector<model_cell>& m) {
  std::size_t want = m.size();
  for (std::size_t i = 0; i < m.size(); ++i)
    if (m[i].queued && (want == m.size() || m[i].bucket < m[want].bucket ||
                        (m[i].bucket == m[want].bucket && m[i].seq > m[want].seq)))
      want = i;
  return want;
}

// Pops q and checks it against the model (cell and key); the model's cell leaves the queue and
// `current` moves to its bucket. Returns the popped cell.
template <class Queue>
std::size_t pop_and_check(Queue& q, std::vector<model_cell>& m, std::uint64_t& current, double inv_width) {
  const std::size_t want = model_pop(m);
  double key = -1.0;
  const std::uint32_t got = q.pop(key);
  REQUIRE(got == want);
  current = m[want].bucket;
  REQUIRE(key == static_cast<double>(current) / inv_width);
  m[want].queued = false;
  return want;
}

}  // namespace

TEST_CASE("untidy queue: pops follow bucket order, LIFO within a bucket, through pool compaction", "[fmm]") {
  using queue = film::basic_untidy_queue<32>;
  const auto seed = film::testing::test_seed(4242);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  // Few cells and many key changes: the entry pool (cells + cells/4 + ring size) fills up with
  // stale entries several times, so compaction runs.
  constexpr std::size_t cells = 48;
  constexpr double step = 1.0;
  constexpr double inv_width = 32.0 / step;
  queue q;
  for (int round = 0; round < 3; ++round) {  // reuse: reset with entries left queued
    q.reset(cells, step);
    std::vector<model_cell> m(cells);
    std::uint64_t current = 0, seq = 0;
    std::size_t queued = 0, pops = 0, moves = 0;
    const auto bucket_of = [&](double key) { return model_bucket<queue>(key, current, inv_width); };
    std::uniform_real_distribution<double> ahead(0.0, 3.5 * step), frac(0.0, 1.0);
    std::uniform_int_distribution<std::size_t> pick(0, cells - 1);
    for (int op = 0; op < 20000; ++op) {
      const double now = static_cast<double>(current) / inv_width;
      const int kind = static_cast<int>(g() % 10);
      const std::size_t c = pick(g);
      if (kind < 2 && !m[c].queued) {  // push
        const double key = now + ahead(g);
        q.push(static_cast<std::uint32_t>(c), key);
        m[c] = {true, bucket_of(key), ++seq};
        ++queued;
      } else if (kind < 9 && m[c].queued) {  // lower the key (as the solver does)
        // Mostly one bucket down (many stale entries per cell), sometimes anywhere below.
        const double top = static_cast<double>(m[c].bucket + 1) / inv_width;
        const double key = frac(g) < 0.7 ? std::max(0.0, (static_cast<double>(m[c].bucket) - 0.5) / inv_width)
                                         : now + (top - now) * frac(g);  // keys stay >= 0 (the precondition)
        q.update(static_cast<std::uint32_t>(c), key);
        const std::uint64_t b = bucket_of(key);
        if (b != m[c].bucket) {
          m[c] = {true, b, ++seq};
          ++moves;
        }
      } else if (kind == 9 && queued > 0) {  // pop
        pop_and_check(q, m, current, inv_width);
        --queued;
        ++pops;
      }
      REQUIRE(q.size() == queued);
      REQUIRE(q.empty() == (queued == 0));
    }
    CHECK(pops > 1000);
    CHECK(moves > 10 * (cells + cells / 4 + queue::ring_size));  // far more entries than the pool holds
  }
}

TEST_CASE("untidy array queue: same pop order as the model, stale entries found by state, through compaction",
          "[fmm]") {
  using queue = film::basic_untidy_array_queue<32>;
  const auto seed = film::testing::test_seed(4243);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  // Many key changes per cell before it is popped: stale entries fill the block pool
  // (2 · ring size + 1.25 · cells / 15 blocks of 15 entries), so compaction runs.
  constexpr std::size_t cells = 2000;
  constexpr double step = 1.0;
  constexpr double inv_width = 32.0 / step;
  constexpr std::uint8_t far = 0, narrow = 1, done = 2;
  queue q;
  std::size_t total_pops = 0;
  for (int round = 0; round < 3; ++round) {  // reuse: reset with entries left queued
    std::vector<std::uint8_t> state(cells, far);
    q.reset(cells, step, state.data(), done);
    std::vector<model_cell> m(cells);
    std::vector<double> key_of(cells, 0.0);
    std::uint64_t current = 0, seq = 0;
    std::size_t queued = 0, pops = 0, moves = 0;
    std::vector<std::size_t> band;  // the queued cells, to pick lowered keys from
    const auto bucket_of = [&](double key) { return model_bucket<queue>(key, current, inv_width); };
    std::uniform_real_distribution<double> ahead(0.0, 3.5 * step), frac(0.0, 1.0);
    std::uniform_int_distribution<std::size_t> pick(0, cells - 1);
    for (int op = 0; op < 60000; ++op) {
      const double now = static_cast<double>(current) / inv_width;
      const int kind = static_cast<int>(g() % 40);
      std::size_t c = pick(g);
      if (kind < 2 && state[c] == far) {  // push (once per cell)
        const double key = now + ahead(g);
        q.push(static_cast<std::uint32_t>(c), key);
        state[c] = narrow;
        key_of[c] = key;
        m[c] = {true, bucket_of(key), ++seq};
        ++queued;
        band.push_back(c);
      } else if (kind < 39 && !band.empty()) {  // lower the key of a queued cell
        std::uniform_int_distribution<std::size_t> in_band(0, band.size() - 1);
        const std::size_t bi = in_band(g);
        c = band[bi];
        if (state[c] != narrow) {  // popped since: drop it from the list
          band[bi] = band.back();
          band.pop_back();
          continue;
        }
        const double top = static_cast<double>(m[c].bucket + 1) / inv_width;
        double key = frac(g) < 0.7 ? (static_cast<double>(m[c].bucket) - 0.5) / inv_width : now + (top - now) * frac(g);
        key = std::max(0.0, std::min(key, key_of[c]));
        q.lower(static_cast<std::uint32_t>(c), key_of[c], key);
        key_of[c] = key;
        const std::uint64_t b = bucket_of(key);
        if (b < m[c].bucket) {
          m[c] = {true, b, ++seq};
          ++moves;
        }
      } else if (kind == 39 && queued > 0) {  // pop
        state[pop_and_check(q, m, current, inv_width)] = done;  // the caller's side of the contract
        --queued;
        ++pops;
      }
      REQUIRE(q.size() == queued);
      REQUIRE(q.empty() == (queued == 0));
    }
    CHECK(pops > 1000);
    CHECK(moves > 5 * cells);
    total_pops += pops;
  }
  CHECK(q.compactions() > 0);  // the pool filled with stale entries and was compacted
  WARN("array queue model test: " << total_pops << " pops, " << q.compactions() << " compactions");
}

TEMPLATE_TEST_CASE("exact heaps: pop a minimum key under pushes and key changes both ways, small and large heaps, "
                   "members and cursor",
                   "[fmm]", film::heap_queue, film::binary_heap_queue) {
  // The model is a plain key array (the minimum found by a scan). The band sizes cross the binary
  // heap's branchless_from (both ways of choosing a child); keys repeat (ties) and
  // go up as well as down (order 2 can raise a tentative value). Odd rounds drive the heap through
  // a cursor committed now and then, as the marching loop does.
  const auto seed = film::testing::test_seed(9127);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  constexpr std::size_t cells = 3000;
  constexpr double none = -1.0;  // model: not queued
  TestType q;
  std::size_t large_pops = 0, small_pops = 0;
  for (int round = 0; round < 4; ++round) {
    q.reset(cells, 1.0);  // reuse: entries left queued from the round before
    std::vector<double> key_of(cells, none);
    std::vector<std::size_t> band;  // queued cells (may hold popped ones; skipped)
    std::size_t queued = 0;
    const std::size_t target = round < 2 ? 60 : 1500;  // band size the pushes aim at
    auto c = q.cursor();
    const bool through_cursor = round % 2 == 1;
    std::uniform_int_distribution<int> coarse(0, 400);  // keys in steps of 1/8: many ties
    std::uniform_int_distribution<std::size_t> pick(0, cells - 1);
    for (int op = 0; op < 40000; ++op) {
      const int kind = static_cast<int>(g() % 8);
      if (kind < 3 && queued < target) {  // push a cell not queued
        const std::size_t cell = pick(g);
        if (key_of[cell] != none) continue;
        const double key = coarse(g) / 8.0;
        through_cursor ? c.push(static_cast<std::uint32_t>(cell), key) : q.push(static_cast<std::uint32_t>(cell), key);
        key_of[cell] = key;
        band.push_back(cell);
        ++queued;
      } else if (kind < 6 && !band.empty()) {  // change a queued cell's key, up or down
        std::uniform_int_distribution<std::size_t> in_band(0, band.size() - 1);
        const std::size_t bi = in_band(g);
        const std::size_t cell = band[bi];
        if (key_of[cell] == none) {
          band[bi] = band.back();
          band.pop_back();
          continue;
        }
        const double key = coarse(g) / 8.0;
        through_cursor ? c.update(static_cast<std::uint32_t>(cell), key)
                       : q.update(static_cast<std::uint32_t>(cell), key);
        key_of[cell] = key;
      } else if (queued > 0) {  // pop: a minimum key, and that cell's key
        double lowest = std::numeric_limits<double>::infinity();
        for (double k : key_of)
          if (k != none && k < lowest) lowest = k;
        REQUIRE((through_cursor ? c.top_key() : q.top_key()) == lowest);
        double key = -2.0;
        const std::uint32_t got = through_cursor ? c.pop(key) : q.pop(key);
        REQUIRE(key == lowest);
        REQUIRE(key_of[got] == lowest);
        key_of[got] = none;
        (queued > 128 ? large_pops : small_pops) += 1;
        --queued;
      }
      if (through_cursor && op % 97 == 0) {  // hand the state back and take a fresh cursor
        q.commit(c);
        REQUIRE(q.size() == queued);
        c = q.cursor();
      }
      REQUIRE((through_cursor ? c.size : q.size()) == queued);
    }
    if (through_cursor) q.commit(c);
    REQUIRE(q.size() == queued);
    REQUIRE(q.empty() == (queued == 0));
  }
  CHECK(small_pops > 1000);
  CHECK(large_pops > 1000);
}
