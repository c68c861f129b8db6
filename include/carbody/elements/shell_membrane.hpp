#pragma once
/// Membrane-only flat facets (Nastran CQUAD4/CTRIA3 whose PSHELL has MID1 and no MID2; CalculiX
/// M3D4/M3D3): in-plane stiffness and translational mass, no bending, no transverse shear and no
/// drilling rotation. Per node UX UY UZ RX RY RZ [m, rad] in global axes; the rotation rows and
/// columns are zero and the element activates only the translations it stiffens or gives mass
/// (ActiveDofs::NonzeroDiagonal, element_contract.hpp), as Nastran's AUTOSPC finds every rotation
/// of a grid held by membranes alone singular and constrains it.
///
/// In the facet frame (shell_drilling.hpp: quad_facet, triangle_facet; local node coordinates
/// xᵢ, yᵢ), with u, v the in-plane displacements, strains [εxx, εyy, γxy] and the plane-stress
/// matrix C (shell_section.hpp), section thickness h:
///  - Quad (MembraneQuad4): bilinear u, v; K = ∫ B_nᵀ (h C_nn) B_n dA over the normal strains
///    (2 × 2 Gauss) + A · B_s(0)ᵀ (h G) B_s(0), the in-plane shear γxy = Σ (Nᵢ,y uᵢ + Nᵢ,x vᵢ)
///    taken at the centre only: the selective reduced integration of MacNeal's QUAD4 (MacNeal
///    1978, Comput. Struct. 8:175–183, "reduced order integration for shear terms"; NASTRAN-95
///    mis/quad4d.f, "in plane shear reduction"). The fully integrated bilinear element carries a
///    parasitic shear in in-plane bending (it grows with the element's length along the bending
///    direction over its depth); on a rectangle the parasitic γxy is linear and zero at the
///    centre, so the one-point shear removes it. C_nn, G: the normal and shear parts of the
///    isotropic C (no coupling between them). Rank 5 = 8 − 3 rigid in-plane motions: no
///    spurious mechanism (the normal strains give four independent constraints, the centre shear
///    the fifth).
///  - Triangle (MembraneTri3): linear u, v, the constant-strain triangle (Turner et al. 1956),
///    K = A · Bᵀ (h C) B.
///  - Mass, m = ρhA (NSM folded into ρ by the readers): consistent M = ρh ∫ NᵀN dA on each of the
///    three global translations (quad: 2 × 2 Gauss, exact for det J linear; triangle:
///    ρhA/12 (1 + δᵢⱼ)); lumped (both lumped schemes) the row sums mᵢ = ρh ∫ Nᵢ dA. No rotary
///    inertia.
/// The consistent in-plane and out-of-plane mass use the same functions, so M is
/// rotation-invariant and Σ Rᵀ M R = m I₃ for the rigid translations R.
/// Limitations: linear, homogeneous isotropic section, no offset (Nastran's ZOFFS needs MID1 and
/// MID2, and so does ShellSection::offset here: InputError); a membrane has no out-of-plane
/// stiffness, so a node held by coplanar membranes alone keeps an out-of-plane translation with
/// mass and no stiffness (a zero-frequency mechanism, reported by the solve's rigid-mode check;
/// Nastran would constrain it by AUTOSPC when it is along a coordinate axis): support or stiffen
/// such DOFs. A warped quad is projected onto its mean plane without a rigid-link correction
/// (there are no nodal rotations to carry one), so a rigid rotation of a warped quad strains it
/// by O(warp / size): keep membranes flat (the quality module reports warp). Throws InputError
/// for a degenerate or strongly non-convex facet or invalid section data.
#include <carbody/elements/element_contract.hpp>
#include <carbody/model/section.hpp>

namespace carbody {

/// K and M of a membrane-only quad (Quad4 node order, counter-clockwise about its normal).
ElementMatrices<4> membrane_quad4(const std::array<Vec3, 4>& xyz, const ShellSection& section,
                                  MassScheme mass);

/// K and M of a membrane-only triangle.
ElementMatrices<3> membrane_tri3(const std::array<Vec3, 3>& xyz, const ShellSection& section,
                                 MassScheme mass);

/// The membrane quad as an element-contract kernel on Quad4 cells.
struct MembraneQuad4 {
  static constexpr int kNodes = 4;
  static constexpr CellType kCellType = CellType::Quad4;
  static constexpr int kVtkCellType = kVtkQuad;
  static constexpr int kDofsPerNode = 6;
  static constexpr ActiveDofs kActiveDofs = ActiveDofs::NonzeroDiagonal;
  using Properties = ShellSection;
  static ElementMatrices<4> compute(const std::array<Vec3, 4>& xyz, const ShellSection& section,
                                    MassScheme mass) {
    return membrane_quad4(xyz, section, mass);
  }
};

/// The membrane triangle as an element-contract kernel on Tri3 cells.
struct MembraneTri3 {
  static constexpr int kNodes = 3;
  static constexpr CellType kCellType = CellType::Tri3;
  static constexpr int kVtkCellType = kVtkTriangle;
  static constexpr int kDofsPerNode = 6;
  static constexpr ActiveDofs kActiveDofs = ActiveDofs::NonzeroDiagonal;
  using Properties = ShellSection;
  static ElementMatrices<3> compute(const std::array<Vec3, 3>& xyz, const ShellSection& section,
                                    MassScheme mass) {
    return membrane_tri3(xyz, section, mass);
  }
};

}  // namespace carbody
