// Which controller a configuration asks for, composed from the implementations (the Elman
// network, the balance and steering reflexes around it). A new controller type is a new file with its class
// and a case here.
#include "controller.hpp"

#include "elman.hpp"

namespace gaitevo {

ControllerLayout controller_layout(const RobotSpec& spec) {
  const ElmanTopology t = topology_for(spec);
  return {t.gene_count(), t.fingerprint(), spec.input_names};
}

std::unique_ptr<Controller> make_controller(const RobotSpec& spec, const ControllerConfig& cc,
                                            std::span<const double> genes, double control_period) {
  std::unique_ptr<Controller> c = make_elman_controller(spec, cc, genes, control_period);
  if (reflex_active(cc)) c = with_balance_reflex(std::move(c), spec, cc);
  if (steering_active(cc)) c = with_steering_reflex(std::move(c), spec, cc, control_period);
  return c;
}

}  // namespace gaitevo
