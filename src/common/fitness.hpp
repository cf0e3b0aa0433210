#pragma once
// The fitness stage: what the GA maximises, a function of a trial's metrics and the fitness
// configuration only (docs/MODEL.md, "Fitness").
#include "config.hpp"
#include "result.hpp"

namespace gaitevo {

// The fitness of one trial of `duration` s (trial.duration): the distance measure
// (fitness.measure), shaped by survival, uprightness, tilt, swing-clearance, heading (courses)
// and fall terms; 0 when diverged or not finite.
double trial_fitness(const TrialResult& r, const FitnessConfig& fc, double duration);

}  // namespace gaitevo
