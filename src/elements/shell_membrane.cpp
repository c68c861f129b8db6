#include <carbody/core/error.hpp>
#include <carbody/elements/shell_drilling.hpp>
#include <carbody/elements/shell_membrane.hpp>
#include <cmath>

namespace carbody {
namespace {

/// In-plane stiffness (2N × 2N over u₀ v₀ u₁ v₁ …, facet frame) and the area-weighted shape
/// products of one facet, before the rotation to global axes.
template <int N>
struct FacetMembrane {
  Eigen::Matrix<double, 2 * N, 2 * N> K = Eigen::Matrix<double, 2 * N, 2 * N>::Zero();
  Eigen::Matrix<double, N, N> shape_gram = Eigen::Matrix<double, N, N>::Zero();  ///< ∫NᵀN dA
};

/// Strain rows [εxx; εyy; γxy] over (uᵢ, vᵢ) from the Cartesian corner-function derivatives.
template <int N>
Eigen::Matrix<double, 3, 2 * N> strain_rows(const shell::NodalVector<N>& dshape_dx,
                                            const shell::NodalVector<N>& dshape_dy) {
  Eigen::Matrix<double, 3, 2 * N> B = Eigen::Matrix<double, 3, 2 * N>::Zero();
  for (int i = 0; i < N; ++i) {
    B(0, 2 * i) = dshape_dx(i);
    B(1, 2 * i + 1) = dshape_dy(i);
    B(2, 2 * i) = dshape_dy(i);
    B(2, 2 * i + 1) = dshape_dx(i);
  }
  return B;
}

void require_membrane_section(const ShellSection& section, const char* kernel) {
  shell::require_valid_section(section, kernel);
  CARBODY_REQUIRE(section.offset == 0.0, kernel << ": a membrane-only shell has no offset (got "
                                                << section.offset
                                                << " m; an offset needs bending stiffness)");
}

/// Cartesian derivatives of the bilinear corner functions and det J at (ξ, η).
void quad_derivatives(const shell::BilinearPoint& point, shell::NodalVector<4>& dshape_dx,
                      shell::NodalVector<4>& dshape_dy, double& det_jacobian) {
  det_jacobian = point.jacobian.determinant();
  CARBODY_REQUIRE(det_jacobian > 0.0,
                  "membrane_quad4: non-positive Jacobian det J = "
                      << det_jacobian
                      << " m² at an integration point; usual cause: a non-convex (arrow-shaped) "
                         "or folded quadrilateral");
  const Eigen::Matrix2d inverse = point.jacobian.inverse();
  dshape_dx = inverse(0, 0) * point.dshape_dxi + inverse(0, 1) * point.dshape_deta;
  dshape_dy = inverse(1, 0) * point.dshape_dxi + inverse(1, 1) * point.dshape_deta;
}

/// K and M in global axes from the facet's in-plane stiffness and shape products (header): each
/// node's (u, v) = (e1 · U, e2 · U) of its global translation U; the mass acts on all three
/// translations.
template <int N>
ElementMatrices<N> membrane_to_global(const FacetMembrane<N>& facet,
                                      const shell::FacetGeometry<N>& geometry,
                                      const ShellSection& section, MassScheme mass) {
  Eigen::Matrix<double, 2, 3> in_plane;
  in_plane.row(0) = geometry.axes.row(0);
  in_plane.row(1) = geometry.axes.row(1);
  const double areal_density = section.material.rho * section.thickness;
  ElementMatrices<N> matrices;
  for (int a = 0; a < N; ++a) {
    for (int b = 0; b < N; ++b) {
      matrices.K.template block<3, 3>(6 * a, 6 * b) =
          in_plane.transpose() * facet.K.template block<2, 2>(2 * a, 2 * b) * in_plane;
      double m = 0.0;
      if (!is_lumped(mass))
        m = facet.shape_gram(a, b);
      else if (a == b)
        m = facet.shape_gram.row(a).sum();
      matrices.M.template block<3, 3>(6 * a, 6 * b) = areal_density * m * Mat3::Identity();
    }
  }
  return matrices;
}

}  // namespace

ElementMatrices<4> membrane_quad4(const std::array<Vec3, 4>& xyz, const ShellSection& section,
                                  MassScheme mass) {
  require_membrane_section(section, "membrane_quad4");
  const shell::FacetGeometry<4> geometry = shell::quad_facet(xyz);
  const Mat3 D = membrane_rigidity(section);
  const Eigen::Matrix2d D_normal = D.topLeftCorner<2, 2>();
  const double D_shear = D(2, 2);

  FacetMembrane<4> facet;
  shell::NodalVector<4> dshape_dx, dshape_dy;
  double det_jacobian = 0.0;
  const double gauss = 1.0 / std::sqrt(3.0);  // 2 × 2 Gauss–Legendre at (±g, ±g), unit weights
  for (int gp = 0; gp < 4; ++gp) {
    const shell::BilinearPoint point = shell::bilinear_point(
        shell::kQuadCornerXi[gp] * gauss, shell::kQuadCornerEta[gp] * gauss, geometry);
    quad_derivatives(point, dshape_dx, dshape_dy, det_jacobian);
    const Eigen::Matrix<double, 3, 8> B = strain_rows<4>(dshape_dx, dshape_dy);
    shell::add_btdb(facet.K, B.topRows<2>(), D_normal, det_jacobian);
    shell::add_btdb(facet.shape_gram, point.shape.transpose(), Eigen::Matrix<double, 1, 1>(1.0),
                    det_jacobian);
  }
  // In-plane shear at the centre, weight 4 det J(0, 0) = A (det J is linear in ξ and η).
  quad_derivatives(shell::bilinear_point(0.0, 0.0, geometry), dshape_dx, dshape_dy, det_jacobian);
  shell::add_btdb(facet.K, strain_rows<4>(dshape_dx, dshape_dy).bottomRows<1>(),
                  Eigen::Matrix<double, 1, 1>(D_shear), 4.0 * det_jacobian);
  return membrane_to_global<4>(facet, geometry, section, mass);
}

ElementMatrices<3> membrane_tri3(const std::array<Vec3, 3>& xyz, const ShellSection& section,
                                 MassScheme mass) {
  require_membrane_section(section, "membrane_tri3");
  const shell::FacetGeometry<3> geometry = shell::triangle_facet(xyz);
  const shell::TriangleGradients gradients = shell::triangle_gradients(geometry);
  FacetMembrane<3> facet;
  shell::add_btdb(facet.K, strain_rows<3>(gradients.dshape_dx, gradients.dshape_dy),
                  membrane_rigidity(section), gradients.area);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      facet.shape_gram(a, b) = gradients.area * (a == b ? 2.0 : 1.0) / 12.0;
  return membrane_to_global<3>(facet, geometry, section, mass);
}

}  // namespace carbody
