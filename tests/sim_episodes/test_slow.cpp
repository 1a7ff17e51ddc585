// Replays in the simulator: ALFRED's expert low_actions in imported scenes (issue 7, "Real data")
// and the generator's oracle plans (every generated task is solvable by the oracle).
#include <film/sim/alfred_import.hpp>
#include <film/sim/detail/episodes_replay.hpp>
#include <film/sim/generator.hpp>

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "support/data.hpp"
#include "support/film_catch.hpp"

namespace fs = std::filesystem;
using namespace film;

// Issue 7's fidelity measure: at least 90 % of ALFRED's validated expert plans succeed in the imported
// scenes (measured 91.9 %, docs/sim_episodes.md).
TEST_CASE("replay: the expert actions of the ALFRED sample satisfy their goals", "[sim_episodes][data][slow]") {
  const auto alfred = film::testing::alfred_data_dir();
  FILM_REQUIRE_DATA(alfred, "ALFRED data");
  std::map<std::string, std::array<std::size_t, 2>> per_type;
  std::size_t n = 0, ok = 0;
  for (const char* split : {"train", "valid_seen"}) {
    const fs::path d = *alfred / "json_2.1.0" / split;
    if (!fs::is_directory(d)) continue;
    std::vector<fs::path> trajs;
    for (const auto& task : fs::directory_iterator(d))
      for (const auto& trial : fs::directory_iterator(task.path()))
        if (fs::exists(trial.path() / "traj_data.json")) trajs.push_back(trial.path() / "traj_data.json");
    std::sort(trajs.begin(), trajs.end());
    for (const auto& t : trajs) {
      const auto ep = sim::import_alfred(t, *alfred / "layouts");
      const auto r = sim::replay_expert(ep.start, ep.expert);
      auto& row = per_type[std::string(to_string(ep.start.goal.type))];
      ++row[0];
      row[1] += r.goals.success() ? 1 : 0;
      ++n;
      ok += r.goals.success() ? 1 : 0;
    }
  }
  REQUIRE(n > 1000);
  for (const auto& [k, row] : per_type)
    WARN(k << ": " << row[1] << " / " << row[0] << " = " << static_cast<double>(row[1]) / static_cast<double>(row[0]));
  const double rate = static_cast<double>(ok) / static_cast<double>(n);
  WARN("all: " << ok << " / " << n << " = " << rate);
  CHECK(rate >= 0.90);  // issue 7: goal conditions satisfied at the end for at least 90%
}

TEST_CASE("generator: 10,000 seeds generate without error and their oracle plans are well formed", "[sim_episodes][slow]") {
  const std::uint64_t seed0 = film::testing::test_seed(0);
  INFO("first seed " << seed0);
  std::array<std::size_t, task_type_count> per_type{};
  sim::generator_options fast;
  fast.verify_with_simulator = false;  // generation itself; solvability is the 300-task replay below
  for (std::uint64_t seed = seed0; seed < seed0 + 10000; ++seed) {
    INFO("seed " << seed);
    const auto ep = sim::generate_episode(seed, fast);
    ++per_type[static_cast<std::size_t>(ep.start.goal.type)];
    REQUIRE(ep.start.goal.expert_length == ep.expert.size());
    REQUIRE(!ep.expert.empty());
    for (const auto& st : ep.expert)
      if (is_interaction(st.kind)) REQUIRE(!st.object_id.empty());
  }
  for (std::size_t t = 0; t < task_type_count; ++t) CHECK(per_type[t] > 1000);
}

TEST_CASE("replay: oracle plans of 300 generated tasks satisfy their goals", "[sim_episodes][slow]") {
  const std::uint64_t seed0 = film::testing::test_seed(5000);
  std::size_t ok = 0;
  for (std::uint64_t seed = seed0; seed < seed0 + 300; ++seed) {
    const auto ep = sim::generate_episode(seed);
    const auto r = sim::replay_expert(ep.start, ep.expert);
    INFO("seed " << seed << " " << to_string(ep.start.goal.type));
    const std::string failure = r.first_failure ? "first failure at " + std::to_string(r.first_failure->step) + " " +
                                                      r.first_failure->action + ": " + r.first_failure->error
                                                : std::string("no failure");
    INFO(failure);
    CHECK(r.goals.success());
    ok += r.goals.success() ? 1 : 0;
  }
  WARN("oracle solved " << ok << " / 300");
}
