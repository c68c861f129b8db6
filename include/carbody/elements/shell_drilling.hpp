#pragma once
/// Drilling rotation of the flat shell facets, and the facet machinery shared by shell_mitc4 and
/// shell_tri3 (local frame, ∫BᵀDB accumulation, mass, offset/warp links, rotation to global axes).
///
/// ## Drilling approach (both elements)
/// The drilling rotation θz (about the facet normal) enters the membrane through
///  1. an Allman-type in-plane displacement field: each edge i→j of length l with outward normal n
///     carries a quadratic normal displacement whose midside value is (l/8)(θz_j − θz_i):
///       u = Σ Nᵢ uᵢ + Σ_edges M_k (y_j − y_i)/8 (θz_j − θz_i)
///       v = Σ Nᵢ vᵢ + Σ_edges M_k (x_i − x_j)/8 (θz_j − θz_i)
///     with Nᵢ the corner functions (bilinear / linear) and M_k the quadratic edge functions
///     (quad: serendipity midside ½(1−ξ²)(1∓η), ½(1±ξ)(1−η²); triangle: 4LᵢLⱼ).
///     Allman (1984) Comput. Struct. 19:1–8, and Allman (1988) IJNME 26:717–730 (quad);
///     Ibrahimbegovic, Taylor & Wilson (1990) IJNME 30:445–457.
///     The field is conforming and reproduces every linear (u, v) field when all θz are equal, so
///     the membrane patch test is passed; it improves in-plane bending over CST/Q4 markedly.
///  2. a Hughes–Brezzi penalty on the drilling rotation RELATIVE to the in-plane rotation of the
///     displacement field (Hughes & Brezzi 1989, CMAME 72:105–121, the skew-symmetric term):
///       Π_d = ½ ∫_A γ h (θz − ω)² dA,   ω = ½ (∂v/∂x − ∂u/∂y),   γ = kDrillingPenaltyFactor · G.
///     A rigid rotation about the normal has θz = ω everywhere, so Π_d = 0: the penalty never
///     grounds the structure and a free element/mesh keeps exactly 6 zero eigenvalues. The penalty
///     removes the one spurious zero-energy mode of the Allman field (all θz equal, u = v = 0).
///     It is integrated with ONE point (quad centre, triangle centroid), the least that suppresses
///     that mode: one constraint θz = ω per element, which every rigid and constant-strain state
///     satisfies, so it cannot lock; it does stiffen the Allman triangle in in-plane bending as γ
///     grows, hence the small γ (kDrillingPenaltyFactor; accuracy and zero-eigenvalue count are
///     unit-tested).
/// Where facets meet at an angle (curved shells, folds, shell–beam joints) θz of one facet is a
/// bending rotation of the neighbour. Because θz is tied to the true in-plane rotation ω (not to
/// zero) this coupling is physical: a curved or folded structure neither locks nor gains a spurious
/// drilling stiffness (pinched ring, folded tube tests). On a smooth flat mesh θz is a genuine
/// in-plane rotation, so beams connected to a shell through RZ transmit a real moment.
///
/// ## Mass (kinetic energy and rotary-inertia policy)
/// Consistent: the translational kinetic energy uses a richer transverse field than the stiffness,
/// the facet deflection with Hermite edge terms (the cubic-along-the-edge w of the discrete
/// Kirchhoff elements: Batoz, Bathe & Ho 1980, IJNME 15:1771–1812, eq. 8; Batoz & Ben Tahar 1982,
/// IJNME 18:1655–1677): each edge i→j (Δx, Δy = x_j − x_i, y_j − y_i) carries the quadratic
/// hierarchical correction that makes w along the edge the Hermite cubic of the end values and
/// Kirchhoff slopes w,x = −θy, w,y = θx:
///   w_M = Σ Nᵢ wᵢ + Σ_edges M_k (1/8) [Δx (θy_j − θy_i) − Δy (θx_j − θx_i)],
/// M_k the edge functions of the Allman field below (quad: serendipity midside functions; triangle:
/// 4LᵢLⱼ). M = ∫ ρh [N_Mᵀ N_M (w, θx, θy) + NᵀN (u, v)] dA + ∫ ρh³/12 NᵀN dA (θx, θy, θz), N the
/// corner functions. Why: the bilinear/linear w alone under-estimates the kinetic energy of a
/// flexural wave by O(φ²) (φ = wave number × size; −(φx² + φy²)/6 for the bilinear quad), which
/// made the consistent-mass frequencies of coarse meshes converge from far above (+φ²/8 for a
/// straight wave); w_M reproduces every quadratic deflection exactly (midside values of the Hermite
/// cubic), so the kinetic-energy error is of higher order and the remaining error is the bending
/// stiffness's (+φ²/24 in frequency for a straight wave). Rigid motions (w linear, θ constant)
/// have no edge terms, so total mass, static moments and rigid-body inertia stay exact; M stays
/// positive definite (the rotary inertia covers the θ combinations with no edge term).
/// Lumped: row sums of the corner-function mass (mᵢ = ρh ∫Nᵢ dA, Jᵢ = ρh³/12 ∫Nᵢ dA, > 0 for
/// convex facets) so Σmᵢ = ρhA exactly. The drilling inertia equals the bending one: the rotary
/// inertia is isotropic, so the lumped M stays diagonal in global axes and M is positive definite.
/// Lumped translational (MassScheme::LumpedTranslational, the lumped plate mass of MSC/NX Nastran
/// and MYSTRAN, types.hpp): the same mᵢ, and Jᵢ = ε·mᵢ·A/12 (ε = kTranslationalLumpInertiaFactor)
/// instead of the Reissner–Mindlin rotary inertia: it moves no frequency by more than ~0.8 ε
/// (types.hpp) and keeps M diagonal and positive definite. The physical rotary inertia lowers the
/// frequencies of thick plates (by 0.7 … 2.4 % at h/b = 1/8 … 1/10 on a 4 × 4 quarter plate); on a
/// coarse mesh the lumped translational mass is closer to the converged Reissner–Mindlin values
/// (validation/README.md, "The other two shell decks").
/// Both lumped schemes: a shell offset e adds the rigid-link inertia mᵢe² of the offset mass.
/// Offset and warp: see facet_to_global().
#include <array>
#include <carbody/elements/element_matrices.hpp>
#include <carbody/elements/shell_section.hpp>

namespace carbody::shell {

/// γ/G of the Hughes–Brezzi drilling penalty Π_d = ½ ∫ γ h (θz − ω)² dA.
/// Choice γ = 10⁻³ G: the quad is insensitive to γ (in-plane cantilever changes < 0.1 % for
/// γ/G = 10⁻⁶ … 10), while the Allman triangle gets stiffer in in-plane bending as γ grows
/// (10 × 1 strip of triangles: δ/δ_beam = 0.73 at 10⁻³, 0.57 at 1). The only motion the penalty
/// alone controls, uniform θz with u = v = 0 on a flat region, then vibrates at
/// f_d = √(12γ/(ρh²))/(2π) (steel: 18 kHz at h = 3 mm, 1.1 kHz at h = 50 mm), far above the
/// structural modes, and K stays well conditioned.
inline constexpr double kDrillingPenaltyFactor = 1e-3;

/// Drilling penalty modulus γ = kDrillingPenaltyFactor · G [Pa].
inline double drilling_penalty_modulus(const IsotropicMaterial& material) {
  return kDrillingPenaltyFactor * material.shear_modulus();
}

template <int N>
using NodalVector = Eigen::Matrix<double, N, 1>;
template <int N>
using FacetMatrix = typename ElementMatrices<N>::Matrix;

/// About its mid-plane a homogeneous facet splits into a membrane part over (u, v, θz) and a plate
/// part over (w, θx, θy), three DOFs per node each (local axes); B rows and K blocks of each part
/// use these per-node positions.
enum MembraneDof : int { kMembraneU = 0, kMembraneV = 1, kMembraneRotZ = 2 };
enum PlateDof : int { kPlateW = 0, kPlateRotX = 1, kPlateRotY = 2 };
template <int Rows, int N>
using PartRows = Eigen::Matrix<double, Rows, 3 * N>;
template <int N>
using PartMatrix = Eigen::Matrix<double, 3 * N, 3 * N>;

/// Scatters the membrane and plate matrices into the facet matrix, per node u v w θx θy θz.
template <int N>
FacetMatrix<N> combine_membrane_plate(const PartMatrix<N>& membrane, const PartMatrix<N>& plate);

/// Geometry of a flat facet: local axes and the projected node coordinates.
template <int N>
struct FacetGeometry {
  Mat3 axes;                  ///< rows e1, e2, e3 = n in global axes: x_local = axes · x_global
  Vec3 origin;                ///< centroid of the nodes [m]
  std::array<double, N> x{};  ///< projected local coordinates of the nodes [m]
  std::array<double, N> y{};
  std::array<double, N> z{};  ///< distance of node i from the facet plane along n [m] (warp)
};

/// Natural coordinates (ξᵢ, ηᵢ) of a quad facet's corners, counter-clockwise about n.
inline constexpr std::array<double, 4> kQuadCornerXi = {-1.0, 1.0, 1.0, -1.0};
inline constexpr std::array<double, 4> kQuadCornerEta = {-1.0, -1.0, 1.0, 1.0};

/// Bilinear corner functions Nᵢ = ¼(1 + ξᵢξ)(1 + ηᵢη) of a quad facet at (ξ, η), their natural
/// derivatives, and the Jacobian J = [[x,ξ, y,ξ], [x,η, y,η]] of the projected facet there.
struct BilinearPoint {
  NodalVector<4> shape, dshape_dxi, dshape_deta;
  Eigen::Matrix2d jacobian;
};

/// Linear area coordinates Lᵢ of a triangle facet: constant gradients ∂Lᵢ/∂x = bᵢ/2A,
/// ∂Lᵢ/∂y = cᵢ/2A with bᵢ = y_j − y_k, cᵢ = x_k − x_j (i, j, k cyclic), and the area A [m²].
struct TriangleGradients {
  NodalVector<3> dshape_dx, dshape_dy;
  double area = 0.0;
};

/// Quad facet on the mean plane: n ∥ (x3 − x1) × (x4 − x2), e1 along the bisector
/// d1/|d1| − d2/|d2| of the diagonals (frame independent of rigid motions of the nodes).
/// The nodes lie at ±z off the plane (z1 = z3 = −z2 = −z4). Throws InputError if degenerate.
FacetGeometry<4> quad_facet(const std::array<Vec3, 4>& xyz);

/// Triangle facet: n ∥ (x2 − x1) × (x3 − x1), e1 along x2 − x1. Throws InputError if degenerate.
FacetGeometry<3> triangle_facet(const std::array<Vec3, 3>& xyz);

/// The bilinear corner functions of a quad facet at (ξ, η) (BilinearPoint).
BilinearPoint bilinear_point(double xi, double eta, const FacetGeometry<4>& geometry);

/// The area-coordinate gradients of a triangle facet (TriangleGradients).
TriangleGradients triangle_gradients(const FacetGeometry<3>& geometry);

/// K += weight · Bᵀ D B: the one integration kernel used for stiffness and mass.
template <class Target, class BMatrix, class DMatrix>
void add_btdb(Target& K, const BMatrix& B, const DMatrix& D, double weight) {
  K.noalias() += weight * (B.transpose() * (D * B));
}

/// Membrane strain and drilling rows of the Allman-type field at one point (see header).
template <int N>
struct AllmanPoint {
  PartRows<3, N> strain = PartRows<3, N>::Zero();  ///< [εxx, εyy, γxy] from the membrane DOFs
  PartRows<1, N> drill = PartRows<1, N>::Zero();   ///< θz − ω, ω = ½(∂v/∂x − ∂u/∂y)
};

/// Evaluates the Allman field. `shape`, `dshape_dx/dy`: corner functions and their Cartesian
/// derivatives; `dedge_dx/dy`: Cartesian derivatives of the edge function of edge k (node k →
/// node k+1 mod N); x, y: local node coordinates (counter-clockwise about n).
template <int N>
AllmanPoint<N> allman_point(const NodalVector<N>& shape, const NodalVector<N>& dshape_dx,
                            const NodalVector<N>& dshape_dy, const NodalVector<N>& dedge_dx,
                            const NodalVector<N>& dedge_dy, const std::array<double, N>& x,
                            const std::array<double, N>& y) {
  AllmanPoint<N> point;
  for (int node = 0; node < N; ++node) {
    const int prev = (node + N - 1) % N;  // edge prev→node: this node is its end j
    const int next = (node + 1) % N;      // edge node→next: this node is its start i
    // ∂u/∂θz_node = M_prev (y_node − y_prev)/8 − M_node (y_next − y_node)/8, likewise for v.
    const double u_prev = (y[node] - y[prev]) / 8.0, u_next = (y[next] - y[node]) / 8.0;
    const double v_prev = (x[prev] - x[node]) / 8.0, v_next = (x[node] - x[next]) / 8.0;
    const double du_dx = dedge_dx(prev) * u_prev - dedge_dx(node) * u_next;
    const double du_dy = dedge_dy(prev) * u_prev - dedge_dy(node) * u_next;
    const double dv_dx = dedge_dx(prev) * v_prev - dedge_dx(node) * v_next;
    const double dv_dy = dedge_dy(prev) * v_prev - dedge_dy(node) * v_next;

    const int u = 3 * node + kMembraneU, v = 3 * node + kMembraneV;
    const int rz = 3 * node + kMembraneRotZ;
    point.strain(0, u) = dshape_dx(node);
    point.strain(0, rz) = du_dx;
    point.strain(1, v) = dshape_dy(node);
    point.strain(1, rz) = dv_dy;
    point.strain(2, u) = dshape_dy(node);
    point.strain(2, v) = dshape_dx(node);
    point.strain(2, rz) = du_dy + dv_dx;
    point.drill(0, u) = 0.5 * dshape_dy(node);
    point.drill(0, v) = -0.5 * dshape_dx(node);
    point.drill(0, rz) = shape(node) - 0.5 * (dv_dx - du_dy);
  }
  return point;
}

/// Row of the kinetic-energy deflection w_M (see the mass policy in the header) over the plate DOFs
/// (w, θx, θy per node) at one point: corner functions `shape`, edge functions `edge` (edge k:
/// node k → node k+1 mod N), local node coordinates x, y.
template <int N>
PartRows<1, N> kinetic_deflection_row(const NodalVector<N>& shape, const NodalVector<N>& edge,
                                      const std::array<double, N>& x,
                                      const std::array<double, N>& y) {
  PartRows<1, N> row = PartRows<1, N>::Zero();
  for (int i = 0; i < N; ++i) {
    const int j = (i + 1) % N;
    const double along_x = edge(i) * (x[j] - x[i]) / 8.0;
    const double along_y = edge(i) * (y[j] - y[i]) / 8.0;
    row(0, 3 * i + kPlateW) += shape(i);
    row(0, 3 * j + kPlateRotY) += along_x;
    row(0, 3 * i + kPlateRotY) -= along_x;
    row(0, 3 * j + kPlateRotX) -= along_y;
    row(0, 3 * i + kPlateRotX) += along_y;
  }
  return row;
}

/// Mass matrix of the facet in its local frame (see the mass policy in the header) from
/// `shape_gram` G = ∫ NᵀN dA of the corner functions and `deflection_gram` ∫ N_Mᵀ N_M dA of the
/// kinetic-energy deflection over the plate DOFs. Consistent: M(6a+k, 6b+k) = μ_k G_ab for u, v
/// and the rotations, μ = (ρh, ρh, ·, ρh³/12, ρh³/12, ρh³/12) [kg/m², kg], plus ρh ∫N_MᵀN_M dA on
/// (w, θx, θy). Lumped: M(6a+k, 6b+k) = μ_k G_ab for all six (w with ρh), to be row-summed by
/// facet_to_global; LumpedTranslational the same with μ = ε ρh A/12 [kg] on the three rotations
/// (A = Σ G_ab, the facet's area).
template <int N>
FacetMatrix<N> facet_mass(const Eigen::Matrix<double, N, N>& shape_gram,
                          const PartMatrix<N>& deflection_gram, const ShellSection& section,
                          MassScheme mass);

/// Turns the facet matrices (local axes, DOFs of the flat facet's points on the offset mid-plane)
/// into node matrices in global axes.
/// Each facet point p_i = node_i + (e − z_i)·n is rigidly linked to node i (e = section.offset,
/// z_i = warp): d_p = T_i d_node with T_i = rigid_offset_transform((e − z_i) n); with
/// A_i = diag(axes, axes)·T_i the node blocks are K_ab = A_aᵀ K_facet,ab A_b (global axes). For a
/// warped quad this is the usual rigid-link projection of the nodes onto the mean plane (cf.
/// MacNeal 1978, Comput. Struct. 8:175–183): a rigid motion of the real nodes is a rigid motion of
/// the projected facet, so K stays rigid-body exact. Mass: consistent M uses the same link; lumped
/// M is first diagonalised (row sums, see header) and linked by the offset e only (the mass sits at
/// the nodes, which lie on the real surface), so it stays diagonal when e = 0 and carries the exact
/// rigid-body inertia of the offset masses otherwise.
template <int N>
ElementMatrices<N> facet_to_global(const FacetMatrix<N>& K_facet, const FacetMatrix<N>& M_facet,
                                   const FacetGeometry<N>& geometry, const ShellSection& section,
                                   MassScheme mass);

/// Checks the section data every shell kernel needs; `kernel` names the caller in the message.
void require_valid_section(const ShellSection& section, const char* kernel);

}  // namespace carbody::shell
