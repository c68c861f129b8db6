#pragma once
/// Three-node flat shell: DKT plate bending (Batoz, Bathe & Ho 1980) + Allman membrane with
/// drilling (Allman 1984), per node UX UY UZ RX RY RZ [m, rad] in global axes.
///
/// K = ∫_A (B_mᵀ D_m B_m + B_bᵀ D_b B_b) dA + K_d (drilling) in the facet frame, then rotated to
/// global axes (shell_drilling.hpp). Constant Jacobian; area coordinates Lᵢ.
///  - Membrane: Allman field u = Σ Lᵢuᵢ + Σ 4LᵢLⱼ (l/8)(θz_j − θz_i) n_ij (shell_drilling.hpp),
///    D_m = h·C, 3-point rule (exact: strains are linear).
///  - Bending, Discrete Kirchhoff Triangle (Batoz, Bathe & Ho 1980, IJNME 15:1771–1812):
///    βx, βy quadratic on the 6-node triangle, with βx = θy, βy = −θx at the corners and, at the
///    midside k of edge i→j (length l, unit tangent t, normal n):
///      β_s,k = −3/(2l) (w_j − w_i) − ¼ (β_s,i + β_s,j)   (Kirchhoff with a cubic w along the edge)
///      β_n,k = ½ (β_n,i + β_n,j)                         (linear normal rotation)
///    κ = [βx,x; βy,y; βx,y + βy,x], D_b = h³/12·C, 3-point rule (exact: κ is linear).
///    No transverse-shear flexibility (Kirchhoff): never shear-locks, passes the constant-curvature
///    patch test; for thick shells (h/L ≳ 1/10) it is stiffer than the Mindlin MITC4.
///  - Drilling: Hughes–Brezzi penalty at the centroid (shell_drilling.hpp).
///  - Mass: consistent (kinetic energy of w with Hermite edge terms, 6-point degree-4 rule) or
///    lumped with linear Lᵢ; policy in shell_drilling.hpp.
///  - Offset e: rigid link node → node + e·n for K and M (shell_drilling.hpp).
/// Normal n ∥ (x2 − x1) × (x3 − x1). Limitations: linear, homogeneous isotropic section; the
/// Allman edge terms are not included in the in-plane (u, v) kinetic energy. Throws InputError for
/// a degenerate triangle or invalid section data. Accuracy: bending is excellent (thin cantilever
/// strip within 0.1 %); the Allman membrane needs several triangles across a web in in-plane
/// bending (cantilever strip, δ/δ_beam = 0.73 with 10 × 1 cells, 0.96 with 40 × 4; a CST gives 0.25
/// and 0.84): prefer quads in webs. One element across a symmetric sector is soft by O(θ²) as
/// for the quad (shell_mitc4.hpp; −6.5 % on a 30° sector of a clamped 12-gon). On the
/// circular-plate peer deck's centre triangle (h/l = 0.25 … 0.5, edge shear factor
/// 12D/(κGhl²) = 0.2 … 0.8) DKT is stiffer than a Reissner–Mindlin triangle would be, yet the
/// deck's gap to Nastran is not in the triangle: shrinking it 64× in area moves the fundamental
/// by 0.05 % (validation/README.md, "Coarse-mesh shells, round 3").
#include <array>
#include <carbody/elements/element_matrices.hpp>
#include <carbody/elements/shell_section.hpp>

namespace carbody {

/// K and M of a 3-node DKT/Allman shell in global axes (18 × 18, per node UX UY UZ RX RY RZ).
ElementMatrices<3> shell_tri3(const std::array<Vec3, 3>& xyz, const ShellSection& section,
                              MassScheme mass);

}  // namespace carbody
