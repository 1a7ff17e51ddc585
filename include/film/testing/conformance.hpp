/// @file
/// Run-time contract checks for backend authors: run your backend on sample data and get the list
/// of contract violations (shape preserved, units in range, NaN policy, probabilities sum to 1).
/// Framework-agnostic: returns strings, so any test framework (or none) can report them.
///
/// @code
/// film::observation obs = my_sample_frame();
/// const auto problems = film::testing::check_depth_conformance(my_net, obs);
/// for (const auto& p : problems) std::puts(p.c_str());
/// @endcode
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <film/concepts/check.hpp>
#include <film/config.hpp>
#include <film/core/errors.hpp>
#include <film/core/observation.hpp>
#include <film/core/vocabulary.hpp>

FILM_BEGIN_NAMESPACE

namespace testing {

/// A list of human-readable contract violations; empty means the backend conformed on this input.
using violations = std::vector<std::string>;

/// Runs `backend.estimate_depth(obs, out)` on an (H, W) buffer pre-filled with a sentinel and checks
/// that every pixel was written, and that values are NaN or finite and ≥ 0 metres, and at most
/// `max_depth_m` (default 100 m, generous for indoor scenes).
template <DepthEstimator D>
[[nodiscard]] violations check_depth_conformance(D& backend, const observation& obs, double max_depth_m = 100.0) {
  violations v;
  const std::size_t h = obs.height_px, w = obs.width_px;
  constexpr float sentinel = -12345.0f;
  std::vector<float> buf(h * w, sentinel);
  backend.estimate_depth(obs, make_view(buf.data(), h, w));
  std::size_t untouched = 0, negative = 0, infinite = 0, too_far = 0;
  for (float d : buf) {
    if (d == sentinel) ++untouched;
    else if (std::isnan(d)) continue;
    else if (std::isinf(d)) ++infinite;
    else if (d < 0.0f) ++negative;
    else if (d > max_depth_m) ++too_far;
  }
  if (untouched) v.push_back(detail::concat("depth: ", untouched, " of ", h * w, " pixels were not written"));
  if (infinite) v.push_back(detail::concat("depth: ", infinite, " pixels are ±inf (use NaN for unknown)"));
  if (negative) v.push_back(detail::concat("depth: ", negative, " pixels are negative (depth is in metres, >= 0)"));
  if (too_far) v.push_back(detail::concat("depth: ", too_far, " pixels exceed ", max_depth_m, " m (metres, not mm?)"));
  return v;
}

/// Runs `backend.segment(obs, out)` and checks that every pixel of both images was written, labels
/// are −1 or ids of `vocab`, instance ids are ≥ −1, and every pixel with an instance has a label and
/// each instance has a single label.
template <Segmenter S>
[[nodiscard]] violations check_segmenter_conformance(S& backend, const observation& obs,
                                                     const vocabulary& vocab = vocabulary{}) {
  violations v;
  const std::size_t h = obs.height_px, w = obs.width_px;
  constexpr std::int32_t sentinel = std::numeric_limits<std::int32_t>::min();
  std::vector<std::int32_t> labels(h * w, sentinel), instances(h * w, sentinel);
  backend.segment(obs, segmentation_out{make_view(labels.data(), h, w), make_view(instances.data(), h, w)});
  std::size_t untouched = 0, bad_label = 0, bad_instance = 0, unlabelled_instance = 0, mixed = 0;
  std::vector<std::int32_t> label_of_instance;
  for (std::size_t i = 0; i < h * w; ++i) {
    const auto l = labels[i], k = instances[i];
    if (l == sentinel || k == sentinel) {
      ++untouched;
      continue;
    }
    if (l < -1 || (l >= 0 && static_cast<std::size_t>(l) >= vocab.size())) ++bad_label;
    if (k < -1) ++bad_instance;
    if (k >= 0) {
      if (l < 0) ++unlabelled_instance;
      const auto ki = static_cast<std::size_t>(k);
      if (ki >= label_of_instance.size()) label_of_instance.resize(ki + 1, sentinel);
      if (label_of_instance[ki] == sentinel) label_of_instance[ki] = l;
      else if (label_of_instance[ki] != l) ++mixed;
    }
  }
  if (untouched) v.push_back(detail::concat("segment: ", untouched, " of ", h * w, " pixels were not written"));
  if (bad_label) v.push_back(detail::concat("segment: ", bad_label, " labels are neither -1 nor a class id < ", vocab.size()));
  if (bad_instance) v.push_back(detail::concat("segment: ", bad_instance, " instance ids are < -1"));
  if (unlabelled_instance) v.push_back(detail::concat("segment: ", unlabelled_instance, " pixels have an instance but no label"));
  if (mixed) v.push_back(detail::concat("segment: ", mixed, " pixels give their instance a second label"));
  return v;
}

/// Runs `parser.parse(text)` on each sentence (the defaults include the empty string, unknown words and
/// non-ASCII text) and checks it does not throw, returns a confidence in [0, 1], and ids that are
/// `no_class` or in the vocabulary.
template <InstructionParser P>
[[nodiscard]] violations check_parser_conformance(P& parser, const std::vector<std::string>& sentences = {
    "", "put a heated apple on the counter", "zzqx florp", "mets la pomme chaude sur le comptoir \xc3\xa9\xe2\x82\xac",
    "\xff\xfe broken utf-8", "   "}) {
  violations v;
  const auto check = [&v](const std::string& s, const parsed_instruction& p) {
    if (!(p.confidence >= 0.0 && p.confidence <= 1.0))
      v.push_back(detail::concat("parse('", s, "'): confidence ", p.confidence, " is not in [0, 1]"));
    for (class_id c : {p.object_target, p.parent_target, p.mrecep_target, p.toggle_target})
      if (c != no_class && (c < 0 || static_cast<std::size_t>(c) >= alfred_class_count))
        v.push_back(detail::concat("parse('", s, "'): class id ", c, " is not an ALFRED class"));
  };
  for (const auto& s : sentences) {
#if FILM_HAS_EXCEPTIONS
    try {
      check(s, parser.parse(s));
    } catch (const std::exception& e) {
      v.push_back(detail::concat("parse('", s, "') threw: ", e.what()));
    }
#else
    check(s, parser.parse(s));  // without exceptions a throwing parser aborts instead
#endif
  }
  return v;
}

/// Runs `policy.predict_goal(in, out)` and checks every cell was written, values are finite and ≥ 0,
/// and they sum to 1 within `tolerance`.
template <SearchPolicy Q>
[[nodiscard]] violations check_search_policy_conformance(Q& policy, const search_input& in, double tolerance = 1e-4) {
  violations v;
  constexpr std::size_t n = Q::grid_size;
  std::vector<float> grid(n * n, -1.0f);
  policy.predict_goal(in, make_view(grid.data(), n, n));
  double sum = 0.0;
  std::size_t bad = 0;
  for (float p : grid) {
    if (!std::isfinite(p) || p < 0.0f) ++bad;
    else sum += p;
  }
  if (bad) v.push_back(detail::concat("predict_goal: ", bad, " of ", n * n, " cells are unwritten, negative or not finite"));
  if (std::abs(sum - 1.0) > tolerance) v.push_back(detail::concat("predict_goal: probabilities sum to ", sum, ", not 1"));
  return v;
}

/// Resets `env`, then steps it with each of `actions` and checks that observations keep their shape
/// (H·W·3 RGB bytes, and side channels of H·W when present) and that failed steps carry an error text.
template <Environment E>
[[nodiscard]] violations check_environment_conformance(E& env, const std::vector<action>& actions) {
  violations v;
  const auto check_obs = [&](const observation& o, std::string_view when) {
    const std::size_t n = o.height_px * o.width_px;
    if (n == 0) v.push_back(detail::concat(when, ": empty frame"));
    if (o.rgb.size() != n * 3) v.push_back(detail::concat(when, ": rgb has ", o.rgb.size(), " bytes, expected H*W*3 = ", n * 3));
    if (!o.depth_m.empty() && o.depth_m.size() != n) v.push_back(detail::concat(when, ": depth has ", o.depth_m.size(), " pixels, expected ", n));
    if (!o.instance_ids.empty() && o.instance_ids.size() != n)
      v.push_back(detail::concat(when, ": instance ids have ", o.instance_ids.size(), " pixels, expected ", n));
  };
  const observation first = env.reset();
  check_obs(first, "reset()");
  for (const auto& a : actions) {
    const step_result r = env.step(a);
    check_obs(r.obs, detail::concat("step(", a.label(), ")"));
    if (r.obs.height_px != first.height_px || r.obs.width_px != first.width_px)
      v.push_back(detail::concat("step(", a.label(), "): frame size changed"));
    if (!r.success && r.error.empty()) v.push_back(detail::concat("step(", a.label(), "): failed without an error text"));
  }
  return v;
}

}  // namespace testing

FILM_END_NAMESPACE
