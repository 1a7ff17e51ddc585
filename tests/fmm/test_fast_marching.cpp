#include <film/fmm/fast_marching.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "reference_fmm.hpp"
#include "support/data.hpp"
#include "support/film_catch.hpp"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

struct grid {
  int rows, cols;
  std::vector<unsigned char> free;
  std::vector<film::cell> sources;
};

grid random_grid(std::mt19937& g, int rows, int cols, double density, int nsources) {
  grid gr{rows, cols, std::vector<unsigned char>(static_cast<std::size_t>(rows * cols), 1), {}};
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (auto& v : gr.free) v = u(g) < density ? 0 : 1;
  std::uniform_int_distribution<int> rr(0, rows - 1), cc(0, cols - 1);
  for (int k = 0; k < nsources; ++k) {
    film::cell c{rr(g), cc(g)};
    gr.free[static_cast<std::size_t>(c.row * cols + c.col)] = 1;
    gr.sources.push_back(c);
  }
  // A blob goal: a few adjacent cells next to the first source (FILM's object goals).
  if (nsources > 2) {
    const film::cell c0 = gr.sources[0];
    for (int dr = 0; dr < 3; ++dr)
      for (int dc = 0; dc < 2; ++dc) {
        film::cell c{std::min(rows - 1, c0.row + dr), std::min(cols - 1, c0.col + dc)};
        gr.free[static_cast<std::size_t>(c.row * cols + c.col)] = 1;
        gr.sources.push_back(c);
      }
  }
  return gr;
}

template <class Queue>
std::vector<double> solve(const grid& gr, film::fmm_options opt, film::fmm_result* res = nullptr,
                          std::span<const film::cell> queries = {}) {
  film::fmm_workspace<Queue> ws(static_cast<std::size_t>(gr.rows), static_cast<std::size_t>(gr.cols));
  std::vector<double> out(gr.free.size());
  film::fmm_problem pb;
  pb.traversable = film::make_view(gr.free.data(), gr.rows, gr.cols);
  pb.sources = gr.sources;
  pb.queries = queries;
  const auto r = film::fast_marching(pb, opt, ws, film::make_view(out.data(), gr.rows, gr.cols));
  if (res != nullptr) *res = r;
  return out;
}

std::vector<std::pair<int, int>> pairs(const std::vector<film::cell>& cs) {
  std::vector<std::pair<int, int>> p;
  for (auto c : cs) p.emplace_back(c.row, c.col);
  return p;
}

}  // namespace

TEMPLATE_TEST_CASE("fast_marching: exact heap equals the slow reference on random grids", "[fmm]", film::heap_queue,
                   film::binary_heap_queue) {
  const auto seed = film::testing::test_seed(20261214);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  film::testing::reference_fmm ref;
  for (int trial = 0; trial < 60; ++trial) {
    const int rows = 5 + trial % 17, cols = 4 + (trial * 7) % 23;
    const double density = (trial % 4) * 0.15;
    const grid gr = random_grid(g, rows, cols, density, 1 + trial % 5);
    for (int order : {1, 2}) {
      INFO("trial " << trial << " order " << order << " " << rows << "x" << cols);
      film::fmm_options opt;
      opt.order = order;
      opt.dx = trial % 3 == 0 ? 0.05 : 1.0;
      const auto expect = ref.solve(rows, cols, gr.free, pairs(gr.sources), order, opt.dx);
      const auto got = solve<TestType>(gr, opt);
      for (std::size_t i = 0; i < got.size(); ++i) {
        if (std::isinf(expect[i])) {
          REQUIRE(std::isinf(got[i]));
        } else {
          REQUIRE_THAT(got[i], WithinAbs(expect[i], 1e-12 * (1 + expect[i])));
        }
      }
    }
  }
}

TEST_CASE("fast_marching: the 4-ary and the binary heap give bit-identical fields and counts in every mode", "[fmm]") {
  // Their pops differ among equal keys, which the march freezes as one group, so no value may
  // differ: full fields, phi fronts, speed fields, early exits (plain and at the queries' level),
  // FMM*, caps, scikit-fmm's rule and the textbook one.
  const auto seed = film::testing::test_seed(4404);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int rows = 20 + trial % 23, cols = 18 + (trial * 5) % 29;
    const grid gr = random_grid(g, rows, cols, (trial % 4) * 0.12, 1 + trial % 5);
    const auto n = static_cast<std::size_t>(rows * cols);
    std::vector<double> speed(n), phi(n);
    for (std::size_t i = 0; i < n; ++i) speed[i] = gr.free[i] != 0 ? 0.3 + u(g) : 0.0;
    const double pr = rows * u(g), pc = cols * u(g), radius = 2.0 + 4.0 * u(g);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) phi[static_cast<std::size_t>(r * cols + c)] = std::hypot(r - pr, c - pc) - radius;
    std::vector<film::cell> queries;
    std::uniform_int_distribution<int> rr(0, rows - 1), cc(0, cols - 1);
    for (int k = 0; k < 1 + trial % 3; ++k) queries.push_back({rr(g), cc(g)});
    for (int mode = 0; mode < 7; ++mode) {
      for (int order : {1, 2}) {
        INFO("trial " << trial << " mode " << mode << " order " << order);
        film::fmm_options opt;
        opt.order = order;
        opt.skfmm_rule = trial % 2 == 0;
        film::fmm_problem pb;
        pb.traversable = film::make_view(gr.free.data(), rows, cols);
        pb.sources = gr.sources;
        if (mode == 1) {
          pb.sources = {};
          pb.phi = film::make_view(static_cast<const double*>(phi.data()), rows, cols);
        }
        if (mode == 2) pb.speed = film::make_view(static_cast<const double*>(speed.data()), rows, cols);
        if (mode >= 3 && mode <= 5) pb.queries = queries;
        if (mode == 4) opt.complete_query_level = true;
        if (mode == 5) opt.heuristic = true;
        if (mode == 6) opt.max_distance = 0.3 * (rows + cols);
        film::fmm_workspace<film::heap_queue> w4(static_cast<std::size_t>(rows), static_cast<std::size_t>(cols));
        film::fmm_workspace<film::binary_heap_queue> w2(static_cast<std::size_t>(rows), static_cast<std::size_t>(cols));
        std::vector<double> a(n), b(n);
        const auto ra = film::fast_marching(pb, opt, w4, film::make_view(a.data(), rows, cols));
        const auto rb = film::fast_marching(pb, opt, w2, film::make_view(b.data(), rows, cols));
        REQUIRE(ra.status == rb.status);
        REQUIRE(ra.frozen == rb.frozen);
        REQUIRE(ra.unreached == rb.unreached);
        REQUIRE(ra.max_value == rb.max_value);
        for (std::size_t i = 0; i < n; ++i) REQUIRE(std::bit_cast<std::uint64_t>(a[i]) == std::bit_cast<std::uint64_t>(b[i]));
        ++compared;
      }
    }
  }
  REQUIRE(compared == 40 * 7 * 2);
}

TEST_CASE("fast_marching: untidy queue reaches the same cells, with a small ordering error", "[fmm]") {
  const auto seed = film::testing::test_seed(7);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  double worst1 = 0.0;
  for (int trial = 0; trial < 30; ++trial) {
    const grid gr = random_grid(g, 30, 40, (trial % 3) * 0.15, 1 + trial % 4);
    for (int order : {1, 2}) {
      film::fmm_options opt;
      opt.order = order;
      opt.skfmm_rule = false;  // the textbook order-2 test (see fmm_options::skfmm_rule)
      const auto expect = solve<film::binary_heap_queue>(gr, opt);
      const auto got = solve<film::untidy_queue>(gr, opt);
      for (std::size_t i = 0; i < got.size(); ++i) {
        REQUIRE(std::isinf(got[i]) == std::isinf(expect[i]));
        if (order == 1 && !std::isinf(expect[i])) worst1 = std::max(worst1, std::fabs(got[i] - expect[i]));
      }
    }
  }
  // Order 1: a cell freezes at most one bucket (1/32 cell) early; the error stays below that.
  WARN("untidy queue, order 1: worst absolute difference to the exact order " << worst1 << " cells");
  REQUIRE(worst1 < 1.0 / 32);
}

TEST_CASE("fast_marching: the array and the linked untidy queues (32 buckets) give bit-identical fields", "[fmm]") {
  // Same pop order (lowest bucket, LIFO inside it), so every value and count must agree: fast path
  // (textbook rule), generic loop (scikit-fmm rule), early exit with FMM*, cap.
  const auto seed = film::testing::test_seed(13);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  for (int trial = 0; trial < 24; ++trial) {
    const grid gr = random_grid(g, 30 + trial, 40, (trial % 3) * 0.15, 1 + trial % 4);
    std::vector<film::cell> qs{{gr.rows / 2, gr.cols / 2}, {gr.rows - 1, gr.cols - 1}};
    for (int order : {1, 2})
      for (int mode = 0; mode < 4; ++mode) {
        film::fmm_options opt;
        opt.order = order;
        opt.skfmm_rule = mode == 1;
        if (mode == 2) opt.heuristic = true;
        if (mode == 3) opt.max_distance = 12.0;
        const std::vector<film::cell> none;
        const auto& q = mode == 2 ? qs : none;
        film::fmm_result ra, rb;
        const auto a = solve<film::basic_untidy_array_queue<32>>(gr, opt, &ra, q);
        const auto b = solve<film::untidy_linked_queue>(gr, opt, &rb, q);
        INFO("trial " << trial << " order " << order << " mode " << mode);
        REQUIRE(ra.frozen == rb.frozen);
        REQUIRE(ra.status == rb.status);
        for (std::size_t i = 0; i < a.size(); ++i)
          REQUIRE(std::bit_cast<std::uint64_t>(a[i]) == std::bit_cast<std::uint64_t>(b[i]));
      }
  }
}

TEST_CASE("fast_marching: untidy queue is as accurate as the exact order against the true distance", "[fmm]") {
  // Order 2 picks between equal upwind neighbours by visiting order, so the untidy queue's values
  // differ from the exact queue's where neighbours tie; both are judged against the exact
  // Euclidean distance to the nearest of several point sources in free space.
  const auto seed = film::testing::test_seed(11);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  const int n = 80;
  for (int trial = 0; trial < 5; ++trial) {
    grid gr{n, n, std::vector<unsigned char>(n * n, 1), {}};
    std::uniform_int_distribution<int> u(0, n - 1);
    for (int k = 0; k < 3; ++k) gr.sources.push_back({u(g), u(g)});
    film::fmm_options opt;
    opt.skfmm_rule = false;
    const auto a = solve<film::binary_heap_queue>(gr, opt);
    const auto b = solve<film::untidy_queue>(gr, opt);
    double ea = 0.0, eb = 0.0;
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) {
        double e = inf;
        for (auto s : gr.sources) e = std::min(e, std::hypot(r - s.row, c - s.col));
        if (e < 10) continue;
        const auto i = static_cast<std::size_t>(r * n + c);
        ea = std::max(ea, std::fabs(a[i] - e) / e);
        eb = std::max(eb, std::fabs(b[i] - e) / e);
      }
    WARN("order 2, worst relative error vs Euclidean at r >= 10: exact queue " << ea << ", untidy " << eb);
    REQUIRE(eb <= ea + 0.01);
  }
}

TEST_CASE("fast_marching: point source in free space against the Euclidean distance", "[fmm]") {
  const int n = 61, c0 = 30;
  grid gr{n, n, std::vector<unsigned char>(n * n, 1), {{c0, c0}}};
  double order1_worst = 0.0;
  for (int order : {1, 2}) {
    INFO("order " << order);
    film::fmm_options opt;
    opt.order = order;
    const auto got = solve<film::binary_heap_queue>(gr, opt);
    double worst_rel = 0.0;
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) {
        const double e = std::hypot(r - c0, c - c0);
        const double v = got[static_cast<std::size_t>(r * n + c)];
        // Along the axes both schemes are exact.
        if (r == c0 || c == c0) REQUIRE_THAT(v, WithinAbs(e, 1e-9));
        // The first-order scheme is monotone and overestimates.
        if (order == 1) REQUIRE(v >= e - 1e-9);
        if (e >= 10) worst_rel = std::max(worst_rel, std::fabs(v - e) / e);
      }
    // Order 1 stays within 8% at r >= 10 cells (its worst case is the diagonal); order 2 must be
    // more accurate than order 1 (docs/fmm.md lists both figures).
    WARN("order " << order << ": worst relative error at r >= 10: " << worst_rel);
    if (order == 1) {
      REQUIRE(worst_rel < 0.08);
      order1_worst = worst_rel;
    } else {
      REQUIRE(worst_rel < order1_worst);
    }
  }
}

TEST_CASE("fast_marching: a straight corridor and a source line are exact", "[fmm]") {
  // One-cell corridor along row 0 of a 3 x 50 grid (rows 1-2 blocked).
  grid corridor{3, 50, std::vector<unsigned char>(150, 0), {{0, 0}}};
  for (int c = 0; c < 50; ++c) corridor.free[static_cast<std::size_t>(c)] = 1;
  // A full column of sources in a free 20 x 30 grid: distance = column offset.
  grid line{20, 30, std::vector<unsigned char>(600, 1), {}};
  for (int r = 0; r < 20; ++r) line.sources.push_back({r, 4});
  for (int order : {1, 2}) {
    film::fmm_options opt;
    opt.order = order;
    opt.dx = 0.05;
    const auto a = solve<film::binary_heap_queue>(corridor, opt);
    for (int c = 0; c < 50; ++c) REQUIRE_THAT(a[static_cast<std::size_t>(c)], WithinAbs(0.05 * c, 1e-12));
    REQUIRE(std::isinf(a[50]));
    const auto b = solve<film::binary_heap_queue>(line, opt);
    for (int r = 0; r < 20; ++r)
      for (int c = 0; c < 30; ++c) REQUIRE_THAT(b[static_cast<std::size_t>(r * 30 + c)], WithinAbs(0.05 * std::abs(c - 4), 1e-12));
  }
}

TEST_CASE("fast_marching: travel time is distance over speed", "[fmm]") {
  const int n = 41;
  std::vector<double> speed(n * n, 2.5);
  std::vector<double> out_d(n * n), out_t(n * n);
  film::cell src[] = {{20, 13}};
  for (int order : {1, 2}) {
    film::fmm_options opt;
    opt.order = order;
    film::fmm_workspace<> ws(n, n);
    film::fmm_problem pb;
    pb.sources = src;
    (void)film::fast_marching(pb, opt, ws, film::make_view(out_d.data(), n, n));
    pb.speed = film::make_view(static_cast<const double*>(speed.data()), n, n);
    (void)film::fast_marching(pb, opt, ws, film::make_view(out_t.data(), n, n));
    for (int i = 0; i < n * n; ++i) REQUIRE_THAT(out_t[static_cast<std::size_t>(i)], WithinAbs(out_d[static_cast<std::size_t>(i)] / 2.5, 1e-9));
  }
  // 1-D varying speed: T(k) = sum of dx / F over the cells entered.
  std::vector<double> sp(30), t(30);
  for (int k = 0; k < 30; ++k) sp[static_cast<std::size_t>(k)] = 0.5 + 0.1 * k;
  film::fmm_workspace<> ws1(1, 30);
  film::cell s0[] = {{0, 0}};
  film::fmm_problem pb;
  pb.sources = s0;
  pb.speed = film::make_view(static_cast<const double*>(sp.data()), 1, 30);
  film::fmm_options opt;
  opt.order = 1;
  opt.dx = 0.25;
  (void)film::fast_marching(pb, opt, ws1, film::make_view(t.data(), 1, 30));
  double expect = 0.0;
  for (int k = 1; k < 30; ++k) {
    expect += 0.25 / sp[static_cast<std::size_t>(k)];
    REQUIRE_THAT(t[static_cast<std::size_t>(k)], WithinRel(expect, 1e-12));
  }
}

TEST_CASE("fast_marching: unreachable cells are +inf and counted", "[fmm]") {
  // A wall at column 10 splits a 12 x 20 grid.
  grid gr{12, 20, std::vector<unsigned char>(240, 1), {{5, 3}}};
  for (int r = 0; r < 12; ++r) gr.free[static_cast<std::size_t>(r * 20 + 10)] = 0;
  film::fmm_result res;
  const auto d = solve<film::binary_heap_queue>(gr, {}, &res);
  REQUIRE(res.status == film::fmm_status::complete);
  REQUIRE(res.blocked == 12);
  REQUIRE(res.frozen == 12 * 10);
  REQUIRE(res.unreached == 12 * 9);
  for (int r = 0; r < 12; ++r)
    for (int c = 10; c < 20; ++c) REQUIRE(std::isinf(d[static_cast<std::size_t>(r * 20 + c)]));
  double finite_max = 0.0;
  for (double v : d)
    if (!std::isinf(v)) finite_max = std::max(finite_max, v);
  REQUIRE(res.max_value == finite_max);
}

TEST_CASE("fast_marching: no source gives no_source and +inf everywhere", "[fmm]") {
  film::fmm_workspace<> ws(4, 4);
  std::vector<double> out(16, 0.0);
  std::vector<unsigned char> mask(16, 1);
  mask[5] = 0;
  film::cell src[] = {{1, 1}};  // on the blocked cell
  film::fmm_problem pb;
  pb.traversable = film::make_view(static_cast<const unsigned char*>(mask.data()), 4, 4);
  auto r = film::fast_marching(pb, {}, ws, film::make_view(out.data(), 4, 4));
  REQUIRE(r.status == film::fmm_status::no_source);
  pb.sources = src;
  r = film::fast_marching(pb, {}, ws, film::make_view(out.data(), 4, 4));
  REQUIRE(r.status == film::fmm_status::no_source);
  for (double v : out) REQUIRE(std::isinf(v));
  // FILM unmasks goal cells on obstacles (FILM_SPEC §2.5).
  film::fmm_options opt;
  opt.unblock_sources = true;
  r = film::fast_marching(pb, opt, ws, film::make_view(out.data(), 4, 4));
  REQUIRE(r.status == film::fmm_status::complete);
  REQUIRE(out[5] == 0.0);
  REQUIRE(out[6] == 1.0);
}

TEST_CASE("fast_marching: early exit freezes the query cells with their final values", "[fmm]") {
  const auto seed = film::testing::test_seed(99);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  for (int trial = 0; trial < 10; ++trial) {
    grid gr = random_grid(g, 80, 90, 0.2, 1);
    film::cell q{40, 45};
    gr.free[40 * 90 + 45] = 1;
    std::vector<film::cell> qs{q, {41, 45}};
    gr.free[41 * 90 + 45] = 1;
    for (int order : {1, 2}) {
      film::fmm_options opt;
      opt.order = order;
      film::fmm_result full, part;
      const auto a = solve<film::binary_heap_queue>(gr, opt, &full);
      const auto b = solve<film::binary_heap_queue>(gr, opt, &part, qs);
      for (auto c : qs) {
        const auto i = static_cast<std::size_t>(c.row * 90 + c.col);
        REQUIRE(b[i] == a[i]);
      }
      if (!std::isinf(a[40 * 90 + 45]) && !std::isinf(a[41 * 90 + 45])) {
        REQUIRE(part.status == film::fmm_status::queries_frozen);
        REQUIRE(part.frozen <= full.frozen);
      }
      // Every frozen cell of the early exit has its final value.
      for (std::size_t i = 0; i < a.size(); ++i)
        if (!std::isinf(b[i])) REQUIRE(b[i] == a[i]);
    }
  }
}

TEST_CASE("fast_marching: untidy early exit and cap stop the full untidy march, bit for bit", "[fmm]") {
  // The untidy queue's march is deterministic; stopping at the queries or at the cap must leave
  // every frozen cell with exactly the full solve's value (the fast path, skfmm_rule = false).
  const auto seed = film::testing::test_seed(123);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  for (int trial = 0; trial < 8; ++trial) {
    grid gr = random_grid(g, 70, 60, 0.1 * (trial % 3), 1 + trial % 4);
    const std::vector<film::cell> qs{{35, 30}, {36, 30}, {35, 31}};
    for (auto c : qs) gr.free[static_cast<std::size_t>(c.row * 60 + c.col)] = 1;
    for (int order : {1, 2}) {
      film::fmm_options opt;
      opt.order = order;
      opt.skfmm_rule = false;
      film::fmm_result full, part, capped;
      const auto a = solve<film::untidy_queue>(gr, opt, &full);
      const auto b = solve<film::untidy_queue>(gr, opt, &part, qs);
      opt.max_distance = 12.0;
      const auto c = solve<film::untidy_queue>(gr, opt, &capped);
      if (!std::isinf(a[35 * 60 + 30])) REQUIRE(part.status == film::fmm_status::queries_frozen);
      std::size_t finite_b = 0, finite_c = 0;
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (!std::isinf(b[i])) {
          ++finite_b;
          REQUIRE(b[i] == a[i]);
        }
        if (!std::isinf(c[i])) {
          ++finite_c;
          REQUIRE(c[i] == a[i]);
          REQUIRE(c[i] <= 12.0);
        } else if (a[i] < 11.5) {
          FAIL("cell " << i << " at " << a[i] << " < cap - 0.5 not frozen by the capped solve");
        }
      }
      REQUIRE(finite_b == part.frozen);
      REQUIRE(finite_c == capped.frozen);
    }
  }
}

TEMPLATE_TEST_CASE("fast_marching: complete_query_level freezes exactly the cells up to the queries' level", "[fmm]",
                   film::heap_queue, film::binary_heap_queue, film::untidy_queue, film::untidy_linked_queue) {
  // With one query cell q, the solve must freeze every cell whose full-solve value is not above
  // u(q), with that value (bit for bit: the march is the full one's prefix), and nothing above
  // u(q) beyond one bucket of the untidy queues (their pops are ordered by bucket only).
  using Queue = TestType;
  const auto seed = film::testing::test_seed(321);
  INFO("seed " << seed << " (FILM_TEST_SEED)");
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  std::uniform_int_distribution<int> pos(0, 59);
  std::size_t checked = 0, saved = 0;
  for (int trial = 0; trial < 24; ++trial) {
    grid gr = random_grid(g, 60, 60, 0.08 * (trial % 4), 1 + trial % 4);
    // The agent's cell and a 9-candidate window around it, as FILM's navigator queries it.
    const film::cell q{pos(g), pos(g)};
    gr.free[static_cast<std::size_t>(q.row * 60 + q.col)] = 1;
    std::vector<film::cell> window;
    for (int i = -5; i <= 5; i += 5)
      for (int j = -5; j <= 5; j += 5)
        if (q.row + i >= 0 && q.row + i < 60 && q.col + j >= 0 && q.col + j < 60) window.push_back({q.row + i, q.col + j});
    for (int order : {1, 2}) {
      INFO("trial " << trial << " order " << order << " query (" << q.row << ", " << q.col << ")");
      film::fmm_options opt;
      opt.order = order;
      opt.skfmm_rule = Queue::exact;  // the untidy queues' fast path
      film::fmm_result full, level, win;
      const auto a = solve<Queue>(gr, opt, &full);
      const auto w = solve<Queue>(gr, opt, &win, window);
      opt.complete_query_level = true;
      const std::vector<film::cell> qs{q};
      const auto b = solve<Queue>(gr, opt, &level, qs);
      const double lq = a[static_cast<std::size_t>(q.row * 60 + q.col)];
      if (std::isinf(lq)) {
        REQUIRE(level.status == film::fmm_status::complete);  // the query is never reached
        continue;
      }
      REQUIRE(level.status == film::fmm_status::queries_frozen);
      double margin = 0.0;  // one bucket of the untidy queues
      if constexpr (!Queue::exact) margin = 1.0 / static_cast<double>(Queue::buckets_per_step);
      std::size_t finite = 0;
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (!std::isinf(b[i])) {
          ++finite;
          REQUIRE(b[i] == a[i]);
          REQUIRE(b[i] <= lq + margin);
        } else if (a[i] <= lq) {
          FAIL("cell " << i << " at " << a[i] << " <= the query's " << lq << " not frozen");
        }
      }
      REQUIRE(finite == level.frozen);
      ++checked;
      if (win.status == film::fmm_status::queries_frozen && level.frozen < win.frozen) ++saved;
    }
  }
  INFO(checked << " solves checked; " << saved << " froze fewer cells than the 9-candidate window");
  CHECK(checked >= 30);
  CHECK(saved >= checked / 2);
  // A query on a source (the agent standing on its goal): the level is 0, so only the sources freeze.
  grid gr = random_grid(g, 40, 40, 0.1, 4);
  std::vector<film::cell> distinct = gr.sources;
  std::sort(distinct.begin(), distinct.end(), [](film::cell a, film::cell b) { return std::pair{a.row, a.col} < std::pair{b.row, b.col}; });
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  film::fmm_options opt;
  opt.skfmm_rule = Queue::exact;
  opt.complete_query_level = true;
  film::fmm_result on_source;
  const std::vector<film::cell> qs{gr.sources[0]};
  const auto b = solve<Queue>(gr, opt, &on_source, qs);
  REQUIRE(on_source.status == film::fmm_status::queries_frozen);
  REQUIRE(on_source.frozen == distinct.size());
  for (double v : b) REQUIRE((v == 0.0 || std::isinf(v)));
}

TEMPLATE_TEST_CASE("fast_marching: counts add up for full, early-exit, capped and unblocked solves", "[fmm]",
                   film::heap_queue, film::binary_heap_queue, film::untidy_queue) {
  // frozen / unreached / blocked are computed without a final pass over the grid; check them
  // against the output field: frozen = finite cells, blocked = mask zeros minus unblocked sources.
  const auto seed = film::testing::test_seed(5);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  for (int trial = 0; trial < 6; ++trial) {
    grid gr = random_grid(g, 40, 50, 0.25, 2);
    gr.free[0] = 0;  // a source on an obstacle (FILM's goal cells)
    gr.sources.push_back({0, 0});
    gr.sources.push_back(gr.sources.front());  // a duplicate source counts once
    std::size_t zeros = 0;
    for (auto v : gr.free) zeros += v == 0;
    const std::vector<film::cell> qs{{20, 25}, {39, 49}};
    for (bool unblock : {false, true})
      for (int mode = 0; mode < 3; ++mode) {
        film::fmm_options opt;
        opt.order = 1 + trial % 2;
        opt.skfmm_rule = TestType::exact;
        opt.unblock_sources = unblock;
        if (mode == 2) opt.max_distance = 9.0;
        film::fmm_result res;
        const auto d = solve<TestType>(gr, opt, &res, mode == 1 ? std::span<const film::cell>(qs) : std::span<const film::cell>{});
        std::size_t finite = 0;
        for (double v : d) finite += !std::isinf(v);
        INFO("trial " << trial << " unblock " << unblock << " mode " << mode);
        REQUIRE(res.frozen == finite);
        REQUIRE(res.blocked == zeros - (unblock ? 1 : 0));
        REQUIRE(res.frozen + res.unreached + res.blocked == gr.free.size());
      }
  }
}

TEST_CASE("fast_marching: FMM* heuristic freezes fewer cells and stays close at the query", "[fmm]") {
  const int n = 240;
  grid gr{n, n, std::vector<unsigned char>(n * n, 1), {{30, 200}}};
  for (int r = 20; r < 200; ++r) gr.free[static_cast<std::size_t>(r * n + 120)] = 0;  // a wall to go around
  std::vector<film::cell> qs;
  for (int r = 145; r <= 155; ++r)
    for (int c = 55; c <= 65; ++c) qs.push_back({r, c});
  for (int order : {1, 2}) {
    film::fmm_options opt;
    opt.order = order;
    film::fmm_result full;
    const auto a = solve<film::binary_heap_queue>(gr, opt, &full);
    double last_worst = 0.0;
    std::size_t last_frozen = 0;
    for (double w : {0.25, 0.5, 0.75, 1.0}) {
      opt.heuristic = true;
      opt.heuristic_weight = w;
      film::fmm_result star;
      const auto b = solve<film::binary_heap_queue>(gr, opt, &star, qs);
      REQUIRE(star.status == film::fmm_status::queries_frozen);
      REQUIRE(star.frozen < full.frozen);
      double worst = 0.0;
      for (auto c : qs) {
        const auto i = static_cast<std::size_t>(c.row * n + c.col);
        worst = std::max(worst, std::fabs(b[i] - a[i]) / a[i]);
      }
      WARN("FMM* order " << order << " weight " << w << ": froze " << star.frozen << " of " << full.frozen
                         << " cells; worst relative error at the queries " << worst);
      // A larger weight freezes fewer cells. The error on this room (docs/fmm.md: up to 7.6e-2 at
      // w = 1) is a regression guard, not a general bound: over 25 agent positions in the peer
      // benchmark's rooms w = 1 reached 0.2.
      if (last_frozen != 0) REQUIRE(star.frozen <= last_frozen);
      REQUIRE(worst < (w <= 0.5 ? 0.02 : 0.1));
      last_frozen = star.frozen;
      last_worst = worst;
    }
    (void)last_worst;
  }
}

TEST_CASE("fast_marching: the distance cap matches scikit-fmm's narrow band", "[fmm]") {
  grid gr{50, 50, std::vector<unsigned char>(2500, 1), {{25, 25}}};
  film::fmm_options opt;
  const auto a = solve<film::binary_heap_queue>(gr, opt);
  opt.max_distance = 7.5;
  film::fmm_result res;
  const auto b = solve<film::binary_heap_queue>(gr, opt, &res);
  REQUIRE(res.status == film::fmm_status::capped);
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] <= 7.5)
      REQUIRE(b[i] == a[i]);
    else
      REQUIRE(std::isinf(b[i]));
  }
}

TEST_CASE("fast_marching: phi fronts give the signed distance", "[fmm]") {
  // phi = col - 2.5 on a 6 x 10 grid: the zero contour runs between columns 2 and 3.
  const int rows = 6, cols = 10;
  std::vector<double> phi(rows * cols), out(rows * cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) phi[static_cast<std::size_t>(r * cols + c)] = c - 2.5;
  for (int order : {1, 2}) {
    film::fmm_workspace<> ws(rows, cols);
    film::fmm_problem pb;
    pb.phi = film::make_view(static_cast<const double*>(phi.data()), rows, cols);
    film::fmm_options opt;
    opt.order = order;
    opt.dx = 0.5;
    const auto res = film::fast_marching(pb, opt, ws, film::make_view(out.data(), rows, cols));
    REQUIRE(res.status == film::fmm_status::complete);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) REQUIRE_THAT(out[static_cast<std::size_t>(r * cols + c)], WithinAbs(0.5 * (c - 2.5), 1e-12));
  }
}

TEST_CASE("fast_marching: bad input throws specific errors", "[fmm][errors]") {
  using Catch::Matchers::Contains;
  film::fmm_workspace<> ws(4, 5);
  film::cell ok[] = {{1, 1}};
  film::cell off[] = {{4, 0}};
  film::fmm_problem pb;
  pb.sources = ok;
  film::fmm_options opt;
  opt.order = 3;
  REQUIRE_THROWS_WITH(film::fast_marching(pb, opt, ws), Contains("options.order 3"));
  opt = {};
  opt.dx = 0.0;
  REQUIRE_THROWS_WITH(film::fast_marching(pb, opt, ws), Contains("options.dx 0"));
  opt = {};
  opt.max_distance = std::nan("");
  REQUIRE_THROWS_AS(film::fast_marching(pb, opt, ws), std::invalid_argument);
  opt = {};
  opt.heuristic = true;
  REQUIRE_THROWS_WITH(film::fast_marching(pb, opt, ws), Contains("heuristic needs query"));
  opt = {};
  pb.sources = off;
  REQUIRE_THROWS_WITH(film::fast_marching(pb, opt, ws), Contains("source (4, 0) is off the 4 x 5 grid"));
  pb.sources = ok;
  pb.queries = off;
  REQUIRE_THROWS_WITH(film::fast_marching(pb, opt, ws), Contains("query (4, 0)"));
  pb.queries = {};
  std::vector<unsigned char> m(20, 1);
  pb.traversable = film::make_view(static_cast<const unsigned char*>(m.data()), 5, 4);
  REQUIRE_THROWS_WITH(film::fast_marching(pb, opt, ws), Contains("traversable has shape 5 x 4, expected 4 x 5"));
  pb.traversable = {};
  std::vector<double> sp(20, 1.0);
  sp[7] = -1.0;
  pb.speed = film::make_view(static_cast<const double*>(sp.data()), 4, 5);
  REQUIRE_THROWS_WITH(film::fast_marching(pb, opt, ws), Contains("speed(1, 2) = -1"));
  sp[7] = std::nan("");
  REQUIRE_THROWS_WITH(film::fast_marching(pb, opt, ws), Contains("speed(1, 2) = nan"));
  pb.speed = {};
  std::vector<double> phi(20, 1.0);
  phi[3] = std::nan("");
  pb.phi = film::make_view(static_cast<const double*>(phi.data()), 4, 5);
  REQUIRE_THROWS_WITH(film::fast_marching(pb, opt, ws), Contains("phi(0, 3) is NaN"));
  pb.phi = {};
  std::vector<double> out(20);
  REQUIRE_THROWS_WITH(film::fast_marching(pb, opt, ws, film::make_view(out.data(), 2, 10)), Contains("out has shape 2 x 10"));
  film::fmm_workspace<> empty;
  REQUIRE_THROWS_WITH(film::fast_marching(pb, opt, empty), Contains("workspace is empty"));
  REQUIRE_THROWS_WITH(film::fmm_workspace<>(0, 3), Contains("rows and cols must be > 0"));
  // The workspace stays usable after an error.
  const auto r = film::fast_marching(pb, opt, ws);
  REQUIRE(r.status == film::fmm_status::complete);
  REQUIRE(ws.value(1, 1) == 0.0);
  REQUIRE(ws.value(1, 2) == 1.0);
}

TEST_CASE("fast_marching: the blockwise field copy and blocked count equal the per-cell rule", "[fmm]") {
  // detail::copy_frozen (plain copy / fill / select per 32-cell block), detail::count_blocked and
  // detail::mask_states (byte-sized partial sums) against the one-cell-at-a-time definition, on
  // rows made of runs of random states and lengths (uniform blocks, mixed blocks, row tails),
  // lengths across the 32-cell block and the 255-cell partial sum.
  const auto seed = film::testing::test_seed(977);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  std::uniform_int_distribution<int> state(0, 3), run(1, 80);
  std::uniform_real_distribution<double> value(-50.0, 50.0);
  for (std::size_t n : {1u, 7u, 8u, 31u, 32u, 33u, 64u, 100u, 241u, 255u, 256u, 600u}) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<std::uint8_t> s(n);
      for (std::size_t c = 0; c < n;) {
        const auto st = static_cast<std::uint8_t>(state(g));
        for (int k = run(g); k > 0 && c < n; --k) s[c++] = st;
      }
      std::vector<double> d(n), out(n, std::numeric_limits<double>::quiet_NaN());
      for (double& v : d) v = value(g);
      film::detail::copy_frozen(s.data(), d.data(), out.data(), n);
      std::size_t blocked = 0;
      for (std::size_t c = 0; c < n; ++c) {
        INFO("n " << n << " cell " << c << " state " << int(s[c]));
        REQUIRE(out[c] == (s[c] == film::detail::fmm_frozen ? d[c] : inf));
        blocked += s[c] == film::detail::fmm_mask;
      }
      REQUIRE(film::detail::count_blocked(s.data(), n) == blocked);
      // detail::mask_states: the states of a mask row (0 = blocked) and their blocked count.
      std::vector<std::uint8_t> m(n), ms(n, 7);
      for (std::size_t c = 0; c < n; ++c) m[c] = s[c] == film::detail::fmm_mask ? 0 : static_cast<std::uint8_t>(1 + s[c] * 60);
      REQUIRE(film::detail::mask_states(m.data(), ms.data(), n) == blocked);
      for (std::size_t c = 0; c < n; ++c) {
        INFO("n " << n << " cell " << c << " mask " << int(m[c]));
        REQUIRE(ms[c] == (m[c] != 0 ? film::detail::fmm_far : film::detail::fmm_mask));
      }
    }
  }
}

TEST_CASE("fast_marching_resume: after changed cells it gives a fresh solve's field and counts, bit for bit", "[fmm]") {
  // Random grids solved in one workspace, then the mask changed (cells blocked and unblocked in a
  // patch, sometimes next to a source, sometimes none); the resumed solve must equal a fresh solve
  // of the new mask in every value, the status and every count, for full fields, early exits at the
  // queries' level, plain early exits and caps, at both orders and with FILM's unblocked sources.
  const auto seed = film::testing::test_seed(2026);
  INFO("seed " << seed << " (FILM_TEST_SEED)");
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  std::size_t kept_any = 0, replays = 0, fallbacks = 0;
  for (int trial = 0; trial < 160; ++trial) {
    INFO("trial " << trial);
    const int rows = 30 + trial % 23, cols = 40 + trial % 17;
    grid gr = random_grid(g, rows, cols, 0.05 * (trial % 5), 1 + trial % 4);
    film::fmm_options opt;
    opt.order = 1 + trial % 2;
    opt.unblock_sources = trial % 3 == 0;
    if (opt.unblock_sources)  // FILM's goal cells on obstacles
      for (const auto& s : gr.sources) gr.free[static_cast<std::size_t>(s.row * cols + s.col)] = trial % 2 == 0 ? 0 : 1;
    std::vector<film::cell> queries;
    const int mode = trial % 4;  // 0 full, 1 query level, 2 plain early exit, 3 cap
    std::uniform_int_distribution<int> rr(0, rows - 1), cc(0, cols - 1);
    if (mode == 1 || mode == 2) queries.push_back({rr(g), cc(g)});
    if (mode == 1) opt.complete_query_level = true;
    if (mode == 3) opt.max_distance = 5.0 + trial % 20;
    film::fmm_workspace<> ws(static_cast<std::size_t>(rows), static_cast<std::size_t>(cols));
    film::fmm_problem pb;
    pb.sources = gr.sources;
    pb.queries = queries;
    pb.traversable = film::make_view(gr.free.data(), rows, cols);
    (void)film::fast_marching(pb, opt, ws);
    for (int step = 0; step < 3; ++step) {
      // Change a patch: flip cells with probability 0.3 (none in one step of four).
      std::vector<unsigned char> next = gr.free;
      if ((trial + step) % 4 != 0) {
        const int r0 = rr(g), c0 = cc(g), h = 1 + trial % 6, w = 1 + (trial / 3) % 6;
        std::uniform_real_distribution<double> u(0.0, 1.0);
        for (int r = r0; r < std::min(rows, r0 + h); ++r)
          for (int c = c0; c < std::min(cols, c0 + w); ++c)
            if (u(g) < 0.3) next[static_cast<std::size_t>(r * cols + c)] ^= 1;
      }
      gr.free = next;
      if (mode == 1 || mode == 2) queries[0] = {rr(g), cc(g)};  // the agent moved
      pb.traversable = film::make_view(gr.free.data(), rows, cols);
      pb.queries = queries;
      std::vector<double> resumed(gr.free.size()), fresh(gr.free.size());
      const auto a = film::fast_marching_resume(pb, opt, ws, film::make_view(resumed.data(), rows, cols));
      film::fmm_workspace<> ws2(static_cast<std::size_t>(rows), static_cast<std::size_t>(cols));
      const auto b = film::fast_marching(pb, opt, ws2, film::make_view(fresh.data(), rows, cols));
      REQUIRE(a.status == b.status);
      REQUIRE(a.frozen == b.frozen);
      REQUIRE(a.unreached == b.unreached);
      REQUIRE(a.blocked == b.blocked);
      REQUIRE(std::bit_cast<std::uint64_t>(a.max_value) == std::bit_cast<std::uint64_t>(b.max_value));
      std::size_t differing = 0;
      for (std::size_t i = 0; i < fresh.size(); ++i)
        differing += std::bit_cast<std::uint64_t>(resumed[i]) != std::bit_cast<std::uint64_t>(fresh[i]);
      INFO("step " << step << ", kept " << a.kept << " of " << a.frozen);
      REQUIRE(differing == 0);
      kept_any += a.kept > 0;
      fallbacks += a.kept == 0;
      replays += a.kept > 0 && a.kept < a.frozen;
    }
  }
  // The cases the comparison covers: most resumes keep values and march on; some fall back.
  INFO("resumed " << kept_any << ", marched on after keeping " << replays << ", fell back " << fallbacks);
  CHECK(kept_any > 200);
  CHECK(replays > 150);
  CHECK(fallbacks > 10);
}

TEST_CASE("fast_marching_resume: another source set or other options solve afresh", "[fmm]") {
  grid gr{20, 20, std::vector<unsigned char>(400, 1), {{2, 2}}};
  film::fmm_workspace<> ws(20, 20);
  film::fmm_problem pb;
  pb.traversable = film::make_view(gr.free.data(), 20, 20);
  pb.sources = gr.sources;
  film::fmm_options opt;
  (void)film::fast_marching(pb, opt, ws);
  gr.free[10 * 20 + 10] = 0;
  // The same problem: values kept.
  CHECK(film::fast_marching_resume(pb, opt, ws).kept > 0);
  // Another source: a fresh solve (nothing kept), with its own values.
  const std::vector<film::cell> other{{15, 15}};
  pb.sources = other;
  auto r = film::fast_marching_resume(pb, opt, ws);
  CHECK(r.kept == 0);
  CHECK(ws.value(15, 15) == 0.0);
  CHECK(ws.value(2, 2) > 10.0);
  // Another order: a fresh solve.
  opt.order = 1;
  r = film::fast_marching_resume(pb, opt, ws);
  CHECK(r.kept == 0);
  // A resume after a fresh solve of order 1 with the same options keeps values again.
  CHECK(film::fast_marching_resume(pb, opt, ws).kept > 0);
  // No source: no_source, as a fresh solve says, with every value +inf.
  pb.sources = {};
  r = film::fast_marching_resume(pb, opt, ws);
  CHECK(r.status == film::fmm_status::no_source);
  CHECK(r.kept == 0);
  CHECK(std::isinf(ws.value(15, 15)));
  CHECK(film::fast_marching_resume(pb, opt, ws).status == film::fmm_status::no_source);
  // Bad input throws as fast_marching() does.
  opt.dx = 0.0;
  REQUIRE_THROWS_AS(film::fast_marching_resume(pb, opt, ws), std::invalid_argument);
}

namespace {
// A queue policy with only the documented member functions (no cursor()): the march must drive
// it through them (detail::member_cursor) and give the heap's values.
struct members_only_heap {
  static constexpr bool exact = true;
  film::heap_queue q;
  void reset(std::size_t cells, double key_step) { q.reset(cells, key_step); }
  [[nodiscard]] bool empty() const noexcept { return q.empty(); }
  [[nodiscard]] double top_key() const noexcept { return q.top_key(); }
  void push(std::uint32_t cell, double key) noexcept { q.push(cell, key); }
  void update(std::uint32_t cell, double key) noexcept { q.update(cell, key); }
  std::uint32_t pop(double& key) noexcept { return q.pop(key); }
};
template <class Q>
constexpr bool has_cursor = requires(Q& q) { q.cursor(); };
static_assert(!has_cursor<members_only_heap> && has_cursor<film::heap_queue>);
}  // namespace

TEST_CASE("fast_marching: a queue policy without a cursor works through its member functions", "[fmm]") {
  const auto seed = film::testing::test_seed(77);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  for (int trial = 0; trial < 12; ++trial) {
    const grid gr = random_grid(g, 25 + trial, 30, (trial % 3) * 0.15, 1 + trial % 4);
    for (int order : {1, 2}) {
      film::fmm_options opt;
      opt.order = order;
      film::fmm_result ra, rb;
      const auto a = solve<film::heap_queue>(gr, opt, &ra);
      const auto b = solve<members_only_heap>(gr, opt, &rb);
      REQUIRE(ra.frozen == rb.frozen);
      REQUIRE(ra.status == rb.status);
      for (std::size_t i = 0; i < a.size(); ++i)
        REQUIRE(std::bit_cast<std::uint64_t>(a[i]) == std::bit_cast<std::uint64_t>(b[i]));
    }
  }
}
