// film_search_ablation — the FILM paper's Tables 5–6 on film::sim's procedural suite: success rate
// and "% 1st Goal Found" of the agent with its semantic search policy (the receptacle prior) and
// without it, on the same seeded episodes, by room size (small ≈ 4 × 3.5 m, large ≈ 7 × 5.5 m).
//
//   film_search_ablation --episodes 100 --threads 2 --out out/search_ablation
//   film_search_ablation --episodes 20 --policies prior,uniform,none --sizes large
//
// Policies: `prior` = FILM (receptacle_prior_search<8>, used for small targets after 30 steps, as FILM);
// `prior-early` = the same policy consulted from the first search goal on (policy_min_steps = 0);
// `uniform` = the same agent with uniform_search<8> in the policy slot; `none` = FILM without its policy
// (presets::film_alfred_without_policy(): uniform search goal, planner without the semantic-policy rule).
//
// Episode k of a room size is film::sim::generate_episode(derive_seed(seed + size, k), {.size = size})
// and the agent's seed is derive_seed(seed, k): every policy meets exactly the same scenes, tasks and
// random draws, so the comparison is paired.
//
// "% 1st Goal Found" is the paper's definition (§5.3): the percentage of episodes in which the first
// goal object (the target of subtask 0, e.g. the Apple of "put an apple in the fridge") was found.
// film decides it from the agent's per-decision log with film::first_goal_found() (eval/error_modes.hpp):
// some decision of subtask 0 had its target's category on the semantic map or in the segmentation,
// or the agent got past subtask 0. "When" is the index of the first such record in
// agent.decision_records() — one record per act() call, i.e. per primitive action.
//
// Writes <out>/episodes.jsonl (resumable), <out>/ablation.json and <out>/ablation.png (bars), and
// prints the tables.
#include <film/agent/agent.hpp>
#include <film/agent/episode.hpp>
#include <film/concepts/any.hpp>
#include <film/eval/error_modes.hpp>
#include <film/eval/progress.hpp>
#include <film/eval/report.hpp>
#include <film/eval/runner.hpp>
#include <film/io/png.hpp>
#include <film/perception/ground_truth.hpp>
#include <film/search/policies.hpp>
#include <film/sim/generator.hpp>
#include <film/testing/archetypes.hpp>  // ground-truth language: the parser slot is never called

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using ablation_agent = film::agent<film::ground_truth_perception, film::ground_truth_perception,
                                   film::testing::instruction_parser_archetype, film::any_search_policy<8>>;

ablation_agent make_agent(const std::string& policy) {
  film::agent_config cfg = policy == "none" ? film::presets::film_alfred_without_policy() : film::presets::film_alfred();
  cfg.automaton.success = film::success_source::environment;  // as presets::film_sim() (it says why)
  if (policy == "prior-early") cfg.policy_min_steps = 0;      // the policy from the first search goal on
  const bool prior = policy == "prior" || policy == "prior-early";
  film::any_search_policy<8> q = prior ? film::any_search_policy<8>{film::receptacle_prior_search<8>{}}
                                       : film::any_search_policy<8>{film::uniform_search<8>{}};
  return ablation_agent({}, {}, {}, std::move(q), cfg);
}

// One (size, policy) cell of the tables.
struct group {
  std::size_t episodes = 0, successes = 0, found = 0;
  std::vector<double> found_act;  // act() index of the first sighting, episodes where it was found
  film::metrics_accumulator metrics;
};

// Wilson score interval (95 %) of a proportion k/n, as fractions.
std::array<double, 2> wilson(std::size_t k, std::size_t n) {
  if (n == 0) return {NAN, NAN};
  const double z = 1.96, nn = static_cast<double>(n), p = static_cast<double>(k) / nn;
  const double d = 1 + z * z / nn, c = (p + z * z / (2 * nn)) / d;
  const double h = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / d;
  return {std::max(0.0, c - h), std::min(1.0, c + h)};
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// Grouped bars: for each room size, SR then % 1st Goal Found, one bar per policy, with 95 % Wilson
// whiskers; grid lines every 25 %.
void write_bars(const fs::path& file, const std::vector<std::vector<group>>& g, std::size_t policies) {
  constexpr std::size_t H = 300, bar = 22, gap = 14, margin = 20;
  const std::size_t metrics = g.size() * 2;
  const std::size_t W = 2 * margin + metrics * (policies * bar + gap);
  std::vector<std::uint8_t> img(H * W * 3, 255);
  const auto fill = [&](std::size_t x0, std::size_t x1, std::size_t y0, std::size_t y1, film::rgb8 c) {
    for (std::size_t y = y0; y < y1 && y < H; ++y)
      for (std::size_t x = x0; x < x1 && x < W; ++x) {
        std::uint8_t* p = &img[(y * W + x) * 3];
        p[0] = c.r;
        p[1] = c.g;
        p[2] = c.b;
      }
  };
  const std::size_t top = margin, bottom = H - margin, span = bottom - top;
  const auto y_of = [&](double v) { return bottom - static_cast<std::size_t>(std::lround(std::clamp(v, 0.0, 1.0) * static_cast<double>(span))); };
  for (int q = 0; q <= 4; ++q) fill(margin / 2, W - margin / 2, y_of(q / 4.0), y_of(q / 4.0) + 1, {200, 200, 200});
  const std::array<film::rgb8, 3> colour{{{40, 110, 220}, {240, 150, 30}, {120, 120, 120}}};
  std::size_t x = margin;
  for (const auto& sizes : g)
    for (int m = 0; m < 2; ++m) {
      for (std::size_t p = 0; p < policies; ++p) {
        const group& c = sizes[p];
        const std::size_t k = m == 0 ? c.successes : c.found;
        const double v = c.episodes ? static_cast<double>(k) / static_cast<double>(c.episodes) : 0.0;
        fill(x + 2, x + bar - 2, y_of(v), bottom, colour[p % colour.size()]);
        const auto ci = wilson(k, c.episodes);
        if (std::isfinite(ci[0])) {
          fill(x + bar / 2 - 1, x + bar / 2 + 1, y_of(ci[1]), y_of(ci[0]) + 1, {0, 0, 0});
          fill(x + bar / 2 - 4, x + bar / 2 + 4, y_of(ci[1]), y_of(ci[1]) + 1, {0, 0, 0});
          fill(x + bar / 2 - 4, x + bar / 2 + 4, y_of(ci[0]), y_of(ci[0]) + 1, {0, 0, 0});
        }
        x += bar;
      }
      x += gap;
    }
  fill(margin / 2, W - margin / 2, bottom, bottom + 2, {0, 0, 0});
  film::write_png(file, film::make_view(static_cast<const std::uint8_t*>(img.data()), H, W, std::size_t{3}));
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t episodes = 100, threads = 2;
  std::uint64_t seed = 1;
  std::vector<std::string> policies{"prior", "none"}, size_names{"small", "large"};
  std::string out = "out/search_ablation";
  bool fresh = false, quiet = false;
  CLI::App app{"film_search_ablation: SR and % 1st Goal Found with and without the search policy, by room size"};
  app.add_option("--episodes", episodes, "episodes per room size (every policy runs the same ones)")->capture_default_str();
  app.add_option("--policies", policies, "comma list of prior | prior-early | uniform | none")
      ->delimiter(',')
      ->check(CLI::IsMember({"prior", "prior-early", "uniform", "none"}))
      ->capture_default_str();
  app.add_option("--sizes", size_names, "comma list of small | large")
      ->delimiter(',')
      ->check(CLI::IsMember({"small", "large"}))
      ->capture_default_str();
  app.add_option("--seed", seed, "run seed")->capture_default_str();
  app.add_option("--threads", threads, "worker threads")->capture_default_str();
  app.add_option("--out", out, "output folder")->capture_default_str();
  app.add_flag("--fresh", fresh, "start a new episodes.jsonl instead of resuming");
  app.add_flag("--quiet", quiet, "no progress bar");
  CLI11_PARSE(app, argc, argv);

  try {
    std::vector<film::sim::room_size> sizes;
    for (const auto& name : size_names)
      sizes.push_back(name == "small" ? film::sim::room_size::small : film::sim::room_size::large);
    if (policies.empty() || sizes.empty() || episodes == 0)
      throw std::invalid_argument("--episodes, --policies and --sizes must not be empty");
    const std::size_t P = policies.size(), S = sizes.size();
    // Index = (k · S + size) · P + policy: paired runs are neighbours, so a partial run stays balanced.
    const auto decode = [&](std::size_t i) {
      return std::array<std::size_t, 3>{i / (S * P), (i / P) % S, i % P};
    };

    const auto run_one = [&](const film::episode_context& ctx) {
      const auto [k, si, pi] = decode(ctx.index);
      film::sim::generator_options go;
      go.size = sizes[si];
      const auto ep = film::sim::generate_episode(film::derive_seed(seed + static_cast<std::uint64_t>(sizes[si]), k), go);
      auto agent = make_agent(policies[pi]);
      const std::uint64_t agent_seed = film::derive_seed(seed, k);
      film::episode_result r = film::evaluate_sim_episode(ep.start, agent, agent_seed);
      r.id = std::string(film::sim::to_string(sizes[si])) + "/" + policies[pi] + "/" + std::to_string(k) + ":" +
             ep.start.goal.task_id;
      film::episode_log log;
      log.decisions = agent.decision_records();
      r.extra["first_goal_found_paper"] = film::first_goal_found(log) ? 1.0 : 0.0;
      for (std::size_t d = 0; d < log.decisions.size(); ++d) {
        const auto& rec = log.decisions[d];
        if (rec.subtask_index > 0 || rec.target_on_map || rec.target_in_view) {
          r.extra["first_goal_found_at_act"] = static_cast<double>(d);
          break;
        }
      }
      if (!log.decisions.empty()) {
        const film::class_id t = log.decisions.front().target;
        const auto& small = film::film_small_objects();
        r.extra["first_goal_small"] = std::find(small.begin(), small.end(), t) != small.end() ? 1.0 : 0.0;
      }
      return r;
    };

    film::runner_options ro;
    ro.seed = seed;
    ro.threads = threads;
    ro.output = fs::path(out) / "episodes.jsonl";
    ro.resume = !fresh;
    if (!quiet) {
      ro.progress = &std::cerr;
      ro.progress_redraw = film::stderr_is_terminal();
    }
    const film::run_outcome run = film::run_episodes(episodes * S * P, run_one, ro);

    std::vector<std::vector<group>> g(S, std::vector<group>(P));
    // paired[si][pi]: episodes where only policy pi (not policy 0) succeeded / found, and the reverse.
    std::vector<std::vector<std::array<std::size_t, 4>>> paired(S, std::vector<std::array<std::size_t, 4>>(P));
    std::vector<const film::episode_result*> by_index(episodes * S * P, nullptr);
    for (const auto& r : run.results) by_index[r.index] = &r;
    for (const auto& r : run.results) {
      const auto [k, si, pi] = decode(r.index);
      group& c = g[si][pi];
      ++c.episodes;
      c.metrics.add(r);
      c.successes += r.success ? 1 : 0;
      const bool found = r.extra.at("first_goal_found_paper") > 0.5;
      c.found += found ? 1 : 0;
      if (found) c.found_act.push_back(r.extra.at("first_goal_found_at_act"));
      const film::episode_result* base = by_index[r.index - pi];
      if (pi > 0 && base != nullptr) {
        const bool base_found = base->extra.at("first_goal_found_paper") > 0.5;
        auto& q = paired[si][pi];
        q[0] += base->success && !r.success;  // only policies[0] succeeded
        q[1] += !base->success && r.success;  // only this policy succeeded
        q[2] += base_found && !found;
        q[3] += !base_found && found;
      }
    }

    nlohmann::json j;
    j["config"] = {{"suite", "procedural"}, {"episodes_per_size", episodes}, {"policies", policies}, {"sizes", size_names},
                   {"seed", seed}, {"threads", threads}, {"perception", "gt"}, {"language", "gt"},
                   {"elapsed_s", run.elapsed_s}, {"ran", run.ran}, {"resumed", run.resumed},
                   {"first_goal_found", "film::first_goal_found(episode_log): a subtask-0 decision had its target on "
                                        "the map or in view, or the agent passed subtask 0"}};
    std::printf("film_search_ablation: %zu episodes (%zu run now, %zu resumed) in %.0f s, seed %llu\n\n",
                run.results.size(), run.ran, run.resumed, run.elapsed_s, static_cast<unsigned long long>(seed));
    std::printf("%-8s %-8s %8s %16s %8s %22s %14s\n", "room", "policy", "episodes", "SR % [95% CI]", "GC %",
                "1st Goal Found % [CI]", "median act #");
    for (std::size_t si = 0; si < S; ++si)
      for (std::size_t pi = 0; pi < P; ++pi) {
        const group& c = g[si][pi];
        const auto sr = wilson(c.successes, c.episodes), fg = wilson(c.found, c.episodes);
        const double n = static_cast<double>(std::max<std::size_t>(1, c.episodes));
        const std::string size_name(film::sim::to_string(sizes[si]));
        const double gc = c.metrics.overall().gc();
        std::printf("%-8s %-8s %8zu %6.2f [%4.1f,%4.1f] %8.2f %9.2f [%4.1f,%4.1f] %14.1f\n", size_name.c_str(),
                    policies[pi].c_str(), c.episodes, 100.0 * static_cast<double>(c.successes) / n, 100 * sr[0],
                    100 * sr[1], 100 * gc, 100.0 * static_cast<double>(c.found) / n, 100 * fg[0], 100 * fg[1],
                    median(c.found_act));
        nlohmann::json cell{{"episodes", c.episodes},
                            {"successes", c.successes},
                            {"SR", static_cast<double>(c.successes) / n},
                            {"SR_ci95", sr},
                            {"GC", gc},
                            {"PLWSR", c.metrics.overall().plwsr()},
                            {"first_goal_found", static_cast<double>(c.found) / n},
                            {"first_goal_found_count", c.found},
                            {"first_goal_found_ci95", fg},
                            {"median_first_goal_act", median(c.found_act)}};
        if (pi > 0)
          cell["paired_vs_" + policies[0]] = {{"only_" + policies[0] + "_success", paired[si][pi][0]},
                                              {"only_" + policies[pi] + "_success", paired[si][pi][1]},
                                              {"only_" + policies[0] + "_found", paired[si][pi][2]},
                                              {"only_" + policies[pi] + "_found", paired[si][pi][3]}};
        j["by_size"][size_name][policies[pi]] = cell;
      }
    std::printf("\nPaired (same episodes) against '%s':\n", policies[0].c_str());
    for (std::size_t si = 0; si < S; ++si)
      for (std::size_t pi = 1; pi < P; ++pi) {
        const auto& q = paired[si][pi];
        std::printf("  %-6s %-8s success only with %s: %zu, only with %s: %zu; 1st goal found only with %s: %zu, only with %s: %zu\n",
                    std::string(film::sim::to_string(sizes[si])).c_str(), policies[pi].c_str(), policies[0].c_str(),
                    q[0], policies[pi].c_str(), q[1], policies[0].c_str(), q[2], policies[pi].c_str(), q[3]);
      }
    const fs::path json_file = fs::path(out) / "ablation.json", png_file = fs::path(out) / "ablation.png";
    std::ofstream(json_file) << j.dump(2) << '\n';
    write_bars(png_file, g, P);
    std::printf("\nresults: %s\npicture: %s (per room size: SR bars, then 1st-goal-found bars; one colour per policy in "
                "the order given: blue, orange, grey; whiskers = 95%% Wilson intervals; grid every 25%%)\n",
                json_file.string().c_str(), png_file.string().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "film_search_ablation: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
