// The steering reflex (controller.steer_gain, avoid_gain, steer_max_deg, steer_rate_deg_s,
// steer_yield_s): a fixed low-level controller under the evolved one that turns the robot by
// its hips' rotation (docs/MODEL.md "Steering reflex"). It reads only network inputs (the heading and ray rows of the sensor
// table), so what it knows is what the network could know.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "controller.hpp"

namespace gaitevo {
namespace {

int input_index(const RobotSpec& spec, const std::string& name) {
  const auto it = std::find(spec.input_names.begin(), spec.input_names.end(), name);
  return it == spec.input_names.end() ? -1 : int(it - spec.input_names.begin());
}

class SteeringReflex final : public ReflexAround {
 public:
  SteeringReflex(std::unique_ptr<Controller> inner, const RobotSpec& spec, const ControllerConfig& cc,
                 double control_period)
      : ReflexAround(std::move(inner), spec), k_heading_(cc.steer_gain), k_avoid_(cc.avoid_gain),
        max_turn_(cc.steer_max_deg * std::numbers::pi / 180.0),
        max_step_(cc.steer_rate_deg_s > 0 ? cc.steer_rate_deg_s * std::numbers::pi / 180.0 * control_period
                                          : std::numeric_limits<double>::infinity()),
        yield_(cc.steer_yield_s > 0), yield_decay_(yield_ ? std::exp(-control_period / cc.steer_yield_s) : 0.0),
        goal_sin_(input_index(spec, "goal_sin")),
        goal_cos_(input_index(spec, "goal_cos")) {
    for (int side = 0; side < 2; ++side) {
      rot_[std::size_t(side)] = find_axis(spec, AxisRole::HipRotation, side);
      if (rot_[std::size_t(side)] < 0) throw std::logic_error("steering reflex: the robot needs both hips' rotation axes");
    }
    if (k_heading_ != 0 && (goal_sin_ < 0 || goal_cos_ < 0))
      throw std::logic_error("steering reflex: controller.steer_gain needs the goal_sin and goal_cos inputs");
    const std::vector<double> angles = range_ray_angles(cc);
    for (std::size_t k = 0; k < angles.size(); ++k) {
      const int i = input_index(spec, "ray_" + std::to_string(k));
      if (i < 0) throw std::logic_error("steering reflex: controller.avoid_gain needs the ray inputs");
      rays_.push_back({i, angles[k]});
    }
  }

  void reset() override {
    ReflexAround::reset();
    turn_ = 0.0;
    seen_ = {0.0, 0.0};
  }

  void act(const Observation& obs, std::span<double> targets) override {
    act_inner(obs, targets);
    if (yield_) remember_sides(obs.inputs);
    // The turn asked for, capped, reached at most max_step_ per control step from the last one.
    const double asked = std::clamp(turn_asked(obs.inputs), -max_turn_, max_turn_);
    // Without a limit the turn is the one asked for, bit for bit (t + (a - t) need not be a).
    turn_ = std::isinf(max_step_) ? asked : turn_ + std::clamp(asked - turn_, -max_step_, max_step_);
    const bool on_ground[2] = {obs.state.touch.left, obs.state.touch.right};
    for (std::size_t side = 0; side < 2; ++side) {
      // The foot's yaw relative to the pelvis (+ to the left): a swing foot points into the
      // turn, a stance foot stays put while the pelvis turns over it (the foot relatively the
      // other way). Anatomical hip rotation is + toes outward: + left for the left leg.
      const double foot_yaw = on_ground[side] ? -turn_ : turn_;
      nudge(targets, rot_[side], side == 0 ? foot_yaw : -foot_yaw);
    }
  }

 private:
  // rad, + to the left: toward the goal (waypoint or lookahead point), away from the nearer side's obstacles.
  double turn_asked(const Eigen::VectorXd& in) const {
    const double heading_error = goal_sin_ >= 0 ? std::atan2(in[goal_sin_], in[goal_cos_]) : 0.0;
    double away = 0.0;
    for (const Ray& r : rays_) {
      // An obstacle on the right (angle < 0) turns left. A ray straight ahead turns toward the
      // goal's side.
      const double side = r.angle < 0 ? 1.0 : r.angle > 0 ? -1.0 : (heading_error >= 0 ? 1.0 : -1.0);
      away += proximity(in, r) * side * std::cos(r.angle);
    }
    double toward = k_heading_ * heading_error;
    // Yielding: no turn back toward a side where an obstacle was seen lately (the box being passed).
    if (yield_) toward *= 1.0 - seen_[toward > 0 ? 0 : 1];
    return toward + k_avoid_ * away;
  }

  // seen_[side] = max(its last value x the decay, the side's largest ray proximity now).
  void remember_sides(const Eigen::VectorXd& in) {
    std::array<double, 2> now{0.0, 0.0};
    for (const Ray& r : rays_) {
      if (r.angle == 0) continue;
      double& p = now[r.angle > 0 ? 0 : 1];
      p = std::max(p, proximity(in, r));
    }
    for (std::size_t side = 0; side < 2; ++side) seen_[side] = std::max(seen_[side] * yield_decay_, now[side]);
  }

  struct Ray {
    int input;     // index in the inputs
    double angle;  // rad from the heading, + left
  };
  // What ray r reads as a proximity: 0 (nothing within its length) to 1 (at the torso).
  static double proximity(const Eigen::VectorXd& in, const Ray& r) { return (in[r.input] + 1.0) / 2.0; }
  double k_heading_, k_avoid_, max_turn_;
  double max_step_;     // rad per control step (infinite: no rate limit)
  bool yield_;          // controller.steer_yield_s > 0
  double yield_decay_;  // the side memory's factor per control step, exp(-control period / steer_yield_s)
  std::array<double, 2> seen_{0.0, 0.0};  // left, right: the decaying largest ray proximity (0 at reset)
  double turn_ = 0.0;   // rad: the turn applied at the last control step (0 at reset)
  int goal_sin_, goal_cos_;
  std::vector<Ray> rays_;
  std::array<int, 2> rot_{-1, -1};  // hip rotation axes per side
};

}  // namespace

std::unique_ptr<Controller> with_steering_reflex(std::unique_ptr<Controller> inner, const RobotSpec& spec,
                                                 const ControllerConfig& cc, double control_period) {
  return std::make_unique<SteeringReflex>(std::move(inner), spec, cc, control_period);
}

}  // namespace gaitevo
