#pragma once
/// A set of real mode shapes sampled at points: the common form of an FE result (every node, six
/// DOFs) and of modal test data (sensors, one measured direction each). Plain data; the readers
/// (io/uff.hpp, io/test_modes_csv.hpp) fill it, post/mode_correlation.hpp compares two of them.
///
/// Channel c measures the motion of point `channel_point[c]` along the unit vector
/// `channel_direction[c]` (global axes): a translation [m] or, with `channel_rotation[c]`, a
/// rotation [rad]. values(c, m) is mode m's value there (any scaling; FE sets from carbody are
/// mass-normalised, φᵀMφ = 1).
#include <carbody/dof/dof_map.hpp>
#include <carbody/mesh/mesh.hpp>
#include <string>
#include <vector>

namespace carbody {

struct ModeShapeSet {
  std::string source;                   ///< file it came from (for messages)
  std::vector<long> point_ids;          ///< node or sensor ids
  std::vector<Vec3> point_coordinates;  ///< [m]; NaN when unknown (matched by id only)
  std::vector<int> channel_point;       ///< index into point_ids
  std::vector<Vec3> channel_direction;  ///< unit vector, global axes
  std::vector<char> channel_rotation;   ///< 1: rotation channel, 0: translation
  Eigen::MatrixXd values;               ///< n_channels × n_modes
  std::vector<double> frequency_hz;     ///< per mode
  std::vector<double> damping_ratio;    ///< per mode (viscous, fraction of critical; 0 for FE)
  std::vector<std::string> labels;      ///< per mode ("" when none)

  int n_points() const { return static_cast<int>(point_ids.size()); }
  int n_channels() const { return static_cast<int>(channel_point.size()); }
  int n_modes() const { return static_cast<int>(frequency_hz.size()); }

  int add_point(long id, const Vec3& x);
  void add_channel(int point, const Vec3& direction, bool rotation);
  /// Index of the point with id `id`, or −1.
  int find_point(long id) const;
  /// For each point, the channels of its three global translations X, Y, Z (−1 where missing):
  /// a point with all three is "complete" and can be sampled in any direction.
  std::vector<std::array<int, 3>> translation_channels() const;
  /// Throws InputError unless the sizes agree (names `source`).
  void check() const;
};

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

/// The FE mode shapes `modes` (reduced equations of `dofs`, one column per mode, frequencies
/// `frequency_hz`) at every node of `mesh`: six channels per node, UX UY UZ RX RY RZ in global
/// axes, u = T x (DofMap::expand); damping 0.
ModeShapeSet nodal_mode_shapes(const Mesh& mesh, const DofMap& dofs, const Eigen::MatrixXd& modes,
                               const std::vector<double>& frequency_hz,
                               const std::vector<std::string>& labels);

/// The inverse for a set with six channels at every node of `mesh` (matched by node id): the
/// reduced vectors x with x[e] = u(owner(e)) (DofMap::owner), for a local equation of a skew
/// support x[e] = a_kᵀ u (its axis, DofMap::direction, on the node's three DOFs of that kind),
/// one column per mode. Throws
/// InputError when a node or channel is missing.
Eigen::MatrixXd reduced_mode_shapes(const ModeShapeSet& shapes, const Mesh& mesh,
                                    const DofMap& dofs);

}  // namespace carbody
