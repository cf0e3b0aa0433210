// The detour planner (issue 12, controller.detour_rays): it moves the point the heading inputs
// read off the line to it only when what its rays have seen stands within the margin of that
// line, to the nearest clear bearing, and remembers what it saw for the trial.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <string>

#include "config.hpp"
#include "errors.hpp"
#include "course.hpp"
#include "detour.hpp"
#include "elman.hpp"
#include "genome.hpp"
#include "terrain.hpp"
#include "test_util.hpp"
#include "trial.hpp"
#include "world_spec.hpp"

using namespace gaitevo;

namespace {
using gaitevo::test::error_of;

Config planner_config() {
  Config cfg;
  cfg.controller.output_mapping = "rest";
  cfg.controller.heading_inputs = true;
  cfg.controller.range_rays = 1;
  cfg.controller.range_height_m = 0.3;
  cfg.controller.detour_rays = 37;
  cfg.controller.detour_margin_m = 0.5;
  cfg.controller.detour_reach_m = 4.0;
  return cfg;
}

Course course_with(std::vector<CourseObstacle> obstacles) {
  Course c;
  c.waypoints = {{10, 0}};
  c.obstacles = std::move(obstacles);
  return c;
}

double bearing_of(const State& s, const RobotSpec& spec) {
  const auto& p = s.bodies[std::size_t(spec.torso)].pos;
  return std::atan2(s.goal[1] - p[1], s.goal[0] - p[0]) * 180 / std::numbers::pi;
}
}  // namespace

// Nothing seen, or what is seen kept at more than the margin from the line: the goal stays
// the course's, bit for bit.
TEST(Detour, AClearLineLeavesTheGoalBitForBit) {
  const Config cfg = planner_config();
  const RobotSpec spec = make_robot_spec(cfg);
  const std::array<double, 2> goal{10.0 / 3.0, 0.1};
  for (const Course& c : {course_with({}), course_with({{3.0, 1.5, 0, 0.4, 0.6, 1.0}})}) {
    DetourPlanner planner(spec, make_world_spec(cfg, c), cfg.controller);
    State s = test::state_at(0, 0, 0);
    planner.steer(s, goal);
    EXPECT_EQ(s.goal, goal) << c.obstacles.size() << " obstacles";
    EXPECT_EQ(planner.seen().empty(), c.obstacles.empty()) << "the box beside the line is seen";
  }
}

// A box on the line, a little to the right of it: the goal turns left, by a whole number of
// 5-deg steps, to the first bearing whose line clears every point seen by the margin; the same
// box a little to the left turns it right.
TEST(Detour, ABoxOnTheLineTurnsTheGoalToTheNearestClearSide) {
  const Config cfg = planner_config();
  const RobotSpec spec = make_robot_spec(cfg);
  for (const double offset : {-0.1, 0.1}) {
    const Course c = course_with({{3.0, offset, 0, 0.4, 0.6, 1.0}});
    DetourPlanner planner(spec, make_world_spec(cfg, c), cfg.controller);
    State s = test::state_at(0, 0, 0);
    planner.steer(s, {10, 0});
    const double turned = bearing_of(s, spec);
    EXPECT_GT(turned * -offset, 0) << "box at y = " << offset << ": turns away from it, got " << turned << " deg";
    EXPECT_NEAR(std::remainder(turned, kDetourStepDeg), 0.0, 1e-9) << turned;
    const double b = turned * std::numbers::pi / 180;
    ASSERT_FALSE(planner.seen().empty());
    for (const auto& p : planner.seen()) {
      const double along = p[0] * std::cos(b) + p[1] * std::sin(b), across = std::fabs(p[0] * std::sin(b) - p[1] * std::cos(b));
      if (along > 0) {
        EXPECT_GE(across, cfg.controller.detour_margin_m - 1e-9) << p[0] << ", " << p[1];
      }
    }
    // One step less is blocked: the turn is the smallest clear one.
    const double less = (std::fabs(turned) - kDetourStepDeg) * (turned > 0 ? 1 : -1) * std::numbers::pi / 180;
    bool blocked = false;
    for (const auto& p : planner.seen()) {
      const double along = p[0] * std::cos(less) + p[1] * std::sin(less), across = std::fabs(p[0] * std::sin(less) - p[1] * std::cos(less));
      blocked = blocked || (along > 0 && along <= 4.0 && across < cfg.controller.detour_margin_m);
    }
    EXPECT_TRUE(blocked) << "a turn of " << turned << " deg minus one step is already clear";
  }
}

// What the rays saw is remembered: once the torso faces away, its rays no longer see the box,
// but a goal behind the box still turns; a new planner (a new trial) has seen nothing.
TEST(Detour, WhatTheRaysSawIsRememberedForTheTrialOnly) {
  const Config cfg = planner_config();
  const RobotSpec spec = make_robot_spec(cfg);
  const Course c = course_with({{3.0, 0.0, 0, 0.4, 0.6, 1.0}});
  const WorldSpec scene = make_world_spec(cfg, c);
  DetourPlanner planner(spec, scene, cfg.controller);
  State facing = test::state_at(0, 0, 0);
  planner.steer(facing, {10, 0});
  const std::size_t seen = planner.seen().size();
  ASSERT_GT(seen, 0u);
  State away = test::state_at(0, 0, 0, std::numbers::pi);  // facing -x: the fan (180 deg) misses the box
  planner.steer(away, {10, 0});
  EXPECT_EQ(planner.seen().size(), seen) << "the back of the robot sees nothing new";
  EXPECT_NE(away.goal, (std::array<double, 2>{10, 0})) << "the remembered box still blocks the line";
  DetourPlanner fresh(spec, scene, cfg.controller);
  State again = test::state_at(0, 0, 0, std::numbers::pi);
  fresh.steer(again, {10, 0});
  EXPECT_EQ(again.goal, (std::array<double, 2>{10, 0}));
}

// Without tall obstacles the planner changes no trial: the fitness and the course fields of a
// trial with it equal those without, bit for bit (the course's low boards stand under its rays).
TEST(Detour, ATrialWithNothingToAvoidIsTheTrialWithoutThePlanner) {
  Config with = planner_config();
  with.trial.duration = 2.0;
  with.world.course = "course-1; start 0 0 0; waypoints 8 0; obstacles 2.0 0.0 0 0.3 1.0 0.04";
  Config without = with;
  without.controller.detour_rays = 0;
  const RobotSpec spec = make_robot_spec(with);
  const Genes genes = random_genes(topology_for(spec).gene_count(), 7);
  const TrialResult a = run_trial(spec, genes, with), b = run_trial(spec, genes, without);
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(a.course.progress_m, b.course.progress_m);
}

// The side: the cheaper wins; a detour under way keeps its side against one step (5 deg), not
// against two, nor when its side is not clear at all; a tie goes to the side the torso faces.
TEST(Detour, TheCheaperSideWinsAndADetourKeepsItsSideAgainstOneStep) {
  const double none = std::numeric_limits<double>::infinity(), step = kDetourStepDeg;
  EXPECT_EQ(detour_side(3 * step, 5 * step, 0, 0.0), +1);
  EXPECT_EQ(detour_side(5 * step, 3 * step, 0, 0.0), -1);
  EXPECT_EQ(detour_side(4 * step, 3 * step, +1, 0.0), +1) << "the right one step cheaper: keep left";
  EXPECT_EQ(detour_side(5 * step, 3 * step, +1, 0.0), -1) << "two steps cheaper: switch";
  EXPECT_EQ(detour_side(3 * step, 4 * step, -1, 0.0), -1);
  EXPECT_EQ(detour_side(none, 18 * step, +1, 0.0), -1) << "the kept side is not clear at all";
  EXPECT_EQ(detour_side(4 * step, 4 * step, 0, 0.1), +1);
  EXPECT_EQ(detour_side(4 * step, 4 * step, 0, -0.1), -1);
}

// controller.detour_low_height_m: a 4-cm board on the line stands under the rays at
// range_height_m, so the goal stays the course's; with the low fan at 1 cm the board is mapped
// and the goal turns past it by its own margin.
TEST(Detour, TheLowFanMapsABoardTheLevelRaysPassOver) {
  for (const double low : {0.0, 0.01}) {
    Config cfg = planner_config();
    cfg.controller.detour_low_height_m = low;
    const RobotSpec spec = make_robot_spec(cfg);
    const Course c = course_with({{3.0, 0.1, 0, 0.4, 0.6, 0.04}});
    DetourPlanner planner(spec, make_world_spec(cfg, c), cfg.controller);
    State s = test::state_at(0, 0, 0);
    planner.steer(s, {10, 0});
    EXPECT_TRUE(planner.seen().empty()) << "the level rays pass over the board";
    if (low == 0) {
      EXPECT_TRUE(planner.seen_low().empty());
      EXPECT_EQ(s.goal, (std::array<double, 2>{10, 0}));
      continue;
    }
    ASSERT_FALSE(planner.seen_low().empty());
    const double b = bearing_of(s, spec) * std::numbers::pi / 180;
    EXPECT_LT(b, 0) << "the board is left of the line: the goal turns right";
    for (const auto& p : planner.seen_low()) {
      const double along = p[0] * std::cos(b) + p[1] * std::sin(b), across = std::fabs(p[0] * std::sin(b) - p[1] * std::cos(b));
      if (along > 0) {
        EXPECT_GE(across, cfg.controller.detour_low_margin_m - 1e-9) << p[0] << ", " << p[1];
      }
    }
  }
}

// controller.detour_choice: a box a little right of the line, the torso already turned 45 deg
// to the right. "fewer_steps" turns the goal left (that side is clear sooner, though the gait
// must turn through 45 deg and more to follow); "least_turn" turns it right, the side whose
// clear bearing is nearest the way the torso faces.
TEST(Detour, LeastTurnPicksTheSideNearestTheTorsosHeading) {
  const double facing = -45.0;  // deg, the torso's heading (the goal's bearing is 0)
  std::map<std::string, double> turned;
  for (const std::string choice : {"fewer_steps", "least_turn"}) {
    Config cfg = planner_config();
    cfg.controller.detour_choice = choice;
    const RobotSpec spec = make_robot_spec(cfg);
    const Course c = course_with({{3.0, -0.1, 0, 0.4, 0.6, 1.0}});
    DetourPlanner planner(spec, make_world_spec(cfg, c), cfg.controller);
    State s = test::state_at(0, 0, 0, facing * std::numbers::pi / 180);
    planner.steer(s, {10, 0});
    ASSERT_FALSE(planner.seen().empty()) << choice;
    turned[choice] = bearing_of(s, spec);
  }
  EXPECT_GT(turned["fewer_steps"], 0) << "fewer steps: left of the box";
  EXPECT_LT(turned["least_turn"], 0) << "least turn: right of the box";
  EXPECT_LT(std::fabs(turned["least_turn"] - facing), std::fabs(turned["fewer_steps"] - facing))
      << "the side picked is the one the torso turns less to face: " << turned["least_turn"] << " against "
      << turned["fewer_steps"] << " deg";
  EXPECT_GT(std::fabs(turned["least_turn"]), std::fabs(turned["fewer_steps"]))
      << "the box is right of the line: the right side's first clear bearing is the farther from the goal's";
}

// A wall across every bearing within 90 deg (closer to the torso than the margin on the
// sides): no clear bearing, so the goal stays the course's.
TEST(Detour, WithNoClearBearingTheGoalStaysTheCourses) {
  Config cfg = planner_config();
  cfg.controller.detour_margin_m = 1.0;
  const RobotSpec spec = make_robot_spec(cfg);
  const Course c = course_with({{1.0, 0.0, 0, 0.4, 10.0, 1.0}});
  DetourPlanner planner(spec, make_world_spec(cfg, c), cfg.controller);
  State s = test::state_at(0, 0, 0);
  planner.steer(s, {10, 0});
  ASSERT_FALSE(planner.seen().empty());
  EXPECT_EQ(s.goal, (std::array<double, 2>{10, 0}));
}

// The planner needs the heading inputs (what it moves) and level rays (its height): each
// refused with the key named.
TEST(Detour, ThePlannerWithoutHeadingInputsOrLevelRaysIsRefusedByName) {
  Config cfg = planner_config();
  EXPECT_EQ(error_of(cfg), "");
  cfg.controller.heading_inputs = false;
  EXPECT_NE(error_of(cfg).find("controller.detour_rays: 37"), std::string::npos) << error_of(cfg);
  cfg = planner_config();
  cfg.controller.range_height_m = 0;
  EXPECT_NE(error_of(cfg).find("controller.detour_rays: 37"), std::string::npos) << error_of(cfg);
  // Its other keys without it change nothing, so they are refused too.
  cfg = planner_config();
  cfg.controller.detour_rays = 0;
  EXPECT_EQ(error_of(cfg), "controller.detour_reach_m: 4 sets the detour planner, which is off: set controller.detour_rays >= 1, or 2 here");
  cfg.controller.detour_margin_m = 0.5;
  cfg.controller.detour_reach_m = 2.0;
  cfg.controller.detour_choice = "least_turn";
  EXPECT_EQ(error_of(cfg), "controller.detour_choice: \"least_turn\" sets the detour planner, which is off: set "
                           "controller.detour_rays >= 1, or \"fewer_steps\" here");
  cfg = planner_config();
  cfg.controller.detour_low_margin_m = 0.4;
  EXPECT_EQ(error_of(cfg), "controller.detour_low_margin_m: 0.4 sets the clearance from the planner's low fan, which "
                           "is off: set controller.detour_low_height_m > 0 (with the planner on, "
                           "controller.detour_rays >= 1), or 0.65 here");
  cfg = planner_config();
  cfg.controller.detour_rays = 0;
  cfg.controller.detour_reach_m = 2.0;
  cfg.controller.detour_low_height_m = 0.01;
  EXPECT_EQ(error_of(cfg), "controller.detour_low_height_m: 0.01 sets the detour planner, which is off: set "
                           "controller.detour_rays >= 1, or 0 here");
  // A low fan at the level rays' height (0.3) maps nothing the planner's fan does not.
  cfg = planner_config();
  cfg.controller.detour_low_height_m = 0.3;
  EXPECT_EQ(error_of(cfg), "controller.detour_low_height_m: 0.3 is not below the level rays' "
                           "controller.range_height_m = 0.3: the low fan would map what the planner's fan maps; set "
                           "it lower, or 0 here");
}
