#include <film/concepts/any.hpp>
#include <film/testing/archetypes.hpp>

#include <array>
#include <string>
#include <vector>

#include "support/film_catch.hpp"

namespace {
struct constant_depth {
  float value;
  void estimate_depth(const film::observation&, film::depth_view out) {
    for (std::size_t r = 0; r < out.shape[0]; ++r)
      for (std::size_t c = 0; c < out.shape[1]; ++c) out(r, c) = value;
  }
};
// Reads the number of steps into the confidence, so the test sees which overload ran.
struct step_counting_parser {
  film::parsed_instruction parse(std::string_view) { return with_confidence(0.25); }
  film::parsed_instruction parse(std::string_view, std::span<const std::string> steps) {
    return with_confidence(0.5 + 0.1 * static_cast<double>(steps.size()));
  }
  static film::parsed_instruction with_confidence(double c) {
    film::parsed_instruction p;
    p.confidence = c;
    return p;
  }
};
static_assert(film::StepAwareInstructionParser<step_counting_parser>);
static_assert(!film::StepAwareInstructionParser<film::testing::instruction_parser_archetype>);
struct counting_env {
  int steps = 0;
  film::observation reset() { return {}; }
  film::step_result step(const film::action&) { return {{}, ++steps % 2 == 0, "odd", false}; }
};
}  // namespace

TEST_CASE("any_*: type-erased backends forward to the wrapped model", "[concepts][any]") {
  film::any_depth_estimator d(constant_depth{2.5f});
  std::vector<float> buf(6, 0.0f);
  d.estimate_depth({}, film::make_view(buf.data(), 2, 3));
  CHECK(buf == std::vector<float>(6, 2.5f));

  film::any_environment e(counting_env{});
  CHECK_FALSE(e.step(film::action::move_ahead()).success);
  CHECK(e.step(film::action::move_ahead()).success);

  film::any_search_policy<8> q(film::testing::search_policy_archetype<8>{});
  std::vector<float> grid(64, 0.0f);
  q.predict_goal({}, film::make_view(grid.data(), 8, 8));
  CHECK(grid[63] == 1.0f / 64.0f);

  film::any_instruction_parser p(film::testing::instruction_parser_archetype{});
  CHECK(p.parse("anything").confidence == 0.0);
  film::any_segmenter s(film::testing::segmenter_archetype{});
  std::vector<std::int32_t> l(4, 7), k(4, 7);
  s.segment({}, {film::make_view(l.data(), 2, 2), film::make_view(k.data(), 2, 2)});
  CHECK(l == std::vector<std::int32_t>(4, -1));
}

TEST_CASE("parse_instruction: steps reach a step-aware parser, a goal-only parser ignores them", "[concepts][any]") {
  const std::array<std::string, 2> steps{"walk to the fridge", "put the apple in the fridge"};
  step_counting_parser aware;
  CHECK(film::parse_instruction(aware, "goal", steps).confidence == Approx(0.7));
  CHECK(film::parse_instruction(aware, "goal", {}).confidence == 0.25);  // no steps: the goal-only overload
  film::testing::instruction_parser_archetype goal_only;
  CHECK(film::parse_instruction(goal_only, "goal", steps).confidence == 0.0);

  film::any_instruction_parser any_aware(step_counting_parser{});
  CHECK(any_aware.parse("goal", steps).confidence == Approx(0.7));
  CHECK(any_aware.parse("goal").confidence == 0.25);
  film::any_instruction_parser any_goal_only(film::testing::instruction_parser_archetype{});
  CHECK(any_goal_only.parse("goal", steps).confidence == 0.0);
}
