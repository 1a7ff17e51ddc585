// film_sim: generate or import a film::sim episode, render its start view and a top-down picture,
// replay actions, or replay ALFRED's expert low_actions (issue 7 item 6).
//
//   film_sim generate --seed 7 [--task pick_heat_then_place_in_recep] [--room kitchen] [--size large] --out DIR
//   film_sim import --alfred DATA --traj PATH/traj_data.json --out DIR
//   film_sim replay --scene DIR/scene.json --actions "MoveAhead,RotateLeft,PickupObject=Apple|+00.10|+00.95|+01.20"
//   film_sim replay-expert --alfred DATA --traj PATH/traj_data.json
//   film_sim replay-expert --alfred DATA --split valid_seen      (one JSON line per trajectory + a summary)
#include <film/sim/alfred_import.hpp>
#include <film/sim/detail/episodes_replay.hpp>
#include <film/sim/generator.hpp>
#include <film/sim/render.hpp>
#include <film/sim/scene_json.hpp>
#include <film/sim/simulator.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace film;

namespace {

void write_png(const fs::path& p, std::size_t w, std::size_t h, int channels, const std::uint8_t* data) {
  if (stbi_write_png(p.string().c_str(), static_cast<int>(w), static_cast<int>(h), channels, data,
                     static_cast<int>(w) * channels) == 0)
    throw std::runtime_error("film_sim: cannot write '" + p.string() + "'");
}

// The start view: RGB, depth (0–5 m → 0–255, none = black) and labels (class colour per pixel).
void write_start_view(const sim::scene& s, const fs::path& dir) {
  sim::simulator simu(s);
  const observation o = simu.reset();
  const std::size_t w = o.width_px, h = o.height_px, n = w * h;
  write_png(dir / "start_rgb.png", w, h, 3, o.rgb.data());
  std::vector<std::uint8_t> depth(n), labels(3 * n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const float d = o.depth_m[i];
    depth[i] = std::isfinite(d) ? static_cast<std::uint8_t>(std::clamp(d / 5.0f, 0.0f, 1.0f) * 255.0f) : 0;
    const std::int32_t id = o.instance_ids[i];
    if (id >= 0 && static_cast<std::size_t>(id) < o.instance_classes.size() && o.instance_classes[static_cast<std::size_t>(id)] >= 0) {
      const auto c = sim::class_color(o.instance_classes[static_cast<std::size_t>(id)]);
      for (int k = 0; k < 3; ++k) labels[3 * i + static_cast<std::size_t>(k)] = c[static_cast<std::size_t>(k)];
    }
  }
  write_png(dir / "start_depth.png", w, h, 1, depth.data());
  write_png(dir / "start_labels.png", w, h, 3, labels.data());
}

// A top-down picture at 2 cm per pixel: free cells light grey, boxes by class colour (lower first),
// the agent as a red disc with a line along its yaw. +x to the right, +z up.
void write_topdown(const sim::scene& s, const fs::path& p) {
  const double px_m = 0.02;
  const auto w = static_cast<std::size_t>(std::ceil((s.bounds.hi.x - s.bounds.lo.x) / px_m));
  const auto h = static_cast<std::size_t>(std::ceil((s.bounds.hi.z - s.bounds.lo.z) / px_m));
  std::vector<std::uint8_t> img(3 * w * h, 40);
  const auto fill = [&](double x0, double z0, double x1, double z1, std::array<std::uint8_t, 3> rgb) {
    const auto c0 = static_cast<std::int64_t>(std::floor((x0 - s.bounds.lo.x) / px_m));
    const auto c1 = static_cast<std::int64_t>(std::ceil((x1 - s.bounds.lo.x) / px_m));
    const auto r0 = static_cast<std::int64_t>(std::floor((s.bounds.hi.z - z1) / px_m));
    const auto r1 = static_cast<std::int64_t>(std::ceil((s.bounds.hi.z - z0) / px_m));
    for (std::int64_t r = std::max<std::int64_t>(r0, 0); r < std::min<std::int64_t>(r1, static_cast<std::int64_t>(h)); ++r)
      for (std::int64_t c = std::max<std::int64_t>(c0, 0); c < std::min<std::int64_t>(c1, static_cast<std::int64_t>(w)); ++c)
        for (std::size_t k = 0; k < 3; ++k) img[3 * (static_cast<std::size_t>(r) * w + static_cast<std::size_t>(c)) + k] = rgb[k];
  };
  const auto& g = s.grid;
  for (std::size_t r = 0; r < g.rows; ++r)
    for (std::size_t c = 0; c < g.cols; ++c)
      if (g.free[r * g.cols + c]) {
        const double x = g.x_of(static_cast<std::int64_t>(c)), z = g.z_of(static_cast<std::int64_t>(r));
        fill(x - 0.115, z - 0.115, x + 0.115, z + 0.115, {200, 200, 200});
      }
  for (const auto& st : s.structures)
    if (st.kind == sim::structure_kind::wall) fill(st.box.lo.x, st.box.lo.z, st.box.hi.x, st.box.hi.z, {90, 90, 90});
  std::vector<std::size_t> order(s.objects.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.objects[a].box.hi.y < s.objects[b].box.hi.y; });
  for (std::size_t i : order) {
    const auto& o = s.objects[i];
    if (o.active) fill(o.box.lo.x, o.box.lo.z, o.box.hi.x, o.box.hi.z, sim::class_color(o.cls));
  }
  const double ax = s.agent.x_m, az = s.agent.z_m;
  fill(ax - 0.08, az - 0.08, ax + 0.08, az + 0.08, {230, 30, 30});
  const double rad = s.agent.yaw_deg * 3.14159265358979323846 / 180.0;
  for (double t = 0.0; t < 0.3; t += 0.01) fill(ax + t * std::sin(rad) - 0.02, az + t * std::cos(rad) - 0.02,
                                                 ax + t * std::sin(rad) + 0.02, az + t * std::cos(rad) + 0.02, {230, 30, 30});
  write_png(p, w, h, 3, img.data());
}

nlohmann::json plan_to_json(const std::vector<sim::expert_step>& plan) {
  auto a = nlohmann::json::array();
  for (const auto& st : plan) {
    nlohmann::json j{{"action", std::string(to_string(st.kind))}};
    if (!st.object_id.empty()) j["objectId"] = st.object_id;
    if (!st.receptacle_id.empty()) j["receptacleObjectId"] = st.receptacle_id;
    a.push_back(j);
  }
  return a;
}

void write_episode(const sim::scene& s, const std::vector<sim::expert_step>& plan, const fs::path& out) {
  fs::create_directories(out);
  sim::save_scene(s, (out / "scene.json").string());
  std::ofstream(out / "plan.json") << plan_to_json(plan).dump(1) << "\n";
  write_start_view(s, out);
  write_topdown(s, out / "topdown.png");
  std::cout << nlohmann::json{{"scene", s.name}, {"task_type", std::string(to_string(s.goal.type))},
                              {"goal", s.goal.sentence}, {"expert_length", s.goal.expert_length},
                              {"out", out.string()}}.dump()
            << "\n";
}

nlohmann::json replay_line(const std::string& task, const sim::scene& s, const sim::replay_result& r) {
  nlohmann::json j{{"task", task},
                   {"task_type", std::string(to_string(s.goal.type))},
                   {"satisfied", r.goals.satisfied},
                   {"total", r.goals.total},
                   {"success", r.goals.success()},
                   {"steps", r.steps}};
  if (r.first_failure)
    j["first_failure"] = {{"step", r.first_failure->step}, {"action", r.first_failure->action}, {"error", r.first_failure->error}};
  else
    j["first_failure"] = nullptr;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"film_sim: the embedded ALFRED stand-in — generate, import, render and replay episodes"};
  app.require_subcommand(1);

  auto* gen = app.add_subcommand("generate", "generate a procedural episode and render it");
  std::uint64_t seed = 0;
  std::string task_name, room_name, size_name, out_dir = "film_sim_out";
  int sliced = -1;
  gen->add_option("--seed", seed, "random seed")->required();
  gen->add_option("--task", task_name, "task type (ALFRED name); drawn when absent");
  gen->add_option("--room", room_name, "kitchen | living_room | bedroom | bathroom")
      ->check(CLI::IsMember({"kitchen", "living_room", "bedroom", "bathroom"}));
  gen->add_option("--size", size_name, "small | large")->check(CLI::IsMember({"small", "large"}));
  gen->add_option("--sliced", sliced, "1 = sliced variant, 0 = not (drawn when absent)");
  gen->add_option("--out", out_dir, "output folder (scene.json, plan.json, start_*.png, topdown.png)");

  auto* imp = app.add_subcommand("import", "import an ALFRED trajectory and render it");
  std::string alfred_dir, traj, split;
  imp->add_option("--alfred", alfred_dir, "ALFRED data folder (json_2.1.0/, layouts/)")->required();
  imp->add_option("--traj", traj, "traj_data.json")->required();
  imp->add_option("--out", out_dir, "output folder");

  auto* rep = app.add_subcommand("replay", "replay actions in a scene; prints one JSON line per action");
  std::string scene_path, actions;
  rep->add_option("--scene", scene_path, "scene.json")->required();
  rep->add_option("--actions", actions,
                  "comma-separated actions; interactions as Name=objectId (PutObject=receptacleObjectId)")->required();

  auto* rex = app.add_subcommand("replay-expert", "replay ALFRED's expert low_actions and report goal conditions");
  rex->add_option("--alfred", alfred_dir, "ALFRED data folder (json_2.1.0/, layouts/)")->required();
  auto* o_traj = rex->add_option("--traj", traj, "one traj_data.json");
  auto* o_split = rex->add_option("--split", split, "every trajectory of json_2.1.0/<split>");
  double visibility_m = film::sim::visibility_distance_m;
  rex->add_option("--visibility-m", visibility_m,
                  "interaction reach in metres (ALFRED: 1.5; larger values are a diagnostic only)");
  o_traj->excludes(o_split);

  CLI11_PARSE(app, argc, argv);
  try {
    if (gen->parsed()) {
      sim::generator_options opt;
      if (!task_name.empty()) opt.task = parse_task_type(task_name);
      if (!room_name.empty())
        opt.room = room_name == "kitchen" ? sim::room_type::kitchen
                   : room_name == "living_room" ? sim::room_type::living_room
                   : room_name == "bedroom" ? sim::room_type::bedroom : sim::room_type::bathroom;
      if (!size_name.empty()) opt.size = size_name == "small" ? sim::room_size::small : sim::room_size::large;
      if (sliced >= 0) opt.sliced = sliced != 0;
      const auto ep = sim::generate_episode(seed, opt);
      write_episode(ep.start, ep.expert, out_dir);
    } else if (imp->parsed()) {
      const auto ep = sim::import_alfred(traj, fs::path(alfred_dir) / "layouts");
      write_episode(ep.start, ep.expert, out_dir);
    } else if (rep->parsed()) {
      const sim::scene s = sim::load_scene(scene_path);
      sim::simulator simu(s);
      (void)simu.reset();
      std::size_t start = 0;
      while (start <= actions.size()) {
        const auto end = std::min(actions.find(',', start), actions.size());
        const std::string tok = actions.substr(start, end - start);
        start = end + 1;
        if (tok.empty()) continue;
        const auto eq = tok.find('=');
        const action a = parse_action(tok.substr(0, eq));
        const step_result r = eq == std::string::npos ? simu.step(a) : simu.execute(a.kind, tok.substr(eq + 1));
        std::cout << nlohmann::json{{"action", tok}, {"success", r.success}, {"error", r.error}}.dump() << "\n";
      }
      const auto gs = simu.goals();
      std::cout << nlohmann::json{{"satisfied", gs.satisfied}, {"total", gs.total}, {"success", gs.success()}}.dump() << "\n";
    } else if (rex->parsed()) {
      const fs::path layouts = fs::path(alfred_dir) / "layouts";
      if (!traj.empty()) {
        const auto ep = sim::import_alfred(traj, layouts);
        sim::simulator_options so;
        so.visibility_distance_m = visibility_m;
        std::cout << replay_line(ep.task, ep.start, sim::replay_expert(ep.start, ep.expert, so)).dump() << "\n";
        return 0;
      }
      if (split.empty()) throw std::runtime_error("film_sim replay-expert: give --traj or --split");
      const auto t0 = std::chrono::steady_clock::now();
      std::map<std::string, std::array<std::size_t, 4>> per_type;  // episodes, successes, satisfied, total
      std::size_t n = 0, ok = 0, errors = 0;
      for (const auto& t : film::sim::alfred_split_trajectories(alfred_dir, split)) {
        try {
          const auto ep = sim::import_alfred(t, layouts);
          sim::simulator_options so;
          so.visibility_distance_m = visibility_m;
          const auto r = sim::replay_expert(ep.start, ep.expert, so);
          std::cout << replay_line(ep.task, ep.start, r).dump() << "\n";
          auto& row = per_type[std::string(to_string(ep.start.goal.type))];
          ++row[0];
          row[1] += r.goals.success() ? 1 : 0;
          row[2] += r.goals.satisfied;
          row[3] += r.goals.total;
          ++n;
          ok += r.goals.success() ? 1 : 0;
        } catch (const std::exception& e) {
          ++errors;
          std::cout << nlohmann::json{{"task", t.string()}, {"error", e.what()}}.dump() << "\n";
        }
      }
      nlohmann::json summary{{"summary", split}, {"episodes", n}, {"success", ok},
                             {"success_rate", n ? static_cast<double>(ok) / static_cast<double>(n) : 0.0},
                             {"import_errors", errors},
                             {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
      for (const auto& [k, row] : per_type)
        summary["per_task_type"][k] = {{"episodes", row[0]}, {"success", row[1]},
                                       {"success_rate", static_cast<double>(row[1]) / static_cast<double>(row[0])},
                                       {"gc", row[3] ? static_cast<double>(row[2]) / static_cast<double>(row[3]) : 0.0}};
      std::cout << summary.dump() << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
