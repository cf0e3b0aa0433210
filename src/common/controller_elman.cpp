// The Elman network as a controller: plain (one network, one output per axis) or mirrored
// (one network per side with shared weights; the right copy reads the mirrored inputs), then
// the output low-pass (controller.output_tau) and the mapping to target angles.
#include <cmath>
#include <stdexcept>

#include "controller.hpp"
#include "elman.hpp"

namespace gaitevo {
namespace {

class ElmanController final : public Controller {
 public:
  ElmanController(const RobotSpec& spec, const ControllerConfig& cc, std::span<const double> genes,
                  double control_period)
      : spec_(spec),
        topo_(topology_for(spec)),
        net_(topo_, genes, cc.weight_range, cc.sigmoid_alpha),
        range_mapping_(cc.output_mapping == "range"),
        tau_(cc.output_tau),
        // Exact for an input held constant over the control period.
        smooth_(tau_ > 0 ? 1.0 - std::exp(-control_period / tau_) : 1.0),
        raw_(spec.axes.size(), 0.0),
        output_(spec.axes.size(), 0.0) {
    if (topo_.mirrored) {
      net_right_ = std::make_unique<ElmanNet>(topo_, genes, cc.weight_range, cc.sigmoid_alpha);
      input_right_.resize(topo_.inputs);
      for (std::size_t i = 0; i < spec.axes.size(); ++i)
        if (spec.axes[i].side == 0) left_axes_.push_back(i);
      if (int(left_axes_.size()) != topo_.outputs)
        throw std::logic_error("mirrored controller: " + std::to_string(left_axes_.size()) + " left axes for " +
                               std::to_string(topo_.outputs) + " outputs");
    }
  }

  int gene_count() const override { return topo_.gene_count(); }
  std::string topology() const override { return topo_.fingerprint(); }
  void reset() override {
    net_.reset();
    if (net_right_) net_right_->reset();
    std::fill(output_.begin(), output_.end(), 0.0);
  }
  std::span<const double> outputs() const override { return output_; }

  void act(const Observation& obs, std::span<double> targets) override {
    network(obs.inputs);
    for (std::size_t i = 0; i < spec_.axes.size(); ++i) {
      const AxisSpec& a = spec_.axes[i];
      if (tau_ > 0) output_[i] += smooth_ * (raw_[i] - output_[i]);
      else output_[i] = raw_[i];
      const double o = output_[i];
      if (range_mapping_) targets[i] = a.min_rad + 0.5 * (o + 1) * (a.max_rad - a.min_rad);
      else targets[i] = a.rest_rad + (o >= 0 ? o * (a.max_rad - a.rest_rad) : o * (a.rest_rad - a.min_rad));
    }
  }

 private:
  // The network's raw output per axis.
  void network(const Eigen::VectorXd& in) {
    const Eigen::VectorXd& out = net_.step(in);
    if (!topo_.mirrored) {
      for (std::size_t i = 0; i < raw_.size(); ++i) raw_[i] = out(Eigen::Index(i));
      return;
    }
    for (std::size_t i = 0; i < spec_.sensors.size(); ++i) {
      const SensorSpec& s = spec_.sensors[i];
      input_right_(Eigen::Index(i)) = s.mirror_sign * in(Eigen::Index(s.mirror));
    }
    const Eigen::VectorXd& out_r = net_right_->step(input_right_);
    for (std::size_t j = 0; j < left_axes_.size(); ++j) {
      raw_[left_axes_[j]] = out(Eigen::Index(j));
      raw_[std::size_t(spec_.axes[left_axes_[j]].mirror)] = out_r(Eigen::Index(j));
    }
  }

  const RobotSpec& spec_;
  ElmanTopology topo_;
  ElmanNet net_;
  std::unique_ptr<ElmanNet> net_right_;  // mirrored: the right side's copy
  Eigen::VectorXd input_right_;          // mirrored: what the right copy reads
  std::vector<std::size_t> left_axes_;   // mirrored: axis driven by each network output
  bool range_mapping_;
  double tau_, smooth_;
  std::vector<double> raw_;     // network output per axis
  std::vector<double> output_;  // after the low-pass
};

}  // namespace

std::unique_ptr<Controller> make_elman_controller(const RobotSpec& spec, const ControllerConfig& cc,
                                                  std::span<const double> genes, double control_period) {
  return std::make_unique<ElmanController>(spec, cc, genes, control_period);
}

}  // namespace gaitevo
