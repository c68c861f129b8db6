#include <carbody/core/error.hpp>
#include <carbody/post/mode_shape_set.hpp>
#include <cmath>
#include <limits>

namespace carbody {

ChannelMatch match_channels(const ModeShapeSet& sensors, const ModeShapeSet& full, double tolerance,
                            const std::vector<int>& allowed_f_points) {
  const std::vector<std::array<int, 3>> axes = full.translation_channels();
  std::vector<char> allowed(full.n_points(), allowed_f_points.empty() ? 1 : 0);
  for (int p : allowed_f_points) allowed[p] = 1;
  for (int p = 0; p < full.n_points(); ++p) {
    if (axes[p][0] < 0 || axes[p][1] < 0 || axes[p][2] < 0) allowed[p] = 0;
  }
  // Each sensor point to its F point (−1: none within the tolerance).
  std::vector<int> partner(sensors.n_points(), -1);
  ChannelMatch match;
  for (int s = 0; s < sensors.n_points(); ++s) {
    const Vec3& x = sensors.point_coordinates[s];
    int best = -1;
    double best_distance = std::numeric_limits<double>::infinity();
    if (!x.allFinite()) {
      const int p = full.find_point(sensors.point_ids[s]);
      if (p >= 0 && allowed[p]) best = p, best_distance = 0.0;
    } else {
      for (int p = 0; p < full.n_points(); ++p) {
        if (!allowed[p]) continue;
        const double d = (full.point_coordinates[p] - x).norm();
        if (d < best_distance) best_distance = d, best = p;
      }
    }
    if (best >= 0 && best_distance <= tolerance) {
      partner[s] = best;
      match.max_distance = std::max(match.max_distance, best_distance);
    }
  }
  std::vector<char> point_used(sensors.n_points(), 0);
  for (int c = 0; c < sensors.n_channels(); ++c) {
    if (sensors.channel_rotation[c]) continue;
    point_used[sensors.channel_point[c]] = 1;
    if (partner[sensors.channel_point[c]] >= 0) match.s_channels.push_back(c);
  }
  for (int s = 0; s < sensors.n_points(); ++s) {
    if (!point_used[s]) continue;
    (partner[s] >= 0 ? match.n_points_matched : match.n_points_unmatched)++;
  }
  const int n = static_cast<int>(match.s_channels.size());
  match.f_values.resize(n, full.n_modes());
  match.s_values.resize(n, sensors.n_modes());
  for (int k = 0; k < n; ++k) {
    const int c = match.s_channels[k];
    const std::array<int, 3>& xyz = axes[partner[sensors.channel_point[c]]];
    const Vec3& d = sensors.channel_direction[c];
    match.f_values.row(k) = d.x() * full.values.row(xyz[0]) + d.y() * full.values.row(xyz[1]) +
                            d.z() * full.values.row(xyz[2]);
    match.s_values.row(k) = sensors.values.row(c);
  }
  return match;
}

}  // namespace carbody

namespace carbody {

Eigen::MatrixXd reduced_mode_shapes(const ModeShapeSet& shapes, const Mesh& mesh,
                                    const DofMap& dofs) {
  // Channel of each (mesh node, DOF).
  std::vector<int> channel(static_cast<std::size_t>(kDofsPerNode) * mesh.n_nodes(), -1);
  for (int c = 0; c < shapes.n_channels(); ++c) {
    const int node = mesh.find_node(shapes.point_ids[shapes.channel_point[c]]);
    if (node < 0) continue;
    for (int axis = 0; axis < 3; ++axis) {
      if (shapes.channel_direction[c](axis) > 1.0 - 1e-12)
        channel[kDofsPerNode * node + axis + (shapes.channel_rotation[c] ? 3 : 0)] = c;
    }
  }
  Eigen::MatrixXd reduced(dofs.n_equations(), shapes.n_modes());
  for (int e = 0; e < dofs.n_equations(); ++e) {
    const auto [node, dof] = dofs.owner(e);
    // x[e] = a · (values of the node's three DOFs of that kind), a the equation's axis.
    const Vec3 axis = dofs.direction(e);
    reduced.row(e).setZero();
    for (int i = 0; i < 3; ++i) {
      if (axis(i) == 0.0) continue;
      const int global = (dof < 3 ? 0 : 3) + i;
      const int c = channel[kDofsPerNode * node + global];
      CARBODY_REQUIRE(c >= 0, shapes.source << ": no " << kDofNames[global] << " value at node "
                                            << mesh.node_id(node));
      reduced.row(e) += axis(i) * shapes.values.row(c);
    }
  }
  return reduced;
}

}  // namespace carbody
