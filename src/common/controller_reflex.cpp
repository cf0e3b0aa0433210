// The balance reflex (controller.posture_kp, posture_kd, step_kv): a fixed low-level
// controller under the evolved one, adding to its hip targets (docs/MODEL.md).
#include <algorithm>
#include <array>
#include <stdexcept>

#include "controller.hpp"

namespace gaitevo {
namespace {

class BalanceReflex final : public ReflexAround {
 public:
  BalanceReflex(std::unique_ptr<Controller> inner, const RobotSpec& spec, const ControllerConfig& cc)
      : ReflexAround(std::move(inner), spec), kp_(cc.posture_kp), kd_(cc.posture_kd), kv_(cc.step_kv), heading_frame_(cc.heading_frame) {
    for (int side = 0; side < 2; ++side) {
      flex_[std::size_t(side)] = find_axis(spec, AxisRole::HipFlexion, side);
      abd_[std::size_t(side)] = find_axis(spec, AxisRole::HipAbduction, side);
      if (flex_[std::size_t(side)] < 0 || abd_[std::size_t(side)] < 0)
        throw std::logic_error("balance reflex: the robot needs both hips' flexion and abduction axes");
    }
  }

  void act(const Observation& obs, std::span<double> targets) override {
    act_inner(obs, targets);
    // The torso's lean and its rates (as the tilt and gyro inputs); the CoM velocity in the
    // world frame.
    const State& s = obs.state;
    const BodyState& torso = s.bodies[std::size_t(spec().torso)];
    const double pitch = heading_frame_ ? heading_pitch_of(torso.rot) : pitch_of(torso.rot);
    const double roll = heading_frame_ ? heading_roll_of(torso.rot) : roll_of(torso.rot);
    // The CoM velocity along and across the torso's heading (controller.heading_frame), or
    // along the world's x and y.
    const double yaw = heading_frame_ ? yaw_of(torso.rot) : 0.0;
    const double v_fwd = heading_frame_ ? std::cos(yaw) * s.com_vel[0] + std::sin(yaw) * s.com_vel[1] : s.com_vel[0];
    const double v_left = heading_frame_ ? -std::sin(yaw) * s.com_vel[0] + std::cos(yaw) * s.com_vel[1] : s.com_vel[1];
    const double pitch_rate = pitch_rate_of(torso.rot, torso.omega), roll_rate = roll_rate_of(torso.rot, torso.omega);
    const bool on_ground[2] = {s.touch.left, s.touch.right};
    for (std::size_t side = 0; side < 2; ++side) {
      // A leaning torso turns about the stance hip: less flexion brings it back, and more
      // abduction on the side it leans away from (left: +roll; right: -roll).
      const double away = side == 0 ? 1.0 : -1.0;
      double df, da;
      if (on_ground[side]) {
        df = -(kp_ * pitch + kd_ * pitch_rate);
        da = away * (kp_ * roll + kd_ * roll_rate);
      } else {
        // The swing foot lands further along the CoM's motion: forward with v_x, outward
        // (left: +y, right: -y) with v_y.
        df = kv_ * v_fwd;
        da = away * kv_ * v_left;
      }
      nudge(targets, flex_[side], df);
      nudge(targets, abd_[side], da);
    }
  }

 private:
  double kp_, kd_, kv_;
  bool heading_frame_ = false;
  std::array<int, 2> flex_{-1, -1}, abd_{-1, -1};  // hip axes per side
};

}  // namespace

std::unique_ptr<Controller> with_balance_reflex(std::unique_ptr<Controller> inner, const RobotSpec& spec,
                                                const ControllerConfig& cc) {
  return std::make_unique<BalanceReflex>(std::move(inner), spec, cc);
}

}  // namespace gaitevo
