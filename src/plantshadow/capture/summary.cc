#include "plantshadow/capture/summary.h"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "plantshadow/core/units.h"
#include "plantshadow/survey/report.h"

namespace plantshadow {
namespace {

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

std::string CaptureSummary(const Plant& plant, const CaptureResult& capture) {
  const Shadow& shadow = capture.solution.shadow;
  const Observations& obs = capture.observations;
  const bool truth = obs.clock == "virtual" && plant.simulation.has_value();
  const std::optional<Accuracy> acc = truth ? CompareWithTruth(shadow, plant.simulation) : std::nullopt;
  std::ostringstream out;
  out << "plantshadow capture of \"" << plant.name << "\" with " << shadow.camera << " (strategy " << shadow.strategy
      << ", method " << shadow.method << ")\n\n";
  out << "facility            x [m]     y [m]   yaw [deg]  sigma_xy [mm]  sigma_yaw [deg]";
  if (acc) out << "  error_xy [mm]  error_yaw [deg]";
  out << "  base [mm] measured (! = off plan)\n";
  for (const auto& f : shadow.facilities) {
    char line[256];
    if (!f.found) {
      std::snprintf(line, sizeof line, "%-16.16s  not seen\n", f.id.c_str());
      out << line;
      continue;
    }
    std::snprintf(line, sizeof line, "%-16.16s %8.3f  %8.3f  %9.2f  %13.1f  %15.2f", f.id.c_str(),
                  f.plant_from_facility.position.x(), f.plant_from_facility.position.y(),
                  RadToDeg(f.plant_from_facility.yaw), f.SigmaXy() * 1e3,
                  RadToDeg(f.SigmaYaw()));
    out << line;
    if (acc) {
      for (const auto& e : acc->facilities) {
        if (e.id != f.id) continue;
        std::snprintf(line, sizeof line, "  %13.1f  %15.2f", e.xy_error * 1e3, RadToDeg(e.yaw_error));
        out << line;
      }
    }
    if (f.height) {
      std::snprintf(line, sizeof line, "  %6.0f ± %.0f%s", f.height->measured_base * 1e3, f.height->sigma * 1e3,
                    f.height->off_plan ? " !" : "");
      out << line;
    }
    out << "\n";
  }
  // Markers found: the plant's tags with a fine observation (a tag the plant does
  // not list is reported apart, never counted as found).
  std::set<int> fine;
  for (int id : obs.FineTagIds())
    if (plant.FindLandmarkByTag(id) || plant.FindFacilityByTag(id)) fine.insert(id);
  const double per_marker = obs.FineSecondsPerMarker();
  const int markers = static_cast<int>(plant.landmarks.size() + plant.facilities.size());
  out << "\n                        this capture        paper (Hermann et al. 2023)\n";
  if (acc) {
    out << "max XY error            " << Fmt("%8.1f mm", acc->max_xy_error * 1e3) << "         47 mm\n";
    out << "RMS XY error            " << Fmt("%8.1f mm", acc->rms_xy_error * 1e3) << "         -\n";
    out << "max |yaw| error         " << Fmt("%8.2f deg", RadToDeg(acc->max_abs_yaw_error))
        << "        about 1 deg (-1 .. +0.9)\n";
  }
  out << "rough scan              " << Fmt("%8.1f s", obs.rough_scan_seconds) << "          about 180 s\n";
  out << "fine scan per marker    " << Fmt("%8.2f s", per_marker) << "          8.14 s\n";
  out << "total for " << markers << " markers     " << Fmt("%8.1f s", obs.TotalSeconds()) << "          "
      << Fmt("%.0f s", 180.0 + 8.14 * markers) << " (180 s + 8.14 s/marker)\n";
  out << "markers found           " << fine.size() << " of " << markers << "\n";
  out << "clock                   " << obs.clock << (obs.clock == "virtual" ? " (camera seconds)" : "") << "\n";
  for (const auto& m : capture.solution.messages) out << "note: " << m << "\n";
  return out.str();
}

}  // namespace plantshadow
