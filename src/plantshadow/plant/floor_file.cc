#include "plantshadow/plant/floor_file.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "plantshadow/core/decimal.h"
#include "plantshadow/core/units.h"

namespace plantshadow::internal {
namespace {

using namespace yaml_schema;  // NOLINT(google-build-using-namespace): the schema walk

constexpr double kMaxMarkerTiltDeg = 0.5;
constexpr double kDuplicatePointDistance = 0.001;

// How far from z = 0 a surveyed floor height may lie (floor_file.h).
double HeightAllowance(const FloorKnowledge& k) {
  const double tolerance = k.sigma ? 3.0 * *k.sigma : 2.0 * FlatnessLimit(k.tolerance, 15.0);
  return std::max(tolerance, 0.005);
}

void CheckFloorHeight(const Parser& p, const YAML::Mark& mark, const std::string& path, double z,
                      const FloorKnowledge& k) {
  const double allowance = HeightAllowance(k);
  if (std::abs(z) > allowance)
    p.Fail(mark, path,
           "expected a floor height within +-" + ShortestDecimal(allowance) +
               " m of z = 0 (the floor's tolerance), got " + ShortestDecimal(z));
}

void CheckInHall(const Parser& p, const YAML::Mark& mark, const std::string& path, double x, double y,
                 const Hall& hall) {
  if (x < 0.0 || x > hall.length || y < 0.0 || y > hall.width)
    p.Fail(mark, path,
           "expected a point inside the hall [0, " + ShortestDecimal(hall.length) + "] x [0, " +
               ShortestDecimal(hall.width) + "] m, got (" + ShortestDecimal(x) + ", " + ShortestDecimal(y) + ")");
}

void ReadSurveyPoints(const Parser& p, MapReader& s, const Hall& hall, FloorKnowledge& k) {
  ForEachInList(s, "points", [&](const YAML::Node& node, const YAML::Mark& mark, const std::string& path) {
    MapReader pt(p, node, mark, path);
    const Eigen::Vector3d v(pt.RequiredNumber("x", " in metres"), pt.RequiredNumber("y", " in metres"),
                            pt.RequiredNumber("z", " in metres"));
    pt.Finish();
    CheckInHall(p, mark, path, v.x(), v.y(), hall);
    CheckFloorHeight(p, mark, path + ".z", v.z(), k);
    for (size_t i = 0; i < k.survey_points.size(); ++i)
      if ((k.survey_points[i].head<2>() - v.head<2>()).norm() < kDuplicatePointDistance)
        p.Fail(mark, path, "duplicate point: points[" + std::to_string(i) + "] is within 1 mm of it");
    k.survey_points.push_back(v);
  });
  if (k.survey_points.empty()) s.Fail("points", "expected a list of at least one {x, y, z}");
}

void ReadSurveyGrid(const Parser& p, MapReader& s, const Hall& hall, FloorKnowledge& k) {
  MapReader g(p, s.Value("grid"), s.KeyMark("grid"), s.Sub("grid"));
  FloorGrid grid;
  grid.x0 = g.RequiredNumber("x0", " in metres");
  grid.y0 = g.RequiredNumber("y0", " in metres");
  grid.spacing = g.Length("spacing", std::nullopt, true, true);
  g.Require("heights", "a list of rows (one per y, from y0 up), each a list of heights in metres (one per x)");
  const YAML::Node rows = g.Value("heights");
  const std::string path = g.Sub("heights");
  if (!rows.IsSequence() || rows.size() < 2) g.Fail("heights", "expected a list of at least 2 rows of heights");
  for (size_t j = 0; j < rows.size(); ++j) {
    const YAML::Node row = rows[j];
    const std::string row_path = path + "[" + std::to_string(j) + "]";
    const YAML::Mark row_mark = row.Mark().is_null() ? g.KeyMark("heights") : row.Mark();
    if (!row.IsSequence() || row.size() < 2)
      p.Fail(row_mark, row_path, "expected a list of at least 2 heights in metres, got " + Describe(row));
    if (j == 0) grid.nx = static_cast<int>(row.size());
    if (static_cast<int>(row.size()) != grid.nx)
      p.Fail(row_mark, row_path,
             "expected " + std::to_string(grid.nx) + " heights like row 0 (a grid has no holes), got " +
                 std::to_string(row.size()));
    for (size_t i = 0; i < row.size(); ++i) {
      const std::string sub = row_path + "[" + std::to_string(i) + "]";
      const YAML::Mark mark = row[i].Mark().is_null() ? row_mark : row[i].Mark();
      const double z = NumberOf(p, row[i], mark, sub, " in metres");
      CheckFloorHeight(p, mark, sub, z, k);
      grid.heights.push_back(z);
    }
  }
  grid.ny = static_cast<int>(rows.size());
  g.Finish();
  const double x1 = grid.x0 + grid.spacing * (grid.nx - 1);
  const double y1 = grid.y0 + grid.spacing * (grid.ny - 1);
  CheckInHall(p, s.KeyMark("grid"), s.Sub("grid") + " (first node)", grid.x0, grid.y0, hall);
  CheckInHall(p, s.KeyMark("grid"), s.Sub("grid") + " (last node)", x1, y1, hall);
  k.survey_grid = grid;
}

}  // namespace

void ReadFloorSection(const Parser& p, MapReader& root, Plant& plant) {
  if (!root.Has("floor")) return;
  MapReader m(p, root.Value("floor"), root.KeyMark("floor"), "floor");
  FloorKnowledge k;
  const bool has_tolerance = m.Has("tolerance");
  if (has_tolerance == m.Has("sigma"))
    m.Fail(has_tolerance ? "sigma" : "tolerance",
           "expected exactly one of tolerance (" + MapReader::Join(FloorToleranceNames()) +
               ") and sigma (metres)");
  if (has_tolerance) {
    k.tolerance = *ParseFloorTolerance(m.Choice("tolerance", std::nullopt, FloorToleranceNames()));
  } else {
    k.sigma = m.Length("sigma", std::nullopt, true, false);
  }
  if (m.Has("survey")) {
    MapReader s(p, m.Value("survey"), m.KeyMark("survey"), m.Sub("survey"));
    k.survey_sigma = s.Length("sigma", FloorKnowledge().survey_sigma, true, false);
    const bool has_points = s.Has("points");
    if (has_points == s.Has("grid"))
      s.Fail(has_points ? "grid" : "points", "expected exactly one of points (a list of {x, y, z}) and grid");
    if (has_points) {
      ReadSurveyPoints(p, s, plant.hall, k);
    } else {
      ReadSurveyGrid(p, s, plant.hall, k);
    }
    s.Finish();
  }
  m.Finish();
  plant.floor = k;
  plant.floor_given = true;
}

void ReadMarkerPrintScale(MapReader& m, MarkerSpec& spec) {
  spec.print_scale_sigma = m.OptionalNumber("print_scale_sigma", spec.print_scale_sigma, " (relative, 0.0005 = 0.05 %)");
  if (!(spec.print_scale_sigma >= 0.0 && spec.print_scale_sigma <= 0.01))
    m.Fail("print_scale_sigma", "expected a relative σ from 0 to 0.01, got " + MapReader::Num(spec.print_scale_sigma));
}

void ReadFacilityHeightAndMounting(const Parser& p, MapReader& m, Facility& f) {
  f.base_height = m.OptionalNumber("base_height", 0.0, " in metres");
  if (std::abs(f.base_height) > 10.0)
    m.Fail("base_height", "expected the base's height above the floor within +-10 m, got " + MapReader::Num(f.base_height));
  if (!m.Has("mounting_sigma")) return;
  MapReader s(p, m.Value("mounting_sigma"), m.KeyMark("mounting_sigma"), m.Sub("mounting_sigma"));
  f.mounting_sigma_position = s.Length("position", std::nullopt, true, false);
  const double yaw_deg = s.RequiredNumber("yaw_deg", " in degrees");
  if (!(yaw_deg >= 0.0 && yaw_deg <= 90.0)) s.Fail("yaw_deg", "expected a σ from 0 to 90 degrees, got " + MapReader::Num(yaw_deg));
  f.mounting_sigma_yaw = DegToRad(yaw_deg);
  s.Finish();
  f.mounting_sigma_given = true;
}

void ReadSimulationRealHall(const Parser& p, MapReader& m, const Plant& plant, SimulationSpec& sim) {
  if (m.Has("floor")) {
    MapReader f(p, m.Value("floor"), m.KeyMark("floor"), m.Sub("floor"));
    sim.floor.tolerance = *ParseFloorTolerance(f.Choice("tolerance", std::nullopt, FloorToleranceNames()));
    const long long seed = f.Integer("seed", 1);
    if (seed < 0 || seed > 4294967295LL) f.Fail("seed", "expected an integer from 0 to 4294967295, got " + std::to_string(seed));
    sim.floor.seed = static_cast<unsigned>(seed);
    sim.floor.fill = f.OptionalNumber("fill", sim.floor.fill, " (fraction of the limit)");
    if (!(sim.floor.fill > 0.0 && sim.floor.fill <= 1.0))
      f.Fail("fill", "expected a fraction of the limit in (0, 1], got " + MapReader::Num(sim.floor.fill));
    f.Finish();
  }
  if (m.Has("print_scale")) {
    MapReader s(p, m.Value("print_scale"), m.KeyMark("print_scale"), m.Sub("print_scale"));
    sim.print_scale.batch = s.OptionalNumber("batch", 0.0, " (relative, 0.003 = +0.3 %)");
    sim.print_scale.per_tag_sigma = s.OptionalNumber("per_tag_sigma", 0.0, " (relative)");
    if (std::abs(sim.print_scale.batch) > 0.05)
      s.Fail("batch", "expected a relative scale error within +-0.05, got " + MapReader::Num(sim.print_scale.batch));
    if (!(sim.print_scale.per_tag_sigma >= 0.0 && sim.print_scale.per_tag_sigma <= 0.01))
      s.Fail("per_tag_sigma", "expected a relative σ from 0 to 0.01, got " + MapReader::Num(sim.print_scale.per_tag_sigma));
    s.Finish();
  }
  ForEachInIdMap(m, "marker_tilt", [&](const std::string& id, const YAML::Node& node, const YAML::Mark& mark,
                                        const std::string& path) {
    if (!plant.FindFacility(id)) p.Fail(mark, path, "no facility has the id " + Quoted(id));
    MapReader t(p, node, mark, path);
    Eigen::Vector2d tilt;
    for (int i = 0; i < 2; ++i) {
      const char* key = i == 0 ? "roll_deg" : "pitch_deg";
      const double deg = t.OptionalNumber(key, 0.0, " in degrees");
      if (std::abs(deg) > kMaxMarkerTiltDeg)
        t.Fail(key, "expected a small tilt within +-0.5 degrees, got " + MapReader::Num(deg));
      tilt[i] = DegToRad(deg);
    }
    t.Finish();
    sim.marker_tilt[id] = tilt;
  });
}

void EmitFloorSection(YAML::Emitter& out, const Plant& plant) {
  if (!plant.floor_given) return;
  const FloorKnowledge& k = plant.floor;
  out << YAML::Key << "floor" << YAML::Value << YAML::BeginMap;
  if (k.sigma) {
    out << YAML::Key << "sigma" << YAML::Value << ShortestDecimal(*k.sigma);
  } else {
    out << YAML::Key << "tolerance" << YAML::Value << ToString(k.tolerance);
  }
  if (k.Surveyed()) {
    out << YAML::Key << "survey" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "sigma" << YAML::Value << ShortestDecimal(k.survey_sigma);
    if (k.survey_grid) {
      const FloorGrid& g = *k.survey_grid;
      out << YAML::Key << "grid" << YAML::Value << YAML::BeginMap;
      out << YAML::Key << "x0" << YAML::Value << ShortestDecimal(g.x0);
      out << YAML::Key << "y0" << YAML::Value << ShortestDecimal(g.y0);
      out << YAML::Key << "spacing" << YAML::Value << ShortestDecimal(g.spacing);
      out << YAML::Key << "heights" << YAML::Value << YAML::BeginSeq;
      for (int j = 0; j < g.ny; ++j) {
        out << YAML::Flow << YAML::BeginSeq;
        for (int i = 0; i < g.nx; ++i)
          out << ShortestDecimal(g.heights[static_cast<size_t>(j) * static_cast<size_t>(g.nx) + static_cast<size_t>(i)]);
        out << YAML::EndSeq;
      }
      out << YAML::EndSeq << YAML::EndMap;
    } else {
      out << YAML::Key << "points" << YAML::Value << YAML::BeginSeq;
      for (const Eigen::Vector3d& v : k.survey_points) {
        out << YAML::Flow << YAML::BeginMap;
        out << YAML::Key << "x" << YAML::Value << ShortestDecimal(v.x());
        out << YAML::Key << "y" << YAML::Value << ShortestDecimal(v.y());
        out << YAML::Key << "z" << YAML::Value << ShortestDecimal(v.z());
        out << YAML::EndMap;
      }
      out << YAML::EndSeq;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

void EmitMarkerPrintScale(YAML::Emitter& out, const MarkerSpec& spec) {
  if (spec.print_scale_sigma != MarkerSpec().print_scale_sigma)
    out << YAML::Key << "print_scale_sigma" << YAML::Value << ShortestDecimal(spec.print_scale_sigma);
}

void EmitFacilityHeightAndMounting(YAML::Emitter& out, const Facility& f) {
  if (f.base_height != 0.0) out << YAML::Key << "base_height" << YAML::Value << ShortestDecimal(f.base_height);
  if (!f.mounting_sigma_given) return;
  out << YAML::Key << "mounting_sigma" << YAML::Value << YAML::Flow << YAML::BeginMap;
  out << YAML::Key << "position" << YAML::Value << ShortestDecimal(f.mounting_sigma_position);
  out << YAML::Key << "yaw_deg" << YAML::Value << ShortestDecimal(RadToDeg(f.mounting_sigma_yaw));
  out << YAML::EndMap;
}

void EmitSimulationRealHall(YAML::Emitter& out, const SimulationSpec& sim) {
  if (sim.floor.tolerance != FloorTolerance::kFlat) {
    out << YAML::Key << "floor" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "tolerance" << YAML::Value << ToString(sim.floor.tolerance);
    out << YAML::Key << "seed" << YAML::Value << sim.floor.seed;
    out << YAML::Key << "fill" << YAML::Value << ShortestDecimal(sim.floor.fill);
    out << YAML::EndMap;
  }
  if (sim.print_scale.Any()) {
    out << YAML::Key << "print_scale" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "batch" << YAML::Value << ShortestDecimal(sim.print_scale.batch);
    out << YAML::Key << "per_tag_sigma" << YAML::Value << ShortestDecimal(sim.print_scale.per_tag_sigma);
    out << YAML::EndMap;
  }
  if (!sim.marker_tilt.empty()) {
    out << YAML::Key << "marker_tilt" << YAML::Value << YAML::BeginMap;
    for (const auto& [id, tilt] : sim.marker_tilt) {
      out << YAML::Key << id << YAML::Value << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << "roll_deg" << YAML::Value << ShortestDecimal(RadToDeg(tilt.x()));
      out << YAML::Key << "pitch_deg" << YAML::Value << ShortestDecimal(RadToDeg(tilt.y()));
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
}

}  // namespace plantshadow::internal
