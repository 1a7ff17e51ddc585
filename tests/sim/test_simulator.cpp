#include <film/concepts/check.hpp>
#include <film/sim/simulator.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "support/film_catch.hpp"
#include "test_scenes.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
namespace sim = film::sim;
using film::action;
using film::action_kind;

static_assert(film::check_environment<sim::simulator>());

namespace {

sim::scene kitchen_at(double x, double z, int yaw, int horizon, film::testing::kitchen_ids& k) {
  sim::scene s = film::testing::make_kitchen(&k);
  s.agent.x_m = x;
  s.agent.z_m = z;
  s.agent.yaw_deg = yaw;
  s.agent.horizon_deg = horizon;
  return s;
}

// The mask of object `id` in the simulator's current frame.
action mask_action(const sim::simulator& env, action_kind kind, std::int32_t id) {
  const auto& inst = env.instance_frame();
  std::vector<std::uint8_t> m(inst.size());
  for (std::size_t i = 0; i < inst.size(); ++i) m[i] = inst[i] == id ? 1 : 0;
  const auto& cam = env.state().camera;
  return action::interact(kind, film::make_view(static_cast<const std::uint8_t*>(m.data()), cam.height_px, cam.width_px));
}

std::size_t pixels(const sim::simulator& env, std::int32_t id) {
  return static_cast<std::size_t>(std::count(env.instance_frame().begin(), env.instance_frame().end(), id));
}

}  // namespace

TEST_CASE("sim simulator: reset returns the start frame with ground-truth channels and the goal", "[sim][simulator]") {
  film::testing::kitchen_ids k{};
  sim::simulator env(film::testing::make_kitchen(&k));
  const film::observation o = env.reset();
  CHECK(o.width_px == 300);
  CHECK(o.height_px == 300);
  CHECK(o.rgb.size() == 300u * 300u * 3u);
  CHECK(o.has_depth());
  CHECK(o.has_instances());
  CHECK(o.instance_classes.size() == env.state().objects.size() + env.state().structures.size());
  CHECK(o.instance_classes[static_cast<std::size_t>(k.apple)] == film::alfred_class("Apple"));
  CHECK(o.horizon_deg == 30.0);
  REQUIRE(o.note.has_value());
  CHECK(*o.note == "Put an apple on the table.");
  CHECK(env.steps() == 0);
}

TEST_CASE("sim simulator: MoveAhead moves 0.25 m and fails into blocked cells", "[sim][simulator]") {
  film::testing::kitchen_ids k{};
  sim::simulator env(film::testing::make_kitchen(&k));  // at (0, -1) facing +x
  (void)env.reset();
  for (int i = 1; i <= 4; ++i) {
    const auto r = env.step(action::move_ahead());
    REQUIRE(r.success);
    CHECK_THAT(env.state().agent.x_m, WithinAbs(0.25 * i, 1e-9));
    CHECK_THAT(env.state().agent.z_m, WithinAbs(-1.0, 1e-9));
  }
  const auto r = env.step(action::move_ahead());  // x = 1.25 is inside the counter's margin
  CHECK_FALSE(r.success);
  CHECK_THAT(r.error, Contains("MoveAhead: blocked") && Contains("(1.25, -1.00)"));
  CHECK_THAT(env.state().agent.x_m, WithinAbs(1.0, 1e-9));
  CHECK(env.steps() == 5);
  CHECK(env.failures() == 1);
}

TEST_CASE("sim simulator: rotations turn by 90 and looks stay within -30 to 60", "[sim][simulator]") {
  film::testing::kitchen_ids k{};
  sim::simulator env(film::testing::make_kitchen(&k));
  (void)env.reset();
  REQUIRE(env.step(action::rotate_left()).success);
  CHECK(env.state().agent.yaw_deg == 0);
  REQUIRE(env.step(action::rotate_left()).success);
  CHECK(env.state().agent.yaw_deg == 270);
  REQUIRE(env.step(action::rotate_right()).success);
  REQUIRE(env.step(action::rotate_right()).success);
  REQUIRE(env.step(action::rotate_right()).success);
  CHECK(env.state().agent.yaw_deg == 180);
  // MoveAhead along −z from (0, −1): z = −1.25, then −1.5, −1.75, then the wall.
  for (int i = 0; i < 3; ++i) REQUIRE(env.step(action::move_ahead()).success);
  CHECK_THAT(env.state().agent.z_m, WithinAbs(-1.75, 1e-9));
  CHECK_FALSE(env.step(action::move_ahead()).success);
  for (int h : {15, 0, -15, -30}) {
    const auto r = env.step(action::look_up());
    REQUIRE(r.success);
    CHECK(env.state().agent.horizon_deg == h);
    CHECK(r.obs.horizon_deg == h);
  }
  const auto up = env.step(action::look_up());
  CHECK_FALSE(up.success);
  CHECK_THAT(up.error, Contains("LookUp: horizon -45 is outside [-30, 60]"));
  CHECK(env.step(action::look_up(0)).success);  // FILM's no-op look
  for (int i = 0; i < 6; ++i) REQUIRE(env.step(action::look_down()).success);
  CHECK(env.state().agent.horizon_deg == 60);
  CHECK_THAT(env.step(action::look_down()).error, Contains("LookDown: horizon 75"));
}

TEST_CASE("sim simulator: a navigation step changes the frame", "[sim][simulator]") {
  film::testing::kitchen_ids k{};
  sim::simulator env(film::testing::make_kitchen(&k));
  const auto o0 = env.reset();
  const auto r = env.step(action::rotate_left());
  CHECK(r.obs.rgb != o0.rgb);
  CHECK(r.obs.depth_m != o0.depth_m);
}

TEST_CASE("sim simulator: PickupObject preconditions and effect", "[sim][simulator][rules]") {
  film::testing::kitchen_ids k{};
  SECTION("too far away: not visible") {
    sim::simulator env(kitchen_at(-0.25, -1.0, 90, 45, k));
    (void)env.reset();
    REQUIRE(pixels(env, k.apple) > 0);
    const auto r = env.step(mask_action(env, action_kind::pickup_object, k.apple));
    CHECK_FALSE(r.success);
    CHECK_THAT(r.error, Contains("PickupObject: Apple|") && Contains("is not visible"));
  }
  SECTION("near: picks it up; then the hand is full; receptacles are not pickupable") {
    sim::simulator env(kitchen_at(1.0, -1.0, 90, 45, k));
    (void)env.reset();
    REQUIRE(pixels(env, k.apple) > 10);
    const auto r = env.step(mask_action(env, action_kind::pickup_object, k.apple));
    REQUIRE(r.success);
    CHECK(env.state().agent.held == k.apple);
    CHECK(env.state().objects[static_cast<std::size_t>(k.apple)].parent == -1);
    CHECK(pixels(env, k.apple) == 0);  // the held object is not drawn
    const auto again = env.step(mask_action(env, action_kind::pickup_object, k.knife));
    CHECK_FALSE(again.success);
    CHECK_THAT(again.error, Contains("PickupObject: hand is not empty, holding Apple|"));
    const auto counter = env.step(mask_action(env, action_kind::pickup_object, k.counter));
    CHECK_THAT(counter.error, Contains("CounterTop|") && Contains("is not pickupable"));
  }
  SECTION("an empty or background mask is a bad interact mask") {
    sim::simulator env(kitchen_at(1.0, -1.0, 90, 45, k));
    (void)env.reset();
    const auto r = env.step(mask_action(env, action_kind::pickup_object, -1));
    CHECK_FALSE(r.success);
    CHECK(r.error == "Bad interact mask");
    CHECK(env.failures() == 1);
  }
  SECTION("a mask of the wrong size is a usage error") {
    sim::simulator env(kitchen_at(1.0, -1.0, 90, 45, k));
    (void)env.reset();
    std::vector<std::uint8_t> m(100, 1);
    const auto a = action::interact(action_kind::pickup_object, film::make_view(static_cast<const std::uint8_t*>(m.data()), 10, 10));
    CHECK_THROWS_WITH(env.step(a), Contains("mask of 10 x 10 does not match the frame 300 x 300"));
  }
}

TEST_CASE("sim simulator: interaction target is the eligible instance with the best IoU", "[sim][simulator][rules]") {
  film::testing::kitchen_ids k{};
  sim::simulator env(kitchen_at(1.0, -1.0, 90, 45, k));
  (void)env.reset();
  // A mask covering the apple plus a band of counter pixels smaller than the counter: IoU(apple) wins.
  const auto& inst = env.instance_frame();
  std::vector<std::uint8_t> m(inst.size(), 0);
  std::size_t counter_px = 0;
  for (std::size_t i = 0; i < inst.size(); ++i) {
    if (inst[i] == k.apple) m[i] = 1;
    if (inst[i] == k.counter && counter_px < 30) m[i] = 1, ++counter_px;
  }
  const auto a = action::interact(action_kind::pickup_object, film::make_view(static_cast<const std::uint8_t*>(m.data()), 300, 300));
  REQUIRE(env.step(a).success);
  CHECK(env.state().agent.held == k.apple);
  // The same mask again: the apple is held (and not drawn), so the counter is the target now.
  const auto r = env.step(a);
  CHECK_THAT(r.error, Contains("CounterTop|") && Contains("is not pickupable"));
}

TEST_CASE("sim simulator: PutObject preconditions and effect", "[sim][simulator][rules]") {
  film::testing::kitchen_ids k{};
  SECTION("nothing in hand") {
    sim::simulator env(kitchen_at(1.0, -1.0, 90, 45, k));
    (void)env.reset();
    CHECK_THAT(env.step(mask_action(env, action_kind::put_object, k.counter)).error, Contains("PutObject: nothing in hand"));
  }
  SECTION("not a receptacle, an incompatible receptacle, a closed one, then a valid put") {
    sim::scene s = kitchen_at(-0.25, -1.0, 0, 45, k);  // facing +z, the table to the left-front
    s.objects[static_cast<std::size_t>(k.apple)].parent = -1;
    s.agent.held = k.apple;
    sim::simulator env(s);
    (void)env.reset();
    REQUIRE(!film::can_hold(film::alfred_class("Mug"), film::alfred_class("Apple")));
    REQUIRE(pixels(env, k.mug) > 0);
    CHECK_THAT(env.step(mask_action(env, action_kind::put_object, k.mug)).error,
               Contains("PutObject: Apple|") && Contains("cannot be placed in Mug|"));
    REQUIRE(pixels(env, k.lamp) > 0);
    CHECK_THAT(env.step(mask_action(env, action_kind::put_object, k.lamp)).error, Contains("DeskLamp|") && Contains("is not a receptacle"));
    REQUIRE(pixels(env, k.table) > 0);
    const auto r = env.step(mask_action(env, action_kind::put_object, k.table));
    REQUIRE(r.success);
    const auto& apple = env.state().objects[static_cast<std::size_t>(k.apple)];
    CHECK(apple.parent == k.table);
    CHECK(env.state().agent.held == -1);
    CHECK_THAT(apple.box.lo.y, WithinAbs(0.75, 1e-9));  // on the table top
    for (std::int32_t other : {k.mug, k.lamp, k.plate}) CHECK_FALSE(apple.box.overlaps(env.state().objects[static_cast<std::size_t>(other)].box));
    CHECK(pixels(env, k.apple) > 0);
  }
  SECTION("a closed receptacle must be opened first") {
    sim::scene s = kitchen_at(-1.0, 1.5, 270, 30, k);
    s.objects[static_cast<std::size_t>(k.apple)].parent = -1;
    s.agent.held = k.apple;
    sim::simulator env(s);
    (void)env.reset();
    CHECK_THAT(env.step(mask_action(env, action_kind::put_object, k.fridge)).error, Contains("Fridge|") && Contains("is closed"));
    REQUIRE(env.step(mask_action(env, action_kind::open_object, k.fridge)).success);
    REQUIRE(env.step(mask_action(env, action_kind::put_object, k.fridge)).success);
    const auto& fr = env.state().objects[static_cast<std::size_t>(k.fridge)];
    CHECK(fr.box.contains(env.state().objects[static_cast<std::size_t>(k.apple)].box));
  }
}

TEST_CASE("sim simulator: Open and Close, closing the fridge cools its contents", "[sim][simulator][rules]") {
  film::testing::kitchen_ids k{};
  sim::simulator env(kitchen_at(-1.0, 1.5, 270, 30, k));
  (void)env.reset();
  CHECK(pixels(env, k.tomato) == 0);  // hidden in the closed fridge
  CHECK_THAT(env.step(mask_action(env, action_kind::close_object, k.fridge)).error, Contains("CloseObject: Fridge|") && Contains("already closed"));
  REQUIRE(env.step(mask_action(env, action_kind::open_object, k.fridge)).success);
  CHECK(pixels(env, k.tomato) > 0);
  CHECK_THAT(env.step(mask_action(env, action_kind::open_object, k.fridge)).error, Contains("already open"));
  CHECK(env.state().cooled.empty());
  REQUIRE(env.step(mask_action(env, action_kind::close_object, k.fridge)).success);
  CHECK(env.state().cooled == std::vector<std::int32_t>{k.tomato});
  CHECK(env.state().objects[static_cast<std::size_t>(k.tomato)].is_cold);
  sim::simulator near_counter(kitchen_at(1.0, -1.0, 90, 45, k));
  (void)near_counter.reset();
  CHECK_THAT(near_counter.step(mask_action(near_counter, action_kind::open_object, k.apple)).error,
             Contains("OpenObject: Apple|") && Contains("is not openable"));
}

TEST_CASE("sim simulator: what a closed receptacle holds is hidden and out of reach, even where it sticks out",
          "[sim][simulator][rules]") {
  // Imported boxes have class-typical sizes, so an object ALFRED records inside a closed fridge can
  // stick out of its box (41 % of them in the ALFRED sample); AI2-THOR's door hides it all the same.
  film::testing::kitchen_ids k{};
  sim::scene s = kitchen_at(-0.5, 1.5, 270, 30, k);
  auto& tomato = s.objects[static_cast<std::size_t>(k.tomato)];
  tomato.box = {{-1.27, 0.9, 1.4}, {-1.17, 1.0, 1.5}};  // 3 cm out of the fridge's open (+x) face
  const std::int32_t bowl = film::testing::add_object(s, "Bowl", {-1.30, 0.9, 1.6}, {-1.16, 0.96, 1.74}, k.fridge);
  const std::int32_t mug = film::testing::add_object(s, "Mug", {-1.45, 0.92, 1.62}, {-1.38, 1.0, 1.69}, bowl);
  REQUIRE(s.is_shut_in(k.tomato));
  REQUIRE(s.shut_in_by(mug) == k.fridge);  // through the bowl
  REQUIRE_FALSE(s.is_shut_in(k.apple));
  s.objects[static_cast<std::size_t>(k.apple)].parent = -1;
  s.agent.held = k.apple;
  sim::simulator env(s);
  (void)env.reset();
  CHECK(pixels(env, k.tomato) == 0);
  CHECK(pixels(env, bowl) == 0);
  sim::simulator_options blind;
  blind.require_visibility = false;  // the rule itself, not the visibility test before it
  sim::simulator by_id(s, blind);
  (void)by_id.reset();
  CHECK_THAT(by_id.execute(action_kind::put_object, s.objects[static_cast<std::size_t>(bowl)].id).error,
             Contains("PutObject: Bowl|") && Contains("is inside the closed Fridge|"));
  REQUIRE(env.step(mask_action(env, action_kind::open_object, k.fridge)).success);
  CHECK(pixels(env, k.tomato) > 0);
  CHECK(pixels(env, bowl) > 0);
  CHECK_FALSE(env.state().is_shut_in(mug));
  REQUIRE(env.step(mask_action(env, action_kind::put_object, bowl)).success);
  CHECK(env.state().objects[static_cast<std::size_t>(k.apple)].parent == bowl);
  REQUIRE(env.step(mask_action(env, action_kind::close_object, k.fridge)).success);
  CHECK(pixels(env, k.apple) == 0);  // now in the bowl in the closed fridge
  sim::scene empty_handed = s;
  empty_handed.agent.held = -1;
  sim::simulator reach(empty_handed, blind);
  (void)reach.reset();
  // The mug lies in the bowl, which lies in the closed fridge: the nearest closed container counts.
  CHECK_THAT(reach.execute(action_kind::pickup_object, s.objects[static_cast<std::size_t>(mug)].id).error,
             Contains("PickupObject: Mug|") && Contains("is inside the closed Fridge|"));
}

TEST_CASE("sim simulator: closing an empty fridge keeps the cooled set unless the ALFRED quirk is on", "[sim][simulator][rules]") {
  film::testing::kitchen_ids k{};
  sim::scene s = kitchen_at(-1.0, 1.5, 270, 30, k);
  s.objects[static_cast<std::size_t>(k.tomato)].parent = -1;
  s.agent.held = k.tomato;
  s.cooled = {k.apple};
  for (bool quirk : {false, true}) {
    INFO("quirk " << quirk);
    sim::simulator_options opt;
    opt.empty_receptacle_resets_set = quirk;
    sim::simulator env(s, opt);
    (void)env.reset();
    REQUIRE(env.step(mask_action(env, action_kind::open_object, k.fridge)).success);
    REQUIRE(env.step(mask_action(env, action_kind::close_object, k.fridge)).success);
    CHECK(env.state().cooled.empty() == quirk);
  }
}

TEST_CASE("sim simulator: knives go into any receptacle, closed boxes take objects", "[sim][simulator][rules]") {
  film::testing::kitchen_ids k{};
  sim::scene s = kitchen_at(-1.0, 1.5, 270, 30, k);
  s.objects[static_cast<std::size_t>(k.knife)].parent = -1;
  s.agent.held = k.knife;
  REQUIRE_FALSE(film::can_hold(film::alfred_class("Fridge"), film::alfred_class("Knife")));
  sim::simulator env(s);
  (void)env.reset();
  REQUIRE(env.step(mask_action(env, action_kind::open_object, k.fridge)).success);
  CHECK(env.step(mask_action(env, action_kind::put_object, k.fridge)).success);
  // A closed Box (openable, but FILM/ALFRED never open it to place) accepts a put.
  sim::scene b = kitchen_at(1.0, -1.0, 90, 45, k);
  const auto box = film::testing::add_object(b, "Box", {1.55, 0.9, -1.0}, {1.75, 1.05, -0.8}, k.counter);
  REQUIRE(b.objects[static_cast<std::size_t>(box)].openable);
  REQUIRE_FALSE(b.objects[static_cast<std::size_t>(box)].is_open);
  b.objects[static_cast<std::size_t>(k.mug)].parent = -1;
  b.agent.held = k.mug;
  REQUIRE(film::can_hold(film::alfred_class("Box"), film::alfred_class("Mug")));
  sim::simulator env2(b);
  (void)env2.reset();
  const auto put = env2.step(mask_action(env2, action_kind::put_object, box));
  INFO(put.error);
  CHECK(put.success);
  CHECK(env2.state().objects[static_cast<std::size_t>(k.mug)].parent == box);
}

TEST_CASE("sim simulator: laptops open and close, starting open", "[sim][simulator][rules]") {
  const auto laptop = sim::make_object(film::alfred_class("Laptop"), {{0, 0, 0}, {0.3, 0.02, 0.2}});
  CHECK(laptop.openable);
  CHECK(laptop.is_open);
  CHECK(laptop.pickupable);
}

TEST_CASE("sim simulator: the not-visible error says why", "[sim][simulator][rules]") {
  film::testing::kitchen_ids k{};
  sim::simulator env(kitchen_at(-0.25, -1.0, 90, 45, k));
  (void)env.reset();
  CHECK_THAT(env.execute(action_kind::pickup_object, env.state().objects[static_cast<std::size_t>(k.apple)].id).error,
             Contains("is not visible (nearest pixel at 1."));
  CHECK_THAT(env.execute(action_kind::open_object, env.state().objects[static_cast<std::size_t>(k.fridge)].id).error,
             Contains("is not visible (not in view)"));
}

TEST_CASE("sim simulator: a microwave switched on heats its contents", "[sim][simulator][rules]") {
  film::testing::kitchen_ids k{};
  sim::simulator env(kitchen_at(1.0, -1.5, 90, 30, k));
  (void)env.reset();
  REQUIRE(pixels(env, k.microwave) > 0);
  CHECK_THAT(env.step(mask_action(env, action_kind::toggle_object_off, k.microwave)).error, Contains("ToggleObjectOff: Microwave|") && Contains("already off"));
  const auto before = env.step(action::look_up(0)).obs.rgb;
  const auto on = env.step(mask_action(env, action_kind::toggle_object_on, k.microwave));
  REQUIRE(on.success);
  std::size_t changed = 0;  // FILM judges success by > 100 changed pixels (FILM_SPEC §5.6)
  for (std::size_t i = 0; i < before.size(); i += 3)
    changed += before[i] != on.obs.rgb[i] || before[i + 1] != on.obs.rgb[i + 1] || before[i + 2] != on.obs.rgb[i + 2];
  CHECK(changed > 100);
  CHECK(env.state().heated == std::vector<std::int32_t>{k.potato});
  CHECK(env.state().objects[static_cast<std::size_t>(k.potato)].is_hot);
  CHECK_THAT(env.step(mask_action(env, action_kind::toggle_object_on, k.microwave)).error, Contains("already on"));
  REQUIRE(env.step(mask_action(env, action_kind::toggle_object_off, k.microwave)).success);
  CHECK_THAT(env.step(mask_action(env, action_kind::toggle_object_on, k.counter)).error, Contains("is not toggleable"));
}

TEST_CASE("sim simulator: a faucet switched on cleans the sink basin's contents", "[sim][simulator][rules]") {
  film::testing::kitchen_ids k{};
  sim::scene s = kitchen_at(1.0, 1.5, 90, 30, k);
  s.objects[static_cast<std::size_t>(k.mug)].parent = -1;
  s.agent.held = k.mug;
  sim::simulator env(s);
  (void)env.reset();
  REQUIRE(pixels(env, k.sink) > 0);
  REQUIRE(env.step(mask_action(env, action_kind::put_object, k.sink)).success);
  CHECK(env.state().objects[static_cast<std::size_t>(k.mug)].is_dirty);
  REQUIRE(env.step(mask_action(env, action_kind::toggle_object_on, k.faucet)).success);
  CHECK_FALSE(env.state().objects[static_cast<std::size_t>(k.mug)].is_dirty);
  CHECK(env.state().cleaned == std::vector<std::int32_t>{k.mug});
}

TEST_CASE("sim simulator: SliceObject needs a knife and makes slices", "[sim][simulator][rules]") {
  film::testing::kitchen_ids k{};
  sim::simulator env(kitchen_at(1.0, -1.0, 90, 45, k));
  (void)env.reset();
  CHECK_THAT(env.step(mask_action(env, action_kind::slice_object, k.apple)).error, Contains("SliceObject: a knife must be held"));
  REQUIRE(env.step(mask_action(env, action_kind::pickup_object, k.knife)).success);
  CHECK_THAT(env.step(mask_action(env, action_kind::slice_object, k.counter)).error, Contains("is not sliceable"));
  const std::size_t before = env.state().objects.size();
  REQUIRE(env.step(mask_action(env, action_kind::slice_object, k.apple)).success);
  const auto& st = env.state();
  REQUIRE(sim::slice_count(film::alfred_class("Apple")) == 3);
  REQUIRE(st.objects.size() == before + 3);
  CHECK_FALSE(st.objects[static_cast<std::size_t>(k.apple)].active);
  const std::string apple_id = st.objects[static_cast<std::size_t>(k.apple)].id;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& sl = st.objects[before + i];
    CHECK(sl.id == apple_id + "|AppleSliced_" + std::to_string(i + 1));  // ALFRED numbers slices from 1
    CHECK(sl.cls == film::alfred_class("AppleSliced"));
    CHECK(sl.pickupable);
    CHECK(sl.parent == k.counter);
  }
  CHECK(pixels(env, static_cast<std::int32_t>(before)) > 0);
  CHECK(pixels(env, k.apple) == 0);
}

TEST_CASE("sim simulator: execute addresses objects by objectId", "[sim][simulator][rules]") {
  film::testing::kitchen_ids k{};
  sim::simulator env(kitchen_at(1.0, -1.0, 90, 45, k));
  (void)env.reset();
  const std::string apple = env.state().objects[static_cast<std::size_t>(k.apple)].id;
  CHECK_THAT(env.execute(action_kind::pickup_object, "Banana|+0|+0|+0").error, Contains("PickupObject: unknown object 'Banana"));
  REQUIRE(env.execute(action_kind::pickup_object, apple).success);
  CHECK(env.state().agent.held == k.apple);
  CHECK(env.execute(action_kind::rotate_left, "").success);  // navigation passes through
  CHECK(env.state().agent.yaw_deg == 0);
}

TEST_CASE("sim simulator: done after max_fails failures or max_steps steps", "[sim][simulator]") {
  film::testing::kitchen_ids k{};
  sim::simulator_options opt;
  opt.max_fails = 3;
  opt.max_steps = 5;
  sim::simulator env(kitchen_at(0.0, -1.0, 90, 60, k), opt);
  (void)env.reset();
  CHECK_FALSE(env.step(action::look_down()).done);
  CHECK_FALSE(env.step(action::look_down()).done);
  CHECK(env.step(action::look_down()).done);
  (void)env.reset();
  for (int i = 0; i < 4; ++i) CHECK_FALSE(env.step(action::rotate_left()).done);
  CHECK(env.step(action::rotate_left()).done);
  CHECK(env.step(action::stop()).done);
}

TEST_CASE("sim simulator: step into a caller-owned result reuses its buffers and matches step", "[sim][simulator]") {
  film::testing::kitchen_ids k{};
  sim::simulator b(film::testing::make_kitchen(&k));
  film::observation o0;
  b.reset(o0);
  REQUIRE(o0.note.has_value());
  film::step_result r;
  b.step(action::rotate_left(), r);
  const auto* rgb = r.obs.rgb.data();
  const auto* depth = r.obs.depth_m.data();
  sim::simulator c(film::testing::make_kitchen(&k));
  (void)c.reset();
  const film::step_result by_value = c.step(action::rotate_left());
  CHECK(by_value.obs.rgb == r.obs.rgb);
  CHECK(by_value.obs.depth_m == r.obs.depth_m);
  CHECK(by_value.obs.instance_ids == r.obs.instance_ids);
  b.step(action::look_down(), r);
  CHECK(r.success);
  CHECK(r.obs.horizon_deg == 45.0);
  CHECK(r.obs.rgb.data() == rgb);
  CHECK(r.obs.depth_m.data() == depth);
}

TEST_CASE("sim simulator: visibility distance is measured from the agent's vertical axis", "[sim][simulator][rules]") {
  film::testing::kitchen_ids k{};
  // From (0, -1) the apple is 1.40 m away horizontally but 1.5–1.6 m from the camera.
  sim::simulator capsule(kitchen_at(0.0, -1.0, 90, 45, k));
  (void)capsule.reset();
  const double d = capsule.nearest_distance(k.apple);
  CHECK(d > 1.35);
  CHECK(d < 1.5);
  CHECK(capsule.step(mask_action(capsule, action_kind::pickup_object, k.apple)).success);
  sim::simulator_options opt;
  opt.visibility_from_camera = true;
  sim::simulator camera(kitchen_at(0.0, -1.0, 90, 45, k), opt);
  (void)camera.reset();
  CHECK(camera.nearest_distance(k.apple) > 1.5);
  CHECK_THAT(camera.step(mask_action(camera, action_kind::pickup_object, k.apple)).error, Contains("is not visible"));
}
