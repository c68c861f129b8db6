#pragma once
/// One Krylov run of the modal solver on a factor of K − σM (private to src/solver/): the block
/// Krylov–Schur of block_krylov_schur.hpp or Spectra's single-vector Lanczos, with locked modes
/// deflated; only converged pairs come out, as ω² ascending.
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <carbody/core/process_memory.hpp>
#include <carbody/core/timing.hpp>
#include <carbody/solver/block_krylov_schur.hpp>
#include <functional>
#include <memory>

#include "modal_pairs.hpp"

namespace carbody::modal_detail {

using Index = Eigen::Index;

using MassProduct = Spectra::SparseSymMatProd<double, Eigen::Lower>;

/// Deterministic start vector (uniform in [−½, ½]); a new seed per attempt gives a new Krylov
/// space.
Eigen::VectorXd start_vector(Index n, unsigned seed);

/// Shift-invert operator with the locked modes Φ (M-orthonormal) deflated: y = P (K − σM)⁻¹ x with
/// P = I − Φ Φᵀ M. Spectra applies it to M x, so the Lanczos operator is P C, C = (K − σM)⁻¹ M;
/// for exact eigenvectors P C = C P, P C is M-self-adjoint, keeps the other eigenpairs of C and
/// maps span Φ to θ = 0 (ω² = ∞ after Spectra's back-transformation), so they are never selected
/// again. The factor is the one already computed at σ: set_shift() only checks that σ is the same.
/// Inverse: CholmodShiftInvert (σ < 0, SPD) or MumpsShiftInvert (interior shift, indefinite).
template <typename Inverse>
class DeflatedShiftInvert {
 public:
  using Scalar = double;
  DeflatedShiftInvert(const Inverse& inverse, const SparseMatrix& M, const Eigen::MatrixXd& locked,
                      double sigma)
      : m_inverse(inverse), m_M(M), m_locked(locked), m_sigma(sigma), m_mass_times(M.rows()) {}
  Index rows() const { return m_inverse.rows(); }
  Index cols() const { return m_inverse.cols(); }
  void set_shift(double sigma) {
    CARBODY_ASSERT(sigma == m_sigma);
    (void)sigma;
  }
  void perform_op(const double* x_in, double* y_out) const {
    m_inverse.perform_op(x_in, y_out);
    project(y_out);
  }
  /// v ← (I − Φ Φᵀ M) v.
  void project(double* v_data) const {
    if (m_locked.cols() == 0) return;
    Eigen::Map<Eigen::VectorXd> v(v_data, rows());
    m_mass_times.noalias() = m_M.selfadjointView<Eigen::Lower>() * v;
    const Eigen::VectorXd coefficients = m_locked.transpose() * m_mass_times;
    v.noalias() -= m_locked * coefficients;
  }

 private:
  const Inverse& m_inverse;
  const SparseMatrix& m_M;
  const Eigen::MatrixXd& m_locked;
  double m_sigma;
  mutable Eigen::VectorXd m_mass_times;
};

/// Outcome of one Spectra run: only the converged pairs are returned.
struct LanczosRun {
  EigenPairs pairs;
  bool all_converged = false;  ///< Spectra CompInfo::Successful
  bool non_finite = false;     ///< NaN/Inf Ritz values (M not positive definite?)
  std::string error;
  double lanczos_seconds = 0.0;
  Index n_restarts = 0;
  bool no_room = false;  ///< the block basis does not fit in the (deflated) space: not run
  bool stopped = false;  ///< stopped after the first cycle by run_block's `stop_after_first_cycle`
};

/// Name of the Krylov eigensolver selected by the options (ModalResult::eigensolver).
std::string eigensolver_name(const ModalOptions& options);

/// Columns of a block Krylov–Schur basis for nev wanted pairs with blocks of p: ncv =
/// max(2.5 nev, nev + 2p) + p, but the basis (ncv + p columns of n doubles) is held within
/// max_basis_gb, down to nev + 2p: at 3.7M DOF one column is 29 MB, and 2.5 × 80 of them would
/// not fit next to the factor in 24 GB. A smaller ncv costs restarts, not accuracy. Measured on the
/// coach at 176k DOF (58 modes, nev 63, p = 8; block solves / Lanczos s): ncv = 2 nev + p 52 /
/// 15.0 s, 2.5 nev + p 45 / 12.6 s, 3 nev + p 49 / 14.1 s (fewer restarts, longer
/// orthogonalisation); p = 16 needs more vectors (560 at 2.5 nev), p = 4 more block solves (77).
Index block_basis_columns(Index nev, Index p, Index n, double max_basis_gb);

/// One block Krylov–Schur run (block_krylov_schur.hpp) on the factor `inverse` at `shift`, wanted
/// side above the shift, with `deflated` projected out; the converged pairs as ω² = shift + 1/θ
/// (ascending). The run ends when the `required` pairs nearest above the shift have converged
/// (0: all nev). `no_room` when the basis and the deflated vectors would not fit in the space.
/// `stop_after_first_cycle` (may be empty) sees the first cycle's Ritz values as ω², ascending,
/// converged or not; true ends the run there with `stopped` and no pairs.
template <typename Inverse>
LanczosRun run_block(
    const Inverse& inverse, const SparseMatrix& M, const Eigen::MatrixXd& deflated, Index nev,
    Index required, double shift, unsigned seed, const ModalOptions& options,
    const ProgressLog& log,
    const std::function<bool(const Eigen::VectorXd& omega2)>& stop_after_first_cycle = {}) {
  LanczosRun run;
  const Index n = M.rows();
  BlockKrylovSchurOptions block;
  block.block_size = options.block_size;
  block.nev = nev;
  block.required = required;
  block.ncv = block_basis_columns(nev, block.block_size, n, options.max_basis_gb);
  block.tolerance = options.tolerance;
  block.max_restarts = options.max_iterations;
  block.seed = seed;
  block.side = SpectrumSide::Above;
  const auto start_clock = Clock::now();
  block.on_cycle = [&](int cycle, Index converged, Index wanted) {
    log("  cycle ", cycle + 1, ": ", converged, " of ", wanted, " required Ritz pairs converged, ",
        seconds_since(start_clock), " s, RSS ", current_rss_gb(), " GB");
  };
  if (stop_after_first_cycle) {
    block.stop_after_first_cycle = [&](const Eigen::VectorXd& theta) {
      // Wanted side first (θ > 0, descending: ω² ascending); the others are far from the shift.
      Eigen::Index above = 0;
      while (above < theta.size() && theta[above] > 0.0) ++above;
      Eigen::VectorXd omega2(above);
      for (Eigen::Index j = 0; j < above; ++j) omega2[j] = shift + 1.0 / theta[j];
      return stop_after_first_cycle(omega2);
    };
  }
  if (block.ncv + block.block_size + deflated.cols() > n) {
    run.no_room = true;
    return run;
  }
  log("block Krylov-Schur: nev=", nev, " (", required > 0 ? required : nev,
      " required), ncv=", block.ncv, ", block ", block.block_size, ", ", deflated.cols(),
      " deflated");
  BlockKrylovSchurResult block_run;
  try {
    block_run = block_krylov_schur(inverse, M, deflated, block);
  } catch (const std::exception& error) {
    run.error = std::string("block Krylov-Schur failed: ") + error.what();
  }
  run.lanczos_seconds = seconds_since(start_clock);
  run.all_converged = block_run.converged && !block_run.breakdown;
  run.stopped = block_run.stopped;
  run.n_restarts = block_run.n_restarts;
  log("  ", block_run.n_restarts, " restarts, ", block_run.n_block_solves, " block solves (",
      block_run.n_solved_vectors, " vectors): solves ", block_run.solve_seconds,
      " s, orthogonalisation ", block_run.orthogonalise_seconds, " s, Rayleigh-Ritz/restarts ",
      block_run.restart_seconds, " s");
  if (run.stopped) return run;
  const Index count = block_run.theta.size();
  run.pairs.omega2.resize(count);
  for (Index j = 0; j < count; ++j) {
    run.pairs.omega2[j] = shift + 1.0 / block_run.theta[j];
    if (!std::isfinite(run.pairs.omega2[j])) run.non_finite = true;
  }
  // θ descending on the Above side: ω² ascending already.
  run.pairs.modes = std::move(block_run.vectors);
  run.pairs.modes.conservativeResize(n, count);
  return run;
}

template <typename OpType>
LanczosRun run_lanczos(OpType& op, const SparseMatrix& M, Index nev, Index ncv, double sigma,
                       const Eigen::VectorXd& start, const ModalOptions& options,
                       const ProgressLog& log) {
  using Solver = Spectra::SymGEigsShiftSolver<OpType, MassProduct, Spectra::GEigsMode::ShiftInvert>;
  LanczosRun run;
  MassProduct mass(M);
  std::unique_ptr<Solver> eigs;
  try {
    // The constructor calls op.set_shift(σ): the deflated operator only checks that σ is the
    // shift of the factor the caller computed.
    eigs = std::make_unique<Solver>(op, mass, nev, ncv, sigma);
  } catch (const std::exception& error) {
    run.error = std::string("Spectra setup failed: ") + error.what();
    return run;
  }
  log("Lanczos: nev=", nev, ", ncv=", ncv);

  const auto lanczos_start = Clock::now();
  try {
    eigs->init(start.data());
    eigs->compute(Spectra::SortRule::LargestMagn, options.max_iterations, options.tolerance,
                  Spectra::SortRule::SmallestAlge);
    run.all_converged = eigs->info() == Spectra::CompInfo::Successful;
    run.n_restarts = eigs->num_iterations();
    const Eigen::VectorXd values = eigs->eigenvalues();
    const Eigen::MatrixXd vectors = eigs->eigenvectors();
    std::vector<Index> finite;
    for (Index j = 0; j < values.size(); ++j) {
      if (std::isfinite(values[j]) && vectors.col(j).allFinite())
        finite.push_back(j);
      else
        run.non_finite = true;
    }
    run.pairs.omega2.resize(static_cast<Index>(finite.size()));
    run.pairs.modes.resize(M.rows(), static_cast<Index>(finite.size()));
    for (std::size_t j = 0; j < finite.size(); ++j) {
      run.pairs.omega2[static_cast<Index>(j)] = values[finite[j]];
      run.pairs.modes.col(static_cast<Index>(j)) = vectors.col(finite[j]);
    }
  } catch (const std::exception& error) {
    run.error = std::string("Lanczos failed: ") + error.what();
  }
  run.lanczos_seconds = seconds_since(lanczos_start);
  return run;
}

}  // namespace carbody::modal_detail
