#include <carbody/core/mode_quantities.hpp>
#include <iomanip>
#include <sstream>

namespace carbody {

const std::array<const char*, kNumShapeComponents>& shape_component_names() {
  static const std::array<const char*, kNumShapeComponents> names = {
      "vertical_bending", "lateral_bending", "torsion",   "longitudinal",
      "breathing",        "rhombic",         "equipment", "local"};
  return names;
}

std::string ModeLabel::text() const {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << label << " (" << fraction << ")";
  if (!secondary_label.empty())
    out << " + " << secondary_label << " (" << secondary_fraction << ")";
  return out.str();
}

}  // namespace carbody
