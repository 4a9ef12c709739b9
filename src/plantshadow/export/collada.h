// COLLADA (.dae) of one facility mesh, written with Assimp's COLLADA exporter.
//
// Contract: the document holds one node with one triangle mesh whose vertices
// are the mesh's, in metres (<unit meter="1">) in the facility frame F with
// +z up (<up_axis>Z_UP</up_axis>): a COLLADA reader that honours unit and
// up_axis gets x_in_facility back. AutomationML links it from layout.aml
// (IEC 62714-3: geometry as COLLADA 1.4.1).
#pragma once

#include <string>

#include "plantshadow/core/error.h"
#include "plantshadow/export/facility_mesh.h"

namespace plantshadow {

// `name` becomes the node's and mesh's name.
Result<std::string> RenderCollada(const TriangleMesh& mesh, const std::string& name);

}  // namespace plantshadow
