// `plantshadow scenario list | show NAME | export NAME`: the built-in scenarios
// (plant/scenarios.h). `export` prints the scenario's plant file to stdout
// (`plantshadow scenario export paper-line > plant.yaml`); `show` a summary.
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "command.h"
#include "plantshadow/core/units.h"
#include "plantshadow/plant/plant_file.h"
#include "plantshadow/plant/scenarios.h"

namespace plantshadow::cli {
namespace {

std::string Xyz(const Eigen::Vector3d& p) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(3) << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return os.str();
}

std::string Pose(const PlanarPose& p) {
  std::ostringstream os;
  os << Xyz(p.position) << " yaw " << std::fixed << std::setprecision(2) << RadToDeg(p.yaw) << " deg";
  return os.str();
}

}  // namespace

// Prints a readable summary of a plant (also used by `plant check --show`).
void PrintPlantSummary(const Plant& p, std::ostream& out) {
  out << "plant: " << p.name << "\n";
  out << std::fixed << std::setprecision(2);
  out << "hall: " << (p.hall_name.empty() ? "(unnamed)" : p.hall_name) << ", " << p.hall.length << " x "
      << p.hall.width << " x " << p.hall.height << " m, " << p.hall.columns.size() << " columns\n";
  out << "camera: " << p.camera.uri;
  if (p.camera.approximate_position) out << ", approximately at " << Xyz(*p.camera.approximate_position) << " m";
  out << "\n";
  out << "markers: " << p.markers.family << ", " << p.markers.size * 1000.0 << " mm ("
      << (p.markers.edge == TagSizeEdge::kOuter ? "outer edge" : "border edge") << "; detected quad "
      << p.markers.QuadEdge() * 1000.0 << " mm)\n";
  out << "landmarks (" << p.landmarks.size() << "):\n";
  for (const auto& l : p.landmarks) {
    const Eigen::Vector3d n = l.plant_from_tag_rotation.col(2);
    out << "  " << std::left << std::setw(16) << l.id << std::right << " tag " << std::setw(5) << l.tag_id << "  at "
        << Xyz(l.position) << " m, faces (" << std::setprecision(2) << n.x() << ", " << n.y() << ", " << n.z()
        << "), sigma " << l.survey_sigma * 1000.0 << " mm\n";
  }
  out << "facilities (" << p.facilities.size() << "):\n";
  for (const auto& f : p.facilities) {
    out << "  " << std::left << std::setw(8) << f.id << std::right << " tag " << std::setw(5) << f.tag_id << "  "
        << f.kind << ", \"" << f.name << "\"";
    if (f.shape.kind == Shape::Kind::kBox)
      out << ", box " << f.shape.size.x() << " x " << f.shape.size.y() << " x " << f.shape.size.z() << " m";
    else
      out << ", model " << f.shape.model_path;
    if (!f.stations.empty()) out << ", " << f.stations.size() << " AMR station(s)";
    out << "\n";
    if (f.expected_plant_from_facility) out << "           planned " << Pose(*f.expected_plant_from_facility) << "\n";
    if (p.simulation) {
      auto it = p.simulation->plant_from_facility.find(f.id);
      if (it != p.simulation->plant_from_facility.end()) out << "           true    " << Pose(it->second) << "\n";
    }
  }
  if (p.simulation) {
    const auto& sim = *p.simulation;
    const Eigen::Vector3d rpy = RollPitchYawFromRotation(sim.plant_from_camera.RotationMatrix());
    out << "simulation: seed " << sim.seed << ", true camera at " << Xyz(sim.plant_from_camera.translation)
        << " m, roll/pitch/yaw " << std::setprecision(2) << RadToDeg(rpy[0]) << " / " << RadToDeg(rpy[1]) << " / "
        << RadToDeg(rpy[2]) << " deg";
    if (!sim.landmark_true_position.empty()) out << ", " << sim.landmark_true_position.size() << " bumped landmark(s)";
    out << "\n";
  }
}

namespace {

RunFn SetupScenario(CLI::App& sub) {
  sub.require_subcommand(1);
  CLI::App* list = sub.add_subcommand("list", "List the built-in scenarios");
  CLI::App* show = sub.add_subcommand("show", "Print a summary of a scenario: hall, camera, landmarks, facilities");
  CLI::App* exp = sub.add_subcommand("export", "Print a scenario's plant file (YAML) to stdout");
  auto name = std::make_shared<std::string>();
  show->add_option("name", *name, "Scenario name (see `scenario list`)")->required();
  exp->add_option("name", *name, "Scenario name (see `scenario list`)")->required();
  return [list, show, exp, name] {
    if (list->parsed()) {
      for (const auto& n : ScenarioNames()) {
        auto plant = LoadScenario(n);
        if (!plant.ok()) return Fail(plant.error().ToString());
        std::cout << std::left << std::setw(18) << n << plant->name << " (" << plant->facilities.size()
                  << " facilities, " << plant->landmarks.size() << " landmarks)\n";
      }
      return 0;
    }
    if (show->parsed()) {
      auto plant = LoadScenario(*name);
      if (!plant.ok()) return Fail(plant.error().ToString());
      PrintPlantSummary(*plant, std::cout);
      return 0;
    }
    if (exp->parsed()) {
      auto text = ScenarioYaml(*name);
      if (!text.ok()) return Fail(text.error().ToString());
      std::cout << *text;
      return std::cout.good() ? 0 : Fail("could not write to stdout");
    }
    return 2;
  };
}

}  // namespace

PLANTSHADOW_COMMAND(scenario, "scenario", "Built-in scenarios: list, show NAME, export NAME", SetupScenario);

}  // namespace plantshadow::cli
