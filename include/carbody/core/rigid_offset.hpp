#pragma once
/// Small-rotation kinematics of a point rigidly attached to a node (offsets of beams, masses and
/// shells, RBE2 legs, rigid-body fields).
#include <carbody/core/types.hpp>

namespace carbody {

/// Rigid transformation of a 6×6 nodal block: the DOFs of a point p rigidly attached to a node at
/// offset r = p − node (small rotations): u_p = u_node + θ × r, θ_p = θ. Returns T with
/// [u_p; θ_p] = T [u_node; θ_node]; per node UX UY UZ RX RY RZ [m, rad].
Mat6 rigid_offset_transform(const Vec3& offset);

}  // namespace carbody
