// Tutorial 09 — a custom backend: a user-written Segmenter (a detector that misses everything
// farther than 1 m, standing in for your network) is checked at compile time with
// film::check_segmenter, at run time with film::testing::check_segmenter_conformance, and plugged
// into the agent next to stock backends. docs/tutorials/09_custom_backend.md shows the output and
// the compile-time message of a backend with a wrong signature.
#include <film/agent/agent.hpp>
#include <film/agent/episode.hpp>
#include <film/concepts/check.hpp>
#include <film/perception/ground_truth.hpp>
#include <film/search/policies.hpp>
#include <film/sim/generator.hpp>
#include <film/testing/archetypes.hpp>
#include <film/testing/conformance.hpp>

#include <cmath>
#include <cstdio>
#include <string>

// 1. The backend: any type with `void segment(const film::observation&, film::segmentation_out)`.
//    out.labels(r, c) = class id or -1; out.instances(r, c) = instance index or -1 (H x W each).
struct near_sighted_segmenter {
  double max_depth_m = 1.0;
  void segment(const film::observation& obs, film::segmentation_out out) const {
    film::ground_truth_perception{}.segment(obs, out);  // a real model would read obs.rgb_image()
    const film::const_depth_view depth = obs.depth_image();
    for (std::size_t r = 0; r < out.labels.shape[0]; ++r)
      for (std::size_t c = 0; c < out.labels.shape[1]; ++c)
        // Far (or NaN) pixels are missed. The simulator also gives walls and floor instance ids without
        // a class; the Segmenter contract wants unlabelled pixels to have no instance either.
        if (!(depth(r, c) <= max_depth_m) || out.labels(r, c) < 0) out.labels(r, c) = out.instances(r, c) = -1;
  }
};
// 2. Compile-time check: a missing or mistyped member fails here with the signature to write.
static_assert(film::check_segmenter<near_sighted_segmenter>());

// A faulty backend for contrast: it invents class id 500 and gives instances no label.
struct faulty_segmenter {
  void segment(const film::observation&, film::segmentation_out out) const {
    for (std::size_t r = 0; r < out.labels.shape[0]; ++r)
      for (std::size_t c = 0; c < out.labels.shape[1]; ++c) {
        out.labels(r, c) = c < 10 ? 500 : -1;
        out.instances(r, c) = c >= 290 ? 0 : -1;
      }
  }
};

int main() {
  const auto ep = film::sim::generate_episode(3);
  film::sim::simulator env(ep.start);
  const film::observation obs = env.reset();

  // 3. Run-time conformance on a real frame: an empty list means no contract violation found.
  near_sighted_segmenter mine;
  faulty_segmenter faulty;
  for (const std::string& v : film::testing::check_segmenter_conformance(mine, obs))
    std::printf("near_sighted_segmenter: %s\n", v.c_str());
  for (const std::string& v : film::testing::check_segmenter_conformance(faulty, obs))
    std::printf("faulty_segmenter: %s\n", v.c_str());

  // 4. Plug it in: depth, segmentation, parser, search policy, configuration. Backends are held by
  //    value; nothing is virtual. With ground-truth language the parser slot is never called.
  for (const double range : {1.0, 100.0}) {
    film::agent agent(film::ground_truth_perception{}, near_sighted_segmenter{range},
                      film::testing::instruction_parser_archetype{}, film::receptacle_prior_search<8>{},
                      film::presets::film_sim());
    const film::episode_result r = film::evaluate_sim_episode(ep.start, agent, 3);
    std::printf("range %5.1f m: \"%s\"\n  -> %s in %u steps, goal conditions %u/%u (%s)\n", range,
                ep.start.goal.sentence.c_str(), r.success ? "success" : "failure", r.steps, r.satisfied, r.total,
                r.details.c_str());
  }
  return 0;
}
