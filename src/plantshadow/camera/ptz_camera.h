// PtzCamera: what every camera driver offers the capture code (sim, VAPIX, ONVIF).
//
// Contract:
// - Angles are the camera's own readings in radians (pan endless; tilt 0 at the
//   horizon, -pi/2 straight down; geometry/bearing.h), zoom in the camera's own
//   steps (Axis: 1..9999), speed as a fraction of the fastest, (0, 1].
// - MoveAbsolute() returns once the camera has accepted the command; it does not
//   wait for the move. WaitUntilIdle() returns once the camera has stopped and
//   settled, or a kTimeout error.
// - GrabFrame() returns the newest frame whose exposure began after the camera
//   came to rest (never a frame smeared by the move), with the position the camera
//   reported for it and the time on the camera's clock().
// - Time passes on clock(): the wall clock for a real camera, a virtual clock for
//   the virtual camera. The capture code cannot tell them apart otherwise.
// - Describe() names the camera for logs and reports; it never holds a secret.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "plantshadow/core/clock.h"
#include "plantshadow/core/error.h"

namespace plantshadow {

struct PtzPosition {
  double pan = 0.0;   // radians
  double tilt = 0.0;  // radians
  double zoom = 1.0;  // camera steps
};

struct PtzLimits {
  double min_pan = -3.141592653589793;
  double max_pan = 3.141592653589793;
  bool endless_pan = true;
  double min_tilt = -1.5707963267948966;
  double max_tilt = 0.0;
  double min_zoom = 1.0;
  double max_zoom = 9999.0;
  double min_speed_rad_s = 0.0314;  // 1.8 deg/s
  double max_speed_rad_s = 2.618;   // 150 deg/s
};

struct Frame {
  cv::Mat image;          // 8-bit, 1 (grey) or 3 (BGR) channels
  double timestamp = 0;   // seconds on the camera's clock()
  PtzPosition position;   // as the camera reported it for this frame
};

class PtzCamera {
 public:
  virtual ~PtzCamera() = default;

  virtual Status MoveAbsolute(const PtzPosition& target, double speed) = 0;
  virtual Status WaitUntilIdle(double timeout_s) = 0;
  virtual Result<PtzPosition> GetPosition() = 0;
  virtual Result<PtzLimits> GetLimits() = 0;
  virtual Result<Frame> GrabFrame() = 0;
  virtual Clock& clock() = 0;
  virtual std::string Describe() const = 0;
};

}  // namespace plantshadow
