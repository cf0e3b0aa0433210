#include "recorder.hpp"

namespace gaitevo {

TrialRecorder::TrialRecorder(TrialRecording& rec, const RobotSpec& spec, const WorldSpec& scene)
    : rec_(rec), torso_(spec.torso) {
  rec.world = scene;
  rec.trace.clear();
  rec.frames.clear();
  rec.commands.clear();
  rec.io.clear();
  rec.trace_columns = {"time_s"};
  for (auto& a : spec.axes) rec.trace_columns.push_back(a.name + "_angle_rad");
  for (auto& a : spec.axes) rec.trace_columns.push_back(a.name + "_output");
  for (const char* c : {"com_x_m", "com_y_m", "com_z_m", "l_contact", "r_contact"}) rec.trace_columns.push_back(c);
}

void TrialRecorder::record(const State& s, std::span<const double> outputs) {
  if (rec_.want_trace) {
    std::vector<double> row{s.time};
    row.insert(row.end(), s.angle.begin(), s.angle.end());
    row.insert(row.end(), outputs.begin(), outputs.end());
    row.insert(row.end(), {s.com[0], s.com[1], s.com[2], s.touch.left ? 1.0 : 0.0, s.touch.right ? 1.0 : 0.0});
    rec_.trace.push_back(std::move(row));
  }
  if (rec_.want_frames) {
    std::vector<double> row{s.time};
    for (const BodyState& b : s.bodies)
      row.insert(row.end(), {b.pos[0], b.pos[1], b.pos[2], b.quat[0], b.quat[1], b.quat[2], b.quat[3]});
    rec_.frames.push_back(std::move(row));
  }
}

void TrialRecorder::io(const State& s, const Eigen::VectorXd& inputs, std::span<const double> outputs,
                       std::span<const double> targets, std::span<const double> speeds) {
  if (!rec_.want_io) return;
  TrialRecording::ControlStep c;
  c.inputs.assign(inputs.data(), inputs.data() + inputs.size());
  c.outputs.assign(outputs.begin(), outputs.end());
  const BodyState& torso = s.bodies[std::size_t(torso_)];
  c.torso_rot = torso.rot;
  c.torso_omega = torso.omega;
  c.com_vel = s.com_vel;
  c.touch = {s.touch.left, s.touch.right};
  c.time = s.time;
  c.angles.assign(s.angle.begin(), s.angle.end());
  c.rates.assign(s.rate.begin(), s.rate.end());
  c.targets.assign(targets.begin(), targets.end());
  c.speeds.assign(speeds.begin(), speeds.end());
  rec_.io.push_back(std::move(c));
}

void TrialRecorder::command(std::span<const double> speed) {
  if (rec_.want_commands) rec_.commands.emplace_back(speed.begin(), speed.end());
}

}  // namespace gaitevo
