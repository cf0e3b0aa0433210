#pragma once
// A test-only controller: every axis follows a sine about its standing pose. It implements
// the Controller interface without touching the trial loop, as a coupled-oscillator
// controller would.
#include <cmath>
#include <numbers>
#include <vector>

#include "controller.hpp"

namespace gaitevo::test {

class SineController final : public Controller {
 public:
  SineController(const RobotSpec& spec, double amplitude_rad, double hz)
      : spec_(spec), amplitude_(amplitude_rad), hz_(hz), out_(spec.axes.size(), 0.0) {}
  int gene_count() const override { return 0; }
  std::string topology() const override { return "sine"; }
  void reset() override { std::fill(out_.begin(), out_.end(), 0.0); ++resets; }
  std::span<const double> outputs() const override { return out_; }
  void act(const Observation& obs, std::span<double> targets) override {
    ++calls;
    for (std::size_t i = 0; i < spec_.axes.size(); ++i) {
      const AxisSpec& a = spec_.axes[i];
      // The two sides half a period apart.
      out_[i] = std::sin(2 * std::numbers::pi * hz_ * obs.state.time + (a.side == 0 ? 0.0 : std::numbers::pi));
      targets[i] = std::clamp(a.rest_rad + amplitude_ * out_[i], a.min_rad, a.max_rad);
    }
  }
  int calls = 0, resets = 0;

 private:
  const RobotSpec& spec_;
  double amplitude_, hz_;
  std::vector<double> out_;
};

}  // namespace gaitevo::test
