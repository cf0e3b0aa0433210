#include "elman.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "robot.hpp"

namespace gaitevo {

std::string ElmanTopology::fingerprint() const {
  return "elman-i" + std::to_string(inputs) + "-h" + std::to_string(hidden) + "-o" + std::to_string(outputs) +
         (mirrored ? "-mirrored" : "");
}

double bipolar_sigmoid(double c, double alpha) { return 2.0 / (1.0 + std::exp(-alpha * c)) - 1.0; }

ElmanNet::ElmanNet(const ElmanTopology& t, std::span<const double> genes, double weight_range, double alpha)
    : topology_(t), alpha_(alpha) {
  if (int(genes.size()) != t.gene_count())
    throw std::invalid_argument("ElmanNet: " + std::to_string(genes.size()) + " genes for topology " +
                                t.fingerprint() + " which needs " + std::to_string(t.gene_count()));
  std::size_t g = 0;
  auto w = [&]() { return (2.0 * genes[g++] - 1.0) * weight_range; };
  w_in_.resize(t.hidden, t.inputs);
  w_ctx_.resize(t.hidden, t.hidden);
  b_h_.resize(t.hidden);
  w_out_.resize(t.outputs, t.hidden);
  b_o_.resize(t.outputs);
  for (int r = 0; r < t.hidden; ++r)
    for (int c = 0; c < t.inputs; ++c) w_in_(r, c) = w();
  for (int r = 0; r < t.hidden; ++r)
    for (int c = 0; c < t.hidden; ++c) w_ctx_(r, c) = w();
  for (int r = 0; r < t.hidden; ++r) b_h_(r) = w();
  for (int r = 0; r < t.outputs; ++r)
    for (int c = 0; c < t.hidden; ++c) w_out_(r, c) = w();
  for (int r = 0; r < t.outputs; ++r) b_o_(r) = w();
  reset();
}

std::vector<double> lesion_inputs(std::span<const double> genes, const ElmanTopology& t,
                                  const std::vector<std::string>& names, const std::vector<std::string>& lesioned) {
  if (int(genes.size()) != t.gene_count() || int(names.size()) != t.inputs)
    throw std::invalid_argument("genes or input names do not fit " + t.fingerprint());
  std::vector<double> out(genes.begin(), genes.end());
  for (const std::string& name : lesioned) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::invalid_argument("no input named '" + name + "'");
    const int c = int(it - names.begin());
    for (int r = 0; r < t.hidden; ++r) out[std::size_t(r * t.inputs + c)] = 0.5;
  }
  return out;
}

std::vector<double> transfer_inputs(std::span<const double> genes, const ElmanTopology& from,
                                    const std::vector<std::string>& from_names, const ElmanTopology& to,
                                    const std::vector<std::string>& to_names) {
  if (from.hidden != to.hidden || from.outputs != to.outputs || from.mirrored != to.mirrored)
    throw std::invalid_argument("the networks differ beyond their inputs (" + from.fingerprint() + " vs " +
                                to.fingerprint() + "): only inputs may be added or removed");
  if (int(genes.size()) != from.gene_count() || int(from_names.size()) != from.inputs || int(to_names.size()) != to.inputs)
    throw std::invalid_argument("genes or input names do not fit " + from.fingerprint());
  std::vector<int> source(std::size_t(to.inputs), -1);  // the old input column of each new one
  for (int c = 0; c < to.inputs; ++c)
    for (int k = 0; k < from.inputs; ++k)
      if (from_names[std::size_t(k)] == to_names[std::size_t(c)]) source[std::size_t(c)] = k;
  std::vector<double> out;
  out.reserve(std::size_t(to.gene_count()));
  for (int r = 0; r < to.hidden; ++r)
    for (int c = 0; c < to.inputs; ++c) {
      const int k = source[std::size_t(c)];
      out.push_back(k < 0 ? 0.5 : genes[std::size_t(r * from.inputs + k)]);
    }
  const std::size_t rest = std::size_t(from.hidden) * std::size_t(from.inputs);
  out.insert(out.end(), genes.begin() + std::ptrdiff_t(rest), genes.end());
  return out;
}

void ElmanNet::reset() {
  context_ = Eigen::VectorXd::Zero(topology_.hidden);
  hidden_ = Eigen::VectorXd::Zero(topology_.hidden);
  output_ = Eigen::VectorXd::Zero(topology_.outputs);
}

const Eigen::VectorXd& ElmanNet::step(const Eigen::VectorXd& input) {
  hidden_.noalias() = w_in_ * input;
  hidden_.noalias() += w_ctx_ * context_;
  hidden_ += b_h_;
  for (int i = 0; i < topology_.hidden; ++i) hidden_(i) = bipolar_sigmoid(hidden_(i), alpha_);
  context_ = hidden_;
  output_.noalias() = w_out_ * hidden_;
  output_ += b_o_;
  for (int i = 0; i < topology_.outputs; ++i) output_(i) = bipolar_sigmoid(output_(i), alpha_);
  return output_;
}

ElmanTopology topology_for(const RobotSpec& spec) {
  const bool m = spec.controller.mirrored;
  return {int(spec.input_names.size()), spec.controller.hidden, int(spec.axes.size()) / (m ? 2 : 1), m};
}

}  // namespace gaitevo
