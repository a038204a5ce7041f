// The identification experiment run on the core simulator (YokePlantSim, no ROS): the procedure the identify
// node runs through the suite, for the tool yoke_identify and the tests. Free yoke: the multisine added to a
// gentle position hold (C_m = r - Kp theta_y - Kv w_m, w_m a filtered difference of theta_m) so the yoke stays
// near centre; blocked yoke (the fixture: PlantSimConfig::fixture_stiffness): the multisine alone, the motor
// rests on the sensor's spring, then the slow triangle ramp. The same realization seeds give the same record:
// deterministic.
#pragma once

#include <cstdint>
#include <string>

#include "active_yoke/core/identify/excitation.h"
#include "active_yoke/core/identify/experiment_spec.h"
#include "active_yoke/core/identify/identification.h"
#include "active_yoke/core/sim/yoke_plant_sim.h"

namespace active_yoke {

// Returns the fixture-holding copy of `truth` (fixture_stiffness 1e7 N.m/rad, critically damped on Jy).
PlantSimConfig withBlockedFixture(PlantSimConfig truth);

// Runs one set-up on a plant simulated from `truth` (for the blocked set-up `truth` must hold the fixture:
// withBlockedFixture). Throws std::runtime_error naming the limit when a travel or speed limit is exceeded
// (the experiment stops, as the monitor would stop it), std::invalid_argument on a bad spec.
SetupRecording runSimExperiment(const PlantSimConfig& truth, IdentSetup setup, const IdentExperimentSpec& spec);

}  // namespace active_yoke
