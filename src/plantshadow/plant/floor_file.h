// The plant file's real-hall keys (docs/plant-file.md), read and written beside
// plant_file.cc's walk so that section stays in one place:
//   floor:                 what the user knows (FloorKnowledge, plant/floor.h)
//   markers.print_scale_sigma
//   facilities[i].base_height, facilities[i].mounting_sigma
//   simulation.floor, simulation.print_scale, simulation.marker_tilt (the truth)
// Validation as the rest of the file: file:line: field: expected ..., got ....
//   floor: exactly one of `tolerance` and `sigma` (sigma >= 0); survey with
//   exactly one of `points` (>= 1, inside the hall's x, y, no two within 1 mm)
//   and `grid` (>= 2 x 2 nodes, every row as long as the first: no holes, nodes
//   inside the hall); every surveyed height within ± the allowance (2 x the 15 m
//   limit of the row, 3 σ with `sigma`, at least 5 mm) of z = 0.
//   simulation.marker_tilt: |roll|, |pitch| <= 0.5 deg; print_scale: |batch| <=
//   5 %, 0 <= per_tag_sigma <= 1 %; floor.fill in (0, 1].
// Internal to plant/: plant_file.cc is its only user.
#pragma once

#include <yaml-cpp/yaml.h>

#include "plantshadow/core/yaml_reader.h"
#include "plantshadow/plant/plant.h"

namespace plantshadow::internal {

void ReadFloorSection(const yaml_schema::Parser& p, yaml_schema::MapReader& root, Plant& plant);
void ReadMarkerPrintScale(yaml_schema::MapReader& markers, MarkerSpec& spec);
void ReadFacilityHeightAndMounting(const yaml_schema::Parser& p, yaml_schema::MapReader& m, Facility& f);
void ReadSimulationRealHall(const yaml_schema::Parser& p, yaml_schema::MapReader& m, const Plant& plant,
                            SimulationSpec& sim);

void EmitFloorSection(YAML::Emitter& out, const Plant& plant);
void EmitMarkerPrintScale(YAML::Emitter& out, const MarkerSpec& spec);
void EmitFacilityHeightAndMounting(YAML::Emitter& out, const Facility& f);
void EmitSimulationRealHall(YAML::Emitter& out, const SimulationSpec& sim);

}  // namespace plantshadow::internal
