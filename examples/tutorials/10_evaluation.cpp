// Tutorial 10 — evaluation: run procedural episodes on a thread pool with film::run_episodes, measure
// them as ALFRED does (SR, GC, PLWSR, PLWGC; error modes of FILM's Table 3) and write report.json.
// examples/film_eval.cpp is the full tool. docs/tutorials/10_evaluation.md shows the output.
//
//   film_tutorial_10_evaluation [out_dir=10_eval_out] [episodes=4]
#include <film/agent/agent.hpp>
#include <film/agent/episode.hpp>
#include <film/eval/report.hpp>
#include <film/eval/runner.hpp>
#include <film/perception/ground_truth.hpp>
#include <film/search/policies.hpp>
#include <film/sim/generator.hpp>
#include <film/testing/archetypes.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "10_eval_out";
  const std::size_t episodes = argc > 2 ? static_cast<std::size_t>(std::atoi(argv[2])) : 4;

  // 1. One episode = one call with its own index and seed; it builds its own environment and agent,
  //    so results do not depend on the thread count.
  const auto run_one = [](const film::episode_context& ctx) {
    film::sim::generator_options g;
    g.size = film::sim::room_size::small;
    const auto ep = film::sim::generate_episode(ctx.seed, g);
    film::agent agent(film::ground_truth_perception{}, film::ground_truth_perception{},
                      film::testing::instruction_parser_archetype{}, film::receptacle_prior_search<8>{},
                      film::presets::film_sim());
    film::episode_result r = film::evaluate_sim_episode(ep.start, agent, ctx.seed);  // ground-truth language
    r.id = ep.start.goal.task_id;
    return r;
  };

  // 2. The runner: threads, seeds, episodes.jsonl (resumable; here a fresh file), progress bar.
  film::runner_options opt;
  opt.seed = 1;
  opt.threads = 2;
  opt.output = out / "episodes.jsonl";
  opt.resume = false;
  opt.progress = film::stderr_is_terminal() ? &std::cerr : nullptr;
  const film::run_outcome run = film::run_episodes(episodes, run_one, opt);
  for (const film::episode_result& r : run.results)
    std::printf("episode %zu  %-32s %-7s %u/%u conditions, %u steps (expert %u)  %s\n", r.index,
                std::string(film::to_string(r.type)).c_str(), r.success ? "success" : "failure", r.satisfied, r.total,
                r.steps, r.expert_length, std::string(film::to_string(r.mode)).c_str());

  // 3. ALFRED's aggregates (GC is a micro average) and the paper's table layouts.
  const film::metrics_accumulator acc = film::summarize(run.results);
  std::printf("\nSR %.3f  GC %.3f  PLWSR %.3f  PLWGC %.3f\n\n", acc.overall().sr(), acc.overall().gc(),
              acc.overall().plwsr(), acc.overall().plwgc());
  film::print_metrics_table(std::cout, acc);
  std::cout << '\n';
  film::print_error_mode_table(std::cout, acc);
  film::write_report(out / "report.json", acc, {{"suite", "procedural-small"}, {"threads", opt.threads}});
  std::printf("\nwrote %s and %s\n", opt.output.string().c_str(), (out / "report.json").string().c_str());
  return 0;
}
