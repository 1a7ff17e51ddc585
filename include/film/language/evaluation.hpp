/// @file
/// Accuracy of an InstructionParser on labelled goals: type accuracy, per-field accuracy,
/// all-fields-correct and the confusion table of task types (the figures FILM reports for its BERT
/// parser, FILM_SPEC §4.2).
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include <film/concepts/instruction_parser.hpp>
#include <film/config.hpp>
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

namespace detail {
// Adds one prediction to the counts.
inline void tally(parser_evaluation& ev, const parsed_instruction& p, const labelled_goal& g) {
  const auto ok = compare_fields(p, g.gold);
  ++ev.sentences;
  for (std::size_t f = 0; f < parser_field_count; ++f) ev.correct[f] += ok[f] ? 1 : 0;
  const bool five = ok[0] && ok[1] && ok[2] && ok[3] && ok[5];
  ev.all_five_correct += five ? 1 : 0;
  ev.all_six_correct += five && ok[4] ? 1 : 0;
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
