#pragma once
/// Mesh input through the Gmsh SDK (gmsh::open), so every .msh version Gmsh reads works (2.2, 4.1,
/// ASCII or binary) and also .geo files (meshed in 2D on the fly).
/// Supported element types: 15 point, 1 line (2-node), 2 triangle (3-node), 3 quadrangle (4-node).
/// Other types (second-order, volumes) are an input error naming the type. Physical groups become
/// Mesh groups; an unnamed group is named by its tag ("7", or "7@dim2" when the tag repeats across
/// dimensions).
#include <carbody/mesh/mesh.hpp>
#include <string>

namespace carbody {

/// Reads `path` (.geo: meshed; any other name: a .msh file, checked by check_msh_file() before
/// libgmsh reads it); throws InputError naming the file on any failure.
Mesh read_gmsh_mesh(const std::string& path);

}  // namespace carbody
