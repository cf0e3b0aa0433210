// Which engine runs a trial: trial.engine, and whether this build has it.
#include "errors.hpp"
#include "world.hpp"
#ifdef GAITEVO_HAVE_MUJOCO
#include "world_mujoco.hpp"
#endif

namespace gaitevo {

bool mujoco_built() {
#ifdef GAITEVO_HAVE_MUJOCO
  return true;
#else
  return false;
#endif
}

std::unique_ptr<World> make_world(const RobotSpec& spec, const WorldSpec& scene, const Config& cfg,
                                  const StartPose& start) {
  if (cfg.trial.engine == "mujoco") {
#ifdef GAITEVO_HAVE_MUJOCO
    return make_mujoco_world(spec, scene, cfg, start);
#else
    throw ConfigError("trial.engine: \"mujoco\": this gaitevo was built without MuJoCo");
#endif
  }
  ode_prepare_trial();
  return make_ode_world(spec, scene, cfg, start);
}

}  // namespace gaitevo
