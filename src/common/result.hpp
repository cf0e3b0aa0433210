#pragma once
// What a trial reports: TrialResult and its gait summary, and the one table of its fields
// (kResultFields) from which its transport form (MPI messages, checkpoints) and its JSON
// (`gaitevo eval`, the report page, `gaitevo summary`) are derived.
#include <array>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include <nlohmann/json.hpp>

namespace gaitevo {

// Gait summary over the trial (issue 5): how the robot moved, not only how far.
struct GaitSummary {
  std::string gait_class = "none";  // walk, skate, hop, lunge, shuffle, stand, none
  int steps_left = 0;               // touch-downs of the left foot
  int steps_right = 0;              // touch-downs of the right foot
  double double_support = 0.0;      // fraction of control steps with both feet down
  double flight = 0.0;              // fraction of control steps with no foot down
  double max_tilt_deg = 0.0;        // largest torso tilt from upright, degrees
};

// How a trial went on a course (issue 12; all zero without one, but the gap).
struct CourseSummary {
  int waypoints = 0;                // waypoints of the course (0: no course)
  int reached = 0;                  // waypoints reached in order, within 1 m
  bool completed = false;           // every waypoint reached
  double progress_m = 0.0;          // arc length of the CoM's projection onto the path
  double length_m = 0.0;            // length of the path, start to last waypoint
  double heading_error_deg = 0.0;   // mean |angle| between the CoM velocity (1 s) and the leg
  double obstacle_gap_m = 1.0;      // m: the smallest gap between a limb or the head and a tall
                                    // obstacle while up, at most 1 (obstacle_gap.hpp's cap; also
                                    // without tall obstacles)
};

struct TrialResult {
  double distance_m = 0.0;    // horizontal distance of the centre of mass, start to end/fall
  double forward_m = 0.0;     // progress of the centre of mass along +x
  double speed_mps = 0.0;     // distance_m / duration
  bool fell = false;          // the fall criterion fired
  double fall_time_s = 0.0;   // simulated time of the fall (0 when it did not fall)
  double time_s = 0.0;        // simulated time the trial ran, the hold (fitness.hold_s) included
  int steps = 0;              // physics steps taken
  bool diverged = false;      // status "diverged": NaN or an exploding body
  double fitness = 0.0;       // what the GA maximises (0 when diverged)
  double upright = 0.0;       // mean of cos(torso tilt) over the trial, 0..1
  double excess_tilt = 0.0;   // mean tilt beyond fitness.tilt_limit_deg over the trial, rad
  GaitSummary gait;
  double energy_j = 0.0;            // mechanical work of the joints, |power| integrated, J
  double cost_of_transport = 0.0;   // energy_j / (weight x distance_m); 0 below 1 cm
  CourseSummary course;
  double swing_clearance_m = 0.0;   // mean over the completed steps of the swing foot's highest
                                    // clearance above the terrain, m (0: no step)

  std::string status() const { return diverged ? "diverged" : "ok"; }
};

// ---- the field table ----------------------------------------------------------------

// A field of a TrialResult, as the table's accessor returns it.
using ResultRef = std::variant<double*, int*, bool*, std::string*>;

// The gait classes in their packed order (the packed gait class is an index into it):
// append only, never reorder.
inline constexpr std::string_view kGaitClasses[] = {"none", "stand", "walk", "skate", "hop", "lunge", "shuffle"};
// The status labels of `diverged`: false, true.
inline constexpr std::string_view kStatusLabels[] = {"ok", "diverged"};

// One field: where it lives, what it means, and how each form writes it.
//   packed (pack(), MPI, checkpoints): one double at index `slot`; an int or a flag as its
//     value, a string as its index in `labels`.
//   JSON (result_json): under `json_key` ("" = not written), inside the "gait" object for
//     the gait.* fields, in table order; a number, an integer, a boolean, or for a flag
//     with labels its label, for a string the string.
struct ResultField {
  std::string_view name;       // the member: "fitness", "gait.steps_left"
  std::string_view unit;       // "m", "s", "m/s", "deg", "" ...
  std::string_view help;       // one line
  int slot;                    // index in the packed form: fixed for ever; a new field takes
                               // the next one (kPackedResultSize before it was added)
  std::string_view json_key;   // key in result_json; "" keeps the field out of the JSON
  ResultRef (*ref)(TrialResult&);
  std::span<const std::string_view> labels = {};
};

#define GAITEVO_RESULT_REF(member) [](TrialResult& r) -> ResultRef { return &r.member; }
// Every field, in JSON order. Adding a field: the member above, one row here with the next
// slot. The course.* fields form the JSON's "course" object, written only with a course. The eval JSON's keys and order, and the slots of the first 17 fields, are fixed
// (docs/FORMATS.md, "Trial results").
inline constexpr ResultField kResultFields[] = {
    {"fitness", "", "what the GA maximises (0 when diverged)", 8, "fitness", GAITEVO_RESULT_REF(fitness)},
    {"distance_m", "m", "horizontal distance of the centre of mass, start to end or fall", 0, "distance_m",
     GAITEVO_RESULT_REF(distance_m)},
    {"forward_m", "m", "progress of the centre of mass along +x", 1, "forward_m", GAITEVO_RESULT_REF(forward_m)},
    {"speed_mps", "m/s", "distance_m / trial.duration", 2, "speed_mps", GAITEVO_RESULT_REF(speed_mps)},
    {"fell", "", "the fall criterion fired", 3, "fell", GAITEVO_RESULT_REF(fell)},
    {"fall_time_s", "s", "simulated time of the fall (0 when it did not fall)", 4, "fall_time_s",
     GAITEVO_RESULT_REF(fall_time_s)},
    {"time_s", "s", "simulated time the trial ran, the hold (fitness.hold_s) included", 5, "time_s",
     GAITEVO_RESULT_REF(time_s)},
    {"steps", "", "physics steps taken", 6, "steps", GAITEVO_RESULT_REF(steps)},
    {"diverged", "", "NaN or an exploding body ended the trial; JSON: status ok or diverged", 7, "status",
     GAITEVO_RESULT_REF(diverged), kStatusLabels},
    {"upright", "", "mean cos(torso tilt) over the trial, 0..1", 9, "upright", GAITEVO_RESULT_REF(upright)},
    {"gait.gait_class", "", "walk, skate, hop, lunge, shuffle, stand or none", 10, "class",
     GAITEVO_RESULT_REF(gait.gait_class), kGaitClasses},
    {"gait.steps_left", "", "touch-downs of the left foot", 11, "steps_left", GAITEVO_RESULT_REF(gait.steps_left)},
    {"gait.steps_right", "", "touch-downs of the right foot", 12, "steps_right", GAITEVO_RESULT_REF(gait.steps_right)},
    {"gait.double_support", "", "fraction of control steps with both feet down", 13, "double_support",
     GAITEVO_RESULT_REF(gait.double_support)},
    {"gait.flight", "", "fraction of control steps with no foot down", 14, "flight", GAITEVO_RESULT_REF(gait.flight)},
    {"gait.max_tilt_deg", "deg", "largest torso tilt from upright", 15, "max_tilt_deg",
     GAITEVO_RESULT_REF(gait.max_tilt_deg)},
    {"excess_tilt", "rad", "mean torso tilt beyond fitness.tilt_limit_deg (the tilt penalty's input)", 16, "",
     GAITEVO_RESULT_REF(excess_tilt)},
    {"energy_j", "J", "mechanical work of the joints over the trial (absolute power integrated)", 17, "energy_j",
     GAITEVO_RESULT_REF(energy_j)},
    {"cost_of_transport", "", "energy_j / (total weight x distance_m); 0 below 1 cm", 18, "cost_of_transport",
     GAITEVO_RESULT_REF(cost_of_transport)},
    {"course.waypoints", "", "waypoints of the course (0: no course; JSON: no \"course\" object)", 19, "waypoints",
     GAITEVO_RESULT_REF(course.waypoints)},
    {"course.reached", "", "waypoints reached in order (within 1 m)", 20, "reached", GAITEVO_RESULT_REF(course.reached)},
    {"course.completed", "", "every waypoint reached", 21, "completed", GAITEVO_RESULT_REF(course.completed)},
    {"course.progress_m", "m", "arc length of the centre of mass's projection onto the course path", 22, "progress_m",
     GAITEVO_RESULT_REF(course.progress_m)},
    {"course.length_m", "m", "length of the course path, start to last waypoint", 23, "length_m",
     GAITEVO_RESULT_REF(course.length_m)},
    {"course.heading_error_deg", "deg",
     "mean absolute angle between the CoM velocity (over 1 s) and the current leg, from 3 s after each waypoint",
     24, "heading_error_deg", GAITEVO_RESULT_REF(course.heading_error_deg)},
    {"course.obstacle_gap_m", "m",
     "smallest gap between a limb or the head and a tall obstacle while up, at most 1 (fitness.obstacle_gap_m's input)",
     26, "obstacle_gap_m", GAITEVO_RESULT_REF(course.obstacle_gap_m)},
    {"swing_clearance_m", "m",
     "mean over the completed steps of the swing foot's highest clearance above the terrain (fitness.clearance_m's input)",
     25, "", GAITEVO_RESULT_REF(swing_clearance_m)},
};
#undef GAITEVO_RESULT_REF

// ---- the forms derived from it ------------------------------------------------------

// Doubles in the packed form: one per field.
inline constexpr int kPackedResultSize = static_cast<int>(std::size(kResultFields));
// Doubles in the packed form of the first version (commit 572e9d9, checkpoint format 1):
// a stored result has at least these.
inline constexpr int kPackedResultSizeV1 = 17;

// TrialResult as doubles for MPI messages and checkpoints.
std::array<double, kPackedResultSize> pack(const TrialResult& r);
// Back from the packed form. `packed` may be shorter than kPackedResultSize (a checkpoint
// written before later fields existed): the fields of the missing slots keep their
// defaults. Values beyond kPackedResultSize are ignored; callers check the size.
TrialResult unpack(std::span<const double> packed);

// A packed result as a checkpoint stores it: its length is the number of fields its writer
// knew. Throws DataError unless kPackedResultSizeV1 <= size <= kPackedResultSize (longer:
// written by a newer gaitevo) and packed_result_problem(stored, false) is ""; fields the
// writer did not know keep their defaults.
TrialResult unpack_stored(std::span<const double> stored);

// Why `packed` cannot be a trial's result, "" when it can: an int field that is not a whole
// number in int's range, a flag that is not 0 or 1, a gait class that is no index of
// kGaitClasses; with `require_finite` also a NaN or infinite fitness, or any non-finite value
// of a trial that did not diverge (a diverged trial's values are data). `packed` may be a
// stored prefix (unpack_stored).
std::string packed_result_problem(std::span<const double> packed, bool require_finite);

// The result as the documented JSON object of `gaitevo eval` (docs/FORMATS.md).
nlohmann::ordered_json result_json(const TrialResult& r);

// ---- judging a result ---------------------------------------------------------------

// What counts as walking (issue 5, docs/RESULTS.md): gait class walk, at least
// min_steps_per_foot touch-downs of each foot, the torso never tilted beyond max_tilt_deg,
// no fall in the trial, and at least the target speed.
struct WalkCriterion {
  int min_steps_per_foot = 6;      // touch-downs of each foot
  double max_tilt_deg = 30.0;      // degrees from upright
  double target_speed_mps = 0.94;  // m/s, the paper's walking speed
};
bool walks(const TrialResult& r, const WalkCriterion& c = {});
// The robot neither fell nor diverged.
bool survived(const TrialResult& r);
// How many of `trials` the robot survived (survived) at an average speed (speed_mps, distance
// over time: never negative) of at least min_speed_mps: with 0, every survived trial, the
// share randomize.champion_survival compares; the curriculum's counts at randomize.advance_speed.
std::size_t survivors(std::span<const TrialResult> trials, double min_speed_mps = 0.0);
// "class walk, >= 6 steps per foot, tilt <= 30 deg, no fall, >= 0.94 m/s"
std::string describe(const WalkCriterion& c);

}  // namespace gaitevo
