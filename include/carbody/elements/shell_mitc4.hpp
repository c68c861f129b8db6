#pragma once
/// Four-node MITC4 shell (Dvorkin & Bathe 1984), flat facet, Reissner–Mindlin, with drilling.
///
/// K = ∫_A (B_mᵀ D_m B_m + B_bᵀ D_b B_b + B̃_sᵀ D_s B̃_s) dA + K_d (drilling) in the facet
/// frame, then linked and rotated to global axes (shell_drilling.hpp).
/// Per node UX UY UZ RX RY RZ [m, rad], global axes.
///  - Membrane: Allman-type field with drilling (shell_drilling.hpp), D_m = h·C, 2×2 Gauss.
///  - Bending: bilinear rotations, βx = θy, βy = −θx; κ = [θy,x; −θx,y; θy,y − θx,x],
///    D_b = h³/12·C, 2×2 Gauss.
///  - Transverse shear, MITC4 assumed strain (Dvorkin & Bathe 1984, Eng. Comput. 1:77–88; plate
///    form: Bathe & Dvorkin 1985, IJNME 21:367–383): the covariant strains
///      γ_ξ = w,ξ + x,ξ βx + y,ξ βy,   γ_η = w,η + x,η βx + y,η βy
///    are sampled at the edge midpoints A(0,−1), C(0,1) and D(−1,0), B(1,0) and interpolated
///      γ̃_ξ = ½(1−η) γ_ξ^A + ½(1+η) γ_ξ^C,   γ̃_η = ½(1−ξ) γ_η^D + ½(1+ξ) γ_η^B,
///    then [γxz, γyz] = J⁻¹ [γ̃_ξ, γ̃_η] at each Gauss point; D_s = κGh·I, κ = 5/6. Free of shear
///    locking (thin cantilever unit test at h/L = 1/1000) and passes the constant-curvature patch
///    test on distorted meshes.
///  - Drilling: Hughes–Brezzi penalty, one point (shell_drilling.hpp).
///  - Mass: consistent (kinetic energy of w with Hermite edge terms, 3×3 Gauss) or lumped;
///    policy in shell_drilling.hpp.
///  - Offset e (ShellSection::offset): rigid link from each node to the mid-surface point
///    node + e·n, applied to K and M.
/// Node order: counter-clockwise about the normal n ∥ (x3 − x1) × (x4 − x2).
/// Limitations: linear, homogeneous isotropic section; a warped quad is projected onto its mean
/// plane with a rigid-link correction (exact for rigid motions, an approximation of the curved
/// surface otherwise; keep warp small, quality module reports it); the Allman edge terms are not
/// included in the in-plane (u, v) kinetic energy. Throws InputError for a degenerate or strongly
/// non-convex quad (det J ≤ 0 at a Gauss point) or invalid section data; a mildly concave quad (an
/// interior angle a few degrees over 180°) still has det J > 0 at the Gauss points and is not
/// caught here (the quality module flags it: scaled Jacobian < 0). Accuracy: bilinear stiffness
/// fields, so frequencies converge as O(size²); for a flexural wave with φ = k·size per element the
/// thin-limit bending energy errs by O(φ²/12) (+φ²/12 for a straight wave), i.e. +φ²/24 in
/// frequency. The consistent mass's Hermite-enriched w (shell_drilling.hpp) makes the
/// kinetic-energy error of higher order (the bilinear w alone is −(φx² + φy²)/6, which gave +φ²/8),
/// so consistent-mass frequencies come out within the stiffness error, from above or below (unit
/// test PlaneWaveEnergiesMatchTheThinLimitDispersionSymbol; validation/shell_fv12_*,
/// shell_ss_plate, shell_tube_ring, shell_cylinder_*). Lumped mass: +φ²/24 for a straight wave.
#include <array>
#include <carbody/elements/element_matrices.hpp>
#include <carbody/elements/shell_section.hpp>

namespace carbody {

/// K and M of a 4-node MITC4 shell in global axes (24 × 24, per node UX UY UZ RX RY RZ).
ElementMatrices<4> shell_mitc4(const std::array<Vec3, 4>& xyz, const ShellSection& section,
                               MassScheme mass);

}  // namespace carbody
