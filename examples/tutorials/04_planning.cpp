// Tutorial 04 — planning: FILM's navigator (traversability, fast marching, short-term goal, action;
// FILM_SPEC §2) drives a point agent across a known room with a dividing wall to a goal behind it.
// docs/tutorials/04_planning.md shows the output.
#include <film/planning.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

int main() {
  // 1. A 240 x 240 obstacle plane (5 cm cells, values in [0, 1]): a 4 x 3 m room around the map
  //    centre, split by a wall at column 130 with a 70 cm opening at rows 136-149.
  const film::grid_geometry grid;
  const std::size_t R = grid.rows(), C = grid.cols();
  std::vector<float> obstacle(R * C, 0.0f);
  const auto wall = [&](std::size_t r0, std::size_t r1, std::size_t c0, std::size_t c1) {
    for (std::size_t r = r0; r <= r1; ++r)
      for (std::size_t c = c0; c <= c1; ++c) obstacle[r * C + c] = 1.0f;
  };
  wall(90, 90, 90, 170), wall(150, 150, 90, 170), wall(90, 150, 90, 90), wall(90, 150, 170, 170);
  wall(90, 135, 130, 131);
  // 2. The goal: a 3 x 3 region behind the wall (e.g. a Fridge found on the map), as a mask.
  std::vector<std::uint8_t> goal(R * C, 0);
  for (std::size_t r = 99; r <= 101; ++r)
    for (std::size_t c = 154; c <= 156; ++c) goal[r * C + c] = 1;

  // 3. The navigator with FILM's defaults; one next_action() per decision.
  film::navigator<> nav(R, C);
  nav.reset();
  film::pose2 pose = grid.start_pose();  // cell (120, 120), facing +x
  std::string actions;
  for (int step = 0; step < 100; ++step) {
    const film::nav_decision d =
        nav.next_action(film::make_view(static_cast<const float*>(obstacle.data()), R, C), pose,
                        film::make_view(static_cast<const std::uint8_t*>(goal.data()), R, C), /*found=*/true);
    if (d.action == film::action_kind::stop) {
      const film::cell at = grid.to_cell(pose);
      std::printf("%s\nreached after %d decisions at cell (%d, %d), %.1f cells from the goal region\n",
                  actions.c_str(), step, at.row, at.col, d.goal_distance_cells);
      return 0;
    }
    // 4. The "simulator": turns by 90 degrees, moves 25 cm unless the destination is an obstacle.
    actions += d.action == film::action_kind::move_ahead ? 'F' : d.action == film::action_kind::rotate_left ? 'L' : 'R';
    if (d.action == film::action_kind::rotate_left) pose = film::apply_odometry(pose, 0, 0, 90);
    if (d.action == film::action_kind::rotate_right) pose = film::apply_odometry(pose, 0, 0, -90);
    if (d.action == film::action_kind::move_ahead) {
      const film::pose2 next = film::apply_odometry(pose, 0.25, 0, 0);
      const film::cell c = grid.to_cell(next);
      if (obstacle[static_cast<std::size_t>(c.row) * C + static_cast<std::size_t>(c.col)] < 0.5f) pose = next;
    }
  }
  std::printf("%s\nnot reached in 100 decisions\n", actions.c_str());
  return 1;
}
