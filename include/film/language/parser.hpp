/// @file
/// film's stock InstructionParser: a statistical parser of ALFRED goal sentences, trained from
/// ALFRED's human annotations (no GPU, no Python at run time). It replaces FILM's two BERT
/// classifiers (FILM_SPEC §4.1–4.2; Min et al., ICLR 2022, §4.1).
///
/// Model: one multinomial logistic regression per field (task type, object, parent, movable
/// receptacle, toggle target, sliced) over hashed features of FILM's normalised sentence (unigrams,
/// bigrams, and "last preposition/conjunction before the word" × word). Decoding is joint: the
/// returned (type, arguments) tuple maximises the sum of the fields' log-probabilities over the tuples
/// that check_instruction() accepts (templates + ALFRED's compatibility table), plus a prior over the
/// tuples counted in training, so an impossible parse is never returned. `confidence` is the
/// probability of that tuple among all valid tuples.
///
/// With the annotator's step-by-step instructions (FILM's "appended" setting), parse(goal, steps, ws)
/// adds the weighted per-field log-probabilities of a step model (a second statistical_parser
/// trained on the joined steps, train_step_parser()) and of the goal model itself applied to the
/// last step and to all steps joined (set_goal_step_weights()) before the same joint decoding.
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <film/config.hpp>
#include <film/core/errors.hpp>
#include <film/core/rng.hpp>
#include <film/core/task.hpp>
#include <film/core/vocabulary.hpp>
#include <film/language/detail/mentions.hpp>
#include <film/language/detail/text.hpp>
#include <film/language/templates.hpp>

FILM_BEGIN_NAMESPACE

/// The fields the parser predicts, in model-file order.
enum class parser_field : std::uint8_t { type, object, parent, mrecep, toggle, sliced };

/// Number of parser fields (6).
inline constexpr std::size_t parser_field_count = 6;

/// Name of a field as in the model file ("type", "object", "parent", "mrecep", "toggle", "sliced").
[[nodiscard]] constexpr std::string_view to_string(parser_field f) noexcept {
  constexpr std::array<std::string_view, parser_field_count> names{"type", "object", "parent", "mrecep", "toggle", "sliced"};
  return names[static_cast<std::size_t>(f)];
}

/// A goal sentence and its ground-truth parameters (ALFRED `pddl_params`), for training and evaluation.
struct labelled_goal {
  std::string text;          ///< the goal sentence as written by the annotator
  parsed_instruction gold;   ///< ground truth (confidence 1)
  std::string task;          ///< where it came from (e.g. ALFRED task folder), informational
  /// The annotator's step-by-step instructions (ALFRED `high_descs`), empty when the source has none
  /// (e.g. train_annotations.jsonl).
  std::vector<std::string> steps{};
};

/// Options of train_parser().
struct parser_training_options {
  std::uint64_t seed = 1;               ///< shuffling seed; training is deterministic for a seed
  int epochs = 12;                      ///< passes over the data
  double learning_rate = 0.05;          ///< AdaGrad step size
  double l2 = 1e-3;                     ///< L2 penalty applied to the weights of active features
  std::size_t min_feature_count = 3;    ///< features seen in fewer training sentences are dropped
  double prune_threshold = 0.1;         ///< after per-feature median centring, smaller weights are dropped
  std::size_t min_lexicon_count = 3;    ///< lexicon: minimum sentences with the n-gram and the class
  double min_lexicon_precision = 0.3;   ///< lexicon: minimum P(class in parameters | n-gram)
  double min_lexicon_lift = 3.0;        ///< lexicon: minimum P(class | n-gram) / P(class)
  bool type_conjoined = false;          ///< argument fields also use features conjoined with the task type
  /// Weight λ of the tuple prior: decoding adds λ·log P(tuple), P estimated from the training
  /// sentences' (type, object, parent, mrecep, toggle, sliced) tuples with `tuple_prior_smoothing`
  /// pseudo-sentences per valid tuple. 0 disables it.
  double tuple_prior_weight = 0.25;
  double tuple_prior_smoothing = 0.1;   ///< pseudo-count added to every valid tuple (> 0)
  /// When true the prior term is the pointwise mutual information log P(tuple) − Σ_f log P(field
  /// value) (the interaction the per-field models cannot express) instead of log P(tuple).
  bool tuple_prior_pmi = false;
  /// Weight of the joint loss (log-loss of the gold tuple among all valid tuples under the decoder's
  /// scores) added to the per-field log-losses; 0 trains the fields independently.
  double joint_weight = 0.0;
  /// Character n-gram features (detail::char_ngram_features()) of `char_ngram_min` to
  /// `char_ngram_max` characters (≤ 8); 0 (the default) turns them off. Stored in the model.
  std::size_t char_ngram_min = 0;
  std::size_t char_ngram_max = 0;        ///< see char_ngram_min
};

/// Caller-owned scratch space of statistical_parser::parse() (reused: no allocation in steady state).
struct parser_workspace {
  std::string key;                        ///< normalised sentence
  std::vector<std::string_view> words;    ///< its words
  std::string stem_text;                  ///< storage of `stems`
  std::vector<std::string_view> stems;    ///< the words' singular stems (detail::singular_stem)
  std::vector<std::uint64_t> features;    ///< hashed features
  std::vector<float> scores;              ///< task_type_count blocks of per-class log-probabilities
  std::vector<std::uint64_t> conjoined;   ///< type-conjoined features of one type
  std::vector<detail::candidate> candidates;  ///< classes mentioned in the sentence
  std::string step_text;                  ///< the step instructions joined by spaces
  std::vector<float> step_scores;         ///< the step model's score blocks (its own label order)
  std::string goal_step_text;             ///< a step text scored by the goal model
  std::vector<float> goal_step_scores;    ///< the goal model's score blocks of `goal_step_text`
  std::vector<float> goal_step_pool;      ///< per label, the maximum over the steps of `goal_step_scores`
  std::vector<float> tuple_scores;        ///< parse_n_best(): the score of every valid tuple
  std::vector<std::uint32_t> tuple_order; ///< parse_n_best(): valid tuples, best first
};

/// Step texts the goal model itself scores in parse(goal, steps) (statistical_parser::set_goal_step_weights()).
enum class goal_step_source : std::uint8_t {
  last_step,  ///< the last step instruction alone (usually the final placement: "put the mug on the desk")
  all_steps,  ///< the step instructions joined by spaces
  each_step,  ///< each step instruction alone, per label the maximum log-probability over the steps
};

/// Number of goal_step_source values (3).
inline constexpr std::size_t goal_step_source_count = 3;

namespace detail {
/// Model weights are stored as integer multiples of 0.01.
[[nodiscard]] inline std::int32_t quantize_weight(float w) noexcept {
  const double q = std::round(static_cast<double>(w) * 100.0);
  return static_cast<std::int32_t>(std::clamp(q, -1e9, 1e9));
}
[[nodiscard]] inline float dequantize_weight(std::int32_t q) noexcept { return static_cast<float>(q) / 100.0f; }
// Prefixes of the words of the last and the second-to-last step in the step model's input.
inline constexpr std::array<std::string_view, 2> step_role_prefixes{"zl", "zp"};

// The step model's input: the step instructions joined by spaces, the number of steps as one word
// ("zn4", at most "zn12": two-object, heat/cool/clean and sliced tasks have more steps), then the
// words of the last and of the second-to-last step again (FILM's normalisation applied), each
// prefixed with its role (step_role_prefixes) unless it is a context marker ("put the mug in the
// sink" → "zlput zlthe zlmug in zlsink"): the receptacle of the final placement is usually named there.
inline void join_steps(std::span<const std::string> steps, std::string& out) {
  out.clear();
  for (const auto& s : steps) {
    out += s;
    out += ' ';
  }
  out += "zn";
  out += std::to_string(std::min<std::size_t>(steps.size(), 12));
  out += ' ';
  std::vector<std::string_view> words;
  for (std::size_t r = 0; r < step_role_prefixes.size() && r < steps.size(); ++r) {
    const std::string key = film_instruction_key(steps[steps.size() - 1 - r]);
    split_words(key, words);
    for (const auto w : words) {
      if (!is_context_marker(w)) out += step_role_prefixes[r];
      out += w;
      out += ' ';
    }
  }
}
// The sorted, deduplicated hashed features of `text` (FILM's key, words, stems: ws.key, ws.words,
// ws.stems), with character n-grams of `char_min`..`char_max` characters when char_min > 0.
inline void text_features(std::string_view text, std::size_t char_min, std::size_t char_max, parser_workspace& ws,
                          std::vector<std::uint64_t>& out) {
  ws.key = film_instruction_key(text);
  split_words(ws.key, ws.words);
  stem_words(ws.words, ws.stem_text, ws.stems);
  out.clear();
  sentence_features(ws.words, out);
  stem_features(ws.words, ws.stems, out);
  if (char_min > 0) char_ngram_features(ws.words, char_min, char_max, out);
  // Each feature counts once (in training and at parse time).
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}
// The value of field f in a gold instruction (parent alias applied).
[[nodiscard]] inline std::int32_t field_value(const parsed_instruction& g, parser_field f) noexcept {
  switch (f) {
    case parser_field::type: return static_cast<std::int32_t>(g.type);
    case parser_field::object: return g.object_target;
    case parser_field::parent: return film_parent_alias(g.parent_target);
    case parser_field::mrecep: return g.mrecep_target;
    case parser_field::toggle: return g.toggle_target;
    case parser_field::sliced: return g.object_sliced ? 1 : 0;
  }
  return 0;
}
}  // namespace detail

/// What the step instructions say outright (read_step_cues()): whether some step contains a word
/// of each list, whole words after FILM's normalisation. The lists and their counts on ALFRED's
/// annotations are in detail/text.hpp and docs/language.md ("Round 7").
struct step_cues {
  bool slicing = false;   ///< slice, cut, chop, dice and their -ing forms (detail::slicing_words)
  bool heating = false;   ///< the microwave, stove, oven, heat, warm, cook, hot (detail::heating_words)
  bool cooling = false;   ///< the fridge (and misspellings), freezer, cool, chill, cold (detail::cooling_words)
  bool cleaning = false;  ///< the sink, basin, faucet, water, rinse, wash, clean, tub (detail::cleaning_words)
  bool operator==(const step_cues&) const = default;
};

/// The step_cues of `steps` ("Cut the apple in front of you into three chunks." → slicing).
/// `key` and `words` are scratch space (overwritten).
[[nodiscard]] inline step_cues read_step_cues(std::span<const std::string> steps, std::string& key, std::vector<std::string_view>& words) {
  step_cues c;
  for (const auto& st : steps) {
    key = film_instruction_key(st);
    detail::split_words(key, words);
    for (const auto w : words) {
      c.slicing = c.slicing || detail::in_word_list(detail::slicing_words, w);
      c.heating = c.heating || detail::in_word_list(detail::heating_words, w);
      c.cooling = c.cooling || detail::in_word_list(detail::cooling_words, w);
      c.cleaning = c.cleaning || detail::in_word_list(detail::cleaning_words, w);
    }
  }
  return c;
}

/// As read_step_cues(steps, key, words) with its own scratch space.
[[nodiscard]] inline step_cues read_step_cues(std::span<const std::string> steps) {
  std::string key;
  std::vector<std::string_view> words;
  return read_step_cues(steps, key, words);
}

/// Hand-written rules that parse(goal, steps) applies to the learned scores, from the step_cues
/// (statistical_parser::set_step_rules()). Each subtracts statistical_parser::step_rule_penalty
/// from the labels it rules out, so the joint decoding avoids them whenever a valid tuple remains.
/// Not stored in the model file.
struct step_rules {
  bool slicing = true;     ///< a slicing cue rules out `object_sliced` false
  bool appliances = true;  ///< no heating cue rules out heat, no cooling cue cool, no cleaning cue clean
  bool operator==(const step_rules&) const = default;
};

class statistical_parser;
statistical_parser train_parser(std::span<const labelled_goal> data, const parser_training_options& options = {});

/// The statistical instruction parser (models film::InstructionParser).
///
/// Construct by train_parser(), load() or deserialize(). `parse()` is about 0.05 ms per sentence
/// (docs/language.md). Const members are safe for concurrent readers; the one-argument parse()
/// uses an internal workspace and needs exclusive access (use the workspace overload from threads).
class statistical_parser {
 public:
  /// A field value: a task_type index for `type`, a class id (or no_class) for the class fields,
  /// 0/1 for `sliced`.
  using label = std::int32_t;

  /// An empty parser (no model); parse() throws std::logic_error until a model is assigned.
  statistical_parser() = default;

  /// True when no model is loaded.
  [[nodiscard]] bool empty() const noexcept { return feature_hash_.empty(); }
  /// The values field `f` can take, in model order.
  [[nodiscard]] std::span<const label> labels(parser_field f) const noexcept {
    return labels_[static_cast<std::size_t>(f)];
  }
  /// Number of features with stored weights.
  [[nodiscard]] std::size_t feature_count() const noexcept { return feature_hash_.size(); }
  /// Number of (type, object, parent, mrecep, toggle, sliced) tuples the decoder considers (all valid).
  [[nodiscard]] std::size_t valid_tuple_count() const noexcept { return tuples_[0].size(); }

  /// Parses a goal sentence. Never throws for unusual text (empty, unknown words, non-ASCII): such
  /// input gets the most likely valid parse under the model's priors, with a low confidence.
  /// @throws std::logic_error when the parser is empty.
  [[nodiscard]] parsed_instruction parse(std::string_view goal) { return parse(goal, ws_); }

  /// As parse(goal), with caller-owned scratch space (thread-safe for distinct workspaces).
  [[nodiscard]] parsed_instruction parse(std::string_view goal, parser_workspace& ws) const {
    if (empty()) detail::raise<std::logic_error>("film::statistical_parser::parse(): no model loaded");
    field_log_probabilities(goal, ws);
    return decode(ws.scores);
  }

  /// Parses a goal sentence with the annotator's step-by-step instructions (ALFRED `high_descs`,
  /// FILM's "appended" setting). The steps' evidence comes from the step model (has_step_model()),
  /// the goal model's reading of the steps and the step rules (step_rules()); the decoding is the
  /// same joint, constrained decoding as parse(goal), so the result is always a valid tuple. Empty
  /// `steps`, or a parser without a step model, give exactly parse(goal, ws).
  /// Never throws for unusual text (empty, unknown words, non-ASCII).
  /// @throws std::logic_error when the parser is empty.
  [[nodiscard]] parsed_instruction parse(std::string_view goal, std::span<const std::string> steps, parser_workspace& ws) const {
    if (empty()) detail::raise<std::logic_error>("film::statistical_parser::parse(): no model loaded");
    field_log_probabilities(goal, steps, ws);
    return decode(ws.scores);
  }

  /// As parse(goal, steps, ws) with the parser's internal workspace (needs exclusive access).
  [[nodiscard]] parsed_instruction parse(std::string_view goal, std::span<const std::string> steps) {
    return parse(goal, steps, ws_);
  }

  /// The `k` most probable valid parses of a goal sentence (with its step-by-step instructions, as
  /// parse(goal, steps, ws); `steps` may be empty), best first, each with its probability among all
  /// valid tuples as `confidence`. The first equals parse(goal, steps, ws). Fewer than `k` when fewer
  /// tuples are valid. For callers that weigh the parse against other evidence (e.g. which classes
  /// an agent has seen in the scene) or want the alternatives of an unsure parse.
  /// @throws std::logic_error when the parser is empty.
  [[nodiscard]] std::vector<parsed_instruction> parse_n_best(std::string_view goal, std::span<const std::string> steps, std::size_t k,
                                                             parser_workspace& ws) const {
    if (empty()) detail::raise<std::logic_error>("film::statistical_parser::parse_n_best(): no model loaded");
    field_log_probabilities(goal, steps, ws);
    return decode_n_best(ws.scores, k, ws);
  }

  /// As parse_n_best(goal, steps, k, ws) with the parser's internal workspace (needs exclusive
  /// access); makes the parser a film::NBestInstructionParser.
  [[nodiscard]] std::vector<parsed_instruction> parse_n_best(std::string_view goal, std::span<const std::string> steps,
                                                             std::size_t k) {
    return parse_n_best(goal, steps, k, ws_);
  }

  /// True when the parser has a step model (parse(goal, steps) then uses the steps).
  [[nodiscard]] bool has_step_model() const noexcept { return step_model_ != nullptr; }
  /// The step model (a statistical_parser trained on the joined step instructions), or nullptr.
  [[nodiscard]] const statistical_parser* step_model() const noexcept { return step_model_.get(); }
  /// Per field (parser_field order), the weight of the step model's log-probabilities added to the
  /// goal model's.
  [[nodiscard]] std::array<float, parser_field_count> step_weights() const noexcept { return step_weight_; }

  /// Attaches a step model (trained by train_step_parser()) whose per-field log-probabilities, times
  /// `weights[f]` for field f (parser_field order), are added to the goal model's before the joint
  /// decoding. Labels the step model lacks get its lowest log-probability of that field.
  /// @throws std::invalid_argument for an empty step model, one with its own step model, or negative
  /// / non-finite weights.
  void set_step_model(statistical_parser steps, const std::array<double, parser_field_count>& weights) {
    detail::require(!steps.empty(), "film::statistical_parser::set_step_model(): steps is empty, expected a trained model");
    detail::require(!steps.has_step_model(), "film::statistical_parser::set_step_model(): the step model has a step model itself");
    set_step_weights(weights);
    step_index_.assign(class_count(), -1);
    for (std::size_t f = 0; f < parser_field_count; ++f) {
      const auto& own = labels_[f];
      const auto& other = steps.labels_[f];
      for (std::size_t k = 0; k < own.size(); ++k) {
        const auto it = std::find(other.begin(), other.end(), own[k]);
        if (it != other.end()) step_index_[offset_[f] + k] = static_cast<int>(steps.offset_[f] + static_cast<std::size_t>(it - other.begin()));
      }
    }
    step_model_ = std::make_shared<const statistical_parser>(std::move(steps));
  }

  /// Changes the step weights (see set_step_model()). @throws std::invalid_argument for negative or
  /// non-finite weights.
  void set_step_weights(const std::array<double, parser_field_count>& weights) {
    for (std::size_t f = 0; f < parser_field_count; ++f)
      detail::require(std::isfinite(weights[f]) && weights[f] >= 0, "film::statistical_parser::set_step_weights(): weight of ",
                      to_string(static_cast<parser_field>(f)), " is ", weights[f], ", expected a finite number >= 0");
    for (std::size_t f = 0; f < parser_field_count; ++f) step_weight_[f] = static_cast<float>(weights[f]);
  }

  /// As field_log_probabilities(goal, ws), plus the steps' evidence (nothing when `steps` is empty
  /// or there is no step model): the goal model's weighted log-probabilities of the step texts
  /// (goal_step_weights()), the step rules (step_rules()) and the step model's weighted
  /// log-probabilities of the joined `steps`.
  void field_log_probabilities(std::string_view goal, std::span<const std::string> steps, parser_workspace& ws) const {
    field_log_probabilities(goal, ws);
    if (steps.empty() || !step_model_) return;
    add_goal_step_scores(steps, ws);
    if (step_rules_.slicing || step_rules_.appliances) apply_step_rules(read_step_cues(steps, ws.goal_step_text, ws.words), ws.scores);
    detail::join_steps(steps, ws.step_text);
    step_model_->score_text(ws.step_text, ws, ws.step_scores);
    const std::size_t g = class_count(), sg = step_model_->class_count();
    for (std::size_t t = 0; t < task_type_count; ++t) {
      float* b = ws.scores.data() + t * g;
      const float* s = ws.step_scores.data() + t * sg;
      for (std::size_t f = 0; f < parser_field_count; ++f) {
        const float w = step_weight_[f];
        const std::size_t so = step_model_->offset_[f], se = step_model_->offset_[f + 1];
        const float floor_score = *std::min_element(s + so, s + se);
        for (std::size_t k = offset_[f]; k < offset_[f + 1]; ++k) {
          const int si = step_index_[k];
          b[k] += w * (si >= 0 ? s[static_cast<std::size_t>(si)] : floor_score);
        }
      }
    }
  }

  /// The joint, constrained decoding of score blocks laid out as field_log_probabilities() fills them
  /// (parse() is field_log_probabilities() then this); for analysing or re-weighting cached scores.
  /// @throws std::invalid_argument when `scores` does not have task_type_count × class_count() values;
  /// std::logic_error when the parser is empty.
  [[nodiscard]] parsed_instruction decode_scores(const std::vector<float>& scores) const {
    if (empty()) detail::raise<std::logic_error>("film::statistical_parser::decode_scores(): no model loaded");
    detail::require(scores.size() == task_type_count * class_count(), "film::statistical_parser::decode_scores(): ",
                    scores.size(), " scores, expected ", task_type_count * class_count());
    return decode(scores);
  }

  /// Per goal_step_source and field (parser_field order), the weight of the goal model's own
  /// log-probabilities of that step text added in parse(goal, steps) (all 0 unless set).
  [[nodiscard]] std::array<std::array<float, parser_field_count>, goal_step_source_count> goal_step_weights() const noexcept {
    return goal_step_weight_;
  }

  /// Sets the weights with which parse(goal, steps) adds the goal model's per-field log-probabilities
  /// of a step text (`source`: the last step, or all steps joined) to the scores, as it adds the step
  /// model's: the goal model, trained on 10× more sentences, reads a placement step ("put the mug on
  /// the night stand") as it reads a goal. Used only when the parser has a step model.
  /// @throws std::invalid_argument for negative or non-finite weights.
  void set_goal_step_weights(goal_step_source source, const std::array<double, parser_field_count>& weights) {
    for (std::size_t f = 0; f < parser_field_count; ++f)
      detail::require(std::isfinite(weights[f]) && weights[f] >= 0, "film::statistical_parser::set_goal_step_weights(): weight of ",
                      to_string(static_cast<parser_field>(f)), " is ", weights[f], ", expected a finite number >= 0");
    for (std::size_t f = 0; f < parser_field_count; ++f)
      goal_step_weight_[static_cast<std::size_t>(source)][f] = static_cast<float>(weights[f]);
  }

  /// The rules parse(goal, steps) applies to the scores (both on by default; see step_rules).
  [[nodiscard]] film::step_rules step_rules() const noexcept { return step_rules_; }

  /// Sets the rules of parse(goal, steps) (see step_rules).
  void set_step_rules(film::step_rules rules) noexcept { step_rules_ = rules; }

  /// The score (log-probability units) a step rule subtracts from a label it rules out: large
  /// enough that no combination of field scores outweighs it, finite so that the confidence stays
  /// defined when no valid tuple escapes the rules.
  static constexpr float step_rule_penalty = 1.0e4f;

  /// Applies the step rules (step_rules()) for `cues` to score blocks laid out as
  /// field_log_probabilities() fills them; parse(goal, steps) does this with read_step_cues(steps).
  /// For re-decoding cached scores (film_train_parser --folds).
  /// @throws std::invalid_argument when `scores` does not have task_type_count × class_count() values.
  void apply_step_rules(const step_cues& cues, std::vector<float>& scores) const {
    detail::require(scores.size() == task_type_count * class_count(), "film::statistical_parser::apply_step_rules(): ",
                    scores.size(), " scores, expected ", task_type_count * class_count());
    const std::size_t g = class_count();
    const auto rule_out = [&](parser_field f, label value) {
      const auto& L = labels_[static_cast<std::size_t>(f)];
      const auto it = std::find(L.begin(), L.end(), value);
      if (it == L.end()) return;
      const std::size_t k = offset_[static_cast<std::size_t>(f)] + static_cast<std::size_t>(it - L.begin());
      for (std::size_t t = 0; t < task_type_count; ++t) scores[t * g + k] -= step_rule_penalty;
    };
    if (step_rules_.slicing && cues.slicing) rule_out(parser_field::sliced, 0);
    if (step_rules_.appliances) {
      if (!cues.heating) rule_out(parser_field::type, static_cast<label>(task_type::pick_heat_then_place_in_recep));
      if (!cues.cooling) rule_out(parser_field::type, static_cast<label>(task_type::pick_cool_then_place_in_recep));
      if (!cues.cleaning) rule_out(parser_field::type, static_cast<label>(task_type::pick_clean_then_place_in_recep));
    }
  }

  /// Fills `ws.scores` with the per-field log-probabilities of every label, without the joint
  /// decoding (for analysis): one block of class_count() values per task type t (the argument fields
  /// conditioned on t), each block the fields concatenated in parser_field order and labels() order.
  void field_log_probabilities(std::string_view goal, parser_workspace& ws) const { score_text(goal, ws, ws.scores); }

 private:
  // Adds the goal model's weighted log-probabilities of the step texts (goal_step_weight_) to ws.scores.
  void add_goal_step_scores(std::span<const std::string> steps, parser_workspace& ws) const {
    for (std::size_t src = 0; src < goal_step_source_count; ++src) {
      const auto& w = goal_step_weight_[src];
      if (std::all_of(w.begin(), w.end(), [](float v) { return v == 0.0f; })) continue;
      ws.goal_step_text.clear();
      const auto source = static_cast<goal_step_source>(src);
      if (source == goal_step_source::each_step) {
        ws.goal_step_pool.clear();
        for (const auto& st : steps) {
          score_text(st, ws, ws.goal_step_scores);
          if (ws.goal_step_pool.empty()) {
            ws.goal_step_pool = ws.goal_step_scores;
          } else {
            for (std::size_t i = 0; i < ws.goal_step_pool.size(); ++i)
              ws.goal_step_pool[i] = std::max(ws.goal_step_pool[i], ws.goal_step_scores[i]);
          }
        }
      } else {
        if (source == goal_step_source::last_step) {
          ws.goal_step_text = steps.back();
        } else {
          for (const auto& st : steps) {
            ws.goal_step_text += st;
            ws.goal_step_text += ' ';
          }
        }
        score_text(ws.goal_step_text, ws, ws.goal_step_scores);
      }
      const std::vector<float>& scored = source == goal_step_source::each_step ? ws.goal_step_pool : ws.goal_step_scores;
      const std::size_t g = class_count();
      for (std::size_t t = 0; t < task_type_count; ++t) {
        float* b = ws.scores.data() + t * g;
        const float* s = scored.data() + t * g;
        for (std::size_t f = 0; f < parser_field_count; ++f)
          for (std::size_t k = offset_[f]; k < offset_[f + 1]; ++k) b[k] += w[f] * s[k];
      }
    }
  }

  // The per-field log-probabilities of `text` into `scores` (ws's other buffers are scratch).
  void score_text(std::string_view text, parser_workspace& ws, std::vector<float>& scores) const {
    detail::text_features(text, char_ngram_[0], char_ngram_[1], ws, ws.features);
    const std::size_t g = offset_.back();
    scores.assign(g * task_type_count, 0.0f);
    accumulate(ws.features, scores.data());
    for (std::size_t t = 1; t < task_type_count; ++t) std::copy_n(scores.data(), g, scores.data() + t * g);
    detail::find_candidates(ws.stems, lexicon_, ws.candidates);
    for (std::size_t t = 0; t < task_type_count; ++t) {
      detail::conjoin(ws.features, t, ws.conjoined);
      float* block = scores.data() + t * g;
      accumulate(ws.conjoined, block);
      add_candidate_scores(ws.candidates, t, block);
      for (std::size_t f = 0; f < parser_field_count; ++f) log_softmax(block + offset_[f], offset_[f + 1] - offset_[f]);
    }
  }

 public:

  /// The tuple-prior term the decoder adds to the score of instruction `x`: λ·log P(x) (or λ·PMI,
  /// parser_training_options), P the smoothed frequency of x's tuple among the training sentences.
  /// Returns nullopt when `x` is not one of the valid tuples the decoder considers.
  [[nodiscard]] std::optional<float> tuple_prior_term(const parsed_instruction& x) const {
    const std::size_t i = tuple_index(x);
    if (i == valid_tuple_count()) return std::nullopt;
    return tuple_bonus_[i];
  }

  /// Number of training sentences whose gold tuple is `x` (0 when none or not a valid tuple).
  [[nodiscard]] std::size_t tuple_count(const parsed_instruction& x) const {
    const std::size_t i = tuple_index(x);
    return i < tuple_count_.size() ? tuple_count_[i] : 0;
  }

  /// Number of labels over all fields (the size of one score block).
  [[nodiscard]] std::size_t class_count() const noexcept { return offset_.back(); }

  /// The model as text (the format of save()).
  /// Format 3 is a goal model; format 4 is a goal model followed by `steps <6 weights>` (parser_field
  /// order) and the step model (both in the body format of format 3); format 5 is format 4 followed by
  /// `goal_steps <12 weights>` (goal_step_weights(), last step then all steps), written when one of
  /// them is not 0; format 6 is format 4 followed by `goal_steps <18 weights>` (last step, all steps,
  /// each step), written when an each-step weight is not 0. Format 7 is written when the goal or the
  /// step model has character n-grams (parser_training_options::char_ngram_min): the body format with
  /// a `char_ngrams <min> <max>` line before `features`, then, when present, the step model as in
  /// format 4 and `goal_steps <12 or 18 weights>` as in formats 5 and 6.
  [[nodiscard]] std::string serialize() const {
    bool goal_steps = false;
    for (const auto& ws : goal_step_weight_)
      for (const float w : ws) goal_steps = goal_steps || w != 0.0f;
    goal_steps = goal_steps && step_model_;
    const auto& each = goal_step_weight_[static_cast<std::size_t>(goal_step_source::each_step)];
    const bool each_step = goal_steps && std::any_of(each.begin(), each.end(), [](float v) { return v != 0.0f; });
    const std::size_t goal_step_sources = each_step ? goal_step_source_count : goal_step_source_count - 1;
    const bool char_ngrams = char_ngram_[0] > 0 || (step_model_ && step_model_->char_ngram_[0] > 0);
    std::string out = char_ngrams  ? "film_statistical_parser 7\n"
                      : each_step  ? "film_statistical_parser 6\n"
                      : goal_steps ? "film_statistical_parser 5\n"
                      : step_model_ ? "film_statistical_parser 4\n"
                                    : "film_statistical_parser 3\n";
    serialize_body(out);
    if (step_model_) {
      char wbuf[32];
      out += "steps";
      for (const float w : step_weight_) {
        out += ' ';
        const auto r = std::to_chars(wbuf, wbuf + sizeof wbuf, w);
        out.append(wbuf, r.ptr);
      }
      out += '\n';
      step_model_->serialize_body(out);
    }
    if (goal_steps) {
      char wbuf[32];
      out += "goal_steps";
      for (std::size_t src = 0; src < goal_step_sources; ++src)
        for (const float w : goal_step_weight_[src]) {
          out += ' ';
          const auto r = std::to_chars(wbuf, wbuf + sizeof wbuf, w);
          out.append(wbuf, r.ptr);
        }
      out += '\n';
    }
    return out;
  }

 private:
  void serialize_body(std::string& out) const {
    for (std::size_t f = 0; f < parser_field_count; ++f) {
      out += "labels ";
      out += to_string(static_cast<parser_field>(f));
      out += ' ';
      out += std::to_string(labels_[f].size());
      for (const label l : labels_[f]) {
        out += ' ';
        out += label_name(static_cast<parser_field>(f), l);
      }
      out += '\n';
    }
    if (char_ngram_[0] > 0) out += "char_ngrams " + std::to_string(char_ngram_[0]) + ' ' + std::to_string(char_ngram_[1]) + '\n';
    out += "features " + std::to_string(feature_hash_.size()) + '\n';
    char buf[32];
    for (std::size_t r = 0; r < feature_hash_.size(); ++r) {
      auto res = std::to_chars(buf, buf + sizeof buf, feature_hash_[r], 16);
      out.append(buf, res.ptr);
      for (std::uint32_t e = row_begin_[r]; e < row_begin_[r + 1]; ++e) {
        out += ' ';
        res = std::to_chars(buf, buf + sizeof buf, entry_class_[e]);
        out.append(buf, res.ptr);
        out += ':';
        res = std::to_chars(buf, buf + sizeof buf, detail::quantize_weight(entry_weight_[e]));
        out.append(buf, res.ptr);
      }
      out += '\n';
    }
    out += "lexicon " + std::to_string(lexicon_.size()) + '\n';
    for (const auto& e : lexicon_) {
      auto res = std::to_chars(buf, buf + sizeof buf, e.key, 16);
      out.append(buf, res.ptr);
      out += ' ';
      out += alfred_class_name(e.cls);
      out += ' ';
      res = std::to_chars(buf, buf + sizeof buf, e.strength, std::chars_format::general, 3);
      out.append(buf, res.ptr);
      out += '\n';
    }
    out += "candidates " + std::to_string(candidate_w_.size()) + '\n';
    for (std::size_t i = 0; i < candidate_w_.size(); ++i) {
      const auto res = std::to_chars(buf, buf + sizeof buf, detail::quantize_weight(candidate_w_[i]));
      out.append(buf, res.ptr);
      out += (i + 1) % detail::candidate_feature_count == 0 ? '\n' : ' ';
    }
    std::size_t n_seen = 0;
    for (const auto c : tuple_count_) n_seen += c > 0 ? 1 : 0;
    out += "tuple_prior ";
    auto res = std::to_chars(buf, buf + sizeof buf, prior_.weight);
    out.append(buf, res.ptr);
    out += ' ';
    res = std::to_chars(buf, buf + sizeof buf, prior_.smoothing);
    out.append(buf, res.ptr);
    out += prior_.pmi ? " pmi " : " log ";
    out += std::to_string(n_seen) + '\n';
    for (std::size_t i = 0; i < tuple_count_.size(); ++i) {
      if (tuple_count_[i] == 0) continue;
      for (std::size_t f = 0; f < parser_field_count; ++f) {
        out += label_name(static_cast<parser_field>(f), labels_[f][tuples_[f][i]]);
        out += ' ';
      }
      out += std::to_string(tuple_count_[i]) + '\n';
    }
    out += "end\n";
  }

 public:

  /// Writes the model to `path`. @throws std::runtime_error naming the file when it cannot be written.
  void save(const std::filesystem::path& path) const {
    std::ofstream out(path, std::ios::binary);
    const std::string text = serialize();
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) detail::raise<std::runtime_error>("film::statistical_parser::save(): cannot write '", path.string(), "'");
  }

  /// Reads a model written by serialize(). @throws std::runtime_error naming `source`, the line and
  /// the field for malformed text.
  [[nodiscard]] static statistical_parser deserialize(std::string_view text, std::string_view source = "<string>") {
    std::size_t pos = 0, line_no = 0;
    const auto fail = [&](std::string_view what) {
      detail::raise<std::runtime_error>("film::statistical_parser::deserialize(): ", source, " line ", line_no, ": ", what);
    };
    const auto next_line = [&]() -> std::string_view {
      ++line_no;
      if (pos >= text.size()) fail("unexpected end of file");
      const std::size_t end = std::min(text.find('\n', pos), text.size());
      const std::string_view l = text.substr(pos, end - pos);
      pos = end + 1;
      return l;
    };
    std::vector<std::string_view> tok;
    detail::split_words(next_line(), tok);
    if (tok.size() != 2 || tok[0] != "film_statistical_parser" || tok[1].size() != 1 || tok[1][0] < '3' || tok[1][0] > '7')
      fail("expected header 'film_statistical_parser <3 to 7>'");
    // Format 7: the parts present are the ones that follow (step model, goal-step weights).
    const bool v7 = tok[1] == "7", with_char_ngrams = v7;
    bool with_steps = tok[1] != "3", with_goal_steps = tok[1] == "5" || tok[1] == "6";
    std::size_t goal_step_sources = tok[1] == "6" ? goal_step_source_count : goal_step_source_count - 1;
    const auto read_weights = [&](std::span<const std::string_view> t, std::span<double> w) {
      for (std::size_t f = 0; f < w.size(); ++f) {
        float v = 0;
        const auto [pv, ev] = std::from_chars(t[f].data(), t[f].data() + t[f].size(), v);
        if (ev != std::errc{} || pv != t[f].data() + t[f].size() || !std::isfinite(v) || !(v >= 0))
          fail(detail::concat("step weight '", t[f], "' is not a finite number >= 0"));
        w[f] = v;
      }
    };
    const auto read_model = [&](statistical_parser& p) {
      for (std::size_t f = 0; f < parser_field_count; ++f) {
        const auto field = static_cast<parser_field>(f);
        detail::split_words(next_line(), tok);
        if (tok.size() < 3 || tok[0] != "labels" || tok[1] != to_string(field))
          fail(detail::concat("expected 'labels ", to_string(field), " <n> ...'"));
        const std::size_t n = parse_count(tok[2], fail);
        if (tok.size() != n + 3 || n == 0 || n > 255) fail(detail::concat("field ", to_string(field), ": bad label count"));
        for (std::size_t i = 0; i < n; ++i) {
          const auto l = parse_label(field, tok[3 + i]);
          if (!l) fail(detail::concat("field ", to_string(field), ": unknown label '", tok[3 + i], "'"));
          p.labels_[f].push_back(*l);
        }
      }
      p.compute_offsets();
      detail::split_words(next_line(), tok);
      if (with_char_ngrams && !tok.empty() && tok[0] == "char_ngrams") {
        if (tok.size() != 3) fail("expected 'char_ngrams <min> <max>'");
        p.char_ngram_ = {parse_count(tok[1], fail), parse_count(tok[2], fail)};
        if (p.char_ngram_[0] == 0 || p.char_ngram_[0] > p.char_ngram_[1] || p.char_ngram_[1] > 8)
          fail("char_ngrams: expected 1 <= min <= max <= 8");
        detail::split_words(next_line(), tok);
      }
      if (tok.size() != 2 || tok[0] != "features") fail("expected 'features <n>'");
      const std::size_t nf = parse_count(tok[1], fail);
      p.feature_hash_.reserve(nf);
      p.row_begin_.reserve(nf + 1);
      p.row_begin_.push_back(0);
      for (std::size_t r = 0; r < nf; ++r) {
        detail::split_words(next_line(), tok);
        if (tok.empty()) fail("empty feature line");
        std::uint64_t h = 0;
        const auto [ph, eh] = std::from_chars(tok[0].data(), tok[0].data() + tok[0].size(), h, 16);
        if (eh != std::errc{} || ph != tok[0].data() + tok[0].size()) fail("feature hash is not hexadecimal");
        if (!p.feature_hash_.empty() && h <= p.feature_hash_.back()) fail("feature hashes not strictly increasing");
        p.feature_hash_.push_back(h);
        for (std::size_t i = 1; i < tok.size(); ++i) {
          const auto colon = tok[i].find(':');
          if (colon == std::string_view::npos) fail("weight entry is not <class>:<weight>");
          unsigned cls = 0;
          std::int32_t q = 0;
          const auto a = tok[i].substr(0, colon), b = tok[i].substr(colon + 1);
          const auto [pa, ea] = std::from_chars(a.data(), a.data() + a.size(), cls);
          const auto [pb, eb] = std::from_chars(b.data(), b.data() + b.size(), q);
          if (ea != std::errc{} || pa != a.data() + a.size() || cls >= p.offset_.back()) fail("bad class index in weight entry");
          if (eb != std::errc{} || pb != b.data() + b.size()) fail("bad weight value");
          p.entry_class_.push_back(static_cast<std::uint16_t>(cls));
          p.entry_weight_.push_back(detail::dequantize_weight(q));
        }
        p.row_begin_.push_back(static_cast<std::uint32_t>(p.entry_class_.size()));
      }
      detail::split_words(next_line(), tok);
      if (tok.size() != 2 || tok[0] != "lexicon") fail("expected 'lexicon <n>'");
      const std::size_t nl = parse_count(tok[1], fail);
      for (std::size_t i = 0; i < nl; ++i) {
        detail::split_words(next_line(), tok);
        if (tok.size() != 3) fail("lexicon entry is not '<hash> <class> <strength>'");
        detail::lexicon_entry e;
        const auto [ph, eh] = std::from_chars(tok[0].data(), tok[0].data() + tok[0].size(), e.key, 16);
        if (eh != std::errc{} || ph != tok[0].data() + tok[0].size()) fail("lexicon hash is not hexadecimal");
        const auto c = find_alfred_class(tok[1]);
        if (!c) fail(detail::concat("lexicon class '", tok[1], "' is not an ALFRED class"));
        e.cls = *c;
        const auto [ps, es] = std::from_chars(tok[2].data(), tok[2].data() + tok[2].size(), e.strength);
        if (es != std::errc{} || ps != tok[2].data() + tok[2].size()) fail("bad lexicon strength");
        if (!p.lexicon_.empty() && !(p.lexicon_.back() < e)) fail("lexicon entries not sorted");
        p.lexicon_.push_back(e);
      }
      detail::split_words(next_line(), tok);
      const std::size_t nc = p.candidate_fields.size() * task_type_count * detail::candidate_feature_count;
      if (tok.size() != 2 || tok[0] != "candidates" || parse_count(tok[1], fail) != nc)
        fail(detail::concat("expected 'candidates ", nc, "'"));
      while (p.candidate_w_.size() < nc) {
        detail::split_words(next_line(), tok);
        for (const auto t : tok) {
          std::int32_t q = 0;
          const auto [pw, ew] = std::from_chars(t.data(), t.data() + t.size(), q);
          if (ew != std::errc{} || pw != t.data() + t.size()) fail("bad candidate weight");
          p.candidate_w_.push_back(detail::dequantize_weight(q));
        }
      }
      if (p.candidate_w_.size() != nc) fail("wrong number of candidate weights");
      p.build_class_index();
      p.build_tuples();
      detail::split_words(next_line(), tok);
      if (tok.size() != 5 || tok[0] != "tuple_prior" || (tok[3] != "log" && tok[3] != "pmi"))
        fail("expected 'tuple_prior <weight> <smoothing> log|pmi <n>'");
      {
        const auto [pw, ew] = std::from_chars(tok[1].data(), tok[1].data() + tok[1].size(), p.prior_.weight);
        const auto [ps, es] = std::from_chars(tok[2].data(), tok[2].data() + tok[2].size(), p.prior_.smoothing);
        if (ew != std::errc{} || pw != tok[1].data() + tok[1].size() || !(p.prior_.weight >= 0)) fail("bad tuple prior weight");
        if (es != std::errc{} || ps != tok[2].data() + tok[2].size() || !(p.prior_.smoothing > 0)) fail("bad tuple prior smoothing");
      }
      p.prior_.pmi = tok[3] == "pmi";
      const std::size_t nt = parse_count(tok[4], fail);
      p.tuple_count_.assign(p.valid_tuple_count(), 0);
      for (std::size_t i = 0; i < nt; ++i) {
        detail::split_words(next_line(), tok);
        if (tok.size() != parser_field_count + 1) fail("tuple line is not '<type> <object> <parent> <mrecep> <toggle> <sliced> <count>'");
        std::array<std::uint8_t, parser_field_count> idx{};
        for (std::size_t f = 0; f < parser_field_count; ++f) {
          const auto l = parse_label(static_cast<parser_field>(f), tok[f]);
          const auto& L = p.labels_[f];
          const auto it = l ? std::find(L.begin(), L.end(), *l) : L.end();
          if (it == L.end()) fail(detail::concat("tuple: unknown ", to_string(static_cast<parser_field>(f)), " label '", tok[f], "'"));
          idx[f] = static_cast<std::uint8_t>(it - L.begin());
        }
        const std::size_t ti = p.find_tuple(idx);
        if (ti == p.valid_tuple_count()) fail("tuple is not a valid instruction");
        p.tuple_count_[ti] = static_cast<std::uint32_t>(parse_count(tok[parser_field_count], fail));
      }
      p.build_tuple_bonus();
      detail::split_words(next_line(), tok);
      if (tok.size() != 1 || tok[0] != "end") fail("expected 'end'");
    };
    statistical_parser model;
    read_model(model);
    if (v7) with_steps = pos < text.size();
    if (with_steps) {
      detail::split_words(next_line(), tok);
      if (tok.size() != parser_field_count + 1 || tok[0] != "steps") fail("expected 'steps <6 weights>'");
      std::array<double, parser_field_count> w{};
      read_weights(std::span<const std::string_view>(tok).subspan(1), w);
      statistical_parser steps;
      read_model(steps);
      model.set_step_model(std::move(steps), w);
      if (v7) with_goal_steps = pos < text.size();
    }
    if (with_goal_steps) {
      detail::split_words(next_line(), tok);
      if (v7 && tok.size() == goal_step_source_count * parser_field_count + 1) goal_step_sources = goal_step_source_count;
      if (tok.size() != goal_step_sources * parser_field_count + 1 || tok[0] != "goal_steps")
        fail(detail::concat("expected 'goal_steps <", goal_step_sources * parser_field_count, " weights>'"));
      for (std::size_t src = 0; src < goal_step_sources; ++src) {
        std::array<double, parser_field_count> w{};
        read_weights(std::span<const std::string_view>(tok).subspan(1 + src * parser_field_count, parser_field_count), w);
        model.set_goal_step_weights(static_cast<goal_step_source>(src), w);
      }
    }
    return model;
  }

  /// Loads a model file written by save(). @throws std::runtime_error naming the file when it cannot
  /// be read or is malformed.
  [[nodiscard]] static statistical_parser load(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) detail::raise<std::runtime_error>("film::statistical_parser::load(): cannot open '", path.string(), "'");
    std::ostringstream ss;
    ss << in.rdbuf();
    return deserialize(ss.str(), path.string());
  }

  /// Name of a label in the model file: task type name, class name or "none", "0"/"1".
  [[nodiscard]] static std::string label_name(parser_field f, label l) {
    if (f == parser_field::type) return std::string(to_string(static_cast<task_type>(l)));
    if (f == parser_field::sliced) return l != 0 ? "1" : "0";
    return l == no_class ? std::string("none") : std::string(alfred_class_name(l));
  }

 private:
  friend statistical_parser train_parser(std::span<const labelled_goal>, const parser_training_options&);

  template <class Fail>
  static std::size_t parse_count(std::string_view s, const Fail& fail) {
    std::size_t n = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), n);
    if (ec != std::errc{} || ptr != s.data() + s.size()) fail(detail::concat("'", s, "' is not a count"));
    return n;
  }

  static std::optional<label> parse_label(parser_field f, std::string_view s) {
    if (f == parser_field::type) {
      if (const auto t = find_task_type(s)) return static_cast<label>(*t);
      return std::nullopt;
    }
    if (f == parser_field::sliced) {
      if (s == "0" || s == "1") return s == "1" ? 1 : 0;
      return std::nullopt;
    }
    if (s == "none") return no_class;
    return find_alfred_class(s);
  }

  // Fields with candidate (mention) features: object, parent, mrecep.
  static constexpr std::array<std::size_t, 3> candidate_fields{1, 2, 3};

  [[nodiscard]] std::size_t candidate_weight_index(std::size_t field_slot, std::size_t t) const noexcept {
    return (field_slot * task_type_count + t) * detail::candidate_feature_count;
  }

  void add_candidate_scores(const std::vector<detail::candidate>& cands, std::size_t t, float* block) const noexcept {
    for (const auto& c : cands) {
      for (std::size_t slot = 0; slot < candidate_fields.size(); ++slot) {
        const std::size_t f = candidate_fields[slot];
        const int ci = class_index_[f][static_cast<std::size_t>(c.cls)];
        if (ci < 0) continue;
        const float* w = candidate_w_.data() + candidate_weight_index(slot, t);
        float sum = 0;
        for (std::size_t k = 0; k < c.feature_count; ++k) sum += w[c.features[k]];
        block[offset_[f] + static_cast<std::size_t>(ci)] += sum;
      }
    }
  }

  void build_class_index() {
    for (std::size_t f = 0; f < parser_field_count; ++f) {
      class_index_[f].fill(-1);
      if (f == 0 || f == 5) continue;
      for (std::size_t i = 0; i < labels_[f].size(); ++i)
        if (labels_[f][i] != no_class) class_index_[f][static_cast<std::size_t>(labels_[f][i])] = static_cast<int>(i);
    }
  }

  void accumulate(const std::vector<std::uint64_t>& features, float* scores) const noexcept {
    for (const std::uint64_t h : features) {
      const auto it = std::lower_bound(feature_hash_.begin(), feature_hash_.end(), h);
      if (it == feature_hash_.end() || *it != h) continue;
      const auto row = static_cast<std::size_t>(it - feature_hash_.begin());
      for (std::uint32_t e = row_begin_[row]; e < row_begin_[row + 1]; ++e) scores[entry_class_[e]] += entry_weight_[e];
    }
  }

  static void log_softmax(float* v, std::size_t n) noexcept {
    if (n == 0) return;
    const float m = *std::max_element(v, v + n);
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += std::exp(static_cast<double>(v[i] - m));
    const auto lse = static_cast<float>(static_cast<double>(m) + std::log(sum));
    for (std::size_t i = 0; i < n; ++i) v[i] -= lse;
  }

  void compute_offsets() {
    offset_[0] = 0;
    for (std::size_t f = 0; f < parser_field_count; ++f) offset_[f + 1] = offset_[f] + static_cast<std::uint32_t>(labels_[f].size());
  }

  // Enumerates every tuple of labels that check_instruction() accepts, restricted to the shapes the
  // templates allow (no toggle outside look_at_obj_in_light, no mrecep outside movable-recep).
  void build_tuples() {
    for (auto& t : tuples_) t.clear();
    type_begin_.fill(0);
    const auto& L = labels_;
    const auto index_of = [](const std::vector<label>& v, label l) -> int {
      const auto it = std::find(v.begin(), v.end(), l);
      return it == v.end() ? -1 : static_cast<int>(it - v.begin());
    };
    const int parent_none = index_of(L[2], no_class), mrecep_none = index_of(L[3], no_class),
              toggle_none = index_of(L[4], no_class);
    for (std::size_t ti = 0; ti < L[0].size(); ++ti) {
      type_begin_[ti] = tuples_[0].size();
      const auto type = static_cast<task_type>(L[0][ti]);
      const bool look = type == task_type::look_at_obj_in_light;
      const bool movable = type == task_type::pick_and_place_with_movable_recep;
      for (std::size_t oi = 0; oi < L[1].size(); ++oi) {
        for (std::size_t si = 0; si < L[5].size(); ++si) {
          for (std::size_t pi = 0; pi < L[2].size(); ++pi) {
            if (look != (static_cast<int>(pi) == parent_none)) continue;
            for (std::size_t mi = 0; mi < L[3].size(); ++mi) {
              if (movable == (static_cast<int>(mi) == mrecep_none)) continue;
              for (std::size_t gi = 0; gi < L[4].size(); ++gi) {
                if (look == (static_cast<int>(gi) == toggle_none)) continue;
                parsed_instruction x;
                x.type = type;
                x.object_target = L[1][oi];
                x.parent_target = L[2][pi];
                x.mrecep_target = L[3][mi];
                x.toggle_target = L[4][gi];
                x.object_sliced = L[5][si] != 0;
                if (!is_valid(x)) continue;
                const std::array<std::size_t, parser_field_count> idx{ti, oi, pi, mi, gi, si};
                for (std::size_t f = 0; f < parser_field_count; ++f) tuples_[f].push_back(static_cast<std::uint8_t>(idx[f]));
              }
            }
          }
        }
      }
    }
    for (std::size_t ti = L[0].size(); ti <= task_type_count; ++ti) type_begin_[ti] = tuples_[0].size();
  }

  // Index of the valid tuple of instruction x, or valid_tuple_count().
  [[nodiscard]] std::size_t tuple_index(const parsed_instruction& x) const {
    std::array<std::uint8_t, parser_field_count> idx{};
    for (std::size_t f = 0; f < parser_field_count; ++f) {
      const auto& L = labels_[f];
      const auto it = std::find(L.begin(), L.end(), detail::field_value(x, static_cast<parser_field>(f)));
      if (it == L.end()) return valid_tuple_count();
      idx[f] = static_cast<std::uint8_t>(it - L.begin());
    }
    return find_tuple(idx);
  }

  // Index of the valid tuple with label indices `idx`, or valid_tuple_count() when there is none.
  [[nodiscard]] std::size_t find_tuple(const std::array<std::uint8_t, parser_field_count>& idx) const noexcept {
    const std::size_t ti = idx[0];
    for (std::size_t i = type_begin_[ti]; i < type_begin_[ti + 1]; ++i) {
      bool same = true;
      for (std::size_t f = 1; f < parser_field_count && same; ++f) same = tuples_[f][i] == idx[f];
      if (same) return i;
    }
    return valid_tuple_count();
  }

  // tuple_bonus_[i] = λ·log P(tuple i) (or λ·PMI), P smoothed over the valid tuples.
  void build_tuple_bonus() {
    const std::size_t n = valid_tuple_count();
    tuple_bonus_.assign(n, 0.0f);
    if (prior_.weight <= 0 || tuple_count_.size() != n) return;
    const double a = prior_.smoothing;
    double total = 0;
    for (const auto c : tuple_count_) total += c + a;
    std::array<std::vector<double>, parser_field_count> marginal;
    if (prior_.pmi) {
      for (std::size_t f = 0; f < parser_field_count; ++f) marginal[f].assign(labels_[f].size(), 0.0);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t f = 0; f < parser_field_count; ++f) marginal[f][tuples_[f][i]] += (tuple_count_[i] + a) / total;
    }
    for (std::size_t i = 0; i < n; ++i) {
      double v = std::log((tuple_count_[i] + a) / total);
      if (prior_.pmi)
        for (std::size_t f = 0; f < parser_field_count; ++f) v -= std::log(marginal[f][tuples_[f][i]]);
      tuple_bonus_[i] = static_cast<float>(prior_.weight * v);
    }
  }

  // Score of valid tuple i under the score blocks `s` (the sum decode() maximises).
  [[nodiscard]] float tuple_score(const std::vector<float>& s, std::size_t ti, std::size_t i) const noexcept {
    const float* b = s.data() + static_cast<std::size_t>(labels_[0][ti]) * offset_.back();
    return b[offset_[0] + ti] + b[offset_[1] + tuples_[1][i]] + b[offset_[2] + tuples_[2][i]] + b[offset_[3] + tuples_[3][i]] +
           b[offset_[4] + tuples_[4][i]] + b[offset_[5] + tuples_[5][i]] + tuple_bonus_[i];
  }

  [[nodiscard]] parsed_instruction tuple_at(std::size_t i, double probability) const {
    parsed_instruction out;
    out.type = static_cast<task_type>(labels_[0][tuples_[0][i]]);
    out.object_target = labels_[1][tuples_[1][i]];
    out.parent_target = labels_[2][tuples_[2][i]];
    out.mrecep_target = labels_[3][tuples_[3][i]];
    out.toggle_target = labels_[4][tuples_[4][i]];
    out.object_sliced = labels_[5][tuples_[5][i]] != 0;
    out.confidence = probability;
    return out;
  }

  // The k best valid tuples by score (ties: lower tuple index first, as decode()), with their
  // softmax probabilities among all valid tuples.
  [[nodiscard]] std::vector<parsed_instruction> decode_n_best(const std::vector<float>& s, std::size_t k, parser_workspace& ws) const {
    const std::size_t n = tuples_[0].size();
    ws.tuple_scores.resize(n);
    for (std::size_t ti = 0; ti < labels_[0].size(); ++ti)
      for (std::size_t i = type_begin_[ti]; i < type_begin_[ti + 1]; ++i) ws.tuple_scores[i] = tuple_score(s, ti, i);
    ws.tuple_order.resize(n);
    for (std::size_t i = 0; i < n; ++i) ws.tuple_order[i] = static_cast<std::uint32_t>(i);
    k = std::min(k, n);
    const auto better = [&](std::uint32_t a, std::uint32_t b) {
      return ws.tuple_scores[a] > ws.tuple_scores[b] || (ws.tuple_scores[a] == ws.tuple_scores[b] && a < b);
    };
    std::partial_sort(ws.tuple_order.begin(), ws.tuple_order.begin() + static_cast<std::ptrdiff_t>(k), ws.tuple_order.end(), better);
    std::vector<parsed_instruction> out;
    if (k == 0) return out;
    const float top = ws.tuple_scores[ws.tuple_order[0]];
    double sum = 0.0;
    for (const float v : ws.tuple_scores)
      if (v - top > -30.0f) sum += std::exp(static_cast<double>(v - top));
    out.reserve(k);
    for (std::size_t r = 0; r < k; ++r) {
      const std::uint32_t i = ws.tuple_order[r];
      out.push_back(tuple_at(i, std::exp(static_cast<double>(ws.tuple_scores[i] - top)) / sum));
    }
    return out;
  }

  // Joint argmax over the valid tuples; confidence = softmax probability of the best one.
  [[nodiscard]] parsed_instruction decode(const std::vector<float>& s) const {
    const std::size_t n = tuples_[0].size();
    parsed_instruction out;
    if (n == 0) {
      out.confidence = 0.0;
      return out;
    }
    const std::uint8_t* FILM_RESTRICT t1 = tuples_[1].data();
    const std::uint8_t* FILM_RESTRICT t2 = tuples_[2].data();
    const std::uint8_t* FILM_RESTRICT t3 = tuples_[3].data();
    const std::uint8_t* FILM_RESTRICT t4 = tuples_[4].data();
    const std::uint8_t* FILM_RESTRICT t5 = tuples_[5].data();
    const float* FILM_RESTRICT bonus = tuple_bonus_.data();
    const std::size_t g = offset_.back();
    std::size_t best = 0;
    float best_score = -std::numeric_limits<float>::infinity();
    for (int pass = 0; pass < 2; ++pass) {
      double sum = 0.0;
      for (std::size_t ti = 0; ti < labels_[0].size(); ++ti) {
        const float* b = s.data() + static_cast<std::size_t>(labels_[0][ti]) * g;  // block of this type (labels_[0] holds all 7 types in order)
        const float st = b[offset_[0] + ti];
        const float* so = b + offset_[1];
        const float* sp = b + offset_[2];
        const float* sm = b + offset_[3];
        const float* sg = b + offset_[4];
        const float* ss = b + offset_[5];
        for (std::size_t i = type_begin_[ti]; i < type_begin_[ti + 1]; ++i) {
          const float v = st + so[t1[i]] + sp[t2[i]] + sm[t3[i]] + sg[t4[i]] + ss[t5[i]] + bonus[i];
          if (pass == 0) {
            if (v > best_score) {
              best_score = v;
              best = i;
            }
          } else if (v - best_score > -30.0f) {
            sum += std::exp(static_cast<double>(v - best_score));
          }
        }
      }
      if (pass == 1) out.confidence = 1.0 / sum;
    }
    return tuple_at(best, out.confidence);
  }

  std::array<std::vector<label>, parser_field_count> labels_{};
  std::array<std::uint32_t, parser_field_count + 1> offset_{};
  std::vector<std::uint64_t> feature_hash_;   // sorted, strictly increasing
  std::vector<std::uint32_t> row_begin_;      // feature r's entries: [row_begin_[r], row_begin_[r+1])
  std::vector<std::uint16_t> entry_class_;    // class index over all fields concatenated
  std::vector<float> entry_weight_;
  std::array<std::vector<std::uint8_t>, parser_field_count> tuples_{};  // valid tuples, one array per field
  std::array<std::size_t, task_type_count + 1> type_begin_{};            // tuples of type index t: [begin[t], begin[t+1])
  std::vector<detail::lexicon_entry> lexicon_;                           // sorted
  std::array<std::size_t, 2> char_ngram_{};                              // character n-gram lengths, {0, 0}: none
  std::vector<float> candidate_w_;                                       // [slot][type][candidate feature]
  struct prior_options {
    double weight = 0, smoothing = 1;
    bool pmi = false;
  } prior_;
  std::vector<std::uint32_t> tuple_count_;                               // training sentences per valid tuple
  std::vector<float> tuple_bonus_;                                       // prior term per valid tuple
  std::array<std::array<int, alfred_class_count>, parser_field_count> class_index_{};  // class id → label index or -1
  std::shared_ptr<const statistical_parser> step_model_;  // model of the joined step instructions, or null
  std::array<float, parser_field_count> step_weight_{};    // per field, the weight of its log-probabilities
  std::vector<int> step_index_;                            // own label index → step model's label index or -1
  std::array<std::array<float, parser_field_count>, goal_step_source_count> goal_step_weight_{};  // goal model on step texts
  film::step_rules step_rules_{};                          // step_rules()
  parser_workspace ws_;
};

/// Trains a statistical_parser on labelled goal sentences (e.g. ALFRED train annotations).
/// Deterministic for a given `options.seed` and input order. Every gold instruction must be valid
/// (check_instruction()).
/// @throws std::invalid_argument for an empty data set, an invalid gold instruction or bad options.
/// Complexity: O(epochs · sentences · features · labels); about 10 s for ALFRED's 21k sentences.
inline statistical_parser train_parser(std::span<const labelled_goal> data, const parser_training_options& options) {
  detail::require(!data.empty(), "film::train_parser(): data is empty, expected labelled goals");
  detail::require(options.epochs > 0, "film::train_parser(): epochs ", options.epochs, " must be > 0");
  detail::require(options.learning_rate > 0, "film::train_parser(): learning_rate ", options.learning_rate, " must be > 0");
  detail::require(options.l2 >= 0, "film::train_parser(): l2 ", options.l2, " must be >= 0");
  detail::require(options.joint_weight >= 0, "film::train_parser(): joint_weight ", options.joint_weight, " must be >= 0");
  detail::require(!(options.joint_weight > 0 && options.type_conjoined),
                  "film::train_parser(): joint_weight > 0 needs type_conjoined = false");
  detail::require(options.tuple_prior_weight >= 0, "film::train_parser(): tuple_prior_weight ", options.tuple_prior_weight,
                  " must be >= 0");
  detail::require(options.char_ngram_min <= options.char_ngram_max && options.char_ngram_max <= 8 &&
                      (options.char_ngram_min > 0 || options.char_ngram_max == 0),
                  "film::train_parser(): char n-grams ", options.char_ngram_min, "..", options.char_ngram_max,
                  " must be 0..0 (off) or 1 <= min <= max <= 8");
  detail::require(options.tuple_prior_smoothing > 0, "film::train_parser(): tuple_prior_smoothing ",
                  options.tuple_prior_smoothing, " must be > 0");
  using label = statistical_parser::label;
  statistical_parser p;
  // Labels: every value seen in the data; all 7 types; none for the optional fields; sliced 0/1.
  for (const auto t : all_task_types) p.labels_[0].push_back(static_cast<label>(t));
  for (std::size_t f = 1; f < parser_field_count; ++f) {
    auto& L = p.labels_[f];
    if (f == 5) {
      L = {0, 1};
      continue;
    }
    if (f != 1) L.push_back(no_class);
    for (const auto& g : data) {
      const label v = detail::field_value(g.gold, static_cast<parser_field>(f));
      if (v != no_class && std::find(L.begin(), L.end(), v) == L.end()) L.push_back(v);
    }
    std::sort(L.begin(), L.end());
  }
  for (const auto& g : data) {
    const auto e = check_instruction(g.gold);
    if (e != instruction_error::ok)
      detail::raise<std::invalid_argument>("film::train_parser(): gold instruction of '", g.text, "' (", g.task,
                                           ") is invalid: ", to_string(e));
  }
  p.compute_offsets();
  p.char_ngram_ = {options.char_ngram_min, options.char_ngram_max};
  const std::size_t n_classes = p.offset_.back();
  detail::require(n_classes < 65535, "film::train_parser(): too many labels ", n_classes);

  // Features: hash → document frequency; keep the frequent ones, indexed in hash order. The argument
  // fields also see every feature conjoined with the (gold) task type.
  std::vector<std::vector<std::uint64_t>> raw(data.size()), raw_conj(data.size());
  {
    parser_workspace ws;
    for (std::size_t i = 0; i < data.size(); ++i) {
      detail::text_features(data[i].text, p.char_ngram_[0], p.char_ngram_[1], ws, raw[i]);
      if (options.type_conjoined) detail::conjoin(raw[i], static_cast<std::size_t>(data[i].gold.type), raw_conj[i]);
    }
  }
  std::vector<std::uint64_t> all;
  for (std::size_t i = 0; i < data.size(); ++i) {
    all.insert(all.end(), raw[i].begin(), raw[i].end());
    all.insert(all.end(), raw_conj[i].begin(), raw_conj[i].end());
  }
  std::sort(all.begin(), all.end());
  std::vector<std::uint64_t> kept;
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    while (j < all.size() && all[j] == all[i]) ++j;
    if (j - i >= options.min_feature_count) kept.push_back(all[i]);
    i = j;
  }
  const std::size_t n_features = kept.size();
  const auto to_index = [&](const std::vector<std::uint64_t>& hs, std::vector<std::uint32_t>& out) {
    for (const auto h : hs) {
      const auto it = std::lower_bound(kept.begin(), kept.end(), h);
      if (it != kept.end() && *it == h) out.push_back(static_cast<std::uint32_t>(it - kept.begin()));
    }
  };
  std::vector<std::vector<std::uint32_t>> feats(data.size()), arg_feats(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    to_index(raw[i], feats[i]);
    arg_feats[i] = feats[i];
    to_index(raw_conj[i], arg_feats[i]);
  }
  // Lexicon: n-grams without marker words whose sentences name the class (in any field) often,
  // both absolutely and relative to the class's prior.
  {
    std::vector<std::uint64_t> ngrams_all;
    std::vector<std::pair<std::uint64_t, class_id>> pairs;
    std::vector<std::size_t> class_sentences(alfred_class_count, 0);
    parser_workspace ws;
    std::vector<std::uint64_t> ng;
    for (const auto& d : data) {
      ws.key = film_instruction_key(d.text);
      detail::split_words(ws.key, ws.words);
      detail::stem_words(ws.words, ws.stem_text, ws.stems);
      const auto& st = ws.stems;
      ng.clear();
      for (std::size_t i = 0; i < st.size(); ++i) {
        if (detail::is_context_marker(st[i])) continue;
        ng.push_back(detail::ngram_hash(st[i]));
        if (i + 1 < st.size() && !detail::is_context_marker(st[i + 1])) ng.push_back(detail::ngram_hash(st[i], st[i + 1]));
      }
      std::sort(ng.begin(), ng.end());
      ng.erase(std::unique(ng.begin(), ng.end()), ng.end());
      std::array<class_id, 4> cls{d.gold.object_target, film_parent_alias(d.gold.parent_target), d.gold.mrecep_target,
                                  d.gold.toggle_target};
      std::sort(cls.begin(), cls.end());
      const auto cend = std::unique(cls.begin(), cls.end());
      ngrams_all.insert(ngrams_all.end(), ng.begin(), ng.end());
      for (auto c = cls.begin(); c != cend; ++c) {
        if (*c == no_class) continue;
        ++class_sentences[static_cast<std::size_t>(*c)];
        for (const auto h : ng) pairs.emplace_back(h, *c);
      }
    }
    std::sort(ngrams_all.begin(), ngrams_all.end());
    std::sort(pairs.begin(), pairs.end());
    const auto n_total = static_cast<double>(data.size());
    for (std::size_t i = 0; i < pairs.size();) {
      std::size_t j = i;
      while (j < pairs.size() && pairs[j] == pairs[i]) ++j;
      const auto count = static_cast<double>(j - i);
      const auto lo = std::lower_bound(ngrams_all.begin(), ngrams_all.end(), pairs[i].first);
      const auto hi = std::upper_bound(lo, ngrams_all.end(), pairs[i].first);
      const auto n_gram = static_cast<double>(hi - lo);
      const double strength = count / n_gram;
      const double prior = static_cast<double>(class_sentences[static_cast<std::size_t>(pairs[i].second)]) / n_total;
      if (count >= static_cast<double>(options.min_lexicon_count) && strength >= options.min_lexicon_precision &&
          strength >= options.min_lexicon_lift * prior)
        p.lexicon_.push_back({pairs[i].first, pairs[i].second, static_cast<float>(strength)});
      i = j;
    }
    std::sort(p.lexicon_.begin(), p.lexicon_.end());
    // Round strengths as the file does.
    for (auto& e : p.lexicon_) {
      char buf[32];
      const auto res = std::to_chars(buf, buf + sizeof buf, e.strength, std::chars_format::general, 3);
      std::from_chars(buf, res.ptr, e.strength);
    }
  }
  p.build_class_index();
  std::vector<std::vector<detail::candidate>> cands(data.size());
  {
    parser_workspace ws;
    for (std::size_t i = 0; i < data.size(); ++i) {
      ws.key = film_instruction_key(data[i].text);
      detail::split_words(ws.key, ws.words);
      detail::stem_words(ws.words, ws.stem_text, ws.stems);
      detail::find_candidates(ws.stems, p.lexicon_, cands[i]);
    }
  }
  const std::size_t n_cand_w = p.candidate_fields.size() * task_type_count * detail::candidate_feature_count;
  p.candidate_w_.assign(n_cand_w, 0.0f);
  std::vector<float> cand_g2(n_cand_w, 0.0f);

  // Gold class index per example and field.
  std::vector<std::array<std::uint32_t, parser_field_count>> gold(data.size());
  for (std::size_t i = 0; i < data.size(); ++i)
    for (std::size_t f = 0; f < parser_field_count; ++f) {
      const auto& L = p.labels_[f];
      const label v = detail::field_value(data[i].gold, static_cast<parser_field>(f));
      gold[i][f] = static_cast<std::uint32_t>(std::find(L.begin(), L.end(), v) - L.begin());
    }

  // Valid tuples and the tuple prior, counted from the gold tuples (used by the joint loss too).
  p.build_tuples();
  p.prior_ = {options.tuple_prior_weight, options.tuple_prior_smoothing, options.tuple_prior_pmi};
  p.tuple_count_.assign(p.valid_tuple_count(), 0);
  for (std::size_t i = 0; i < data.size(); ++i) {
    std::array<std::uint8_t, parser_field_count> idx{};
    for (std::size_t f = 0; f < parser_field_count; ++f) idx[f] = static_cast<std::uint8_t>(gold[i][f]);
    const std::size_t ti = p.find_tuple(idx);
    if (ti < p.valid_tuple_count()) ++p.tuple_count_[ti];
  }
  p.build_tuple_bonus();

  // The fields' logistic regressions, AdaGrad, shared shuffled order. Loss per sentence: the sum of
  // the fields' log-losses (the argument fields scored in the gold type's block) plus joint_weight ×
  // the log-loss of the gold tuple under the decoder's distribution over all valid tuples
  // (score = Σ_f log p_f(y_f | type block) + prior term), whose gradient is the difference of the
  // tuples' marginals and the fields' own probabilities.
  std::vector<float> w(n_features * n_classes, 0.0f), g2(n_features * n_classes, 0.0f);
  std::vector<std::size_t> order(data.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  rng gen(options.seed);
  const auto lr = static_cast<float>(options.learning_rate);
  const auto l2 = static_cast<float>(options.l2);
  const auto beta = static_cast<float>(options.joint_weight);
  const bool joint = options.joint_weight > 0;
  const std::size_t g = n_classes, n_types = p.labels_[0].size();
  std::vector<float> base(g), lp(g * n_types), pr(g * n_types), marg(g * n_types), grad_field(g), grad(g), tuple_score;
  std::vector<double> type_prob(n_types);
  // Block t: base scores + type-t candidate scores, then per-field log-softmax (lp) and softmax (pr).
  const auto fill_block = [&](std::size_t ex, std::size_t t) {
    float* l = lp.data() + t * g;
    std::copy(base.begin(), base.end(), l);
    p.add_candidate_scores(cands[ex], static_cast<std::size_t>(p.labels_[0][t]), l);
    for (std::size_t f = 0; f < parser_field_count; ++f) statistical_parser::log_softmax(l + p.offset_[f], p.offset_[f + 1] - p.offset_[f]);
    for (std::size_t k = 0; k < g; ++k) pr[t * g + k] = std::exp(l[k]);
  };
  const auto adagrad = [&](float& wi, float& gi, float grad0) {
    const float gr = grad0 + l2 * wi;
    gi += gr * gr;
    wi -= lr * gr / std::sqrt(gi + 1e-8f);
  };
  for (int epoch = 0; epoch < options.epochs; ++epoch) {
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[uniform_index(gen, i)]);
    for (const std::size_t ex : order) {
      const std::size_t gt = gold[ex][0];
      for (std::size_t f = 0; f < parser_field_count; ++f) {
        const auto& fx = f == 0 ? feats[ex] : arg_feats[ex];
        for (std::size_t k = p.offset_[f]; k < p.offset_[f + 1]; ++k) {
          float s = 0;
          for (const auto j : fx) s += w[j * n_classes + k];
          base[k] = s;
        }
      }
      for (std::size_t t = 0; t < n_types; ++t)
        if (joint || t == gt) fill_block(ex, t);
      for (std::size_t f = 0; f < parser_field_count; ++f)
        for (std::size_t k = p.offset_[f]; k < p.offset_[f + 1]; ++k)
          grad_field[k] = pr[gt * g + k] - (k == p.offset_[f] + gold[ex][f] ? 1.0f : 0.0f);
      grad = grad_field;
      if (joint) {
        // Distribution over the valid tuples and its marginals per (type block, label).
        const std::size_t n = p.valid_tuple_count();
        tuple_score.resize(n);
        float best = -std::numeric_limits<float>::infinity();
        for (std::size_t i = 0; i < n; ++i) {
          const float* l = lp.data() + p.tuples_[0][i] * g;
          float v = p.tuple_bonus_[i];
          for (std::size_t f = 0; f < parser_field_count; ++f) v += l[p.offset_[f] + p.tuples_[f][i]];
          tuple_score[i] = v;
          best = std::max(best, v);
        }
        double z = 0;
        for (std::size_t i = 0; i < n; ++i) z += std::exp(static_cast<double>(tuple_score[i] - best));
        std::fill(marg.begin(), marg.end(), 0.0f);
        std::fill(type_prob.begin(), type_prob.end(), 0.0);
        for (std::size_t i = 0; i < n; ++i) {
          const double q = std::exp(static_cast<double>(tuple_score[i] - best)) / z;
          if (q < 1e-7) continue;
          const std::size_t t = p.tuples_[0][i];
          type_prob[t] += q;
          for (std::size_t f = 0; f < parser_field_count; ++f) marg[t * g + p.offset_[f] + p.tuples_[f][i]] += static_cast<float>(q);
        }
        for (std::size_t t = 0; t < n_types; ++t)
          for (std::size_t k = 0; k < g; ++k) marg[t * g + k] -= static_cast<float>(type_prob[t]) * pr[t * g + k];
        for (std::size_t k = 0; k < g; ++k) {
          float s = grad_field[k];
          for (std::size_t t = 0; t < n_types; ++t) s += marg[t * g + k];
          grad[k] += beta * s;
        }
      }
      for (std::size_t f = 0; f < parser_field_count; ++f) {
        const auto& fx = f == 0 ? feats[ex] : arg_feats[ex];
        for (std::size_t k = p.offset_[f]; k < p.offset_[f + 1]; ++k)
          for (const auto j : fx) adagrad(w[j * n_classes + k], g2[j * n_classes + k], grad[k]);
      }
      for (std::size_t t = 0; t < n_types; ++t) {
        if (!joint && t != gt) continue;
        for (std::size_t slot = 0; slot < p.candidate_fields.size(); ++slot) {
          const std::size_t f = p.candidate_fields[slot];
          const std::size_t wbase = p.candidate_weight_index(slot, static_cast<std::size_t>(p.labels_[0][t]));
          for (const auto& cd : cands[ex]) {
            const int ci = p.class_index_[f][static_cast<std::size_t>(cd.cls)];
            if (ci < 0) continue;
            const std::size_t k = p.offset_[f] + static_cast<std::size_t>(ci);
            const float own = t == gt ? grad_field[k] : 0.0f;
            const float grad0 = own + (joint ? beta * (marg[t * g + k] + own) : 0.0f);
            for (std::size_t q = 0; q < cd.feature_count; ++q) {
              const std::size_t idx = wbase + cd.features[q];
              adagrad(p.candidate_w_[idx], cand_g2[idx], grad0);
            }
          }
        }
      }
    }
  }

  // Per feature and field: subtract the median (softmax is invariant to it), drop tiny weights.
  p.feature_hash_.clear();
  p.row_begin_.assign(1, 0);
  std::vector<float> tmp;
  const auto thr = static_cast<float>(options.prune_threshold);
  for (std::size_t j = 0; j < n_features; ++j) {
    const std::size_t before = p.entry_class_.size();
    for (std::size_t f = 0; f < parser_field_count; ++f) {
      const std::size_t off = p.offset_[f], k = p.offset_[f + 1] - off;
      const float* row = &w[j * n_classes + off];
      tmp.assign(row, row + k);
      std::nth_element(tmp.begin(), tmp.begin() + static_cast<std::ptrdiff_t>(k / 2), tmp.end());
      const float med = tmp[k / 2];
      for (std::size_t c = 0; c < k; ++c) {
        const float v = row[c] - med;
        if (std::fabs(v) >= thr) {
          p.entry_class_.push_back(static_cast<std::uint16_t>(off + c));
          // Quantised as in the file, so that a trained and a reloaded parser give identical results.
          p.entry_weight_.push_back(detail::dequantize_weight(detail::quantize_weight(v)));
        }
      }
    }
    if (p.entry_class_.size() == before) continue;
    p.feature_hash_.push_back(kept[j]);
    p.row_begin_.push_back(static_cast<std::uint32_t>(p.entry_class_.size()));
  }
  for (auto& v : p.candidate_w_) v = detail::dequantize_weight(detail::quantize_weight(v));
  return p;
}

/// Trains the step model of statistical_parser::set_step_model(): train_parser() on the step
/// instructions (labelled_goal::steps) of `data` joined by spaces, with the goals' gold labels;
/// goals without steps are skipped. Deterministic for a seed.
/// @throws std::invalid_argument when no goal has steps, or as train_parser().
inline statistical_parser train_step_parser(std::span<const labelled_goal> data, const parser_training_options& options = {}) {
  std::vector<labelled_goal> joined;
  for (const auto& g : data) {
    if (g.steps.empty()) continue;
    labelled_goal j{{}, g.gold, g.task};
    detail::join_steps(g.steps, j.text);
    joined.push_back(std::move(j));
  }
  detail::require(!joined.empty(), "film::train_step_parser(): none of the ", data.size(),
                  " goals has steps, expected labelled_goal::steps (ALFRED high_descs)");
  return train_parser(joined, options);
}

/// A copyable handle on one loaded statistical_parser that many agents share read-only (one per
/// episode thread, e.g. film_eval's): each call parses with its own workspace, so copies may be
/// used concurrently. A film::StepAwareInstructionParser and film::NBestInstructionParser.
class shared_statistical_parser {
 public:
  /// @throws std::invalid_argument when `model` is null or empty.
  explicit shared_statistical_parser(std::shared_ptr<const statistical_parser> model) : model_(std::move(model)) {
    detail::require(model_ != nullptr && !model_->empty(),
                    "film::shared_statistical_parser: model is ", model_ ? "an empty parser" : "null",
                    ", expected a loaded statistical_parser");
  }
  /// statistical_parser::parse(goal, ws) with a fresh workspace.
  [[nodiscard]] parsed_instruction parse(std::string_view goal) const {
    parser_workspace ws;
    return model_->parse(goal, ws);
  }
  /// statistical_parser::parse(goal, steps, ws) with a fresh workspace.
  [[nodiscard]] parsed_instruction parse(std::string_view goal, std::span<const std::string> steps) const {
    parser_workspace ws;
    return model_->parse(goal, steps, ws);
  }
  /// statistical_parser::parse_n_best(goal, steps, k, ws) with a fresh workspace.
  [[nodiscard]] std::vector<parsed_instruction> parse_n_best(std::string_view goal, std::span<const std::string> steps,
                                                             std::size_t k) const {
    parser_workspace ws;
    return model_->parse_n_best(goal, steps, k, ws);
  }
  /// The shared model.
  [[nodiscard]] const statistical_parser& model() const noexcept { return *model_; }

 private:
  std::shared_ptr<const statistical_parser> model_;
};

FILM_END_NAMESPACE
