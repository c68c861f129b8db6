// The shell obstacle course as static unit tests: MacNeal & Harder (1985, Finite Elem. Anal. Des.
// 1:3–20) straight, curved and twisted cantilevers; Scordelis–Lo roof, pinched cylinder with rigid
// diaphragms and pinched hemisphere with an 18° hole (Belytschko, Stolarski, Liu, Carpenter & Ong
// 1985, CMAME 51:221–258; reference values as in MacNeal & Harder 1985). Meshes, loads and
// supports follow the original definitions (symmetry models for the three shells). Each test
// prints the convergence table (elements per side) that validation/README.md reproduces.
#include <gtest/gtest.h>

#include <carbody/elements/shell_mitc4.hpp>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "shell_static.hpp"

namespace carbody {
namespace {

using testing::assemble;
using testing::ShellMesh;
using testing::solve_static;

constexpr double kPi = 3.14159265358979323846;
enum Dof : int { kUx = 0, kUy = 1, kUz = 2, kRx = 3, kRy = 4, kRz = 5 };

/// Structured (nx + 1) × (ny + 1) node grid x(i/nx, j/ny) with nx × ny quads (CCW in (s, t)).
ShellMesh mapped_mesh(int nx, int ny, const std::function<Vec3(double, double)>& position,
                      const ShellSection& section) {
  ShellMesh mesh;
  mesh.section = section;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i)
      mesh.nodes.push_back(position(static_cast<double>(i) / nx, static_cast<double>(j) / ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i;
      mesh.quads.push_back({a, a + 1, a + nx + 2, a + nx + 1});
    }
  return mesh;
}

int grid_node(int nx, int i, int j) { return j * (nx + 1) + i; }

void fix(std::map<int, double>& prescribed, int node, std::initializer_list<int> dofs) {
  for (int dof : dofs) prescribed[6 * node + dof] = 0.0;
}

/// Consistent nodal loads of a uniform surface traction q (force per area, global axes) on the
/// quads: each node of a flat facet gets q ∫Nᵢ dA, ∫Nᵢ dA by 2×2 Gauss on the bilinear facet.
void add_surface_load(const ShellMesh& mesh, const Vec3& traction, Eigen::VectorXd& f) {
  const double g = 1.0 / std::sqrt(3.0);
  const double xi_node[4] = {-1, 1, 1, -1}, eta_node[4] = {-1, -1, 1, 1};
  for (const auto& quad : mesh.quads)
    for (int gp = 0; gp < 4; ++gp) {
      const double xi = g * xi_node[gp], eta = g * eta_node[gp];
      Vec3 dx_dxi = Vec3::Zero(), dx_deta = Vec3::Zero();
      double shape[4];
      for (int a = 0; a < 4; ++a) {
        shape[a] = 0.25 * (1 + xi_node[a] * xi) * (1 + eta_node[a] * eta);
        dx_dxi += 0.25 * xi_node[a] * (1 + eta_node[a] * eta) * mesh.nodes[quad[a]];
        dx_deta += 0.25 * eta_node[a] * (1 + xi_node[a] * xi) * mesh.nodes[quad[a]];
      }
      const double area_weight = dx_dxi.cross(dx_deta).norm();
      for (int a = 0; a < 4; ++a) f.segment<3>(6 * quad[a]) += shape[a] * area_weight * traction;
    }
}

/// Normalised result u / u_ref, printed as a table row.
double report(const char* problem, int n, double value, double reference) {
  std::cout << "[ obstacle ] " << problem << ", " << n << " per side: " << value << " ("
            << value / reference << " of " << reference << ")\n";
  return value / reference;
}

// ---- Scordelis–Lo roof ----------------------------------------------------------------------
// Cylindrical roof R = 25, L = 50, 80° arc, t = 0.25, E = 4.32e8, ν = 0, self-weight 90 per unit
// area, rigid diaphragms at the curved ends (u_y = u_z = 0), free straight edges. Quarter model:
// x ∈ [0, 25] (x = 0 mid-span symmetry), φ ∈ [0, 40°] (φ = 0 crown symmetry). Reference: vertical
// deflection at the mid-span of the free edge 0.3024 (MacNeal & Harder 1985, table 10; Belytschko
// et al. 1985 use 0.3086 from deep-shell theory).
double scordelis_lo(int n) {
  const double R = 25.0, half_length = 25.0, half_angle = 40.0 * kPi / 180.0;
  const ShellSection section{{4.32e8, 0.0, 1.0}, 0.25, 0.0};
  const ShellMesh mesh = mapped_mesh(
      n, n,
      [&](double s, double t) {
        const double phi = half_angle * t;
        return Vec3(half_length * s, R * std::sin(phi), R * std::cos(phi));
      },
      section);
  const Eigen::SparseMatrix<double> K = assemble(mesh);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(K.rows());
  add_surface_load(mesh, Vec3(0.0, 0.0, -90.0), f);
  std::map<int, double> prescribed;
  for (int k = 0; k <= n; ++k) {
    fix(prescribed, grid_node(n, n, k), {kUy, kUz});       // diaphragm x = 25
    fix(prescribed, grid_node(n, 0, k), {kUx, kRy, kRz});  // symmetry x = 0
    fix(prescribed, grid_node(n, k, 0), {kUy, kRx, kRz});  // symmetry y = 0 (crown)
  }
  const Eigen::VectorXd u = solve_static(K, prescribed, f);
  return -u(6 * grid_node(n, 0, n) + kUz);
}

TEST(ShellObstacleCourse, ScordelisLoRoof) {
  for (int n : {4, 8, 16, 32}) {
    const double ratio = report("Scordelis-Lo roof", n, scordelis_lo(n), 0.3024);
    if (n >= 16) {
      EXPECT_NEAR(ratio, 1.0, 0.02) << n << " per side";
    }
  }
}

// ---- pinched cylinder with rigid diaphragms ---------------------------------------------------
// R = 300, L = 600, t = 3, E = 3e6, ν = 0.3, two opposite radial point loads P = 1 at mid-length,
// rigid diaphragms at the ends (u_y = u_z = 0). Octant model x ∈ [0, 300], φ ∈ [0, 90°] with the
// load P/4 at (0, 0, R). Reference: radial deflection under the load 1.8248e-5 (Belytschko et
// al. 1985; MacNeal & Harder 1985).
double pinched_cylinder(int n) {
  const double R = 300.0, half_length = 300.0;
  const ShellSection section{{3.0e6, 0.3, 1.0}, 3.0, 0.0};
  const ShellMesh mesh = mapped_mesh(
      n, n,
      [&](double s, double t) {
        const double phi = 0.5 * kPi * t;
        return Vec3(half_length * s, R * std::sin(phi), R * std::cos(phi));
      },
      section);
  const Eigen::SparseMatrix<double> K = assemble(mesh);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(K.rows());
  f(6 * grid_node(n, 0, 0) + kUz) = -0.25;
  std::map<int, double> prescribed;
  for (int k = 0; k <= n; ++k) {
    fix(prescribed, grid_node(n, n, k), {kUy, kUz});       // diaphragm x = L/2
    fix(prescribed, grid_node(n, 0, k), {kUx, kRy, kRz});  // symmetry x = 0
    fix(prescribed, grid_node(n, k, 0), {kUy, kRx, kRz});  // symmetry y = 0
    fix(prescribed, grid_node(n, k, n), {kUz, kRx, kRy});  // symmetry z = 0
  }
  const Eigen::VectorXd u = solve_static(K, prescribed, f);
  return -u(6 * grid_node(n, 0, 0) + kUz);
}

TEST(ShellObstacleCourse, PinchedCylinderWithRigidDiaphragms) {
  for (int n : {4, 8, 16, 32}) {
    // The point load makes this the slowest case of the course for four-node elements: 8 per
    // side reach 0.95, 16 per side 1.021 and 32 per side 1.018 (the discretised model settles
    // 1.5 % above the thin-shell reference; plain MITC4: 0.74, 0.93, 0.99), so 2.5 % at 16 and 32.
    // The excess is the Reissner–Mindlin shear deflection under the point load (it scales with
    // 1/κGh; with κGh × 100 the same meshes reach 1.0004 at 128 per side, validation/README.md).
    const double ratio = report("pinched cylinder", n, pinched_cylinder(n), 1.8248e-5);
    if (n == 16 || n == 32) {
      EXPECT_NEAR(ratio, 1.0, 0.025);
    }
  }
}

// ---- pinched hemisphere with an 18° hole -------------------------------------------------------
// R = 10, t = 0.04, E = 6.825e7, ν = 0.3, hole of 18° at the pole, free edges; two inward and two
// outward radial loads F = 2 at the equator, 90° apart. Quarter model (longitude 0 … 90°, latitude
// 0 … 72°) with symmetry on x = 0 and y = 0, F/2 at each loaded node and u_z fixed at one node.
// Reference: displacement in the load direction 0.094 (MacNeal & Harder 1985; Belytschko et al.
// 1985 quote 0.093).
double pinched_hemisphere(int n) {
  const double R = 10.0, top = 72.0 * kPi / 180.0;
  const ShellSection section{{6.825e7, 0.3, 1.0}, 0.04, 0.0};
  const ShellMesh mesh = mapped_mesh(
      n, n,
      [&](double s, double t) {
        const double longitude = 0.5 * kPi * s, latitude = top * t;
        return Vec3(R * std::cos(latitude) * std::cos(longitude),
                    R * std::cos(latitude) * std::sin(longitude), R * std::sin(latitude));
      },
      section);
  const Eigen::SparseMatrix<double> K = assemble(mesh);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(K.rows());
  f(6 * grid_node(n, 0, 0) + kUx) = 1.0;   // outward at (R, 0, 0)
  f(6 * grid_node(n, n, 0) + kUy) = -1.0;  // inward at (0, R, 0)
  std::map<int, double> prescribed;
  for (int k = 0; k <= n; ++k) {
    fix(prescribed, grid_node(n, 0, k), {kUy, kRx, kRz});  // symmetry y = 0
    fix(prescribed, grid_node(n, n, k), {kUx, kRy, kRz});  // symmetry x = 0
  }
  fix(prescribed, grid_node(n, 0, n), {kUz});  // the rigid translation along z
  const Eigen::VectorXd u = solve_static(K, prescribed, f);
  return u(6 * grid_node(n, 0, 0) + kUx);
}

TEST(ShellObstacleCourse, PinchedHemisphereWith18DegreeHole) {
  for (int n : {4, 8, 16, 32}) {
    const double ratio = report("pinched hemisphere", n, pinched_hemisphere(n), 0.094);
    if (n >= 16) {
      EXPECT_NEAR(ratio, 1.0, 0.02) << n << " per side";
    }
  }
}

// ---- MacNeal & Harder cantilevers ------------------------------------------------------------
/// Tip displacement along `direction` of a cantilever mesh under a unit total tip force along
/// `direction`, shared equally by the tip nodes; root nodes clamped.
double cantilever_tip(const ShellMesh& mesh, const std::vector<int>& root,
                      const std::vector<int>& tip, const Vec3& direction) {
  const Eigen::SparseMatrix<double> K = assemble(mesh);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(K.rows());
  for (int node : tip) f.segment<3>(6 * node) += direction / tip.size();
  std::map<int, double> prescribed;
  for (int node : root) fix(prescribed, node, {kUx, kUy, kUz, kRx, kRy, kRz});
  const Eigen::VectorXd u = solve_static(K, prescribed, f);
  double mean = 0.0;
  for (int node : tip) mean += direction.dot(u.segment<3>(6 * node)) / tip.size();
  return mean;
}

std::vector<int> grid_column(int nx, int ny, int i) {
  std::vector<int> nodes;
  for (int j = 0; j <= ny; ++j) nodes.push_back(grid_node(nx, i, j));
  return nodes;
}

/// Solves the cantilever (nx × ny grid clamped at column 0, unit load at column nx along
/// `direction`), prints the ratio to `reference` and expects it within `tolerance` of 1.
void expect_cantilever(const std::string& name, const ShellMesh& mesh, int nx, int ny,
                       const Vec3& direction, double reference, double tolerance) {
  const double tip =
      cantilever_tip(mesh, grid_column(nx, ny, 0), grid_column(nx, ny, nx), direction);
  EXPECT_NEAR(report(name.c_str(), nx, tip, reference), 1.0, tolerance) << name;
}

// Straight cantilever L = 6, b = 0.2, t = 0.1, E = 1e7, ν = 0.3, 6 × 1 elements: rectangular,
// trapezoidal (interior edges alternately ±45°) and parallelogram (all interior edges 45°).
// References (MacNeal & Harder 1985, table 3): extension 3.0e-5, in-plane shear 0.1081,
// out-of-plane shear 0.4321. Tolerances = what the element achieves with one element across the
// depth (the Allman membrane: in-plane shear 0.90 rectangular, 0.81 trapezoidal, 0.87
// parallelogram).
TEST(ShellObstacleCourse, MacNealHarderStraightCantilever) {
  const ShellSection section{{1.0e7, 0.3, 1.0}, 0.1, 0.0};
  const double length = 6.0, width = 0.2;
  const char* shape_name[3] = {"rectangular", "trapezoidal", "parallelogram"};
  for (int shape = 0; shape < 3; ++shape) {
    ShellMesh mesh = mapped_mesh(
        6, 1,
        [&](double s, double t) {
          const int column = static_cast<int>(std::lround(6 * s));
          double skew = 0.0;  // x offset of the top node relative to the bottom one
          if (column > 0 && column < 6)
            skew = shape == 1 ? (column % 2 == 0 ? width : -width) : (shape == 2 ? width : 0.0);
          return Vec3(length * s + (t - 0.5) * skew, width * t, 0.0);
        },
        section);
    const struct {
      const char* name;
      Vec3 direction;
      double reference;
      double tolerance;
    } cases[3] = {{"extension", Vec3::UnitX(), 3.0e-5, 0.01},
                  {"in-plane shear", Vec3::UnitY(), 0.1081, 0.21},
                  {"out-of-plane shear", Vec3::UnitZ(), 0.4321, 0.05}};
    for (const auto& load : cases) {
      expect_cantilever(std::string("straight cantilever, ") + shape_name[shape] + ", " + load.name,
                        mesh, 6, 1, load.direction, load.reference, load.tolerance);
    }
  }
}

// Curved cantilever: 90° arc, inner radius 4.12, outer 4.32, t = 0.1, E = 1e7, ν = 0.25, 6 × 1
// elements, clamped at one end, unit tip load in-plane (radial at the tip, the shear direction)
// and out-of-plane. References (MacNeal & Harder 1985, table 5): 0.08734 and 0.5022 (curved-beam
// check: radial tip load on a quarter ring, δ ≈ (π/4) P R³/(EI) = 0.0885 at R = 4.22).
TEST(ShellObstacleCourse, MacNealHarderCurvedCantilever) {
  const ShellSection section{{1.0e7, 0.25, 1.0}, 0.1, 0.0};
  const ShellMesh mesh = mapped_mesh(
      6, 1,
      [&](double s, double t) {
        const double angle = 0.5 * kPi * s, radius = 4.12 + 0.2 * t;
        return Vec3(radius * std::cos(angle), radius * std::sin(angle), 0.0);
      },
      section);
  // At the tip (angle 90°, x = 0) the radial direction is y. Tolerance = what the element achieves
  // (0.94 in-plane; 0.90 out-of-plane, where the DKMQ edge conditions on the long edges of this
  // b/h = 2 strip stiffen the torsion: plain MITC4 gave 0.94).
  expect_cantilever("curved cantilever, in-plane", mesh, 6, 1, Vec3::UnitY(), 0.08734, 0.07);
  expect_cantilever("curved cantilever, out-of-plane", mesh, 6, 1, Vec3::UnitZ(), 0.5022, 0.11);
}

// Twisted cantilever: L = 12, b = 1.1, t = 0.32, twisted 90° from root to tip, E = 29e6, ν = 0.22,
// 12 × 2 elements, unit tip load along the root's plate normal (z) and along the root's width (y).
// References (MacNeal & Harder 1985, table 6): 0.005424 (z) and 0.001754 (y).
TEST(ShellObstacleCourse, MacNealHarderTwistedCantilever) {
  const ShellSection section{{29.0e6, 0.22, 1.0}, 0.32, 0.0};
  const ShellMesh mesh = mapped_mesh(
      12, 2,
      [&](double s, double t) {
        const double twist = 0.5 * kPi * s, across = 1.1 * (t - 0.5);
        return Vec3(12.0 * s, across * std::cos(twist), across * std::sin(twist));
      },
      section);
  // Tolerance = what the element achieves: every quad is warped (7.5° of twist over its length) and
  // projected onto its mean plane, which leaves the beam 3.5 % (z) and 7.5 % (y) too flexible.
  expect_cantilever("twisted cantilever, load z", mesh, 12, 2, Vec3::UnitZ(), 0.005424, 0.05);
  expect_cantilever("twisted cantilever, load y", mesh, 12, 2, Vec3::UnitY(), 0.001754, 0.09);
}

}  // namespace
}  // namespace carbody
