// The URDF export is the ODE model: urdfdom parses it, and its links carry ODE's masses and
// inertias at the bodies' centres, its revolute joints ODE's axes (negated, as MJCF's) and
// ranges, in a tree that puts every body where the RobotSpec does at the reference pose.
#include <gtest/gtest.h>

#include <urdf_parser/urdf_parser.h>

#include "mjcf.hpp"
#include "robot.hpp"
#include "urdf.hpp"
#include "world.hpp"

using namespace gaitevo;

TEST(Urdf, HasOdesMassesInertiasAxesRangesAndPoses) {
  const Config cfg;
  const RobotSpec spec = make_robot_spec(cfg);
  const OdeReadback ode = ode_readback(spec, cfg);  // ODE's own bodies and joints
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_text(spec, 8.0));
  ASSERT_TRUE(model);
  EXPECT_EQ(model->getRoot()->name, "torso");
  for (std::size_t i = 0; i < spec.bodies.size(); ++i) {
    const BodySpec& b = spec.bodies[i];
    const urdf::LinkConstSharedPtr link = model->getLink(b.name);
    ASSERT_TRUE(link && link->inertial) << b.name;
    EXPECT_NEAR(link->inertial->mass, ode.mass[i], 1e-9) << b.name;
    EXPECT_NEAR(link->inertial->ixx, ode.inertia[i][0], 1e-9) << b.name;
    EXPECT_NEAR(link->inertial->iyy, ode.inertia[i][1], 1e-9) << b.name;
    EXPECT_NEAR(link->inertial->izz, ode.inertia[i][2], 1e-9) << b.name;
    // The body's centre: the joint origins from the root, plus the inertial's origin.
    urdf::Vector3 p = link->inertial->origin.position;
    for (urdf::LinkConstSharedPtr l = link; l->parent_joint; l = l->getParent()) {
      const urdf::Vector3& o = l->parent_joint->parent_to_joint_origin_transform.position;
      p = p + o;
    }
    const auto& root = spec.bodies[std::size_t(spec.torso)].pos;
    EXPECT_NEAR(p.x + root[0], b.pos[0], 1e-9) << b.name;
    EXPECT_NEAR(p.y + root[1], b.pos[1], 1e-9) << b.name;
    EXPECT_NEAR(p.z + root[2], b.pos[2], 1e-9) << b.name;
  }
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    const AxisSpec& a = spec.axes[i];
    const urdf::JointConstSharedPtr j = model->getJoint(a.name);
    ASSERT_TRUE(j) << a.name;
    EXPECT_EQ(j->type, urdf::Joint::REVOLUTE) << a.name;
    // Link frames are parallel to the world at the reference pose: minus ODE's world axis.
    EXPECT_NEAR(j->axis.x, -ode.axis[i][0], 1e-9) << a.name;
    EXPECT_NEAR(j->axis.y, -ode.axis[i][1], 1e-9) << a.name;
    EXPECT_NEAR(j->axis.z, -ode.axis[i][2], 1e-9) << a.name;
    ASSERT_TRUE(j->limits) << a.name;
    EXPECT_NEAR(j->limits->lower, ode.range[i][0], 1e-9) << a.name << ": ODE's lo stop";
    EXPECT_NEAR(j->limits->upper, ode.range[i][1], 1e-9) << a.name << ": ODE's hi stop";
    EXPECT_NEAR(j->limits->effort, a.max_torque, 1e-9) << a.name;
    EXPECT_EQ(j->limits->velocity, 8.0) << a.name;
  }
  // 12 bodies and two dummy links per hip.
  std::vector<urdf::LinkSharedPtr> links;
  model->getLinks(links);
  EXPECT_EQ(links.size(), spec.bodies.size() + 4);
}
