/// @file
/// Accuracy of an InstructionParser on labelled goals: type accuracy, per-field accuracy,
/// all-fields-correct and the confusion table of task types (the figures FILM reports for its BERT
/// parser, FILM_SPEC §4.2).
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <film/concepts/instruction_parser.hpp>
#include <film/config.hpp>
#include <film/core/errors.hpp>
#include <film/core/task.hpp>
#include <film/language/parser.hpp>
#include <film/language/templates.hpp>

FILM_BEGIN_NAMESPACE

/// Counts of one evaluation (see evaluate_parser()).
struct parser_evaluation {
  std::size_t sentences = 0;                                 ///< number of goals evaluated
  std::array<std::size_t, parser_field_count> correct{};     ///< per field (parser_field order)
  std::size_t all_five_correct = 0;    ///< type, object, parent, mrecep, sliced all right (FILM's measure)
  std::size_t all_six_correct = 0;     ///< the five and toggle_target
  std::size_t invalid = 0;             ///< predictions that check_instruction() rejects
  std::array<std::array<std::size_t, task_type_count>, task_type_count> confusion{};  ///< [gold][predicted]

  /// Fraction of sentences with field `f` right (0 when empty).
  [[nodiscard]] double accuracy(parser_field f) const noexcept {
    return sentences ? static_cast<double>(correct[static_cast<std::size_t>(f)]) / static_cast<double>(sentences) : 0.0;
  }
  /// Fraction with all five of FILM's fields right.
  [[nodiscard]] double all_fields_accuracy() const noexcept {
    return sentences ? static_cast<double>(all_five_correct) / static_cast<double>(sentences) : 0.0;
  }
};

/// The prediction's fields compared with the gold ones; parent aliases (Sink → SinkBasin) applied to
/// both, toggle compared as given.
[[nodiscard]] inline std::array<bool, parser_field_count> compare_fields(const parsed_instruction& predicted,
                                                                        const parsed_instruction& gold) noexcept {
  std::array<bool, parser_field_count> ok{};
  for (std::size_t f = 0; f < parser_field_count; ++f) {
    const auto field = static_cast<parser_field>(f);
    ok[f] = detail::field_value(predicted, field) == detail::field_value(gold, field);
  }
  return ok;
}

/// True when `ok` (compare_fields()) has FILM's five fields right: type, object, parent, mrecep,
/// sliced (toggle_target aside, as FILM scores its parser).
[[nodiscard]] constexpr bool five_fields_correct(const std::array<bool, parser_field_count>& ok) noexcept {
  for (const parser_field f :
       {parser_field::type, parser_field::object, parser_field::parent, parser_field::mrecep, parser_field::sliced})
    if (!ok[static_cast<std::size_t>(f)]) return false;
  return true;
}

namespace detail {
// Adds one prediction to the counts.
inline void tally(parser_evaluation& ev, const parsed_instruction& p, const labelled_goal& g) {
  const auto ok = compare_fields(p, g.gold);
  ++ev.sentences;
  for (std::size_t f = 0; f < parser_field_count; ++f) ev.correct[f] += ok[f] ? 1 : 0;
  const bool five = five_fields_correct(ok);
  ev.all_five_correct += five ? 1 : 0;
  ev.all_six_correct += five && ok[static_cast<std::size_t>(parser_field::toggle)] ? 1 : 0;
  ev.invalid += is_valid(p) ? 0 : 1;
  ++ev.confusion[static_cast<std::size_t>(g.gold.type)][static_cast<std::size_t>(p.type)];
}
}  // namespace detail

/// Evaluates `parser` on `goals` (calls parser.parse(text) once per goal).
template <InstructionParser Parser>
[[nodiscard]] parser_evaluation evaluate_parser(Parser& parser, std::span<const labelled_goal> goals) {
  parser_evaluation ev;
  for (const auto& g : goals) detail::tally(ev, parser.parse(g.text), g);
  return ev;
}

/// Where the gold tuple (FILM's five fields: type, object, parent, mrecep, sliced) falls among a
/// parser's ranked readings (see evaluate_n_best()).
struct n_best_evaluation {
  std::size_t sentences = 0;           ///< number of goals evaluated
  std::vector<std::size_t> gold_at;    ///< gold_at[r]: goals whose gold is the (r + 1)-th reading, r < k
  /// Fraction of goals whose gold is among the first `n` readings (0 when empty; n > k counts k).
  [[nodiscard]] double recall(std::size_t n) const noexcept {
    std::size_t hits = 0;
    for (std::size_t r = 0; r < n && r < gold_at.size(); ++r) hits += gold_at[r];
    return sentences ? static_cast<double>(hits) / static_cast<double>(sentences) : 0.0;
  }
};

/// Ranks of the gold tuples among the first `k` readings of an n-best parser
/// (`parser.parse_n_best(text, steps, k)`, with each goal's steps when `with_steps`, else none), for
/// callers that use the alternatives (agent_config::reparse_alternatives). recall(1) equals
/// all_fields_accuracy() of the same parse. @throws std::invalid_argument when k is 0.
template <NBestInstructionParser Parser>
[[nodiscard]] n_best_evaluation evaluate_n_best(Parser& parser, std::span<const labelled_goal> goals, std::size_t k,
                                                bool with_steps) {
  detail::require(k > 0, "film::evaluate_n_best(): k must be > 0");
  n_best_evaluation ev;
  ev.gold_at.assign(k, 0);
  const std::vector<std::string> no_steps;
  for (const auto& g : goals) {
    ++ev.sentences;
    const std::vector<parsed_instruction> ranked =
        parser.parse_n_best(g.text, with_steps ? std::span<const std::string>(g.steps) : std::span<const std::string>(no_steps), k);
    for (std::size_t r = 0; r < ranked.size() && r < k; ++r) {
      if (five_fields_correct(compare_fields(ranked[r], g.gold))) {
        ++ev.gold_at[r];
        break;
      }
    }
  }
  return ev;
}

/// Evaluates the goal + steps parse (statistical_parser::parse(text, steps, ws)) on `goals`; goals
/// without steps get the goal-only parse.
[[nodiscard]] inline parser_evaluation evaluate_parser_with_steps(const statistical_parser& parser,
                                                                  std::span<const labelled_goal> goals) {
  parser_evaluation ev;
  parser_workspace ws;
  for (const auto& g : goals) detail::tally(ev, parser.parse(g.text, g.steps, ws), g);
  return ev;
}

FILM_END_NAMESPACE
