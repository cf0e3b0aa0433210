#pragma once
// Courses (issue 12, the paper's section 5.2): a start pose, waypoints and static box
// obstacles. A course comes from world.course: "none", "random" (generated from
// world.course_seed and the other world.course_* keys: a pure function of them) or a course
// file (jobs/courses/*.toml, docs/FORMATS.md "Course files"), which the configuration embeds
// as its canonical text (course_text) so that a run or a genome file never refers to a path.
// The course stage (CourseTracker) follows the robot along the waypoint polyline during a trial.
#include <array>
#include <deque>
#include <string>
#include <string_view>
#include <vector>

#include "config.hpp"
#include "result.hpp"
#include "state.hpp"
#include "world_spec.hpp"

namespace gaitevo {

// A box standing on the ground, turned about vertical.
struct CourseObstacle {
  double x = 0, y = 0;   // m, centre of its footprint
  double yaw_deg = 0;    // deg, heading of its length axis (+ turns left)
  double length = 0.5;   // m, along yaw_deg
  double width = 0.5;    // m, across
  double height = 0.5;   // m
};

struct Course {
  std::array<double, 3> start{0, 0, 0};            // x m, y m, heading deg (+ left of +x)
  std::vector<std::array<double, 2>> waypoints;    // m, in order; the path starts at start
  std::vector<CourseObstacle> obstacles;

  bool empty() const { return waypoints.empty(); }
  // The polyline start -> waypoints, horizontal, m.
  double length_m() const;
};

// Waypoints are reached within this horizontal distance of the centre of mass (issue 12).
inline constexpr double kWaypointReachM = 1.0;
// Training never draws course seeds at or above this: they are kept for held-out checks.
inline constexpr std::uint64_t kHeldOutCourseSeed = 1000000;

// The prefix of a course's canonical text: a world.course value that is an embedded course.
inline constexpr std::string_view kCourseTextPrefix = "course-1;";

// The configuration of one held-out check (`gaitevo courses`, the champions' regression test):
// the generated course of `seed` (unless the configuration names a course file), one plain
// trial of duration_s, no randomised trials. Validated.
Config course_check_config(Config c, std::uint64_t seed, double duration_s);
// The time a held-out check reports for one trial, s: the fall's, else the trial's end.
double course_check_time_s(const TrialResult& r);

// Whether world.course holds a course read from a file (its canonical text), not "none" or
// "random".
bool course_from_file(const WorldConfig& wc);

// The course a configuration asks for (empty for "none"). A pure function of world.*.
Course course_of(const WorldConfig& wc);
// The generated course of world.course = "random" (docs/MODEL.md, "Courses").
Course generate_course(const WorldConfig& wc);

// The canonical text of a course: one line, every number as the shortest decimal that reads
// back to the same double (parse_course_text(course_text(c)) == c, bit for bit).
std::string course_text(const Course& c);
// Reads a canonical text; throws ConfigError naming the problem.
Course parse_course_text(std::string_view text, const std::string& origin);
// Reads a course file (TOML); throws ConfigError naming the key and the problem.
Course parse_course_toml(const std::string& toml_text, const std::string& origin);
// Why c is not a usable course, "" when it is.
std::string course_problem(const Course& c);

// Adds the course to a scene: obstacles as boxes (role "obstacle", surface 0), waypoints as
// markers, the path as a polyline (role "course").
void add_course(WorldSpec& scene, const Course& c);

// The course stage: which waypoint is next, progress along the polyline and the heading
// error, from the state at the end of each control period. Without a course the goal is a
// point far ahead along the start heading (+x), so heading inputs read a relative compass.
// With a lookahead L > 0 the goal is the point of the path L ahead of the CoM's projection on
// the leg being walked (pure pursuit), continuing onto the next leg, and the waypoint itself
// once the projection is at the leg's end without the waypoint reached.
class CourseTracker {
 public:
  CourseTracker(const Course& c, double control_period, double lookahead_m = 0.0);
  // Before the first step: sets s.goal.
  void start(State& s);
  // At the end of each control period within the trial while the robot is up; updates s.goal
  // and s.walk (both keep their last values in the hold and after a fall).
  void sample(State& s);
  // What s.goal was last set to (the detour planner starts from it).
  const std::array<double, 2>& goal() const { return goal_; }
  bool completed() const { return !course_.empty() && reached_ == int(course_.waypoints.size()); }
  // The course fields of a result (left at their defaults without a course); `end` is the
  // centre of mass where the trial's distance ends (the fall or the end).
  void fill(TrialResult& r, const std::array<double, 3>& end) const;

 private:
  double progress_at(const std::array<double, 3>& com) const;
  std::size_t current_leg() const;
  double along(std::size_t leg, const std::array<double, 2>& com) const;
  std::array<double, 2> goal_from(const std::array<double, 2>& com) const;
  std::array<double, 2> point_at(double arc_m) const;

  Course course_;
  std::vector<std::array<double, 2>> path_;  // start, then the waypoints
  std::vector<double> done_m_;               // path length before each leg
  double control_period_;
  double lookahead_m_;
  std::array<double, 2> goal_{1e3, 0};
  int reached_ = 0;
  double last_reach_time_ = 0.0;
  std::deque<std::array<double, 2>> recent_;   // CoM of the last second, per control period
  double heading_sum_deg_ = 0.0;
  long heading_samples_ = 0;
};

}  // namespace gaitevo
