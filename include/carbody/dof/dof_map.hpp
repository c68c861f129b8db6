#pragma once
/// DofMap: the ONLY place equation numbers exist (like MFEM's FiniteElementSpace).
///
/// Every node has six DOFs UX UY UZ RX RY RZ. Each node DOF u is expressed in the reduced unknowns
/// x (the equations) as u = Σ c_k x[e_k] ("terms"):
///  - free DOF: one term (its own equation, 1);
///  - fixed (support) DOF or inactive DOF (no element gives it stiffness or mass, like Nastran
///    AUTOSPC): no term, u = 0; such DOFs are REMOVED, never put on a unit diagonal (a unit
///    diagonal would add spurious eigenpairs);
///  - dependent DOF (RBE2 slave, RBE3 reference): the terms of its multipoint constraint, resolved
///    recursively to independent DOFs (chains of links are allowed, cycles are an input error).
///  - skew-supported DOF (SkewSupport, model.hpp, with axes a_0, a_1, a_2 as rows): the three
///    translations (or rotations) of the node are u = Σ_k a_k q_k over the FREE local components
///    q_k, each q_k one equation ("local equation"); a fixed local component has no equation. A
///    part (translations or rotations) with no fixed local component is left in global axes; one
///    with all three fixed is three Fixed DOFs.
/// The reduced matrices are K̂ = Tᵀ K T, M̂ = Tᵀ M T with T the matrix of these terms; at a
/// skew-supported node T holds the orthonormal axes, so K̂ and M̂ are K and M in the nodal frame
/// with the fixed rows and columns removed, exactly.
///
/// Equations are numbered node by node (each node owns a contiguous range): the node's free
/// global DOFs in the order UX..RZ, then its local equations in the order of their components.
/// owner(e) of a local equation is (node, local component 0–5); in_local_frame(e) tells the two
/// apart and direction(e) gives the equation's axis in global coordinates (for a global equation
/// the unit vector of its DOF), so rigid-body fields and projections read a_kᵀ (·).
///
/// Combinations at one node: a global support on a skew-supported part must fix only directions
/// the skew support fixes too (e.g. both fix all three translations); a global support that fixes
/// a direction with a component along a free local axis is an InputError naming both supports
/// (give the constraint in one frame). A skew-supported DOF may be an independent DOF of a rigid
/// link (RBE2 master, RBE3 averaged node: the link's terms resolve to the local equations) but
/// not a dependent one (RBE2 slave, RBE3 reference: InputError, as for a fixed DOF). Springs and
/// mounts are elements and need no rule. A local equation is kept if an active DOF depends on it
/// with a non-zero coefficient, otherwise it is Inactive (the inactive-DOF policy in the frame).
///
/// RBE2 (rigid): u_s = u_m + θ_m × (x_s − x_m), θ_s = θ_m, on the DOFs the link couples.
/// RBE3 (interpolation, Nastran RBE3 with REFC = 123456 and Ci = 123): the reference node follows
/// the weighted least-squares rigid motion of the independent translations. With weights w_i, W =
/// Σw_i, c = Σw_i x_i / W, ρ_i = x_i − c, A = Σ w_i (|ρ_i|² I − ρ_i ρ_iᵀ):
///   u_c = Σ w_i u_i / W,  θ = A⁺ Σ w_i ρ_i × u_i,  u_ref = u_c + θ × (x_ref − c),  θ_ref = θ.
/// Limitation: for collinear independent nodes A is singular and the pseudo-inverse A⁺ sets the
/// reference rotation about that line to zero (a warning is returned in `warnings()`).
#include <array>
#include <carbody/model/model.hpp>
#include <string>
#include <utility>
#include <vector>

namespace carbody {

struct DofTerm {
  int equation;
  double coefficient;
};

/// Skew: expressed in the local equations of a skew support (see above).
enum class DofStatus : unsigned char { Free, Fixed, Dependent, Inactive, Skew };

/// Names of the local components of a nodal frame (owner().second of a local equation).
inline constexpr std::array<const char*, 6> kLocalDofNames = {"u1'", "u2'", "u3'",
                                                              "r1'", "r2'", "r3'"};

class DofMap {
 public:
  /// `active[6·node + dof]` is true where some element gives that DOF stiffness or mass (see
  /// assembly/element_loop.hpp, active_dofs()). Throws InputError on conflicting constraints
  /// (a DOF fixed and dependent, a DOF dependent on two links, a cycle of links).
  DofMap(const Model& model, const std::vector<char>& active);

  int n_equations() const { return m_n_equations; }
  int n_nodes() const { return m_n_nodes; }
  DofStatus status(int node, int dof) const { return m_status[kDofsPerNode * node + dof]; }
  /// Terms of node DOF (node, dof): a [begin, end) range into the term array.
  std::pair<const DofTerm*, const DofTerm*> terms(int node, int dof) const {
    const int index = kDofsPerNode * node + dof;
    return {m_terms.data() + m_term_offsets[index], m_terms.data() + m_term_offsets[index + 1]};
  }
  /// The (node, dof) that owns equation `equation`; for a local equation dof is its local
  /// component (0–2 translations, 3–5 rotations along the skew support's axes).
  std::pair<int, int> owner(int equation) const {
    const int index = m_equation_owner[equation];
    return {index / kDofsPerNode, index % kDofsPerNode};
  }
  /// True for an equation of a skew support's free local component.
  bool in_local_frame(int equation) const {
    return !m_equation_axis.empty() && m_equation_axis[equation] >= 0;
  }
  /// Unit axis of the equation in global coordinates (a translation or a rotation according to
  /// owner().second < 3): the unit vector of its DOF, or the local axis a_k of a skew support.
  Vec3 direction(int equation) const {
    if (in_local_frame(equation)) return m_local_axes[m_equation_axis[equation]];
    return Vec3::Unit(owner(equation).second % 3);
  }
  /// "ux" … "rz", or "u1'" … "r3'" for a local equation.
  const char* component_name(int equation) const {
    const int dof = owner(equation).second;
    return in_local_frame(equation) ? kLocalDofNames[dof] : kDofNames[dof];
  }
  /// Nodal values (6 per node, node-major) of a reduced vector: u = T x.
  Eigen::VectorXd expand(const Eigen::VectorXd& reduced) const;

  /// Fixed DOFs, global and local (a skew support's fixed components).
  int n_fixed() const { return count(DofStatus::Fixed) + m_n_local_fixed; }
  int n_dependent() const { return count(DofStatus::Dependent); }
  /// Inactive DOFs, global and local; with n_fixed(), n_dependent() and n_equations() they add up
  /// to 6 × n_nodes (a skew-supported part counts by its local components).
  int n_inactive() const { return count(DofStatus::Inactive); }
  /// Local equations (free local components of skew supports).
  int n_local_equations() const;
  const std::vector<std::string>& warnings() const { return m_warnings; }

 private:
  int count(DofStatus status) const;

  int m_n_nodes = 0;
  int m_n_equations = 0;
  int m_n_local_fixed = 0;
  std::vector<DofStatus> m_status;  ///< 6·n_nodes node DOFs, then the local components
  std::vector<int> m_term_offsets;  ///< size 6·n_nodes + 1
  std::vector<DofTerm> m_terms;
  std::vector<int> m_equation_owner;  ///< equation -> 6·node + dof (local: + local component)
  std::vector<int> m_equation_axis;   ///< equation -> index into m_local_axes, −1; empty: none
  std::vector<Vec3> m_local_axes;     ///< axis of each local equation
  std::vector<std::string> m_warnings;
};

}  // namespace carbody
