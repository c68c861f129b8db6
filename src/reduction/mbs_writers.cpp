#include <algorithm>
#include <carbody/core/atomic_file.hpp>
#include <carbody/core/error.hpp>
#include <carbody/core/json_file.hpp>
#include <carbody/reduction/mbs_writers.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <nlohmann/json.hpp>

namespace carbody {

namespace {

std::string scientific(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.16e", value);
  return buffer;
}

/// Fortran-style "D" exponent with 12 significant digits, a blank for the sign of v ≥ 0.
std::string fortran(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.11E", value);
  std::string text(buffer);
  std::replace(text.begin(), text.end(), 'E', 'D');
  return std::signbit(value) ? text : " " + text;
}

std::string padded(const std::string& key, std::size_t width) {
  return key.size() >= width ? key : key + std::string(width - key.size(), ' ');
}

const char* mbdyn_mode_title(ModeKind kind) {
  switch (kind) {
    case ModeKind::Normal:
      return "NORMAL MODE SHAPE";
    case ModeKind::Residual:
      return "RESIDUAL ATTACHMENT MODE SHAPE";
    case ModeKind::Constraint:
      return "CONSTRAINT MODE SHAPE";
    case ModeKind::FixedInterface:
      return "FIXED-INTERFACE NORMAL MODE SHAPE";
    case ModeKind::Orthonormal:
      return "ORTHONORMALIZED CRAIG-BAMPTON MODE SHAPE";
  }
  return "MODE SHAPE";
}

/// Writes `values` as whitespace-separated numbers, at most six per line (MBDyn manual).
void write_numbers(std::ostream& out, const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    out << scientific(values[i]) << ((i % 6 == 5 || i + 1 == values.size()) ? "\n" : " ");
  }
}

/// The generalised matrices as the multibody files carry them: for an orthonormalised basis
/// (M-orthonormal and K-diagonal by construction, so the modal damping is diagonal too) only the
/// diagonal, with exact zeros elsewhere: the off-diagonal terms are round-off (their size is
/// ReductionChecks::mass_orthonormality / stiffness_offdiagonal), and MBDyn warns about every
/// nonzero one. A raw Craig–Bampton basis keeps its full matrices.
Eigen::MatrixXd exported_matrix(const ReducedBody& body, const Eigen::MatrixXd& matrix) {
  if (!body.orthonormalized) return matrix;
  return Eigen::MatrixXd(matrix.diagonal().asDiagonal());
}

void write_matrix_rows(std::ostream& out, const Eigen::MatrixXd& matrix) {
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
    std::vector<double> row(static_cast<std::size_t>(matrix.cols()));
    for (Eigen::Index j = 0; j < matrix.cols(); ++j)
      row[static_cast<std::size_t>(j)] = matrix(i, j);
    write_numbers(out, row);
  }
}

/// A Taylor block of the SID: M(q) = m0 + Σ_k m1(:, k, :) q_k (order 1) or m0 (order 0).
struct Taylor {
  std::string name;
  int order = 0;
  int nq = 0;
  Eigen::MatrixXd m0;               ///< nrow × ncol
  std::vector<Eigen::MatrixXd> m1;  ///< per column j: nrow × nq, m1[j](i, k) = M1(i, k, j)
};

Taylor taylor(const std::string& name, int order, int nrow, int ncol, int nq) {
  Taylor block;
  block.name = name;
  block.order = order;
  block.nq = nq;
  block.m0 = Eigen::MatrixXd::Zero(nrow, ncol);
  if (order == 1) block.m1.assign(static_cast<std::size_t>(ncol), Eigen::MatrixXd::Zero(nrow, nq));
  return block;
}

void write_taylor(std::ostream& out, const Taylor& block, int name_indent) {
  const std::string head(static_cast<std::size_t>(name_indent), ' ');
  const std::string body(26, ' ');
  const Eigen::Index nrow = block.m0.rows(), ncol = block.m0.cols();
  bool m1_zero = true;
  for (const auto& m : block.m1) m1_zero = m1_zero && m.isZero(0.0);
  int structure = 3;
  if (block.m0.isZero(0.0) && m1_zero)
    structure = 0;
  else if (nrow == ncol && block.m0.isIdentity(0.0) && m1_zero)
    structure = 4;
  char number[32];
  auto field = [&](const char* key, int value) {
    std::snprintf(number, sizeof number, "%5d", value);
    out << body << padded(key, 22) << "=" << number << "\n";
  };
  out << head << block.name << "\n";
  field("order", block.order);
  field("nrow", static_cast<int>(nrow));
  field("ncol", static_cast<int>(ncol));
  field("nq", block.nq);
  field("nqn", 0);
  field("structure", structure);
  if (structure == 3) {
    for (Eigen::Index i = 0; i < nrow; ++i) {
      for (Eigen::Index j = 0; j < ncol; ++j) {
        if (block.m0(i, j) == 0.0) continue;
        out << body
            << padded("m0( " + std::to_string(i + 1) + ", " + std::to_string(j + 1) + ")", 22)
            << "=" << fortran(block.m0(i, j)) << "\n";
      }
    }
    for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(block.m1.size()); ++j) {
      const Eigen::MatrixXd& m = block.m1[static_cast<std::size_t>(j)];
      for (Eigen::Index i = 0; i < nrow; ++i) {
        for (Eigen::Index k = 0; k < m.cols(); ++k) {
          if (m(i, k) == 0.0) continue;
          out << body
              << padded("m1( " + std::to_string(i + 1) + ", " + std::to_string(k + 1) + ", " +
                            std::to_string(j + 1) + ")",
                        22)
              << "=" << fortran(m(i, k)) << "\n";
        }
      }
    }
  }
  out << head << "end " << block.name << "\n";
}

/// Symmetric 3×3 as the SID's 6 components xx, yy, zz, xy, xz, yz.
Vec6 six(const Mat3& A) {
  Vec6 v;
  v << A(0, 0), A(1, 1), A(2, 2), A(0, 1), A(0, 2), A(1, 2);
  return v;
}

Mat3 skew(const Vec3& v) {
  Mat3 s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

nlohmann::json rows_json(const Eigen::MatrixXd& matrix) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < matrix.cols(); ++j) row.push_back(matrix(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

nlohmann::json comparison_json(const FrequencyComparison& c) {
  nlohmann::json j;
  j["computed"] = c.computed;
  j["description"] = c.description;
  j["full_hz"] = vector_json(c.full_hz);
  j["reduced_hz"] = vector_json(c.reduced_hz);
  j["max_relative_error"] = c.max_relative_error;
  return j;
}

nlohmann::json body_json(const ReducedBody& body, const std::string& prefix) {
  const int nm = body.n_modes();
  nlohmann::json j;
  j["format"] = "carbody-reduced-body";
  j["format_version"] = 1;
  j["model_file"] = body.model_file;
  j["units"] = {{"length", "m"}, {"mass", "kg"}, {"time", "s"}, {"force", "N"}, {"angle", "rad"}};
  j["frame"] = "FE global axes; body reference at the FE origin";
  j["method"] = to_string(body.method);
  j["orthonormalized"] = body.orthonormalized;
  j["floating_frame"] = body.floating_frame;
  j["n_rigid_removed"] = body.n_rigid_removed;
  j["fmax_hz"] = body.fmax_hz;
  j["damping_ratio"] = body.damping_ratio;
  j["n_modes"] = nm;
  j["counts"] = {{"normal", body.n_normal},
                 {"residual_attachment", body.n_residual},
                 {"constraint", body.n_constraint},
                 {"fixed_interface", body.n_fixed_interface}};
  nlohmann::json modes = nlohmann::json::array();
  for (int k = 0; k < nm; ++k) {
    modes.push_back({{"index", k + 1},
                     {"kind", to_string(body.kinds[static_cast<std::size_t>(k)])},
                     {"frequency_hz", frequency_hz(body.omega2(k))},
                     {"omega2", body.omega2(k)},
                     {"generalized_mass", body.mass(k, k)},
                     {"generalized_stiffness", body.stiffness(k, k)}});
  }
  j["modes"] = modes;
  nlohmann::json nodes = nlohmann::json::array();
  for (int p = 0; p < body.n_nodes(); ++p) {
    const ExportedNode& node = body.nodes[static_cast<std::size_t>(p)];
    const Vec3& x = body.positions[static_cast<std::size_t>(p)];
    nlohmann::json shape = nlohmann::json::array();
    for (int k = 0; k < nm; ++k) {
      nlohmann::json six_components = nlohmann::json::array();
      for (int d = 0; d < 6; ++d) six_components.push_back(body.shapes(6 * p + d, k));
      shape.push_back(six_components);
    }
    nodes.push_back({{"id", node.id},
                     {"role", node.role == NodeRole::Interface ? "interface" : "output"},
                     {"source", node.source},
                     {"position", {x.x(), x.y(), x.z()}},
                     {"shape", shape}});
  }
  j["nodes"] = nodes;
  j["shape_layout"] =
      "nodes[i].shape[k] = [ux, uy, uz, rx, ry, rz] of mode k at node i (m, rad per unit modal "
      "coordinate)";
  const MassProperties& r = body.rigid;
  j["rigid_body"] = {
      {"mass", r.mass},
      {"center_of_mass", {r.center_of_mass.x(), r.center_of_mass.y(), r.center_of_mass.z()}},
      {"inertia_about_center_of_mass", rows_json(r.inertia)},
      {"inertia_about_origin", rows_json(body.invariants.I7)}};
  const ModalInvariants& inv = body.invariants;
  nlohmann::json I8 = nlohmann::json::array();
  for (const Mat3& m : inv.I8) I8.push_back(rows_json(m));
  j["invariants"] = {
      {"definition",
       "Schwertassek & Wallrapp (1999): I1 = sum m, I2 = sum m s, I3 = sum m phi, I4 = sum (m s~ "
       "phi + I phi*), "
       "I5_jk = sum m phi_j~ phi_k, I6 = generalized mass, I7 = sum (m s~T s~ + I), I8_j = sum m "
       "s~ phi_j~, "
       "I9_jk = sum m phi_j~ phi_k~; from the FE element mass matrices (modal_invariants.hpp)"},
      {"I1", inv.I1},
      {"I2", {inv.I2.x(), inv.I2.y(), inv.I2.z()}},
      {"I3", rows_json(inv.I3)},
      {"I4", rows_json(inv.I4)},
      {"I5_file", prefix + "_I5.mtx"},
      {"I5_layout", "row 3*j + a (0-based), column k: component a of I5_jk"},
      {"I6", rows_json(inv.I6)},
      {"I7", rows_json(inv.I7)},
      {"I8", I8},
      {"I9_file", prefix + "_I9.mtx"},
      {"I9_layout", "row 9*j + 3*a + b (0-based), column k: entry (a, b) of I9_jk"}};
  j["matrices"] = {
      {"mass", prefix + "_mass.mtx"},
      {"stiffness", prefix + "_stiffness.mtx"},
      {"damping", prefix + "_damping.mtx"},
      {"shapes", prefix + "_shapes.mtx"},
      {"shapes_layout",
       "row 6*i + d: node i (order of nodes[]), component d = ux uy uz rx ry rz; column k: mode"}};
  j["generalized_mass"] = rows_json(body.mass);
  j["generalized_stiffness"] = rows_json(body.stiffness);
  j["modal_damping"] = rows_json(body.damping);
  const ReductionChecks& c = body.checks;
  j["checks"] = {{"mass_orthonormality", c.mass_orthonormality},
                 {"stiffness_offdiagonal", c.stiffness_offdiagonal},
                 {"rigid_coupling", c.rigid_coupling},
                 {"mass_relative_error", c.mass_relative_error},
                 {"center_of_mass_error_m", c.cg_error},
                 {"inertia_relative_error", c.inertia_relative_error},
                 {"second_order_mass_relative_error", c.scalar_mass_relative_error},
                 {"assembled_rigid_mass_relative_error", c.assembled_rigid_mass_error},
                 {"attachment_residual", c.attachment_residual},
                 {"attachment_iterations", c.attachment_iterations},
                 {"frequencies_interface_free", comparison_json(c.free)},
                 {"frequencies_on_springs", comparison_json(c.suspended)},
                 {"static_interface_flexibility",
                  {{"n_dofs", c.n_static_dofs},
                   {"reference", c.static_reference},
                   {"attachment_solver_vs_reference", c.static_iteration_agreement},
                   {"max_relative_error_diagonal", c.static_max_relative_error},
                   {"relative_error_frobenius", c.static_frobenius_relative_error}}}};
  j["notes"] = body.notes;
  return j;
}

}  // namespace

void write_matrix_market(std::ostream& out, const Eigen::MatrixXd& matrix,
                         const std::string& comment) {
  out << "%%MatrixMarket matrix array real general\n% " << comment << "\n"
      << matrix.rows() << " " << matrix.cols() << "\n";
  for (Eigen::Index j = 0; j < matrix.cols(); ++j) {
    for (Eigen::Index i = 0; i < matrix.rows(); ++i) out << scientific(matrix(i, j)) << "\n";
  }
}

void write_mbdyn_fem(std::ostream& out, const ReducedBody& body) {
  const int nn = body.n_nodes(), nm = body.n_modes();
  int n_normal = 0, n_attached = 0, n_constraint = 0;
  for (ModeKind kind : body.kinds) {
    if (kind == ModeKind::Residual)
      ++n_attached;
    else if (kind == ModeKind::Constraint)
      ++n_constraint;
    else
      ++n_normal;
  }
  out << "** MBDyn MODAL DATA FILE written by carbody reduce\n"
      << "** model: " << body.model_file << "; basis: " << to_string(body.method)
      << (body.orthonormalized ? " (M-orthonormal, K-diagonal)" : " (raw)") << "; " << nm
      << " modes; SI units\n"
      << "** frame: FE global axes, origin at the FE origin; "
      << (body.floating_frame
              ? "the " + std::to_string(body.n_rigid_removed) +
                    " rigid-body modes are removed: the modal node carries the rigid motion\n"
              : std::string("the basis contains the rigid-body motion of the interface\n"))
      << "** modal damping ratio " << body.damping_ratio << " (group 13)\n**\n";
  out << "** RECORD GROUP 1, HEADER\n"
      << "**   REVISION, NODES, NORMAL, ATTACHMENT, CONSTRAINT, REJECTED MODES\n"
      << "REV0 " << nn << " " << n_normal << " " << n_attached << " " << n_constraint << " 0\n**\n";
  out << "** RECORD GROUP 2, FINITE ELEMENT NODE LIST\n";
  for (int p = 0; p < nn; ++p)
    out << body.nodes[static_cast<std::size_t>(p)].id << ((p % 6 == 5 || p + 1 == nn) ? "\n" : " ");
  out << "**\n** RECORD GROUP 3, INITIAL MODAL DISPLACEMENTS\n";
  write_numbers(out, std::vector<double>(static_cast<std::size_t>(nm), 0.0));
  out << "**\n** RECORD GROUP 4, INITIAL MODAL VELOCITIES\n";
  write_numbers(out, std::vector<double>(static_cast<std::size_t>(nm), 0.0));
  const char* axis_names[3] = {"X", "Y", "Z"};
  for (int a = 0; a < 3; ++a) {
    out << "**\n** RECORD GROUP " << 5 + a << ", NODAL " << axis_names[a] << " COORDINATES\n";
    std::vector<double> values;
    for (const Vec3& x : body.positions) values.push_back(x(a));
    write_numbers(out, values);
  }
  // One "**" line per mode, directly followed by its NNODES rows (modal.cc reads exactly one line).
  out << "**\n** RECORD GROUP 8, MODE SHAPES\n";
  for (int k = 0; k < nm; ++k) {
    out << "**    " << mbdyn_mode_title(body.kinds[static_cast<std::size_t>(k)]) << " #  " << k + 1
        << "\n";
    for (int p = 0; p < nn; ++p) {
      for (int d = 0; d < 6; ++d)
        out << scientific(body.shapes(6 * p + d, k)) << (d == 5 ? "\n" : " ");
    }
  }
  out << "**\n** RECORD GROUP 9, MODAL MASS MATRIX\n";
  write_matrix_rows(out, exported_matrix(body, body.mass));
  out << "**\n** RECORD GROUP 10, MODAL STIFFNESS MATRIX\n";
  write_matrix_rows(out, exported_matrix(body, body.stiffness));
  out << "**\n** RECORD GROUP 12, GLOBAL INERTIA PROPERTIES\n"
      << scientific(body.rigid.mass) << "\n";
  const Vec3& c = body.rigid.center_of_mass;
  out << scientific(c.x()) << " " << scientific(c.y()) << " " << scientific(c.z()) << "\n";
  write_matrix_rows(out, body.rigid.inertia);
  out << "**\n** RECORD GROUP 13, MODAL DAMPING MATRIX\n";
  write_matrix_rows(out, exported_matrix(body, body.damping));
  out << "**\n** END OF FILE\n";
}

void write_mbdyn_input(std::ostream& out, const ReducedBody& body, const std::string& fem_file,
                       MbdynSupport support) {
  const bool clamped = support == MbdynSupport::InterfaceClamped;
  std::vector<int> interface_rows;
  for (int p = 0; p < body.n_nodes(); ++p) {
    if (body.nodes[static_cast<std::size_t>(p)].role == NodeRole::Interface)
      interface_rows.push_back(p);
  }
  CARBODY_REQUIRE(!clamped || !interface_rows.empty(),
                  fem_file << ": no interface node to clamp in the MBDyn input");
  // Without a floating frame (raw Craig–Bampton) the basis itself carries the rigid motion of the
  // interface: the modal element is then clamped at its reference instead of riding on a modal
  // node, else the rigid motion would be counted twice.
  const bool modal_node = body.floating_frame;
  const int n_interface = clamped ? static_cast<int>(interface_rows.size()) : 0;
  // Eigenanalysis pencil (J(−h/2), J(h/2)): h ≈ 1/(2π fmax) keeps the Cayley-mapped eigenvalues of
  // the band away from −1, where their precision would be lost.
  const double band_hz = body.fmax_hz > 0.0 ? body.fmax_hz : 1.0;
  const double h = 1.0 / (2.0 * kPi * band_hz);
  out << "# MBDyn input written by carbody reduce: the reduced body " << fem_file << ", "
      << (clamped ? "its interface nodes clamped" : "free-floating")
      << "; eigenanalysis at t = 0.\n"
      << "# Run: mbdyn -f DIR/" << body.name << (clamped ? "_clamped" : "")
      << ".mbd (MBDyn changes "
      << "into DIR, where " << fem_file << " is).\n"
      << "# Eigenvalues: the \"Mode n.\" table of the .out file, and alpha (alphar, alphai, beta)"
      << " with dCoef in\n# the _0.m file: s = (alphar^2 - beta^2 + alphai^2 + 2i beta alphai) / "
      << "(((alphar + beta)^2 + alphai^2) dCoef).\n"
      << "# Group 9, 10 and 13 of the .fem are diagonal for an orthonormalised basis; damping is "
      << "read from group 13.\n\n";
  out << "begin: data;\n  problem: initial value;\nend: data;\n\n";
  out << "begin: initial value;\n  initial time: 0.;\n  final time: 1.e-3;\n  time step: 1.e-3;\n"
      << "  max iterations: 20;\n  tolerance: 1.e-9;\n  method: ms, 0.6;\n"
      << "  eigenanalysis: 0.,\n    parameter, " << scientific(h) << ",\n"
      << "    output eigenvectors,\n    results output precision, 16,\n    use lapack;\n"
      << "end: initial value;\n\n";
  const int n_structural = (modal_node ? 1 : 0) + n_interface;
  out << "begin: control data;\n";
  if (n_structural > 0) out << "  structural nodes: " << n_structural << ";\n";
  out << "  joints: " << 1 + n_interface << ";\nend: control data;\n\n";
  // Labels: modal node 1, the interface's multibody nodes and their clamps 2, 3, …
  if (n_structural > 0) {
    out << "begin: nodes;\n";
    if (modal_node) out << "  structural: 1, modal, null, eye, null, null;\n";
    for (int i = 0; i < n_interface; ++i) {
      const Vec3& x =
          body.positions[static_cast<std::size_t>(interface_rows[static_cast<std::size_t>(i)])];
      out << "  structural: " << i + 2 << ", static, " << scientific(x.x()) << ", "
          << scientific(x.y()) << ", " << scientific(x.z()) << ", eye, null, null;  # FE node "
          << body.nodes[static_cast<std::size_t>(interface_rows[static_cast<std::size_t>(i)])].id
          << "\n";
    }
    out << "end: nodes;\n\n";
  }
  out << "begin: elements;\n  joint: 1, modal, " << (modal_node ? "1" : "clamped") << ",\n    "
      << body.n_modes() << ", from file,\n    damping from file,\n    \"" << fem_file << "\",\n    "
      << n_interface;
  for (int i = 0; i < n_interface; ++i) {
    out << ",\n    \""
        << body.nodes[static_cast<std::size_t>(interface_rows[static_cast<std::size_t>(i)])].id
        << "\", " << i + 2 << ", null";
  }
  out << ";\n";
  for (int i = 0; i < n_interface; ++i)
    out << "  joint: " << i + 2 << ", clamp, " << i + 2 << ", node, node;\n";
  out << "end: elements;\n";
}

void write_sid_fem(std::ostream& out, const ReducedBody& body) {
  const int nn = body.n_nodes(), nq = body.n_modes();
  const ModalInvariants& inv = body.invariants;
  char line[160];
  std::snprintf(line, sizeof line, "%5d%4d    :No. nodes, No. modes:carbody reduce %s (%s)", nn, nq,
                body.name.c_str(), to_string(body.method));
  out << line << "\n part \n      " << padded("new modal", 42) << "=\n";
  out << "           refmod \n";
  out << "                " << padded("mass", 32) << "=" << fortran(inv.I1) << "\n";
  std::snprintf(line, sizeof line, "%6d", nq);
  out << "                " << padded("nelastq", 32) << "=" << line << "\n";
  for (int k = 0; k < nq; ++k) {
    std::snprintf(line, sizeof line, "ielastq (%4d)", k + 1);
    out << "                " << padded(line, 32);
    std::snprintf(line, sizeof line, "= Eigen Mode %4d : %12.3f Hz", k + 1 + body.n_rigid_removed,
                  frequency_hz(body.omega2(k)));
    out << line << "\n";
  }
  out << "           end refmod \n           frame \n";
  for (int p = 0; p < nn; ++p) {
    std::snprintf(line, sizeof line, "%8ld", body.nodes[static_cast<std::size_t>(p)].id);
    out << "                " << padded("new node", 32) << "=" << line << "\n";
    out << "                     " << padded("rframe", 27) << "=    body ref\n";
    Taylor origin = taylor("origin", 1, 3, 1, nq);
    Taylor phi = taylor("phi", 0, 3, nq, nq);
    Taylor psi = taylor("psi", 0, 3, nq, nq);
    Taylor ap = taylor("AP", 1, 3, 3, nq);
    origin.m0.col(0) = body.positions[static_cast<std::size_t>(p)];
    ap.m0.setIdentity();
    for (int k = 0; k < nq; ++k) {
      const Vec3 translation = body.shapes.block(6 * p, k, 3, 1);
      const Vec3 rotation = body.shapes.block(6 * p + 3, k, 3, 1);
      origin.m1[0].col(k) = translation;
      phi.m0.col(k) = translation;
      psi.m0.col(k) = rotation;
      const Mat3 s = skew(rotation);  // AP(q) = I + Σ skew(ψ_k) q_k
      for (int j = 0; j < 3; ++j) ap.m1[static_cast<std::size_t>(j)].col(k) = s.col(j);
    }
    for (const Taylor* block : {&origin, &phi, &psi, &ap}) write_taylor(out, *block, 21);
    out << "                end node\n";
  }
  out << "           end frame \n";

  Taylor mdcm = taylor("mdCM", 1, 3, 1, nq);
  mdcm.m0.col(0) = inv.I2;
  for (int k = 0; k < nq; ++k) mdcm.m1[0].col(k) = inv.I3.col(k);
  // J(q) = Σ m c̃ᵀc̃, c = s + Σ φ_k q_k: J1_k = −(I8_k + I8_kᵀ).
  Taylor inertia = taylor("J", 1, 6, 1, nq);
  inertia.m0.col(0) = six(inv.I7);
  for (int k = 0; k < nq; ++k) {
    const Mat3& I8 = inv.I8[static_cast<std::size_t>(k)];
    inertia.m1[0].col(k) = six(-(I8 + I8.transpose()));
  }
  Taylor ct = taylor("Ct", 0, nq, 3, nq);
  ct.m0 = inv.I3.transpose();
  // Cr = ∫ Φᵀ c̃ᵀ dm: Cr0 = I4ᵀ, Cr1(i, k, :) = Σ m φ_k × φ_i = I5_ki.
  Taylor cr = taylor("Cr", 1, nq, 3, nq);
  cr.m0 = inv.I4.transpose();
  for (int a = 0; a < 3; ++a) cr.m1[static_cast<std::size_t>(a)] = inv.I5[a].transpose();
  Taylor me = taylor("Me", 0, nq, nq, 0);
  me.m0 = exported_matrix(body, body.mass);
  // Gyroscopic: Gr_k = −2 I8_k (3 × 3 per mode), Ge_k(i, :) = 2 (Σ m φ_k × φ_i)ᵀ (welib/yams sid.py
  // conventions, Schwertassek & Wallrapp (6.403), (6.405)).
  Taylor gr = taylor("Gr", 0, 3, 3 * nq, nq);
  Taylor ge = taylor("Ge", 0, nq, 3 * nq, 0);
  for (int k = 0; k < nq; ++k) {
    gr.m0.block(0, 3 * k, 3, 3) = -2.0 * inv.I8[static_cast<std::size_t>(k)];
    for (int a = 0; a < 3; ++a) ge.m0.col(3 * k + a) = 2.0 * inv.I5[a].row(k).transpose();
  }
  // Centrifugal: the modal force ½ ωᵀ J(q) ω written as −Oe(q) ω̂, ω̂ = (ωx², ωy², ωz², ωxωy, ωyωz,
  // ωxωz): Oe0(k, :) from −½ J1_k, Oe1(k, l, :) from ½ (I9_kl + I9_klᵀ).
  Taylor oe = taylor("Oe", 1, nq, 6, nq);
  auto centrifugal = [](const Mat3& A) {  // coefficients of ½ ωᵀ A ω for symmetric A
    Vec6 v;
    v << 0.5 * A(0, 0), 0.5 * A(1, 1), 0.5 * A(2, 2), A(0, 1), A(1, 2), A(0, 2);
    return v;
  };
  for (int k = 0; k < nq; ++k) {
    const Mat3& I8 = inv.I8[static_cast<std::size_t>(k)];
    oe.m0.row(k) = centrifugal(I8 + I8.transpose()).transpose();
    for (int l = 0; l < nq; ++l) {
      Mat3 I9;
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) I9(a, b) = inv.I9[a][b](k, l);
      }
      const Vec6 v = centrifugal(I9 + I9.transpose());
      for (int c = 0; c < 6; ++c) oe.m1[static_cast<std::size_t>(c)](k, l) = v(c);
    }
  }
  Taylor ksigma = taylor("ksigma", 0, nq, 1, nq);
  Taylor ke = taylor("Ke", 0, nq, nq, 0);
  ke.m0 = exported_matrix(body, body.stiffness);
  Taylor de = taylor("De", 0, nq, nq, 0);
  de.m0 = exported_matrix(body, body.damping);
  for (const Taylor* block : {&mdcm, &inertia, &ct, &cr, &me, &gr, &ge, &oe, &ksigma, &ke, &de})
    write_taylor(out, *block, 11);
  out << "      end modal\n end part\n";
}

namespace {

/// `<name>.fem`, `<name>.mbd` and, with an interface node, `<name>_clamped.mbd`.
void write_mbdyn_files(const ReducedBody& body, OutputDirectory& directory) {
  const std::string fem_file = body.name + ".fem";
  directory.write(fem_file, [&](std::ostream& out) { write_mbdyn_fem(out, body); });
  directory.write(body.name + ".mbd", [&](std::ostream& out) {
    write_mbdyn_input(out, body, fem_file, MbdynSupport::FreeFloating);
  });
  const bool has_interface =
      std::any_of(body.nodes.begin(), body.nodes.end(),
                  [](const ExportedNode& node) { return node.role == NodeRole::Interface; });
  if (has_interface) {
    directory.write(body.name + "_clamped.mbd", [&](std::ostream& out) {
      write_mbdyn_input(out, body, fem_file, MbdynSupport::InterfaceClamped);
    });
  }
}

/// The Matrix Market files, then `<name>.json`, which names them.
void write_json_files(const ReducedBody& body, OutputDirectory& directory) {
  const int nm = body.n_modes();
  Eigen::MatrixXd I5(3 * nm, nm), I9(9 * nm, nm);
  for (int j = 0; j < nm; ++j) {
    for (int a = 0; a < 3; ++a) {
      I5.row(3 * j + a) = body.invariants.I5[a].row(j);
      for (int b = 0; b < 3; ++b) I9.row(9 * j + 3 * a + b) = body.invariants.I9[a][b].row(j);
    }
  }
  const std::string prefix = body.name;
  const std::pair<const char*, const Eigen::MatrixXd*> matrices[] = {
      {"_mass", &body.mass},
      {"_stiffness", &body.stiffness},
      {"_damping", &body.damping},
      {"_shapes", &body.shapes},
      {"_I5", &I5},
      {"_I9", &I9}};
  for (const auto& [suffix, matrix] : matrices) {
    directory.write(
        prefix + suffix + ".mtx", [&, suffix = suffix, matrix = matrix](std::ostream& out) {
          write_matrix_market(
              out, *matrix,
              "carbody reduce " + body.name + suffix + " (layout: " + body.name + ".json)");
        });
  }
  directory.write(prefix + ".json",
                  [&](std::ostream& out) { out << json_text(body_json(body, prefix), 1) << "\n"; });
}

}  // namespace

const OutputRegistry<ReducedBody>& reduced_body_writers() {
  static const OutputRegistry<ReducedBody> registry = {
      {"mbdyn", ".fem", "<name>.fem, <name>.mbd and <name>_clamped.mbd (MBDyn)", write_mbdyn_files},
      {"sid", ".SID_FEM", "<name>.SID_FEM (SIMPACK)",
       [](const ReducedBody& body, OutputDirectory& directory) {
         directory.write(body.name + ".SID_FEM",
                         [&](std::ostream& out) { write_sid_fem(out, body); });
       }},
      {"json", ".json", "<name>.json and its Matrix Market files", write_json_files},
  };
  return registry;
}

std::vector<std::string> write_reduced_body(const std::string& directory, const ReducedBody& body,
                                            const std::vector<std::string>& formats) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  CARBODY_REQUIRE(!error,
                  directory << ": cannot create the output directory (" << error.message() << ")");
  OutputDirectory output(directory);
  write_formats(reduced_body_writers(), formats, body, output);
  return output.written();
}

}  // namespace carbody
