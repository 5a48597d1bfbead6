#pragma once
// A Wavefront OBJ reader for static geometry: `v` (x y z [w]), `vt`, `vn` and `f` statements with
// the v, v/vt, v//vn and v/vt/vn forms, 1-based or negative (relative) indices, polygons of any
// vertex count (triangulated by ear clipping, so concave faces are kept exact) and comments.
// Grouping, smoothing, material and free-form statements are read and ignored.
#include <filesystem>
#include <istream>
#include <string>

#include "sim/mesh.hpp"

namespace afrlio::sim {

// Loads `file`. Throws std::invalid_argument naming the file (and the line, where there is one)
// when it cannot be read, a statement is malformed, an index is out of range, a face has zero
// area or the mesh has no faces.
TriangleMesh load_obj(const std::filesystem::path& file);

// The same from a stream; `name` is used in error messages.
TriangleMesh parse_obj(std::istream& in, const std::string& name);

}  // namespace afrlio::sim
