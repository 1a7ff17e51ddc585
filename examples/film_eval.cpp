// film_eval — the complete FILM agent on a suite of film::sim episodes, measured as ALFRED measures
// agents (SR, GC, PLWSR, PLWGC by task type, and the error modes of FILM's Table 3).
//
//   film_eval --suite procedural --episodes 70 --threads 2 --out out/eval
//   film_eval --suite alfred --alfred ../shared/data/alfred --split valid_seen --language parser
//   film_eval ... --language parser --steps     (the parser also reads the step-by-step instructions)
//   film_eval ... --language film --film-predictions ../shared/data/film/film_instruction2params/instruction2_params_val_seen_appended.json
//   film_eval ... --perception degraded --search uniform --shard 0/4
//
// Writes <out>/episodes.jsonl (one line per episode, resumable: finished episodes are skipped on
// restart), <out>/report.json, and pictures of the first --pictures episodes: the final semantic map
// with the agent's path and goals (<out>/pictures/<k>_map.png) and the last search distribution
// (<out>/pictures/<k>_search.png). With --trace, every episode run also writes its per-action log
// (agent::log()) to <out>/traces/<k>.jsonl; `--shard k/N` with N the suite size runs episode k alone.
// `--frames A:B` adds the frames trace rows A..B were chosen on, interaction masks tinted magenta
// (<out>/traces/<k>_frames/<row>.png): what the agent saw and which pixels it sent.
#include <film/agent/agent.hpp>
#include <film/agent/colour_segmenter.hpp>
#include <film/agent/episode.hpp>
#include <film/concepts/any.hpp>
#include <film/eval/progress.hpp>
#include <film/eval/report.hpp>
#include <film/eval/runner.hpp>
#include <film/io/png.hpp>
#include <film/language/film_predictions.hpp>
#include <film/language/parser.hpp>
#include <film/perception/degraded.hpp>
#include <film/perception/ground_truth.hpp>
#include <film/search/policies.hpp>
#include <film/search/render.hpp>
#include <film/sim/alfred_import.hpp>
#include <film/sim/generator.hpp>
#include <film/testing/archetypes.hpp>  // with --language gt the parser slot is never called

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct settings {
  std::string suite = "procedural";
  std::string alfred;
  std::string split = "valid_seen";
  std::size_t episodes = 0;  // 0 = all (alfred) / 70 (procedural)
  std::uint64_t seed = 1;
  std::string perception = "gt";
  std::string language = "gt";
  bool steps = false;  // give the parser ALFRED's step-by-step instructions (FILM's "appended" setting)
  std::string film_predictions;  // --language film: FILM's instruction2params table
  std::string search = "prior";
  std::size_t threads = 1;
  std::string out = "out/eval";
  std::string shard = "0/1";
  bool fresh = false;
  std::size_t pictures = 3;
  long long reparse = -1, reparse_after = -1;  // agent_config::reparse_alternatives / reparse_after_decisions; -1 = the planner's
  std::string parser_model;
  bool quiet = false;
  bool trace = false;  // write <out>/traces/<k>.jsonl
  std::string frames;  // --frames A:B (with --trace): the frames of trace rows A..B as pictures
  std::string planner = "film";  // film | film+ (presets::enable_film_plus: film's options that are not in FILM)
};

// The language backends are loaded once and shared read-only by every episode.
struct shared_film_table {  // FILM's precomputed BERT predictions
  std::shared_ptr<const film::film_prediction_parser> table;
  film::parsed_instruction parse(std::string_view goal) const { return table->parse(goal); }
};

struct language_backends {
  std::shared_ptr<const film::statistical_parser> parser;
  std::shared_ptr<const film::film_prediction_parser> film_table;
  // With --language gt the parser slot is never called.
  film::any_instruction_parser make() const {
    if (parser) return film::any_instruction_parser{film::shared_statistical_parser{parser}};
    if (film_table) return film::any_instruction_parser{shared_film_table{film_table}};
    return film::any_instruction_parser{film::testing::instruction_parser_archetype{}};
  }
};

using eval_agent = film::agent<film::any_depth_estimator, film::any_segmenter, film::any_instruction_parser,
                               film::any_search_policy<8>>;

// The agent's configuration for the command line's settings.
film::agent_config make_config(const settings& s) {
  // FILM's configuration, with the environment's success flag (presets::film_sim() says why).
  film::agent_config cfg = film::presets::film_sim();
  if (s.search == "none") {  // FILM without its semantic search policy (presets::film_alfred_without_policy())
    cfg.use_search_policy = false;
    cfg.planning.semantic_policy = false;
  }
  if (s.planner == "film+")  // not in FILM: docs/planning.md, docs/subtask.md, docs/agent.md
    film::presets::enable_film_plus(cfg, s.perception == "degraded" ? film::presets::depth_source::learned
                                                                    : film::presets::depth_source::ground_truth);
  if (s.reparse >= 0) cfg.reparse_alternatives = static_cast<std::size_t>(s.reparse);
  if (s.reparse_after >= 0) cfg.reparse_after_decisions = static_cast<std::size_t>(s.reparse_after);
  if (s.perception == "degraded") film::presets::use_learned_depth(cfg);
  return cfg;
}

eval_agent make_agent(const settings& s, const language_backends& language, std::uint64_t seed) {
  const film::agent_config cfg = make_config(s);
  film::any_depth_estimator depth{film::ground_truth_perception{}};
  film::any_segmenter seg{film::ground_truth_perception{}};
  if (s.perception == "degraded") {
    film::degraded_perception_config d;
    d.seed = seed;
    depth = film::any_depth_estimator{film::degraded_perception(d)};
    seg = film::any_segmenter{film::degraded_perception(d)};
  } else if (s.perception == "rgb") {
    seg = film::any_segmenter{film::colour_segmenter{}};
  }
  film::any_instruction_parser p = language.make();
  film::any_search_policy<8> q = s.search == "prior" ? film::any_search_policy<8>{film::receptacle_prior_search<8>{}}
                                                     : film::any_search_policy<8>{film::uniform_search<8>{}};
  return eval_agent(std::move(depth), std::move(seg), std::move(p), std::move(q), cfg);
}

// Final map with the agent's path (blue line of visited cells is in the map; the path is drawn dark
// blue), the last goal (green) and the start (black), rows flipped so +y points up.
void write_pictures(const fs::path& dir, std::size_t k, const eval_agent& a) {
  fs::create_directories(dir);
  const auto& m = a.map();
  const film::map_png_options opt{2, true};
  auto img = film::render_map(m.map_view(), opt);
  const std::size_t rows = m.rows(), cols = m.cols(), s = opt.scale;
  const auto put = [&](film::cell c, std::uint8_t r, std::uint8_t g, std::uint8_t b, int radius) {
    for (int dr = -radius; dr <= radius; ++dr)
      for (int dc = -radius; dc <= radius; ++dc) {
        const long rr = c.row + dr, cc = c.col + dc;
        if (rr < 0 || cc < 0 || rr >= static_cast<long>(rows) || cc >= static_cast<long>(cols)) continue;
        const std::size_t out_r = rows - 1 - static_cast<std::size_t>(rr);
        for (std::size_t y = 0; y < s; ++y)
          for (std::size_t x = 0; x < s; ++x) {
            std::uint8_t* px = &img[((out_r * s + y) * cols * s + static_cast<std::size_t>(cc) * s + x) * 3];
            px[0] = r;
            px[1] = g;
            px[2] = b;
          }
      }
  };
  for (const auto& c : a.path()) put(c, 20, 40, 140, 0);
  for (const auto& e : a.log())
    if (e.goal_cell.row >= 0) put(e.goal_cell, 0, 170, 0, 1);
  if (!a.path().empty()) put(a.path().front(), 0, 0, 0, 2);
  film::write_png(dir / (std::to_string(k) + "_map.png"),
                  film::make_view(static_cast<const std::uint8_t*>(img.data()), rows * s, cols * s, std::size_t{3}));
  film::distribution_png_options d;
  d.goal = a.search_goal();
  film::write_distribution_png(dir / (std::to_string(k) + "_search.png"), m.map_view(),
                               film::make_view(a.search_distribution().data(), std::size_t{8}, std::size_t{8}), d);
}

// One JSON line per primitive action of the episode (agent_log_entry; cells are [row, col] of the
// map, the pose is metres and degrees in the map frame).
void write_trace(const fs::path& dir, std::size_t k, const eval_agent& a) {
  fs::create_directories(dir);
  const fs::path path = dir / (std::to_string(k) + ".jsonl");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  for (const auto& e : a.log()) {
    nlohmann::json j{{"decision", e.decision},
                     {"subtask", e.subtask_index},
                     {"target", film::detail::class_to_json(e.target)},  // as episodes.jsonl writes classes
                     {"action", film::to_string(e.action)},
                     {"amount", e.amount},
                     {"reason", film::to_string(e.reason)},
                     {"goal", film::to_string(e.goal)},
                     {"goal_cell", {e.goal_cell.row, e.goal_cell.col}},
                     {"short_term_goal", {e.short_term_goal.row, e.short_term_goal.col}},
                     {"planner", film::to_string(e.planner_status)},
                     {"goal_distance", std::isfinite(e.goal_distance_cells) ? nlohmann::json(e.goal_distance_cells)
                                                                            : nlohmann::json(nullptr)},
                     {"dilation", e.dilation_degree},
                     {"pose", {e.pose.x_m, e.pose.y_m, e.pose.theta_deg}},
                     {"on_map", e.target_on_map},
                     {"in_view", e.target_in_view},
                     {"env_success", e.env_success},
                     {"success", e.success},
                     {"error", e.error}};
    out << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  }
  if (!out) throw std::runtime_error("film_eval: --trace: cannot write " + path.string());
}

// --frames A:B: the first and last trace row (0-based, as the lines of <k>.jsonl) to draw.
std::pair<std::size_t, std::size_t> parse_frame_rows(const std::string& text) {
  const auto fail = [&] {
    throw std::invalid_argument("film_eval: --frames '" + text + "': expected A:B, two trace rows with A <= B");
  };
  const std::string_view t(text);
  const auto colon = t.find(':');
  if (colon == std::string_view::npos) fail();
  const auto number = [&](std::string_view part) {  // as film::shard::parse() reads i/n
    std::size_t v = 0;
    const auto [p, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    if (part.empty() || ec != std::errc{} || p != part.data() + part.size()) fail();
    return v;
  };
  const std::size_t a = number(t.substr(0, colon)), b = number(t.substr(colon + 1));
  if (a > b) fail();
  return {a, b};
}

// The frame trace row `row`'s action was chosen on, with the action's interaction mask (if any)
// tinted magenta: <dir>/<row>.png.
void write_frame(const fs::path& dir, std::size_t row, const film::observation& seen, const film::action& act) {
  std::vector<std::uint8_t> img(seen.rgb);
  const bool mask = !act.mask.empty() && act.mask_rows == seen.height_px && act.mask_cols == seen.width_px;
  if (mask)
    for (std::size_t i = 0; i < act.mask.size(); ++i)
      if (act.mask[i] != 0) {
        img[3 * i] = static_cast<std::uint8_t>((img[3 * i] + 255) / 2);
        img[3 * i + 1] = static_cast<std::uint8_t>(img[3 * i + 1] / 2);
        img[3 * i + 2] = static_cast<std::uint8_t>((img[3 * i + 2] + 255) / 2);
      }
  film::write_png(dir / (std::to_string(row) + ".png"),
                  film::make_view(static_cast<const std::uint8_t*>(img.data()), seen.height_px, seen.width_px, std::size_t{3}));
}

}  // namespace

int main(int argc, char** argv) {
  settings s;
  CLI::App app{"film_eval: the FILM agent on film::sim episodes, with ALFRED's metrics"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // a later --x overrides (scripts/demo)
  app.add_option("--suite", s.suite, "procedural | alfred")->check(CLI::IsMember({"procedural", "alfred"}));
  app.add_option("--alfred", s.alfred, "ALFRED data folder (json_2.1.0/, layouts/) for --suite alfred");
  app.add_option("--split", s.split, "ALFRED split folder under json_2.1.0/")->capture_default_str();
  app.add_option("--episodes", s.episodes, "number of episodes (default: 70 procedural, all ALFRED)");
  app.add_option("--seed", s.seed, "run seed (episode k uses derive_seed(seed, k))")->capture_default_str();
  app.add_option("--perception", s.perception, "gt | degraded | rgb")->check(CLI::IsMember({"gt", "degraded", "rgb"}));
  app.add_option("--language", s.language, "gt | parser (film's) | film (FILM's BERT predictions, --film-predictions)")
      ->check(CLI::IsMember({"gt", "parser", "film"}));
  app.add_flag("--steps", s.steps,
               "with --language parser: the parser also reads ALFRED's step-by-step instructions (high_descs; "
               "FILM's \"appended\" setting)");
  app.add_option("--search", s.search, "prior | uniform | none")->check(CLI::IsMember({"prior", "uniform", "none"}));
  app.add_option("--threads", s.threads, "worker threads")->capture_default_str();
  app.add_option("--out", s.out, "output folder")->capture_default_str();
  app.add_option("--shard", s.shard, "run only shard i of n (episode k belongs to shard k % n)")->capture_default_str();
  app.add_flag("--fresh", s.fresh, "start a new episodes.jsonl instead of resuming");
  app.add_option("--pictures", s.pictures, "episodes (of this shard) to draw")->capture_default_str();
  app.add_option("--film-predictions", s.film_predictions,
                 "with --language film: FILM's instruction2params JSON for the split (e.g. "
                 "instruction2_params_val_seen_appended.json)");
  app.add_option("--parser-model", s.parser_model, "instruction parser model (default: data/language/alfred_parser.txt)");
  app.add_flag("--quiet", s.quiet, "no progress bar");
  app.add_flag("--trace", s.trace,
               "write each episode's per-action log to <out>/traces/<k>.jsonl (--shard k/N, N = suite size, runs "
               "episode k alone)");
  app.add_option("--frames", s.frames,
                 "with --trace: write the frames trace rows A..B were chosen on (their interaction masks tinted "
                 "magenta) to <out>/traces/<k>_frames/<row>.png, e.g. --frames 140:150");
  app.add_option("--planner", s.planner,
                 "film = FILM's navigation rules; film+ = with film's options (presets::enable_film_plus)")
      ->check(CLI::IsMember({"film", "film+"}))
      ->capture_default_str();
  app.add_option("--reparse", s.reparse,
                 "with --language parser: the parser's readings the agent keeps besides its best one, to go on with "
                 "when a target is not found (agent_config::reparse_alternatives; default film+ 10, film 0)")
      ->check(CLI::Range(0LL, 100LL));
  app.add_option("--reparse-after", s.reparse_after,
                 "decisions of a subtask with its target off the map before the agent changes its reading "
                 "(agent_config::reparse_after_decisions; default 400)")
      ->check(CLI::Range(1LL, 1000000LL));
  CLI11_PARSE(app, argc, argv);

  try {
    const fs::path out_dir(s.out);
    fs::create_directories(out_dir);
    if (s.steps && (s.language != "parser" || s.suite != "alfred"))
      throw std::invalid_argument("film_eval: --steps needs --language parser and --suite alfred (procedural "
                                  "episodes have no step-by-step instructions)");
    if ((s.language == "film") != !s.film_predictions.empty())
      throw std::invalid_argument("film_eval: --language film and --film-predictions FILE go together");
    language_backends language;
    if (s.language == "parser") {
      const fs::path model = s.parser_model.empty()
                                 ? fs::path(__FILE__).parent_path().parent_path() / "data/language/alfred_parser.txt"
                                 : fs::path(s.parser_model);
      language.parser = std::make_shared<const film::statistical_parser>(film::statistical_parser::load(model));
    } else if (s.language == "film") {
      language.film_table =
          std::make_shared<const film::film_prediction_parser>(film::film_prediction_parser::load(s.film_predictions));
    }
    std::vector<film::sim::alfred_split_entry> alfred;
    if (s.suite == "alfred") {
      if (s.alfred.empty()) throw std::invalid_argument("film_eval: --suite alfred needs --alfred DIR");
      alfred = film::sim::list_alfred_split(s.alfred, s.split);
      if (s.episodes > 0 && s.episodes < alfred.size()) alfred.resize(s.episodes);
    }
    const std::size_t count = s.suite == "alfred" ? alfred.size() : (s.episodes > 0 ? s.episodes : 70);
    const film::shard part = film::shard::parse(s.shard);
    const fs::path layouts = fs::path(s.alfred) / "layouts";

    film::sim_episode_options eo;
    eo.ground_truth_language = s.language == "gt";
    eo.step_instructions = s.steps;
    if (!s.frames.empty() && !s.trace) throw std::invalid_argument("film_eval: --frames needs --trace");
    std::pair<std::size_t, std::size_t> frame_rows{};
    if (!s.frames.empty()) frame_rows = parse_frame_rows(s.frames);

    const auto run_one = [&](const film::episode_context& ctx) {
      film::sim::scene scene;
      std::string id;
      if (s.suite == "alfred") {
        film::sim::import_options io;
        io.annotation = alfred[ctx.index].annotation;
        auto ep = film::sim::import_alfred(alfred[ctx.index].trajectory, layouts, io);
        scene = std::move(ep.start);
        id = ep.task + ":" + std::to_string(io.annotation);
      } else {
        auto ep = film::sim::generate_episode(film::derive_seed(s.seed, ctx.index));
        scene = std::move(ep.start);
        id = scene.goal.task_id;
      }
      auto agent = make_agent(s, language, ctx.seed);
      film::sim_episode_options opts = eo;
      if (!s.frames.empty()) {
        const fs::path frames_dir = out_dir / "traces" / (std::to_string(ctx.index) + "_frames");
        fs::create_directories(frames_dir);
        opts.run.before_step = [&frame_rows, frames_dir](std::size_t row, const film::observation& seen,
                                                         const film::action& act) {
          if (row >= frame_rows.first && row <= frame_rows.second) write_frame(frames_dir, row, seen, act);
        };
      }
      film::episode_result r = film::evaluate_sim_episode(scene, agent, ctx.seed, opts);
      r.index = ctx.index;
      r.id = id;
      const std::size_t ordinal = ctx.index / part.count;  // position within this shard
      if (ordinal < s.pictures) write_pictures(out_dir / "pictures", ctx.index, agent);
      if (s.trace) write_trace(out_dir / "traces", ctx.index, agent);
      return r;
    };

    film::runner_options ro;
    ro.seed = s.seed;
    ro.threads = s.threads;
    ro.part = part;
    ro.output = out_dir / "episodes.jsonl";
    ro.resume = !s.fresh;
    if (!s.quiet) {
      ro.progress = &std::cerr;
      ro.progress_redraw = film::stderr_is_terminal();
    }
    const film::run_outcome outcome = film::run_episodes(count, run_one, ro);

    film::metrics_accumulator acc;
    acc.add(outcome.results);
    nlohmann::json config{{"suite", s.suite},           {"split", s.split},   {"episodes", count},
                          {"seed", s.seed},             {"perception", s.perception},
                          {"language", s.language},     {"steps", s.steps},   {"film_predictions", s.film_predictions},   {"search", s.search}, {"planner", s.planner}, {"threads", s.threads},
                          {"reparse_alternatives", s.language == "parser" ? make_config(s).reparse_alternatives : 0},
                          {"reparse_after_decisions", make_config(s).reparse_after_decisions},
                          {"shard", s.shard},           {"elapsed_s", outcome.elapsed_s},
                          {"episodes_per_s", outcome.episodes_per_s()}};
    film::write_report(out_dir / "report.json", acc, config);
    std::cout << "film_eval: " << outcome.results.size() << " episodes (" << outcome.ran << " run now, "
              << outcome.resumed << " resumed) in " << outcome.elapsed_s << " s\n\n";
    film::print_metrics_table(std::cout, acc);
    std::cout << '\n';
    film::print_error_mode_table(std::cout, acc);
    std::cout << "\nreport: " << (out_dir / "report.json").string() << "\nepisodes: " << ro.output.string()
              << "\npictures: " << (out_dir / "pictures").string() << "/<episode>_{map,search}.png\n";
  } catch (const std::exception& e) {
    std::fprintf(stderr, "film_eval: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
