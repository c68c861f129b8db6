#pragma once
/// Interface and output nodes of a reduced modal basis, and their degrees of freedom.
///
/// Interface nodes connect the reduced body to the multibody model (secondary-suspension seats,
/// equipment mounts): each of their six DOFs gets an attachment mode (free-interface basis) or a
/// constraint mode (Craig–Bampton). Output nodes (comfort points) are only exported with the mode
/// shapes. Both come from the model's `interface:` key (model.hpp, InterfacePoint) or from the
/// command line (parse_point_list).
///
/// Interface DOFs are described in the reduced equations of the DofMap:
///  - free-interface: a unit nodal load on DOF (node, d) is the vector f = Tᵀ e with T the DofMap
///    terms, so dependent DOFs (RBE2 slaves, RBE3 reference nodes) work as well;
///  - Craig–Bampton: the DOF must own its equation (DofStatus::Free); a dependent DOF or one in a
///    skew support's frame (DofStatus::Skew) is an input error (fix the link's independent node
///    instead, or use the free-interface method).
/// Fixed and inactive DOFs carry no motion and are skipped (counted in `n_skipped_dofs`).
#include <carbody/dof/dof_map.hpp>
#include <carbody/model/model.hpp>
#include <carbody/model/point_reference.hpp>
#include <string>
#include <vector>

namespace carbody {

/// Parses a comma-separated list of point references, the command-line form of the `interface:`
/// entries: `NAME` (point mass, else physical group), `node:ID`, `group:NAME`, `mass:NAME`,
/// `X:Y:Z` (coordinates [m], nearest node within analysis.node_tolerance). `where` names the
/// option in messages. Throws InputError on a malformed item.
std::vector<PointReference> parse_point_list(const std::string& spec, const std::string& where);

/// Resolves references to InterfacePoints (node indices) of `model`.
std::vector<InterfacePoint> resolve_interface_points(const std::vector<PointReference>& references,
                                                     const Model& model, bool output_only);

enum class NodeRole { Interface, Output };

struct ExportedNode {
  int node = -1;  ///< node index
  long id = 0;    ///< external node id (the label in the exported files)
  NodeRole role = NodeRole::Interface;
  std::string source;  ///< the reference it came from ("point mass 'E3'", ...)
};

/// One interface DOF: the nodal load vector Tᵀe in the reduced equations (as sparse terms).
struct InterfaceDof {
  int node = -1;
  int dof = 0;                      ///< 0..5 = UX..RZ
  std::vector<DofTerm> load_terms;  ///< f = Σ coefficient · e_equation
  int equation = -1;                ///< own equation when the DOF is Free, else -1
};

class InterfaceSet {
 public:
  /// Collects the nodes of `points` (first occurrence wins; a node listed as interface and output
  /// is an interface node) and the interface DOFs of the interface nodes.
  InterfaceSet(const std::vector<InterfacePoint>& points, const Model& model, const DofMap& dofs);

  const std::vector<ExportedNode>& nodes() const { return m_nodes; }
  const std::vector<InterfaceDof>& dofs() const { return m_dofs; }
  int n_interface_nodes() const;
  int n_skipped_dofs() const { return m_n_skipped; }

  /// Unit nodal loads of the interface DOFs as columns (n_equations × n_dofs).
  Eigen::MatrixXd load_vectors(int n_equations) const;
  /// Equations of the interface DOFs for Craig–Bampton (sorted). Throws InputError for a
  /// dependent interface DOF, naming the node.
  std::vector<int> boundary_equations(const Model& model) const;

 private:
  std::vector<ExportedNode> m_nodes;
  std::vector<InterfaceDof> m_dofs;
  int m_n_skipped = 0;
};

}  // namespace carbody
