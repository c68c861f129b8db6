// The distributed eigensolver backend: SLEPc Krylov–Schur with shift-and-invert on the distributed
// MUMPS factor, certified by distributed inertia counts (slepc_modal_solver.hpp).
#include <slepceps.h>

#include <algorithm>
#include <carbody/core/error.hpp>
#include <carbody/core/timing.hpp>
#include <carbody/solver/slepc_modal_solver.hpp>
#include <cmath>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>

#include "band_plan.hpp"
#include "certificate.hpp"
#include "modal_pairs.hpp"
#include "spectrum_slicing.hpp"

namespace carbody {

using namespace modal_detail;

namespace {

/// ICNTL(13) = 1: the root front is factorised by MUMPS itself, not ScaLAPACK, so the inertia of
/// the whole matrix is counted (PETSc refuses MatGetInertia in parallel otherwise).
/// ICNTL(24) = 1: null-pivot detection, reported as null pivots of a count.
void configure_mumps_for_inertia(PC pc) {
  Mat factor = nullptr;
  check_petsc(PCFactorSetUpMatSolverType(pc), "PCFactorSetUpMatSolverType");
  check_petsc(PCFactorGetMatrix(pc, &factor), "PCFactorGetMatrix");
  check_petsc(MatMumpsSetIcntl(factor, 13, 1), "MatMumpsSetIcntl(13)");
}

/// KSPPREONLY + PCCHOLESKY with MUMPS: one application of the factor per solve.
void use_mumps_cholesky(KSP ksp) {
  check_petsc(KSPSetType(ksp, KSPPREONLY), "KSPSetType");
  PC pc = nullptr;
  check_petsc(KSPGetPC(ksp, &pc), "KSPGetPC");
  check_petsc(PCSetType(pc, PCCHOLESKY), "PCSetType");
  check_petsc(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS), "PCFactorSetMatSolverType");
}

/// RAII owner of one PETSc object (`get`), destroyed by `Destroy` (MatDestroy, VecDestroy, …).
template <typename Handle, PetscErrorCode (*Destroy)(Handle*)>
struct Owned {
  Handle get = nullptr;
  Owned() = default;
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  ~Owned() { Destroy(&get); }
};
using OwnedMat = Owned<Mat, MatDestroy>;
using OwnedVec = Owned<Vec, VecDestroy>;
using OwnedKsp = Owned<KSP, KSPDestroy>;
using OwnedEps = Owned<EPS, EPSDestroy>;

/// Distributed vectors owned together.
struct OwnedVecs {
  std::vector<Vec> v;
  OwnedVecs() = default;
  OwnedVecs(const OwnedVecs&) = delete;
  OwnedVecs& operator=(const OwnedVecs&) = delete;
  OwnedVecs(OwnedVecs&& other) noexcept : v(std::move(other.v)) { other.v.clear(); }
  OwnedVecs& operator=(OwnedVecs&& other) noexcept {
    if (this != &other) {
      destroy();
      v = std::move(other.v);
      other.v.clear();
    }
    return *this;
  }
  ~OwnedVecs() { destroy(); }
  void destroy() {
    for (Vec& x : v) VecDestroy(&x);
    v.clear();
  }
};

/// Computed pairs: eigenvalues ascending, each with its distributed eigenvector (owned).
struct ComputedPairs {
  EigenPairs values;
  OwnedVecs vectors;
};

/// The converged pairs of the EPS's last solve, ascending.
ComputedPairs converged_pairs(EPS eps, Vec like) {
  PetscInt n_converged = 0;
  check_petsc(EPSGetConverged(eps, &n_converged), "EPSGetConverged");
  std::vector<std::pair<double, PetscInt>> order;
  for (PetscInt i = 0; i < n_converged; ++i) {
    PetscScalar value = 0.0, imaginary = 0.0;
    check_petsc(EPSGetEigenvalue(eps, i, &value, &imaginary), "EPSGetEigenvalue");
    order.emplace_back(PetscRealPart(value), i);
  }
  std::sort(order.begin(), order.end());
  ComputedPairs pairs;
  pairs.values.omega2.resize(static_cast<Index>(order.size()));
  for (std::size_t k = 0; k < order.size(); ++k) {
    pairs.values.omega2[static_cast<Index>(k)] = order[k].first;
    pairs.vectors.v.push_back(nullptr);
    check_petsc(VecDuplicate(like, &pairs.vectors.v.back()), "VecDuplicate");
    check_petsc(EPSGetEigenvector(eps, order[k].second, pairs.vectors.v.back(), nullptr),
                "EPSGetEigenvector");
  }
  return pairs;
}

/// The union of two sets of pairs, ascending (both are moved from).
ComputedPairs merged(ComputedPairs& a, ComputedPairs& b) {
  std::vector<std::pair<double, Vec>> all;
  for (ComputedPairs* set : {&a, &b}) {
    for (Index k = 0; k < set->values.size(); ++k)
      all.emplace_back(set->values.omega2[k], set->vectors.v[static_cast<std::size_t>(k)]);
    set->vectors.v.clear();
    set->values = EigenPairs{};
  }
  std::sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  ComputedPairs result;
  result.values.omega2.resize(static_cast<Index>(all.size()));
  for (std::size_t k = 0; k < all.size(); ++k) {
    result.values.omega2[static_cast<Index>(k)] = all[k].first;
    result.vectors.v.push_back(all[k].second);
  }
  return result;
}

/// MUMPS INFO(9) (factor entries; negative: millions), INFO(15) and INFO(16) (estimated and
/// allocated memory [MB]) of the KSP's factor on every rank, gathered to every rank.
std::vector<ModalResult::RankFactor> factor_per_rank(KSP ksp) {
  PetscMPIInt size = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  std::vector<double> all(3 * static_cast<std::size_t>(size), 0.0);
  PC pc = nullptr;
  Mat factor = nullptr;
  PetscInt info9 = 0, info15 = 0, info16 = 0;
  check_petsc(KSPGetPC(ksp, &pc), "KSPGetPC");
  check_petsc(PCFactorGetMatrix(pc, &factor), "PCFactorGetMatrix");
  check_petsc(MatMumpsGetInfo(factor, 9, &info9), "MatMumpsGetInfo(9)");
  check_petsc(MatMumpsGetInfo(factor, 15, &info15), "MatMumpsGetInfo(15)");
  check_petsc(MatMumpsGetInfo(factor, 16, &info16), "MatMumpsGetInfo(16)");
  const double local[3] = {info9 < 0 ? -1e6 * info9 : static_cast<double>(info9),
                           static_cast<double>(info15), static_cast<double>(info16)};
  MPI_Allgather(local, 3, MPI_DOUBLE, all.data(), 3, MPI_DOUBLE, PETSC_COMM_WORLD);
  std::vector<ModalResult::RankFactor> ranks(static_cast<std::size_t>(size));
  for (std::size_t r = 0; r < ranks.size(); ++r)
    ranks[r] = {all[3 * r], all[3 * r + 1], all[3 * r + 2]};
  return ranks;
}

}  // namespace

void check_petsc(PetscErrorCode code, const char* what) {
  if (code != 0)
    throw NumericalError(std::string("PETSc: ") + what + " failed (error " + std::to_string(code) +
                         ")");
}

ModeGatherer::ModeGatherer(Vec like, const std::vector<int>& original_equation)
    : m_original_equation(original_equation) {
  check_petsc(VecScatterCreateToAll(like, &m_scatter, &m_all), "VecScatterCreateToAll");
}

ModeGatherer::~ModeGatherer() {
  VecScatterDestroy(&m_scatter);
  VecDestroy(&m_all);
}

void ModeGatherer::gather(Vec x, Eigen::Ref<Eigen::VectorXd> out) {
  check_petsc(VecScatterBegin(m_scatter, x, m_all, INSERT_VALUES, SCATTER_FORWARD),
              "VecScatterBegin");
  check_petsc(VecScatterEnd(m_scatter, x, m_all, INSERT_VALUES, SCATTER_FORWARD), "VecScatterEnd");
  const PetscScalar* values = nullptr;
  check_petsc(VecGetArrayRead(m_all, &values), "VecGetArrayRead");
  for (std::size_t i = 0; i < m_original_equation.size(); ++i)
    out[m_original_equation[i]] = values[i];
  check_petsc(VecRestoreArrayRead(m_all, &values), "VecRestoreArrayRead");
}

void scatter_local(const Eigen::Ref<const Eigen::VectorXd>& full, Vec x,
                   const std::vector<int>& original_equation) {
  PetscInt first = 0, last = 0;
  check_petsc(VecGetOwnershipRange(x, &first, &last), "VecGetOwnershipRange");
  PetscScalar* local = nullptr;
  check_petsc(VecGetArray(x, &local), "VecGetArray");
  for (PetscInt r = first; r < last; ++r)
    local[r - first] = full[original_equation[static_cast<std::size_t>(r)]];
  check_petsc(VecRestoreArray(x, &local), "VecRestoreArray");
}

namespace {

/// The distributed MUMPS LDLᵀ of K − sM behind a KSPPREONLY solver: one application of the factor
/// per KSPSolve; `factor` is the MUMPS matrix (its inertia, its statistics).
struct ShiftedFactor {
  OwnedMat shifted;
  OwnedKsp ksp;
  Mat factor = nullptr;
  /// Factorises; `count`: with MUMPS' null-pivot detection (ICNTL(24)) for a Sturm count.
  ShiftedFactor(const DistributedPencil& pencil, double shift_omega2, bool count) {
    check_petsc(MatDuplicate(pencil.K, MAT_COPY_VALUES, &shifted.get), "MatDuplicate");
    check_petsc(MatAXPY(shifted.get, -shift_omega2, pencil.M, SAME_NONZERO_PATTERN), "MatAXPY");
    check_petsc(KSPCreate(PETSC_COMM_WORLD, &ksp.get), "KSPCreate");
    check_petsc(KSPSetOperators(ksp.get, shifted.get, shifted.get), "KSPSetOperators");
    use_mumps_cholesky(ksp.get);
    PC pc = nullptr;
    check_petsc(KSPGetPC(ksp.get, &pc), "KSPGetPC");
    configure_mumps_for_inertia(pc);
    check_petsc(PCFactorGetMatrix(pc, &factor), "PCFactorGetMatrix");
    if (count) check_petsc(MatMumpsSetIcntl(factor, 24, 1), "MatMumpsSetIcntl(24)");
    check_petsc(KSPSetUp(ksp.get), "KSPSetUp (MUMPS factorisation)");
  }
};

}  // namespace

SturmCountResult distributed_sturm_count(const DistributedPencil& pencil, double shift_omega2) {
  SturmCountResult result;
  try {
    const ShiftedFactor shifted(pencil, shift_omega2, true);
    PetscInt negative = 0, zero = 0, positive = 0;
    check_petsc(MatGetInertia(shifted.factor, &negative, &zero, &positive), "MatGetInertia");
    result.ok = true;
    result.negative_pivots = static_cast<int>(negative);
    result.null_pivots = static_cast<int>(zero);
  } catch (const NumericalError& error) {
    result.ok = false;
    result.message = error.what();
  }
  return result;
}

namespace {

/// Many modes in a counted band (the serial solver's slicing rule): SLEPc's spectrum slicing
/// (EPSSetInterval: Krylov–Schur slice by slice, each slice's shift factorised by MUMPS, whose
/// inertia bounds the slice), once; the certificate is the band's as for one shift.
bool slice_with_slepc(const ModalOptions& options, const BandPlan& plan, bool shift_from_band) {
  return options.allow_slicing && shift_from_band &&
         static_cast<double>(plan.wanted) > kSlicingThreshold * slice_size_of(options);
}

/// `result` with no modes, the status and message given.
ModalResult without_modes(ModalResult& result, ModalStatus status, const std::string& message) {
  const Index n = result.modes.rows();
  result.status = status;
  result.message = message;
  result.omega2.resize(0);
  result.modes.resize(n, 0);
  return result;
}

/// One EPSSolve with the `locked` pairs deflated, `nev` wanted in a basis of `ncv` (unless
/// `sliced`: spectrum slicing has its own dimensions), to `tolerance`; `n_solves` becomes the
/// operator applications of the KSP so far. Throws NumericalError for a failing call.
ComputedPairs run_eps(EPS eps, KSP ksp, Vec like, ComputedPairs& locked, bool sliced, Index nev,
                      Index ncv, double tolerance, int max_iterations, long& n_solves) {
  const Index n_locked = locked.values.size();
  if (n_locked > 0)
    check_petsc(EPSSetDeflationSpace(eps, static_cast<PetscInt>(n_locked), locked.vectors.v.data()),
                "EPSSetDeflationSpace");
  if (!sliced) check_petsc(EPSSetDimensions(eps, nev, ncv, PETSC_DEFAULT), "EPSSetDimensions");
  check_petsc(EPSSetTolerances(eps, tolerance, max_iterations), "EPSSetTolerances");
  check_petsc(EPSSolve(eps), "EPSSolve");
  ComputedPairs computed = converged_pairs(eps, like);
  PetscInt solves = 0;
  check_petsc(KSPGetTotalIterations(ksp, &solves), "KSPGetTotalIterations");
  n_solves = solves;
  return computed;
}

/// The shift for the N lowest from an estimate run's `pairs` (shift_for_lowest): when it moves,
/// `sigma` becomes it and the EPS's target; true then.
bool refine_target(EPS eps, const EigenPairs& pairs, const BandPlan& plan,
                   const ModalOptions& options, const ProgressLog& log, double& sigma) {
  const double refined = shift_for_lowest(sigma, pairs.omega2, plan.wanted, options.shift_fraction);
  if (refined == sigma) return false;
  log("shift refined from the estimate: sigma ", sigma, " -> ", refined);
  sigma = refined;
  check_petsc(EPSSetTarget(eps, sigma), "EPSSetTarget");
  return true;
}

/// Testing hook (ModalOptions::withhold_mode_for_testing): drops pair `withheld` of `found`.
void withhold_for_testing(int withheld, ComputedPairs& found) {
  if (withheld < 0 || withheld >= static_cast<int>(found.values.size())) return;
  VecDestroy(&found.vectors.v[static_cast<std::size_t>(withheld)]);
  found.vectors.v.erase(found.vectors.v.begin() + withheld);
  Eigen::VectorXd values(found.values.size() - 1);
  values << found.values.omega2.head(withheld), found.values.omega2.tail(values.size() - withheld);
  found.values.omega2 = values;
}

/// The whole band as one slice of the factor at σ.
ModalSlice band_slice(const ModalResult& result, double sigma, const Certifier& certifier,
                      Index kept, long n_solves) {
  ModalSlice slice;
  slice.shift_omega2 = sigma;
  slice.lower_omega2 = sigma;
  slice.upper_omega2 = certifier.certified_shift;
  slice.sturm_upper = certifier.certified_count;
  slice.n_modes = static_cast<int>(kept);
  slice.factorization = "mumps_distributed";
  slice.n_runs = result.n_attempts;
  slice.n_requested = result.n_requested;
  slice.n_solves = n_solves;
  slice.lanczos_seconds = result.timings.lanczos;
  return slice;
}

/// Creates `eps`: Krylov–Schur with shift-invert on a MUMPS Cholesky factor (its KSP in `ksp`): the
/// target σ, or with `sliced` SLEPc's spectrum slicing of [interval_low, interval_high] in slices
/// of `slice_size`. Throws NumericalError for a failing PETSc/SLEPc call.
void configure_eps(EPS& eps, const DistributedPencil& pencil, bool sliced, double sigma,
                   double interval_low, double interval_high, Index slice_size, KSP& ksp) {
  check_petsc(EPSCreate(PETSC_COMM_WORLD, &eps), "EPSCreate");
  check_petsc(EPSSetOperators(eps, pencil.K, pencil.M), "EPSSetOperators");
  check_petsc(EPSSetProblemType(eps, EPS_GHEP), "EPSSetProblemType");
  check_petsc(EPSSetType(eps, EPSKRYLOVSCHUR), "EPSSetType");
  ST st = nullptr;
  check_petsc(EPSGetST(eps, &st), "EPSGetST");
  check_petsc(STSetType(st, STSINVERT), "STSetType");
  check_petsc(STSetMatStructure(st, SAME_NONZERO_PATTERN), "STSetMatStructure");
  check_petsc(STGetKSP(st, &ksp), "STGetKSP");
  use_mumps_cholesky(ksp);
  if (sliced) {
    // The slices' factors need their inertia in parallel (ICNTL(13) = 1, as the counts).
    check_petsc(PetscOptionsSetValue(nullptr, "-st_mat_mumps_icntl_13", "1"),
                "PetscOptionsSetValue");
    check_petsc(EPSSetWhichEigenpairs(eps, EPS_ALL), "EPSSetWhichEigenpairs");
    check_petsc(EPSSetInterval(eps, interval_low, interval_high), "EPSSetInterval");
    check_petsc(EPSKrylovSchurSetDimensions(eps, static_cast<PetscInt>(slice_size), PETSC_DEFAULT,
                                            PETSC_DEFAULT),
                "EPSKrylovSchurSetDimensions");
  } else {
    check_petsc(EPSSetTarget(eps, sigma), "EPSSetTarget");
    check_petsc(EPSSetWhichEigenpairs(eps, EPS_TARGET_MAGNITUDE), "EPSSetWhichEigenpairs");
  }
  check_petsc(EPSSetPurify(eps, PETSC_FALSE), "EPSSetPurify");
  check_petsc(EPSSetFromOptions(eps), "EPSSetFromOptions");
}

/// max |ΦᵀMΦ − I| of the gathered `modes` against the distributed images M φ_j (`M_modes`).
double orthogonality_error(const DistributedPencil& pencil, const Eigen::MatrixXd& modes,
                           std::vector<Vec>& M_modes, Vec phi) {
  const Index kept = modes.cols();
  // max |ΦᵀMΦ − I| from the gathered modes' distributed images: φ_iᵀ(Mφ_j) by one reduction
  // per column (VecMDot of the scattered mode against all M φ_j).
  double gram_error = 0.0;
  std::vector<PetscScalar> dots(static_cast<std::size_t>(kept));
  for (Index i = 0; i < kept; ++i) {
    scatter_local(modes.col(i), phi, pencil.original_equation);
    if (kept > 0)
      check_petsc(VecMDot(phi, static_cast<PetscInt>(kept), M_modes.data(), dots.data()),
                  "VecMDot");
    for (Index j = 0; j < kept; ++j) {
      const double target = i == j ? 1.0 : 0.0;
      gram_error = std::max(gram_error, std::abs(PetscRealPart(dots[j]) - target));
    }
  }
  return gram_error;
}

/// The `kept` lowest pairs of `found`, normalised, their residuals and M-orthogonality measured
/// in parallel (timings.verification), gathered into result.modes (every rank). The residuals'
/// operator: the eigensolver's factor at σ (`ksp`), or after slicing (whose factors are at the
/// slices' interior shifts) a factor of its own at σ < 0. Throws NumericalError for a failing PETSc
/// call.
void verify_and_gather(const DistributedPencil& pencil, const ComputedPairs& found, Index kept,
                       double sigma, bool sliced, KSP ksp, ModalResult& result) {
  const auto verify_start = Clock::now();
  result.modes.setZero(static_cast<Index>(pencil.original_equation.size()), kept);
  result.relative_residual.resize(kept);
  result.shift_invert_residual.resize(kept);
  OwnedVec phi, K_phi, M_phi, work;
  check_petsc(MatCreateVecs(pencil.K, &phi.get, &K_phi.get), "MatCreateVecs");
  check_petsc(VecDuplicate(phi.get, &M_phi.get), "VecDuplicate");
  check_petsc(VecDuplicate(phi.get, &work.get), "VecDuplicate");
  result.omega2 = found.values.omega2.head(kept);
  std::optional<ShiftedFactor> below_spectrum;
  if (sliced) {
    below_spectrum.emplace(pencil, sigma, false);
    result.factor_per_rank = factor_per_rank(below_spectrum->ksp.get);
  }
  KSP residual_ksp = sliced ? below_spectrum->ksp.get : ksp;
  OwnedVecs M_owned;
  M_owned.v.assign(static_cast<std::size_t>(kept), nullptr);
  std::vector<Vec>& M_modes = M_owned.v;
  ModeGatherer gatherer(phi.get, pencil.original_equation);
  const double shift_scale = std::abs(sigma);
  for (Index j = 0; j < kept; ++j) {
    const double value = result.omega2[j];
    check_petsc(VecCopy(found.vectors.v[static_cast<std::size_t>(j)], phi.get), "VecCopy");
    check_petsc(MatMult(pencil.M, phi.get, M_phi.get), "MatMult");
    PetscScalar modal_mass = 0.0;
    check_petsc(VecDot(phi.get, M_phi.get, &modal_mass), "VecDot");
    if (PetscRealPart(modal_mass) > 0.0) {
      const double scale = 1.0 / std::sqrt(PetscRealPart(modal_mass));
      check_petsc(VecScale(phi.get, scale), "VecScale");
      check_petsc(VecScale(M_phi.get, scale), "VecScale");
    }
    // ρ = ‖Cφ − θφ‖_M / (|θ|‖φ‖_M), C = (K − σM)⁻¹M, θ = 1/(ω² − σ), with the EPS's factor.
    check_petsc(KSPSolve(residual_ksp, M_phi.get, work.get), "KSPSolve");
    const double theta = 1.0 / (value - sigma);
    check_petsc(VecAXPY(work.get, -theta, phi.get), "VecAXPY");
    check_petsc(MatMult(pencil.M, work.get, K_phi.get),
                "MatMult");  // K_phi as scratch: M(Cφ − θφ)
    PetscScalar residual_mass = 0.0;
    check_petsc(VecDot(work.get, K_phi.get, &residual_mass), "VecDot");
    result.shift_invert_residual[j] =
        std::sqrt(std::max(PetscRealPart(residual_mass), 0.0)) / std::abs(theta);
    // ‖Kφ − ω²Mφ‖ / max(‖Kφ‖, |ω²|‖Mφ‖, |σ|‖Mφ‖), as relative_residuals (modal_pairs.hpp).
    check_petsc(MatMult(pencil.K, phi.get, K_phi.get), "MatMult");
    PetscReal k_norm = 0.0, m_norm = 0.0, residual = 0.0;
    check_petsc(VecNorm(K_phi.get, NORM_2, &k_norm), "VecNorm");
    check_petsc(VecNorm(M_phi.get, NORM_2, &m_norm), "VecNorm");
    check_petsc(VecWAXPY(work.get, -value, M_phi.get, K_phi.get), "VecWAXPY");
    check_petsc(VecNorm(work.get, NORM_2, &residual), "VecNorm");
    const double scale =
        std::max({static_cast<double>(k_norm), std::abs(value) * m_norm, shift_scale * m_norm});
    result.relative_residual[j] = scale > 0.0 ? residual / scale : residual;
    check_petsc(VecDuplicate(M_phi.get, &M_modes[static_cast<std::size_t>(j)]), "VecDuplicate");
    check_petsc(VecCopy(M_phi.get, M_modes[static_cast<std::size_t>(j)]), "VecCopy");
    gatherer.gather(phi.get, result.modes.col(j));
    // Sign rule of mass_normalise on the gathered mode (the same on every rank).
    const bool flipped = [&] {
      Eigen::VectorXd copy = result.modes.col(j);
      orient_mode(result.modes.col(j));
      return copy.dot(result.modes.col(j)) < 0.0;
    }();
    if (flipped) check_petsc(VecScale(M_modes[static_cast<std::size_t>(j)], -1.0), "VecScale");
  }
  result.max_orthogonality_error = orthogonality_error(pencil, result.modes, M_modes, phi.get);
  result.max_residual = kept > 0 ? result.relative_residual.maxCoeff() : 0.0;
  result.max_shift_invert_residual = kept > 0 ? result.shift_invert_residual.maxCoeff() : 0.0;
  result.timings.verification += seconds_since(verify_start);
}

}  // namespace

ModalResult solve_modal_distributed(const DistributedPencil& pencil, const ModalRequest& asked,
                                    const ModalOptions& options) {
  const ModalRequest request = checked_request(asked, options);
  PetscInt rows = 0, columns = 0;
  check_petsc(MatGetSize(pencil.K, &rows, &columns), "MatGetSize");
  const Index n = rows;
  CARBODY_REQUIRE(static_cast<Index>(pencil.original_equation.size()) == n,
                  "solve_modal_distributed: " << pencil.original_equation.size()
                                              << " equation numbers for " << n << " rows");
  const ProgressLog log(options.verbose);

  ModalResult result;
  result.request = request;
  result.modes.resize(n, 0);
  auto finish_empty = [&](ModalStatus status, const std::string& message) {
    return without_modes(result, status, message);
  };
  BandPlan plan = initial_plan(request);
  result.sturm_shift_omega2 = plan.omega2_high;
  log("distributed modal solve (SLEPc Krylov-Schur, MUMPS): ", describe(request), " (",
      request.source.where, "); n=", n);

  const CountFunction counted_sturm = timed_count(
      [&](double shift) { return distributed_sturm_count(pencil, shift); }, result.timings.sturm);
  std::string notes;
  const NoteFunction null_pivot_note = null_pivot_noter(notes);
  if (const auto early = count_before_solve(request, n, options, counted_sturm, null_pivot_note,
                                            log, plan, result, notes))
    return finish_empty(early->status, early->message);
  const bool shift_from_band = plan.band_counted && !plan.gap;
  double sigma = initial_shift(request, plan, options);
  result.shift_omega2 = sigma;
  const Index slice_size = slice_size_of(options);
  const bool sliced = slice_with_slepc(options, plan, shift_from_band);
  const double interval_low = std::isfinite(plan.omega2_low) ? plan.omega2_low : sigma;

  OwnedEps eps;
  KSP ksp = nullptr;
  try {
    configure_eps(eps.get, pencil, sliced, sigma, interval_low, plan.omega2_high, slice_size, ksp);
  } catch (const NumericalError& error) {
    return finish_empty(ModalStatus::FactorizationFailed, error.what());
  }

  Certifier certifier(plan, request.f_high_hz.has_value(), n, counted_sturm, null_pivot_note, log,
                      notes);
  Verdict verdict = Verdict::Missing;
  // Retries lock the pairs found and deflate them (EPSSetDeflationSpace): a single-vector Krylov
  // space finds one direction per distinct eigenvalue in exact arithmetic, so the missing copies
  // of a repeated eigenvalue (rigid modes, symmetric pairs) are found in the deflated space.
  ComputedPairs locked, found;
  long n_solves = 0;
  bool last_run_converged = true;
  // The N lowest: a first run at the trial shift, to a loose tolerance, estimates the band of the
  // wanted modes; the shift is then refined as in the serial solver (shift_for_lowest).
  bool estimating = !shift_from_band;
  constexpr double kEstimateTolerance = 1e-4;
  OwnedVec like;
  check_petsc(MatCreateVecs(pencil.K, &like.get, nullptr), "MatCreateVecs");
  for (int attempt = 1; attempt <= options.max_attempts; ++attempt) {
    result.n_attempts = attempt;
    const Index n_locked = locked.values.size();
    const Index need = std::max({plan.wanted - n_locked, certifier.missing, Index{1}});
    const Index margin = std::max(need / 10, Index{4}) << (attempt - 1);
    const Index nev = std::min(need + margin, n - n_locked);
    const Index ncv = std::min(std::max(2 * nev + 1, nev + 20), n - n_locked);
    result.n_requested = static_cast<int>(nev);
    log("attempt ", attempt, estimating ? " (estimate)" : "", ": nev=", nev, ", ncv=", ncv,
        ", sigma=", sigma, ", ", n_locked, " locked");
    const auto start = Clock::now();
    ComputedPairs computed;
    try {
      computed = run_eps(eps.get, ksp, like.get, locked, sliced, nev, ncv,
                         estimating ? kEstimateTolerance : options.tolerance,
                         options.max_iterations, n_solves);
    } catch (const NumericalError& error) {
      result.timings.lanczos += seconds_since(start);
      return finish_empty(ModalStatus::FactorizationFailed, error.what());
    }
    result.timings.lanczos += seconds_since(start);
    last_run_converged = computed.values.size() >= nev;
    log("attempt ", attempt, estimating ? " (estimate)" : "", ": ", computed.values.size(),
        " converged pairs, ", n_solves, " operator applications in all");
    if (estimating) {
      estimating = false;
      if (refine_target(eps.get, computed.values, plan, options, log, sigma))
        result.shift_omega2 = sigma;
      result.n_estimate_operator_applications = static_cast<int>(n_solves);
      --attempt;  // the estimate is not an attempt of the certificate
      continue;
    }
    found = merged(locked, computed);
    withhold_for_testing(options.withhold_mode_for_testing, found);
    verdict = certifier.apply(found.values, sigma);
    if (verdict != Verdict::Missing || sliced) break;  // slicing: SLEPc's own inertia bounds
    log("certificate: ", certifier.failure, " Retrying with the ", found.values.size(),
        " pairs found locked.");
    if (attempt < options.max_attempts) std::swap(locked, found);
  }
  result.n_operator_applications = static_cast<int>(n_solves);
  if (!sliced) result.factor_per_rank = factor_per_rank(ksp);
  result.eigensolver = sliced ? "SLEPc Krylov-Schur, spectrum slicing (MUMPS inertia)"
                              : "SLEPc Krylov-Schur (MUMPS shift-invert)";
  record_certificate(result, plan, certifier, verdict);

  // Accepted pairs: normalised, checked and gathered in parallel.
  const Index kept = std::min(certifier.accepted_count, found.values.size());
  try {
    verify_and_gather(pencil, found, kept, sigma, sliced, ksp, result);
  } catch (const NumericalError& error) {
    return finish_empty(ModalStatus::NotConverged, error.what());
  }
  result.slices.push_back(band_slice(result, sigma, certifier, kept, n_solves));

  std::ostringstream message;
  describe_outcome(message, result, plan, certifier, verdict, kept, n, last_run_converged);
  drop_below_band(result, plan.count_low);
  return finish_result(std::move(result), message, notes, log);
}

}  // namespace carbody
