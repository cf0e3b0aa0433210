// gaitevo info (topology, inputs, outputs, gene count) and gaitevo config (keys, defaults).
#include <iostream>

#include "cli_common.hpp"
#include "controller.hpp"
#include "elman.hpp"
#include "robot.hpp"

namespace gaitevo::cli {

void register_info(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ConfigOptions>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("info", "Print the robot, the network topology, its inputs and outputs, and the gene count");
  add_config_options(*cmd, *o);
  cmd->add_flag("--json", *json, "print JSON instead of text");
  cmd->callback([o, json, &exit_code] {
    const Config cfg = build_config(*o);
    const RobotSpec spec = make_robot_spec(cfg);
    const ElmanTopology t = topology_for(spec);
    const ControllerLayout layout = controller_layout(spec);
    const int reflex_genes = layout.gene_count - t.gene_count();  // after the network's
    nlohmann::ordered_json j;
    j["topology"] = layout.topology;
    j["inputs"] = spec.input_names;
    j["hidden"] = t.hidden;
    std::vector<std::string> outs;
    for (auto& a : spec.axes) outs.push_back(a.name);
    j["outputs"] = outs;
    j["gene_count"] = layout.gene_count;
    j["reflex_genes"] = reflex_genes;
    j["bodies"] = spec.bodies.size();
    j["joints"] = spec.joints.size();
    j["mass_kg"] = total_mass(spec);
    j["model_fingerprint"] = model_fingerprint(cfg);
    if (*json) {
      std::cout << j.dump() << "\n";
    } else {
      std::cout << "topology:    " << layout.topology << " (Elman: " << t.inputs << " inputs, " << t.hidden
                << " hidden + " << t.hidden << " context, " << t.outputs << " outputs"
                << (reflex_genes > 0 ? "; " + std::to_string(reflex_genes) + " reflex gain genes" : "")
                << ")\n"
                << "gene count:  " << layout.gene_count << "\n"
                << "robot:       " << spec.bodies.size() << " bodies, " << spec.joints.size() << " joints, "
                << total_mass(spec) << " kg\n"
                << "model:       " << model_fingerprint(cfg) << "\ninputs:\n";
      for (std::size_t i = 0; i < spec.input_names.size(); ++i) std::cout << "  " << i << " " << spec.input_names[i] << "\n";
      std::cout << "outputs:\n";
      for (std::size_t i = 0; i < spec.axes.size(); ++i) std::cout << "  " << i << " " << spec.axes[i].name << "\n";
    }
    exit_code = 0;
  });
}

void register_config(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ConfigOptions>();
  auto defaults = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("config", "Print every configuration key (--defaults) or the resolved configuration");
  add_config_options(*cmd, *o);
  cmd->add_flag("--defaults", *defaults, "every key with its default, unit and valid range");
  cmd->callback([o, defaults, &exit_code] {
    if (*defaults) std::cout << describe_defaults();
    else std::cout << to_toml(build_config(*o));
    exit_code = 0;
  });
}

}  // namespace gaitevo::cli
