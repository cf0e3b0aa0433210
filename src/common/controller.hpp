#pragma once
// The controller stage: one interface for whatever turns observations into joint targets.
// The Elman network (plain or mirrored, with its output filter and mapping), the balance
// reflex and the steering reflex are implementations; make_controller composes them from the configuration. A new
// controller (coupled oscillators, a CPG) is a new implementation, not a branch in the trial.
#include <algorithm>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "config.hpp"
#include "robot.hpp"
#include "state.hpp"

namespace gaitevo {

// What a controller sees at a control step.
struct Observation {
  const State& state;             // the engine-neutral state (poses, joints, contacts)
  const Eigen::VectorXd& inputs;  // the sensor table's values, in RobotSpec::sensors order
};

class Controller {
 public:
  virtual ~Controller() = default;
  // The network's genes and topology; a genome's (the reflex gain genes included) are
  // controller_layout's.
  virtual int gene_count() const = 0;
  virtual std::string topology() const = 0;  // e.g. "elman-i18-h20-o14"
  virtual void reset() = 0;
  // Sets the target angle of every actuated axis (rad, RobotSpec::axes order).
  virtual void act(const Observation& obs, std::span<double> targets) = 0;
  // The controller's own output per axis, in [-1, 1] (for traces).
  virtual std::span<const double> outputs() const = 0;
};

// A low-level controller under another (a reflex): the inner controller's genes, topology and
// outputs are its own; act() runs the inner one first (act_inner), then adds to its targets
// (nudge: within each axis's range).
class ReflexAround : public Controller {
 public:
  ReflexAround(std::unique_ptr<Controller> inner, const RobotSpec& spec) : inner_(std::move(inner)), spec_(spec) {}
  int gene_count() const override { return inner_->gene_count(); }
  std::string topology() const override { return inner_->topology(); }
  void reset() override { inner_->reset(); }
  std::span<const double> outputs() const override { return inner_->outputs(); }

 protected:
  void act_inner(const Observation& obs, std::span<double> targets) { inner_->act(obs, targets); }
  // targets[axis] += d, clamped to the axis's range.
  void nudge(std::span<double> targets, int axis, double d) const {
    const AxisSpec& a = spec_.axes[std::size_t(axis)];
    double& t = targets[std::size_t(axis)];
    t = std::clamp(t + d, a.min_rad, a.max_rad);
  }
  const RobotSpec& spec() const { return spec_; }

 private:
  std::unique_ptr<Controller> inner_;
  const RobotSpec& spec_;
};

// What the configured controller needs of a genome: its gene count and topology name (the
// name a genome file records, e.g. "elman-i18-h20-o14"). Everything that sizes or checks a
// genome asks this, not a particular controller.
struct ControllerLayout {
  int gene_count = 0;
  std::string topology;
  std::vector<std::string> inputs;  // the network's input names, in order (the sensor table)
};
ControllerLayout controller_layout(const RobotSpec& spec);

// The reflex gains among the genes (controller.reflex_gain_octaves > 0): the genome's last
// kReflexGenes genes, after the network's, scale posture_kp, posture_kd and step_kv.
inline constexpr int kReflexGenes = 3;
inline int reflex_gene_count(const ControllerConfig& cc) { return cc.reflex_gain_octaves > 0 ? kReflexGenes : 0; }
// The network's genes: all but the reflex genes at the end.
std::span<const double> network_genes(const ControllerConfig& cc, std::span<const double> genes);
// cc with the balance reflex's gains that the genome's reflex genes set (cc itself without them):
// gain x 2^(octaves (2 g - 1)), exactly the configured gain at g = 0.5.
ControllerConfig genome_reflex_gains(const ControllerConfig& cc, std::span<const double> genes);

// lesion_inputs (elman.hpp) on the network's genes of a genome for `spec`'s controller; the
// reflex genes kept.
std::vector<double> lesion_network_inputs(std::span<const double> genes, const RobotSpec& spec,
                                          const std::vector<std::string>& lesioned);
// A genome of `from`'s controller (inputs `from_names`) as one of `to`'s (`evolve --init-genome`):
// the network's genes by transfer_inputs (elman.hpp); the reflex genes copied when both have
// them and both scale the same gains by the same octaves, 0.5 (the configured gains) when only
// `to` has them. Throws std::invalid_argument when only `from` has them (its evolved gains
// would be lost), when they would scale other gains, or when the network's do not fit.
std::vector<double> transfer_genome(std::span<const double> genes, const RobotSpec& from,
                                    const std::vector<std::string>& from_names, const RobotSpec& to);

// The configured controller for `genes`: the Elman network (mirrored when
// controller.mirrored), under the balance reflex when any of its gains is set. control_period
// is the simulated time between two act() calls (s), for the output filter.
std::unique_ptr<Controller> make_controller(const RobotSpec& spec, const ControllerConfig& cc,
                                            std::span<const double> genes, double control_period);

// The Elman network of section 3.2 (elman.hpp), plain or mirrored, with the output filter and
// mapping to target angles (controller_elman.cpp).
std::unique_ptr<Controller> make_elman_controller(const RobotSpec& spec, const ControllerConfig& cc,
                                                  std::span<const double> genes, double control_period);

// Whether the configuration has a balance reflex (any of its gains set).
inline bool reflex_active(const ControllerConfig& cc) {
  return cc.posture_kp != 0 || cc.posture_kd != 0 || cc.step_kv != 0;
}
// The balance reflex around another controller (docs/MODEL.md): after the inner controller,
// a hip whose foot is on the ground counters torso pitch and roll; a swing hip steps along the
// centre of mass's velocity. Gains as in ControllerConfig (posture_kp, posture_kd, step_kv).
std::unique_ptr<Controller> with_balance_reflex(std::unique_ptr<Controller> inner, const RobotSpec& spec,
                                                const ControllerConfig& cc);

// Whether the configuration has a steering reflex.
inline bool steering_active(const ControllerConfig& cc) { return cc.steer_gain != 0 || cc.avoid_gain != 0; }
// The steering reflex around another controller (docs/MODEL.md "Steering reflex"): after the
// inner controller, turns toward the goal (the goal_sin/goal_cos inputs: the next waypoint or
// the lookahead point) and away from obstacles (the ray inputs) by the hips' rotation: a swing hip turns its foot by the turn asked
// for, a stance hip the body over its foot. With controller.steer_rate_deg_s the turn moves
// toward the one asked for by at most that rate (control_period: s between two act() calls).
std::unique_ptr<Controller> with_steering_reflex(std::unique_ptr<Controller> inner, const RobotSpec& spec,
                                                 const ControllerConfig& cc, double control_period);

}  // namespace gaitevo
