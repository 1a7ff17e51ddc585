/// @file
/// The InstructionParser backend concept (called once per episode).
#pragma once

#include <concepts>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <film/config.hpp>
#include <film/core/task.hpp>

FILM_BEGIN_NAMESPACE

namespace detail {
/// `p.parse(goal)` → film::parsed_instruction.
template <class T>
concept has_parse = requires(T& p, std::string_view goal) {
  { p.parse(goal) } -> std::same_as<parsed_instruction>;
};
/// `p.parse(goal, steps)` → film::parsed_instruction.
template <class T>
concept has_parse_with_steps = requires(T& p, std::string_view goal, std::span<const std::string> steps) {
  { p.parse(goal, steps) } -> std::same_as<parsed_instruction>;
};
/// `p.parse_n_best(goal, steps, k)` → std::vector<film::parsed_instruction>.
template <class T>
concept has_parse_n_best = requires(T& p, std::string_view goal, std::span<const std::string> steps, std::size_t k) {
  { p.parse_n_best(goal, steps, k) } -> std::same_as<std::vector<parsed_instruction>>;
};
}  // namespace detail

/// An instruction parser: `film::parsed_instruction parse(std::string_view goal_text)`.
/// Contract: returns a task type with its arguments as ids of the ALFRED vocabulary (`no_class` for
/// absent arguments) and a confidence in [0, 1]; never throws for unusual text (empty, unknown words,
/// non-ASCII): it returns a low-confidence parse instead. Called once per episode.
template <class T>
concept InstructionParser = detail::has_parse<T>;

/// An InstructionParser that also reads ALFRED's step-by-step instructions (`high_descs`, FILM's
/// "appended" setting, FILM_SPEC §4.2): `parsed_instruction parse(std::string_view goal,
/// std::span<const std::string> steps)`. Contract as InstructionParser; with empty `steps` it must
/// return what `parse(goal)` returns.
template <class T>
concept StepAwareInstructionParser = InstructionParser<T> && detail::has_parse_with_steps<T>;

/// An InstructionParser that also ranks its alternatives: `std::vector<parsed_instruction>
/// parse_n_best(std::string_view goal, std::span<const std::string> steps, std::size_t k)` returns
/// at most `k` (k ≥ 1) parses, most probable first, the first one equal to what
/// parse_instruction(p, goal, steps) returns, each with its probability as `confidence`. An agent
/// that weighs the parse against what it sees (agent_config::reparse_alternatives) needs it.
template <class T>
concept NBestInstructionParser = InstructionParser<T> && detail::has_parse_n_best<T>;

/// Parses an episode's instructions with `p`: goal and steps when `p` reads steps and `steps` is not
/// empty, else the goal alone (a goal-only parser simply ignores the steps).
/// @param goal the goal sentence, @param steps the step-by-step instructions (may be empty).
template <InstructionParser P>
[[nodiscard]] parsed_instruction parse_instruction(P& p, std::string_view goal, std::span<const std::string> steps) {
  if constexpr (StepAwareInstructionParser<P>) {
    if (!steps.empty()) return p.parse(goal, steps);
  }
  return p.parse(goal);
}

FILM_END_NAMESPACE
