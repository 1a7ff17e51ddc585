// The search kernels allocate nothing in steady state (STYLE.md §6): a counting global operator new.
#include <film/search/coarse_grid.hpp>
#include <film/search/policies.hpp>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "support/film_catch.hpp"
#include "support/sanitizers.hpp"

// The replacement below is malloc-backed; g++ 12 then misreads every inlined `delete` of a
// `new`-ed block as mismatched (at -O3). The pairing is correct (both sides are replaced here).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace {
std::atomic<bool> counting{false};
std::atomic<std::size_t> allocations{0};
}  // namespace

// AddressSanitizer owns operator new/delete; replacing them there trips its alloc-dealloc checks,
// so the counting allocator exists (and the test runs) only in non-sanitized builds.
#if FILM_TEST_UNDER_ASAN
#define FILM_TEST_COUNTING_NEW 0
#else
#define FILM_TEST_COUNTING_NEW 1
void* operator new(std::size_t n) {
  if (counting.load()) ++allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif

TEST_CASE("search: masks, sampling, ground truth and policies allocate nothing in steady state", "[search][alloc]") {
  if (!FILM_TEST_COUNTING_NEW) {
    WARN("skipping: allocation counting is disabled under AddressSanitizer");
    return;
  }
  const std::size_t m = 96;
  std::vector<film::class_id> classes(4, film::no_class);
  for (auto c : film::film_large_objects()) classes.push_back(c);
  std::vector<float> map(classes.size() * m * m, 0.0f);
  for (std::size_t i = 0; i < m; ++i) map[10 * m + i] = map[i * m + 80] = 1.0f;           // walls
  for (std::size_t i = 0; i < m * m / 2; ++i) map[m * m + i] = 1.0f;                       // explored half
  for (std::size_t r = 30; r < 40; ++r)
    for (std::size_t c = 30; c < 40; ++c) map[(4 + 7) * m * m + r * m + c] = 1.0f;         // CounterTop
  film::search_input in;
  in.map = film::make_view(static_cast<const float*>(map.data()), classes.size(), m, m);
  in.channel_classes = classes.data();
  in.channel_count = classes.size();
  in.target = film::alfred_class("Apple");
  in.env_steps = 100;
  film::coarse_grid<8> grid(m);
  film::uniform_search<8> uni;
  film::receptacle_prior_search<8> prior;
  std::vector<float> dist(64), gt(64);
  film::rng g(1);
  const auto plane0 = film::make_view(static_cast<const float*>(map.data()), m, m);
  const auto cat = film::make_view(static_cast<const float*>(map.data() + (4 + 7) * m * m), m, m);
  const auto run = [&] {
    grid.compute_exploration_mask(plane0, {50, 50});
    grid.compute_exploration_mask(plane0, {10, 3});  // on the wall: convex-hull rule
    grid.coarse_ground_truth(cat, film::make_view(gt.data(), 8, 8));
    uni.predict_goal(in, film::make_view(dist.data(), 8, 8));
    prior.predict_goal(in, film::make_view(dist.data(), 8, 8));
    for (int k = 0; k < 10; ++k) {
      const auto s = prior.grid()->sample_goal(film::make_view(static_cast<const float*>(dist.data()), 8, 8), g);
      (void)s;
    }
  };
  run();  // first call sizes the policies' grids
  allocations = 0;
  counting = true;
  run();
  counting = false;
  CHECK(allocations.load() == 0);
  // the counter works: a vector allocates
  counting = true;
  std::vector<int> probe(10);
  counting = false;
  CHECK(allocations.load() >= 1);
}
