#pragma once
/// Comparing mode-shape sets (core/mode_shape_set.hpp, ModeShapeSet): sensors matched to the
/// points of a complete set, and a complete FE set back in the reduced equations of a DofMap.
#include <carbody/core/mode_shape_set.hpp>
#include <carbody/dof/dof_map.hpp>
#include <carbody/mesh/mesh.hpp>
#include <string>
#include <vector>

namespace carbody {

/// How the channels of a sensor set S are read from a complete set F (one that has the three
/// translations at its points): S's point p is matched to F's point nearest to it within
/// `tolerance` [m] (or to F's point with the same id when p has no coordinates); S's translation
/// channel along d reads d · u_F at that point.
struct ChannelMatch {
  std::vector<int> s_channels;  ///< S's channels that were matched
  Eigen::MatrixXd f_values;     ///< F's values read along them (rows as s_channels)
  Eigen::MatrixXd s_values;     ///< S's values on them
  int n_points_matched = 0;
  int n_points_unmatched = 0;
  double max_distance = 0.0;  ///< largest point distance among the matches [m]
};

/// Matches S's translation channels to F (see ChannelMatch). `allowed_f_points`, when not empty,
/// restricts F to those point indices (a named node set). Rotation channels are not used.
ChannelMatch match_channels(const ModeShapeSet& sensors, const ModeShapeSet& full, double tolerance,
                            const std::vector<int>& allowed_f_points = {});

/// The inverse of nodal_mode_shapes (io/uff.hpp) for a set with six channels at every node of
/// `mesh` (matched by node id): the reduced vectors x with x[e] = u(owner(e)) (DofMap::owner),
/// for a local equation of a skew support x[e] = a_kᵀ u (its axis, DofMap::direction, on the
/// node's three DOFs of that kind), one column per mode. Throws
/// InputError when a node or channel is missing.
Eigen::MatrixXd reduced_mode_shapes(const ModeShapeSet& shapes, const Mesh& mesh,
                                    const DofMap& dofs);

}  // namespace carbody
