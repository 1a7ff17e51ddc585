/// @file
/// ALFRED's goal conditions for the 7 task types (FILM_SPEC §6.5, `alfred env/tasks.py`) over a
/// film::sim::scene, and the per-episode and aggregate metrics SR, GC, PLW-SR, PLW-GC (§6.6).
///
/// As in ALFRED, object sets match objectIds by **substring** ("Knife" matches "ButterKnife|…",
/// "Apple" matches the slices "Apple|…|AppleSliced_0"); the object target gets the suffix "Sliced"
/// when `object_sliced`. "O in R" means O lies in/on R directly or through other receptacles
/// (scene::inside). Inactive objects (the whole of a sliced object) take no part.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <film/config.hpp>
#include <film/core/task.hpp>
#include <film/core/vocabulary.hpp>
#include <film/sim/scene.hpp>

FILM_BEGIN_NAMESPACE

namespace sim {

/// Satisfied and total goal conditions of an episode's current state.
struct goal_status {
  std::size_t satisfied = 0;  ///< conditions met
  std::size_t total = 0;      ///< conditions of the task (≥ 1)
  /// ALFRED's success: every condition met.
  [[nodiscard]] bool success() const noexcept { return total > 0 && satisfied == total; }
  /// Goal-condition fraction satisfied / total.
  [[nodiscard]] double fraction() const noexcept {
    return total == 0 ? 0.0 : static_cast<double>(satisfied) / static_cast<double>(total);
  }
  friend bool operator==(const goal_status&, const goal_status&) = default;
};

namespace detail {

/// Active objects whose id contains `name` and that have the property.
template <class Pred>
std::vector<std::int32_t> with_name(const scene& s, std::string_view name, Pred prop) {
  std::vector<std::int32_t> out;
  if (name.empty()) return out;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const scene_object& o = s.objects[i];
    if (o.active && o.id.find(name) != std::string::npos && prop(o)) out.push_back(static_cast<std::int32_t>(i));
  }
  return out;
}

inline bool is_in(const scene& s, std::int32_t o, std::int32_t r) {
  std::size_t hops = 0;
  for (std::int32_t p = s.objects[static_cast<std::size_t>(o)].parent; p >= 0 && hops <= s.objects.size();
       p = s.objects[static_cast<std::size_t>(p)].parent, ++hops)
    if (p == r) return true;
  return false;
}

inline std::string_view name_of(class_id c) { return c == no_class ? std::string_view{} : alfred_class_name(c); }

}  // namespace detail

/// ALFRED's goal conditions of `s.goal` in state `s` (FILM_SPEC §6.5).
/// @param visible predicate `bool(std::int32_t object_index)`: AI2-THOR's `visible` flag, used by
///        look_at_obj_in_light for the lamp (the simulator passes its is_visible()).
template <class Visible>
[[nodiscard]] goal_status goal_conditions(const scene& s, Visible&& visible) {
  const goal_spec& g = s.goal;
  const std::string object = std::string(detail::name_of(g.object_target)) + (g.object_sliced ? "Sliced" : "");
  const auto pickupable = [](const scene_object& o) { return o.pickupable; };
  const auto receptacle = [](const scene_object& o) { return o.is_receptacle(); };
  const auto toggleable = [](const scene_object& o) { return o.toggleable; };
  const auto objs = detail::with_name(s, object, pickupable);
  const auto parents = detail::with_name(s, detail::name_of(g.parent_target), receptacle);
  goal_status st;
  std::size_t sliced_pieces = 0;
  for (std::int32_t p : objs)
    if (s.objects[static_cast<std::size_t>(p)].id.find("Sliced") != std::string::npos) ++sliced_pieces;
  const auto any_in = [&](const std::vector<std::int32_t>& os, const std::vector<std::int32_t>& rs) {
    for (std::int32_t o : os)
      for (std::int32_t r : rs)
        if (detail::is_in(s, o, r)) return true;
    return false;
  };
  const auto in_set = [](const std::vector<std::int32_t>& set, std::int32_t i) {
    return std::find(set.begin(), set.end(), i) != set.end();
  };
  const bool sliced = g.object_sliced;
  switch (g.type) {
    case task_type::pick_and_place_simple:
      st.total = 1 + (sliced ? 1 : 0);
      if (sliced && sliced_pieces >= 1) ++st.satisfied;
      if (any_in(objs, parents)) ++st.satisfied;
      break;
    case task_type::pick_two_obj_and_place: {
      st.total = 2 + (sliced ? 2 : 0);
      if (sliced) st.satisfied += std::min<std::size_t>(sliced_pieces, 2);
      std::size_t best = 0;
      for (std::int32_t r : parents) {
        std::size_t n = 0;
        for (std::int32_t o : objs) n += detail::is_in(s, o, r);
        best = std::max(best, n);
      }
      st.satisfied += std::min<std::size_t>(best, 2);
      break;
    }
    case task_type::look_at_obj_in_light: {
      st.total = 2 + (sliced ? 1 : 0);
      if (sliced && sliced_pieces >= 1) ++st.satisfied;
      if (s.agent.held >= 0 && in_set(objs, s.agent.held)) ++st.satisfied;
      const auto lamps = detail::with_name(s, detail::name_of(g.toggle_target), toggleable);
      for (std::int32_t l : lamps)
        if (s.objects[static_cast<std::size_t>(l)].is_on && visible(l)) {
          ++st.satisfied;
          break;
        }
      break;
    }
    case task_type::pick_clean_then_place_in_recep:
    case task_type::pick_heat_then_place_in_recep:
    case task_type::pick_cool_then_place_in_recep: {
      const auto& set = g.type == task_type::pick_clean_then_place_in_recep  ? s.cleaned
                        : g.type == task_type::pick_heat_then_place_in_recep ? s.heated
                                                                             : s.cooled;
      st.total = 3 + (sliced ? 1 : 0);
      if (sliced && sliced_pieces >= 1) ++st.satisfied;
      bool placed = false, changed = false, both = false;
      for (std::int32_t o : objs) {
        bool in_p = false;
        for (std::int32_t r : parents) in_p = in_p || detail::is_in(s, o, r);
        const bool c = in_set(set, o);
        placed = placed || in_p;
        changed = changed || c;
        both = both || (in_p && c);
      }
      st.satisfied += static_cast<std::size_t>(placed) + static_cast<std::size_t>(changed) + static_cast<std::size_t>(both);
      break;
    }
    case task_type::pick_and_place_with_movable_recep: {
      st.total = 3 + (sliced ? 1 : 0);
      if (sliced && sliced_pieces >= 1) ++st.satisfied;
      const auto movables = detail::with_name(s, detail::name_of(g.mrecep_target), pickupable);
      if (any_in(objs, movables)) ++st.satisfied;
      if (any_in(movables, parents)) ++st.satisfied;
      bool chain = false;
      for (std::int32_t m : movables) {
        bool holds_o = false;
        for (std::int32_t o : objs) holds_o = holds_o || detail::is_in(s, o, m);
        bool in_p = false;
        for (std::int32_t r : parents) in_p = in_p || detail::is_in(s, m, r);
        chain = chain || (holds_o && in_p);
      }
      if (chain) ++st.satisfied;
      break;
    }
  }
  return st;
}

}  // namespace sim

FILM_END_NAMESPACE
