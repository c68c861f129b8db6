#pragma once
/// Modal solver: the eigenpairs K φ = ω² M φ a ModalRequest asks for (core/modal_request.hpp: the
/// N lowest, a band [f_low, f_high], or the N lowest in a band), certified by Sturm counts taken
/// only where the request needs them:
///  - the N lowest: solve first, then one count in the gap between mode N and N + 1 (= N; when
///    mode N is one copy of a repeated eigenvalue, above the whole cluster), plus the count at
///    f_low when the band has a lower end (the modes below it are computed and dropped);
///  - a band: counts at both ends; the count at the top comes first when the band holds many
///    modes (it sizes the slices) or its cap cannot bind, else it is made after the solve when the
///    band's top is reached before mode N + 1;
///  - shift for the N lowest: a trial σ, refined only when the first cycle of the run shows it far
///    below the band the N + 1 lowest modes occupy (shift_for_lowest in modal_solver.cpp): then σ
///    is placed from that band's top as for a band request and the factor recomputed.
/// Below: the band solve all requests reduce to (f_low = −∞, top = fmax).
///
/// Method: shift-invert Lanczos — a block Krylov–Schur (block_krylov_schur.hpp; ModalOptions::
/// krylov, default) or Spectra's SymGEigsShiftSolver (KrylovMethod::SpectraLanczos) — on a CHOLMOD
/// supernodal LLᵀ of K − σM.
/// σ < 0 so that K − σM is SPD also for a free-free (singular K) model. Trap (STYLE.md):
/// shift-invert at σ = 0 on a free model fails or invents modes. Band coverage: the number of
/// eigenvalues below (2π fmax)² is first counted by the inertia of K − ω²max M (MUMPS LDLᵀ, see
/// sturm_count.hpp); the solver then requests that many modes (+ a margin), and the certificate
/// checks that the modes found below fmax equal the count; on a mismatch it retries with a larger
/// subspace, then fails with Status::SturmMismatch. When max_modes binds before fmax, the count is
/// taken between the last reported mode and the next one (it still proves nothing below was missed)
/// and `capped` is true.
///
/// Many modes: spectrum slicing (Grimes, Lewis & Simon, SIAM J. Matrix Anal. Appl. 15 (1994)
/// 228–272; Code_Aster CALC_MODES 'BANDE'; SLEPc spectrum slicing). When the count N exceeds
/// ~1.5 slices (ModalOptions::slice_modes), the band is cut into slices (b_k, b_{k+1}], each solved
/// by its own shift-invert Lanczos with a basis sized for the slice, not for N:
///  - the eigensolver in a slice is a block Krylov–Schur (block_krylov_schur.hpp, block solves of
///    block_size vectors) or, with KrylovMethod::SpectraLanczos, Spectra's single-vector Lanczos;
///  - slice 1 uses the CHOLMOD LLᵀ at σ₀ < 0 as above;
///  - every later slice uses σ_k = b_k, a boundary placed in a gap of the modes already found, and
///    the MUMPS LDLᵀ of the indefinite K − b_k M (MumpsShiftInvert): one factorisation gives both
///    its inertia ν(b_k) — the exact count below b_k — and the slice's operator;
///  - slice k is certified when the modes found in (b_k, b_{k+1}) number ν(b_{k+1}) − ν(b_k); the
///    last boundary is fmax (count N), so the slices together carry the same certificate;
///  - modes found in the slices below are deflated, so repeated eigenvalues and modes at a boundary
///    are found once; a slice with missing modes is re-run (own shift refactorised, found modes
///    deflated, new start vector) up to max_attempts, then the result is SturmMismatch.
/// One factor is alive at a time (each is freed before the next factorisation).
///
/// Inputs: K, M in the reduced (free-DOF) space, LOWER triangle CSC, M positive definite.
#include <Eigen/Dense>
#include <carbody/core/modal_request.hpp>
#include <carbody/core/modal_result.hpp>
#include <carbody/core/types.hpp>
#include <string>
#include <vector>

namespace carbody {

/// The Krylov eigensolver of the modal solver (ModalOptions::krylov).
enum class KrylovMethod {
  BlockKrylovSchur,  ///< block_krylov_schur.hpp, ModalOptions::block_size vectors per block solve
  SpectraLanczos,    ///< Spectra's SymGEigsShiftSolver, single-vector shift-invert Lanczos
};

struct ModalOptions {
  /// The band of solve_modal_band only ([−∞, fmax_hz], at most max_modes modes); solve_modal
  /// takes a ModalRequest instead and ignores both.
  double fmax_hz = kDefaultFmaxHz;
  int max_modes = kDefaultMaxModes;
  /// Shift σ = −(2π shift_fraction fmax)² [rad²/s²] for the shift-invert factorisation.
  /// Measured on the 204k-DOF coach (59 modes ≤ 25 Hz, block Krylov–Schur, solver_bench with
  /// `analysis: shift_fraction` in the model file): 0.1 → 42 block solves, 9.8 s Krylov; 0.3 → 44,
  /// 10.3 s; 0.6 → 48, 11.5 s; 1.0 → 57, 13.6 s; 0.05 and 0.03 → 42 as 0.1, with a higher residual
  /// floor (max ‖Kφ − ω²Mφ‖/‖Kφ‖ 6e-8 and 1.5e-7 against 1.5e-8: K − σM nearer singular)
  /// (validation/BENCHMARKS.md).
  double shift_fraction = 0.1;
  double tolerance = 1e-10;  ///< Krylov convergence: ‖Cx − θx‖_M ≤ tolerance·|θ| per Ritz pair
  int max_iterations = 1000;  ///< restarts per Lanczos run
  int max_attempts = 3;       ///< subspace enlargements after a Sturm mismatch
  bool verbose = true;        ///< progress on stderr
  /// Spectrum slicing (see above): used when allowed and the number of modes wanted exceeds
  /// 1.5 × the slice size. false: always one shift (the single-slice solver).
  bool allow_slicing = true;
  /// Modes certified per slice; 0 = automatic (modal_solver.cpp, kAutoSliceModes).
  int slice_modes = 0;
  /// Krylov eigensolver (single shift and inside every slice). The block Krylov–Schur's p-vector
  /// block solves cost several times less per vector than Spectra's one triangular solve per step
  /// (94k-DOF shell box, 222 modes, one shared-machine run: 173 s against 248 s;
  /// validation/BENCHMARKS.md). Spectra is also the fallback when the block basis does not fit.
  KrylovMethod krylov = KrylovMethod::BlockKrylovSchur;
  int block_size = 8;  ///< vectors per block solve of the block Krylov–Schur (≥ 1)
  /// Upper bound on the block Krylov basis [GB] (n × (ncv + p) doubles): at millions of DOF the
  /// basis is sized by memory, not by 2 × the mode count (modal_solver.cpp, block_basis_columns).
  double max_basis_gb = 4.0;
  /// Models with at most this many equations are solved densely (LAPACK through Eigen's
  /// GeneralizedSelfAdjointEigenSolver on K, M), with the same certificate.
  int dense_max_equations = 0;
  /// Distributed backend only: MUMPS keeps its factors on disk (out-of-core, ICNTL(22) = 1) in
  /// $MUMPS_OOC_TMPDIR (else /tmp): the in-core memory of a factorisation falls to its fronts'
  /// working storage, at the cost of reading the factor from disk (or the page cache) in every
  /// solve. For bodies whose factor does not fit in the ranks' memory (docs/distributed.md).
  /// The serial backend has no out-of-core factor and rejects it.
  bool factor_out_of_core = false;
  /// Testing only (distributed backend): the computed pair with this index (0-based, ascending) is
  /// withheld from the certificate in every attempt, as if the eigensolver had missed it; a test
  /// shows that the Sturm certificate then fails. −1: none.
  int withhold_mode_for_testing = -1;
};

/// Solves `request` (core/modal_request.hpp; an empty request is the default band) as described
/// above. Never throws for a numerical outcome: see `status`; InputError for an invalid request.
ModalResult solve_modal(const SparseMatrix& K, const SparseMatrix& M, const ModalRequest& request,
                        const ModalOptions& options);

/// solve_modal for the band [−∞, options.fmax_hz] with at most options.max_modes modes.
ModalResult solve_modal_band(const SparseMatrix& K, const SparseMatrix& M,
                             const ModalOptions& options);

/// Shift-invert residuals ρ = ‖Cφ − θφ‖_M / (θ‖φ‖_M), C = (K − σM)⁻¹M, θ = 1/(ω² − σ), of given
/// pairs (columns of `modes`), with a CHOLMOD factor of K − σM (σ below the spectrum, K − σM SPD;
/// NumericalError otherwise). For an exact eigenvector of eigenvalue λ paired with a value ω²,
/// ρ = |ω² − λ| / (λ − σ).
Eigen::VectorXd shift_invert_residuals(const SparseMatrix& K, const SparseMatrix& M, double sigma,
                                       const Eigen::VectorXd& omega2, const Eigen::MatrixXd& modes);

/// Relative residuals ‖Kφ − ω²Mφ‖/‖Kφ‖ and the M-orthonormality error of computed pairs.
void compute_modal_residuals(const SparseMatrix& K, const SparseMatrix& M, ModalResult& result);

}  // namespace carbody
