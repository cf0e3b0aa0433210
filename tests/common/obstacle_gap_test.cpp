// The obstacle-gap stage (issue 12): how close the limbs and head come to a course's tall
// obstacles, and the fitness term that asks for a margin (fitness.obstacle_gap_m).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "config.hpp"
#include "elman.hpp"
#include "course.hpp"
#include "fitness.hpp"
#include "genome.hpp"
#include "obstacle_gap.hpp"
#include "test_util.hpp"
#include "trial.hpp"

using namespace gaitevo;

namespace {
// The gap a standing robot (constant outputs at the rest pose, 1 s) keeps to the course's obstacles.
TrialResult stand_beside(const std::string& obstacles) {
  Config cfg;
  cfg.controller.output_mapping = "rest";
  cfg.trial.duration = 1.0;
  const RobotSpec spec = make_robot_spec(cfg);
  const Genes still(std::size_t(topology_for(spec).gene_count()), 0.5);
  cfg.world.course = "course-1; start 0 0 0; waypoints 8 0; obstacles" + (obstacles.empty() ? "" : " " + obstacles);
  return run_trial(spec, still, cfg);
}
}  // namespace

// The distance to a box turned about vertical: 0 inside, the distance to the nearest face,
// edge or corner outside, in the box's own frame (length along its yaw).
TEST(ObstacleGap, BoxDistanceIsZeroInsideAndEuclideanOutsideATurnedBox) {
  CourseObstacle o;
  o.x = 1;
  o.y = 2;
  o.yaw_deg = 90;  // the length runs along y
  o.length = 2;
  o.width = 1;
  o.height = 0.5;
  EXPECT_EQ(box_distance(o, {1, 2, 0.2}), 0.0);
  EXPECT_NEAR(box_distance(o, {1.8, 2, 0.25}), 0.3, 1e-12);   // beyond the half-width (0.5) in x
  EXPECT_NEAR(box_distance(o, {1, 3.4, 0.25}), 0.4, 1e-12);   // beyond the half-length (1) in y
  EXPECT_NEAR(box_distance(o, {1, 2, 0.8}), 0.3, 1e-12);      // above the top
  EXPECT_NEAR(box_distance(o, {1.8, 3.4, 0.25}), 0.5, 1e-12);  // the vertical edge: 0.3 and 0.4 across
  // Turned by +30 deg (to the left): 0.5 m along the length axis from the end face is the
  // point (cos 30, sin 30) x 1.5 m from the centre; turned the other way it would be 0.8 m off.
  o.yaw_deg = 30;
  const double c = std::cos(30 * std::numbers::pi / 180), s = std::sin(30 * std::numbers::pi / 180);
  EXPECT_NEAR(box_distance(o, {1 + 1.5 * c, 2 + 1.5 * s, 0.25}), 0.5, 1e-12);
  EXPECT_GT(box_distance(o, {1 + 1.5 * c, 2 - 1.5 * s, 0.25}), 0.6);
}

// The stage reads a capsule along its own axis (the body's z in the world: the rotation
// matrix's third column, not its third row): a thigh turned to lie along y reaches a box on
// the y side with its end cap, and a box on the x side sees only its side.
TEST(ObstacleGap, ACapsuleIsMeasuredAlongItsAxis) {
  Config cfg;
  const RobotSpec spec = make_robot_spec(cfg);
  const std::size_t thigh = std::size_t(std::find_if(spec.bodies.begin(), spec.bodies.end(),
                                                      [](const BodySpec& b) { return b.name == "l_thigh"; }) -
                                         spec.bodies.begin());
  ASSERT_LT(thigh, spec.bodies.size());
  const double r = spec.bodies[thigh].size[0], half = spec.bodies[thigh].size[1] / 2;
  State s;
  s.com = {0, 0, 0.5};
  BodyState away;  // every other body far behind, beyond the cap
  away.pos = {-20, 0, 0.5};
  s.bodies.assign(spec.bodies.size(), away);
  // R = Rz(90) Ry(90): the body's z (third column) points along +y, its third row along -x.
  s.bodies[thigh].pos = {0, 0, 0.5};
  s.bodies[thigh].rot = {0, -1, 0, 0, 0, 1, -1, 0, 0};
  const auto gap_to_box_at = [&](double x, double y) {
    Course course;
    course.obstacles.push_back({x, y, 0, 0.2, 0.2, 1.0});  // 0.2 m square, 1 m tall
    ObstacleGap gap(spec, course);
    gap.sample(s);
    return gap.gap_m();
  };
  EXPECT_NEAR(gap_to_box_at(0, half + r + 0.1 + 0.1), 0.1, 1e-9);  // its face 0.1 m beyond the end cap
  EXPECT_NEAR(gap_to_box_at(r + 0.1 + 0.1, 0), 0.1, 1e-9);         // 0.1 m beside the middle
  EXPECT_NEAR(gap_to_box_at(half + r + 0.1 + 0.1, 0), half + 0.1, 1e-9);
}

// A robot beside a tall box reports the gap from its nearest limb to the box: a box 0.3 m
// farther off gives a gap 0.3 m larger; low boards (stepped on) and a course without
// obstacles leave the cap; a box the body touches gives 0 (and a fall).
TEST(ObstacleGap, TheTrialReportsTheSmallestGapToATallObstacle) {
  const TrialResult near = stand_beside("0 0.6 0 1 0.2 1");   // its face at y = 0.5 m
  const TrialResult far = stand_beside("0 0.9 0 1 0.2 1");    // at y = 0.8 m
  EXPECT_FALSE(near.fell);
  EXPECT_FALSE(far.fell);
  EXPECT_GT(near.course.obstacle_gap_m, 0.05);
  EXPECT_LT(near.course.obstacle_gap_m, 0.5);
  EXPECT_NEAR(far.course.obstacle_gap_m - near.course.obstacle_gap_m, 0.3, 0.01);
  EXPECT_EQ(stand_beside("0 0.6 0 1 0.2 0.04").course.obstacle_gap_m, kObstacleGapCapM);
  EXPECT_EQ(stand_beside("").course.obstacle_gap_m, kObstacleGapCapM);
  EXPECT_EQ(stand_beside("0 5 0 1 0.2 1").course.obstacle_gap_m, kObstacleGapCapM);
  const TrialResult touching = stand_beside("0.2 0 0 0.2 2 3");
  EXPECT_TRUE(touching.fell);
  EXPECT_EQ(touching.course.obstacle_gap_m, 0.0);
}

// fitness.obstacle_gap_m keeps the share floor + (1 - floor) x min(1, gap / target) of the
// fitness: a near miss scores less than a pass with the margin, which scores as before.
TEST(ObstacleGap, TheGapTermScalesANearMissAndLeavesAClearPass) {
  TrialResult r = test::course_trial(12.0);
  FitnessConfig fc;
  fc.measure = "course";
  const auto fitness_at = [&](double gap) {
    r.course.obstacle_gap_m = gap;
    return trial_fitness(r, fc, 20.0);
  };
  EXPECT_EQ(fitness_at(0.02), 12.0);  // off
  fc.obstacle_gap_m = 0.2;
  EXPECT_EQ(fitness_at(0.3), 12.0);
  EXPECT_EQ(fitness_at(kObstacleGapCapM), 12.0);
  EXPECT_DOUBLE_EQ(fitness_at(0.1), 6.0);
  fc.obstacle_gap_floor = 0.5;
  EXPECT_DOUBLE_EQ(fitness_at(0.1), 9.0);
  EXPECT_DOUBLE_EQ(fitness_at(0.0), 6.0);
}
