#pragma once
// The world of a scenario seen from above, for trajectory.png: smoke shaded by its optical depth
// (opacity from exp(-extinction * height)), buildings (boxes, meshes' footprints), poles, tunnels
// (walls and a translucent roof) and actors (footprint at the start, dashed path).
#include "sim/config.hpp"
#include "sim/mesh.hpp"
#include "tools/render/canvas.hpp"
#include "tools/render/map_view.hpp"

namespace afrlio::tools {

// Draws into `canvas` through `view`. Throws RenderInputError when a mesh file cannot be read.
void draw_world_from_above(Canvas& canvas, const MapView& view, const sim::WorldConfig& world);

// A scenario's mesh placed as the world places it (scaled, then turned and moved, as sim/scene.cpp
// does); throws RenderInputError naming scenario.yaml when its file cannot be read.
sim::TriangleMesh placed_mesh(const sim::MeshConfig& mesh);

}  // namespace afrlio::tools
