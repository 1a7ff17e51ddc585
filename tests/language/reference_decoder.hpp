// Slow, obviously correct joint decoder: every combination of labels of every field, filtered by
// film::check_instruction(), scored with the per-field log-probabilities of the parser plus its
// tuple-prior term (with the steps' evidence for the goal + steps parse).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <film/language/parser.hpp>

namespace film::testing {

/// Every valid tuple with its score (the per-field log-probabilities plus the prior term, in
/// double), best first; `reference_decode()` is its first element.
struct scored_tuple {
  parsed_instruction x;
  double score;
};
inline std::vector<scored_tuple> reference_ranking(const statistical_parser& p, std::string_view goal,
                                                   std::span<const std::string> steps = {}) {
  parser_workspace ws;
  p.field_log_probabilities(goal, steps, ws);
  const std::size_t g = p.class_count();
  std::array<std::size_t, parser_field_count> off{};
  for (std::size_t f = 1; f < parser_field_count; ++f) off[f] = off[f - 1] + p.labels(static_cast<parser_field>(f - 1)).size();
  const auto L = [&](std::size_t f) { return p.labels(static_cast<parser_field>(f)); };
  std::vector<scored_tuple> all;
  for (std::size_t t = 0; t < L(0).size(); ++t)
    for (std::size_t o = 0; o < L(1).size(); ++o)
      for (std::size_t pa = 0; pa < L(2).size(); ++pa)
        for (std::size_t m = 0; m < L(3).size(); ++m)
          for (std::size_t tg = 0; tg < L(4).size(); ++tg)
            for (std::size_t s = 0; s < L(5).size(); ++s) {
              parsed_instruction x;
              x.type = static_cast<task_type>(L(0)[t]);
              x.object_target = L(1)[o];
              x.parent_target = L(2)[pa];
              x.mrecep_target = L(3)[m];
              x.toggle_target = L(4)[tg];
              x.object_sliced = L(5)[s] != 0;
              if (check_instruction(x) != instruction_error::ok) continue;
              const float* b = ws.scores.data() + static_cast<std::size_t>(L(0)[t]) * g;
              all.push_back({x, double(b[off[0] + t]) + b[off[1] + o] + b[off[2] + pa] + b[off[3] + m] + b[off[4] + tg] +
                                    b[off[5] + s] + double(p.tuple_prior_term(x).value())});
            }
  std::stable_sort(all.begin(), all.end(), [](const scored_tuple& a, const scored_tuple& b) { return a.score > b.score; });
  double z = 0;
  for (const auto& e : all) z += std::exp(e.score - all.front().score);
  for (auto& e : all) e.x.confidence = std::exp(e.score - all.front().score) / z;
  return all;
}

/// The best valid tuple of reference_ranking(), with its probability as confidence.
inline parsed_instruction reference_decode(const statistical_parser& p, std::string_view goal,
                                           std::span<const std::string> steps = {}) {
  return reference_ranking(p, goal, steps).front().x;
}

}  // namespace film::testing
