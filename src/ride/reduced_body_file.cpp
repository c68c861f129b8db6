#include <carbody/core/error.hpp>
#include <carbody/core/json_file.hpp>
#include <carbody/ride/reduced_body_file.hpp>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

namespace carbody::ride {

namespace {

Eigen::MatrixXd square_matrix(const nlohmann::json& rows, int n, const std::string& where) {
  CARBODY_REQUIRE(rows.is_array() && static_cast<int>(rows.size()) == n,
                  where << " must have " << n << " rows");
  Eigen::MatrixXd matrix(n, n);
  for (int i = 0; i < n; ++i) {
    CARBODY_REQUIRE(rows[i].is_array() && static_cast<int>(rows[i].size()) == n,
                    where << " row " << i + 1 << " must have " << n << " entries");
    for (int j = 0; j < n; ++j) matrix(i, j) = rows[i][j].get<double>();
  }
  return matrix;
}

}  // namespace

ReducedBodyFile read_reduced_body_json(const std::string& path) {
  const nlohmann::json j =
      read_json_file(path, "reduced body (written by `carbody reduce MODEL --out DIR`)");
  ReducedBodyFile body;
  body.path = path;
  try {
    CARBODY_REQUIRE(
        j.value("format", "") == "carbody-reduced-body",
        path << ": format is '" << j.value("format", "") << "', expected carbody-reduced-body");
    const auto& units = j.at("units");
    CARBODY_REQUIRE(units.value("length", "") == "m" && units.value("mass", "") == "kg" &&
                        units.value("time", "") == "s",
                    path << ": units must be m, kg, s (SI)");
    body.floating_frame = j.value("floating_frame", true);
    const auto& rigid = j.at("rigid_body");
    body.mass = rigid.at("mass").get<double>();
    CARBODY_REQUIRE(body.mass > 0.0, path << ": rigid_body.mass must be > 0");
    for (int a = 0; a < 3; ++a)
      body.center_of_mass[a] = rigid.at("center_of_mass").at(a).get<double>();
    body.inertia_about_center = square_matrix(rigid.at("inertia_about_center_of_mass"), 3,
                                              path + ": rigid_body.inertia_about_center_of_mass");
    const auto& modes = j.at("modes");
    const int n = static_cast<int>(modes.size());
    for (const auto& mode : modes)
      body.frequency_hz.push_back(mode.at("frequency_hz").get<double>());
    body.generalized_mass = square_matrix(j.at("generalized_mass"), n, path + ": generalized_mass");
    body.generalized_stiffness =
        square_matrix(j.at("generalized_stiffness"), n, path + ": generalized_stiffness");
    body.modal_damping = square_matrix(j.at("modal_damping"), n, path + ": modal_damping");
    if (n > 0) {
      const Eigen::LLT<Eigen::MatrixXd> factor(
          0.5 * (body.generalized_mass + body.generalized_mass.transpose()));
      CARBODY_REQUIRE(factor.info() == Eigen::Success,
                      path << ": generalized_mass is not positive definite");
    }
    for (const auto& entry : j.at("nodes")) {
      ReducedBodyNode node;
      node.id = entry.at("id").get<long>();
      node.role = entry.value("role", "");
      for (int a = 0; a < 3; ++a) node.position[a] = entry.at("position").at(a).get<double>();
      const auto& shape = entry.at("shape");
      CARBODY_REQUIRE(static_cast<int>(shape.size()) == n, path << ": node " << node.id << " has "
                                                                << shape.size()
                                                                << " mode shapes, expected " << n);
      node.shape.resize(n, 6);
      for (int k = 0; k < n; ++k) {
        CARBODY_REQUIRE(shape[k].size() == 6, path << ": node " << node.id << " mode " << k + 1
                                                   << ": 6 components expected");
        for (int d = 0; d < 6; ++d) node.shape(k, d) = shape[k][d].get<double>();
      }
      body.nodes.push_back(std::move(node));
    }
  } catch (const nlohmann::json::exception& error) {
    CARBODY_REQUIRE(false, path << ": missing or malformed field: " << error.what());
  }
  CARBODY_REQUIRE(!body.nodes.empty(),
                  path << ": no exported nodes (give interface/output points to `carbody reduce`)");
  return body;
}

Eigen::VectorXd vertical_shape_at(const ReducedBodyFile& body, double x_fe, double max_distance,
                                  const std::string& what, double cluster) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& node : body.nodes)
    nearest = std::min(nearest, std::abs(node.position.x() - x_fe));
  CARBODY_REQUIRE(nearest <= max_distance,
                  body.path << ": no exported node within " << max_distance << " m of x = " << x_fe
                            << " m (" << what << "); nearest is " << nearest
                            << " m away: add an interface or output point there");
  Eigen::VectorXd values = Eigen::VectorXd::Zero(body.n_modes());
  int count = 0;
  for (const auto& node : body.nodes) {
    if (std::abs(node.position.x() - x_fe) > nearest + cluster) continue;
    values += node.shape.col(2);
    ++count;
  }
  return values / count;
}

}  // namespace carbody::ride
