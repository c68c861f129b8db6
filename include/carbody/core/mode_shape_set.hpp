#pragma once
/// A set of real mode shapes sampled at points: the common form of an FE result (every node, six
/// DOFs) and of modal test data (sensors, one measured direction each). Plain data; the readers
/// (io/uff.hpp, io/test_modes_csv.hpp) and io/uff.hpp's nodal_mode_shapes fill it,
/// post/mode_correlation.hpp and post/mode_shape_set.hpp compare two of them.
///
/// Channel c measures the motion of point `channel_point[c]` along the unit vector
/// `channel_direction[c]` (global axes): a translation [m] or, with `channel_rotation[c]`, a
/// rotation [rad]. values(c, m) is mode m's value there (any scaling; FE sets from carbody are
/// mass-normalised, φᵀMφ = 1).
#include <array>
#include <carbody/core/types.hpp>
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

}  // namespace carbody
