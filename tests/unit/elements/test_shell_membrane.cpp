// The membrane-only facets (elements/shell_membrane.hpp) against closed forms: the strain energy
// of every constant in-plane strain on a distorted quad and a triangle (membrane patch test), the
// in-plane pure bending of a slender cantilever strip of rectangles (Euler–Bernoulli, ν = 0: the
// centre-point shear leaves no parasitic shear), and which DOFs a membrane activates.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <carbody/core/error.hpp>
#include <carbody/elements/shell_membrane.hpp>
#include <carbody/elements/shell_section.hpp>

using namespace carbody;

namespace {

ShellSection membrane(double nu) {
  ShellSection s;
  s.material = {7.0e10, nu, 2700.0};
  s.thickness = 0.003;
  s.membrane_only = true;
  return s;
}

/// uᵀ K u for the nodal values of the in-plane field (a x + b y, c x + d y, 0).
template <int N>
double linear_field_energy(const ElementMatrices<N>& matrices, const std::array<Vec3, N>& xyz,
                           double a, double b, double c, double d) {
  Eigen::Matrix<double, 6 * N, 1> u = Eigen::Matrix<double, 6 * N, 1>::Zero();
  for (int i = 0; i < N; ++i) {
    u(6 * i) = a * xyz[i].x() + b * xyz[i].y();
    u(6 * i + 1) = c * xyz[i].x() + d * xyz[i].y();
  }
  return u.dot(matrices.K * u);
}

/// h A εᵀ C ε for the strains εxx = a, εyy = d, γxy = b + c (plane stress).
double constant_strain_energy(const ShellSection& s, double area, double a, double b, double c,
                              double d) {
  const double E = s.material.E, nu = s.material.nu;
  const double normal = E / (1 - nu * nu) * (a * a + 2 * nu * a * d + d * d);
  const double shear = E / (2 * (1 + nu)) * (b + c) * (b + c);
  return s.thickness * area * (normal + shear);
}

}  // namespace

TEST(ShellMembrane, EveryConstantStrainHasItsExactEnergyOnADistortedQuadAndATriangle) {
  const ShellSection s = membrane(0.3);
  const std::array<Vec3, 4> quad{
      {Vec3(0, 0, 0), Vec3(0.5, 0.05, 0), Vec3(0.62, 0.42, 0), Vec3(-0.04, 0.31, 0)}};
  double twice_area = 0.0;
  for (int i = 0; i < 4; ++i)
    twice_area += quad[i].x() * quad[(i + 1) % 4].y() - quad[(i + 1) % 4].x() * quad[i].y();
  const std::array<Vec3, 3> triangle{{Vec3(0, 0, 0), Vec3(0.6, 0.1, 0), Vec3(0.2, 0.45, 0)}};
  const double triangle_area = 0.5 * (0.6 * 0.45 - 0.2 * 0.1);
  const double cases[4][4] = {
      {1e-3, 0, 0, 0}, {0, 0, 0, 1e-3}, {0, 1e-3, 0, 0}, {2e-4, -3e-4, 5e-4, 7e-4}};
  for (const auto& e : cases) {
    const double quad_energy = constant_strain_energy(s, 0.5 * twice_area, e[0], e[1], e[2], e[3]);
    EXPECT_NEAR(linear_field_energy<4>(membrane_quad4(quad, s, MassScheme::Consistent), quad, e[0],
                                       e[1], e[2], e[3]),
                quad_energy, 1e-12 * quad_energy);
    const double tri_energy = constant_strain_energy(s, triangle_area, e[0], e[1], e[2], e[3]);
    EXPECT_NEAR(linear_field_energy<3>(membrane_tri3(triangle, s, MassScheme::Consistent), triangle,
                                       e[0], e[1], e[2], e[3]),
                tri_energy, 1e-12 * tri_energy);
  }
}

TEST(ShellMembrane, PureInPlaneBendingOfASlenderStripOfRectanglesIsEulerBernoulli) {
  // Cantilever strip L × b in the x–y plane, n × 1 rectangles of aspect 5, an end couple
  // M = F b (∓F along x at the two tip nodes), ν = 0: tip deflection M L²/(2 E I), I = h b³/12.
  // The fully integrated bilinear quad would carry parasitic shear and come out far too stiff.
  const ShellSection s = membrane(0.0);
  const double length = 2.0, depth = 0.1, force = 1000.0;
  const int n = 4;
  const int nodes = 2 * (n + 1);  // node 2k at (k L/n, 0), 2k + 1 at (k L/n, b)
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(2 * nodes, 2 * nodes);
  for (int k = 0; k < n; ++k) {
    const double x0 = k * length / n, x1 = (k + 1) * length / n;
    const std::array<Vec3, 4> xyz{
        {Vec3(x0, 0, 0), Vec3(x1, 0, 0), Vec3(x1, depth, 0), Vec3(x0, depth, 0)}};
    const std::array<int, 4> cell{{2 * k, 2 * k + 2, 2 * k + 3, 2 * k + 1}};
    const auto element = membrane_quad4(xyz, s, MassScheme::Consistent).K;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        K.block<2, 2>(2 * cell[a], 2 * cell[b]) += element.block<2, 2>(6 * a, 6 * b);
  }
  Eigen::VectorXd f = Eigen::VectorXd::Zero(2 * nodes);
  f(2 * (2 * n)) = force;       // tip bottom, x: the couple bends the strip towards +y
  f(2 * (2 * n + 1)) = -force;  // tip top, x
  // Held: both x at the root, y at the root's bottom node.
  const std::vector<int> held = {0, 1, 2};
  std::vector<int> free;
  for (int i = 0; i < 2 * nodes; ++i)
    if (std::find(held.begin(), held.end(), i) == held.end()) free.push_back(i);
  Eigen::MatrixXd K_ff(free.size(), free.size());
  Eigen::VectorXd f_f(free.size());
  for (std::size_t i = 0; i < free.size(); ++i) {
    f_f(i) = f(free[i]);
    for (std::size_t j = 0; j < free.size(); ++j) K_ff(i, j) = K(free[i], free[j]);
  }
  const Eigen::VectorXd u_f = K_ff.ldlt().solve(f_f);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(2 * nodes);
  for (std::size_t i = 0; i < free.size(); ++i) u(free[i]) = u_f(i);
  const double inertia = s.thickness * depth * depth * depth / 12.0;
  const double expected = force * depth * length * length / (2.0 * s.material.E * inertia);
  const double tip = 0.5 * (u(2 * (2 * n) + 1) + u(2 * (2 * n + 1) + 1));
  EXPECT_NEAR(tip, expected, 1e-9 * expected);
}

TEST(ShellMembrane, OnlyTranslationsCarryStiffnessOrMassAndTheNormalHasMassOnly) {
  const ShellSection s = membrane(0.3);
  const std::array<Vec3, 4> quad{
      {Vec3(0, 0, 0), Vec3(0.5, 0.05, 0), Vec3(0.62, 0.42, 0), Vec3(-0.04, 0.31, 0)}};
  for (MassScheme scheme : {MassScheme::Consistent, MassScheme::Lumped}) {
    const ElementMatrices<4> matrices = membrane_quad4(quad, s, scheme);
    for (int a = 0; a < 4; ++a) {
      EXPECT_GT(matrices.K(6 * a, 6 * a), 0.0);
      EXPECT_GT(matrices.K(6 * a + 1, 6 * a + 1), 0.0);
      EXPECT_EQ(matrices.K.row(6 * a + 2).norm(), 0.0);  // uz: no out-of-plane stiffness
      EXPECT_GT(matrices.M(6 * a + 2, 6 * a + 2), 0.0);  // … but mass
      for (int r = 3; r < 6; ++r) {
        EXPECT_EQ(matrices.K.row(6 * a + r).norm(), 0.0);
        EXPECT_EQ(matrices.M.row(6 * a + r).norm(), 0.0);
      }
    }
  }
  ShellSection offset = s;
  offset.offset = 0.001;
  EXPECT_THROW(membrane_quad4(quad, offset, MassScheme::Consistent), InputError);
}
