// Tables for people on the terminal: a capture against the truth (when the
// plant is simulated) and against the paper's published figures (Hermann et
// al. 2023, section 4.4: max 47 mm XY, yaw within about -1 .. +0.9 deg, rough
// scan about 180 s, fine scan 8.14 s per marker).
#pragma once

#include <string>

#include "plantshadow/capture/capture.h"

namespace plantshadow {

std::string CaptureSummary(const Plant& plant, const CaptureResult& capture);

}  // namespace plantshadow
