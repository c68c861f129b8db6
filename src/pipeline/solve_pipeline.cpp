#include <carbody/assembly/element_loop.hpp>
#include <carbody/core/atomic_file.hpp>
#include <carbody/core/error.hpp>
#include <carbody/core/process_memory.hpp>
#include <carbody/core/timing.hpp>
#include <carbody/io/bdf_reader.hpp>
#include <carbody/io/gmsh_reader.hpp>
#include <carbody/io/inp_reader.hpp>
#include <carbody/io/model_file.hpp>
#include <carbody/pipeline/solve_pipeline.hpp>
#include <carbody/post/mass_properties.hpp>
#include <carbody/post/modal_quantities.hpp>
#include <carbody/post/mode_labels.hpp>
#include <carbody/post/rigid_basis.hpp>
#include <carbody/quality/quality_output.hpp>
#include <carbody/reduction/static_condensation.hpp>
#include <carbody/solver/modal_solver.hpp>
#ifdef CARBODY_HAVE_PETSC
#include <carbody/distributed/distributed_system.hpp>
#include <carbody/distributed/petsc_session.hpp>
#endif
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace carbody {

namespace {

class Stopwatch {
 public:
  double lap() {
    const double seconds = seconds_since(m_last);
    m_last = Clock::now();
    return seconds;
  }

 private:
  Clock::time_point m_last = Clock::now();
};

}  // namespace

void apply_request_options(const SolveOptions& options, ModalRequest& request) {
  if (!options.modes && !options.fmin_hz && !options.fmax_hz && !options.max_modes) return;
  std::ostringstream given;
  if (options.modes) given << " --modes " << *options.modes;
  if (options.fmin_hz) given << " --fmin " << *options.fmin_hz;
  if (options.fmax_hz) given << " --fmax " << *options.fmax_hz;
  if (options.max_modes) given << " --max-modes " << *options.max_modes;
  const std::string overridden = request.asks() ? " over " + request.source.where : "";
  if (options.modes) request.n_modes = *options.modes;
  if (options.fmin_hz) request.f_low_hz = *options.fmin_hz;
  if (options.fmax_hz) request.f_high_hz = *options.fmax_hz;
  if (options.max_modes) request.max_modes = *options.max_modes;
  if (request.asks()) request.source = {"cli", given.str().substr(1) + overridden};
}

Model read_model(const std::string& path, const std::string& units) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const deck::UnitSystem unit_system = deck::unit_system(units);
  if (extension == ".yaml" || extension == ".yml") {
    CARBODY_REQUIRE(unit_system.name == "SI", path << ": a YAML model is in SI units; --units "
                                                   << units
                                                   << " applies to .inp and .bdf decks only");
    return read_model_file(path);
  }
  if (extension == ".inp") return read_inp(path, {unit_system});
  if (extension == ".bdf" || extension == ".nas" || extension == ".dat")
    return read_bdf(path, {unit_system});
  CARBODY_REQUIRE(false, path << ": unknown model file type '" << extension
                              << "' (expected .yaml, .yml, .inp, .bdf, .nas or .dat)");
  return {};
}

namespace {

/// The frequency below which a mode is rigid [Hz]: 1e-3 of the band's top, else of the highest
/// certificate point, else of kDefaultFmaxHz; and never above 1e-3 of the shift's frequency
/// √|σ|/2π, i.e. |ω²| ≤ 10⁻⁶ |σ|. The eigenpair check bounds a computed rigid mode's ω² by about
/// 10⁻⁸ |σ| (a shift-invert residual ≤ 10⁻⁸ puts θ = 1/(ω² − σ) within a relative 10⁻⁸) and the
/// solver reaches ~10⁻¹⁰ |σ|, so the cap keeps a margin of 10² over the check and 10⁴ over the
/// roundoff. It binds where the band's top or the certificate point is far above the modes: a
/// Nastran deck asking for every mode below 30 kHz of a cantilever whose first mode is 5.2 Hz
/// (shift at −3 kHz: 30 Hz without the cap, 3 Hz with it;
/// BdfReader.StickModelWithMasslessRotationsIsSolvedDenselyAndChecked), or a model whose next
/// mode is a rotation carrying only the mass floor (a cantilever with Nastran's translation-only
/// lumped mass: the point at 1.4·10⁷ Hz put its 780 Hz mode among the rigid ones). A shift σ > 0,
/// below the lowest mode of a supported body, caps the threshold as well. A band's shift is 0.1
/// (ModalOptions::shift_fraction) of its top, or of 25 Hz, so there the cap lowers the threshold
/// only for a band reaching above 2.5 Hz, to 10⁻⁴ of its top (0.0025 Hz for 25 Hz).
double rigid_threshold_hz(const ModalResult& modal) {
  double reference = kDefaultFmaxHz;
  if (modal.request.f_high_hz) {
    reference = *modal.request.f_high_hz;
  } else {
    double highest_point = 0.0;
    for (const CertificatePoint& point : modal.certificate)
      highest_point = std::max(highest_point, frequency_hz(point.omega2));
    if (highest_point > 0.0) reference = highest_point;
  }
  double threshold = 1e-3 * reference;
  if (modal.shift_omega2 != 0.0)
    threshold = std::min(threshold, 1e-3 * frequency_hz(std::abs(modal.shift_omega2)));
  return threshold;
}

/// Expands outcome.modal.modes (reduced equations of `dofs`) into outcome.nodal_modes
/// (DofMap::expand) and frees the reduced ones.
void expand_modes(const DofMap& dofs, SolveOutcome& outcome) {
  Eigen::MatrixXd& modes = outcome.modal.modes;
  outcome.nodal_modes.resize(static_cast<Eigen::Index>(kDofsPerNode) * dofs.n_nodes(),
                             modes.cols());
  for (Eigen::Index m = 0; m < modes.cols(); ++m)
    outcome.nodal_modes.col(m) = dofs.expand(modes.col(m));
  Eigen::MatrixXd().swap(modes);
}

void add_solver_timings(SolveOutcome& outcome) {
  outcome.timings.emplace_back("factorize", outcome.modal.timings.factorize);
  outcome.timings.emplace_back("lanczos", outcome.modal.timings.lanczos);
  outcome.timings.emplace_back("sturm", outcome.modal.timings.sturm);
  outcome.timings.emplace_back("verification", outcome.modal.timings.verification);
}

/// The eigensolve of the pencil condensed to the a-set of model.analysis.static_reduction
/// (reduction/static_condensation.hpp), its modes expanded to every equation; the certificate is
/// the condensed pencil's. A K_oo that is not positive definite ends as FactorizationFailed.
void solve_condensed(const Model& model, const DofMap& dofs, const AssembledSystem& system,
                     const ModalOptions& options, Stopwatch& clock, SolveOutcome& outcome) {
  const StaticReduction& reduction = model.analysis.static_reduction;
  const std::vector<int> retained = retained_equations(reduction, dofs, model.mesh);
  CondensedPencil pencil;
  try {
    pencil = condense(system.K, system.M, retained);
  } catch (const NumericalError& failure) {
    outcome.modal = ModalResult{};
    outcome.modal.request = model.analysis.request;
    outcome.modal.status = ModalStatus::FactorizationFailed;
    outcome.modal.message = reduction.source + ": " + failure.what();
    outcome.modal.modes.resize(dofs.n_equations(), 0);
    return;
  }
  outcome.timings.emplace_back("condense", clock.lap());
  outcome.warnings.push_back(
      "static reduction (" + reduction.source + "): " + std::to_string(pencil.retained.size()) +
      " of " + std::to_string(dofs.n_equations()) +
      " equations retained; the eigenpairs and their certificate are the condensed pencil's");
  outcome.modal = solve_modal(pencil.K, pencil.M, model.analysis.request, options);
  outcome.modal.modes = pencil.expand(outcome.modal.modes);
}

/// The request with a mode count above the model's number of finite eigenvalues capped at that
/// number. The n_floor massless equations got a small mass only so that M is positive definite
/// (assembly/assembler.hpp); with their true zero mass M has rank n − n_floor (exactly so for a
/// lumped M) and the pencil n − n_floor finite eigenvalues, the rest infinite. Nastran reports
/// only the finite ones (pyNastran HA144D: EIGR MGIV ND = 24 on 30 equations with 9 massless
/// rotations, 21 roots); the floor's own modes (10³ … 10⁵ × the highest finite one there) are
/// artefacts of the floor, and asking for them would put them into the certified set.
ModalRequest finite_roots(const ModalRequest& request, int n_equations, int n_floor,
                          std::vector<std::string>& warnings) {
  const int finite = n_equations - n_floor;
  if (n_floor == 0 || finite <= 0 || !request.n_modes || *request.n_modes <= finite) return request;
  ModalRequest capped = request;
  capped.n_modes = finite;
  warnings.push_back(std::to_string(*request.n_modes) + " modes asked (" + request.source.where +
                     "), but the model has only " + std::to_string(finite) +
                     " finite eigenvalues (" + std::to_string(n_equations) + " equations, " +
                     std::to_string(n_floor) + " of them massless): the " + std::to_string(finite) +
                     " are computed");
  return capped;
}

/// Prints (when `log`) the warnings added to `outcome` from index `first` on.
void print_warnings_from(const SolveOutcome& outcome, std::size_t first, bool log) {
  if (!log) return;
  for (std::size_t k = first; k < outcome.warnings.size(); ++k)
    std::cerr << "carbody: warning: " << outcome.warnings[k] << "\n";
}

/// Assembly, eigensolve and post-processing on one process.
void solve_serial(const Model& model, const DofMap& dofs, bool verbose, Stopwatch& clock,
                  SolveOutcome& outcome) {
  release_free_heap();
  const AssembledSystem system = assemble(model, dofs, model.analysis.mass);
  release_free_heap();
  outcome.n_mass_floor_dofs = system.n_mass_floor_dofs;
  outcome.mass = mass_properties(system.rigid_body_mass);
  outcome.timings.emplace_back("assemble", clock.lap());
  if (verbose) {
    std::cerr << "carbody: nnz(K) = " << system.K.nonZeros() << " (lower triangle), total mass "
              << outcome.mass.mass << " kg\n";
    if (system.n_mass_floor_dofs > 0) {
      std::cerr << "carbody: " << system.n_mass_floor_dofs
                << " massless DOF(s) got a small mass (see assembler.hpp)\n";
    }
  }
  ModalOptions options;
  options.shift_fraction = model.analysis.shift_fraction;
  options.verbose = verbose;
  const std::size_t warnings_before = outcome.warnings.size();
  if (model.analysis.static_reduction.active()) {
    solve_condensed(model, dofs, system, options, clock, outcome);
  } else {
    outcome.modal = solve_modal(system.K, system.M,
                                finite_roots(model.analysis.request, dofs.n_equations(),
                                             system.n_mass_floor_dofs, outcome.warnings),
                                options);
  }
  print_warnings_from(outcome, warnings_before, verbose);
  add_solver_timings(outcome);
  clock.lap();
  post_process(model, dofs, LowerTriangleOperator(system.K), LowerTriangleOperator(system.M),
               outcome);
  outcome.timings.emplace_back("post", clock.lap());
}

#ifdef CARBODY_HAVE_PETSC
/// The same over the MPI ranks (distributed/distributed_system.hpp, solver/slepc_modal_solver.hpp);
/// progress on rank 0 only.
void solve_distributed(const Model& model, const DofMap& dofs, bool verbose,
                       bool factor_out_of_core, Stopwatch& clock, SolveOutcome& outcome) {
  CARBODY_REQUIRE(PetscSession::active(),
                  "--backend slepc: PETSc is not initialised (the CLI starts it for this backend)");
  const bool log = verbose && PetscSession::rank() == 0;
  const EquationPartition partition = partition_equations(model, dofs);
  outcome.timings.emplace_back("partition", clock.lap());
  DistributedSystem system;
  assemble_distributed(model, dofs, model.analysis.mass, partition, system);
  outcome.n_mass_floor_dofs = system.n_mass_floor_dofs;
  outcome.mass = mass_properties(system.rigid_body_mass);
  outcome.timings.emplace_back("assemble", clock.lap());
  if (log) {
    std::cerr << "carbody: " << partition.n_ranks << " rank(s), METIS edge cut "
              << partition.cut_edges << "; nnz(K) = " << system.total_nonzeros
              << " (upper triangle, all ranks), total mass " << outcome.mass.mass << " kg\n";
  }
  ModalOptions options;
  options.shift_fraction = model.analysis.shift_fraction;
  options.verbose = log;
  options.factor_out_of_core = factor_out_of_core;
  // One shift: SLEPc's spectrum slicing (ModalOptions::allow_slicing) certifies its bands, but its
  // pairs miss the shift-invert residual limit (docs/distributed.md, Limitations).
  options.allow_slicing = false;
  const std::size_t warnings_before = outcome.warnings.size();
  outcome.modal = solve_modal_distributed(system.pencil,
                                          finite_roots(model.analysis.request, dofs.n_equations(),
                                                       system.n_mass_floor_dofs, outcome.warnings),
                                          options);
  print_warnings_from(outcome, warnings_before, log);
  add_solver_timings(outcome);
  clock.lap();
  post_process(model, dofs, DistributedOperator(system.pencil.K, partition.original_equation),
               DistributedOperator(system.pencil.M, partition.original_equation), outcome);
  outcome.timings.emplace_back("post", clock.lap());
  outcome.backend = "slepc";
  const double peak = peak_rss_gb();
  std::vector<double> peaks(static_cast<std::size_t>(partition.n_ranks), 0.0);
  MPI_Allgather(&peak, 1, MPI_DOUBLE, peaks.data(), 1, MPI_DOUBLE, PETSC_COMM_WORLD);
  // Every rank has run the same phases, in the same order: their seconds, gathered.
  const int n_phases = static_cast<int>(outcome.timings.size());
  std::vector<double> seconds, all_seconds(static_cast<std::size_t>(n_phases * partition.n_ranks));
  for (const auto& phase : outcome.timings) seconds.push_back(phase.second);
  MPI_Allgather(seconds.data(), n_phases, MPI_DOUBLE, all_seconds.data(), n_phases, MPI_DOUBLE,
                PETSC_COMM_WORLD);
  for (int r = 0; r < partition.n_ranks; ++r) {
    RankUsage usage;
    usage.rows = partition.first_row[r + 1] - partition.first_row[r];
    usage.peak_rss_gb = peaks[static_cast<std::size_t>(r)];
    for (int k = 0; k < n_phases; ++k)
      usage.timings.emplace_back(outcome.timings[static_cast<std::size_t>(k)].first,
                                 all_seconds[static_cast<std::size_t>(r * n_phases + k)]);
    if (static_cast<int>(outcome.modal.factor_per_rank.size()) == partition.n_ranks)
      usage.factor = outcome.modal.factor_per_rank[static_cast<std::size_t>(r)];
    outcome.ranks.push_back(usage);
  }
}
#endif

}  // namespace

void post_process(const Model& model, const DofMap& dofs, const SymmetricOperator& K,
                  const SymmetricOperator& M, SolveOutcome& outcome) {
  // Rigid modes: below rigid_threshold_hz, well under any flexible car-body mode and above the
  // roundoff level of computed rigid modes. The zero-frequency modes are rotated onto rigid-body
  // motions first (post/rigid_basis.hpp).
  const Eigen::MatrixXd rigid = rigid_body_fields(model.mesh, dofs, outcome.mass.center_of_mass);
  const double threshold_hz = rigid_threshold_hz(outcome.modal);
  rotate_rigid_modes(K, M, rigid, outcome.mass.inertia, std::pow(2.0 * kPi * threshold_hz, 2),
                     outcome.modal);
  const Eigen::MatrixXd M_rigid = M.apply(rigid);  // one product for both
  outcome.rigid =
      check_rigid_modes(K, rigid, M_rigid, outcome.modal, model.mesh, dofs, threshold_hz);
  outcome.participation = participation(M, outcome.modal.modes, rigid, M_rigid);
  expand_modes(dofs, outcome);
  outcome.labels = label_modes(model, outcome.nodal_modes);
}

void set_solve_status(SolveOutcome& outcome) {
  if (outcome.modal.status != ModalStatus::Converged) {
    outcome.status = solve_status(outcome.modal.status);
    outcome.message = outcome.modal.message;
  } else if (!outcome.rigid.ok) {
    outcome.status = SolveStatus::RigidModeMismatch;
    outcome.message = outcome.rigid.diagnosis;
  } else {
    outcome.status = SolveStatus::Ok;
  }
}

bool have_distributed_backend() {
#ifdef CARBODY_HAVE_PETSC
  return true;
#else
  return false;
#endif
}

SolveOutcome solve_model(const Model& model, bool verbose, Backend backend,
                         bool factor_out_of_core) {
  CARBODY_REQUIRE(!factor_out_of_core || backend == Backend::Slepc,
                  "--out-of-core: only the distributed backend has an out-of-core factor (use "
                  "--backend slepc)");
  SolveOutcome outcome;
  Stopwatch clock;
  outcome.model_file = model.source;
  outcome.input_units = model.input_units;
  outcome.reader_notes = model.notes;
  outcome.request = model.analysis.request;
  outcome.mass_scheme = model.analysis.mass;

  const DofMap dofs(model, active_dofs(model));
  outcome.n_nodes = model.mesh.n_nodes();
  outcome.n_equations = dofs.n_equations();
  outcome.n_fixed_dofs = dofs.n_fixed();
  outcome.n_dependent_dofs = dofs.n_dependent();
  outcome.n_inactive_dofs = dofs.n_inactive();
  outcome.warnings = dofs.warnings();
  outcome.timings.emplace_back("dofs", clock.lap());
  CARBODY_REQUIRE(dofs.n_equations() > 0,
                  model.source << ": the model has no free degrees of freedom");
  if (verbose) {
    std::cerr << "carbody: " << model.mesh.n_nodes() << " nodes, " << dofs.n_equations()
              << " equations (" << dofs.n_fixed() << " fixed, " << dofs.n_dependent()
              << " dependent, " << dofs.n_inactive() << " inactive DOFs removed)\n";
    print_warnings_from(outcome, 0, true);
    std::cerr << "carbody: assembling K and M\n";
  }
  CARBODY_REQUIRE(backend != Backend::Slepc || !model.analysis.static_reduction.active(),
                  model.analysis.static_reduction.source
                      << ": a static (Guyan) reduction is solved by the serial backend only");
  if (backend == Backend::Slepc) {
#ifdef CARBODY_HAVE_PETSC
    solve_distributed(model, dofs, verbose, factor_out_of_core, clock, outcome);
#else
    CARBODY_REQUIRE(false,
                    "--backend slepc: this build has no distributed backend (configure "
                    "with PETSc and SLEPc installed: tools/install-deps.sh)");
#endif
  } else {
    solve_serial(model, dofs, verbose, clock, outcome);
  }

  set_solve_status(outcome);
  return outcome;
}

quality::QualityReport check_model_quality(const Model& model) {
  std::vector<int> used;
  for (const auto& mass : model.point_masses) used.push_back(mass.node);
  for (const auto& spring : model.springs) {
    used.push_back(spring.node_a);
    if (spring.node_b != kGround) used.push_back(spring.node_b);
  }
  for (const auto& link : model.rigid_links) {
    used.push_back(link.master);
    used.insert(used.end(), link.nodes.begin(), link.nodes.end());
  }
  for (const auto& support : model.supports)
    used.insert(used.end(), support.nodes.begin(), support.nodes.end());
  for (const auto& support : model.skew_supports)
    used.insert(used.end(), support.nodes.begin(), support.nodes.end());
  quality::QualityReport report = quality::check_mesh_quality(model.mesh, {}, used);
  for (const auto& beam : model.beams) {
    quality::add_beam_orientation_check(report, model.mesh, model.mesh.groups()[beam.group].cells,
                                        beam.orientation);
  }
  return report;
}

int run_quality(const QualityOptions& options) {
  if (!options.out_dir.empty()) check_output_directory(options.out_dir);
  const std::string extension = std::filesystem::path(options.path).extension().string();
  quality::QualityReport report;
  if (extension == ".msh" || extension == ".geo") {
    report = quality::check_mesh_quality(read_gmsh_mesh(options.path));
  } else {
    report = check_model_quality(read_model(options.path));
  }
  quality::print_quality_report(report, std::cout);
  if (!options.out_dir.empty()) {
    prepare_output_directory(options.out_dir);
    quality::write_quality_json(report,
                                (std::filesystem::path(options.out_dir) / "quality.json").string());
  }
  return 0;
}

std::vector<std::string> write_solve_outputs(const std::string& out_dir, const Model& model,
                                             const quality::QualityReport& quality_report,
                                             SolveOutcome& outcome,
                                             const std::vector<std::string>& formats) {
  Stopwatch clock;
  prepare_output_directory(out_dir);
  OutputDirectory directory(out_dir);
  // The formats are independent (modes.unv is formatted while VTK compresses).
  write_formats_concurrently(solve_writers(), formats, SolveResults{model, outcome, quality_report},
                             directory);
  outcome.timings.emplace_back("output", clock.lap());
  const std::string summary = summary_json_text(outcome);
  directory.write("summary.json", [&](std::ostream& out) { out << summary << "\n"; });
  return directory.written();
}

namespace {

/// The process that prints and writes: rank 0 of a distributed run, the only one otherwise.
bool is_output_process() {
#ifdef CARBODY_HAVE_PETSC
  return PetscSession::rank() == 0;
#else
  return true;
#endif
}

}  // namespace

int run_solve(const SolveOptions& options) {
#ifdef CARBODY_HAVE_PETSC
  CARBODY_REQUIRE(options.backend == Backend::Slepc || PetscSession::size() == 1,
                  "--backend serial runs on one process; under mpirun use --backend slepc");
#endif
  const bool output_process = is_output_process();
  const bool verbose = !options.quiet && output_process;
  Stopwatch clock;
  if (verbose) std::cerr << "carbody: reading " << options.model_path << "\n";
  if (!options.out_dir.empty()) check_output_directory(options.out_dir);
  Model model = read_model(options.model_path, options.units);
  if (verbose) {
    for (const auto& note : model.notes)
      std::cerr << "carbody: " << model.source << ": " << note << "\n";
  }
  apply_request_options(options, model.analysis.request);
  validate(model);
  const double read_seconds = clock.lap();

  // Mesh quality first, so that nobody solves on a broken mesh unknowingly.
  const quality::QualityReport quality_report = check_model_quality(model);
  if (quality_report.status != quality::QualityStatus::Pass && verbose) {
    std::cerr << "carbody: warning: mesh quality " << quality::status_name(quality_report.status)
              << ":";
    for (const auto& summary : quality_report.metrics) {
      if (summary.n_fail + summary.n_warn == 0) continue;
      std::cerr << " " << quality::shell_metric_info(summary.metric).key << " (" << summary.n_fail
                << " fail, " << summary.n_warn << " warn)";
    }
    for (const auto& check : quality::mesh_check_summaries(quality_report)) {
      if (check.count > 0 && check.status != quality::QualityStatus::Pass)
        std::cerr << " " << check.key << " (" << check.count << ")";
    }
    std::cerr << "; run `carbody quality " << options.model_path << "` for the report\n";
  }
  const double quality_seconds = clock.lap();

  SolveOutcome outcome = solve_model(model, verbose, options.backend, options.factor_out_of_core);
  outcome.timings.insert(outcome.timings.begin(), {"quality", quality_seconds});
  outcome.timings.insert(outcome.timings.begin(), {"read", read_seconds});
  clock.lap();
  if (!options.out_dir.empty() && output_process)
    write_solve_outputs(options.out_dir, model, quality_report, outcome, options.formats);
  if (verbose) print_mode_table(std::cout, outcome);
  if (!outcome.ok())
    std::cerr << "carbody: " << to_string(outcome.status) << ": " << outcome.message << "\n";
  return outcome.ok() ? 0 : 3;
}

}  // namespace carbody
