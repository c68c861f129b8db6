#pragma once
/// Mass, centre of mass and inertia tensor from the 6×6 rigid-body mass matrix about the origin,
/// M_R = Σₑ Rₑᵀ Mₑ Rₑ (Rₑ: rigid-body fields of the element's nodes, u = u₀ + θ × x). For a point
/// mass m at c it is [[m I, −m [c]×], [m [c]×, J_O]] with J_O = m(|c|² I − c cᵀ) (+ rotary terms),
/// so
///   m = tr(M_R[0:3,0:3])/3,  [c]× = −M_R[0:3,3:6]/m,  J_G = M_R[3:6,3:6] − m(|c|² I − c cᵀ).
/// Computed from the element matrices themselves (consistent or lumped), before any constraint,
/// so fixed and dependent nodes count too.
#include <carbody/core/mode_quantities.hpp>

namespace carbody {

MassProperties mass_properties(const Mat6& rigid_body_mass);

}  // namespace carbody
