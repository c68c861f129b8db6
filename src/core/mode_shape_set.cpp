#include <carbody/core/error.hpp>
#include <carbody/core/mode_shape_set.hpp>

namespace carbody {

int ModeShapeSet::add_point(long id, const Vec3& x) {
  point_ids.push_back(id);
  point_coordinates.push_back(x);
  return n_points() - 1;
}

void ModeShapeSet::add_channel(int point, const Vec3& direction, bool rotation) {
  channel_point.push_back(point);
  channel_direction.push_back(direction.normalized());
  channel_rotation.push_back(rotation ? 1 : 0);
}

int ModeShapeSet::find_point(long id) const {
  for (int p = 0; p < n_points(); ++p) {
    if (point_ids[p] == id) return p;
  }
  return -1;
}

std::vector<std::array<int, 3>> ModeShapeSet::translation_channels() const {
  std::vector<std::array<int, 3>> channels(n_points(), {{-1, -1, -1}});
  for (int c = 0; c < n_channels(); ++c) {
    if (channel_rotation[c]) continue;
    for (int axis = 0; axis < 3; ++axis) {
      if (channel_direction[c](axis) > 1.0 - 1e-12) channels[channel_point[c]][axis] = c;
    }
  }
  return channels;
}

void ModeShapeSet::check() const {
  CARBODY_REQUIRE(point_coordinates.size() == point_ids.size() &&
                      channel_direction.size() == channel_point.size() &&
                      channel_rotation.size() == channel_point.size() &&
                      values.rows() == n_channels() && values.cols() == n_modes() &&
                      static_cast<int>(damping_ratio.size()) == n_modes() &&
                      static_cast<int>(labels.size()) == n_modes(),
                  source << ": inconsistent mode-shape data (" << n_points() << " points, "
                         << n_channels() << " channels, " << n_modes() << " modes, values "
                         << values.rows() << " × " << values.cols() << ")");
}

}  // namespace carbody
