/// @file
/// Class-typical box sizes for building scenes from positions alone (the ALFRED importer, which
/// knows only an objectId's position, and the procedural generator). Sizes are full extents in
/// metres; `pivot` says where an AI2-THOR object's position (the one encoded in its objectId and
/// recorded in `object_poses`) lies in its box. The vertical pivots were read off the ALFRED data
/// (object poses relative to the receptacle they were picked from, `plan.high_pddl`); the sizes
/// are typical AI2-THOR dimensions rounded to 5 cm.
// IWYU pragma: private, include <film/sim/alfred_import.hpp>
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include <film/config.hpp>
#include <film/core/vocabulary.hpp>
#include <film/sim/scene.hpp>  // first, so that scene.hpp's own `detail::` lookups see film::detail

FILM_BEGIN_NAMESPACE

namespace sim::detail {

/// Where the recorded position lies in the object's box, vertically (horizontally it is the centre).
enum class episode_pivot : std::uint8_t {
  bottom,          ///< the position is the bottom of the box (tables, appliances, small objects)
  top,             ///< the position is the top of the box (drawers, cabinets, shelves, burners)
  centre,          ///< the position is the centre (wall-mounted holders)
  top_to_floor,    ///< the top of a box that reaches down to the floor
  on_floor,        ///< the box stands on the floor whatever the position's height (bathtub basins,
                   ///< whose ids carry inconsistent heights)
  raised,          ///< the position is the floor under the box, which starts `raised_base_m` higher
                   ///< (a fridge's compartment above its base; the base is drawn as furniture)
};

/// Height of the base under `raised` boxes, metres (ALFRED's fridge contents lie at 0.33–1.56 m).
inline constexpr double raised_base_m = 0.45;

/// One row of the size table.
struct episode_class_size {
  std::string_view name;  ///< ALFRED class name
  double sx_m;            ///< extent along x, metres
  double sy_m;            ///< extent along y (height), metres; ignored for top_to_floor
  double sz_m;            ///< extent along z, metres
  episode_pivot pivot;    ///< where the recorded position lies
};

using ep = episode_pivot;

/// Class-typical sizes, sorted by name. Classes not listed use `default_small_size`.
inline constexpr std::array<episode_class_size, 84> episode_class_sizes{{
    {"AlarmClock", 0.15, 0.10, 0.10, ep::bottom},
    {"Apple", 0.09, 0.09, 0.09, ep::bottom},
    {"AppleSliced", 0.08, 0.08, 0.03, ep::bottom},
    {"ArmChair", 0.80, 0.45, 0.80, ep::bottom},
    {"BaseballBat", 0.80, 0.07, 0.07, ep::bottom},
    {"BasketBall", 0.25, 0.25, 0.25, ep::bottom},
    {"Bathtub", 1.50, 0.55, 0.75, ep::bottom},
    {"BathtubBasin", 1.20, 0.45, 0.55, ep::on_floor},
    {"Bed", 1.60, 0.60, 2.00, ep::bottom},
    {"Book", 0.20, 0.04, 0.25, ep::bottom},
    {"Bowl", 0.18, 0.08, 0.18, ep::bottom},
    {"Box", 0.35, 0.25, 0.35, ep::bottom},
    {"Bread", 0.25, 0.15, 0.15, ep::bottom},
    {"BreadSliced", 0.12, 0.12, 0.03, ep::bottom},
    {"ButterKnife", 0.20, 0.02, 0.03, ep::bottom},
    {"CD", 0.12, 0.01, 0.12, ep::bottom},
    {"Cabinet", 0.50, 0.45, 0.40, ep::top},
    {"Candle", 0.07, 0.12, 0.07, ep::bottom},
    {"Cart", 0.60, 0.85, 0.45, ep::bottom},
    {"CellPhone", 0.07, 0.01, 0.14, ep::bottom},
    {"Chair", 0.45, 0.45, 0.45, ep::bottom},
    {"Cloth", 0.20, 0.02, 0.20, ep::bottom},
    {"CoffeeMachine", 0.25, 0.35, 0.25, ep::bottom},
    {"CoffeeTable", 1.00, 0.45, 0.60, ep::bottom},
    {"CounterTop", 1.20, 0.06, 0.70, ep::top},
    {"CreditCard", 0.08, 0.01, 0.05, ep::bottom},
    {"Cup", 0.09, 0.12, 0.09, ep::bottom},
    {"Desk", 1.20, 0.75, 0.60, ep::bottom},
    {"DeskLamp", 0.25, 0.50, 0.25, ep::bottom},
    {"DiningTable", 1.20, 0.75, 0.90, ep::bottom},
    {"DishSponge", 0.10, 0.04, 0.07, ep::bottom},
    {"Drawer", 0.45, 0.15, 0.45, ep::top},
    {"Dresser", 1.00, 0.80, 0.50, ep::bottom},
    {"Egg", 0.05, 0.06, 0.05, ep::bottom},
    {"Faucet", 0.10, 0.30, 0.10, ep::centre},  // recorded 0.11–0.39 m above its basin: mid-height, not the base
    {"FloorLamp", 0.40, 1.70, 0.40, ep::bottom},
    {"Fork", 0.20, 0.03, 0.04, ep::bottom},
    {"Fridge", 0.75, 1.35, 0.75, ep::raised},
    {"GarbageCan", 0.30, 0.40, 0.30, ep::bottom},
    {"Glassbottle", 0.08, 0.25, 0.08, ep::bottom},
    {"HandTowel", 0.30, 0.40, 0.05, ep::centre},
    {"HandTowelHolder", 0.30, 0.05, 0.08, ep::centre},
    {"HousePlant", 0.30, 0.50, 0.30, ep::bottom},
    {"Kettle", 0.20, 0.20, 0.20, ep::bottom},
    {"KeyChain", 0.06, 0.02, 0.06, ep::bottom},
    {"Knife", 0.30, 0.03, 0.04, ep::bottom},
    {"Ladle", 0.30, 0.05, 0.08, ep::bottom},
    {"Laptop", 0.35, 0.03, 0.25, ep::bottom},
    {"LaundryHamper", 0.40, 0.60, 0.40, ep::bottom},
    {"Lettuce", 0.20, 0.18, 0.20, ep::bottom},
    {"LettuceSliced", 0.15, 0.10, 0.04, ep::bottom},
    {"Microwave", 0.50, 0.30, 0.40, ep::bottom},
    {"Mug", 0.10, 0.12, 0.10, ep::bottom},
    {"Newspaper", 0.30, 0.02, 0.30, ep::bottom},
    {"Ottoman", 0.60, 0.42, 0.60, ep::bottom},
    {"Pan", 0.30, 0.06, 0.30, ep::bottom},
    {"Pen", 0.15, 0.01, 0.02, ep::bottom},
    {"Pencil", 0.15, 0.01, 0.02, ep::bottom},
    {"PepperShaker", 0.05, 0.10, 0.05, ep::bottom},
    {"Pillow", 0.45, 0.15, 0.45, ep::bottom},
    {"Plate", 0.25, 0.03, 0.25, ep::bottom},
    {"Plunger", 0.15, 0.50, 0.15, ep::bottom},
    {"Pot", 0.25, 0.15, 0.25, ep::bottom},
    {"Potato", 0.10, 0.08, 0.10, ep::bottom},
    {"PotatoSliced", 0.08, 0.08, 0.03, ep::bottom},
    {"RemoteControl", 0.05, 0.02, 0.17, ep::bottom},
    {"Safe", 0.50, 0.50, 0.50, ep::bottom},
    {"SaltShaker", 0.05, 0.10, 0.05, ep::bottom},
    {"Shelf", 0.80, 0.04, 0.40, ep::top},
    {"SideTable", 0.60, 0.65, 0.50, ep::bottom},
    {"Sink", 0.60, 0.06, 0.50, ep::top},
    {"SinkBasin", 0.50, 0.15, 0.40, ep::top},
    {"SoapBar", 0.08, 0.03, 0.05, ep::bottom},
    {"SoapBottle", 0.08, 0.18, 0.08, ep::bottom},
    {"Sofa", 2.00, 0.45, 0.90, ep::bottom},
    {"Spatula", 0.30, 0.03, 0.06, ep::bottom},
    {"Spoon", 0.18, 0.03, 0.04, ep::bottom},
    {"SprayBottle", 0.08, 0.20, 0.08, ep::bottom},
    {"Statue", 0.12, 0.25, 0.12, ep::bottom},
    {"StoveBurner", 0.25, 0.05, 0.25, ep::top},
    {"TeddyBear", 0.25, 0.30, 0.20, ep::bottom},
    {"TennisRacket", 0.30, 0.05, 0.70, ep::bottom},
    {"TissueBox", 0.20, 0.10, 0.12, ep::bottom},
    {"Toaster", 0.30, 0.20, 0.20, ep::bottom},
}};

/// Remaining classes with typical sizes (kept separate so the first table stays readable).
inline constexpr std::array<episode_class_size, 8> episode_class_sizes_more{{
    {"Toilet", 0.45, 0.80, 0.70, ep::bottom},
    {"ToiletPaper", 0.12, 0.12, 0.12, ep::bottom},
    {"ToiletPaperHanger", 0.15, 0.05, 0.10, ep::centre},
    {"TomatoSliced", 0.08, 0.08, 0.02, ep::bottom},
    {"Tomato", 0.09, 0.09, 0.09, ep::bottom},
    {"TVStand", 1.20, 0.50, 0.45, ep::bottom},
    {"Vase", 0.12, 0.25, 0.12, ep::bottom},
    {"WateringCan", 0.30, 0.25, 0.15, ep::bottom},
}};

/// Size used for classes in neither table (a small object), metres.
inline constexpr episode_class_size default_small_size{"", 0.10, 0.10, 0.10, ep::bottom};

/// The size row of class `cls` (the default small size for unlisted classes).
[[nodiscard]] constexpr episode_class_size episode_size_of(class_id cls) noexcept {
  const auto name = film::detail::alfred::class_names[static_cast<std::size_t>(cls)];
  for (const auto& row : episode_class_sizes)
    if (row.name == name) return row;
  for (const auto& row : episode_class_sizes_more)
    if (row.name == name) return row;
  if (name == "WineBottle") return {"WineBottle", 0.08, 0.30, 0.08, ep::bottom};
  return default_small_size;
}

}  // namespace sim::detail

FILM_END_NAMESPACE
