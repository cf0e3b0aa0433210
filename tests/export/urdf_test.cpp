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
  const RobotSpec spec = make_robot_spec(Config{});
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_text(spec, 8.0));
  ASSERT_TRUE(model);
  EXPECT_EQ(model->getRoot()->name, "torso");
  for (const BodySpec& b : spec.bodies) {
    const urdf::LinkConstSharedPtr link = model->getLink(b.name);
    ASSERT_TRUE(link && link->inertial) << b.name;
    EXPECT_NEAR(link->inertial->mass, b.mass, 1e-9) << b.name;
    const auto I = body_inertia(b);
    EXPECT_NEAR(link->inertial->ixx, I[0], 1e-9) << b.name;
    EXPECT_NEAR(link->inertial->iyy, I[1], 1e-9) << b.name;
    EXPECT_NEAR(link->inertial->izz, I[2], 1e-9) << b.name;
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
  for (const AxisSpec& a : spec.axes) {
    const urdf::JointConstSharedPtr j = model->getJoint(a.name);
    ASSERT_TRUE(j) << a.name;
    EXPECT_EQ(j->type, urdf::Joint::REVOLUTE) << a.name;
    const JointSpec& js = spec.joints[std::size_t(a.joint)];
    const std::array<double, 3> axis =
        js.type == JointType::Ball ? kHipHingeAxes[std::size_t(a.dof)] : std::array<double, 3>{-js.axis[0], -js.axis[1], -js.axis[2]};
    EXPECT_NEAR(j->axis.x, axis[0], 1e-9) << a.name;
    EXPECT_NEAR(j->axis.y, axis[1], 1e-9) << a.name;
    EXPECT_NEAR(j->axis.z, axis[2], 1e-9) << a.name;
    const auto range = engine_range(a);
    ASSERT_TRUE(j->limits) << a.name;
    EXPECT_NEAR(j->limits->lower, range[0], 1e-9) << a.name;
    EXPECT_NEAR(j->limits->upper, range[1], 1e-9) << a.name;
    EXPECT_NEAR(j->limits->effort, a.max_torque, 1e-9) << a.name;
    EXPECT_EQ(j->limits->velocity, 8.0) << a.name;
  }
  // 12 bodies and two dummy links per hip.
  std::vector<urdf::LinkSharedPtr> links;
  model->getLinks(links);
  EXPECT_EQ(links.size(), spec.bodies.size() + 4);
}
