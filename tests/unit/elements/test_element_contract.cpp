// The element contract, run on every kernel of the registry (assembly/element_blocks.hpp,
// RegisteredKernels): K and M symmetric and positive semi-definite, the rigid-body motions exact
// zero-energy modes (where the element is free), the number of zero-energy modes, invariance under
// a rigid rotation and translation of the element, and the mass sums Σ Rᵀ M R = m I₃ for every mass
// scheme. A kernel added to the registry without a ContractCase below does not compile.
#include <gtest/gtest.h>

#include <carbody/assembly/element_blocks.hpp>
#include <cmath>
#include <vector>

#include "element_checks.hpp"

using namespace carbody;
using carbody::testing::count_zero_eigenvalues;
using carbody::testing::nodal_rotation;
using carbody::testing::symmetric_eigenvalues;

namespace {

const IsotropicMaterial kSteel{2.1e11, 0.3, 7850.0};

/// One element to check: coordinates, properties, what the element must show.
template <class Kernel>
struct Sample {
  std::string name;
  std::array<Vec3, Kernel::kNodes> xyz;
  typename Kernel::Properties properties;
  int zero_energy_modes = 6;  ///< zero eigenvalues of K (rigid modes + released/absent DOFs)
  bool free_body = true;      ///< K annihilates the six rigid-body motions (not grounded)
  double mass = 0.0;          ///< total translational mass [kg], analytic
};

/// Per kernel: samples and how a rigid rotation Q acts on its properties. Undefined in general,
/// so every registered kernel needs its case here.
template <class Kernel>
struct ContractCase;

/// A fixed generic placement: the sample geometry is rotated and moved off the axes.
const Mat3& placement() {
  static const Mat3 Q =
      Eigen::AngleAxisd(0.4, Vec3(0.3, -1.0, 0.6).normalized()).toRotationMatrix();
  return Q;
}
const Vec3 kShift(0.7, -0.2, 1.3);

template <std::size_t N>
std::array<Vec3, N> placed(const std::array<Vec3, N>& local) {
  std::array<Vec3, N> x;
  for (std::size_t k = 0; k < N; ++k) x[k] = placement() * local[k] + kShift;
  return x;
}

/// The facets of the shell and membrane samples, in their plane: a convex quad and a triangle
/// with their areas (shoelace formula, ½|Σ (x_i y_{i+1} − x_{i+1} y_i)|, and ½|a × b|).
const std::array<Vec3, 4> kSampleQuad{
    {Vec3(0, 0, 0), Vec3(0.5, 0.05, 0), Vec3(0.55, 0.42, 0), Vec3(-0.04, 0.38, 0)}};
const double kSampleQuadArea =
    0.5 * ((0.0 * 0.05 - 0.5 * 0.0) + (0.5 * 0.42 - 0.55 * 0.05) + (0.55 * 0.38 - (-0.04) * 0.42) +
           ((-0.04) * 0.0 - 0.0 * 0.38));
const std::array<Vec3, 3> kSampleTriangle{{Vec3(0, 0, 0), Vec3(0.6, 0.1, 0), Vec3(0.2, 0.45, 0)}};
const double kSampleTriangleArea = 0.5 * (0.6 * 0.45 - 0.2 * 0.1);

ShellSection shell_section(double offset) {
  ShellSection s;
  s.material = kSteel;
  s.thickness = 0.004;
  s.offset = offset;
  return s;
}

template <>
struct ContractCase<ShellMitc4> {
  static std::vector<Sample<ShellMitc4>> samples() {
    const double mass = kSteel.rho * 0.004 * kSampleQuadArea;
    return {{"quad", placed(kSampleQuad), shell_section(0.0), 6, true, mass},
            {"offset quad", placed(kSampleQuad), shell_section(0.01), 6, true, mass}};
  }
  static ShellSection rotated(const ShellSection& s, const Mat3&) { return s; }
};

template <>
struct ContractCase<ShellTri3> {
  static std::vector<Sample<ShellTri3>> samples() {
    const double mass = kSteel.rho * 0.004 * kSampleTriangleArea;
    return {{"triangle", placed(kSampleTriangle), shell_section(0.0), 6, true, mass},
            {"offset triangle", placed(kSampleTriangle), shell_section(-0.006), 6, true, mass}};
  }
  static ShellSection rotated(const ShellSection& s, const Mat3&) { return s; }
};

ShellSection membrane_section() {
  ShellSection s = shell_section(0.0);
  s.membrane_only = true;
  return s;
}

template <>
struct ContractCase<MembraneQuad4> {
  static std::vector<Sample<MembraneQuad4>> samples() {
    // In-plane stiffness only: 8 in-plane DOFs − 3 rigid = rank 5, so 24 − 5 zero-energy modes.
    return {{"membrane quad", placed(kSampleQuad), membrane_section(), 19, true,
             kSteel.rho * 0.004 * kSampleQuadArea}};
  }
  static ShellSection rotated(const ShellSection& s, const Mat3&) { return s; }
};

template <>
struct ContractCase<MembraneTri3> {
  static std::vector<Sample<MembraneTri3>> samples() {
    // The constant-strain triangle: rank 3, so 18 − 3 zero-energy modes.
    return {{"membrane triangle", placed(kSampleTriangle), membrane_section(), 15, true,
             kSteel.rho * 0.004 * kSampleTriangleArea}};
  }
  static ShellSection rotated(const ShellSection& s, const Mat3&) { return s; }
};

template <>
struct ContractCase<Beam3d> {
  static std::vector<Sample<Beam3d>> samples() {
    BeamElementProperties beam;
    beam.section.material = kSteel;
    beam.section.area = 2e-3;
    beam.section.Iy = 3e-6;
    beam.section.Iz = 5e-6;
    beam.section.J = 4e-6;
    beam.section.shear_area_y = 1.2e-3;
    beam.section.nonstructural_mass = 3.0;
    beam.orientation = placement() * Vec3(0.2, 1.0, 0.1);
    const std::array<Vec3, 2> xyz = placed<2>({{Vec3(0, 0, 0), Vec3(1.2, 0, 0)}});
    const double line_density = kSteel.rho * 2e-3 + 3.0;
    // With end conditions: offsets move the ends (length between the offset ends), a pin flag on
    // rz at end B (CBAR PB = 6) adds one zero-energy mode.
    BeamElementProperties pinned = beam;
    pinned.ends.offsets = {{placement() * Vec3(0, 0.05, 0.02), placement() * Vec3(0, 0.05, 0.0)}};
    pinned.ends.releases = {{0, 1u << 5}};
    const double pinned_length =
        ((xyz[1] + pinned.ends.offsets[1]) - (xyz[0] + pinned.ends.offsets[0])).norm();
    return {{"beam", xyz, beam, 6, true, line_density * 1.2},
            {"offset pinned beam", xyz, pinned, 7, true, line_density * pinned_length}};
  }
  static BeamElementProperties rotated(BeamElementProperties p, const Mat3& Q) {
    p.orientation = Q * p.orientation;
    for (Vec3& offset : p.ends.offsets) offset = Q * offset;
    return p;
  }
};

template <>
struct ContractCase<Rod> {
  static std::vector<Sample<Rod>> samples() {
    RodSection rod;
    rod.material = kSteel;
    rod.area = 3e-4;
    rod.J = 2e-8;
    rod.nonstructural_mass = 1.5;
    RodSection truss = rod;  // T3D2: no torsion
    truss.J = 0.0;
    const std::array<Vec3, 2> xyz = placed<2>({{Vec3(0, 0, 0), Vec3(0.9, 0.3, -0.2)}});
    const double mass = (kSteel.rho * 3e-4 + 1.5) * (xyz[1] - xyz[0]).norm();
    // Only axial and torsion stiffness: 12 − 2 zero-energy modes (12 − 1 for the truss).
    return {{"rod", xyz, rod, 10, true, mass}, {"truss", xyz, truss, 11, true, mass}};
  }
  static RodSection rotated(const RodSection& s, const Mat3&) { return s; }
};

PointMass point_mass() {
  PointMass mass;
  mass.mass = 120.0;
  mass.inertia << 4.0, 0.3, -0.2, 0.3, 6.0, 0.1, -0.2, 0.1, 5.0;
  mass.offset = Vec3(0.1, -0.3, 0.25);
  return mass;
}

template <>
struct ContractCase<PointMassElement> {
  static std::vector<Sample<PointMassElement>> samples() {
    // No stiffness: all six DOFs are zero-energy.
    return {{"offset mass", {{kShift}}, point_mass(), 6, true, 120.0}};
  }
  static PointMass rotated(PointMass m, const Mat3& Q) {
    m.inertia = Q * m.inertia * Q.transpose();
    m.offset = Q * m.offset;
    return m;
  }
};

Spring spring(bool scalar) {
  Spring s;
  s.stiffness << 1e6, 2e6, 3e6, 4e4, 5e4, 6e4;
  s.axes = Eigen::AngleAxisd(0.3, Vec3(1, 1, 0).normalized()).toRotationMatrix().transpose();
  s.scalar = scalar;
  return s;
}

template <>
struct ContractCase<GroundedSpring6> {
  static std::vector<Sample<GroundedSpring6>> samples() {
    Spring partial = spring(false);
    partial.stiffness(4) = 0.0;  // no stiffness about its second rotation axis
    return {{"grounded spring", {{kShift}}, spring(false), 0, false, 0.0},
            {"grounded spring, one stiffness zero", {{kShift}}, partial, 1, false, 0.0}};
  }
  static Spring rotated(Spring s, const Mat3& Q) {
    s.axes = s.axes * Q.transpose();  // rows: the spring axes in global coordinates
    return s;
  }
};

template <>
struct ContractCase<Spring6> {
  static std::vector<Sample<Spring6>> samples() {
    const std::array<Vec3, 2> apart = placed<2>({{Vec3(0, 0, 0), Vec3(0.3, 0.1, 0)}});
    const std::array<Vec3, 2> coincident{{kShift, kShift}};
    // Midpoint spring: rigid-body invariant wherever its nodes are. A scalar spring (CELAS) is so
    // only between coincident nodes (model/model.hpp, Spring::scalar).
    return {{"midpoint spring", apart, spring(false), 6, true, 0.0},
            {"scalar spring, coincident nodes", coincident, spring(true), 6, true, 0.0}};
  }
  static Spring rotated(Spring s, const Mat3& Q) {
    s.axes = s.axes * Q.transpose();
    return s;
  }
};

/// The six rigid-body motions of the element's nodes (columns: translations x, y, z, rotations
/// about x, y, z through the origin).
template <int N>
Eigen::Matrix<double, 6 * N, 6> rigid_modes(const std::array<Vec3, N>& xyz) {
  Eigen::Matrix<double, 6 * N, 6> R;
  for (int k = 0; k < N; ++k) R.template middleRows<6>(6 * k) = rigid_offset_transform(xyz[k]);
  return R;
}

template <class List>
struct ToGtestTypes;
template <class... Kernels>
struct ToGtestTypes<KernelList<Kernels...>> {
  using type = ::testing::Types<Kernels...>;
};

template <class Kernel>
class ElementContract : public ::testing::Test {};

struct KernelName {
  template <class Kernel>
  static std::string GetName(int) {
    if constexpr (std::is_same_v<Kernel, ShellMitc4>) return "ShellMitc4";
    if constexpr (std::is_same_v<Kernel, ShellTri3>) return "ShellTri3";
    if constexpr (std::is_same_v<Kernel, Beam3d>) return "Beam3d";
    if constexpr (std::is_same_v<Kernel, PointMassElement>) return "PointMassElement";
    if constexpr (std::is_same_v<Kernel, GroundedSpring6>) return "GroundedSpring6";
    if constexpr (std::is_same_v<Kernel, Spring6>) return "Spring6";
    if constexpr (std::is_same_v<Kernel, Rod>) return "Rod";
    return "Kernel" + std::to_string(Kernel::kNodes);
  }
};

}  // namespace

using Kernels = ToGtestTypes<RegisteredKernels>::type;
TYPED_TEST_SUITE(ElementContract, Kernels, KernelName);

TYPED_TEST(ElementContract, DeclaresAConsistentCellAndDofLayout) {
  using Kernel = TypeParam;
  static_assert(is_element_kernel_v<Kernel>);
  EXPECT_EQ(Kernel::kDofsPerNode, kDofsPerNode);
  EXPECT_EQ(n_cell_nodes(Kernel::kCellType), Kernel::kNodes);
  const int expected_vtk = Kernel::kCellType == CellType::Point1  ? kVtkVertex
                           : Kernel::kCellType == CellType::Line2 ? kVtkLine
                           : Kernel::kCellType == CellType::Tri3  ? kVtkTriangle
                                                                  : kVtkQuad;
  EXPECT_EQ(Kernel::kVtkCellType, expected_vtk);
}

TYPED_TEST(ElementContract, SymmetricPositiveSemiDefinite) {
  using Kernel = TypeParam;
  for (const auto& sample : ContractCase<Kernel>::samples()) {
    for (MassScheme scheme : {MassScheme::Consistent, MassScheme::Lumped, MassScheme::Averaged,
                              MassScheme::LumpedTranslational}) {
      const auto e = compute_element<Kernel>(sample.xyz, sample.properties, scheme);
      for (const auto* A : {&e.K, &e.M}) {
        const double scale = std::max(A->cwiseAbs().maxCoeff(), 1e-300);
        EXPECT_LE((*A - A->transpose()).cwiseAbs().maxCoeff(), 1e-13 * scale) << sample.name;
        EXPECT_GE(symmetric_eigenvalues(*A).minCoeff(), -1e-10 * scale) << sample.name;
      }
    }
  }
}

TYPED_TEST(ElementContract, RigidBodyMotionsAreExactZeroEnergyModes) {
  using Kernel = TypeParam;
  for (const auto& sample : ContractCase<Kernel>::samples()) {
    const auto e = compute_element<Kernel>(sample.xyz, sample.properties, MassScheme::Consistent);
    if (e.K.isZero(0.0)) {
      EXPECT_EQ(sample.zero_energy_modes, 6 * Kernel::kNodes) << sample.name;
      continue;
    }
    EXPECT_EQ(count_zero_eigenvalues(e.K), sample.zero_energy_modes) << sample.name;
    if (!sample.free_body) continue;
    const auto R = rigid_modes<Kernel::kNodes>(sample.xyz);
    EXPECT_LE((e.K * R).norm(), 1e-10 * e.K.norm() * R.norm()) << sample.name;
  }
}

TYPED_TEST(ElementContract, InvariantUnderRigidRotationAndTranslation) {
  using Kernel = TypeParam;
  const Mat3 Q = Eigen::AngleAxisd(1.1, Vec3(-0.4, 0.8, 0.45).normalized()).toRotationMatrix();
  const Vec3 t(-2.0, 0.5, 3.0);
  const Eigen::MatrixXd T = nodal_rotation(Q, Kernel::kNodes);
  for (const auto& sample : ContractCase<Kernel>::samples()) {
    std::array<Vec3, Kernel::kNodes> moved;
    for (int k = 0; k < Kernel::kNodes; ++k) moved[k] = Q * sample.xyz[k] + t;
    const auto properties = ContractCase<Kernel>::rotated(sample.properties, Q);
    for (MassScheme scheme :
         {MassScheme::Consistent, MassScheme::Lumped, MassScheme::LumpedTranslational}) {
      const auto a = compute_element<Kernel>(sample.xyz, sample.properties, scheme);
      const auto b = compute_element<Kernel>(moved, properties, scheme);
      const Eigen::MatrixXd K = T * a.K * T.transpose(), M = T * a.M * T.transpose();
      EXPECT_LE((b.K - K).norm(), 1e-10 * std::max(a.K.norm(), 1e-300)) << sample.name;
      EXPECT_LE((b.M - M).norm(), 1e-10 * std::max(a.M.norm(), 1e-300)) << sample.name;
    }
  }
}

TYPED_TEST(ElementContract, MassSumsToTheElementMassInEveryScheme) {
  using Kernel = TypeParam;
  for (const auto& sample : ContractCase<Kernel>::samples()) {
    const auto R = rigid_modes<Kernel::kNodes>(sample.xyz);
    for (MassScheme scheme : {MassScheme::Consistent, MassScheme::Lumped, MassScheme::Averaged,
                              MassScheme::LumpedTranslational}) {
      const auto e = compute_element<Kernel>(sample.xyz, sample.properties, scheme);
      const Mat6 rigid = R.transpose() * e.M * R;
      const Mat3 translational = rigid.topLeftCorner<3, 3>();
      EXPECT_LE((translational - sample.mass * Mat3::Identity()).norm(),
                1e-12 * std::max(sample.mass, 1.0))
          << sample.name << ", scheme " << static_cast<int>(scheme);
    }
  }
}
