#pragma once
/// A structural check of a Gmsh .msh file before libgmsh reads it. libgmsh trusts the counts and
/// tags it reads (a tag count that does not match the tags on an element line, or a node count
/// beyond the section, crashes it inside MElementFactory), so every file passes this check first
/// and a malformed one is an InputError naming the line (ASCII) or byte offset (binary).
///
/// Checked, for MSH 2.2 and 4.1, ASCII and binary (little-endian, 8-byte doubles):
///  - the $MeshFormat header (version 2.2 or 4.1, file type 0/1, data size 8);
///  - the section structure: only $MeshFormat, $PhysicalNames, $Entities (4.1), $Nodes and
///    $Elements, each closed by its $End line, each at most once;
///  - every count (names, entities, blocks, nodes, elements) against what follows it, and the
///    min/max tags of the 4.1 section headers against the tags that follow;
///  - per ASCII line the number of values: a node line `id x y z`, a 2.2 element line
///    `id type n_tags tags... nodes...` with n_tags tags and the type's node count;
///  - ids (node, element, entity, physical tags) positive integers ≤ kMaxId, no node or element id
///    twice, element nodes that are defined, entities of 4.1 blocks that are declared;
///  - coordinates finite and in the coordinate range (core/limits.hpp);
///  - element types: carbody reads 15 (point), 1 (2-node line), 2 (3-node triangle) and 3
///    (4-node quad) only, so any other type is rejected here with its line.
/// Limitations: big-endian binary files and other .msh versions (1.0, 2.0/2.1 written by old
/// Gmsh, 3.0, 4.0) are rejected; sections libgmsh reads but carbody does not use ($Periodic,
/// $NodeData, ...) are rejected rather than checked.
#include <string>

namespace carbody {

/// Throws InputError naming `path` and the line (or byte offset) of the first problem.
void check_msh_file(const std::string& path);

/// The same check on the file's content (`path` is used in messages only).
void check_msh_content(const std::string& content, const std::string& path);

}  // namespace carbody
