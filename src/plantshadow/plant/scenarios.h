// The built-in scenarios: plant files shipped inside the library (the texts of
// scenarios/*.yaml, embedded at build time), for the demo, tests and benchmarks.
//
//   paper-line        the paper's section 4.2 test (Hermann et al. 2023): camera
//                     ~7 m up, 5 landmarks at ~3 m on walls and columns, 8
//                     facilities on a line parallel to Y, 2.5 m apart, yaw 180 deg.
//   learning-factory  a 25 x 18 x 6 m assembly area, ~20 facilities of mixed
//                     kinds, columns, landmarks, AMR stations.
//   large-hall        a 60 x 40 x 10 m hall with >= 200 measure marks, for scan timing.
//
// Contract: every name in ScenarioNames() parses (ParsePlantYaml) and passes
// ValidateScene; the Plant's source_path is "scenario:NAME".
#pragma once

#include <string>
#include <vector>

#include "plantshadow/core/error.h"
#include "plantshadow/plant/plant.h"

namespace plantshadow {

// Names of the built-in scenarios, sorted.
std::vector<std::string> ScenarioNames();

// The YAML text of a scenario (as in scenarios/NAME.yaml, comments included);
// kNotFound naming the known scenarios otherwise.
Result<std::string> ScenarioYaml(const std::string& name);

// Parsed and scene-validated.
Result<Plant> LoadScenario(const std::string& name);

}  // namespace plantshadow
