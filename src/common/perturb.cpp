#include "perturb.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <boost/random/normal_distribution.hpp>

#include "seeds.hpp"

namespace gaitevo {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
enum Stream : std::uint64_t { kSensorStream = 1, kMotorStream = 2 };

double standard_normal(boost::random::mt19937_64& e) {
  return boost::random::normal_distribution<double>(0.0, 1.0)(e);
}
}  // namespace

Perturber::Perturber(const Config& cfg, const RobotSpec& spec)
    : spec_(spec),
      pc_(cfg.perturb),
      sensor_rng_(derive_seed({cfg.perturb.seed, kSensorStream})),
      motor_rng_(derive_seed({cfg.perturb.seed, kMotorStream})) {
  const double dt = cfg.trial.dt;
  if (pc_.push_impulse > 0) {
    push_first_ = std::lround(pc_.push_time / dt);
    const long n = std::max(1L, std::lround(pc_.push_duration / dt));
    push_end_ = push_first_ + n;
    const double f = pc_.push_impulse / (double(n) * dt);  // the impulse exactly
    push_force_ = {f * std::cos(pc_.push_dir_deg * kDeg), f * std::sin(pc_.push_dir_deg * kDeg), 0.0};
  }
  delay_ = std::size_t(std::lround(pc_.motor_delay_s / cfg.trial.control_dt));
}

void Perturber::sense(Eigen::VectorXd& inputs) {
  if (pc_.sensor_noise <= 0) return;
  for (Eigen::Index i = 0; i < inputs.size(); ++i) inputs(i) += pc_.sensor_noise * standard_normal(sensor_rng_);
}

void Perturber::command(std::span<const double> target, std::span<double> applied) {
  std::copy(target.begin(), target.end(), applied.begin());
  if (delay_ > 0) {
    // The servos hold the standing pose until the first delayed target arrives.
    if (queue_.empty())
      for (std::size_t k = 0; k < delay_; ++k) {
        std::vector<double> rest;
        for (const AxisSpec& a : spec_.axes) rest.push_back(a.rest_rad);
        queue_.push_back(std::move(rest));
      }
    queue_.emplace_back(target.begin(), target.end());
    std::copy(queue_.front().begin(), queue_.front().end(), applied.begin());
    queue_.pop_front();
  }
  if (pc_.motor_noise <= 0) return;
  for (std::size_t i = 0; i < spec_.axes.size(); ++i) {
    const AxisSpec& a = spec_.axes[i];
    const double noisy = applied[i] + pc_.motor_noise * (a.max_rad - a.min_rad) * standard_normal(motor_rng_);
    applied[i] = std::clamp(noisy, a.min_rad, a.max_rad);
  }
}

void Perturber::push(World& world, long step) const {
  if (step >= push_first_ && step < push_end_) world.add_force(spec_.torso, push_force_);
}

StartPose perturbed_start(const PerturbConfig& pc, const std::array<double, 3>& velocity) {
  StartPose p;
  p.yaw_rad = pc.start_yaw_deg * kDeg;
  p.pitch_rad = pc.start_pitch_deg * kDeg;
  p.velocity = velocity;
  if (pc.start_speed > 0) {
    p.velocity[0] += pc.start_speed * std::cos(pc.start_dir_deg * kDeg);
    p.velocity[1] += pc.start_speed * std::sin(pc.start_dir_deg * kDeg);
  }
  return p;
}

}  // namespace gaitevo
