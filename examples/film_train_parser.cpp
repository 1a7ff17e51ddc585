// film_train_parser: trains film's statistical instruction parser on ALFRED goal annotations and
// writes the model file (docs/language.md).
//
//   film_train_parser --train ../shared/data/alfred/train_annotations.jsonl --output data/language/alfred_parser.txt
//
// --train takes a train_annotations.jsonl file or a json_2.1.0/train tree of traj_data.json files.
// Training is deterministic for a given --seed.
//
// With --alfred DIR, a step model is trained on the step-by-step instructions (high_descs) of
// DIR/json_2.1.0/train/**/traj_data.json and stored in the same file (format 4; 5 with goal-step weights; 6 with each-step weights), for
// statistical_parser::parse(goal, steps):
//
//   film_train_parser --train ../shared/data/alfred/train_annotations.jsonl --alfred ../shared/data/alfred
//                     --output data/language/alfred_parser.txt
//
// --folds K runs a K-fold cross-validation over the trajectories with steps (each fold's trajectories
// removed from both training sets), prints the accuracy on their annotations goal only and with
// steps, selects the combination weights (coordinate ascent on all-fields-correct over the step
// model's weights and those of the goal model applied to the last step and to all steps) and uses them.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <film/core/rng.hpp>
#include <film/language/alfred_annotations.hpp>
#include <film/language/evaluation.hpp>
#include <film/language/parser.hpp>

namespace {

void add(film::parser_evaluation& a, const film::parser_evaluation& b) {
  a.sentences += b.sentences;
  for (std::size_t f = 0; f < a.correct.size(); ++f) a.correct[f] += b.correct[f];
  a.all_five_correct += b.all_five_correct;
  a.all_six_correct += b.all_six_correct;
  a.invalid += b.invalid;
  for (std::size_t g = 0; g < a.confusion.size(); ++g)
    for (std::size_t q = 0; q < a.confusion[g].size(); ++q) a.confusion[g][q] += b.confusion[g][q];
}

std::string describe(const film::parsed_instruction& x) {
  const auto name = [](film::class_id c) { return c == film::no_class ? std::string("-") : std::string(film::alfred_class_name(c)); };
  return std::string(film::to_string(x.type)) + " O=" + name(x.object_target) + (x.object_sliced ? "(sliced)" : "") +
         " P=" + name(x.parent_target) + " M=" + name(x.mrecep_target);
}

void print_evaluation(const char* what, const film::parser_evaluation& ev) {
  std::printf("%s on %zu sentences: type %.2f%%  object %.2f%%  parent %.2f%%  mrecep %.2f%%  sliced %.2f%%  "
              "toggle %.2f%%  all five %.2f%%\n",
              what, ev.sentences, 100 * ev.accuracy(film::parser_field::type), 100 * ev.accuracy(film::parser_field::object),
              100 * ev.accuracy(film::parser_field::parent), 100 * ev.accuracy(film::parser_field::mrecep),
              100 * ev.accuracy(film::parser_field::sliced), 100 * ev.accuracy(film::parser_field::toggle),
              100 * ev.all_fields_accuracy());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Train film's statistical instruction parser on ALFRED goal annotations"};
  std::string train_path, output, eval_path, alfred, cv_errors;
  film::parser_training_options opt, step_opt;
  std::vector<double> step_weights{0.5, 0.5, 0.5, 0.5, 0.5, 0.5};
  std::vector<double> goal_step_weights(2 * film::parser_field_count, 0.0);
  int folds = 0;
  bool nested = false, fit_combination = false;
  app.add_option("--train", train_path, "train_annotations.jsonl or a folder of traj_data.json files")->required();
  app.add_option("--output,-o", output, "model file to write")->required();
  app.add_option("--eval", eval_path, "optional: annotations to evaluate on after training (jsonl or folder)");
  app.add_option("--seed", opt.seed, "shuffling seed")->capture_default_str();
  app.add_option("--epochs", opt.epochs, "passes over the data")->capture_default_str();
  app.add_option("--learning-rate", opt.learning_rate, "AdaGrad step")->capture_default_str();
  app.add_option("--l2", opt.l2, "L2 penalty")->capture_default_str();
  app.add_option("--min-count", opt.min_feature_count, "minimum sentences per feature")->capture_default_str();
  app.add_option("--prune", opt.prune_threshold, "drop |weight| below this after centring")->capture_default_str();
  app.add_option("--tuple-prior", opt.tuple_prior_weight, "weight of the log tuple prior in decoding (0: off)")->capture_default_str();
  app.add_option("--tuple-smoothing", opt.tuple_prior_smoothing, "pseudo-count per valid tuple")->capture_default_str();
  app.add_flag("--tuple-pmi", opt.tuple_prior_pmi, "use the tuple's PMI instead of its log probability");
  app.add_option("--joint-weight", opt.joint_weight, "weight of the joint (whole-tuple) log-loss")->capture_default_str();
  app.add_option("--step-prune", step_opt.prune_threshold, "step model: drop |weight| below this")->capture_default_str();
  app.add_option("--alfred", alfred, "ALFRED folder: train a step model on json_2.1.0/train/**/traj_data.json high_descs");
  app.add_option("--step-weights", step_weights,
                 "6 weights (type object parent mrecep toggle sliced) of the step model's log-probabilities")
      ->expected(6)
      ->capture_default_str();
  app.add_option("--goal-step-weights", goal_step_weights,
                 "12 or 18 weights (last step, all steps, then optionally each step max-pooled; type object parent "
                 "mrecep toggle sliced each) of the goal model's own log-probabilities of the step texts")
      ->expected(12, 18)
      ->capture_default_str();
  app.add_option("--step-epochs", step_opt.epochs, "step model: passes over the data")->capture_default_str();
  app.add_option("--step-min-count", step_opt.min_feature_count, "step model: minimum sentences per feature")->capture_default_str();
  app.add_option("--step-l2", step_opt.l2, "step model: L2 penalty")->capture_default_str();
  std::vector<std::size_t> char_ngrams{0, 0}, step_char_ngrams{0, 0};
  app.add_option("--char-ngrams", char_ngrams, "goal model: character n-grams MIN MAX (0 0: off)")->expected(2)->capture_default_str();
  app.add_option("--step-char-ngrams", step_char_ngrams, "step model: character n-grams MIN MAX (0 0: off)")
      ->expected(2)
      ->capture_default_str();
  app.add_option("--folds", folds, "with --alfred: K-fold cross-validation over the trajectories with steps; selects the step weights")
      ->check(CLI::Range(2, 20));
  app.add_flag("--nested", nested, "with --folds: also a nested cross-validation of the weight selection");
  app.add_flag("--fit-combination", fit_combination,
               "with --folds: fit the source weights by the per-field log-loss (gradient descent on the cached "
               "out-of-fold scores, weights >= 0) instead of the coordinate ascent on the accuracy");
  bool no_slice_rule = false, no_appliance_rule = false;
  app.add_flag("--no-step-slice-rule", no_slice_rule,
               "parse(goal, steps) without the slicing rule (a slicing word in a step forces a sliced tuple; "
               "film::step_rules::slicing), e.g. to compare the cross-validation with and without it");
  app.add_flag("--no-step-appliance-rule", no_appliance_rule,
               "parse(goal, steps) without the appliance rule (steps that never name heating, cooling or washing "
               "rule out that type; film::step_rules::appliances)");
  app.add_option("--cv-errors", cv_errors, "with --folds: write the wrong goal+steps parses (selected weights) here");
  CLI11_PARSE(app, argc, argv);
  step_opt.seed = opt.seed;
  opt.char_ngram_min = char_ngrams[0];
  opt.char_ngram_max = char_ngrams[1];
  step_opt.char_ngram_min = step_char_ngrams[0];
  step_opt.char_ngram_max = step_char_ngrams[1];
  step_opt.tuple_prior_weight = 0;  // the goal model's prior is the one used in decoding
  try {
    if (goal_step_weights.size() != 12 && goal_step_weights.size() != 18)
      throw std::invalid_argument("--goal-step-weights: " + std::to_string(goal_step_weights.size()) +
                                  " values, expected 12 or 18");
    const auto data = film::read_alfred_goals(train_path);
    std::printf("read %zu goal sentences from %s\n", data.size(), train_path.c_str());
    std::vector<film::labelled_goal> step_data;
    if (!alfred.empty()) {
      step_data = film::read_alfred_goals(std::filesystem::path(alfred) / "json_2.1.0" / "train");
      std::printf("read %zu annotations with steps from %s/json_2.1.0/train\n", step_data.size(), alfred.c_str());
    }
    // weights[0..5]: the step model's; [6..11]: the goal model on the last step; [12..17]: on all
    // steps; [18..23]: on each step, max-pooled.
    constexpr std::size_t nf = film::parser_field_count;
    constexpr std::size_t nsrc = 1 + film::goal_step_source_count;
    std::array<double, nsrc * nf> weights{};
    std::copy(step_weights.begin(), step_weights.end(), weights.begin());
    std::copy(goal_step_weights.begin(), goal_step_weights.end(), weights.begin() + nf);
    const auto apply = [&](film::statistical_parser& m, const std::array<double, nsrc * nf>& w) {
      std::array<double, nf> part{};
      std::copy_n(w.begin(), nf, part.begin());
      m.set_step_weights(part);
      std::copy_n(w.begin() + nf, nf, part.begin());
      m.set_goal_step_weights(film::goal_step_source::last_step, part);
      std::copy_n(w.begin() + 2 * nf, nf, part.begin());
      m.set_goal_step_weights(film::goal_step_source::all_steps, part);
      std::copy_n(w.begin() + 3 * nf, nf, part.begin());
      m.set_goal_step_weights(film::goal_step_source::each_step, part);
      m.set_step_rules({.slicing = !no_slice_rule, .appliances = !no_appliance_rule});
    };
    const auto first = [&](const std::array<double, nsrc * nf>& w) {
      std::array<double, nf> part{};
      std::copy_n(w.begin(), nf, part.begin());
      return part;
    };
    if (folds > 0) {
      if (step_data.empty()) throw std::invalid_argument("--folds needs --alfred (the trajectories with steps)");
      // Folds of the trajectories with steps: a fixed shuffle (from the seed), task i in fold i mod K.
      std::vector<std::string> tasks;
      for (const auto& g : step_data) tasks.push_back(g.task);
      std::sort(tasks.begin(), tasks.end());
      tasks.erase(std::unique(tasks.begin(), tasks.end()), tasks.end());
      film::rng gen(opt.seed + 1000);
      for (std::size_t i = tasks.size(); i > 1; --i) std::swap(tasks[i - 1], tasks[film::uniform_index(gen, i)]);
      std::map<std::string, int> fold_of;
      for (std::size_t i = 0; i < tasks.size(); ++i) fold_of[tasks[i]] = static_cast<int>(i % static_cast<std::size_t>(folds));
      const auto fold = [&](const film::labelled_goal& g) {
        const auto it = fold_of.find(g.task);
        return it == fold_of.end() ? -1 : it->second;
      };
      std::vector<film::statistical_parser> models;
      std::vector<std::vector<film::labelled_goal>> held(static_cast<std::size_t>(folds));
      for (int k = 0; k < folds; ++k) {
        std::vector<film::labelled_goal> goal_train, step_train;
        for (const auto& g : data)
          if (fold(g) != k) goal_train.push_back(g);
        for (const auto& g : step_data) (fold(g) == k ? held[static_cast<std::size_t>(k)] : step_train).push_back(g);
        auto m = film::train_parser(goal_train, opt);
        m.set_step_model(film::train_step_parser(step_train, step_opt), first(weights));
        apply(m, weights);
        models.push_back(std::move(m));
        std::printf("fold %d: %zu goal sentences, %zu with steps for training, %zu held out\n", k, goal_train.size(),
                    step_train.size(), held[static_cast<std::size_t>(k)].size());
      }
      const auto cv = [&](const std::array<double, nsrc * nf>& w, bool with_steps) {
        film::parser_evaluation ev;
        for (std::size_t k = 0; k < models.size(); ++k) {
          apply(models[k], w);
          add(ev, with_steps ? film::evaluate_parser_with_steps(models[k], held[k]) : film::evaluate_parser(models[k], held[k]));
        }
        return ev;
      };
      // Cached per held-out annotation: the goal model's score blocks and each source's unit-weight
      // contribution (step model; goal model on the last step; on all steps), so that a weight vector
      // is scored by re-decoding only (the selection below); the step rules are applied at decoding
      // (from the annotation's step cues), not mixed into the sources.
      struct cached {
        std::vector<float> goal;
        std::array<std::vector<float>, nsrc> source;
        const film::labelled_goal* gold = nullptr;
        std::size_t model = 0;
        film::step_cues cues;
      };
      std::vector<cached> cache;
      {
        film::parser_workspace ws;
        for (std::size_t k = 0; k < models.size(); ++k) {
          auto& m = models[k];
          for (const auto& g : held[k]) {
            cached c;
            c.gold = &g;
            c.model = k;
            c.cues = film::read_step_cues(g.steps);
            const auto rules = m.step_rules();
            m.set_step_rules({.slicing = false, .appliances = false});
            m.field_log_probabilities(g.text, ws);
            c.goal = ws.scores;
            for (std::size_t src = 0; src < nsrc; ++src) {
              std::array<double, nsrc * nf> unit{};
              std::fill_n(unit.begin() + static_cast<std::ptrdiff_t>(src * nf), nf, 1.0);
              apply(m, unit);
              m.field_log_probabilities(g.text, g.steps, ws);
              c.source[src] = ws.scores;
              for (std::size_t i = 0; i < c.goal.size(); ++i) c.source[src][i] -= c.goal[i];
            }
            m.set_step_rules(rules);
            cache.push_back(std::move(c));
          }
        }
      }
      const auto cv_fast = [&](const std::array<double, nsrc * nf>& w, const auto& use) {
        film::parser_evaluation ev;
        std::vector<float> sc;
        for (const auto& c : cache) {
          if (!use(c)) continue;
          const auto& m = models[c.model];
          sc = c.goal;
          const std::size_t g = m.class_count();
          for (std::size_t src = 0; src < nsrc; ++src)
            for (std::size_t t = 0; t < film::task_type_count; ++t) {
              std::size_t k = t * g;
              for (std::size_t f = 0; f < nf; ++f) {
                const auto wf = static_cast<float>(w[src * nf + f]);
                const std::size_t n = m.labels(static_cast<film::parser_field>(f)).size();
                for (std::size_t i = 0; i < n; ++i, ++k) sc[k] += wf * c.source[src][k];
              }
            }
          m.apply_step_rules(c.cues, sc);
          film::detail::tally(ev, m.decode_scores(sc), *c.gold);
        }
        return ev;
      };
      print_evaluation("cross-validation goal only", cv(weights, false));
      print_evaluation("cross-validation goal+steps (given weights)", cv(weights, true));
      // Coordinate ascent from `start` on the cached annotations `use` accepts: all five fields right
      // first, then with toggle. The each-step weights are searched only when 18 goal-step weights
      // were given.
      const std::size_t searched = nf + goal_step_weights.size();
      const auto objective = [](const film::parser_evaluation& ev) { return 4 * ev.all_five_correct + ev.all_six_correct; };
      const auto select = [&](const std::array<double, nsrc * nf>& start, const auto& use) {
        auto best = start;
        std::size_t best_score = objective(cv_fast(best, use));
        for (int round = 0; round < 2; ++round)
          for (std::size_t f = 0; f < searched; ++f)
            for (const double v : {0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0}) {
              auto w = best;
              w[f] = v;
              const std::size_t score = objective(cv_fast(w, use));
              if (score > best_score) {
                best_score = score;
                best = w;
              }
            }
        return best;
      };
      // The learned combination: per field f and source s, the weight w[s][f] of the source's
      // log-probabilities minimising the mean log-loss of the gold label in the gold type's block of
      // log-softmax(goal + Σ_s w[s][f] · source_s) (a log-linear product of the sources, fitted on the
      // cached out-of-fold scores; projected gradient descent from `start`, weights kept >= 0).
      const auto fit = [&](const std::array<double, nsrc * nf>& start, const auto& use) {
        auto w = start;
        std::array<double, nsrc * nf> g2{};
        std::vector<double> z;
        for (int it = 0; it < 300; ++it) {
          std::array<double, nsrc * nf> grad{};
          std::size_t n = 0;
          for (const auto& c : cache) {
            if (!use(c)) continue;
            ++n;
            const auto& m = models[c.model];
            const std::size_t block = static_cast<std::size_t>(c.gold->gold.type) * m.class_count();
            std::size_t off = block;
            for (std::size_t f = 0; f < nf; ++f) {
              const auto labels = m.labels(static_cast<film::parser_field>(f));
              const auto gold = std::find(labels.begin(), labels.end(),
                                          film::detail::field_value(c.gold->gold, static_cast<film::parser_field>(f)));
              const std::size_t L = labels.size();
              if (gold != labels.end()) {
                z.assign(L, 0.0);
                double mx = -1e300;
                for (std::size_t k = 0; k < L; ++k) {
                  z[k] = c.goal[off + k];
                  for (std::size_t src = 0; src < nsrc; ++src) z[k] += w[src * nf + f] * c.source[src][off + k];
                  mx = std::max(mx, z[k]);
                }
                double sum = 0;
                for (auto& v : z) sum += (v = std::exp(v - mx));
                const auto gi = static_cast<std::size_t>(gold - labels.begin());
                for (std::size_t src = 0; src < nsrc; ++src) {
                  double e = 0;
                  for (std::size_t k = 0; k < L; ++k) e += z[k] / sum * c.source[src][off + k];
                  grad[src * nf + f] += e - c.source[src][off + gi];
                }
              }
              off += L;
            }
          }
          for (std::size_t i = 0; i < w.size(); ++i) {  // AdaGrad step 0.05, projected to >= 0
            const double gi = grad[i] / static_cast<double>(std::max<std::size_t>(n, 1));
            g2[i] += gi * gi;
            if (g2[i] > 0) w[i] = std::max(0.0, w[i] - 0.05 * gi / std::sqrt(g2[i]));
          }
        }
        return w;
      };
      if (fit_combination) {
        // Sources with weight 0 that are not searched (each step with 12 goal-step weights) stay 0.
        const auto fitted = [&](const auto& use) {
          auto w = fit(weights, use);
          for (std::size_t i = nf + goal_step_weights.size(); i < w.size(); ++i) w[i] = 0;
          return w;
        };
        if (nested) {
          film::parser_evaluation ev;
          for (std::size_t k = 0; k < models.size(); ++k) {
            const auto w = fitted([k](const cached& c) { return c.model != k; });
            add(ev, cv_fast(w, [k](const cached& c) { return c.model == k; }));
          }
          print_evaluation("nested cross-validation goal+steps (log-loss fit on the other folds)", ev);
        }
        weights = fitted([](const cached&) { return true; });
        std::printf("fitted step weights:");
        for (const double w : weights) std::printf(" %g", w);
        std::printf("\n");
        print_evaluation("cross-validation goal+steps (fitted weights, re-decoded)", cv_fast(weights, [](const cached&) { return true; }));
      }
      if (nested && !fit_combination) {
        // Nested cross-validation: the weights selected on the other folds' annotations, scored on
        // each fold's (an estimate of the accuracy free of the selection's optimism).
        film::parser_evaluation ev;
        for (std::size_t k = 0; k < models.size(); ++k) {
          const auto w = select(weights, [k](const cached& c) { return c.model != k; });
          add(ev, cv_fast(w, [k](const cached& c) { return c.model == k; }));
        }
        print_evaluation("nested cross-validation goal+steps (weights selected on the other folds)", ev);
      }
      if (!fit_combination) weights = select(weights, [](const cached&) { return true; });
      std::printf("selected step weights:");
      for (const double w : weights) std::printf(" %g", w);
      std::printf("\n");
      print_evaluation("cross-validation goal+steps (selected weights)", cv(weights, true));
      if (!cv_errors.empty()) {
        std::ofstream out(cv_errors);
        film::parser_workspace ws;
        for (std::size_t k = 0; k < models.size(); ++k)
          for (const auto& g : held[k]) {
            const auto p = models[k].parse(g.text, g.steps, ws);
            if (film::five_fields_correct(film::compare_fields(p, g.gold))) continue;
            out << g.text << "\n  gold " << describe(g.gold) << "\n  pred " << describe(p) << "\n  goal "
                << describe(models[k].parse(g.text, {}, ws)) << "\n";
            for (const auto& st : g.steps) out << "    step: " << st << "\n";
          }
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto parser = film::train_parser(data, opt);
    const auto t1 = std::chrono::steady_clock::now();
    std::printf("trained in %.2f s: %zu features, %zu valid tuples\n", std::chrono::duration<double>(t1 - t0).count(),
                parser.feature_count(), parser.valid_tuple_count());
    if (!step_data.empty()) {
      auto steps = film::train_step_parser(step_data, step_opt);
      std::printf("step model trained in %.2f s: %zu features\n",
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), steps.feature_count());
      parser.set_step_model(std::move(steps), first(weights));
      apply(parser, weights);
    }
    parser.save(output);
    std::printf("wrote %s\n", output.c_str());
    if (!eval_path.empty()) {
      auto reloaded = film::statistical_parser::load(output);
      const auto goals = film::read_alfred_goals(eval_path);
      print_evaluation("eval goal only", film::evaluate_parser(reloaded, goals));
      if (reloaded.has_step_model()) print_evaluation("eval goal+steps", film::evaluate_parser_with_steps(reloaded, goals));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "film_train_parser: %s\n", e.what());
    return 1;
  }
  return 0;
}
