// film_record_fmm: records the fast-marching problems FILM's planner poses while the agent runs
// episodes, as .npy files film_fmm and scikit-fmm read, so that solvers can be compared on the
// problems of real decisions instead of synthetic grids (benchmarks/peers/fmm_decisions.py).
//
//   film_record_fmm --out DIR [--episodes 20]                                  # procedural episodes
//   film_record_fmm --alfred ../shared/data/alfred --split valid_seen --stride 8 --every 10 --out DIR
//
// The agent is film's FILM configuration (presets::film_sim(); `--planner film+` adds film+'s rules)
// with ground-truth perception and language. At every `--every`-th decision of an episode in which
// the navigator planned (solved, or reused its distance field), the decision's last FMM problem is
// written: `DIR/<k>_mask.npy` (the padded traversable map, uint8, 1 = traversable), `<k>_sources.npy`
// (the target cells, K×2 int32 row, col) and `<k>_agent.npy` (the agent's cell, 1×2 int32), k = 00000,
// 00001, … over the run, plus one JSON line per problem in `DIR/problems.jsonl`. FILM solves exactly
// this problem with scikit-fmm at that decision (FILM_SPEC §2.5: the goal cells unmasked, order 2).
#include <film/agent/agent.hpp>
#include <film/agent/episode.hpp>
#include <film/core/rng.hpp>
#include <film/eval/progress.hpp>
#include <film/io/npy.hpp>
#include <film/perception/ground_truth.hpp>
#include <film/search/policies.hpp>
#include <film/sim/alfred_import.hpp>
#include <film/sim/generator.hpp>
#include <film/sim/simulator.hpp>
#include <film/testing/archetypes.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

using policy = film::receptacle_prior_search<8>;
using gt_agent = film::agent<film::ground_truth_perception, film::ground_truth_perception,
                             film::testing::instruction_parser_archetype, policy>;

struct settings {
  std::string alfred, split = "valid_seen", planner = "film", out;
  std::size_t episodes = 0, stride = 1, every = 10;
  std::uint64_t seed = 0;
  bool quiet = false;
};

// The simulator, with a look at the agent before each action is executed: act() has just returned,
// so the navigator holds the problem of the decision that chose the action.
struct recording_env {
  recording_env(film::sim::simulator& s, const gt_agent& a,
                std::function<void(std::size_t planned, std::size_t solves, bool reused)> f)
      : sim(s), agent(a), on_plan(std::move(f)) {}
  film::sim::simulator& sim;
  const gt_agent& agent;
  // Called once per planning decision: its index in the episode, the FMM solves it ran, whether it
  // reused the distance field instead (no solve).
  std::function<void(std::size_t planned, std::size_t solves, bool reused)> on_plan;
  std::size_t seen_plans = 0;     // navigator solves + field reuses at the last look
  std::size_t planned = 0;        // decisions of this episode that planned
  std::size_t solves_before = 0;  // navigator solves at the last planning decision

  film::observation reset() { return sim.reset(); }
  film::step_result step(const film::action& a) {
    const auto& nav = agent.planner();
    const std::size_t plans = nav.fmm_solves() + nav.field_reuses();
    if (plans > seen_plans) {
      on_plan(planned++, nav.fmm_solves() - solves_before, nav.fmm_solves() == solves_before);
      seen_plans = plans;
      solves_before = nav.fmm_solves();
    }
    return sim.step(a);
  }
};

void write_problem(const fs::path& dir, std::size_t k, const film::navigator<>& nav) {
  char name[16];
  std::snprintf(name, sizeof name, "%05zu", k);
  const std::string stem = (dir / name).string();
  const film::const_mask_view trav = nav.traversable();
  xt::xtensor<std::uint8_t, 2> mask = xt::zeros<std::uint8_t>({trav.shape[0], trav.shape[1]});
  for (std::size_t r = 0; r < trav.shape[0]; ++r)
    for (std::size_t c = 0; c < trav.shape[1]; ++c) mask(r, c) = trav(r, c) != 0 ? 1 : 0;
  film::save_npy(stem + "_mask.npy", mask);
  const auto sources = nav.fmm_sources();
  xt::xtensor<std::int32_t, 2> src = xt::zeros<std::int32_t>({sources.size(), std::size_t{2}});
  for (std::size_t i = 0; i < sources.size(); ++i) {
    src(i, 0) = sources[i].row;
    src(i, 1) = sources[i].col;
  }
  film::save_npy(stem + "_sources.npy", src);
  xt::xtensor<std::int32_t, 2> agent = {{nav.agent_cell().row, nav.agent_cell().col}};
  film::save_npy(stem + "_agent.npy", agent);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"film_record_fmm: record the FMM problems of FILM's planner as .npy files (see the file comment)"};
  settings s;
  app.add_option("--out", s.out, "output folder (created; problems.jsonl and <k>_{mask,sources,agent}.npy)")->required();
  app.add_option("--alfred", s.alfred, "ALFRED data folder (json_2.1.0/, layouts/); without it, procedural episodes");
  app.add_option("--split", s.split, "ALFRED split folder under json_2.1.0/")->capture_default_str();
  app.add_option("--episodes", s.episodes, "episodes to run (default: 20 procedural, every ALFRED episode)");
  app.add_option("--stride", s.stride, "run every S-th episode of the list (ALFRED splits: spread over the tasks)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--every", s.every, "record every K-th planning decision of an episode (the first included)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--planner", s.planner, "film (FILM's rules) | film+")
      ->capture_default_str()
      ->check(CLI::IsMember({"film", "film+"}));
  app.add_option("--seed", s.seed, "run seed (episode k uses derive_seed(seed, k))")->capture_default_str();
  app.add_flag("--quiet", s.quiet, "no progress bar");
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<film::sim::alfred_split_entry> alfred;
    if (!s.alfred.empty()) alfred = film::sim::list_alfred_split(s.alfred, s.split);
    std::vector<std::size_t> chosen;  // episode indices
    const std::size_t listed = s.alfred.empty() ? (s.episodes > 0 ? s.episodes * s.stride : 20 * s.stride) : alfred.size();
    for (std::size_t k = 0; k < listed; k += s.stride) chosen.push_back(k);
    if (s.episodes > 0 && chosen.size() > s.episodes) chosen.resize(s.episodes);
    const fs::path out_dir(s.out);
    fs::create_directories(out_dir);
    std::ofstream manifest(out_dir / "problems.jsonl", std::ios::binary | std::ios::trunc);
    if (!manifest) throw std::runtime_error("film_record_fmm: --out: cannot write " + (out_dir / "problems.jsonl").string());

    film::agent_config cfg = film::presets::film_sim();
    if (s.planner == "film+") film::presets::enable_film_plus(cfg, film::presets::depth_source::ground_truth);
    film::progress_bar bar(std::cerr, chosen.size(), 0, film::stderr_is_terminal());
    std::size_t problems = 0;
    for (const std::size_t index : chosen) {
      film::sim::scene scene;
      std::string id;
      if (!alfred.empty()) {
        film::sim::import_options io;
        io.annotation = alfred[index].annotation;
        auto ep = film::sim::import_alfred(alfred[index].trajectory, fs::path(s.alfred) / "layouts", io);
        scene = std::move(ep.start);
        id = ep.task + ":" + std::to_string(io.annotation);
      } else {
        auto ep = film::sim::generate_episode(film::derive_seed(s.seed, index));
        scene = std::move(ep.start);
        id = scene.goal.task_id;
      }
      film::sim::simulator sim(scene);
      gt_agent a({}, {}, {}, policy{}, cfg);
      const auto record = [&](std::size_t planned, std::size_t solves, bool reused) {
        if (planned % s.every != 0) return;
        write_problem(out_dir, problems, a.planner());
        const film::cell ag = a.planner().agent_cell();
        manifest << nlohmann::json{{"problem", problems},
                                   {"episode", index},
                                   {"id", id},
                                   {"planned_decision", planned},
                                   {"agent", {ag.row, ag.col}},
                                   {"sources", a.planner().fmm_sources().size()},
                                   {"solves", solves},
                                   {"reused", reused}}
                        .dump()
                 << '\n';
        ++problems;
      };
      recording_env env{sim, a, record};
      (void)film::run_episode(env, a, scene.goal.sentence, film::instruction_of(scene.goal),
                              film::derive_seed(s.seed, index));
      if (!s.quiet) bar.tick();
    }
    if (!s.quiet) bar.finish();
    manifest.flush();
    if (!manifest) throw std::runtime_error("film_record_fmm: writing " + (out_dir / "problems.jsonl").string() + " failed");
    std::cout << "film_record_fmm: " << problems << " problems from " << chosen.size() << " episodes in "
              << out_dir.string() << '\n';
  } catch (const std::exception& e) {
    std::fprintf(stderr, "film_record_fmm: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
