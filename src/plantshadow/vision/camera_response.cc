#include "plantshadow/vision/camera_response.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace plantshadow {

Status CameraResponse::Check() const {
  switch (kind) {
    case Kind::kLinear:
    case Kind::kSrgb:
      return Status::Ok();
    case Kind::kGamma:
      if (!(gamma >= 0.2 && gamma <= 5.0)) {
        return MakeError(ErrorCode::kInvalidArgument,
                         "camera response: gamma " + std::to_string(gamma) + " (expected 0.2..5)");
      }
      return Status::Ok();
    case Kind::kTable:
      if (table.size() != 256) {
        return MakeError(ErrorCode::kInvalidArgument, "camera response: a table needs 256 values (one per code), got " +
                                                          std::to_string(table.size()));
      }
      for (size_t i = 0; i < table.size(); ++i) {
        if (!(table[i] >= 0.0 && table[i] <= 1.0) || (i > 0 && table[i] < table[i - 1])) {
          return MakeError(ErrorCode::kInvalidArgument,
                           "camera response: table[" + std::to_string(i) +
                               "] expected a non-decreasing linear value in 0..1, got " + std::to_string(table[i]));
        }
      }
      if (!(table.back() > table.front())) {
        return MakeError(ErrorCode::kInvalidArgument, "camera response: the table is flat");
      }
      return Status::Ok();
  }
  return MakeError(ErrorCode::kInvalidArgument, "camera response: unknown kind");
}

double CameraResponse::Decode(double e) const {
  e = std::clamp(e, 0.0, 1.0);
  switch (kind) {
    case Kind::kLinear:
      return e;
    case Kind::kSrgb:
      return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
    case Kind::kGamma:
      return std::pow(e, gamma);
    case Kind::kTable: {
      const double x = e * 255.0;
      const auto i = std::min<size_t>(254, static_cast<size_t>(x));
      return table[i] + (x - static_cast<double>(i)) * (table[i + 1] - table[i]);
    }
  }
  return e;
}

double CameraResponse::Encode(double l) const {
  l = std::clamp(l, 0.0, 1.0);
  switch (kind) {
    case Kind::kLinear:
      return l;
    case Kind::kSrgb:
      return l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
    case Kind::kGamma:
      return std::pow(l, 1.0 / gamma);
    case Kind::kTable: {
      if (l <= table.front()) return 0.0;
      if (l >= table.back()) return 1.0;
      const auto it = std::upper_bound(table.begin(), table.end(), l);  // first code above l
      const auto i = static_cast<size_t>(it - table.begin()) - 1;
      const double span = table[i + 1] - table[i];
      return (static_cast<double>(i) + (span > 0 ? (l - table[i]) / span : 0.0)) / 255.0;
    }
  }
  return l;
}

std::array<float, 256> CameraResponse::DecodeTable255() const {
  std::array<float, 256> lut{};
  for (int i = 0; i < 256; ++i) lut[static_cast<size_t>(i)] = static_cast<float>(255.0 * Decode(i / 255.0));
  return lut;
}

std::string CameraResponse::Describe() const {
  switch (kind) {
    case Kind::kLinear:
      return "linear";
    case Kind::kSrgb:
      return "srgb";
    case Kind::kGamma: {
      std::ostringstream s;
      s << "gamma " << gamma;
      return s.str();
    }
    case Kind::kTable:
      return "table";
  }
  return "?";
}

Result<CameraResponse> ParseCameraResponse(const std::string& text) {
  if (text == "linear") return CameraResponse::Linear();
  if (text == "srgb") return CameraResponse::Srgb();
  std::istringstream in(text);
  std::string word;
  double g = 0.0;
  if (in >> word && word == "gamma" && in >> g && (in >> std::ws).eof()) {
    CameraResponse r = CameraResponse::Gamma(g);
    PS_RETURN_IF_ERROR(r.Check());
    return r;
  }
  return MakeError(ErrorCode::kInvalidArgument,
                   "camera response '" + text + "': expected linear, srgb or gamma <g> (e.g. gamma 2.2)");
}

}  // namespace plantshadow
