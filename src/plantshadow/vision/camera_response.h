// CameraResponse: how a camera maps scene light to the 8-bit grey levels of its
// frames (its opto-electronic transfer function), and back.
//
//   encoded = Encode(linear),  linear = Decode(encoded),  both in [0, 1]
//
// Kinds:
//   linear  encoded = linear (the ideal sensor; synthetic renderings);
//   srgb    IEC 61966-2-1 (sRGB): encoded = 12.92 L for L <= 0.0031308, else
//           1.055 L^(1/2.4) - 0.055. IP cameras deliver sRGB/BT.709-encoded JPEG,
//           so this is the default of a camera without a calibration;
//   gamma   encoded = L^(1/gamma) (gamma > 0, usually 2.2);
//   table   a calibrated curve: the linear value of each of the 256 codes,
//           non-decreasing, table[0] >= 0, table[255] <= 1 (e.g. from a grey-card
//           series at known exposures); Encode inverts it piecewise linearly.
// Why it matters: blur mixes light linearly, so a blurred edge in an encoded
// frame is not symmetric about the true edge; an edge fit on encoded grey levels
// puts corners of a dark-on-light quad outward (0.7 px at 1 px blur, measured
// on independent renderings: bench/vision_benchmark). Linearise first.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "plantshadow/core/error.h"

namespace plantshadow {

struct CameraResponse {
  enum class Kind { kLinear, kSrgb, kGamma, kTable };
  Kind kind = Kind::kSrgb;
  double gamma = 2.2;         // kGamma only
  std::vector<double> table;  // kTable only: 256 linear values

  static CameraResponse Linear() { return {Kind::kLinear, 2.2, {}}; }
  static CameraResponse Srgb() { return {Kind::kSrgb, 2.2, {}}; }
  static CameraResponse Gamma(double g) { return {Kind::kGamma, g, {}}; }

  Status Check() const;
  double Decode(double encoded) const;  // clamps to [0, 1]
  double Encode(double linear) const;   // clamps to [0, 1]
  // The linear value of each 8-bit code, scaled to 0..255 (a lookup table for images).
  std::array<float, 256> DecodeTable255() const;
  // "linear", "srgb", "gamma 2.2" or "table".
  std::string Describe() const;
};

// Parses "linear", "srgb" or "gamma <g>" (as in a camera profile or plant file).
Result<CameraResponse> ParseCameraResponse(const std::string& text);

}  // namespace plantshadow
