/// @file
/// The agent's configuration and FILM's published presets (FILM_SPEC Table 0).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <film/config.hpp>
#include <film/core/grid_geometry.hpp>
#include <film/core/vocabulary.hpp>
#include <film/planning/traversability.hpp>
#include <film/projection/voxel_projector.hpp>
#include <film/subtask/automaton.hpp>

FILM_BEGIN_NAMESPACE

/// Everything the agent is configured by. Each number is a named field; the defaults (through
/// presets::film_alfred()) are FILM's published configuration.
struct agent_config {
  grid_geometry grid;                 ///< the map: 240 × 240 cells of 5 cm (Table 0)
  double hfov_deg = 60.0;             ///< camera horizontal field of view, degrees (Table 0)
  projector_config projection;        ///< the mapper (FILM_SPEC §1), strided 300 → 150 as FILM does
  planning_config planning;           ///< the navigation planner (§2)
  automaton_config automaton;         ///< the subtask automaton (§5)
  std::size_t search_resample_decisions = 25;  ///< new search goal every this many decisions (`num_local_steps`, §3.1)
  /// Not in FILM (false = FILM). The automaton's test of the space ahead (decision_facts::ahead_free:
  /// SideStep's move, §5.5, and automaton_config::approach_seen_target_moves) also fails where the
  /// navigator remembers a blocked MoveAhead from the agent's cell and heading
  /// (planning_config::avoid_blocked_moves, navigator::move_blocked_before()). FILM's test reads
  /// only the traversable map, so a side step repeats a blocked move, which counts toward ALFRED's
  /// 10-failure limit again.
  bool ahead_free_uses_blocked_moves = false;
  bool use_search_policy = true;      ///< FILM with its semantic search policy; false = uniform on the explorable area
  std::size_t policy_min_steps = 30;  ///< the policy is used only after this many simulator steps (§3.3 step 3)
  double held_object_near_m = 0.5;    ///< while holding an object, depths nearer than this are not mapped (§1.2)
  std::size_t deletion_disk_radius_cells = 4;  ///< disk dilating the goal before a look-around deletion (§1.11)
  std::size_t frame_change_px = 100;  ///< FILM's approximate success: largest changed component > this (§5.6)
  std::uint64_t planner_seed = 1;     ///< seed of the planner's wall-goal draws (§2.7)
  /// pick_two_obj_and_place: after the first object is placed, its cells near the receptacle are
  /// excluded from the object's goal region, so the second pickup looks for another instance. FILM's
  /// ground-truth path has no such rule and may re-pick the placed object (FILM_SPEC §4.6); its
  /// learned path filters detections inside the receptacle's box (§1.10). 0 = off; else the radius
  /// (cells) around the receptacle region within which object cells are excluded.
  std::size_t exclude_placed_radius_cells = 10;
  /// Not in FILM (false = FILM). pick_two_obj_and_place, after the first put: the excluded cells
  /// are exactly those where the object appeared at the put (pixels of its class in the frame after
  /// the put that were not in the frame before, projected by the agent's own depth, camera and
  /// pose) instead of its cells within `exclude_placed_radius_cells` of any receptacle of the class
  /// (which also hides a second object standing on that furniture, e.g. on a dresser above the
  /// drawer), and the interaction target in the frame is never an instance lying there (at least
  /// `same_place_min_overlap` of its pixels within one cell and `same_place_height_tolerance_m` of
  /// where the object was seen at the put). Without it the agent standing at the receptacle sees the object it just
  /// placed and picks it up again (the radius exclusion only changes the map goal).
  bool exclude_placed_from_view = false;
  /// Not in FILM (false: nothing is excluded when the first put left the object out of view).
  /// With `exclude_placed_from_view` and `place_second_with_first`, when the object did not appear
  /// in the frame after pick_two's first put (the receptacle's surface beyond the frame: 28 of the
  /// 124 pick_two annotations of valid_seen with gt perception), an instance of its class whose
  /// pixels mostly project onto the first receptacle — its class's map region connected to where
  /// that receptacle was seen — is the placed object and never the interaction target. Not for the
  /// receptacles FILM opens to place into (closed again, they hide it; a second object standing on
  /// the dresser above a drawer projects onto the drawer's cells: train 2437–2439).
  bool placed_unseen_on_first_receptacle = false;
  /// Not in FILM (false: only the segmenter's labels). Where the object appeared at a put (the
  /// cells `exclude_placed_from_view` and `repick_from_state_receptacle` read) comes from the pixels
  /// of its class in the frame after the put that were not in the frame before and whose colour
  /// changed between the two frames (an instance the segmenter missed on the frame before is not
  /// new); when there are none (the segmenter missed the object in that frame, or it landed mostly
  /// out of view), from the pixels whose colour changed instead.
  bool put_cells_from_frame_change = false;
  /// Not in FILM (false = FILM: the largest instance in view, §5.2). In a heat, cool or clean task,
  /// after the put into the SinkBasin, Microwave or Fridge, the pickup of the object put there takes
  /// only an instance in view whose pixels mostly project onto the cells where the object appeared
  /// at the put (pixels of its class in the frame after the put that were not in the frame before —
  /// with `put_cells_from_frame_change`, only those whose colour changed as well — projected by the
  /// agent's own depth, camera and pose); while none in view does, there is no target in view (any
  /// other instance has not changed state). FILM's rule when the object appeared out of view (see
  /// `walk_around_hidden_put`). Without it the agent may take another instance of the class next to
  /// the receptacle (a second butter knife beside the sink, a slice left on the table).
  bool repick_from_state_receptacle = false;
  /// Not in FILM (false = FILM). After a put into a Fridge or Microwave that left the object out of
  /// view (no pixel of its class appeared: the agent put it in from a solid side of the receptacle,
  /// where the inside cannot be seen), the pickup of that object after the state change keeps to
  /// the receptacle: its goal region is a small disk on another side of the receptacle's centre, at
  /// the agent's distance from it at the put (rotated by 90°, then −90°, then 180°; each side gives
  /// way to the next when its goal is deleted after a look-around), so the agent walks around, and
  /// its target in view is only an instance projecting within 0.75 m of the receptacle's centre.
  /// Without it the consecutive Pickup finds nothing in view and FILM takes another instance of the
  /// class elsewhere (a slice left on the counter) whose state did not change.
  bool walk_around_hidden_put = false;
  /// Not in FILM (0 = FILM: deleted cells stay deleted until the goal changes, FILM_SPEC §1.11).
  /// Once the agent stands farther than this from where it last deleted a region of the current
  /// target (after a look-around that did not bring the interaction), the cells where it sees the
  /// target again are no longer deleted, at most `readmit_deleted_limit` times per target. Without
  /// it a target whose region was reached only through a large goal dilation (§2.7), too far away
  /// to interact with, is never approached again, although the agent sees it on every pass. Metres.
  double readmit_deleted_after_m = 0.0;
  /// Readmissions per target (readmit_deleted_after_m).
  std::size_t readmit_deleted_limit = 2;
  /// Not in FILM (false = FILM). The cells where the frame shows the current target within the
  /// automaton's visibility distance (the test of §5.2 the interaction needs, with
  /// `visibility_capsule_distance` when set) are no longer deleted, wherever the agent stands and
  /// however often. FILM deletes the nearest region of a (FloorLamp, ToggleObjectOn) target at every
  /// look-around decision (§1.11), so a lamp that comes into view one rotation later is visible and
  /// centred but off the map: FILM's approach then waits (LookUp_0) for an execute flag that needs
  /// the region on the map until the step limit. The same happens to any target whose region was
  /// deleted after a look-around and that the agent then sees from where it stands.
  bool readmit_deleted_when_visible = false;
  /// Not in FILM (false = FILM: the nearest region of the receptacle class, §2.4, and its largest
  /// instance in view, §5.2). pick_two_obj_and_place, whose goal needs both objects in one
  /// receptacle: the receptacle the agent opened or put the first object into is remembered (the
  /// pixels of that interaction's mask, projected by the agent's own depth, camera and pose: their
  /// map cells and the heights seen in each), and after the first put the receptacle's goal region
  /// is only its cells within one cell of them, and the interaction target in view the instance
  /// with the most pixels where the first receptacle was seen (`same_place_min_overlap`,
  /// `same_place_height_tolerance_m`); while no instance in view is, none (the goal region
  /// leads back to it). FILM's rules once the region there is deleted after a look-around.
  /// Without it the second object often goes into another drawer or cabinet of the same class.
  bool place_second_with_first = false;
  /// place_second_with_first and exclude_placed_from_view: an instance in view lies where the first
  /// receptacle (or the placed object) was seen when at least this fraction of its pixels (with
  /// depth) do, in [0, 1]. Small: the first view may have shown a corner of a large table or
  /// counter that another viewpoint shows whole (valid_seen 756: 16 % of the coffee table's
  /// pixels), or the edge of a newspaper put down; another instance beside it only touches those
  /// places along a seam.
  double same_place_min_overlap = 0.1;
  /// place_second_with_first and exclude_placed_from_view: a pixel lies where something was seen
  /// when its map cell is within one cell of one of the cells where it was seen and its height
  /// (metres above the floor) within this many metres of the heights seen in that cell. Stacked
  /// shelves and drawers 0.2 m or more apart are then told apart under depth noise of a few
  /// centimetres.
  double same_place_height_tolerance_m = 0.1;
  /// Not in FILM (false = FILM: the largest instance of the class in view, §5.2). When the agent picks
  /// up an instance of the class it has just put the held object into, without a move, turn or look
  /// since that put (pick_and_place_with_movable_recep: the plate, mug or box right after the object
  /// went into it), the target in view is the instance whose pixels overlap the put's interaction
  /// mask most. Without it FILM's consecutive Pickup takes the largest instance in view, which is
  /// often another plate beside the one that holds the object; the goal then lacks the object.
  bool pick_up_receptacle_put_into = false;
  /// Not in FILM (false = FILM: the largest Faucet in view, §5.2). After a put into a SinkBasin, the
  /// Faucet to toggle is the instance in view nearest on the map (mean cell of its pixels,
  /// projected by the agent's depth, camera and pose) to that basin (the put's mask, projected).
  /// Where two sinks stand side by side, FILM's rule may turn on the other sink's faucet, which
  /// washes the other basin (valid_seen 433 under degraded perception).
  bool faucet_nearest_put_basin = false;
  /// Not in FILM (false = FILM: a class is found only through its map channel, §2.4). The current
  /// target's largest instance in each frame is also projected (its pixels by the agent's own depth,
  /// camera and pose) into a sighting plane that counts as the target's region, so a target FILM's
  /// mapping never registers — below the 5 cm obstacle band (a cloth on the floor), too few points
  /// per cell (a small object far away) — can still be approached. Cleared when the target changes
  /// or its region is deleted after a look-around.
  bool target_sighting = false;
  /// Not in FILM (false = FILM, §5.2: the target is visible when the minimum planar depth over its
  /// mask is ≤ the visibility distance). true: that minimum is taken over the distances ALFRED's
  /// visibility test measures (min_capsule_distance(): from the agent's vertical axis, computed from
  /// the agent's own depth, camera model, tracked horizon and `projection.camera_height_m`), so the
  /// agent does not repeat an interaction the environment refuses as "not visible".
  bool visibility_capsule_distance = false;
  /// Not in FILM (empty = FILM, which never opens a receptacle to look inside: "object in a closed
  /// receptacle" is one of the error modes of the paper's Table 3). Receptacle classes the agent
  /// opens to search when the current subtask's target (to pick up, slice, or put something into)
  /// has not been on the map for `search_inside_after_decisions` decisions of that subtask: the
  /// first class of this list that is on the map, can hold the target (ALFRED's compatibility
  /// table) and was not opened to search yet in the episode is opened (an inserted Open subtask,
  /// subtask_automaton::insert_subtask()). If the target is not on the map once it is open, the
  /// agent closes it again; if it is, the agent goes on with the subtask, and after picking the
  /// target up it closes the receptacle when a later subtask opens it (a cool task's fridge). An
  /// inserted Open or Close that does not succeed is given up (search_inside_give_up_decisions).
  /// film+ uses {Fridge, Microwave}: in valid_seen every target FILM never finds because it lies in
  /// a closed receptacle is in one of them (docs/agent.md).
  std::vector<class_id> search_inside_receptacles{};
  /// Decisions of a subtask, with its target not on the map, before search_inside_receptacles applies.
  std::size_t search_inside_after_decisions = 80;
  /// search_inside_receptacles: decisions after which an inserted Open or Close that has not
  /// succeeded is given up (e.g. the receptacle's region was deleted after a look-around), and the
  /// interrupted subtask resumes.
  std::size_t search_inside_give_up_decisions = 60;
  /// search_inside_receptacles: Pickups of the current subtask's target that may fail before the
  /// agent opens a receptacle of that list whose map region touches (within one cell) the target's
  /// region: the target is seen but lies inside the closed receptacle (a mug behind a see-through
  /// door; film::sim hides what closed receptacles hold unless `sim::simulator_options::draw_shut_in`).
  /// 0 = never. film+ uses 2. Neither this nor the unseen-target rule opens a class the agent opened
  /// and has not closed since.
  std::size_t search_inside_after_failed_pickups = 0;
  /// search_inside_after_failed_pickups: classes that rule may open besides
  /// search_inside_receptacles (a spray bottle seen in a closed cabinet). Only the
  /// failed-pickup rule opens them (for a target not seen, search_inside_instances below opens
  /// cabinets and drawers one at a time, much later). film+: {Cabinet, Drawer}.
  std::vector<class_id> failed_pickup_receptacles{};
  /// Not in FILM (empty = none). Receptacle classes with many instances in a room that the agent
  /// opens one instance at a time to search, when the current subtask's target (to pick up or
  /// slice) has not been on the map for `search_instances_after_decisions` decisions of that
  /// subtask and search_inside_receptacles has nothing left to open: an Open of the class is
  /// inserted whose interaction mask leaves out the instances opened to search before (where
  /// their pixels were seen, heights included, so the drawers of one chest stay apart). If the
  /// target is not on the map once the instance is open, the agent closes that instance and opens
  /// the next at once, until the target is on the map or an Open is given up
  /// (search_inside_give_up_decisions: no unsearched instance was reached). film+: {Cabinet,
  /// Drawer} (ALFRED's train trajectories before the rule: of 25 targets never found in a closed
  /// receptacle, 13 were reachable by the expert's plan in film::sim, 12 of them in a cabinet or
  /// a drawer; docs/agent.md).
  std::vector<class_id> search_inside_instances{};
  /// search_inside_instances: decisions of a subtask, with its target not on the map, before the
  /// first instance is opened; more than `reparse_after_decisions` while the agent keeps other
  /// readings of the instruction (reparse_alternatives: a misread class is read again before it is
  /// searched for in cabinets, where an instance of it may well lie).
  std::size_t search_instances_after_decisions = 250;
  /// search_inside_instances: an instance is opened only while the episode has fewer failed
  /// actions than this (ALFRED ends an episode at automaton_config::max_failures, 10): opening
  /// instances one by one collects failures (an Open refused as too far under learned depth, a
  /// blocked move on the way), and a search that ends the episode loses what a longer plain
  /// search may still find. 0 = no limit.
  std::size_t search_instances_below_failures = 7;
  /// Not in FILM (0 = FILM: the episode runs on the parser's one reading of the instruction). With
  /// a parser that ranks its readings (film::NBestInstructionParser) and no ground-truth
  /// instruction, the agent keeps the parser's next `reparse_alternatives` readings that expand
  /// into subtasks and have FILM's class aliases of the first one, and maps their classes too (the
  /// search policy does not see those channels, so until a switch the episode runs as without the
  /// option). When the current subtask's target has not been on the map for
  /// `reparse_after_decisions` decisions of that subtask, the agent goes on with the first kept
  /// reading, most probable first, whose subtasks begin with those completed so far and whose next
  /// target is another class that is on the map (subtask_automaton::replace_template()); it becomes
  /// the episode's instruction. Without it a class misread from the sentence that the scene does not
  /// have (a "table" read as a dining table in a kitchen with counters only, "towel" read as a hand
  /// towel where there is a cloth) is searched for until the step limit. film+ uses 10.
  std::size_t reparse_alternatives = 0;
  /// reparse_alternatives: decisions of a subtask, with its target not on the map, before the agent
  /// changes its reading of the instruction. film+ uses 400, chosen on ALFRED's train episodes
  /// (docs/agent.md: shorter waits also gave up right readings whose target was found later).
  std::size_t reparse_after_decisions = 400;
};

namespace presets {

/// FILM's configuration of the published ALFRED runs with ground-truth depth and segmentation
/// (FILM_SPEC Table 0): 240² map of 5 cm, vision range 100 cells, obstacle band 5–205 cm, explored
/// band −40–360 cm, camera 1.55 m, FOV 60°, frames subsampled 300 → 150 (pixels 1, 3, …), thresholds
/// 1 / 1 / 5, planner with 4×4 obstacle dilation and 0.55 m stop distance, 8×8 search grid resampled
/// every 25 decisions, 1000 steps, 10 failures, success by frame change.
[[nodiscard]] inline agent_config film_alfred() {
  agent_config c;
  c.projection.stride = 2;
  c.projection.stride_offset = 1;
  c.planning.cell_size_m = c.grid.cell_size_m();
  return c;
}

/// FILM's configuration for film::sim: as film_alfred(), but an action's success is the environment's
/// flag instead of FILM's frame-change test (FILM_SPEC §5.6). In AI2-THOR the held object hovers in
/// front of the camera, so a pickup changes thousands of pixels; film::sim does not draw the held
/// object (as FILM masks it, §1.2), so a small object's pickup can change fewer than 100 pixels and
/// the frame-change test would call it a failure.
[[nodiscard]] inline agent_config film_sim() {
  agent_config c = film_alfred();
  c.automaton.success = success_source::environment;
  return c;
}

/// Switches `c`'s mapper to FILM's configuration with learned depth (thresholds 65 / 10, category
/// values below 0.5 zeroed, FILM_SPEC Table 0), keeping its frame stride.
inline void use_learned_depth(agent_config& c) {
  const std::size_t stride = c.projection.stride, offset = c.projection.stride_offset;
  c.projection = projector_config::film_learned_depth();
  c.projection.stride = stride;
  c.projection.stride_offset = offset;
}

/// FILM with learned depth (thresholds 65 / 10, category values below 0.5 zeroed, FILM_SPEC Table 0).
[[nodiscard]] inline agent_config film_alfred_learned_depth() {
  agent_config c = film_alfred();
  use_learned_depth(c);
  return c;
}

/// FILM without its semantic search policy ("random policy" ablation, FILM_SPEC §3.1): the search
/// goal is drawn uniformly over the explorable area (film keeps resampling it every 25 decisions,
/// unlike FILM's code, which never resamples without the policy — a quirk, §9.7).
[[nodiscard]] inline agent_config film_alfred_without_policy() {
  agent_config c = film_alfred();
  c.use_search_policy = false;
  c.planning.semantic_policy = false;
  return c;
}

/// Where the agent's depth comes from, for enable_film_plus().
enum class depth_source {
  ground_truth,  ///< the simulator's depth (FILM's "gt depth" runs)
  learned,       ///< a depth estimator with per-pixel noise (FILM's learned depth; degraded_perception)
};

/// film+'s map side, cells of 5 cm: 16 m instead of FILM's 12 m (240 cells, Table 0). The agent
/// starts at the map's centre, and in 9.1 % of the 1,051 ALFRED trajectories of the data folder
/// (train and valid_seen) the scene's reachable positions reach farther than 5 m from the start
/// (so objects 1 m beyond them fall off FILM's map; 1.2 % beyond 7 m, the 16 m map's reach): such a
/// target is seen but never mapped, and the agent searches for it until the step limit.
inline constexpr std::size_t film_plus_map_cells = 320;

/// film+'s visibility distance with learned depth, metres (FILM: 1.5 = ALFRED's, §5.2). The
/// automaton's test takes the minimum depth over the target mask, and the minimum of many noisy
/// pixels lies a few σ nearer than the surface (degraded_perception's default σ at 1.5 m is 4 cm),
/// so at 1.5 m the agent interacts from where the environment's own 1.5 m test fails.
inline constexpr double film_plus_learned_depth_visibility_m = 1.4;

/// film+'s `planning_config::early_fallback_degree`: the cross-dilation degree at which the relaxed
/// map and the square goal are tried before the cross grows further, 30 cells = 1.5 m, the
/// automaton's visibility distance (FILM_SPEC §5.2) at 5 cm cells. On valid_seen (gt + gt) 26–36
/// gave the same successes; 14 and 20 lost episodes that the cross alone solves (docs/planning.md).
inline constexpr std::size_t film_plus_early_fallback_degree = 30;

/// Turns on film's options that are not FILM's rules (`film_eval --planner film+`; all off in
/// film_alfred()). With `depth = depth_source::learned` also the visibility test at
/// `film_plus_learned_depth_visibility_m` (docs/agent.md). The map: `film_plus_map_cells` square
/// (same cell size). The rules: the planner's
/// `stg_window_fallback` and `turn_on_blocked_diagonal` (docs/planning.md), the automaton's
/// `waive_centring_after_failed_side_steps` = 2, `approach_seen_target_moves` = 4 and `low_target_looks` = 2
/// (docs/subtask.md),
/// `visibility_capsule_distance`, `exclude_placed_from_view` with `put_cells_from_frame_change` and
/// `placed_unseen_on_first_receptacle`, `repick_from_state_receptacle`, `walk_around_hidden_put`, `readmit_deleted_after_m` = 1,
/// `readmit_deleted_when_visible`, `place_second_with_first`, `pick_up_receptacle_put_into`,
/// `faucet_nearest_put_basin`, `target_sighting`, `ahead_free_uses_blocked_moves`,
/// `search_inside_receptacles` = {Fridge, Microwave}
/// with `search_inside_after_failed_pickups` = 2 and `failed_pickup_receptacles` = {Cabinet, Drawer},
/// `search_inside_instances` = {Cabinet, Drawer} after `search_instances_after_decisions` = 250 and
/// below `search_instances_below_failures` = 7,
/// `reparse_alternatives` = 10 after `reparse_after_decisions` = 400 (docs/agent.md), and the planner's
/// `relaxed_obstacle_dilation` = 2, `fallback_from_first_decision`, `stop_when_blocked_near_goal`,
/// `square_goal_fallback` = 18, `early_fallback_degree` = `film_plus_early_fallback_degree`,
/// `avoid_blocked_moves` and `relaxed_keeps_blocked_moves` (docs/planning.md).
inline void enable_film_plus(agent_config& c, depth_source depth = depth_source::ground_truth) {
  c.grid = grid_geometry(film_plus_map_cells, film_plus_map_cells, c.grid.cell_size_m());
  if (depth == depth_source::learned) c.automaton.visibility_distance_m = film_plus_learned_depth_visibility_m;
  c.planning.stg_window_fallback = true;
  c.planning.stop_when_blocked_near_goal = true;
  c.planning.square_goal_fallback = 18;  // 0.9 m; 30 gave the same full split (docs/history/agent.md, ninth session)
  c.planning.relaxed_obstacle_dilation = 2;
  c.planning.early_fallback_degree = film_plus_early_fallback_degree;
  c.planning.fallback_from_first_decision = true;
  c.planning.turn_on_blocked_diagonal = true;
  c.planning.avoid_blocked_moves = true;
  c.planning.relaxed_keeps_blocked_moves = true;
  c.ahead_free_uses_blocked_moves = true;
  c.automaton.waive_centring_after_failed_side_steps = 2;
  c.automaton.approach_seen_target_moves = 4;
  c.automaton.low_target_looks = 2;
  c.visibility_capsule_distance = true;
  c.exclude_placed_from_view = true;
  c.put_cells_from_frame_change = true;
  c.placed_unseen_on_first_receptacle = true;
  c.repick_from_state_receptacle = true;
  c.walk_around_hidden_put = true;
  c.readmit_deleted_after_m = 1.0;
  c.readmit_deleted_when_visible = true;
  c.place_second_with_first = true;
  c.pick_up_receptacle_put_into = true;
  c.faucet_nearest_put_basin = true;
  c.target_sighting = true;
  c.search_inside_receptacles = {alfred_class("Fridge"), alfred_class("Microwave")};
  c.search_inside_after_failed_pickups = 2;
  c.failed_pickup_receptacles = {alfred_class("Cabinet"), alfred_class("Drawer")};
  c.search_inside_instances = {alfred_class("Cabinet"), alfred_class("Drawer")};
  c.reparse_alternatives = 10;
  c.reparse_after_decisions = 400;
}

}  // namespace presets

FILM_END_NAMESPACE
