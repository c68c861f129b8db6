#include <array>
#include <carbody/core/error.hpp>
#include <carbody/elements/shell_drilling.hpp>
#include <carbody/elements/shell_tri3.hpp>
#include <cmath>

namespace carbody {
namespace {

using shell::PartRows;
constexpr int kNodes = 3;

using shell::TriangleGradients;

/// DKT: βx and βy at the 6 nodes (corners 0–2, midsides 3–5 of edges 0→1, 1→2, 2→0) as rows over
/// the 9 plate DOFs (see the header for the Kirchhoff constraints).
struct DktRotations {
  PartRows<6, kNodes> beta_x = PartRows<6, kNodes>::Zero();
  PartRows<6, kNodes> beta_y = PartRows<6, kNodes>::Zero();
};

DktRotations dkt_rotations(const shell::FacetGeometry<kNodes>& geometry) {
  DktRotations beta;
  for (int i = 0; i < kNodes; ++i) {
    beta.beta_x(i, 3 * i + shell::kPlateRotY) = 1.0;   // βx = θy
    beta.beta_y(i, 3 * i + shell::kPlateRotX) = -1.0;  // βy = −θx
  }
  for (int i = 0; i < kNodes; ++i) {
    const int j = (i + 1) % kNodes;
    const double edge_x = geometry.x[j] - geometry.x[i], edge_y = geometry.y[j] - geometry.y[i];
    const double length = std::hypot(edge_x, edge_y);
    const double tx = edge_x / length, ty = edge_y / length;  // tangent t; normal n = (ty, −tx)
    const double nx = ty, ny = -tx;
    const PartRows<1, kNodes> sum_x = beta.beta_x.row(i) + beta.beta_x.row(j);
    const PartRows<1, kNodes> sum_y = beta.beta_y.row(i) + beta.beta_y.row(j);
    PartRows<1, kNodes> beta_s = -0.25 * (tx * sum_x + ty * sum_y);
    beta_s(0, 3 * j + shell::kPlateW) -= 1.5 / length;
    beta_s(0, 3 * i + shell::kPlateW) += 1.5 / length;
    const PartRows<1, kNodes> beta_n = 0.5 * (nx * sum_x + ny * sum_y);
    beta.beta_x.row(3 + i) = tx * beta_s + nx * beta_n;
    beta.beta_y.row(3 + i) = ty * beta_s + ny * beta_n;
  }
  return beta;
}

}  // namespace

ElementMatrices<3> shell_tri3(const std::array<Vec3, 3>& xyz, const ShellSection& section,
                              MassScheme mass) {
  shell::require_valid_section(section, "shell_tri3");
  const shell::FacetGeometry<kNodes> geometry = shell::triangle_facet(xyz);
  const TriangleGradients grad = shell::triangle_gradients(geometry);
  const DktRotations beta = dkt_rotations(geometry);

  const Mat3 D_membrane = membrane_rigidity(section);
  const Mat3 D_bending = bending_rigidity(section);
  const double drilling_rigidity =
      shell::drilling_penalty_modulus(section.material) * section.thickness;

  // Allman field at area coordinates L: corner functions Lᵢ, edge functions 4 L_k L_{k+1}.
  const auto allman_at = [&](const Eigen::Vector3d& L) {
    Eigen::Vector3d dedge_dx, dedge_dy;
    for (int k = 0; k < kNodes; ++k) {
      const int m = (k + 1) % kNodes;
      dedge_dx(k) = 4.0 * (grad.dshape_dx(k) * L(m) + L(k) * grad.dshape_dx(m));
      dedge_dy(k) = 4.0 * (grad.dshape_dy(k) * L(m) + L(k) * grad.dshape_dy(m));
    }
    return shell::allman_point<kNodes>(L, grad.dshape_dx, grad.dshape_dy, dedge_dx, dedge_dy,
                                       geometry.x, geometry.y);
  };

  shell::PartMatrix<kNodes> K_membrane = shell::PartMatrix<kNodes>::Zero();
  shell::PartMatrix<kNodes> K_plate = shell::PartMatrix<kNodes>::Zero();
  Eigen::Matrix<double, kNodes, kNodes> shape_gram = Eigen::Matrix<double, kNodes, kNodes>::Zero();
  // Interior 3-point rule (2/3, 1/6, 1/6), weights A/3: exact for quadratics.
  for (int gp = 0; gp < 3; ++gp) {
    Eigen::Vector3d L = Eigen::Vector3d::Constant(1.0 / 6.0);
    L(gp) = 2.0 / 3.0;
    const double weight = grad.area / 3.0;

    shell::add_btdb(K_membrane, allman_at(L).strain, D_membrane, weight);

    // 6-node quadratic functions: corners Lᵢ(2Lᵢ − 1), midsides 4LᵢLⱼ; Cartesian derivatives.
    Eigen::Matrix<double, 6, 1> dP_dx, dP_dy;
    for (int i = 0; i < kNodes; ++i) {
      const int j = (i + 1) % kNodes;
      dP_dx(i) = (4.0 * L(i) - 1.0) * grad.dshape_dx(i);
      dP_dy(i) = (4.0 * L(i) - 1.0) * grad.dshape_dy(i);
      dP_dx(3 + i) = 4.0 * (grad.dshape_dx(i) * L(j) + L(i) * grad.dshape_dx(j));
      dP_dy(3 + i) = 4.0 * (grad.dshape_dy(i) * L(j) + L(i) * grad.dshape_dy(j));
    }
    PartRows<3, kNodes> B_bending;
    B_bending.row(0) = dP_dx.transpose() * beta.beta_x;  // βx,x
    B_bending.row(1) = dP_dy.transpose() * beta.beta_y;  // βy,y
    B_bending.row(2) = dP_dy.transpose() * beta.beta_x + dP_dx.transpose() * beta.beta_y;
    shell::add_btdb(K_plate, B_bending, D_bending, weight);

    shell::add_btdb(shape_gram, L.transpose(), Eigen::Matrix<double, 1, 1>(1.0),
                    weight);  // ∫NᵀN dA
  }

  // ∫ N_Mᵀ N_M dA of the kinetic-energy deflection (shell_drilling.hpp), quartic in L: 6-point
  // degree-4 rule (Dunavant 1985, IJNME 21:1129–1148, table of n = 4), weights × A.
  shell::PartMatrix<kNodes> deflection_gram = shell::PartMatrix<kNodes>::Zero();
  if (mass == MassScheme::Consistent) {
    constexpr double kAbscissa[2] = {0.445948490915965, 0.091576213509771};
    constexpr double kWeight[2] = {0.223381589678011, 0.109951743655322};
    for (int orbit = 0; orbit < 2; ++orbit)
      for (int corner = 0; corner < kNodes; ++corner) {
        Eigen::Vector3d L = Eigen::Vector3d::Constant(kAbscissa[orbit]);
        L(corner) = 1.0 - 2.0 * kAbscissa[orbit];
        Eigen::Vector3d edge;
        for (int k = 0; k < kNodes; ++k) edge(k) = 4.0 * L(k) * L((k + 1) % kNodes);
        shell::add_btdb(deflection_gram,
                        shell::kinetic_deflection_row<kNodes>(L, edge, geometry.x, geometry.y),
                        Eigen::Matrix<double, 1, 1>(1.0), kWeight[orbit] * grad.area);
      }
  }

  // Drilling penalty Π_d = ½ γh ∫(θz − ω)² dA, one point at the centroid.
  shell::add_btdb(K_membrane, allman_at(Eigen::Vector3d::Constant(1.0 / 3.0)).drill,
                  Eigen::Matrix<double, 1, 1>(drilling_rigidity), grad.area);

  return shell::facet_to_global<kNodes>(
      shell::combine_membrane_plate<kNodes>(K_membrane, K_plate),
      shell::facet_mass<kNodes>(shape_gram, deflection_gram, section, mass), geometry, section,
      mass);
}

}  // namespace carbody
