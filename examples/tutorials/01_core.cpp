// Tutorial 01 — core: the ALFRED vocabulary, FILM's map grid and pose convention, the camera, actions.
// docs/tutorials/01_core.md explains each step and shows this program's output.
#include <film/core.hpp>

#include <cstdio>
#include <string>

int main() {
  // 1. Vocabulary: ALFRED's 115 classes as constexpr data. Names <-> ids, properties, compatibility.
  const film::class_id mug = film::alfred_class("Mug");  // throws std::out_of_range for an unknown name
  std::printf("Mug = class %d of %zu; openable %d, heatable %d, cleanable %d\n", mug, film::alfred_class_count,
              film::is_openable(mug), film::is_heatable(mug), film::is_cleanable(mug));
  std::printf("CoffeeMachine holds a Mug: %d; Fridge holds a Sofa: %d\n",
              film::can_hold(film::alfred_class("CoffeeMachine"), mug),
              film::can_hold(film::alfred_class("Fridge"), film::alfred_class("Sofa")));
  if (const auto sliced = film::sliced_class(film::alfred_class("Apple")))
    std::printf("Apple sliced -> %s\n", std::string(film::alfred_class_name(*sliced)).c_str());

  // 2. The map grid: 240 x 240 cells of 5 cm (12 m square). Poses are metres from the corner of cell
  //    (0, 0): x grows with the column, y with the row; yaw 0 deg faces +x, positive turns left.
  const film::grid_geometry grid;
  film::pose2 p = grid.start_pose();
  std::printf("grid %zu x %zu, %.2f m cells; start pose (%.2f, %.2f, %.0f deg) in cell (%d, %d)\n", grid.rows(),
              grid.cols(), grid.cell_size_m(), p.x_m, p.y_m, p.theta_deg, grid.to_cell(p).row, grid.to_cell(p).col);

  // 3. Odometry: the agent integrates its own successful actions (forward metres, sideways metres, turn degrees).
  p = film::apply_odometry(p, 0.25, 0.0, 0.0);   // MoveAhead_25
  p = film::apply_odometry(p, 0.0, 0.0, 90.0);   // RotateLeft_90
  p = film::apply_odometry(p, 0.50, 0.0, 0.0);   // two more MoveAhead_25
  std::printf("after ahead, left, ahead x2: (%.2f, %.2f, %.0f deg) in cell (%d, %d)\n", p.x_m, p.y_m, p.theta_deg,
              grid.to_cell(p).row, grid.to_cell(p).col);

  // 4. The camera: pinhole intrinsics from the horizontal field of view (FILM: 60 deg; frames 300 px,
  //    mapped at 150 px). back_project(row, col, depth) gives a point right/forward/up of the camera.
  const auto cam = film::pinhole_camera::from_hfov(300, 300, 60.0);
  const auto half = cam.strided(2, 1);  // FILM's 300 -> 150 subsampling (pixels 1, 3, 5, ...)
  const auto pt = cam.back_project(0.0, 299.0, 1.5);
  std::printf("camera f = %.2f px (strided: %.2f px); top-right pixel at 1.5 m -> right %.3f m, up %.3f m\n",
              cam.fx_px, half.fx_px, pt.x_m, pt.z_m);

  // 5. Actions: ALFRED's names parse into film::action; interactions carry a mask (see tutorial 09).
  for (const char* name : {"MoveAhead", "RotateLeft", "LookDown", "PickupObject"}) {
    const film::action a = film::parse_action(name);
    std::printf("%-13s -> %-14s navigation %d, interaction %d\n", name, a.label().c_str(),
                film::is_navigation(a.kind), film::is_interaction(a.kind));
  }
  return 0;
}
