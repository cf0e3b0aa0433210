#pragma once
// Elman recurrent network (section 3.2): input, hidden, context (previous hidden state)
// and output layers; the bipolar sigmoid of equation 2 on hidden, context and outputs.
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace gaitevo {

struct ElmanTopology {
  int inputs = 0;
  int hidden = 0;   // the context layer has as many neurons
  int outputs = 0;
  bool mirrored = false;  // one copy per side (outputs are one side's axes)

  // Genes: hidden x (inputs + hidden) weights, hidden biases, outputs x hidden weights,
  // output biases.
  int gene_count() const { return hidden * (inputs + hidden) + hidden + outputs * hidden + outputs; }
  std::string fingerprint() const;  // "elman-i18-h20-o14", "elman-i22-h20-o7-mirrored"
};

// s(c) = 2/(1+exp(-a c)) - 1, in (-1, 1).
double bipolar_sigmoid(double c, double alpha);

class ElmanNet {
 public:
  // Decodes genes in [0,1] into weights in [-weight_range, weight_range]:
  // w = (2 g - 1) * weight_range. genes.size() must equal topology.gene_count().
  ElmanNet(const ElmanTopology& topology, std::span<const double> genes, double weight_range,
           double alpha);

  // One step: hidden = s(W_in x + W_ctx context + b_h); context = hidden;
  // output = s(W_out hidden + b_o). Returns the outputs.
  const Eigen::VectorXd& step(const Eigen::VectorXd& input);
  void reset();  // context to zero

  const ElmanTopology& topology() const { return topology_; }
  const Eigen::MatrixXd& w_in() const { return w_in_; }
  const Eigen::MatrixXd& w_ctx() const { return w_ctx_; }
  const Eigen::VectorXd& b_h() const { return b_h_; }
  const Eigen::MatrixXd& w_out() const { return w_out_; }
  const Eigen::VectorXd& b_o() const { return b_o_; }

 private:
  ElmanTopology topology_;
  double alpha_;
  Eigen::MatrixXd w_in_;   // hidden x inputs
  Eigen::MatrixXd w_ctx_;  // hidden x hidden (context -> hidden)
  Eigen::VectorXd b_h_;    // hidden
  Eigen::MatrixXd w_out_;  // outputs x hidden
  Eigen::VectorXd b_o_;    // outputs
  Eigen::VectorXd context_, hidden_, output_;
};

// The genes with every input weight of the inputs `lesioned` set to gene 0.5 (weight 0): the
// network ignores those inputs (`gaitevo courses --lesion`, the sensor ablation). Throws
// std::invalid_argument for a name that is not among `names`.
std::vector<double> lesion_inputs(std::span<const double> genes, const ElmanTopology& t,
                                  const std::vector<std::string>& names, const std::vector<std::string>& lesioned);

// The genes of a network with the inputs `to_names` from those of one with `from_names`, the
// same hidden and output layers (`gaitevo evolve --init-genome`): input weights of inputs both
// have are copied, an input only the new network has gets gene 0.5 (weight 0: it starts
// ignored), one only the old has is dropped; every other gene is copied. Throws
// std::invalid_argument naming what differs.
std::vector<double> transfer_inputs(std::span<const double> genes, const ElmanTopology& from,
                                    const std::vector<std::string>& from_names, const ElmanTopology& to,
                                    const std::vector<std::string>& to_names);

// The topology that the robot spec and controller config imply.
struct RobotSpec;
ElmanTopology topology_for(const RobotSpec& spec);

}  // namespace gaitevo
