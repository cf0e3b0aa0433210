// Which engine runs a trial: trial.engine, and whether this build has it.
#include <cmath>

#include "errors.hpp"
#include "world.hpp"
#ifdef GAITEVO_HAVE_MUJOCO
#include "world_mujoco.hpp"
#endif

namespace gaitevo {

bool mujoco_built() {
#ifdef GAITEVO_HAVE_MUJOCO
  return true;
#else
  return false;
#endif
}

bool bodies_diverged(const State& s, double max_speed) {
  constexpr double kMaxAngularSpeed = 100.0;  // rad/s: a body spinning faster has diverged
  for (const BodyState& b : s.bodies) {
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(b.pos[k]) || !std::isfinite(b.vel[k]) || !std::isfinite(b.omega[k]) || std::fabs(b.pos[k]) > 1e4)
        return true;
    const auto& v = b.vel;
    const auto& w = b.omega;
    if (v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > max_speed * max_speed) return true;
    if (w[0] * w[0] + w[1] * w[1] + w[2] * w[2] > kMaxAngularSpeed * kMaxAngularSpeed) return true;
  }
  return false;
}

void tilt_pose(const StartPose& start, std::array<double, 3>& pos, std::array<double, 9>& rot) {
  if (start.pitch_rad == 0.0) return;
  // Rt = Rz(yaw) Ry(pitch) Rz(-yaw): the tilt about the robot's lateral axis, in the world.
  const double cy = std::cos(start.yaw_rad), sy = std::sin(start.yaw_rad);
  const double cp = std::cos(start.pitch_rad), sp = std::sin(start.pitch_rad);
  const std::array<double, 3> a{-sy, cy, 0.0};  // the lateral axis
  double R[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double cross[3][3] = {{0, -a[2], a[1]}, {a[2], 0, -a[0]}, {-a[1], a[0], 0}};
      R[i][j] = (i == j ? cp : 0.0) + (1 - cp) * a[std::size_t(i)] * a[std::size_t(j)] + sp * cross[i][j];
    }
  const std::array<double, 3> pivot{cy * start.pitch_pivot_x, sy * start.pitch_pivot_x, 0.0};
  std::array<double, 3> d{pos[0] - pivot[0], pos[1] - pivot[1], pos[2] - pivot[2]};
  std::array<double, 9> r = rot;
  for (int i = 0; i < 3; ++i) {
    pos[std::size_t(i)] = pivot[std::size_t(i)] + R[i][0] * d[0] + R[i][1] * d[1] + R[i][2] * d[2];
    for (int j = 0; j < 3; ++j)
      rot[std::size_t(3 * i + j)] = R[i][0] * r[std::size_t(j)] + R[i][1] * r[std::size_t(3 + j)] + R[i][2] * r[std::size_t(6 + j)];
  }
}

std::unique_ptr<World> make_world(const RobotSpec& spec, const WorldSpec& scene, const Config& cfg,
                                  const StartPose& start) {
  if (cfg.trial.engine == "mujoco") {
#ifdef GAITEVO_HAVE_MUJOCO
    return make_mujoco_world(spec, scene, cfg, start);
#else
    throw ConfigError("trial.engine: \"mujoco\": this gaitevo was built without MuJoCo");
#endif
  }
  ode_prepare_trial();
  return make_ode_world(spec, scene, cfg, start);
}

}  // namespace gaitevo
