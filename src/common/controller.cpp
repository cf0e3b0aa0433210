// Which controller a configuration asks for, composed from the implementations (the Elman
// network, the balance and steering reflexes around it). A new controller type is a new file with its class
// and a case here.
#include "controller.hpp"

#include <cmath>
#include <stdexcept>

#include "elman.hpp"

namespace gaitevo {

ControllerLayout controller_layout(const RobotSpec& spec) {
  const ElmanTopology t = topology_for(spec);
  const int reflex = reflex_gene_count(spec.controller);
  return {t.gene_count() + reflex, t.fingerprint() + (reflex > 0 ? "-reflex" + std::to_string(reflex) : ""),
          spec.input_names};
}

std::span<const double> network_genes(const ControllerConfig& cc, std::span<const double> genes) {
  const std::size_t reflex = std::size_t(reflex_gene_count(cc));
  if (genes.size() < reflex) throw std::invalid_argument("fewer genes than the reflex genes");
  return genes.first(genes.size() - reflex);
}

namespace {
// The reflex genes: those after the network's (none without controller.reflex_gain_octaves).
std::span<const double> reflex_genes(const ControllerConfig& cc, std::span<const double> genes) {
  return genes.subspan(network_genes(cc, genes).size());
}
}  // namespace

ControllerConfig genome_reflex_gains(const ControllerConfig& cc, std::span<const double> genes) {
  ControllerConfig out = cc;
  if (reflex_gene_count(cc) == 0) return out;
  const std::span<const double> tail = reflex_genes(cc, genes);
  const auto scale = [&](double g) { return std::exp2(cc.reflex_gain_octaves * (2 * g - 1)); };
  out.posture_kp = cc.posture_kp * scale(tail[0]);
  out.posture_kd = cc.posture_kd * scale(tail[1]);
  out.step_kv = cc.step_kv * scale(tail[2]);
  return out;
}

std::vector<double> lesion_network_inputs(std::span<const double> genes, const RobotSpec& spec,
                                          const std::vector<std::string>& lesioned) {
  std::vector<double> out = lesion_inputs(network_genes(spec.controller, genes), topology_for(spec), spec.input_names, lesioned);
  const std::span<const double> tail = reflex_genes(spec.controller, genes);
  out.insert(out.end(), tail.begin(), tail.end());
  return out;
}

std::vector<double> transfer_genome(std::span<const double> genes, const RobotSpec& from,
                                    const std::vector<std::string>& from_names, const RobotSpec& to) {
  const int had = reflex_gene_count(from.controller), wants = reflex_gene_count(to.controller);
  if (had > 0 && wants == 0)
    throw std::invalid_argument("it carries reflex genes (controller.reflex_gain_octaves), which this configuration lacks: "
                                "set controller.reflex_gain_octaves > 0");
  const ControllerConfig &fc = from.controller, &tc = to.controller;
  if (had > 0 && (fc.reflex_gain_octaves != tc.reflex_gain_octaves || fc.posture_kp != tc.posture_kp ||
                  fc.posture_kd != tc.posture_kd || fc.step_kv != tc.step_kv))
    throw std::invalid_argument("its reflex genes scale other gains (controller.reflex_gain_octaves, posture_kp, posture_kd, "
                                "step_kv differ from this configuration's), so they would give it other gains here");
  std::vector<double> out =
      transfer_inputs(network_genes(fc, genes), topology_for(from), from_names, topology_for(to), to.input_names);
  const std::span<const double> tail = reflex_genes(fc, genes);
  if (had > 0) out.insert(out.end(), tail.begin(), tail.end());
  else out.insert(out.end(), std::size_t(wants), 0.5);
  return out;
}

std::unique_ptr<Controller> make_controller(const RobotSpec& spec, const ControllerConfig& cc,
                                            std::span<const double> genes, double control_period) {
  std::unique_ptr<Controller> c = make_elman_controller(spec, cc, network_genes(cc, genes), control_period);
  if (reflex_active(cc)) c = with_balance_reflex(std::move(c), spec, genome_reflex_gains(cc, genes));
  if (steering_active(cc)) c = with_steering_reflex(std::move(c), spec, cc, control_period);
  return c;
}

}  // namespace gaitevo
