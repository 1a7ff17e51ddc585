// Tutorial 02 — projection and the semantic map: a synthetic depth + label frame (a wall 2 m ahead
// with a fridge on it, the floor in front) is projected into FILM's 240 x 240 map, printed as ASCII
// around the agent and written as a PNG. docs/tutorials/02_projection_map.md shows the output.
//
//   film_tutorial_02_projection_map [out.png]
#include <film/io/png.hpp>
#include <film/map/semantic_map.hpp>
#include <film/projection/voxel_projector.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  // 1. The map: 4 fixed channels (obstacle, explored, current location, visited) + one per category.
  const std::array<film::class_id, 1> task{film::alfred_class("Apple")};
  film::semantic_map map(film::grid_geometry{}, film::film_episode_categories(task));
  const film::class_id fridge = film::alfred_class("Fridge");
  std::printf("map: %zu channels of %zu x %zu; Fridge is channel %zu\n", map.channels(), map.rows(), map.cols(),
              map.channel_of(fridge));

  // 2. A 150 x 150 frame looking 30 deg down (FILM maps 300-px frames strided to 150): the planar
  //    depth of whichever comes first along each pixel's ray, the floor or a wall 2 m ahead; a Fridge
  //    stands against the wall in columns 55-95.
  const std::size_t W = 150, H = 150;
  const auto cam = film::pinhole_camera::from_hfov(W, H, 60.0);
  const film::voxel_projector projector;  // FILM's published configuration (camera 1.55 m, range 100 cells)
  const double horizon_deg = 30.0, tilt = horizon_deg * 3.14159265358979323846 / 180.0;
  std::vector<float> depth(W * H);
  std::vector<std::int32_t> labels(W * H, -1);
  for (std::size_t r = 0; r < H; ++r)
    for (std::size_t c = 0; c < W; ++c) {
      const double v = (static_cast<double>(r) - cam.cy_px) / cam.fy_px;  // ray: 1 forward, v down (camera)
      const double down = std::sin(tilt) + v * std::cos(tilt), ahead = std::cos(tilt) - v * std::sin(tilt);
      const double floor_m = down > 0 ? projector.config().camera_height_m / down : 1e9;
      const double wall_m = 2.0 / ahead;
      const bool wall = wall_m < floor_m;
      depth[r * W + c] = static_cast<float>(wall ? wall_m : floor_m);
      if (wall && c >= 55 && c < 95) labels[r * W + c] = fridge;  // labels are class ids here ...
    }
  const auto lut = map.category_lut(film::alfred_class_count);  // ... mapped to category indices by a LUT
  film::depth_frame frame{film::make_view(static_cast<const float*>(depth.data()), H, W),
                          film::make_view(static_cast<const std::int32_t*>(labels.data()), H, W), cam, horizon_deg, lut};

  // 3. Project at the start pose (map centre, facing +x) and mark the agent.
  const film::pose2 pose = map.geometry().start_pose();
  film::projection_workspace ws;  // reuse across frames: the steady state allocates nothing
  const film::projection_stats s = projector.project(frame, pose, map, ws);
  map.mark_agent(pose);
  std::printf("points: %zu in, %zu used, %zu outside the height band, %zu beyond the vision range; %zu cells touched\n",
              s.points_in, s.points_used, s.dropped_height, s.dropped_range, s.cells_touched);

  // 4. Read the planes: counts, and an ASCII view (+y up) of the cells in front of the agent.
  const auto count = [&](std::size_t ch) {
    const float* p = map.channel_data(ch);
    return static_cast<std::size_t>(std::count_if(p, p + map.rows() * map.cols(), [](float v) { return v > 0.5f; }));
  };
  std::printf("cells: obstacle %zu, explored %zu, Fridge %zu\n", count(film::index(film::channel::obstacle)),
              count(film::index(film::channel::explored)), count(map.channel_of(fridge)));
  const auto ob = map.plane(film::index(film::channel::obstacle)), ex = map.plane(film::index(film::channel::explored));
  const auto fr = map.plane(map.channel_of(fridge)), ag = map.plane(film::index(film::channel::agent));
  for (std::size_t r = 146; r >= 94; r -= 4) {
    std::printf("  row %3zu ", r);
    for (std::size_t c = 116; c < 168; ++c)
      std::putchar(ag(r, c) > 0.5f ? 'A' : fr(r, c) > 0.0f ? 'F' : ob(r, c) > 0.5f ? '#' : ex(r, c) > 0.5f ? '.' : ' ');
    std::putchar('\n');
  }

  // 5. A picture with film's fixed palette (categories coloured, agent red).
  const char* out = argc > 1 ? argv[1] : "02_map.png";
  film::write_map_png(out, map.map_view());
  std::printf("wrote %s\n", out);
  return 0;
}
