// SimCameraFactory: the watch loop's cameras on the virtual camera.
//
// Pass k gets a new SimPtzCamera of `plant` whose virtual clock starts at the
// pass's scheduled time and whose seed is seed + k (each pass has its own noise,
// as a real camera would). Before pass k, every SimMove with after_pass < k is
// applied to the simulation's truth — how a test or a demo moves a facility
// between two captures without touching the plant file.
#pragma once

#include <string>
#include <vector>

#include "plantshadow/core/error.h"
#include "plantshadow/plant/plant.h"
#include "plantshadow/watch/watch_loop.h"

namespace plantshadow {

struct SimMove {
  std::string facility;  // facility id
  double dx = 0.0;       // metres, plant frame
  double dy = 0.0;
  double dyaw = 0.0;     // radians
  int after_pass = 0;    // applied from pass after_pass + 1 on
};

// "ID:DX:DY:DYAW_DEG[@PASS]" (metres, degrees; PASS default 0), e.g. "F2:0.5:0:0@0".
Result<SimMove> ParseSimMove(const std::string& text);

// Errors: no simulation section; a move of a facility the simulation has no truth for.
Result<CameraFactory> SimCameraFactory(const Plant& plant, unsigned seed, std::vector<SimMove> moves);

}  // namespace plantshadow
