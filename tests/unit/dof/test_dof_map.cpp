// DofMap: supports removed, RBE2/RBE3 expressions, chains, conflicts, inactive DOFs.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <carbody/core/error.hpp>
#include <carbody/dof/dof_map.hpp>

using namespace carbody;

namespace {

Model three_nodes() {
  Model model;
  model.source = "test";
  model.mesh.add_node(1, Vec3(0, 0, 0));
  model.mesh.add_node(2, Vec3(1, 0, 0));
  model.mesh.add_node(3, Vec3(1, 2, 0));
  return model;
}

std::vector<char> all_active(const Model& model) {
  return std::vector<char>(6 * model.mesh.n_nodes(), 1);
}

double coefficient(const DofMap& dofs, int node, int dof, int equation) {
  double c = 0.0;
  const auto [begin, end] = dofs.terms(node, dof);
  for (const DofTerm* t = begin; t != end; ++t) c += t->equation == equation ? t->coefficient : 0.0;
  return c;
}

int equation_of(const DofMap& dofs, int node, int dof) {
  const auto [begin, end] = dofs.terms(node, dof);
  EXPECT_EQ(end - begin, 1);
  return begin->equation;
}

}  // namespace

TEST(DofMap, SupportsAreRemovedNotPutOnTheDiagonal) {
  Model model = three_nodes();
  Support s;
  s.nodes = {0};
  s.fixed = {{true, true, true, false, false, true}};
  model.supports.push_back(s);
  const DofMap dofs(model, all_active(model));
  EXPECT_EQ(dofs.n_equations(), 18 - 4);
  EXPECT_EQ(dofs.n_fixed(), 4);
  EXPECT_EQ(dofs.status(0, 0), DofStatus::Fixed);
  EXPECT_EQ(dofs.terms(0, 0).first, dofs.terms(0, 0).second);
  EXPECT_EQ(dofs.status(0, 3), DofStatus::Free);
}

TEST(DofMap, Rbe2SlaveFollowsMasterRigidly) {
  Model model = three_nodes();
  RigidLink link;
  link.type = RigidLinkType::Rbe2;
  link.name = "arm";
  link.master = 1;
  link.nodes = {2};  // offset r = (0, 2, 0)
  model.rigid_links.push_back(link);
  const DofMap dofs(model, all_active(model));
  EXPECT_EQ(dofs.n_equations(), 12);
  EXPECT_EQ(dofs.n_dependent(), 6);
  // u_s = u_m + θ × r, r = 2 ey: ux_s = ux_m − 2 θz_m, uz_s = uz_m + 2 θx_m.
  const int ux = equation_of(dofs, 1, 0), uz = equation_of(dofs, 1, 2);
  const int rx = equation_of(dofs, 1, 3), rz = equation_of(dofs, 1, 5);
  EXPECT_DOUBLE_EQ(coefficient(dofs, 2, 0, ux), 1.0);
  EXPECT_DOUBLE_EQ(coefficient(dofs, 2, 0, rz), -2.0);
  EXPECT_DOUBLE_EQ(coefficient(dofs, 2, 2, uz), 1.0);
  EXPECT_DOUBLE_EQ(coefficient(dofs, 2, 2, rx), 2.0);
  EXPECT_DOUBLE_EQ(coefficient(dofs, 2, 5, rz), 1.0);
}

TEST(DofMap, Rbe3ReferenceFollowsTheAverageAndRigidMotionExactly) {
  Model model;
  model.source = "test";
  // Four corners of a 2 × 1 rectangle and a reference node above the centre.
  const Vec3 corners[4] = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}};
  for (int i = 0; i < 4; ++i) model.mesh.add_node(i + 1, corners[i]);
  model.mesh.add_node(5, Vec3(1.0, 0.5, 0.7));
  RigidLink link;
  link.type = RigidLinkType::Rbe3;
  link.name = "pads";
  link.master = 4;
  link.nodes = {0, 1, 2, 3};
  model.rigid_links.push_back(link);
  std::vector<char> active(30, 1);
  const DofMap dofs(model, active);
  EXPECT_EQ(dofs.n_equations(), 24);
  // Pure translation of the corners: the reference translates the same, no rotation.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(24);
  for (int i = 0; i < 4; ++i) x(equation_of(dofs, i, 2)) = 1.0;
  Eigen::VectorXd u = dofs.expand(x);
  EXPECT_NEAR(u(6 * 4 + 2), 1.0, 1e-14);
  EXPECT_NEAR(u.segment<3>(6 * 4 + 3).norm(), 0.0, 1e-14);
  // A rigid rotation θ about x through the origin: corner translations θ × x_i; the reference must
  // reproduce θ and its own rigid translation θ × x_ref.
  const Vec3 theta(0.01, -0.02, 0.03);
  x.setZero();
  for (int i = 0; i < 4; ++i) {
    const Vec3 t = theta.cross(corners[i]);
    for (int d = 0; d < 3; ++d) x(equation_of(dofs, i, d)) = t(d);
  }
  u = dofs.expand(x);
  EXPECT_TRUE(u.segment<3>(6 * 4).isApprox(theta.cross(Vec3(1.0, 0.5, 0.7)), 1e-12));
  EXPECT_TRUE(u.segment<3>(6 * 4 + 3).isApprox(theta, 1e-12));
  // Averaging: one corner up by 1 moves the reference up by 1/4 (plus rotation terms).
  x.setZero();
  x(equation_of(dofs, 0, 2)) = 1.0;
  u = dofs.expand(x);
  EXPECT_NEAR(u(6 * 4 + 2), 0.25, 1e-14);  // the reference lies above the centroid
}

TEST(DofMap, ChainedLinksResolveAndCyclesAreRejected) {
  Model model = three_nodes();
  RigidLink a;
  a.name = "a";
  a.master = 0;
  a.nodes = {1};
  RigidLink b;
  b.name = "b";
  b.master = 1;
  b.nodes = {2};
  model.rigid_links = {a, b};
  const DofMap dofs(model, all_active(model));
  EXPECT_EQ(dofs.n_equations(), 6);
  // Node 3 at (1, 2, 0) follows node 1 at the origin: uy = uy0 + θz·1.
  const int rz = equation_of(dofs, 0, 5);
  EXPECT_DOUBLE_EQ(coefficient(dofs, 2, 1, rz), 1.0);
  EXPECT_DOUBLE_EQ(coefficient(dofs, 2, 0, rz), -2.0);

  RigidLink c;
  c.name = "c";
  c.master = 2;
  c.nodes = {0};
  model.rigid_links.push_back(c);
  EXPECT_THROW(DofMap(model, all_active(model)), InputError);
}

TEST(DofMap, ConflictsAreInputErrors) {
  Model model = three_nodes();
  RigidLink a;
  a.name = "a";
  a.master = 0;
  a.nodes = {1};
  model.rigid_links = {a, a};
  EXPECT_THROW(DofMap(model, all_active(model)), InputError);  // dependent twice
  model.rigid_links = {a};
  Support s;
  s.nodes = {1};
  s.fixed[0] = true;
  model.supports = {s};
  EXPECT_THROW(DofMap(model, all_active(model)), InputError);  // fixed and dependent
}

TEST(DofMap, InactiveDofsAreRemovedUnlessADependentNeedsThem) {
  Model model = three_nodes();
  std::vector<char> active(18, 0);
  for (int d = 0; d < 6; ++d) active[6 * 2 + d] = 1;  // only node 3 has elements
  RigidLink link;
  link.name = "arm";
  link.master = 1;
  link.nodes = {2};
  model.rigid_links.push_back(link);
  const DofMap dofs(model, active);
  EXPECT_EQ(dofs.n_equations(), 6);  // node 2 kept through the slave, node 1 inactive
  EXPECT_EQ(dofs.n_inactive(), 6);
  EXPECT_EQ(dofs.status(0, 0), DofStatus::Inactive);
}

namespace {

/// A rotation with no axis along a global axis (30° about (1, 2, 3)): rows = the local axes.
Mat3 skew_axes() {
  return Eigen::AngleAxisd(kPi / 6.0, Vec3(1, 2, 3).normalized()).toRotationMatrix().transpose();
}

SkewSupport skew_support(int node, const std::array<bool, 6>& fixed) {
  SkewSupport s;
  s.name = "roller";
  s.nodes = {node};
  s.axes = skew_axes();
  s.fixed = fixed;
  return s;
}

std::string input_error_message(const Model& model) {
  try {
    DofMap dofs(model, all_active(model));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(DofMap, SkewSupportNumbersTheFreeLocalComponentsAndExpandGivesTheLocalAxes) {
  Model model = three_nodes();
  // Node 2: local translation 1 and local rotations 2, 3 fixed (a roller in a skew frame).
  model.skew_supports.push_back(skew_support(1, {{true, false, false, false, true, true}}));
  const DofMap dofs(model, all_active(model));
  EXPECT_EQ(dofs.n_equations(), 18 - 3);
  EXPECT_EQ(dofs.n_fixed(), 3);
  EXPECT_EQ(dofs.n_local_equations(), 3);
  EXPECT_EQ(dofs.n_equations() + dofs.n_fixed() + dofs.n_dependent() + dofs.n_inactive(), 18);
  for (int d = 0; d < 6; ++d) EXPECT_EQ(dofs.status(1, d), DofStatus::Skew);
  // Node by node: node 1's six, then node 2's local u2', u3', r1' (equations 6, 7, 8), node 3's.
  const Mat3 axes = skew_axes();
  const int expected_component[3] = {1, 2, 3};
  for (int k = 0; k < 3; ++k) {
    const int e = 6 + k;
    EXPECT_TRUE(dofs.in_local_frame(e));
    EXPECT_EQ(dofs.owner(e).first, 1);
    EXPECT_EQ(dofs.owner(e).second, expected_component[k]);
    const int row = expected_component[k] % 3;
    EXPECT_TRUE(dofs.direction(e).isApprox(axes.row(row).transpose(), 1e-15));
    Eigen::VectorXd unit = Eigen::VectorXd::Zero(dofs.n_equations());
    unit(e) = 1.0;
    const Eigen::VectorXd u = dofs.expand(unit);
    const int part = expected_component[k] < 3 ? 0 : 3;
    EXPECT_TRUE(u.segment<3>(6 + part).isApprox(axes.row(row).transpose(), 1e-15));
    EXPECT_EQ(u.segment<3>(6 + 3 - part).norm(), 0.0);
    EXPECT_EQ(u.head<6>().norm() + u.tail<6>().norm(), 0.0);
  }
  EXPECT_STREQ(dofs.component_name(6), "u2'");
  EXPECT_STREQ(dofs.component_name(8), "r1'");
  EXPECT_FALSE(dofs.in_local_frame(0));
  EXPECT_STREQ(dofs.component_name(9), "ux");
  EXPECT_EQ(dofs.owner(9).first, 2);
  // The fixed local direction has no motion in any expanded vector: a_0ᵀ u = 0, a_1ᵀ θ = 0.
  const Eigen::VectorXd u = dofs.expand(Eigen::VectorXd::Ones(dofs.n_equations()));
  EXPECT_NEAR(axes.row(0).dot(u.segment<3>(6)), 0.0, 1e-15);
  EXPECT_NEAR(axes.row(1).dot(u.segment<3>(9)), 0.0, 1e-15);
  EXPECT_NEAR(axes.row(2).dot(u.segment<3>(9)), 0.0, 1e-15);
}

TEST(DofMap, SkewSupportFixingAllThreeOfAKindIsFixedAndAFreeKindStaysGlobal) {
  Model model = three_nodes();
  model.skew_supports.push_back(skew_support(0, {{true, true, true, false, false, false}}));
  const DofMap dofs(model, all_active(model));
  EXPECT_EQ(dofs.n_equations(), 15);
  EXPECT_EQ(dofs.n_fixed(), 3);
  EXPECT_EQ(dofs.n_local_equations(), 0);
  EXPECT_EQ(dofs.status(0, 0), DofStatus::Fixed);
  EXPECT_EQ(dofs.status(0, 3), DofStatus::Free);
}

TEST(DofMap, RigidLinkMasterInASkewFrameResolvesToTheLocalEquations) {
  Model model = three_nodes();
  model.skew_supports.push_back(skew_support(1, {{true, false, false, false, false, false}}));
  RigidLink link;
  link.name = "arm";
  link.master = 1;
  link.nodes = {2};  // r = (0, 2, 0)
  model.rigid_links.push_back(link);
  const DofMap dofs(model, all_active(model));
  EXPECT_EQ(dofs.n_equations(), 6 + 5);
  // Slave ux = master ux − 2 θz: the first local equation (u2') enters with a_1x.
  const Mat3 axes = skew_axes();
  const int e = 9;  // node 2's rx, ry, rz (global) are 6-8, then its u2'
  ASSERT_TRUE(dofs.in_local_frame(e));
  EXPECT_NEAR(coefficient(dofs, 2, 0, e), axes(1, 0), 1e-15);
  EXPECT_NEAR(coefficient(dofs, 2, 2, e), axes(1, 2), 1e-15);
  // The master's rotations are global (nothing fixed there): θz enters ux with −2.
  EXPECT_NEAR(coefficient(dofs, 2, 0, equation_of(dofs, 1, 5)), -2.0, 1e-15);
}

TEST(DofMap, SkewSupportConflictsAreInputErrorsNamingTheEntities) {
  Model model = three_nodes();
  model.skew_supports.push_back(skew_support(1, {{true, false, false, false, false, false}}));
  // A global support fixing ux, which the free local axes have parts along.
  Support s;
  s.name = "ground";
  s.nodes = {1};
  s.fixed[0] = true;
  model.supports = {s};
  std::string message = input_error_message(model);
  EXPECT_NE(message.find("'ground'"), std::string::npos) << message;
  EXPECT_NE(message.find("'roller'"), std::string::npos) << message;
  // Compatible: the global support fixes all three translations too.
  model.supports[0].fixed = {{true, true, true, false, false, false}};
  EXPECT_EQ(DofMap(model, all_active(model)).n_equations(), 15);
  // A global support along a local axis is that local component.
  model.skew_supports[0].axes = Mat3::Identity();
  model.supports[0].fixed = {{false, true, false, false, false, false}};
  EXPECT_EQ(DofMap(model, all_active(model)).n_equations(), 16);
  // A skew-supported slave.
  model.supports.clear();
  model.skew_supports[0].axes = skew_axes();
  RigidLink link;
  link.name = "arm";
  link.master = 0;
  link.nodes = {1};
  model.rigid_links = {link};
  message = input_error_message(model);
  EXPECT_NE(message.find("'arm'"), std::string::npos) << message;
  EXPECT_NE(message.find("'roller'"), std::string::npos) << message;
  // Two frames at one node.
  model.rigid_links.clear();
  model.skew_supports.push_back(skew_support(1, {{false, true, false, false, false, false}}));
  model.skew_supports[1].axes = Mat3::Identity();
  EXPECT_THROW(DofMap(model, all_active(model)), InputError);
}

TEST(DofMap, LocalEquationsWithoutStiffnessOrMassAreInactive) {
  Model model = three_nodes();
  model.skew_supports.push_back(skew_support(1, {{false, false, false, true, false, false}}));
  std::vector<char> active = all_active(model);
  for (int d = 3; d < 6; ++d) active[6 * 1 + d] = 0;  // node 2's rotations: no element
  const DofMap dofs(model, active);
  EXPECT_EQ(dofs.n_equations(), 15);
  EXPECT_EQ(dofs.n_inactive(), 2);
  EXPECT_EQ(dofs.n_fixed(), 1);
  EXPECT_EQ(dofs.n_local_equations(), 0);
}
