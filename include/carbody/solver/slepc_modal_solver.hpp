#pragma once
/// The distributed eigensolver backend (built with PETSc/SLEPc, CARBODY_HAVE_PETSC): the same
/// requests, plan and Sturm certificate as solve_modal (modal_solver.hpp), on matrices whose rows
/// are distributed over the MPI ranks of PETSC_COMM_WORLD.
///
/// Method (SLEPc 3.18 users manual, Hernandez, Roman & Vidal, ACM TOMS 31 (2005) 351–362):
///  - eigenpairs: Krylov–Schur (EPSKRYLOVSCHUR) on the generalized Hermitian problem (EPS_GHEP)
///    with the spectral transformation shift-and-invert (STSINVERT) at σ < 0, the same shift as the
///    serial solver (initial_shift), its linear solves by the distributed MUMPS Cholesky (LDLᵀ,
///    SYM = 2) of K − σM (KSPPREONLY + PCCHOLESKY, MATSOLVERMUMPS), nev = the wanted modes + a
///    margin, the nev eigenvalues nearest σ (EPS_TARGET_MAGNITUDE), i.e. the lowest;
///  - the certificate: every Sturm count the plan needs (band ends, the gap above mode N) is the
///    inertia of a distributed MUMPS factorisation of K − sM (MatGetInertia, ICNTL(13) = 1 so the
///    root front is not factorised by ScaLAPACK, whose inertia is not computed), applied by the
///    same Certifier as the serial solver; a missing mode re-runs the eigensolve with a larger nev
///    (max_attempts runs);
///  - acceptance, as in the serial solver: the shift-invert residual ρ = ‖Cφ − θφ‖_M/(θ‖φ‖_M),
///    C = (K − σM)⁻¹M, with the eigensolver's own factor, ‖Kφ − ω²Mφ‖/‖Kφ‖ and max|ΦᵀMΦ − I|,
///    all computed in parallel (distributed products, reductions).
/// The returned modes are gathered on every rank, in the DofMap's equation order
/// (`original_equation`), mass-normalised with the serial sign rule, so that post-processing and
/// the writers see the same result as after a serial solve.
///
/// Memory: at most one factorisation is alive at a time. Each eigensolve's EPS (its Krylov basis
/// of ncv ≤ ModalOptions::max_basis_gb / (8n) columns over all ranks, its copy of K − σM and its
/// factor) is destroyed once its pairs and their shift-invert residuals are taken, before the
/// certificate's counts and the checks; a retry after a Sturm mismatch factorises again.
///
/// Limitations: spectrum slicing (SLEPc's EPSSetInterval) is built but its pairs miss the
/// acceptance limit (docs/distributed.md); the gathered modes (n × modes) are held on every rank.
#include <petscmat.h>

#include <carbody/core/modal_request.hpp>
#include <carbody/core/modal_result.hpp>
#include <carbody/solver/modal_solver.hpp>
#include <carbody/solver/sturm_count.hpp>
#include <vector>

namespace carbody {

/// K and M of the reduced system distributed by rows (PETSc MPISBAIJ, block size 1: the upper
/// triangle of each rank's contiguous block of rows), and the map from PETSc's row numbering to
/// the DofMap's equations. Not owning: the caller creates and destroys the matrices.
struct DistributedPencil {
  Mat K = nullptr;
  Mat M = nullptr;
  /// original_equation[i]: the DofMap equation of global PETSc row i (every rank holds it all).
  std::vector<int> original_equation;
};

/// Solves `request` on the distributed pencil, collectively (every rank of PETSC_COMM_WORLD calls
/// it with the same arguments and gets the same result). Never throws for a numerical outcome;
/// InputError for an invalid request or options.
ModalResult solve_modal_distributed(const DistributedPencil& pencil, const ModalRequest& request,
                                    const ModalOptions& options);

/// A PETSc call that must succeed: a non-zero error code becomes a NumericalError naming `what`
/// (PETSc has printed its traceback on stderr by then).
void check_petsc(PetscErrorCode code, const char* what);

/// Copies a distributed vector (PETSc row order) to every rank, in the DofMap's equation order.
class ModeGatherer {
 public:
  ModeGatherer(Vec like, const std::vector<int>& original_equation);
  ~ModeGatherer();
  ModeGatherer(const ModeGatherer&) = delete;
  ModeGatherer& operator=(const ModeGatherer&) = delete;
  void gather(Vec x, Eigen::Ref<Eigen::VectorXd> out);  ///< collective

 private:
  const std::vector<int>& m_original_equation;
  VecScatter m_scatter = nullptr;
  Vec m_all = nullptr;
};

/// Sets this rank's entries of `x` from `full` (DofMap equation order, every rank holds it all).
void scatter_local(const Eigen::Ref<const Eigen::VectorXd>& full, Vec x,
                   const std::vector<int>& original_equation);

/// The Sturm count ν(K − sM) of the distributed pencil (collective): the negative pivots of the
/// distributed MUMPS LDLᵀ (`out_of_core`: its factors on disk, ModalOptions::factor_out_of_core).
SturmCountResult distributed_sturm_count(const DistributedPencil& pencil, double shift_omega2,
                                         bool out_of_core = false);

}  // namespace carbody
