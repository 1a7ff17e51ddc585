// Steady state allocates nothing: the frame-change kernels after their workspace has seen the frame
// size, and the automaton's next()/observe() cycle. A counting replacement of the global operator
// new (for this test executable) proves it.
#include <film/subtask/automaton.hpp>
#include <film/subtask/behaviours.hpp>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include "harness.hpp"
#include "support/data.hpp"
#include "support/film_catch.hpp"
#include "support/sanitizers.hpp"

// The replacement below is malloc-backed; g++ 12 then misreads every inlined `delete` of a
// `new`-ed block as mismatched. The pairing is correct (both sides are replaced here).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace {
std::atomic<std::size_t> allocations{0};
}  // namespace

// AddressSanitizer owns operator new/delete (and reports the replacement as a mismatch), so the
// counting replacement and these checks are compiled out under it.
#if !FILM_TEST_UNDER_ASAN
void* operator new(std::size_t n) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#define SUBTASK_SKIP_UNDER_ASAN() ((void)0)
#else
#define SUBTASK_SKIP_UNDER_ASAN()                                             \
  do {                                                                     \
    WARN("skipping: allocation counting is disabled under AddressSanitizer"); \
    return;                                                                \
  } while (false)
#endif

TEST_CASE("allocation: frame-change kernels allocate nothing once the workspace is sized", "[subtask]") {
  SUBTASK_SKIP_UNDER_ASAN();
  const auto seed = film::testing::test_seed(5);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  const int rows = 300, cols = 300;
  std::vector<std::uint8_t> a(static_cast<std::size_t>(rows * cols * 3)), b;
  for (auto& v : a) v = static_cast<std::uint8_t>(g());
  b = a;
  for (std::size_t i = 0; i < b.size(); i += 7) b[i] = static_cast<std::uint8_t>(b[i] + (g() % 3 == 0 ? 1 : 0));
  std::vector<std::uint8_t> out(static_cast<std::size_t>(rows * cols));
  const auto va = film::make_view(static_cast<const std::uint8_t*>(a.data()), rows, cols, 3);
  const auto vb = film::make_view(static_cast<const std::uint8_t*>(b.data()), rows, cols, 3);
  film::frame_change_workspace ws(rows, cols);
  const auto before = allocations.load();
  std::size_t sink = 0;
  for (int k = 0; k < 3; ++k) {
    sink += film::frame_change_success(va, vb, ws) ? 1 : 0;
    sink += film::largest_changed_component_px(va, vb, ws);
    sink += film::put_mask_from_frames(va, vb, film::make_view(out.data(), rows, cols), ws);
    sink += film::label_changed_pixels(va, vb, ws, [](std::size_t, std::size_t) {});
  }
  CHECK(allocations.load() == before);
  CHECK(sink > 0);
}

TEST_CASE("allocation: the automaton's next/observe cycle allocates nothing", "[subtask]") {
  SUBTASK_SKIP_UNDER_ASAN();
  const auto seed = film::testing::test_seed(6);
  INFO("seed " << seed);
  std::mt19937 g(static_cast<std::mt19937::result_type>(seed));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<film::decision_facts> facts(512);
  std::vector<film::action_outcome> outcomes(512);
  for (std::size_t i = 0; i < facts.size(); ++i) {
    facts[i].target_on_map = u(g) < 0.6;
    facts[i].target = u(g) < 0.5 ? film::testing::visible_at(300.0 * u(g)) : film::testing::absent();
    facts[i].ahead_free = u(g) < 0.8;
    facts[i].plan = static_cast<film::planner_advice>(static_cast<int>(u(g) * 5.0));
    outcomes[i] = {u(g) < 0.97, u(g) < 0.8, true};
  }
  film::automaton_config c;
  c.max_steps = 100000;
  c.max_failures = 100000;
  film::subtask_automaton a(c);
  using film::testing::st;
  using film::action_kind;
  const film::subtask_list list{st("Apple", action_kind::pickup_object), st("Fridge", action_kind::open_object, true),
                                st("Fridge", action_kind::put_object), st("Fridge", action_kind::close_object),
                                st("Apple", action_kind::pickup_object, true), st("CounterTop", action_kind::put_object, true)};
  std::size_t steps = 0, counted = 0, i = 0;
  for (int episode = 0; episode < 20; ++episode) {
    a.reset(list);  // reset() copies the list (allowed to allocate)
    const auto before = allocations.load();
    while (a.status() == film::episode_status::running) {
      const auto s = a.next(facts[i % facts.size()]);
      (void)a.observe(outcomes[i % outcomes.size()]);
      steps += s.act.kind == film::action_kind::stop ? 0 : 1;
      ++i;
    }
    counted += allocations.load() - before;
  }
  CHECK(counted == 0);
  CHECK(steps > 100);
}
