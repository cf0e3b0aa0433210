#include "trial.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "controller.hpp"
#include "course.hpp"
#include "detour.hpp"
#include "fitness.hpp"
#include "hash.hpp"
#include "metrics.hpp"
#include "obstacle_gap.hpp"
#include "perturb.hpp"
#include "recorder.hpp"
#include "sensors.hpp"
#include "terrain.hpp"
#include "world.hpp"

namespace gaitevo {
namespace {

// The trial's clock: physics steps, the control period, the ends of the trial and the hold.
struct TrialClock {
  double dt;
  long trial_steps;  // the trial (trial.duration)
  long total_steps;  // the trial and the hold (fitness.hold_s)
  long ctrl_every;   // physics steps per control period

  explicit TrialClock(const Config& cfg)
      : dt(cfg.trial.dt),
        trial_steps(std::lround(cfg.trial.duration / cfg.trial.dt)),
        total_steps(trial_steps + std::lround(cfg.fitness.hold_s / cfg.trial.dt)),
        ctrl_every(std::max(1L, std::lround(cfg.trial.control_dt / cfg.trial.dt))) {}

  double control_period() const { return dt * double(ctrl_every); }
  bool control(long step) const { return step % ctrl_every == 0; }
  // After `step`: the end of a control period, or the last step of the trial or the hold.
  bool period_end(long step) const {
    return (step + 1) % ctrl_every == 0 || step + 1 == trial_steps || step + 1 == total_steps;
  }
  bool in_hold(long step) const { return step + 1 > trial_steps; }
};

// Velocity servos: each axis turns towards its target at gain x error, capped (rad/s).
void servo(const RobotSpec& spec, const RobotConfig& rc, const State& s, std::span<const double> target,
           std::span<double> speed) {
  for (std::size_t i = 0; i < spec.axes.size(); ++i)
    speed[i] = std::clamp(rc.servo_gain * (target[i] - s.angle[i]), -rc.max_joint_speed, rc.max_joint_speed);
}

// FNV-1a over the position and quaternion bytes of every body.
void hash_poses(const State& s, std::uint64_t& h) {
  for (const BodyState& b : s.bodies) {
    const std::array<double, 7> v{b.pos[0], b.pos[1], b.pos[2], b.quat[0], b.quat[1], b.quat[2], b.quat[3]};
    h = fnv1a64(std::as_bytes(std::span(v)), h);
  }
}
// The golden pose hash has always started here (hash.hpp).
constexpr std::uint64_t kFnvOffset = kFingerprintOffset;

// Everything one trial works on: the read-only model and scene, and the mutable state.
struct TrialRun {
  const RobotSpec& spec;
  const Config& cfg;
  const Course course;
  const WorldSpec scene;
  const TrialClock clock;
  std::unique_ptr<World> world;
  State state;

  TrialRun(const RobotSpec& sp, const Config& c, const TrialOptions& options)
      : spec(sp), cfg(c), course(course_of(c.world)), scene(make_world_spec(c, course)), clock(c) {
    StartPose start = stand_on_terrain(spec, c.world, perturbed_start(c.perturb, options.push_velocity));
    start = at_course_start(course, scene, start);
    start.joint_power = options.measure_energy;
    world = make_world(spec, scene, cfg, start);
    world->observe(state);
  }

  // One physics step after contacts and commands: integrate, then observe.
  void advance(long step, std::uint64_t* pose_hash, std::uint64_t& hash) {
    world->step(clock.dt);
    state.time = double(step + 1) * clock.dt;
    world->observe(state);
    if (pose_hash) hash_poses(state, hash);
  }
};

// The physics floor of `gaitevo bench`: recorded motor commands instead of sensors and the
// controller; no metrics.
TrialResult replay_trial(TrialRun& run, const std::vector<std::vector<double>>& commands, std::uint64_t* pose_hash) {
  std::uint64_t hash = kFnvOffset;
  const long last = std::min<long>(run.clock.total_steps, long(commands.size()));
  long step = 0;
  for (; step < last; ++step) {
    run.world->collide(run.state.touch);
    run.world->actuate(commands[std::size_t(step)]);
    run.advance(step, pose_hash, hash);
  }
  if (pose_hash) *pose_hash = hash;
  TrialResult r;
  r.steps = int(step);
  r.time_s = double(step) * run.clock.dt;
  return r;
}

// The stages that measure the trial: metrics, the course, the gap kept to its obstacles and,
// when asked, the recorder.
struct Observers {
  TrialMetrics& metrics;
  CourseTracker& course;
  ObstacleGap& gap;
  TrialRecorder* recorder;
};

// The bookkeeping at the end of a control period; false when the trial ends here (a
// divergence, a fall with trial.stop_on_fall, or the course completed).
bool end_of_period(TrialRun& run, long step, const Observers& o, const Controller& controller) {
  TrialMetrics& metrics = o.metrics;
  const double max_speed = run.cfg.trial.diverge_speed;
  const State& s = run.state;
  if (run.clock.in_hold(step)) return !(run.world->diverged(s, max_speed) || metrics.fallen(s));
  if (run.world->diverged(s, max_speed)) {
    metrics.mark_diverged();
    return false;
  }
  metrics.sample(s);
  if (!metrics.has_fallen()) {  // the course ends at the fall
    o.course.sample(run.state);
    o.gap.sample(s);  // nothing to do without tall obstacles
  }
  if (o.recorder) o.recorder->record(s, controller.outputs());
  if (metrics.fallen(s) && metrics.mark_fall(s) && run.cfg.trial.stop_on_fall) return false;
  return !o.course.completed();
}

}  // namespace

TrialResult run_trial(const RobotSpec& spec, Controller& controller, const Config& cfg, TrialRecording* rec,
                      const TrialOptions& options, std::uint64_t* pose_hash) {
  TrialRun run(spec, cfg, options);
  if (options.replay_commands) return replay_trial(run, *options.replay_commands, pose_hash);
  State& s = run.state;
  TrialMetrics metrics(spec, run.scene, cfg, s);
  std::optional<TrialRecorder> recorder;
  if (rec) recorder.emplace(*rec, spec, run.scene);
  CourseTracker course(run.course, run.clock.control_period(), cfg.controller.heading_lookahead_m);
  course.start(s);
  ObstacleGap gap(spec, run.course);
  const RangeFinder rays(spec, run.scene, cfg.controller);
  DetourPlanner detour(spec, run.scene, cfg.controller);
  Perturber perturb(cfg, spec);
  const std::size_t n_axes = spec.axes.size();
  Eigen::VectorXd inputs(Eigen::Index(spec.sensors.size()));
  std::vector<double> target(n_axes), applied(n_axes), speed(n_axes, 0.0);
  for (std::size_t i = 0; i < n_axes; ++i) applied[i] = target[i] = spec.axes[i].rest_rad;
  controller.reset();
  const Observers observers{metrics, course, gap, recorder ? &*recorder : nullptr};
  std::uint64_t hash = kFnvOffset;
  long step = 0;
  for (; step < run.clock.total_steps; ++step) {
    // 1 - Contacts of this step, computed fresh: nothing carries over from a previous trial.
    run.world->collide(s.touch);
    metrics.contact(s.touch);
    // 2 - Sensors and controller at the control rate, through the perturbations.
    const bool control = run.clock.control(step);
    if (control) {
      if (rays.active()) rays.scan(s);
      if (detour.active()) detour.steer(s, course.goal());
      read_sensors(spec.sensors, s, inputs);
      perturb.sense(inputs);
      controller.act({s, inputs}, target);
      perturb.command(target, applied);
    }
    // 3 - Servos and pushes, then physics.
    servo(spec, cfg.robot, s, applied, speed);
    if (recorder) {
      if (control) recorder->io(s, inputs, controller.outputs(), target, speed);
      recorder->command(speed);
    }
    run.world->actuate(speed);
    perturb.push(*run.world, step);
    run.advance(step, pose_hash, hash);
    if (!run.clock.in_hold(step)) metrics.work(s, run.clock.dt);
    // 4 - Bookkeeping at the end of each control period: divergence, fall, gait, recording.
    if (run.clock.period_end(step) && !end_of_period(run, step, observers, controller)) {
      ++step;  // this step was taken
      break;
    }
  }
  if (pose_hash) *pose_hash = hash;
  TrialResult r = metrics.result(int(step));
  course.fill(r, metrics.fall_or_end());
  gap.fill(r);
  r.fitness = trial_fitness(r, cfg.fitness, cfg.trial.duration);
  return r;
}

TrialResult run_trial(const RobotSpec& spec, std::span<const double> genes, const Config& cfg, TrialRecording* rec,
                      const TrialOptions& options, std::uint64_t* pose_hash) {
  if (options.replay_commands) {
    TrialRun run(spec, cfg, options);
    return replay_trial(run, *options.replay_commands, pose_hash);
  }
  const double period = TrialClock(cfg).control_period();
  std::unique_ptr<Controller> controller = make_controller(spec, cfg.controller, genes, period);
  return run_trial(spec, *controller, cfg, rec, options, pose_hash);
}

TrialResult evaluate_plain(const RobotSpec& spec, std::span<const double> genes, const Config& cfg,
                           TrialRecording* recording, bool measure_energy) {
  TrialOptions plain;
  plain.measure_energy = measure_energy;
  TrialResult r = run_trial(spec, genes, cfg, recording, plain);
  const double p = cfg.fitness.robust_push;
  const std::array<std::array<double, 3>, 8> pushes{{{0, p, 0}, {0, -p, 0}, {p, 0, 0}, {-p, 0, 0},
                                                      {p, p, 0}, {p, -p, 0}, {-p, p, 0}, {-p, -p, 0}}};
  for (int k = 1; k < cfg.fitness.robust_trials; ++k) {
    TrialOptions push;
    push.push_velocity = pushes[std::size_t(k - 1)];
    r.fitness = std::min(r.fitness, run_trial(spec, genes, cfg, nullptr, push).fitness);
  }
  return r;
}

TrialResult evaluate_genes(const Config& cfg, std::span<const double> genes) {
  const RobotSpec spec = make_robot_spec(cfg);
  return evaluate_plain(spec, genes, cfg);
}

}  // namespace gaitevo
