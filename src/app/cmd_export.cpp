// gaitevo export: the robot and its scene for another engine (issue 15). --mjcf FILE writes
// MuJoCo's MJCF (mjcf.hpp: the mapping, the actuators in network-output order, a "stand"
// keyframe), for a configuration (--config, --set) or a genome's own (--genome).
#include <iostream>

#include "cli_common.hpp"
#include "course.hpp"
#include "errors.hpp"
#include "fsutil.hpp"
#include "genome.hpp"
#include "mjcf.hpp"
#include "robot.hpp"
#include "terrain.hpp"

namespace gaitevo::cli {
namespace {

struct ExportOptions {
  ConfigOptions config;
  std::string genome_path;
  std::string mjcf_path;
};

int run_export(const ExportOptions& o) {
  const Config cfg = o.genome_path.empty() ? build_config(o.config) : genome_and_config(o.genome_path, o.config).second;
  const RobotSpec spec = make_robot_spec(cfg);
  const WorldSpec scene = make_world_spec(cfg, course_of(cfg.world));
  write_file_atomic(o.mjcf_path, mjcf_text(spec, scene, cfg, false));
  std::cerr << "gaitevo export: wrote " << o.mjcf_path << " (" << spec.bodies.size() << " bodies, " << spec.axes.size()
            << " actuators, " << scene.geoms.size() << " static geoms)\n";
  return kExitOk;
}

}  // namespace

void register_export(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand("export", "Write the robot and its scene for another engine (MuJoCo's MJCF)");
  cmd->add_option("--mjcf", o->mjcf_path, "write MuJoCo's MJCF here")->required();
  cmd->add_option("--genome", o->genome_path, "a genome file: export its configuration");
  add_config_options(*cmd, o->config);
  cmd->callback([o, &exit_code] { exit_code = run_export(*o); });
}

}  // namespace gaitevo::cli
