// Courses (issue 12): generated and read courses, their embedding in the configuration, the
// course stage's progress and heading error, the course sensors, and obstacles in the trial.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>

#include "conditions.hpp"
#include "controller.hpp"
#include "course.hpp"
#include "errors.hpp"
#include "fitness.hpp"
#include "genome.hpp"
#include "sensors.hpp"
#include "terrain.hpp"
#include "test_util.hpp"
#include "trial.hpp"

using namespace gaitevo;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
using Vec2 = std::array<double, 2>;

WorldConfig random_world(std::uint64_t seed, int waypoints = 3, double turn = 60, int obstacles = 5) {
  WorldConfig w;
  w.course = "random";
  w.course_seed = seed;
  w.course_waypoints = waypoints;
  w.course_turn_deg = turn;
  w.course_obstacles = obstacles;
  return w;
}

// Whether the straight segment a-b crosses the obstacle's footprint (a rectangle turned by
// its yaw), tested at 1 cm steps.
bool crosses(const CourseObstacle& o, const Vec2& a, const Vec2& b) {
  const double len = std::hypot(b[0] - a[0], b[1] - a[1]), c = std::cos(o.yaw_deg * kDeg), s = std::sin(o.yaw_deg * kDeg);
  for (double t = 0; t <= len; t += 0.01) {
    const double x = a[0] + (b[0] - a[0]) * t / len - o.x, y = a[1] + (b[1] - a[1]) * t / len - o.y;
    if (std::fabs(c * x + s * y) <= o.length / 2 && std::fabs(-s * x + c * y) <= o.width / 2) return true;
  }
  return false;
}

// The turn (rad, + left) onto each leg from the one before, from the waypoints; entry 0 is the
// first leg's turn from the start heading (+x).
std::vector<double> leg_turns(const Course& c) {
  std::vector<double> turns;
  double heading = 0;
  Vec2 from{0, 0};
  for (const Vec2& w : c.waypoints) {
    const double h = std::atan2(w[1] - from[1], w[0] - from[0]);
    turns.push_back(std::remainder(h - heading, 2 * std::numbers::pi));
    heading = h;
    from = w;
  }
  return turns;
}

// Whether obstacle k crosses the straight line of its leg (leg k mod legs).
bool on_its_leg(const Course& c, std::size_t k) {
  const std::size_t leg = k % c.waypoints.size();
  return crosses(c.obstacles[k], leg == 0 ? Vec2{0, 0} : c.waypoints[leg - 1], c.waypoints[leg]);
}

using gaitevo::test::error_of;

std::string temp_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("gaitevo-course-test-" + name);
  std::ofstream(path) << text;
  return path.string();
}

// A state with the CoM (and torso) at (x, y), heading yaw.
State at(double x, double y, double time, double yaw = 0) { return test::state_at(x, y, time, yaw); }
}  // namespace

// The generated course is what the issue asks for, on many seeds: legs of 4-8 m, turns within
// the bound, tall obstacles of at least 0.5 m and low ones of 2-6 cm, every obstacle across the
// straight line of a leg (so at least 2 when there are 2 or more).
TEST(Course, GeneratedCoursesKeepTheirBounds) {
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const Course c = generate_course(random_world(seed));
    ASSERT_EQ(c.waypoints.size(), 3u);
    ASSERT_EQ(c.obstacles.size(), 5u);
    EXPECT_EQ(course_problem(c), "");
    const std::vector<double> turns = leg_turns(c);
    Vec2 from{0, 0};
    for (std::size_t i = 0; i < c.waypoints.size(); ++i) {
      const Vec2& w = c.waypoints[i];
      const double len = std::hypot(w[0] - from[0], w[1] - from[1]);
      EXPECT_GE(len, 4.0);
      EXPECT_LE(len, 8.0);
      if (i == 0) EXPECT_NEAR(turns[0], 0.0, 1e-12) << "the first leg runs along the start heading";
      else EXPECT_LE(std::fabs(turns[i]), 60 * kDeg + 1e-9);
      from = w;
    }
    int tall = 0;
    for (std::size_t k = 0; k < c.obstacles.size(); ++k) {
      const CourseObstacle& o = c.obstacles[k];
      const bool is_tall = o.height >= 0.5;
      tall += is_tall;
      if (!is_tall) {
        EXPECT_GE(o.height, 0.02);
        EXPECT_LE(o.height, 0.06);
      }
      EXPECT_TRUE(on_its_leg(c, k)) << "seed " << seed << " obstacle " << k;
    }
    EXPECT_LE(tall, 5);
  }
}

// With world.course_turn_min_deg every turn's magnitude lies between the two bounds, turns go
// either way, and the obstacles keep their legs. (At 0, its default, no course changes: the
// recorded held-out courses of tests/results, Champions.WalkTheirHeldOutCoursesAsRecorded,
// guard that bit for bit.)
TEST(Course, ASmallestTurnKeepsEveryTurnBetweenTheBounds) {
  int left = 0, right = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    WorldConfig w = random_world(seed, 4, 90);
    w.course_turn_min_deg = 60.0;
    const Course c = generate_course(w);
    const std::vector<double> turns = leg_turns(c);
    for (std::size_t i = 1; i < turns.size(); ++i) {
      EXPECT_GE(std::fabs(turns[i]), 60 * kDeg - 1e-9) << "seed " << seed << " leg " << i;
      EXPECT_LE(std::fabs(turns[i]), 90 * kDeg + 1e-9) << "seed " << seed << " leg " << i;
      (turns[i] > 0 ? left : right) += 1;
    }
    for (std::size_t k = 0; k < c.obstacles.size(); ++k) EXPECT_TRUE(on_its_leg(c, k)) << "seed " << seed << " obstacle " << k;
  }
  EXPECT_GT(left, 250);
  EXPECT_GT(right, 250);
}

// A generated course is a pure function of the world.course_* keys.
TEST(Course, AGeneratedCourseIsAPureFunctionOfItsKeys) {
  EXPECT_EQ(course_text(generate_course(random_world(7))), course_text(generate_course(random_world(7))));
  EXPECT_NE(course_text(generate_course(random_world(7))), course_text(generate_course(random_world(8))));
  EXPECT_NE(course_text(generate_course(random_world(7))), course_text(generate_course(random_world(7, 4))));
  EXPECT_EQ(generate_course(random_world(7, 3, 60, 0)).obstacles.size(), 0u);
}

// The canonical text reads back bit for bit; a malformed one is refused with the problem named.
TEST(Course, TheCanonicalTextRoundTripsAndBadTextIsNamed) {
  const Course c = generate_course(random_world(3));
  const Course back = parse_course_text(course_text(c), "t");
  EXPECT_EQ(course_text(back), course_text(c));
  ASSERT_EQ(back.obstacles.size(), c.obstacles.size());
  EXPECT_EQ(back.obstacles[2].height, c.obstacles[2].height);
  EXPECT_EQ(back.waypoints[1][1], c.waypoints[1][1]);
  auto refusal = [](const std::string& text) {
    try {
      parse_course_text(text, "t");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal("course-1; start 0 0; waypoints 5 0; obstacles").find("start has 2 numbers"), std::string::npos);
  EXPECT_NE(refusal("course-1; start 0 0 0; waypoints 5 x; obstacles").find("'x' is not a number"), std::string::npos);
  EXPECT_NE(refusal("course-1; start 0 0 0; waypoints 1 0; obstacles").find("legs are at least"), std::string::npos);
  EXPECT_NE(refusal("course-1; start 0 0 0; waypoints; obstacles").find("at least one waypoint"), std::string::npos);
  EXPECT_NE(refusal("course-1; start 0 0 0; waypoints 5 0; obstacles 1 0 0 0 1 1").find("obstacle 1"), std::string::npos);
}

// A course file becomes the configuration's own text: run.toml and genome files carry the
// course, never the path, and read back to the same configuration.
TEST(Course, ACourseFileIsEmbeddedInTheConfiguration) {
  const std::string path = temp_file("a.toml",
                                     "start = [1.0, 0.5, 10]\nwaypoints = [[6.0, 1.0], [9, 4]]\n"
                                     "[[obstacle]]\ncenter = [3.0, 0.7]\nsize = [0.4, 0.5, 0.9]\nyaw_deg = 10\n");
  Config c;
  apply_override(c, "world.course=" + path);
  EXPECT_EQ(c.world.course.rfind(std::string(kCourseTextPrefix), 0), 0u) << c.world.course;
  const std::string toml = to_toml(c);
  EXPECT_EQ(toml.find(path), std::string::npos);
  const Config back = parse_config(toml, "run.toml");
  EXPECT_EQ(back.world.course, c.world.course);
  const Course course = course_of(back.world);
  EXPECT_EQ(course.start[0], 1.0);
  ASSERT_EQ(course.obstacles.size(), 1u);
  EXPECT_EQ(course.obstacles[0].height, 0.9);
  std::filesystem::remove(path);
}

// A path is read relative to the configuration file's folder first.
TEST(Course, ARelativePathIsReadBesideTheConfigurationFile) {
  const auto dir = std::filesystem::temp_directory_path() / "gaitevo-course-test-dir";
  std::filesystem::create_directories(dir / "courses");
  std::ofstream(dir / "courses" / "c.toml") << "waypoints = [[5.0, 0.0]]\n";
  std::ofstream(dir / "job.toml") << "[world]\ncourse = \"courses/c.toml\"\n";
  const Config c = load_config((dir / "job.toml").string());
  EXPECT_EQ(course_of(c.world).waypoints.size(), 1u);
  std::filesystem::remove_all(dir);
}

TEST(Course, BadCourseFilesAndKeysAreRefusedWithTheProblemNamed) {
  auto refusal = [](const std::string& assignment) {
    Config c;
    try {
      apply_override(c, assignment);
      validate(c);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal("world.course=/nonexistent/c.toml").find("world.course"), std::string::npos);
  const std::string unknown = temp_file("b.toml", "waypoints = [[5.0, 0.0]]\nspeed = 3\n");
  EXPECT_NE(refusal("world.course=" + unknown).find("unknown key 'speed'"), std::string::npos);
  const std::string short_leg = temp_file("c.toml", "waypoints = [[0.5, 0.0]]\n");
  EXPECT_NE(refusal("world.course=" + short_leg).find("legs are at least"), std::string::npos);
  const std::string bad_size = temp_file("d.toml", "waypoints = [[5.0, 0.0]]\n[[obstacle]]\ncenter = [1, 1]\nsize = [1, 1]\n");
  EXPECT_NE(refusal("world.course=" + bad_size).find("obstacle 1.size"), std::string::npos);
  EXPECT_NE(refusal("fitness.measure=course").find("needs a course"), std::string::npos);
  EXPECT_NE(refusal("world.course_turn_min_deg=70").find("world.course_turn_min_deg"), std::string::npos);
  EXPECT_NE(refusal("world.course_turn_min_deg=70").find("above world.course_turn_deg = 60"), std::string::npos);
  const std::string far = temp_file("f.toml", "waypoints = [[50000.0, 0.0]]\n");
  EXPECT_NE(refusal("world.course=" + far).find("within 10 km"), std::string::npos);
  const std::string dir = std::filesystem::path(far).parent_path().string();
  EXPECT_NE(refusal("world.course=" + dir).find("not a regular file"), std::string::npos);
  for (const std::string& p : {unknown, short_leg, bad_size, far}) std::filesystem::remove(p);
}

// The course stage: progress is the arc length of the CoM's projection on the path, a
// waypoint counts within 1 m, and the heading error is the angle of the CoM's motion from the
// leg, from 3 s after each waypoint.
TEST(Course, TheTrackerMeasuresProgressWaypointsAndHeadingError) {
  Course c;
  c.waypoints = {{5, 0}, {5, 5}};
  const double period = 0.01;
  CourseTracker straight(c, period);
  State s = at(0, 0, 0);
  straight.start(s);
  EXPECT_EQ(s.goal, (Vec2{5, 0}));
  // 1 m/s along the first leg, then up the second.
  int k = 0;
  for (; k * period <= 4.5; ++k) {
    s = at(k * period, 0, k * period);
    straight.sample(s);
  }
  EXPECT_EQ(s.goal, (Vec2{5, 5})) << "the first waypoint is reached 1 m before it";
  for (double y = 0.0; y <= 4.5; y += period, ++k) {
    s = at(5, y, k * period);
    straight.sample(s);
  }
  TrialResult r;
  straight.fill(r, s.com);
  EXPECT_EQ(r.course.waypoints, 2);
  EXPECT_EQ(r.course.reached, 2);
  EXPECT_TRUE(r.course.completed);
  EXPECT_DOUBLE_EQ(r.course.length_m, 10.0);
  EXPECT_DOUBLE_EQ(r.course.progress_m, 10.0);
  EXPECT_LT(r.course.heading_error_deg, 1e-6);

  // Walking 30 deg off the first leg: the error is 30 deg, progress the projection.
  CourseTracker off(c, period);
  for (k = 0; k * period <= 4.0; ++k) {
    s = at(k * period * std::cos(30 * kDeg), k * period * std::sin(30 * kDeg), k * period);
    off.sample(s);
  }
  TrialResult o;
  off.fill(o, s.com);
  EXPECT_EQ(o.course.reached, 0);
  EXPECT_FALSE(o.course.completed);
  EXPECT_NEAR(o.course.heading_error_deg, 30.0, 1e-6);
  EXPECT_NEAR(o.course.progress_m, s.com[0], 1e-12);
}

// controller.heading_lookahead_m: the goal is the path L ahead of the CoM's projection on the
// leg being walked, onto the next leg near a waypoint, and the waypoint itself once the robot
// is past the leg's end without having reached it.
TEST(Course, TheLookaheadGoalFollowsThePathAndFallsBackToAMissedWaypoint) {
  Course c;
  c.waypoints = {{5, 0}, {5, 5}};
  CourseTracker t(c, 0.01, 1.5);
  State s = at(0, 0, 0);
  t.start(s);
  EXPECT_EQ(s.goal, (Vec2{1.5, 0}));
  s = at(2, 0.4, 0.01);  // off the line: the goal stays on it, ahead of the projection
  t.sample(s);
  EXPECT_NEAR(s.goal[0], 3.5, 1e-12);
  EXPECT_NEAR(s.goal[1], 0.0, 1e-12);
  s = at(3.9, -1.2, 0.02);  // 1.1 m before the corner, not yet within 1 m of it: the next leg
  t.sample(s);
  EXPECT_NEAR(s.goal[0], 5.0, 1e-12);
  EXPECT_NEAR(s.goal[1], 0.4, 1e-12);
  s = at(6.5, -1.0, 0.03);  // past the leg's end, 1.8 m from the waypoint: back to it
  t.sample(s);
  EXPECT_EQ(s.goal, (Vec2{5, 0}));
  s = at(5.5, 0.5, 0.04);  // reached: the second leg, 1.5 m ahead of the projection (y = 0.5)
  t.sample(s);
  EXPECT_NEAR(s.goal[0], 5.0, 1e-12);
  EXPECT_NEAR(s.goal[1], 2.0, 1e-12);
  s = at(5, 3.8, 0.05);  // 1.2 m from the last waypoint: the path's end clamps the goal
  t.sample(s);
  EXPECT_EQ(s.goal, (Vec2{5, 5}));
}

// Without a course the heading inputs read a relative compass (the goal far ahead along +x);
// the bearing is + to the left and flips sign in the mirror; foot roll flips, rays swap.
TEST(Course, CourseSensorsReadTheBearingAndMirrorAsTheIssueSays) {
  Config cfg;
  cfg.controller.heading_inputs = cfg.controller.foot_angle_inputs = true;
  cfg.controller.range_rays = 3;
  const RobotSpec spec = make_robot_spec(cfg);
  auto index = [&](const std::string& n) {
    for (std::size_t i = 0; i < spec.sensors.size(); ++i)
      if (spec.sensors[i].name == n) return i;
    ADD_FAILURE() << "no sensor " << n;
    return std::size_t(0);
  };
  State s = at(0, 0, 0);
  s.goal = {3, 3};
  EXPECT_NEAR(spec.sensors[index("goal_sin")].read(s), std::sin(45 * kDeg), 1e-12);
  EXPECT_NEAR(spec.sensors[index("goal_cos")].read(s), std::cos(45 * kDeg), 1e-12);
  EXPECT_EQ(spec.sensors[index("goal_sin")].mirror_sign, -1.0);
  EXPECT_EQ(spec.sensors[index("goal_cos")].mirror_sign, 1.0);
  EXPECT_EQ(spec.sensors[index("l_foot_roll")].mirror, int(index("r_foot_roll")));
  EXPECT_EQ(spec.sensors[index("l_foot_roll")].mirror_sign, -1.0);
  EXPECT_EQ(spec.sensors[index("l_foot_pitch")].mirror_sign, 1.0);
  EXPECT_EQ(spec.sensors[index("ray_0")].mirror, int(index("ray_2")));
  EXPECT_EQ(spec.sensors[index("ray_1")].mirror, int(index("ray_1")));
  CourseTracker none(Course{}, 0.01);
  none.start(s);
  EXPECT_NEAR(spec.sensors[index("goal_sin")].read(s), 0.0, 1e-12);
}

// controller.heading_reference = "walk": the bearing is measured from the direction walked in
// the last second (State::walk), not the torso's heading; with under 5 cm walked it falls back
// on the torso's heading, and "torso" ignores the walk.
TEST(Course, TheWalkReferenceMeasuresTheBearingFromTheDirectionWalked) {
  Config cfg;
  cfg.controller.heading_inputs = true;
  auto goal_sin = [&](const std::string& reference, const std::array<double, 2>& walk) {
    cfg.controller.heading_reference = reference;
    const RobotSpec spec = make_robot_spec(cfg);
    State s = at(0, 0, 0, 30 * kDeg);  // the torso faces 30 deg left
    s.goal = {3, 3};                   // the goal at 45 deg
    s.walk = walk;
    for (const SensorSpec& row : spec.sensors)
      if (row.name == "goal_sin") return row.read(s);
    ADD_FAILURE() << "no goal_sin";
    return 0.0;
  };
  EXPECT_NEAR(goal_sin("torso", {0.5, 0.0}), std::sin(15 * kDeg), 1e-12);
  EXPECT_NEAR(goal_sin("walk", {0.5, 0.0}), std::sin(45 * kDeg), 1e-12) << "walking along +x";
  EXPECT_NEAR(goal_sin("walk", {0.0, -0.5}), std::sin(135 * kDeg), 1e-12) << "walking along -y";
  EXPECT_NEAR(goal_sin("walk", {0.03, 0.0}), std::sin(15 * kDeg), 1e-12) << "3 cm: the torso's heading";
}

// The course stage sets State::walk to the CoM's displacement over the last second, with or
// without a course.
TEST(Course, TheCourseStageSetsTheDisplacementOfTheLastSecond) {
  for (const Course& c : {Course{}, [] {
         Course k;
         k.waypoints = {{10, 0}};
         return k;
       }()}) {
    CourseTracker t(c, 0.1);
    State s = at(0, 0, 0);
    t.start(s);
    for (int k = 0; k <= 15; ++k) {
      s.com = {0.1 * k, 0.02 * k, 1};
      t.sample(s);
    }
    EXPECT_NEAR(s.walk[0], 1.0, 1e-12) << c.waypoints.size() << " waypoints";  // 10 periods of 0.1 s
    EXPECT_NEAR(s.walk[1], 0.2, 1e-12);
  }
}

// The rays see obstacles, not the ground: nothing reads -1, a box ahead shortens the middle
// ray, a box on the left only the left ray.
TEST(Course, RangeRaysSeeObstaclesAheadAndToTheSide) {
  Config cfg;
  cfg.controller.range_rays = 3;
  cfg.controller.range_fov_deg = 90;
  const RobotSpec spec = make_robot_spec(cfg);
  State s;
  s.bodies.resize(spec.bodies.size());
  s.bodies[std::size_t(spec.torso)].pos = spec.bodies[std::size_t(spec.torso)].pos;
  auto scan = [&](const Course& c) {
    const RangeFinder rays(spec, make_world_spec(cfg, c), cfg.controller);
    rays.scan(s);
    return s.ranges;
  };
  Course empty;
  empty.waypoints = {{10, 0}};
  EXPECT_EQ(scan(empty), (std::vector<double>{-1, -1, -1}));
  Course ahead = empty;
  ahead.obstacles = {{3.0, 0.0, 0, 0.4, 0.6, 1.0}};
  const std::vector<double> a = scan(ahead);
  EXPECT_EQ(a[0], -1.0);
  EXPECT_GT(a[1], -1.0);
  EXPECT_EQ(a[2], -1.0);
  Course left = empty;
  left.obstacles = {{2.2, 2.2, 0, 0.6, 0.6, 1.0}};
  const std::vector<double> l = scan(left);
  EXPECT_EQ(l[0], -1.0);
  EXPECT_EQ(l[1], -1.0);
  EXPECT_GT(l[2], -1.0) << "ray 2 is the leftmost";
}

// Any body but the feet touching an obstacle is a fall, whatever trial.fall_on_body_contact
// says; the same robot beside the obstacle stands.
TEST(Course, TouchingAnObstacleWithTheBodyIsAFall) {
  Config cfg;
  cfg.controller.output_mapping = "rest";
  cfg.trial.duration = 1.0;
  cfg.trial.fall_on_body_contact = false;
  const RobotSpec spec = make_robot_spec(cfg);
  const Genes still(std::size_t(topology_for(spec).gene_count()), 0.5);
  cfg.world.course = "course-1; start 0 0 0; waypoints 8 0; obstacles 0.2 0 0 0.2 2 3";
  const TrialResult touching = run_trial(spec, still, cfg);
  EXPECT_TRUE(touching.fell);
  EXPECT_LE(touching.fall_time_s, 0.05);
  cfg.world.course = "course-1; start 0 0 0; waypoints 8 0; obstacles 3 0 0 0.3 2 1.5";
  EXPECT_FALSE(run_trial(spec, still, cfg).fell);
}

// Feet standing on a low obstacle's top count as foot contact, not as a fall.
TEST(Course, FeetOnALowObstacleAreFootContact) {
  Config cfg;
  cfg.controller.output_mapping = "rest";
  cfg.trial.duration = 1.0;
  const RobotSpec spec = make_robot_spec(cfg);
  const Genes still(std::size_t(topology_for(spec).gene_count()), 0.5);
  // A 2 cm board under both feet: the robot starts 2 cm into it and is pushed up onto it.
  cfg.world.course = "course-1; start 0 0 0; waypoints 8 0; obstacles 0.1 0 0 1 1.2 0.02";
  TrialRecording rec;
  rec.want_trace = true;
  const TrialResult r = run_trial(spec, still, cfg, &rec);
  EXPECT_FALSE(r.fell);
  EXPECT_GT(r.time_s, 0.99);
  ASSERT_FALSE(rec.trace.empty());
  for (const char* foot : {"l_contact", "r_contact"}) {
    const auto col = std::find(rec.trace_columns.begin(), rec.trace_columns.end(), foot);
    ASSERT_NE(col, rec.trace_columns.end()) << foot;
    EXPECT_EQ(rec.trace.back()[std::size_t(col - rec.trace_columns.begin())], 1.0) << foot;
  }
}

// With a course the trial reports the "course" block; without one the JSON has none, and a
// course trial of the same genome is reproducible bit for bit.
TEST(Course, TheResultCarriesTheCourseOnlyWithACourse) {
  Config cfg;
  cfg.controller.output_mapping = "rest";
  cfg.trial.duration = 2.0;
  const RobotSpec spec = make_robot_spec(cfg);
  const Genes g = random_genes(topology_for(spec).gene_count(), 4);
  EXPECT_FALSE(result_json(run_trial(spec, g, cfg)).contains("course"));
  cfg.world.course = "random";
  cfg.world.course_seed = 12;
  const TrialResult a = run_trial(spec, g, cfg), b = run_trial(spec, g, cfg);
  EXPECT_EQ(pack(a), pack(b));
  const auto j = result_json(a);
  ASSERT_TRUE(j.contains("course"));
  EXPECT_EQ(j["course"]["waypoints"], 3);
  EXPECT_DOUBLE_EQ(j["course"]["length_m"].get<double>(), generate_course(cfg.world).length_m());
}

// fitness.heading_weight scales a course trial's fitness by exp(-weight x its mean heading
// error in rad): a straighter walk of the same progress scores more, 0 leaves it as it was;
// without the course measure the key is refused by name.
TEST(Course, TheHeadingWeightDiscountsProgressByTheHeadingError) {
  TrialResult r = test::course_trial(12.0);
  FitnessConfig fc;
  fc.measure = "course";
  const auto fitness_at = [&](double error_deg, double weight) {
    r.course.heading_error_deg = error_deg;
    fc.heading_weight = weight;
    return trial_fitness(r, fc, 20.0);
  };
  EXPECT_EQ(fitness_at(20.0, 0.0), 12.0);
  EXPECT_NEAR(fitness_at(10.0, 2.0), 12.0 * 0.705347, 1e-5);  // 10 deg at w = 2 costs 29.5%
  EXPECT_GT(fitness_at(5.0, 2.0), fitness_at(15.0, 2.0));
  // A fall: the survival power's discount and the heading's multiply.
  r.fell = true;
  r.fall_time_s = 10.0;
  fc.survival_power = 1.0;
  EXPECT_NEAR(fitness_at(10.0, 2.0), 12.0 * 0.5 * 0.705347, 1e-5);
  r.fell = false;
  fc.survival_power = 0.0;
  Config cfg;
  cfg.fitness.heading_weight = 2.0;
  EXPECT_NE(error_of(cfg).find("fitness.heading_weight"), std::string::npos);
  cfg.fitness.measure = "course";
  cfg.world.course = "random";
  EXPECT_EQ(error_of(cfg), "");
}

// fitness.heading_free_deg puts a hinge in the heading term: an error up to it costs nothing,
// the excess is weighed as the whole error was (0 keeps the old term); without the heading
// weight it is refused by name.
TEST(Course, AFreeHeadingErrorWeighsOnlyTheExcess) {
  TrialResult r = test::course_trial(12.0);
  FitnessConfig fc;
  fc.measure = "course";
  fc.heading_weight = 2.0;
  const auto fitness_at = [&](double error_deg, double free_deg) {
    r.course.heading_error_deg = error_deg;
    fc.heading_free_deg = free_deg;
    return trial_fitness(r, fc, 20.0);
  };
  EXPECT_EQ(fitness_at(4.0, 5.0), 12.0);
  EXPECT_EQ(fitness_at(5.0, 5.0), 12.0);
  // At 0 free the term is the old one, bit for bit.
  EXPECT_EQ(fitness_at(10.0, 0.0), 12.0 * std::exp(-2.0 * 10.0 * std::numbers::pi / 180.0));
  EXPECT_DOUBLE_EQ(fitness_at(15.0, 5.0), fitness_at(10.0, 0.0));
  EXPECT_GT(fitness_at(8.0, 5.0), fitness_at(12.0, 5.0));
  Config cfg;
  cfg.fitness.measure = "course";
  cfg.world.course = "random";
  cfg.fitness.heading_free_deg = 5.0;
  const std::string msg = error_of(cfg);
  EXPECT_NE(msg.find("fitness.heading_free_deg"), std::string::npos) << msg;
  EXPECT_NE(msg.find("fitness.heading_weight"), std::string::npos) << msg;
  cfg.fitness.heading_weight = 2.0;
  EXPECT_EQ(error_of(cfg), "");
}

// Training and validation draw their courses below the held-out seeds, a different one per
// trial; the plain trial keeps the configuration's own.
TEST(Course, TrainingDrawsCoursesBelowTheHeldOutSeeds) {
  Config cfg;
  cfg.world.course = "random";
  cfg.world.course_seed = 5;
  cfg.randomize.trials = 4;
  std::set<std::uint64_t> seen;
  for (int gen = 1; gen <= 20; ++gen)
    for (int t = 0; t < 4; ++t) {
      const Config c = task_config(cfg, {TrialKind::Training, gen, t});
      EXPECT_LT(c.world.course_seed, kHeldOutCourseSeed);
      seen.insert(c.world.course_seed);
    }
  EXPECT_GT(seen.size(), 70u);
  // Under a ramp the training courses grow: half way, half the turn and half the obstacles.
  cfg.randomize.ramp_generations = 10;
  const Config half = task_config(cfg, {TrialKind::Training, 5, 0});
  EXPECT_EQ(half.world.course_turn_deg, 30.0);
  cfg.world.course_turn_min_deg = 40;
  EXPECT_EQ(task_config(cfg, {TrialKind::Training, 5, 0}).world.course_turn_min_deg, 20.0);
  cfg.world.course_turn_min_deg = 0;
  EXPECT_EQ(half.world.course_obstacles, 3);
  EXPECT_EQ(task_config(cfg, {TrialKind::Training, 10, 0}).world.course_obstacles, 5);
  EXPECT_EQ(task_config(cfg, {TrialKind::Validation, 0, 2}).world.course_obstacles, 5);
  EXPECT_LT(task_config(cfg, {TrialKind::Validation, 0, 3}).world.course_seed, kHeldOutCourseSeed);
  EXPECT_EQ(task_config(cfg, {TrialKind::Validation, 0, 0}).world.course_seed, 5u);
}

// The recording carries the course's scene to the replay: obstacles, waypoints and the path.
TEST(Course, TheScenesObstaclesAndWaypointsReachTheRecording) {
  Config cfg;
  cfg.trial.duration = 0.1;
  cfg.world.course = "random";
  cfg.world.course_seed = 2;
  const RobotSpec spec = make_robot_spec(cfg);
  TrialRecording rec;
  rec.want_frames = true;
  run_trial(spec, Genes(std::size_t(topology_for(spec).gene_count()), 0.5), cfg, &rec);
  int boxes = 0;
  for (const StaticGeom& g : rec.world.geoms) boxes += g.role == "obstacle";
  EXPECT_EQ(boxes, 5);
  EXPECT_EQ(rec.world.markers.size(), 3u);
  ASSERT_EQ(rec.world.polylines.size(), 1u);
  EXPECT_EQ(rec.world.polylines[0].points.size(), 4u);
}

// Lean in a body's own heading frame: a torso facing +y (yaw 90 deg) that leans forward reads
// pitch, not roll (the world-frame pitch_of reads it as roll); at yaw 0 both agree.
TEST(Course, HeadingFrameLeanFollowsTheBodysHeading) {
  auto leaning = [](double yaw, double lean) {
    // R = Rz(yaw) * Ry(lean): forward lean about the body's lateral axis.
    const double cy = std::cos(yaw), sy = std::sin(yaw), cl = std::cos(lean), sl = std::sin(lean);
    return std::array<double, 9>{cy * cl, -sy, cy * sl, sy * cl, cy, sy * sl, -sl, 0, cl};
  };
  const auto R = leaning(90 * kDeg, 10 * kDeg);
  EXPECT_NEAR(heading_pitch_of(R), 10 * kDeg, 1e-12);
  EXPECT_NEAR(heading_roll_of(R), 0.0, 1e-12);
  EXPECT_NEAR(std::fabs(roll_of(R)), 10 * kDeg, 1e-12) << "the world frame reads the lean as roll";
  const auto R0 = leaning(0, 10 * kDeg);
  EXPECT_EQ(heading_pitch_of(R0), pitch_of(R0));
  EXPECT_EQ(heading_roll_of(R0), roll_of(R0));
}

// A robot standing still has no heading to compare: no heading error is counted.
TEST(Course, StandingStillCountsNoHeadingError) {
  Course c;
  c.waypoints = {{5, 5}};
  CourseTracker t(c, 0.01);
  State s = at(0, 0, 0);
  for (int k = 0; k < 600; ++k) {
    s = at(0, 0, k * 0.01);
    t.sample(s);
  }
  TrialResult r;
  t.fill(r, s.com);
  EXPECT_EQ(r.course.heading_error_deg, 0.0);
  EXPECT_EQ(r.course.progress_m, 0.0);
}

// Courses stand on flat ground; a slope with a course is refused naming the key.
TEST(Course, ACourseOnASlopeIsRefused) {
  Config c;
  c.world.course = "random";
  c.world.slope_deg = 3;
  try {
    validate(c);
    FAIL() << "a course on a slope";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("world.course"), std::string::npos) << e.what();
  }
}

namespace {
// A 3-s trial of a genome that only stands (rest mapping, zero weights) under the balance
// reflex, with the steering reflex capped at 20 deg; the caller sets its gains and sensors.
Config standing_with_reflexes() {
  Config cfg;
  cfg.controller.output_mapping = "rest";
  cfg.controller.posture_kp = 2.0;
  cfg.controller.posture_kd = 0.3;
  cfg.controller.steer_max_deg = 20;
  cfg.trial.duration = 3.0;
  return cfg;
}

// The controller's inputs and outputs per control step of cfg's trial of the standing genome;
// the result in *result when given.
TrialRecording standing_io(const Config& cfg, TrialResult* result = nullptr) {
  const RobotSpec spec = make_robot_spec(cfg);
  const Genes still(std::size_t(topology_for(spec).gene_count()), 0.5);
  TrialRecording rec;
  rec.want_io = true;
  const TrialResult r = run_trial(spec, still, cfg, &rec);
  if (result) *result = r;
  return rec;
}

// The torso's heading (deg) at the end of cfg's trial of the standing genome; the result, for
// its fall, in *result when given.
double final_heading_deg(const Config& cfg, TrialResult* result = nullptr) {
  const TrialRecording rec = standing_io(cfg, result);
  return rec.io.empty() ? 0.0 : yaw_of(rec.io.back().torso_rot) / kDeg;
}

// The torso's heading (deg) at the end of a 3-s trial of a genome that only stands, on a
// course whose first waypoint is 8 m away at `bearing_deg`, with the steering reflex's gain.
double heading_after_standing(double bearing_deg, double steer_gain) {
  Config cfg = standing_with_reflexes();
  cfg.controller.heading_inputs = true;
  cfg.controller.heading_frame = true;
  cfg.controller.steer_gain = steer_gain;
  const double b = bearing_deg * kDeg;
  cfg.world.course = "course-1; start 0 0 0; waypoints " + std::to_string(8 * std::cos(b)) + " " +
                     std::to_string(8 * std::sin(b)) + "; obstacles";
  TrialResult r;
  const double heading = final_heading_deg(cfg, &r);
  EXPECT_FALSE(r.fell);
  return heading;
}
}  // namespace

// The steering reflex turns the body toward the waypoint over the stance feet: a robot that
// only stands faces a waypoint on its left after a few seconds, and one on its right; without
// the reflex it keeps facing forward.
TEST(Course, TheSteeringReflexTurnsTowardTheWaypointEitherWay) {
  // Standing still, the robot's heading drifts by a degree or two in 3 s.
  const double drift = heading_after_standing(90, 0.0);
  EXPECT_NEAR(drift, 0.0, 3.0);
  EXPECT_EQ(heading_after_standing(-90, 0.0), drift);
  EXPECT_GT(heading_after_standing(90, 1.0), drift + 10.0);
  EXPECT_LT(heading_after_standing(-90, 1.0), drift - 10.0);
}

// The range rays turn it away from an obstacle ahead on its right, toward the left.
TEST(Course, TheAvoidanceReflexTurnsAwayFromWhatTheRaysSee) {
  Config cfg = standing_with_reflexes();
  cfg.controller.range_rays = 5;
  cfg.controller.avoid_gain = 1.0;
  auto heading = [&](const std::string& course) {
    cfg.world.course = course;
    return final_heading_deg(cfg);
  };
  const double clear = heading("course-1; start 0 0 0; waypoints 8 0; obstacles");
  EXPECT_GT(heading("course-1; start 0 0 0; waypoints 8 0; obstacles 2.5 -1.0 0 0.4 1.0 1.0"), clear + 5.0);
  EXPECT_LT(heading("course-1; start 0 0 0; waypoints 8 0; obstacles 2.5 1.0 0 0.4 1.0 1.0"), clear - 5.0);
}

// The trial passes controller.heading_lookahead_m to the course stage: on a course that turns
// left 3 m ahead, a 5-m lookahead points the first reading 2 m up the second leg (bearing
// atan2(2, 3) = 33.7 deg, sin 0.555), where the waypoint itself is straight ahead.
TEST(Course, TheTrialsHeadingInputsReadTheLookaheadPoint) {
  Config cfg = standing_with_reflexes();
  cfg.controller.heading_inputs = true;
  cfg.trial.duration = 0.05;
  cfg.world.course = "course-1; start 0 0 0; waypoints 3 0, 3 3; obstacles";
  auto first_goal_sin = [&](double lookahead_m) {
    cfg.controller.heading_lookahead_m = lookahead_m;
    const RobotSpec spec = make_robot_spec(cfg);
    std::size_t k = 0;
    while (spec.sensors[k].name != "goal_sin") ++k;
    return standing_io(cfg).io.at(0).inputs.at(k);
  };
  EXPECT_NEAR(first_goal_sin(0.0), 0.0, 0.02);
  EXPECT_NEAR(first_goal_sin(5.0), 2 / std::sqrt(13.0), 0.02);
}

// Each steering gain needs the sensors it steers by, and says so.
TEST(Course, SteeringWithoutItsSensorsIsRefusedWithTheKeyNamed) {
  Config cfg;
  cfg.controller.steer_gain = 0.5;
  EXPECT_NE(error_of(cfg).find("controller.steer_gain"), std::string::npos) << error_of(cfg);
  EXPECT_NE(error_of(cfg).find("controller.heading_inputs"), std::string::npos) << error_of(cfg);
  cfg.controller.heading_inputs = true;
  EXPECT_EQ(error_of(cfg), "");
  Config rate_alone;
  rate_alone.controller.steer_rate_deg_s = 30;
  EXPECT_NE(error_of(rate_alone).find("controller.steer_rate_deg_s"), std::string::npos) << error_of(rate_alone);
  EXPECT_NE(error_of(rate_alone).find("controller.steer_gain"), std::string::npos) << error_of(rate_alone);
  Config yield_without_rays;
  yield_without_rays.controller.heading_inputs = true;
  yield_without_rays.controller.steer_gain = 0.5;
  yield_without_rays.controller.steer_yield_s = 1;
  EXPECT_NE(error_of(yield_without_rays).find("controller.steer_yield_s"), std::string::npos);
  EXPECT_NE(error_of(yield_without_rays).find("controller.range_rays"), std::string::npos);
  yield_without_rays.controller.range_rays = 1;  // straight ahead: on neither side
  EXPECT_NE(error_of(yield_without_rays).find("controller.steer_yield_s"), std::string::npos);
  yield_without_rays.controller.range_rays = 2;
  EXPECT_EQ(error_of(yield_without_rays), "");
  Config lookahead_alone;
  lookahead_alone.controller.heading_lookahead_m = 2.5;
  EXPECT_NE(error_of(lookahead_alone).find("controller.heading_lookahead_m"), std::string::npos);
  EXPECT_NE(error_of(lookahead_alone).find("controller.heading_inputs"), std::string::npos);
  lookahead_alone.controller.heading_inputs = true;
  EXPECT_EQ(error_of(lookahead_alone), "");
  cfg.controller.avoid_gain = 1;
  EXPECT_NE(error_of(cfg).find("controller.avoid_gain"), std::string::npos) << error_of(cfg);
  EXPECT_NE(error_of(cfg).find("controller.range_rays"), std::string::npos) << error_of(cfg);
}

// Level rays (range_height_m > 0) see a tall obstacle close ahead that the pitched rays pass
// over, at its distance (1 - 2 t / L), and not a low one under their height.
TEST(Course, LevelRaysSeeTallObstaclesCloseAheadAndNotLowOnes) {
  Config cfg;
  cfg.controller.range_rays = 1;
  const RobotSpec spec = make_robot_spec(cfg);
  State s;
  s.bodies.resize(spec.bodies.size());
  s.bodies[std::size_t(spec.torso)].pos = spec.bodies[std::size_t(spec.torso)].pos;
  auto reading = [&](double height_m, const CourseObstacle& o) {
    cfg.controller.range_height_m = height_m;
    Course c;
    c.waypoints = {{10, 0}};
    c.obstacles = {o};
    const RangeFinder rays(spec, make_world_spec(cfg, c), cfg.controller);
    rays.scan(s);
    return s.ranges.at(0);
  };
  const CourseObstacle tall_near{1.7, 0.0, 0, 0.4, 0.6, 0.8};  // front face 1.5 m ahead
  EXPECT_EQ(reading(0.0, tall_near), -1.0) << "the pitched ray passes over it";
  EXPECT_NEAR(reading(0.3, tall_near), 1.0 - 2.0 * 1.5 / 4.0, 1e-9);
  EXPECT_EQ(reading(0.3, CourseObstacle{1.7, 0.0, 0, 0.4, 0.6, 0.05}), -1.0) << "a low one is under the ray";
}

namespace {

// A heading-input robot whose steering reflex turns by the heading error itself (gain 1,
// cap 60 deg), and a standing state with the given feet down and the waypoint at angle_rad
// (+ left; 0.3 rad by default).
Config steering_by_heading_config() {
  Config cfg;
  cfg.controller.output_mapping = "rest";
  cfg.controller.heading_inputs = true;
  cfg.controller.steer_gain = 1.0;
  cfg.controller.steer_max_deg = 60;
  return cfg;
}
State waypoint_at(const RobotSpec& spec, bool left_down, bool right_down, double angle_rad = 0.3) {
  State s = at(0, 0, 0);
  s.angle.assign(spec.axes.size(), 0.0);
  s.rate.assign(spec.axes.size(), 0.0);
  s.touch.left = left_down;
  s.touch.right = right_down;
  s.goal = {10 * std::cos(angle_rad), 10 * std::sin(angle_rad)};
  return s;
}

// Every axis's target at each of `steps` control steps of c, from state s.
std::vector<std::vector<double>> targets_over(Controller& c, const RobotSpec& spec, const State& s, int steps) {
  Eigen::VectorXd in(Eigen::Index(spec.sensors.size()));
  read_sensors(spec.sensors, s, in);
  std::vector<std::vector<double>> out;
  for (int k = 0; k < steps; ++k) {
    std::vector<double> t(spec.axes.size(), 0.0);
    c.act(Observation{s, in}, t);
    out.push_back(std::move(t));
  }
  return out;
}

// The left hip's rotation target at each of `steps` control steps of c, from state s.
std::vector<double> left_hip_targets(Controller& c, const RobotSpec& spec, const State& s, int steps) {
  const int l_rot = find_axis(spec, AxisRole::HipRotation, 0);
  std::vector<double> turns;
  for (const std::vector<double>& t : targets_over(c, spec, s, steps)) turns.push_back(t[std::size_t(l_rot)]);
  return turns;
}

}  // namespace

// The rule per foot, at one control step: with the waypoint 0.3 rad to the left, a swing foot
// turns into the turn (the left hip outward, the right hip inward) and a stance hip turns the
// pelvis over its foot the same way (the left hip inward, the right hip outward); capped at
// steer_max_deg; the other axes untouched.
TEST(Course, TheSteeringRuleTurnsASwingFootIntoTheTurnAndAStanceHipTheOtherWay) {
  Config cfg = steering_by_heading_config();
  const RobotSpec spec = make_robot_spec(cfg);
  const Genes still(std::size_t(topology_for(spec).gene_count()), 0.5);
  const int l_rot = find_axis(spec, AxisRole::HipRotation, 0), r_rot = find_axis(spec, AxisRole::HipRotation, 1);
  auto targets_with = [&](bool left_down, bool right_down, double max_deg) {
    cfg.controller.steer_max_deg = max_deg;
    const auto c = make_controller(spec, cfg.controller, still, cfg.trial.control_dt);
    return targets_over(*c, spec, waypoint_at(spec, left_down, right_down), 1)[0];
  };
  const std::vector<double> left_swing = targets_with(false, true, 60);
  EXPECT_NEAR(left_swing[std::size_t(l_rot)], 0.3, 1e-9) << "swing foot into the turn: left hip outward";
  EXPECT_NEAR(left_swing[std::size_t(r_rot)], 0.3, 1e-9) << "stance pelvis over the right foot: right hip outward";
  const std::vector<double> right_swing = targets_with(true, false, 60);
  EXPECT_NEAR(right_swing[std::size_t(l_rot)], -0.3, 1e-9);
  EXPECT_NEAR(right_swing[std::size_t(r_rot)], -0.3, 1e-9);
  const std::vector<double> capped = targets_with(false, true, 10);
  EXPECT_NEAR(capped[std::size_t(l_rot)], 10 * kDeg, 1e-9);
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    if (int(a) != l_rot && int(a) != r_rot) {
      EXPECT_EQ(left_swing[a], 0.0) << spec.axes[a].name;
    }
  }
}

// controller.steer_rate_deg_s: the turn applied grows toward the one asked for (0.3 rad) by
// rate x control_dt per control step, from 0, holds there once reached, and starts from 0
// again after reset (a new trial).
TEST(Course, TheSteeringRateLimitRampsTheTurnAtItsRateAndRestartsAtReset) {
  Config cfg = steering_by_heading_config();
  cfg.controller.steer_rate_deg_s = 45;
  const RobotSpec spec = make_robot_spec(cfg);
  const Genes still(std::size_t(topology_for(spec).gene_count()), 0.5);
  const State s = waypoint_at(spec, false, true);
  const double step = 45 * kDeg * cfg.trial.control_dt;
  const int ramp = int(std::ceil(0.3 / step));
  const auto c = make_controller(spec, cfg.controller, still, cfg.trial.control_dt);
  const std::vector<double> turns = left_hip_targets(*c, spec, s, ramp + 5);
  for (int k = 0; k < ramp - 1; ++k) EXPECT_NEAR(turns[std::size_t(k)], (k + 1) * step, 1e-9) << "step " << k;
  EXPECT_GT(turns[std::size_t(ramp - 1)], (ramp - 1) * step) << "the last step of the ramp reaches 0.3 rad";
  for (int k = ramp - 1; k < ramp + 5; ++k) EXPECT_NEAR(turns[std::size_t(k)], 0.3, 1e-9) << "held at step " << k;
  c->reset();
  EXPECT_NEAR(left_hip_targets(*c, spec, s, 1)[0], step, 1e-9) << "a new trial starts from no turn";
}

// At steer_rate_deg_s 0 (the default) every step's turn is the one asked for at that step, bit
// for bit, so genomes evolved before the limit existed reproduce their trials: the same target
// as a fresh controller's first step, for a goal that moves from step to step.
TEST(Course, WithoutARateLimitEachStepTurnsExactlyAsAsked) {
  const Config cfg = steering_by_heading_config();
  const RobotSpec spec = make_robot_spec(cfg);
  const Genes still(std::size_t(topology_for(spec).gene_count()), 0.5);
  const auto unlimited = make_controller(spec, cfg.controller, still, cfg.trial.control_dt);
  for (double angle : {0.3, 0.1234567, -0.2, 0.05, 0.3}) {
    const State s = waypoint_at(spec, false, true, angle);
    const auto fresh = make_controller(spec, cfg.controller, still, cfg.trial.control_dt);
    EXPECT_EQ(left_hip_targets(*unlimited, spec, s, 1)[0], left_hip_targets(*fresh, spec, s, 1)[0])
        << "goal at " << angle << " rad";
  }
}

// controller.steer_yield_s: with the waypoint 0.3 rad to the left and the left ray seeing an
// obstacle at proximity 0.75, the turn toward the waypoint is 0.3 x (1 - 0.75); once the ray
// sees nothing the yield fades as exp(-t / steer_yield_s); a turn to the right (the waypoint
// there) does not yield to the left side; reset forgets what was seen.
TEST(Course, TheTurnTowardTheWaypointYieldsToTheSideWhereAnObstacleWasSeen) {
  Config cfg = steering_by_heading_config();
  cfg.controller.range_rays = 3;  // -60 (right), 0, +60 deg (left)
  cfg.controller.steer_yield_s = 0.5;
  validate(cfg);
  const RobotSpec spec = make_robot_spec(cfg);
  const Genes still(std::size_t(topology_for(spec).gene_count()), 0.5);
  const auto c = make_controller(spec, cfg.controller, still, cfg.trial.control_dt);
  State seen = waypoint_at(spec, false, true);
  seen.ranges = {-1.0, -1.0, 2 * 0.75 - 1.0};
  State clear = seen;
  clear.ranges = {-1.0, -1.0, -1.0};
  EXPECT_NEAR(left_hip_targets(*c, spec, seen, 1)[0], 0.3 * 0.25, 1e-12) << "the left side blocks the turn left";
  const double decay = std::exp(-cfg.trial.control_dt / 0.5);
  const std::vector<double> fading = left_hip_targets(*c, spec, clear, 20);
  for (std::size_t k = 0; k < fading.size(); ++k)
    EXPECT_NEAR(fading[k], 0.3 * (1.0 - 0.75 * std::pow(decay, double(k + 1))), 1e-12) << "step " << k;
  State right_goal = waypoint_at(spec, false, true, -0.3);
  right_goal.ranges = seen.ranges;
  EXPECT_NEAR(left_hip_targets(*c, spec, right_goal, 1)[0], -0.3, 1e-12) << "no yield away from the seen side";
  c->reset();
  EXPECT_NEAR(left_hip_targets(*c, spec, clear, 1)[0], 0.3, 1e-12) << "a new trial has seen nothing";
}

// The term needs a course, and its floor needs the term: each refused with its key named.
TEST(Course, TheObstacleGapKeysWithoutWhatTheyShapeAreRefusedByName) {
  Config cfg;
  cfg.fitness.obstacle_gap_m = 0.1;
  EXPECT_NE(error_of(cfg).find("fitness.obstacle_gap_m: 0.1 m"), std::string::npos);
  cfg.world.course = "random";
  EXPECT_EQ(error_of(cfg), "");
  cfg.fitness.obstacle_gap_m = 0;
  cfg.fitness.obstacle_gap_floor = 0.5;
  EXPECT_NE(error_of(cfg).find("fitness.obstacle_gap_floor: 0.5 "), std::string::npos);
}
