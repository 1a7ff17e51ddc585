// Steady-state solves allocate nothing: operator new is counted while a reused workspace solves.
#include <film/fmm/fast_marching.hpp>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "support/film_catch.hpp"

// The replacement below is malloc-backed; g++ 12 then misreads every inlined `delete` of a
// `new`-ed block as mismatched (at -O3). The pairing is correct (both sides are replaced here).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

TEMPLATE_TEST_CASE("fast_marching: a reused workspace allocates nothing", "[fmm][alloc]", film::heap_queue,
                   film::binary_heap_queue, film::untidy_queue, film::untidy_linked_queue) {
  const std::size_t n = 120;
  std::vector<unsigned char> mask(n * n, 1);
  for (std::size_t r = 10; r < 100; ++r) mask[r * n + 60] = 0;
  std::vector<double> speed(n * n, 1.5), out(n * n);
  std::vector<film::cell> src{{5, 5}, {6, 5}}, q{{100, 100}};
  film::fmm_workspace<TestType> ws(n, n);
  film::fmm_problem pb;
  pb.traversable = film::make_view(static_cast<const unsigned char*>(mask.data()), n, n);
  pb.sources = src;
  film::fmm_options opt;
  (void)film::fast_marching(pb, opt, ws, film::make_view(out.data(), n, n));  // first call may allocate
  pb.speed = film::make_view(static_cast<const double*>(speed.data()), n, n);
  (void)film::fast_marching(pb, opt, ws, film::make_view(out.data(), n, n));
  const long before = g_allocations.load();
  for (int order : {1, 2}) {
    opt.order = order;
    (void)film::fast_marching(pb, opt, ws, film::make_view(out.data(), n, n));
    pb.queries = q;
    opt.heuristic = true;
    (void)film::fast_marching(pb, opt, ws);
    opt.heuristic = false;
    pb.queries = {};
  }
  REQUIRE(g_allocations.load() == before);
}
