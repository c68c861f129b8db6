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

/// ICNTL(22) = 1: MUMPS writes the factors to disk (ModalOptions::factor_out_of_core).
void configure_mumps_out_of_core(Mat factor, bool out_of_core) {
  check_petsc(MatMumpsSetIcntl(factor, 22, out_of_core ? 1 : 0), "MatMumpsSetIcntl(22)");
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
  void reset() { Destroy(&get); }  ///< destroys the object now (get becomes null)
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

/// Computed pairs: eigenvalues ascending, each with its distributed eigenvector (owned) and, once
/// checked against the factor it was computed with, its shift-invert residual.
struct ComputedPairs {
  EigenPairs values;
  OwnedVecs vectors;
  Eigen::VectorXd shift_invert_residual;  ///< ρ per pair (shift_invert_residuals); empty before
  /// Removes pair k (its vector destroyed).
  void erase(Index k) {
    const auto at = static_cast<std::size_t>(k);
    VecDestroy(&vectors.v[at]);
    vectors.v.erase(vectors.v.begin() + static_cast<std::ptrdiff_t>(at));
    auto without = [k](const Eigen::VectorXd& x) {
      if (x.size() == 0) return x;
      Eigen::VectorXd y(x.size() - 1);
      y << x.head(k), x.tail(x.size() - 1 - k);
      return y;
    };
    values.omega2 = without(values.omega2);
    shift_invert_residual = without(shift_invert_residual);
  }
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

/// The union of two sets of pairs, ascending (both are moved from; their residuals, where both
/// have them, go with the pairs).
ComputedPairs merged(ComputedPairs& a, ComputedPairs& b) {
  struct Pair {
    double omega2;
    Vec vector;
    double residual;
  };
  std::vector<Pair> all;
  const bool checked = a.shift_invert_residual.size() == a.values.size() &&
                       b.shift_invert_residual.size() == b.values.size();
  for (ComputedPairs* set : {&a, &b}) {
    for (Index k = 0; k < set->values.size(); ++k)
      all.push_back({set->values.omega2[k], set->vectors.v[static_cast<std::size_t>(k)],
                     checked ? set->shift_invert_residual[k] : 0.0});
    set->vectors.v.clear();
    set->values = EigenPairs{};
    set->shift_invert_residual.resize(0);
  }
  std::sort(all.begin(), all.end(),
            [](const Pair& x, const Pair& y) { return x.omega2 < y.omega2; });
  ComputedPairs result;
  const auto count = static_cast<Index>(all.size());
  result.values.omega2.resize(count);
  if (checked) result.shift_invert_residual.resize(count);
  for (Index k = 0; k < count; ++k) {
    const Pair& pair = all[static_cast<std::size_t>(k)];
    result.values.omega2[k] = pair.omega2;
    result.vectors.v.push_back(pair.vector);
    if (checked) result.shift_invert_residual[k] = pair.residual;
  }
  return result;
}

/// ρ_j = ‖Cφ_j − θ_jφ_j‖_M / (|θ_j| ‖φ_j‖_M), C = (K − σM)⁻¹M, θ_j = 1/(ω²_j − σ), of every pair,
/// with the factor of K − σM behind `ksp` (the acceptance test of modal_pairs.hpp, in parallel).
Eigen::VectorXd shift_invert_residuals(KSP ksp, Mat M, const ComputedPairs& pairs, double sigma) {
  const Index count = pairs.values.size();
  Eigen::VectorXd rho(count);
  if (count == 0) return rho;
  OwnedVec M_phi, work, M_work;
  check_petsc(VecDuplicate(pairs.vectors.v[0], &M_phi.get), "VecDuplicate");
  check_petsc(VecDuplicate(M_phi.get, &work.get), "VecDuplicate");
  check_petsc(VecDuplicate(M_phi.get, &M_work.get), "VecDuplicate");
  for (Index j = 0; j < count; ++j) {
    Vec phi = pairs.vectors.v[static_cast<std::size_t>(j)];
    check_petsc(MatMult(M, phi, M_phi.get), "MatMult");
    PetscScalar mass = 0.0, residual_mass = 0.0;
    check_petsc(VecDot(phi, M_phi.get, &mass), "VecDot");
    check_petsc(KSPSolve(ksp, M_phi.get, work.get), "KSPSolve");
    const double theta = 1.0 / (pairs.values.omega2[j] - sigma);
    check_petsc(VecAXPY(work.get, -theta, phi), "VecAXPY");
    check_petsc(MatMult(M, work.get, M_work.get), "MatMult");
    check_petsc(VecDot(work.get, M_work.get, &residual_mass), "VecDot");
    const double norm = std::sqrt(std::max(PetscRealPart(mass), 0.0));
    rho[j] = std::sqrt(std::max(PetscRealPart(residual_mass), 0.0)) /
             (std::abs(theta) * (norm > 0.0 ? norm : 1.0));
  }
  return rho;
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
  ShiftedFactor(const DistributedPencil& pencil, double shift_omega2, bool count,
                bool out_of_core) {
    check_petsc(MatDuplicate(pencil.K, MAT_COPY_VALUES, &shifted.get), "MatDuplicate");
    check_petsc(MatAXPY(shifted.get, -shift_omega2, pencil.M, SUBSET_NONZERO_PATTERN), "MatAXPY");
    check_petsc(KSPCreate(PETSC_COMM_WORLD, &ksp.get), "KSPCreate");
    check_petsc(KSPSetOperators(ksp.get, shifted.get, shifted.get), "KSPSetOperators");
    use_mumps_cholesky(ksp.get);
    PC pc = nullptr;
    check_petsc(KSPGetPC(ksp.get, &pc), "KSPGetPC");
    configure_mumps_for_inertia(pc);
    check_petsc(PCFactorGetMatrix(pc, &factor), "PCFactorGetMatrix");
    if (count) check_petsc(MatMumpsSetIcntl(factor, 24, 1), "MatMumpsSetIcntl(24)");
    configure_mumps_out_of_core(factor, out_of_core);
    check_petsc(KSPSetUp(ksp.get), "KSPSetUp (MUMPS factorisation)");
  }
};

}  // namespace

namespace {

/// How the eigensolve is set up: one shift σ, or spectrum slicing over [low, high] in slices of
/// slice_size modes; the factors in-core or out-of-core.
struct EpsSetup {
  bool sliced = false;
  Index slice_size = 0;
  double interval_low = 0.0, interval_high = 0.0;  ///< [rad²/s²], slicing only
  bool out_of_core = false;
};

/// A Krylov–Schur EPS for K φ = ω² M φ with shift-and-invert at σ on the distributed MUMPS
/// Cholesky (slepc_modal_solver.hpp); `ksp`: its linear solver.
void create_eps(const DistributedPencil& pencil, double sigma, const EpsSetup& setup, OwnedEps& eps,
                KSP& ksp) {
  check_petsc(EPSCreate(PETSC_COMM_WORLD, &eps.get), "EPSCreate");
  check_petsc(EPSSetOperators(eps.get, pencil.K, pencil.M), "EPSSetOperators");
  check_petsc(EPSSetProblemType(eps.get, EPS_GHEP), "EPSSetProblemType");
  check_petsc(EPSSetType(eps.get, EPSKRYLOVSCHUR), "EPSSetType");
  ST st = nullptr;
  check_petsc(EPSGetST(eps.get, &st), "EPSGetST");
  check_petsc(STSetType(st, STSINVERT), "STSetType");
  // M's pattern is a subset of K's (the roundoff entries dropped). K − σM is formed in K itself
  // and K restored after each solve (ST_MATMODE_INPLACE: no copy of K; K comes back up to
  // roundoff, ~1e-16 relative).
  check_petsc(STSetMatStructure(st, SUBSET_NONZERO_PATTERN), "STSetMatStructure");
  check_petsc(STSetMatMode(st, ST_MATMODE_INPLACE), "STSetMatMode");
  check_petsc(STGetKSP(st, &ksp), "STGetKSP");
  use_mumps_cholesky(ksp);
  // The ST's factor exists only once the EPS is set up: its MUMPS controls go through the
  // options database (prefix st_).
  check_petsc(
      PetscOptionsSetValue(nullptr, "-st_mat_mumps_icntl_22", setup.out_of_core ? "1" : "0"),
      "PetscOptionsSetValue");
  if (setup.sliced) {
    // The slices' factors need their inertia in parallel (ICNTL(13) = 1, as the counts).
    check_petsc(PetscOptionsSetValue(nullptr, "-st_mat_mumps_icntl_13", "1"),
                "PetscOptionsSetValue");
    check_petsc(EPSSetWhichEigenpairs(eps.get, EPS_ALL), "EPSSetWhichEigenpairs");
    check_petsc(EPSSetInterval(eps.get, setup.interval_low, setup.interval_high), "EPSSetInterval");
    check_petsc(EPSKrylovSchurSetDimensions(eps.get, static_cast<PetscInt>(setup.slice_size),
                                            PETSC_DEFAULT, PETSC_DEFAULT),
                "EPSKrylovSchurSetDimensions");
  } else {
    check_petsc(EPSSetTarget(eps.get, sigma), "EPSSetTarget");
    check_petsc(EPSSetWhichEigenpairs(eps.get, EPS_TARGET_MAGNITUDE), "EPSSetWhichEigenpairs");
  }
  check_petsc(EPSSetPurify(eps.get, PETSC_FALSE), "EPSSetPurify");
  check_petsc(EPSSetFromOptions(eps.get), "EPSSetFromOptions");
}

}  // namespace

SturmCountResult distributed_sturm_count(const DistributedPencil& pencil, double shift_omega2,
                                         bool out_of_core) {
  SturmCountResult result;
  try {
    const ShiftedFactor shifted(pencil, shift_omega2, true, out_of_core);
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

/// The first `kept` pairs of `found` (mass-normalised in place, their distributed vectors freed
/// as they are gathered): ω², the relative residuals ‖Kφ − ω²Mφ‖ / max(‖Kφ‖, |ω²|‖Mφ‖, |σ|‖Mφ‖),
/// max |ΦᵀMΦ − I| and the modes gathered on every rank, in the DofMap's equation order, into
/// `result` (collective; NumericalError from PETSc).
void check_and_gather(const DistributedPencil& pencil, ComputedPairs& found, Index kept,
                      double sigma, Vec like, ModalResult& result) {
  const Index n = static_cast<Index>(pencil.original_equation.size());
  result.modes.setZero(n, kept);
  result.relative_residual.resize(kept);
  OwnedVec K_phi, M_phi, work;
  check_petsc(MatCreateVecs(pencil.K, &K_phi.get, &M_phi.get), "MatCreateVecs");
  check_petsc(VecDuplicate(M_phi.get, &work.get), "VecDuplicate");
  result.omega2 = found.values.omega2.head(kept);
  OwnedVecs M_owned;
  M_owned.v.assign(static_cast<std::size_t>(kept), nullptr);
  std::vector<Vec>& M_modes = M_owned.v;
  ModeGatherer gatherer(like, pencil.original_equation);
  const double shift_scale = std::abs(sigma);
  for (Index j = 0; j < kept; ++j) {
    const double value = result.omega2[j];
    Vec& phi = found.vectors.v[static_cast<std::size_t>(j)];
    check_petsc(MatMult(pencil.M, phi, M_phi.get), "MatMult");
    PetscScalar modal_mass = 0.0;
    check_petsc(VecDot(phi, M_phi.get, &modal_mass), "VecDot");
    if (PetscRealPart(modal_mass) > 0.0) {
      const double scale = 1.0 / std::sqrt(PetscRealPart(modal_mass));
      check_petsc(VecScale(phi, scale), "VecScale");
      check_petsc(VecScale(M_phi.get, scale), "VecScale");
    }
    // ‖Kφ − ω²Mφ‖ / max(‖Kφ‖, |ω²|‖Mφ‖, |σ|‖Mφ‖), as relative_residuals (modal_pairs.hpp).
    check_petsc(MatMult(pencil.K, phi, K_phi.get), "MatMult");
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
    gatherer.gather(phi, result.modes.col(j));
    check_petsc(VecDestroy(&phi), "VecDestroy");  // gathered: the distributed copy goes
    // Sign rule of mass_normalise on the gathered mode (the same on every rank).
    const bool flipped = [&] {
      Eigen::VectorXd copy = result.modes.col(j);
      orient_mode(result.modes.col(j));
      return copy.dot(result.modes.col(j)) < 0.0;
    }();
    if (flipped) check_petsc(VecScale(M_modes[static_cast<std::size_t>(j)], -1.0), "VecScale");
  }
  found.vectors.destroy();
  // max |ΦᵀMΦ − I| from the gathered modes' distributed images: φ_iᵀ(Mφ_j) by one reduction
  // per column (VecMDot of the scattered mode against all M φ_j).
  double gram_error = 0.0;
  std::vector<PetscScalar> dots(static_cast<std::size_t>(kept));
  for (Index i = 0; i < kept; ++i) {
    scatter_local(result.modes.col(i), work.get, pencil.original_equation);
    check_petsc(VecMDot(work.get, static_cast<PetscInt>(kept), M_modes.data(), dots.data()),
                "VecMDot");
    for (Index j = 0; j < kept; ++j) {
      const double target = i == j ? 1.0 : 0.0;
      gram_error = std::max(gram_error, std::abs(PetscRealPart(dots[j]) - target));
    }
  }
  result.max_orthogonality_error = gram_error;
}

}  // namespace

// long-function: the certificate's attempt loop (estimate, eigensolve, free the EPS, count,
// retry with the pairs locked) shares one state — plan, Certifier, locked pairs, shift, EPS —
// across its steps; the steps that stand alone are the functions above and band_plan.hpp's.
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
    result.status = status;
    result.message = message;
    result.omega2.resize(0);
    result.modes.resize(n, 0);
    return result;
  };
  BandPlan plan = initial_plan(request);
  result.sturm_shift_omega2 = plan.omega2_high;
  log("distributed modal solve (SLEPc Krylov-Schur, MUMPS): ", describe(request), " (",
      request.source.where, "); n=", n);

  const CountFunction counted_sturm = timed_count(
      [&](double shift) {
        return distributed_sturm_count(pencil, shift, options.factor_out_of_core);
      },
      result.timings.sturm);
  std::string notes;
  const NoteFunction null_pivot_note = null_pivot_noter(notes);
  if (const auto early = count_before_solve(request, n, options, counted_sturm, null_pivot_note,
                                            log, plan, result, notes))
    return finish_empty(early->status, early->message);
  const bool shift_from_band = plan.band_counted && !plan.gap;
  double sigma = initial_shift(request, plan, options);
  result.shift_omega2 = sigma;
  // Many modes in a counted band (the serial solver's slicing rule): SLEPc's spectrum slicing
  // (EPSSetInterval: Krylov–Schur slice by slice, each slice's shift factorised by MUMPS, whose
  // inertia bounds the slice), once; the certificate is the band's as for one shift.
  const Index slice_size = slice_size_of(options);
  const bool sliced = options.allow_slicing && shift_from_band &&
                      static_cast<double>(plan.wanted) > kSlicingThreshold * slice_size;
  const double interval_low = std::isfinite(plan.omega2_low) ? plan.omega2_low : sigma;

  const EpsSetup setup{sliced, slice_size, interval_low, plan.omega2_high,
                       options.factor_out_of_core};
  OwnedEps eps;
  KSP ksp = nullptr;
  try {
    create_eps(pencil, sigma, setup, eps, ksp);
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
  long n_solves = 0;            // operator applications of every EPS so far
  long n_solves_destroyed = 0;  // … of the EPSs already destroyed
  bool last_run_converged = true;
  // The N lowest: a first run at the trial shift, to a loose tolerance, estimates the band of the
  // wanted modes; the shift is then refined as in the serial solver (shift_for_lowest).
  bool estimating = !shift_from_band;
  constexpr double kEstimateTolerance = 1e-4;
  OwnedVec like;
  check_petsc(MatCreateVecs(pencil.K, &like.get, nullptr), "MatCreateVecs");
  const double column_gb = 8.0 * static_cast<double>(n) / 1e9;  // one basis column, all ranks
  for (int attempt = 1; attempt <= options.max_attempts; ++attempt) {
    result.n_attempts = attempt;
    const Index n_locked = locked.values.size();
    const Index need = std::max({plan.wanted - n_locked, certifier.missing, Index{1}});
    const Index margin = std::max(need / 10, Index{4}) << (attempt - 1);
    const Index nev = std::min(need + margin, n - n_locked);
    // ARPACK's ncv ≥ 2 nev, within the basis budget (as the serial block basis), not below nev
    // + 16.
    const auto budget = static_cast<Index>(options.max_basis_gb / column_gb);
    const Index ncv = std::min(
        std::max(std::min(std::max(2 * nev + 1, nev + 20), budget), nev + 16), n - n_locked);
    result.n_requested = static_cast<int>(nev);
    log("attempt ", attempt, estimating ? " (estimate)" : "", ": nev=", nev, ", ncv=", ncv,
        ", sigma=", sigma, ", ", n_locked, " locked");
    const auto start = Clock::now();
    ComputedPairs computed;
    try {
      if (!eps.get) create_eps(pencil, sigma, setup, eps, ksp);
      if (n_locked > 0)
        check_petsc(
            EPSSetDeflationSpace(eps.get, static_cast<PetscInt>(n_locked), locked.vectors.v.data()),
            "EPSSetDeflationSpace");
      if (!sliced)
        check_petsc(EPSSetDimensions(eps.get, nev, ncv, PETSC_DEFAULT), "EPSSetDimensions");
      check_petsc(EPSSetTolerances(eps.get, estimating ? kEstimateTolerance : options.tolerance,
                                   options.max_iterations),
                  "EPSSetTolerances");
      check_petsc(EPSSolve(eps.get), "EPSSolve");
      computed = converged_pairs(eps.get, like.get);
      PetscInt solves = 0;
      check_petsc(KSPGetTotalIterations(ksp, &solves), "KSPGetTotalIterations");
      n_solves = n_solves_destroyed + solves;
      if (!estimating && !sliced) {
        // Checked against this run's factor, which is freed below. K has been restored
        // (ST_MATMODE_INPLACE): the factor of K − σM is kept as it is, not recomputed from K.
        check_petsc(KSPSetReusePreconditioner(ksp, PETSC_TRUE), "KSPSetReusePreconditioner");
        computed.shift_invert_residual = shift_invert_residuals(ksp, pencil.M, computed, sigma);
        result.factor_per_rank = factor_per_rank(ksp);
      }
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
      const double refined =
          shift_for_lowest(sigma, computed.values.omega2, plan.wanted, options.shift_fraction);
      if (refined != sigma) {
        log("shift refined from the estimate: sigma ", sigma, " -> ", refined);
        sigma = refined;
        result.shift_omega2 = sigma;
        check_petsc(EPSSetTarget(eps.get, sigma), "EPSSetTarget");
      }
      result.n_estimate_operator_applications = static_cast<int>(n_solves);
      --attempt;  // the estimate is not an attempt of the certificate
      continue;
    }
    // The EPS (basis, copy of K − σM, factor) goes before the certificate's counts factorise.
    n_solves_destroyed = n_solves;
    eps.reset();
    ksp = nullptr;
    found = merged(locked, computed);
    const int withheld = options.withhold_mode_for_testing;
    if (withheld >= 0 && withheld < static_cast<int>(found.values.size())) found.erase(withheld);
    verdict = certifier.apply(found.values, sigma);
    if (verdict != Verdict::Missing || sliced) break;  // slicing: SLEPc's own inertia bounds
    log("certificate: ", certifier.failure, " Retrying with the ", found.values.size(),
        " pairs found locked.");
    if (attempt < options.max_attempts) std::swap(locked, found);
  }
  result.n_operator_applications = static_cast<int>(n_solves);
  result.eigensolver = sliced ? "SLEPc Krylov-Schur, spectrum slicing (MUMPS inertia)"
                              : "SLEPc Krylov-Schur (MUMPS shift-invert)";
  record_certificate(result, plan, certifier, verdict);

  // Accepted pairs: normalised, checked and gathered in parallel.
  const Index kept = std::min(certifier.accepted_count, found.values.size());
  const auto verify_start = Clock::now();
  try {
    if (sliced) {
      // The slices' factors are at their interior shifts: the residuals' operator is a factor
      // of its own at σ < 0.
      const ShiftedFactor below_spectrum(pencil, sigma, false, options.factor_out_of_core);
      result.factor_per_rank = factor_per_rank(below_spectrum.ksp.get);
      found.shift_invert_residual =
          shift_invert_residuals(below_spectrum.ksp.get, pencil.M, found, sigma);
    }
    result.shift_invert_residual = found.shift_invert_residual.head(kept);
    check_and_gather(pencil, found, kept, sigma, like.get, result);
  } catch (const NumericalError& error) {
    return finish_empty(ModalStatus::NotConverged, error.what());
  }
  result.max_residual = kept > 0 ? result.relative_residual.maxCoeff() : 0.0;
  result.max_shift_invert_residual = kept > 0 ? result.shift_invert_residual.maxCoeff() : 0.0;
  result.timings.verification += seconds_since(verify_start);
  result.slices.push_back(
      whole_band_slice(result, certifier, sigma, kept, "mumps_distributed", n_solves));

  std::ostringstream message;
  describe_outcome(message, result, plan, certifier, verdict, kept, n, last_run_converged);
  drop_below_band(result, plan.count_low);
  return finish_result(std::move(result), message, notes, log);
}

}  // namespace carbody
