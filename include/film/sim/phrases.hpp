/// @file
/// The phrase bank of the procedural generator: goal sentences for ALFRED's 7 task types in several
/// phrasings each, with synonyms for objects and receptacles (issue 7 item 5). The phrasings follow
/// the shape of ALFRED's human `task_desc` annotations (imperative, one sentence, often with a
/// trailing period), without copying any annotation.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include <film/config.hpp>
#include <film/core/rng.hpp>
#include <film/core/task.hpp>
#include <film/core/vocabulary.hpp>

FILM_BEGIN_NAMESPACE

namespace sim {

namespace detail {

/// Synonyms for one class: the first entry is the plain name.
struct class_synonyms {
  std::string_view cls;
  std::array<std::string_view, 3> words;  ///< up to 3 names; unused entries are empty
};

inline constexpr std::array<class_synonyms, 56> phrase_synonyms{{
    {"AlarmClock", {"alarm clock", "clock", "alarm"}},
    {"Apple", {"apple", "red apple", "piece of fruit"}},
    {"ArmChair", {"armchair", "arm chair", "chair"}},
    {"BaseballBat", {"baseball bat", "bat", ""}},
    {"BasketBall", {"basketball", "ball", ""}},
    {"BathtubBasin", {"bathtub", "tub", "bath"}},
    {"Bed", {"bed", "mattress", ""}},
    {"Book", {"book", "novel", ""}},
    {"Bowl", {"bowl", "dish", ""}},
    {"Box", {"box", "cardboard box", ""}},
    {"Bread", {"bread", "loaf of bread", "loaf"}},
    {"ButterKnife", {"butter knife", "knife", ""}},
    {"CD", {"CD", "disc", "compact disc"}},
    {"Cabinet", {"cabinet", "cupboard", ""}},
    {"Candle", {"candle", "", ""}},
    {"CellPhone", {"cell phone", "phone", "mobile phone"}},
    {"Cloth", {"cloth", "rag", "towel"}},
    {"CoffeeMachine", {"coffee machine", "coffee maker", ""}},
    {"CoffeeTable", {"coffee table", "low table", "table"}},
    {"CounterTop", {"counter", "countertop", "kitchen counter"}},
    {"CreditCard", {"credit card", "card", ""}},
    {"Cup", {"cup", "glass", ""}},
    {"Desk", {"desk", "work desk", ""}},
    {"DeskLamp", {"desk lamp", "lamp", "light"}},
    {"DiningTable", {"dining table", "table", "kitchen table"}},
    {"DishSponge", {"sponge", "dish sponge", ""}},
    {"Drawer", {"drawer", "", ""}},
    {"Dresser", {"dresser", "chest of drawers", ""}},
    {"Egg", {"egg", "", ""}},
    {"FloorLamp", {"floor lamp", "lamp", "standing lamp"}},
    {"Fridge", {"fridge", "refrigerator", ""}},
    {"GarbageCan", {"garbage can", "trash can", "bin"}},
    {"HandTowel", {"hand towel", "towel", ""}},
    {"Kettle", {"kettle", "tea kettle", ""}},
    {"KeyChain", {"keys", "key chain", "set of keys"}},
    {"Knife", {"knife", "kitchen knife", ""}},
    {"Laptop", {"laptop", "computer", ""}},
    {"Lettuce", {"lettuce", "head of lettuce", ""}},
    {"Microwave", {"microwave", "microwave oven", ""}},
    {"Mug", {"mug", "coffee mug", "cup"}},
    {"Newspaper", {"newspaper", "paper", ""}},
    {"Pan", {"pan", "frying pan", "skillet"}},
    {"Pen", {"pen", "", ""}},
    {"Pencil", {"pencil", "", ""}},
    {"Pillow", {"pillow", "cushion", ""}},
    {"Plate", {"plate", "dish", ""}},
    {"Pot", {"pot", "cooking pot", ""}},
    {"Potato", {"potato", "", ""}},
    {"RemoteControl", {"remote control", "remote", "TV remote"}},
    {"Shelf", {"shelf", "", ""}},
    {"SideTable", {"side table", "end table", "nightstand"}},
    {"SinkBasin", {"sink", "basin", "sink basin"}},
    {"SoapBar", {"bar of soap", "soap", "soap bar"}},
    {"Sofa", {"sofa", "couch", ""}},
    {"SprayBottle", {"spray bottle", "bottle", ""}},
    {"Tomato", {"tomato", "", ""}},
}};

// Templates: {o} object, {p} final receptacle, {m} movable receptacle, {l} lamp; a leading "a slice of"
// is inserted for sliced objects by the caller through {o}.
inline constexpr std::array<std::array<std::string_view, 5>, task_type_count> phrase_templates{{
    {{"Put the {o} on the {p}.", "Place a {o} in the {p}.", "Move the {o} to the {p}", "Take the {o} and put it on the {p}.",
      "Pick up a {o} and leave it in the {p}."}},
    {{"Put two {o}s on the {p}.", "Place both {o}s in the {p}.", "Move two {o}s to the {p}",
      "Take a pair of {o}s and put them on the {p}.", "Put the two {o}s in the {p}."}},
    {{"Look at the {o} under the {l}.", "Examine a {o} by the light of the {l}.", "Pick up the {o} and turn on the {l}.",
      "Hold the {o} and switch on the {l}.", "Inspect the {o} using the {l}."}},
    {{"Put a clean {o} on the {p}.", "Rinse the {o} and place it in the {p}.", "Wash a {o} and put it on the {p}.",
      "Clean the {o}, then move it to the {p}", "Place a washed {o} in the {p}."}},
    {{"Put a heated {o} on the {p}.", "Warm the {o} and place it in the {p}.", "Heat a {o} and put it on the {p}.",
      "Microwave the {o}, then move it to the {p}", "Place a hot {o} in the {p}."}},
    {{"Put a cold {o} on the {p}.", "Chill the {o} and place it in the {p}.", "Cool a {o} and put it on the {p}.",
      "Refrigerate the {o}, then move it to the {p}", "Place a chilled {o} in the {p}."}},
    {{"Put the {m} with the {o} on the {p}.", "Place a {o} in a {m} and put it on the {p}.",
      "Move the {o} in the {m} to the {p}", "Put a {o} into the {m}, then place the {m} in the {p}.",
      "Carry the {o} in a {m} to the {p}."}},
}};

inline std::string lowercase_words(std::string_view cls) {
  std::string out;
  for (std::size_t i = 0; i < cls.size(); ++i) {
    const char ch = cls[i];
    if (ch >= 'A' && ch <= 'Z') {
      if (i > 0) out += ' ';
      out += static_cast<char>(ch - 'A' + 'a');
    } else {
      out += ch;
    }
  }
  return out;
}

}  // namespace detail

/// A name for class `cls` drawn from its synonyms (the lower-cased class name when it has none).
[[nodiscard]] inline std::string phrase_for_class(class_id cls, rng& g) {
  const std::string_view name = alfred_class_name(cls);
  for (const auto& s : detail::phrase_synonyms) {
    if (s.cls != name) continue;
    std::size_t n = 0;
    while (n < s.words.size() && !s.words[n].empty()) ++n;
    return std::string(s.words[static_cast<std::size_t>(uniform_index(g, n))]);
  }
  return detail::lowercase_words(name);
}

/// Number of phrasings per task type in the bank.
inline constexpr std::size_t phrasings_per_task = 5;

/// A goal sentence for a task drawn from the phrase bank (template and synonyms from `g`).
/// @param type the task type. @param object the object class. @param parent the receptacle class.
/// @param mrecep the movable receptacle class. @param lamp the lamp class (each no_class when unused).
/// @param sliced the object is to be sliced ("a slice of …")
[[nodiscard]] inline std::string goal_sentence(task_type type, class_id object, class_id parent, class_id mrecep,
                                               class_id lamp, bool sliced, rng& g) {
  const auto& bank = detail::phrase_templates[static_cast<std::size_t>(type)];
  std::string t(bank[static_cast<std::size_t>(uniform_index(g, bank.size()))]);
  const auto fill = [&t](std::string_view key, const std::string& word) {
    for (std::size_t pos = t.find(key); pos != std::string::npos; pos = t.find(key, pos + word.size()))
      t.replace(pos, key.size(), word);
  };
  std::string o = object == no_class ? std::string("object") : phrase_for_class(object, g);
  if (sliced) o = type == task_type::pick_two_obj_and_place ? o + " slice" : "sliced " + o;
  fill("{o}", o);
  if (parent != no_class) fill("{p}", phrase_for_class(parent, g));
  if (mrecep != no_class) fill("{m}", phrase_for_class(mrecep, g));
  if (lamp != no_class) fill("{l}", phrase_for_class(lamp, g));
  return t;
}

}  // namespace sim

FILM_END_NAMESPACE
