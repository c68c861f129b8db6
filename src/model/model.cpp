#include <carbody/model/model.hpp>

namespace carbody {

int Model::find_point_mass(const std::string& name) const {
  for (std::size_t i = 0; i < point_masses.size(); ++i) {
    if (point_masses[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

bool Model::is_free_free() const {
  for (const auto& support : supports) {
    for (bool f : support.fixed) {
      if (f && !support.nodes.empty()) return false;
    }
  }
  for (const auto& support : skew_supports) {
    for (bool f : support.fixed) {
      if (f && !support.nodes.empty()) return false;
    }
  }
  for (const auto& spring : springs) {
    if (spring.node_b == kGround && spring.stiffness.maxCoeff() > 0.0) return false;
  }
  return true;
}

}  // namespace carbody
