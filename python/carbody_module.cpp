// Python bindings of carbody (pybind11): load a model, inspect and change it in memory, solve it
// with the CLI's request options, and run quality, reduce and dva. Results are numpy arrays.
// The reference of the Python API is docs/python.md; every function calls the same C++ pipeline
// as the command line (pipeline/, reduction/, pipeline/fe_dva.hpp), so the numbers are the CLI's.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <carbody/assembly/assembler.hpp>
#include <carbody/assembly/element_loop.hpp>
#include <carbody/core/error.hpp>
#include <carbody/core/version.hpp>
#include <carbody/dof/dof_map.hpp>
#include <carbody/io/modal_output.hpp>
#include <carbody/io/vtk_writer.hpp>
#include <carbody/model/model.hpp>
#include <carbody/pipeline/fe_dva.hpp>
#include <carbody/pipeline/solve_pipeline.hpp>
#include <carbody/post/mass_properties.hpp>
#include <carbody/post/mode_labels.hpp>
#include <carbody/quality/quality_output.hpp>
#include <carbody/reduction/mbs_writers.hpp>
#include <carbody/reduction/reduce_pipeline.hpp>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace py = pybind11;

namespace carbody {
namespace {

/// Python's json.loads of a JSON text (the JSON the CLI writes becomes the same dict).
py::object json_to_python(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

py::dict mass_properties_dict(const MassProperties& mass) {
  py::dict d;
  d["mass"] = mass.mass;
  d["center_of_mass"] = Eigen::Vector3d(mass.center_of_mass);
  d["inertia"] = Eigen::Matrix3d(mass.inertia);
  return d;
}

int spring_index(const Model& model, const std::string& name) {
  for (std::size_t i = 0; i < model.springs.size(); ++i)
    if (model.springs[i].name == name) return static_cast<int>(i);
  CARBODY_REQUIRE(false, model.source << ": no spring named '" << name << "'");
  return -1;
}

int point_mass_index(const Model& model, const std::string& name) {
  const int index = model.find_point_mass(name);
  CARBODY_REQUIRE(index >= 0, model.source << ": no point mass named '" << name << "'");
  return index;
}

std::vector<int> shell_indices(const Model& model, const std::string& group) {
  std::vector<int> found;
  for (std::size_t i = 0; i < model.shells.size(); ++i)
    if (model.shells[i].group_name == group) found.push_back(static_cast<int>(i));
  CARBODY_REQUIRE(!found.empty(), model.source << ": no shell section on group '" << group << "'");
  return found;
}

/// The result of a solve as numpy arrays (mass-normalised φᵀMφ = 1 modes expanded to the nodes).
struct Solution {
  SolveOutcome outcome;
  std::shared_ptr<const Model> model;

  Eigen::VectorXd frequencies() const {
    Eigen::VectorXd f(outcome.modal.n_modes());
    for (int i = 0; i < f.size(); ++i) f(i) = frequency_hz(outcome.modal.omega2(i));
    return f;
  }
  /// (n_modes, n_nodes, 6): UX UY UZ RX RY RZ per node [m, rad per unit modal coordinate].
  py::array_t<double> shapes() const {
    const int n_modes = outcome.modal.n_modes(), n_nodes = outcome.n_nodes;
    py::array_t<double> array({n_modes, n_nodes, 6});
    auto view = array.mutable_unchecked<3>();
    for (int k = 0; k < n_modes; ++k) {
      const Eigen::VectorXd full = outcome.dofs->expand(outcome.modal.modes.col(k));
      for (int n = 0; n < n_nodes; ++n)
        for (int d = 0; d < 6; ++d) view(k, n, d) = full(6 * n + d);
    }
    return array;
  }
  std::vector<std::string> labels() const {
    std::vector<std::string> text;
    for (const ModeLabel& label : outcome.labels) text.push_back(label.text());
    return text;
  }
  py::dict certificate() const {
    const ModalResult& m = outcome.modal;
    py::dict d;
    d["status"] = outcome.status;
    d["message"] = outcome.message;
    d["modes_found"] = m.n_modes();
    d["sturm_count"] = m.sturm_count;
    d["sturm_shift_omega2"] = m.sturm_shift_omega2;
    d["fmax_hz"] = outcome.fmax_hz;
    d["band_capped"] = m.capped;
    d["max_residual"] = m.max_residual;
    d["max_shift_invert_residual"] = m.max_shift_invert_residual;
    d["max_orthogonality_error"] = m.max_orthogonality_error;
    d["rigid_modes_expected"] = outcome.rigid.expected;
    d["rigid_modes_found"] = outcome.rigid.found;
    d["rigid_modes_diagnosis"] = outcome.rigid.diagnosis;
    d["eigensolver"] = m.eigensolver;
    return d;
  }
};

/// The request options of `carbody solve` (`--fmax`, `--max-modes`), applied as the CLI applies
/// them (pipeline/solve_pipeline.hpp, run_solve).
Model with_request(const Model& model, std::optional<double> fmax_hz,
                   std::optional<int> max_modes) {
  Model copy = model;
  if (fmax_hz) copy.analysis.fmax_hz = *fmax_hz;
  if (max_modes) copy.analysis.max_modes = *max_modes;
  return copy;
}

Solution solve(const Model& model, std::optional<double> fmax_hz, std::optional<int> max_modes,
               bool verbose) {
  Model request = with_request(model, fmax_hz, max_modes);
  validate(request);
  Solution solution;
  {
    py::gil_scoped_release release;  // a solve takes seconds; other Python threads may run
    solution.outcome = solve_model(request, verbose);
  }
  solution.model = std::make_shared<const Model>(std::move(request));
  return solution;
}

void write_solution(const Solution& solution, const std::string& out_dir) {
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  CARBODY_REQUIRE(!error,
                  out_dir << ": cannot create the output directory (" << error.message() << ")");
  write_modes_csv(out_dir + "/modes.csv", solution.outcome);
  write_summary_json(out_dir + "/summary.json", solution.outcome);
  const quality::QualityReport quality = check_model_quality(*solution.model);
  write_quality_json(quality, out_dir + "/quality.json");
  write_mode_files(out_dir, *solution.model, solution.outcome, &quality);
}

py::dict reduce(const Model& model, const std::string& out_dir, const std::string& interface,
                const std::string& output, std::optional<double> fmax_hz, const std::string& method,
                bool orthonormalize, double damping, bool all_nodes, bool keep_grounded_springs,
                const std::string& formats, bool verbose) {
  ReduceOptions options;
  options.out_dir = out_dir;
  options.interface_spec = interface;
  options.output_spec = output;
  options.fmax_hz = fmax_hz;
  CARBODY_REQUIRE(method == "free" || method == "craig-bampton",
                  "reduce: method must be 'free' or 'craig-bampton', got '" << method << "'");
  options.method =
      method == "free" ? ReductionMethod::FreeInterface : ReductionMethod::CraigBampton;
  options.orthonormalize = orthonormalize;
  options.damping_ratio = damping;
  options.export_all_nodes = all_nodes;
  options.keep_grounded_springs = keep_grounded_springs;
  options.formats = parse_formats(formats);
  options.quiet = !verbose;
  ReductionOutcome outcome;
  {
    py::gil_scoped_release release;
    outcome = reduce_model(model, options, verbose);
  }
  py::dict d;
  d["status"] = outcome.status;
  d["message"] = outcome.message;
  if (!outcome.ok()) return d;
  const ReducedBody& body = outcome.body;
  if (!out_dir.empty()) d["files"] = write_reduced_body(out_dir, body, options.formats);
  Eigen::VectorXd frequencies(body.n_modes());
  std::vector<std::string> kinds;
  for (int k = 0; k < body.n_modes(); ++k) {
    frequencies(k) = frequency_hz(body.omega2(k));
    kinds.push_back(to_string(body.kinds[static_cast<std::size_t>(k)]));
  }
  std::vector<long> node_ids;
  std::vector<std::string> roles;
  for (const ExportedNode& node : body.nodes) {
    node_ids.push_back(node.id);
    roles.push_back(node.role == NodeRole::Interface ? "interface" : "output");
  }
  d["frequencies"] = frequencies;
  d["kinds"] = kinds;
  d["node_ids"] = node_ids;
  d["node_roles"] = roles;
  d["shapes"] = body.shapes;  // 6·n_nodes × n_modes, node-major UX UY UZ RX RY RZ
  d["mass"] = body.mass;
  d["stiffness"] = body.stiffness;
  d["damping"] = body.damping;
  d["rigid_body"] = mass_properties_dict(body.rigid);
  py::dict checks;
  checks["mass_orthonormality"] = body.checks.mass_orthonormality;
  checks["stiffness_offdiagonal"] = body.checks.stiffness_offdiagonal;
  checks["rigid_coupling"] = body.checks.rigid_coupling;
  checks["full_hz"] = body.checks.free.full_hz;
  checks["reduced_hz"] = body.checks.free.reduced_hz;
  checks["max_relative_error"] = body.checks.free.max_relative_error;
  checks["static_max_relative_error"] = body.checks.static_max_relative_error;
  d["checks"] = checks;
  return d;
}

py::dict run_dva(const std::string& input_path, const std::string& out_dir, bool study,
                 int bending_modes, bool rigid_modes, const std::string& study_item, int mode,
                 const std::string& direction, bool verbose) {
  dva::DvaOptions options;  // as `carbody dva` (src/app/main.cpp)
  options.input_path = input_path;
  options.out_dir = out_dir;
  options.study = study;
  options.bending_modes = bending_modes;
  options.rigid_modes = rigid_modes;
  options.study_item = study_item;
  options.mode = mode;
  options.direction = direction;
  options.quiet = !verbose;
  int code = 0;
  {
    py::gil_scoped_release release;
    code = dva::run_dva_job(options);
  }
  py::dict d;
  d["exit_code"] = code;
  std::ifstream in(out_dir + "/dva.json");
  std::stringstream text;
  text << in.rdbuf();
  d["result"] = in ? json_to_python(text.str()) : py::none();
  return d;
}

}  // namespace
}  // namespace carbody

PYBIND11_MODULE(carbody, m) {
  using namespace carbody;
  m.doc() =
      "carbody: finite-element modal solver for railway car bodies (docs/python.md). "
      "load_model() -> Model; solve(model, fmax=..., max_modes=...) -> Solution; quality(), "
      "reduce(), dva(). Bad input raises carbody.InputError (the CLI's exit code 2 message), a "
      "numerical failure carbody.NumericalError; a solve that fails its certificate returns a "
      "Solution whose status says why (the CLI's exit code 3).";
  m.attr("__version__") = version();
  m.attr("git_revision") = git_revision();

  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<NumericalError> numerical_error(m, "NumericalError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const NumericalError& e) {
      numerical_error(e.what());
    }
  });

  py::class_<Model, std::shared_ptr<Model>>(m, "Model",
                                            "A model in SI units (plain data, model/model.hpp)")
      .def_property_readonly("source", [](const Model& self) { return self.source; })
      .def_property_readonly("notes", [](const Model& self) { return self.notes; })
      .def_property_readonly("n_nodes", [](const Model& self) { return self.mesh.n_nodes(); })
      .def_property_readonly("node_ids",
                             [](const Model& self) {
                               Eigen::Matrix<long, Eigen::Dynamic, 1> ids(self.mesh.n_nodes());
                               for (int n = 0; n < self.mesh.n_nodes(); ++n)
                                 ids(n) = self.mesh.node_id(n);
                               return ids;
                             })
      .def_property_readonly(
          "coordinates",
          [](const Model& self) {
            Eigen::MatrixXd x(self.mesh.n_nodes(), 3);
            for (int n = 0; n < self.mesh.n_nodes(); ++n)
              x.row(n) = self.mesh.coordinates(n).transpose();
            return x;
          },
          "(n_nodes, 3) [m], rows in the order of node_ids")
      .def_property_readonly("groups",
                             [](const Model& self) {
                               std::vector<std::string> names;
                               for (const auto& group : self.mesh.groups())
                                 names.push_back(group.name);
                               return names;
                             })
      .def_property_readonly("shell_groups",
                             [](const Model& self) {
                               std::vector<std::string> names;
                               for (const auto& shell : self.shells)
                                 names.push_back(shell.group_name);
                               return names;
                             })
      .def_property_readonly("point_masses",
                             [](const Model& self) {
                               std::vector<std::string> names;
                               for (const auto& pm : self.point_masses) names.push_back(pm.name);
                               return names;
                             })
      .def_property_readonly("springs",
                             [](const Model& self) {
                               std::vector<std::string> names;
                               for (const auto& spring : self.springs) names.push_back(spring.name);
                               return names;
                             })
      .def_property(
          "fmax", [](const Model& self) { return self.analysis.fmax_hz; },
          [](Model& self, double value) { self.analysis.fmax_hz = value; }, "analysis.fmax [Hz]")
      .def_property(
          "max_modes", [](const Model& self) { return self.analysis.max_modes; },
          [](Model& self, int value) { self.analysis.max_modes = value; })
      .def(
          "mass_properties",
          [](const Model& self) {
            const DofMap dofs(self, active_dofs(self));
            const AssembledSystem system = assemble(self, dofs, self.analysis.mass);
            return mass_properties_dict(mass_properties(system.rigid_body_mass));
          },
          "total mass [kg], centre of mass [m] and inertia about it [kg m^2] of the FE mass "
          "(assembles K and M once)")
      .def(
          "shell_thickness",
          [](const Model& self, const std::string& group) {
            return self.shells[static_cast<std::size_t>(shell_indices(self, group).front())]
                .section.thickness;
          },
          py::arg("group"))
      .def(
          "set_shell_thickness",
          [](Model& self, const std::string& group, double thickness) {
            for (int i : shell_indices(self, group))
              self.shells[static_cast<std::size_t>(i)].section.thickness = thickness;
          },
          py::arg("group"), py::arg("thickness"), "thickness [m] of the shell section on a group")
      .def(
          "spring_stiffness",
          [](const Model& self, const std::string& name) {
            return Eigen::VectorXd(
                self.springs[static_cast<std::size_t>(spring_index(self, name))].stiffness);
          },
          py::arg("name"), "[kx, ky, kz, krx, kry, krz] in the spring axes [N/m, N m/rad]")
      .def(
          "set_spring_stiffness",
          [](Model& self, const std::string& name, const Eigen::VectorXd& stiffness) {
            CARBODY_REQUIRE(stiffness.size() == 6, "set_spring_stiffness('"
                                                       << name << "'): 6 values expected, got "
                                                       << stiffness.size());
            self.springs[static_cast<std::size_t>(spring_index(self, name))].stiffness = stiffness;
          },
          py::arg("name"), py::arg("stiffness"))
      .def(
          "point_mass",
          [](const Model& self, const std::string& name) {
            const PointMass& pm =
                self.point_masses[static_cast<std::size_t>(point_mass_index(self, name))];
            py::dict d;
            d["mass"] = pm.mass;
            d["inertia"] = Eigen::Matrix3d(pm.inertia);
            d["offset"] = Eigen::Vector3d(pm.offset);
            d["node_id"] = self.mesh.node_id(pm.node);
            return d;
          },
          py::arg("name"))
      .def(
          "set_point_mass",
          [](Model& self, const std::string& name, std::optional<double> mass,
             std::optional<Eigen::Matrix3d> inertia) {
            PointMass& pm =
                self.point_masses[static_cast<std::size_t>(point_mass_index(self, name))];
            if (mass) pm.mass = *mass;
            if (inertia) pm.inertia = *inertia;
          },
          py::arg("name"), py::arg("mass") = py::none(), py::arg("inertia") = py::none(),
          "mass [kg] and/or inertia tensor about the centre of mass [kg m^2]")
      .def("copy", [](const Model& self) { return std::make_shared<Model>(self); })
      .def(
          "validate", [](const Model& self) { validate(self); },
          "raises InputError listing every problem");

  m.def(
      "load_model",
      [](const std::string& path, const std::string& units) {
        return std::make_shared<Model>(read_model(path, units));
      },
      py::arg("path"), py::arg("units") = "SI",
      "read a .yaml model or a .inp / .bdf (.nas, .dat) deck; units of a deck: SI, mm-t-s, "
      "in-lbf-s (converted to SI)");

  py::class_<Solution>(m, "Solution", "modes of a band solve, certified by a Sturm count")
      .def_property_readonly("status", [](const Solution& s) { return s.outcome.status; })
      .def_property_readonly("ok", [](const Solution& s) { return s.outcome.ok(); })
      .def_property_readonly("message", [](const Solution& s) { return s.outcome.message; })
      .def_property_readonly("n_modes", [](const Solution& s) { return s.outcome.modal.n_modes(); })
      .def_property_readonly("frequencies", &Solution::frequencies, "[Hz], ascending")
      .def_property_readonly("omega2", [](const Solution& s) { return s.outcome.modal.omega2; })
      .def_property_readonly("shapes", &Solution::shapes,
                             "(n_modes, n_nodes, 6) mass-normalised, UX UY UZ RX RY RZ")
      .def_property_readonly("node_ids",
                             [](const Solution& s) {
                               Eigen::Matrix<long, Eigen::Dynamic, 1> ids(s.outcome.n_nodes);
                               for (int n = 0; n < s.outcome.n_nodes; ++n)
                                 ids(n) = s.model->mesh.node_id(n);
                               return ids;
                             })
      .def_property_readonly("labels", &Solution::labels,
                             "shape labels with their energy fraction, as in the mode table")
      .def_property_readonly(
          "label_fractions",
          [](const Solution& s) {
            Eigen::VectorXd f(static_cast<Eigen::Index>(s.outcome.labels.size()));
            for (Eigen::Index i = 0; i < f.size(); ++i)
              f(i) = s.outcome.labels[static_cast<std::size_t>(i)].fraction;
            return f;
          })
      .def_property_readonly(
          "shape_fractions",
          [](const Solution& s) {
            Eigen::MatrixXd f(static_cast<Eigen::Index>(s.outcome.labels.size()),
                              kNumShapeComponents);
            for (Eigen::Index i = 0; i < f.rows(); ++i)
              for (int c = 0; c < kNumShapeComponents; ++c)
                f(i, c) = s.outcome.labels[static_cast<std::size_t>(i)].components[c];
            return f;
          },
          "(n_modes, 8) energy shares, columns in the order of shape_component_names")
      .def_property_readonly(
          "generalized_mass",
          [](const Solution& s) { return s.outcome.participation.generalized_mass; })
      .def_property_readonly("participation_factors",
                             [](const Solution& s) { return s.outcome.participation.factors; })
      .def_property_readonly(
          "effective_mass",
          [](const Solution& s) { return s.outcome.participation.effective_mass; },
          "(n_modes, 6) x y z rx ry rz [kg, kg m^2]")
      .def_property_readonly(
          "effective_mass_fraction",
          [](const Solution& s) { return s.outcome.participation.cumulative_fraction; },
          "(n_modes, 6) cumulative effective-mass fractions")
      .def_property_readonly("residuals",
                             [](const Solution& s) { return s.outcome.modal.relative_residual; })
      .def_property_readonly("certificate", &Solution::certificate)
      .def_property_readonly("mass_properties",
                             [](const Solution& s) { return mass_properties_dict(s.outcome.mass); })
      .def("write", &write_solution, py::arg("out"),
           "write modes.csv, summary.json, quality.json, modes.vtu, modes.pvd and "
           "open_in_paraview.py into a directory, as `carbody solve --out` does");

  m.def("shape_component_names", []() {
    std::vector<std::string> names;
    for (const char* name : shape_component_names()) names.emplace_back(name);
    return names;
  });
  m.def("solve", &solve, py::arg("model"), py::kw_only(), py::arg("fmax") = py::none(),
        py::arg("max_modes") = py::none(), py::arg("verbose") = false,
        "all modes up to fmax [Hz] (default: the model's analysis.fmax), certified by a Sturm "
        "count; the options of `carbody solve`");
  m.def(
      "quality",
      [](const Model& model) {
        return json_to_python(quality_json_string(check_model_quality(model)));
      },
      py::arg("model"), "the mesh-quality report as `carbody quality` writes it (quality.json)");
  m.def("reduce", &reduce, py::arg("model"), py::kw_only(), py::arg("out") = "",
        py::arg("interface") = "", py::arg("output") = "", py::arg("fmax") = py::none(),
        py::arg("method") = "free", py::arg("orthonormalize") = true, py::arg("damping") = 0.02,
        py::arg("all_nodes") = false, py::arg("keep_grounded_springs") = false,
        py::arg("formats") = "mbdyn,sid,json", py::arg("verbose") = false,
        "reduced flexible body (`carbody reduce`); files in `out` when given");
  m.def("dva", &run_dva, py::arg("input"), py::kw_only(), py::arg("out"), py::arg("study") = false,
        py::arg("bending_modes") = 3, py::arg("rigid_modes") = true, py::arg("study_item") = "",
        py::arg("mode") = 0, py::arg("direction") = "z", py::arg("verbose") = false,
        "`carbody dva INPUT --out OUT`: returns the exit code and dva.json as a dict");
}
