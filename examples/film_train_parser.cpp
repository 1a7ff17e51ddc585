// film_train_parser: trains film's statistical instruction parser on ALFRED goal annotations and
// writes the model file (docs/language.md).
//
//   film_train_parser --train ../shared/data/alfred/train_annotations.jsonl --output data/language/alfred_parser.txt
//
// --train takes a train_annotations.jsonl file or a json_2.1.0/train tree of traj_data.json files.
// Training is deterministic for a given --seed.
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include <film/language/alfred_annotations.hpp>
#include <film/language/evaluation.hpp>
#include <film/language/parser.hpp>

int main(int argc, char** argv) {
  CLI::App app{"Train film's statistical instruction parser on ALFRED goal annotations"};
  std::string train_path, output, eval_path;
  film::parser_training_options opt;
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
  CLI11_PARSE(app, argc, argv);
  try {
    const auto data = film::read_alfred_goals(train_path);
    std::printf("read %zu goal sentences from %s\n", data.size(), train_path.c_str());
    const auto t0 = std::chrono::steady_clock::now();
    const auto parser = film::train_parser(data, opt);
    const auto t1 = std::chrono::steady_clock::now();
    parser.save(output);
    std::printf("trained in %.2f s: %zu features, %zu valid tuples; wrote %s\n",
                std::chrono::duration<double>(t1 - t0).count(), parser.feature_count(), parser.valid_tuple_count(),
                output.c_str());
    if (!eval_path.empty()) {
      auto reloaded = film::statistical_parser::load(output);
      const auto goals = film::read_alfred_goals(eval_path);
      const auto ev = film::evaluate_parser(reloaded, goals);
      std::printf("eval on %zu sentences: type %.2f%%  object %.2f%%  parent %.2f%%  mrecep %.2f%%  sliced %.2f%%  "
                  "toggle %.2f%%  all five %.2f%%\n",
                  ev.sentences, 100 * ev.accuracy(film::parser_field::type), 100 * ev.accuracy(film::parser_field::object),
                  100 * ev.accuracy(film::parser_field::parent), 100 * ev.accuracy(film::parser_field::mrecep),
                  100 * ev.accuracy(film::parser_field::sliced), 100 * ev.accuracy(film::parser_field::toggle),
                  100 * ev.all_fields_accuracy());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "film_train_parser: %s\n", e.what());
    return 1;
  }
  return 0;
}
