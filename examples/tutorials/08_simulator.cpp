// Tutorial 08 — the embedded simulator film::sim: generate a procedural episode, render and step it,
// then replay the generator's oracle plan and check ALFRED's goal conditions (FILM_SPEC §6.4-6.5).
// docs/tutorials/08_simulator.md shows the output.
//
//   film_tutorial_08_simulator [first_frame.png]
#include <film/io/png.hpp>
#include <film/sim/generator.hpp>
#include <film/sim/simulator.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  // 1. Everything is a function of the seed; options fix the task type, room type or size.
  film::sim::generator_options opt;
  opt.task = film::task_type::pick_and_place_simple;
  opt.size = film::sim::room_size::small;
  const film::sim::generated_episode ep = film::sim::generate_episode(42, opt);
  std::printf("%s %s, %zu objects: \"%s\" (expert plan %zu actions)\n",
              std::string(film::sim::to_string(ep.size)).c_str(), std::string(film::sim::to_string(ep.room)).c_str(),
              ep.start.objects.size(), ep.start.goal.sentence.c_str(), ep.start.goal.expert_length);

  // 2. The simulator is a film::Environment: reset() and step(action) return observations
  //    (RGB, depth in metres, ground-truth instances) with ALFRED's success flag and error text.
  film::sim::simulator env(ep.start);
  const film::observation first = env.reset();
  const char* png = argc > 1 ? argv[1] : "08_first_frame.png";
  film::write_png(png, first.rgb_image());
  std::printf("frame %zu x %zu px written to %s; centre depth %.2f m\n", first.width_px, first.height_px, png,
              first.depth_image()(first.height_px / 2, first.width_px / 2));
  for (const film::action& a : {film::action::rotate_left(), film::action::move_ahead(), film::action::look_down(30)}) {
    const film::step_result r = env.step(a);
    std::printf("  %-14s success %d %s\n", a.label().c_str(), r.success, r.error.c_str());
  }
  // An interaction needs a mask of the target (the agent attaches it); a blank mask fails like THOR:
  std::vector<std::uint8_t> none(first.width_px * first.height_px, 0);
  const film::step_result miss = env.step(film::action::interact(
      film::action_kind::pickup_object, film::make_view(static_cast<const std::uint8_t*>(none.data()), first.height_px, first.width_px)));
  std::printf("  PickupObject with an empty mask: success %d \"%s\"\n", miss.success, miss.error.c_str());

  // 3. Replay the oracle's plan from the start (interactions by objectId) and test the goal.
  (void)env.reset();
  std::size_t failed = 0;
  for (const film::sim::expert_step& s : ep.expert) {
    const std::string& id = s.kind == film::action_kind::put_object ? s.receptacle_id : s.object_id;
    failed += env.execute(s.kind, id).success ? 0 : 1;
  }
  const film::sim::goal_status g = env.goals();
  std::printf("oracle replay: %zu actions, %zu failed; goal conditions %zu/%zu, success %d\n", ep.expert.size(), failed,
              g.satisfied, g.total, g.success());
  return g.success() ? 0 : 1;
}
