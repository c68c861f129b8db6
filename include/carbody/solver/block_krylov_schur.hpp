#pragma once
/// Thick-restart block Lanczos (symmetric block Krylov–Schur) for the shift-invert operator
/// C = (K − σM)⁻¹ M in the M-inner product: C x = θ x ⇔ K x = ω² M x with θ = 1/(ω² − σ).
///
/// Why a block method (measured, docs/reference/PERFORMANCE.md and tools/bench/solver_bench.cpp):
/// on shell-like matrices one supernodal triangular solve with 16 right-hand sides costs 4–5× less
/// per vector than 16 single solves, and the single-vector Lanczos of Spectra spends most of its
/// time in those single solves. A block of p vectors is expanded per step (one block solve),
/// orthogonalised with BLAS-3 products, and a repeated eigenvalue of multiplicity ≤ p is resolved
/// in exact arithmetic (a single-vector Krylov space holds one direction per distinct eigenvalue).
///
/// Method (Stewart, "A Krylov–Schur algorithm for large eigenproblems", SIAM J. Matrix Anal.
/// Appl. 23 (2001) 601–614, symmetric case = thick-restart Lanczos, Wu & Simon, SIAM J. Matrix
/// Anal. Appl. 22 (2000) 602–616; block form as in Zhou & Saad, "Block Krylov–Schur method for
/// large symmetric eigenvalue problems", Numer. Algorithms 47 (2008) 341–359). With V_m (n × m)
/// M-orthonormal and U the next block (n × p):
///     C V_m = V_m H_m + U F,   H_m = V_mᵀ M C V_m symmetric,  F (p × m).          (1)
///  - Expansion: W = C U = (K − σM)⁻¹ (M U) by one block solve; W is M-orthogonalised against the
///    deflated vectors D and [V_m U] by classical Gram–Schmidt, twice ("twice is enough"), a third
///    time when a column lost more than 99 % of its M-norm; the coefficients are the new columns of
///    H. W = Q R (modified Gram–Schmidt in the M-inner product, twice); a column without a new
///    direction is replaced by a random vector orthogonal to everything (its row of R is zero).
///  - Rayleigh–Ritz: H_m = Y Θ Yᵀ; the Ritz pair (θ_i, V_m y_i) has the M-norm residual
///    ‖C x − θ x‖_M = ‖F y_i‖₂ (from (1)); converged when ‖F y_i‖ ≤ tolerance·|θ_i|.
///  - Thick restart: keep the k most wanted Ritz vectors, V_k ← V_m Y_k, H_k ← diag(Θ_k),
///    F ← F Y_k; (1) holds again with the same U, and the expansion continues from U.
/// Deflation: the columns of D (M-orthonormal, approximate eigenvectors, e.g. modes found by an
/// adjacent slice) are projected out of every new block, so their eigenvalues are never found
/// again; C is M-self-adjoint, so this keeps the other eigenpairs unchanged.
///  - Stopping: when the `required` most wanted pairs have converged (BlockKrylovSchurOptions::
///    required), tested at every full basis and, after the first restart, after every block.
/// Memory: the basis is n × (ncv + block_size) plus two n × block_size blocks (M U, M U₋; the new
/// block is formed in its basis columns, M W in the freed M U₋ buffer) and the solve's own,
/// whatever the number of modes the caller collects over several runs. Wanted side: Above = θ > 0,
/// largest first (ω² just above σ); Below = θ < 0, most negative first (ω² just below σ). Inputs: M
/// the LOWER triangle (types.hpp), M positive definite; the operator provides `Eigen::MatrixXd
/// solve(const Eigen::MatrixXd& X) const` = (K − σM)⁻¹ X and rows(). Limitations: no locking of
/// converged vectors inside a run (they stay in the kept basis), no polynomial filtering; M
/// positive definite is required (a non-positive M-norm is a breakdown).
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <carbody/core/dense_blas.hpp>
#include <carbody/core/error.hpp>
#include <carbody/core/sparse_product.hpp>
#include <carbody/core/timing.hpp>
#include <carbody/core/types.hpp>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <vector>

namespace carbody {

/// Which Ritz values of C = (K − σM)⁻¹M are wanted (see block_krylov_schur.hpp).
enum class SpectrumSide {
  Above,  ///< θ > 0, largest first: the eigenvalues ω² just above σ
  Below,  ///< θ < 0, most negative first: the eigenvalues ω² just below σ
};

struct BlockKrylovSchurOptions {
  Eigen::Index nev = 1;  ///< wanted Ritz pairs (kept at every thick restart)
  /// The run stops when the `required` most wanted pairs have converged (0: all nev). A caller
  /// that knows how many eigenvalues it needs (a Sturm count) asks for nev = required + margin:
  /// the margin pairs sharpen the band-edge ones (their gap to the unwanted part) without having
  /// to converge themselves — the margin pairs, nearest the dense unwanted part of the spectrum,
  /// are the slowest, and waiting for them cost a full restart cycle on the coach models.
  Eigen::Index required = 0;
  Eigen::Index ncv = 0;         ///< basis size (columns); needs nev + block_size ≤ ncv
  Eigen::Index block_size = 8;  ///< vectors per block solve (p)
  double tolerance = 1e-10;     ///< converged when ‖C x − θ x‖_M ≤ tolerance·|θ|
  int max_restarts = 1000;      ///< thick restarts after the first expansion
  unsigned seed = 1;            ///< start block (deterministic)
  SpectrumSide side = SpectrumSide::Above;
  /// Called after each Rayleigh–Ritz (cycle number from 0, required pairs converged so far,
  /// required):
  /// progress for the caller's log, at millions of DOF a cycle takes minutes. May be empty.
  std::function<void(int cycle, Eigen::Index converged, Eigen::Index required)> on_cycle;
  /// Asked once, after the first cycle's Rayleigh–Ritz unless that already converged, with all
  /// Ritz values θ of the basis (wanted order, converged or not): true stops the run there
  /// (BlockKrylovSchurResult::stopped, `theta` holding those values, no vectors). A caller whose
  /// shift was a guess decides from them whether to refactorise elsewhere. May be empty.
  std::function<bool(const Eigen::VectorXd& theta)> stop_after_first_cycle;
};

struct BlockKrylovSchurResult {
  /// Converged Ritz values on the wanted side, in wanted order (all converged ones, also beyond
  /// nev), and their purified Ritz vectors (n × theta.size(), M-orthonormal to the tolerance;
  /// see Run::ritz_vectors).
  Eigen::VectorXd theta;
  Eigen::MatrixXd vectors;
  bool converged = false;  ///< the `required` most wanted Ritz pairs all converged
  bool breakdown = false;  ///< no new direction found (space exhausted, or M not positive definite)
  bool stopped = false;    ///< stopped by BlockKrylovSchurOptions::stop_after_first_cycle
  int n_restarts = 0;
  long n_block_solves = 0;
  long n_solved_vectors = 0;
  double solve_seconds = 0.0;          ///< block solves with the factor
  double orthogonalise_seconds = 0.0;  ///< Gram–Schmidt against D and the basis, block QR
  double restart_seconds = 0.0;        ///< Rayleigh–Ritz, thick restarts, Ritz vectors
};

namespace block_krylov_detail {

using Index = Eigen::Index;
using carbody::Clock;
using carbody::seconds_since;

/// Rows per chunk of the in-place basis updates V ← V Y (restart, Ritz vectors): the chunk buffer
/// is kRowChunk × m (≤ 40 MB for m ≤ 160), each chunk one BLAS product.
constexpr Index kRowChunk = 32768;

// M X products: carbody::SymmetricLowerProduct (core/sparse_product.hpp), chunked and threaded,
// its buffers kept for the whole run;
// the tall-skinny dense products through BLAS (core/dense_blas.hpp), threaded by OpenBLAS.

/// Uniform [−½, ½] entries from `generator`.
inline void fill_random(Eigen::Ref<Eigen::MatrixXd> X, std::mt19937_64& generator) {
  std::uniform_real_distribution<double> uniform(-0.5, 0.5);
  for (Index j = 0; j < X.cols(); ++j)
    for (Index i = 0; i < X.rows(); ++i) X(i, j) = uniform(generator);
}

/// State of one run; see block_krylov_schur() below.
class Run {
 public:
  Run(const SparseMatrix& M, const Eigen::Ref<const Eigen::MatrixXd>& deflated,
      const BlockKrylovSchurOptions& options)
      : m_M_product(M),
        m_D(deflated),
        m_options(options),
        m_n(M.rows()),
        m_p(options.block_size),
        m_V(M.rows(), options.ncv + options.block_size),
        m_H(Eigen::MatrixXd::Zero(options.ncv + options.block_size,
                                  options.ncv + options.block_size)),
        m_MU(M.rows(), options.block_size),
        m_MU_previous(M.rows(), options.block_size),
        m_generator(0x9e3779b97f4a7c15ULL ^ options.seed) {}

  /// Start block in columns [0, p): C applied to a random block, M-orthonormal, orthogonal to D.
  /// Why C·random and not random: a random vector has components along the stiffest modes
  /// (θ ≈ 0, ω² up to 1e10 × the band for a shell's in-plane and drilling modes); C damps them by
  /// θ, otherwise they stay in every Ritz vector of the basis and spoil its residual
  /// ‖Kφ − ω²Mφ‖ although ‖Cφ − θφ‖_M is small (Ericsson & Ruhe 1980, §4: start in range(C)).
  template <typename Operator>
  bool start(const Operator& inverse, BlockKrylovSchurResult& result) {
    auto W = m_V.leftCols(m_p);
    fill_random(W, m_generator);
    m_M_product.apply(W, m_MU);
    auto clock = Clock::now();
    inverse.solve_into(m_MU, W);
    result.solve_seconds += seconds_since(clock);
    ++result.n_block_solves;
    result.n_solved_vectors += static_cast<long>(m_p);
    clock = Clock::now();
    Eigen::VectorXd reference(m_p);
    m_project_twice = true;  // a random block has O(1) components along D
    orthogonalise(W, m_MU, 0, nullptr, reference);
    m_project_twice = false;
    Eigen::MatrixXd R;
    const bool ok = orthonormalise_in_place(inverse, 0, reference, R);
    result.orthogonalise_seconds += seconds_since(clock);
    return ok;
  }

  /// Expands the block at columns [m, m+p) and appends the next block at [m+p, m+2p); m += p.
  /// Orthogonalisation, cheapest first (the basis is read from memory once per full pass, and
  /// these skinny products are memory-bound):
  ///  1. the block Lanczos three-term step W −= U A + U₋ B₋ᵀ with the carried M U and M U₋ (no M
  ///     product, 2p columns);
  ///  2. one full classical Gram–Schmidt pass against D and [V_m U] (in exact arithmetic it only
  ///     removes the coupling to the kept Ritz vectors after a restart, and roundoff);
  ///  3. a second full pass only if a column lost more than 1 − η of its norm in the first
  ///     (Daniel, Gragg, Kaufman & Stewart 1976, η = 1/√2);
  ///  4. W = Q R by CholQR2 (two Cholesky QR rounds, Yamamoto et al. 2015), or column-wise
  ///     modified Gram–Schmidt with random replacement when W is rank-deficient.
  /// W is formed in its place in the basis (columns [m+p, m+2p)) and M W in the M U buffer that
  /// the three-term step frees: no n × p matrix is allocated per step (at millions of DOF each
  /// fresh one costs page faults on the whole block).
  template <typename Operator>
  bool expand(const Operator& inverse, Index& m, BlockKrylovSchurResult& result) {
    auto clock = Clock::now();
    auto W = m_V.middleCols(m + m_p, m_p);
    inverse.solve_into(m_MU, W);  // C U = (K − σM)⁻¹ M U
    result.solve_seconds += seconds_since(clock);
    clock = Clock::now();
    ++result.n_block_solves;
    result.n_solved_vectors += static_cast<long>(m_p);
    Eigen::MatrixXd coefficients = Eigen::MatrixXd::Zero(m + m_p, m_p);
    const Eigen::VectorXd reference = W.colwise().norm().transpose();
    {
      const Eigen::MatrixXd A = gemm_tn(m_MU, W);  // Uᵀ M C U
      subtract_product(W, m_V.middleCols(m, m_p), A);
      coefficients.middleRows(m, m_p) += A;
      if (m_has_previous) {
        const Eigen::MatrixXd B = gemm_tn(m_MU_previous, W);  // U₋ᵀ M C U
        subtract_product(W, m_V.middleCols(m - m_p, m_p), B);
        coefficients.middleRows(m - m_p, m_p) += B;
      }
    }
    // M U becomes M U₋ for the next step; the other buffer receives M W, then M Q.
    m_MU_previous.swap(m_MU);
    Eigen::MatrixXd& MW = m_MU;
    constexpr double kReorthogonalise = 0.7071067811865476;  // η = 1/√2
    for (int pass = 0; pass < 3; ++pass) {
      const Eigen::VectorXd before = W.colwise().norm().transpose();
      m_M_product.apply(W, MW);
      if (m_D.cols() > 0) {
        const Eigen::MatrixXd c_deflated = gemm_tn(m_D, MW);
        subtract_product(W, m_D, c_deflated);
      }
      const Eigen::MatrixXd c_basis = gemm_tn(m_V.leftCols(m + m_p), MW);
      subtract_product(W, m_V.leftCols(m + m_p), c_basis);
      coefficients += c_basis;
      const Eigen::VectorXd after = W.colwise().norm().transpose();
      if ((after.array() >= kReorthogonalise * before.array()).all()) break;
    }
    m_M_product.apply(W, MW);
    // H columns of the block: coefficients against [V_m U]; the diagonal block symmetrised.
    m_H.block(0, m, m + m_p, m_p) = coefficients;
    m_H.block(m, 0, m_p, m + m_p) = coefficients.transpose();
    const Eigen::MatrixXd diagonal = m_H.block(m, m, m_p, m_p);
    m_H.block(m, m, m_p, m_p) = 0.5 * (diagonal + diagonal.transpose());
    Eigen::MatrixXd R;
    const bool ok = orthonormalise_new_block(inverse, m + m_p, reference, R);
    result.orthogonalise_seconds += seconds_since(clock);
    if (!ok) return false;
    m_H.block(m + m_p, m, m_p, m_p) = R;
    m_H.block(m, m + m_p, m_p, m_p) = R.transpose();
    m_has_previous = true;
    m += m_p;
    return true;
  }

  /// Ritz values (wanted order) and vectors of H_m, residual norms ‖F y_i‖ (F = H[m:m+p, 0:m]).
  void rayleigh_ritz(Index m, Eigen::VectorXd& theta, Eigen::MatrixXd& Y,
                     Eigen::VectorXd& residual) const {
    const Eigen::MatrixXd H = m_H.topLeftCorner(m, m);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (H + H.transpose()));
    const Eigen::VectorXd values = eigen.eigenvalues();  // ascending
    std::vector<Index> order(static_cast<std::size_t>(m));
    std::iota(order.begin(), order.end(), Index{0});
    if (m_options.side == SpectrumSide::Above) std::reverse(order.begin(), order.end());
    theta.resize(m);
    Y.resize(m, m);
    for (Index j = 0; j < m; ++j) {
      theta[j] = values[order[static_cast<std::size_t>(j)]];
      Y.col(j) = eigen.eigenvectors().col(order[static_cast<std::size_t>(j)]);
    }
    const Eigen::MatrixXd F = m_H.block(m, 0, m_p, m);
    residual = (F * Y).colwise().norm().transpose();
  }

  bool wanted_side(double theta) const {
    return m_options.side == SpectrumSide::Above ? theta > 0.0 : theta < 0.0;
  }

  /// Thick restart with the first `keep` columns of Y (wanted order): V_k = V_m Y_k, the next
  /// block U moves to columns [keep, keep+p), H = [diag(Θ_k) Fᵀ; F ·] with F = F_m Y_k.
  void restart(Index m, Index keep, const Eigen::VectorXd& theta, const Eigen::MatrixXd& Y) {
    const Eigen::MatrixXd Y_keep = Y.leftCols(keep);
    // V[:, 0:keep] = V[:, 0:m] Y_keep in place, by row chunks (each chunk only reads its rows).
    Eigen::MatrixXd chunk;
    for (Index first = 0; first < m_n; first += kRowChunk) {
      const Index rows = std::min(kRowChunk, m_n - first);
      chunk.resize(rows, keep);
      gemm(1.0, m_V.block(first, 0, rows, m), false, Y_keep, false, 0.0, chunk);
      m_V.block(first, 0, rows, keep) = chunk;
    }
    // Columns ascend and keep ≤ m: a source column is read before it can be overwritten.
    for (Index j = 0; j < m_p; ++j) m_V.col(keep + j) = m_V.col(m + j);
    const Eigen::MatrixXd F = m_H.block(m, 0, m_p, m) * Y_keep;
    m_H.setZero();
    m_H.diagonal().head(keep) = theta.head(keep);
    m_H.block(keep, 0, m_p, keep) = F;
    m_H.block(0, keep, keep, m_p) = F.transpose();
    m_has_previous = false;  // U couples to all kept Ritz vectors (F), not to one predecessor
  }

  /// Purified Ritz vectors x̃ = C x / θ for x = V_m y (Ericsson & Ruhe 1980, §3), from (1):
  /// C V_m y = θ V_m y + U F y, so x̃ = V_m y + U (F y)/θ without a solve. Then
  /// K x̃ − ω² M x̃ = −M (C x − θ x)/θ², free of the (K − σM) amplification that the residual
  /// of x itself carries: −(K − σM)(C x − θ x)/θ.
  /// Formed in place in the basis storage by row chunks (as in restart()) and returned by moving
  /// it out, shrunk to the selected columns: no second n × k matrix next to the basis (at 3.7M
  /// DOF and 80 modes that would be 2.4 GB). The run cannot continue afterwards.
  Eigen::MatrixXd take_ritz_vectors(Index m, const Eigen::MatrixXd& Y_selected,
                                    const Eigen::VectorXd& theta_selected) {
    const Index k = Y_selected.cols();
    CARBODY_ASSERT(k <= m);
    Eigen::MatrixXd coupling = m_H.block(m, 0, m_p, m) * Y_selected;
    for (Index j = 0; j < coupling.cols(); ++j) coupling.col(j) /= theta_selected[j];
    Eigen::MatrixXd chunk;
    for (Index first = 0; first < m_n; first += kRowChunk) {
      const Index rows = std::min(kRowChunk, m_n - first);
      chunk.resize(rows, k);
      gemm(1.0, m_V.block(first, 0, rows, m), false, Y_selected, false, 0.0, chunk);
      gemm(1.0, m_V.block(first, m, rows, m_p), false, coupling, false, 1.0, chunk);
      m_V.block(first, 0, rows, k) = chunk;
    }
    m_V.conservativeResize(m_n, k);  // column-major: the first k columns stay in place
    return std::move(m_V);
  }

 private:
  /// W ← (I − D Dᵀ M)(I − V Vᵀ M) W over the first `basis` columns of V, classical Gram–Schmidt
  /// twice (a third pass if a column lost > 99 % of its M-norm in the first); coefficients
  /// against V accumulate in `coefficients` (if given). `reference` receives the M-norms of the
  /// columns on entry; MW = M W on exit.
  void orthogonalise(Eigen::Ref<Eigen::MatrixXd> W, Eigen::MatrixXd& MW, Index basis,
                     Eigen::MatrixXd* coefficients, Eigen::VectorXd& reference) {
    reference = W.colwise().norm().transpose();
    m_M_product.apply(W, MW);
    int passes = 2;
    for (int pass = 0; pass < passes; ++pass) {
      // D once: its columns are (near) eigenvectors of C and the basis is M-orthogonal to them,
      // so C U has only roundoff-sized components along D (times θ_D/θ); a second pass against
      // D would remove nothing more.
      if (m_D.cols() > 0 && (pass == 0 || m_project_twice)) {
        const Eigen::MatrixXd c_deflated = gemm_tn(m_D, MW);
        subtract_product(W, m_D, c_deflated);
      }
      if (basis > 0) {
        const Eigen::MatrixXd c_basis = gemm_tn(m_V.leftCols(basis), MW);
        subtract_product(W, m_V.leftCols(basis), c_basis);
        if (coefficients) *coefficients += c_basis;
      }
      m_M_product.apply(W, MW);
      if (pass == 0) {
        const Eigen::VectorXd remaining = W.colwise().norm().transpose();
        if ((remaining.array() < 1e-2 * reference.array()).any()) passes = 3;
      }
    }
  }

  /// Q R = W for the block W = V[:, dest:dest+p] with M W in m_MU, in place (Q replaces W,
  /// M Q replaces M W): CholQR2, and modified Gram–Schmidt when CholQR declines. `reference`:
  /// the M-norms of the columns before their orthogonalisation. False on breakdown.
  template <typename Operator>
  bool orthonormalise_new_block(const Operator& inverse, Index dest,
                                const Eigen::VectorXd& reference, Eigen::MatrixXd& R) {
    bool scaled = false;
    Eigen::MatrixXd R_cholesky;
    if (cholesky_qr(dest, reference, R_cholesky, scaled)) {
      R = R_cholesky;
      return true;
    }
    // After a first Cholesky round the columns are W R₁⁻¹ (M-norms near 1): their own norms are
    // the reference of the dependence test, and R = R_mgs R₁.
    const Eigen::VectorXd current =
        scaled ? Eigen::VectorXd(m_V.middleCols(dest, m_p).colwise().norm().transpose())
               : reference;
    Eigen::MatrixXd R_mgs;
    if (!orthonormalise_in_place(inverse, dest, current, R_mgs)) return false;
    R = scaled ? Eigen::MatrixXd(R_mgs * R_cholesky) : R_mgs;
    return true;
  }

  /// CholQR2 in place on W = V[:, dest:dest+p], M W = m_MU: G = Wᵀ M W = Rₖᵀ Rₖ, W ← W Rₖ⁻¹,
  /// M W ← M W Rₖ⁻¹, twice; R = R₂ R₁. Declines (false) when a column has no new direction
  /// (norm below kDependent of its `reference`) or G is too ill-conditioned for Cholesky QR to
  /// give an M-orthonormal Q: untouched (`scaled` false) when the first round declines, scaled by
  /// the first round (`scaled` true, R = R₁) when only the second does.
  bool cholesky_qr(Index dest, const Eigen::VectorXd& reference, Eigen::MatrixXd& R, bool& scaled) {
    constexpr double kDependent = 1e-8;
    constexpr double kPivotRatio = 1e-6;  // κ(W) ≲ 1e6: CholQR2 is M-orthonormal to roundoff
    auto W = m_V.middleCols(dest, m_p);
    Eigen::MatrixXd& MW = m_MU;
    scaled = false;
    R = Eigen::MatrixXd::Identity(m_p, m_p);
    for (Index i = 0; i < m_p; ++i)
      if (!(W.col(i).norm() > kDependent * reference[i])) return false;
    for (int round = 0; round < 2; ++round) {
      Eigen::MatrixXd G = gemm_tn(W, MW);
      G = 0.5 * (G + G.transpose()).eval();
      Eigen::LLT<Eigen::MatrixXd> cholesky(G);
      if (cholesky.info() != Eigen::Success) return false;
      const Eigen::MatrixXd upper = cholesky.matrixU();
      const Eigen::VectorXd pivots = upper.diagonal();
      if (!pivots.allFinite() || !(pivots.minCoeff() > kPivotRatio * pivots.maxCoeff()))
        return false;
      solve_upper_right(W, upper);
      solve_upper_right(MW, upper);
      R = (upper * R).eval();
      scaled = true;
    }
    return true;
  }

  /// Q R = W in the M-inner product for W = V[:, dest:dest+p], M W = m_MU, in place (MGS
  /// twice, M W updated linearly). A column whose M-norm fell below kDependent of its
  /// `reference` norm carries no new direction: it is replaced by a random vector orthogonal to
  /// D, V and the previous columns, with a zero row in R. Returns false on breakdown.
  template <typename Operator>
  bool orthonormalise_in_place(const Operator& inverse, Index dest,
                               const Eigen::VectorXd& reference, Eigen::MatrixXd& R) {
    constexpr double kDependent = 1e-8;
    R = Eigen::MatrixXd::Zero(m_p, m_p);
    for (Index i = 0; i < m_p; ++i) {
      auto w = m_V.col(dest + i);
      auto mw = m_MU.col(i);
      for (int pass = 0; pass < 2; ++pass) {
        for (Index j = 0; j < i; ++j) {
          const double c = m_V.col(dest + j).dot(mw);
          w -= c * m_V.col(dest + j);
          mw -= c * m_MU.col(j);
          R(j, i) += c;
        }
      }
      const double norm2 = w.dot(mw);
      if (!std::isfinite(norm2)) return false;
      const double norm = std::sqrt(std::max(norm2, 0.0));
      if (w.norm() > kDependent * reference[i] && norm2 > 0.0) {
        w /= norm;
        mw /= norm;
        R(i, i) = norm;
      } else if (!random_direction(inverse, dest, i)) {
        return false;
      }
    }
    return true;
  }

  /// Random unit vector M-orthogonal to D, V[:, 0:dest+i], into V[:, dest+i] and m_MU(:, i). As
  /// the start block, the new direction is C applied to a random vector: a raw random vector
  /// would bring O(1) components along the stiffest modes into the basis, which then stay in the
  /// Ritz vectors and spoil ‖Kφ − ω²Mφ‖ (see start()).
  template <typename Operator>
  bool random_direction(const Operator& inverse, Index dest, Index i) {
    Eigen::MatrixXd random(m_n, 1);
    fill_random(random, m_generator);
    Eigen::MatrixXd mw(m_n, 1);
    m_M_product.apply(random, mw);
    Eigen::MatrixXd w = inverse.solve(mw);
    Eigen::VectorXd reference(1);
    m_project_twice = true;
    orthogonalise(w, mw, dest + i, nullptr, reference);
    m_project_twice = false;
    const double norm2 = w.col(0).dot(mw.col(0));
    // A random vector keeps most of its norm unless the basis fills (almost) the whole space.
    if (!(w.col(0).norm() > 1e-2 * reference[0]) || !(norm2 > 0.0)) return false;
    const double norm = std::sqrt(norm2);
    m_V.col(dest + i) = w.col(0) / norm;
    m_MU.col(i) = mw.col(0) / norm;
    return true;
  }

  SymmetricLowerProduct m_M_product;             ///< M X with buffers kept between the steps
  const Eigen::Ref<const Eigen::MatrixXd>& m_D;  ///< deflated vectors (caller's storage)
  const BlockKrylovSchurOptions& m_options;
  Index m_n, m_p;
  Eigen::MatrixXd m_V;            ///< basis [V_m U], n × (ncv + p)
  Eigen::MatrixXd m_H;            ///< projected matrix, (ncv + p)²
  Eigen::MatrixXd m_MU;           ///< M U, the mass times the block to expand next
  Eigen::MatrixXd m_MU_previous;  ///< M U₋, the block expanded before (Lanczos predecessor)
  bool m_has_previous = false;    ///< U₋ exists (false at the start and after a restart)
  std::mt19937_64 m_generator;
  bool m_project_twice = false;  ///< also project D in the second pass (start and new directions)
};

}  // namespace block_krylov_detail

/// Runs the block Krylov–Schur iteration described above on C = (K − σM)⁻¹M, where
/// `inverse.solve_into(X, Y)` sets Y = (K − σM)⁻¹ X (CholmodShiftInvert, MumpsShiftInvert),
/// deflating the M-orthonormal columns of `deflated`.
template <typename Operator>
BlockKrylovSchurResult block_krylov_schur(const Operator& inverse, const SparseMatrix& M,
                                          const Eigen::Ref<const Eigen::MatrixXd>& deflated,
                                          const BlockKrylovSchurOptions& options) {
  using Index = Eigen::Index;
  BlockKrylovSchurResult result;
  const Index p = options.block_size;
  const Index nev = options.nev;
  const Index ncv = options.ncv;
  const Index required = options.required > 0 ? std::min(options.required, nev) : nev;
  CARBODY_ASSERT(p >= 1 && nev >= 1 && ncv >= nev + p && deflated.rows() == M.rows());
  CARBODY_ASSERT(ncv + p + deflated.cols() <= M.rows());
  block_krylov_detail::Run run(M, deflated, options);
  if (!run.start(inverse, result)) {
    result.breakdown = true;
    return result;
  }
  Index m = 0;  // basis size V_m; the block to expand sits at [m, m+p)
  // Keep the nev wanted plus half of the rest at a restart: the extra Ritz vectors are the
  // best approximations of the next eigenvalues (Stewart 2001, §3), the other half of the
  // space is new expansion.
  const Index keep = std::min(ncv - p, nev + (ncv - p - nev) / 2);
  Eigen::VectorXd theta, residual;
  Eigen::MatrixXd Y;
  std::vector<Index> converged;  // converged wanted pairs (indices into theta, wanted order)
  Index n_required_converged = 0;
  // Rayleigh–Ritz on V_m; true when the `required` most wanted pairs have converged.
  auto assess = [&](Index m_now) {
    const auto clock = block_krylov_detail::Clock::now();
    run.rayleigh_ritz(m_now, theta, Y, residual);
    converged.clear();
    n_required_converged = 0;
    for (Index j = 0; j < m_now; ++j) {
      const bool ok = run.wanted_side(theta[j]) && std::isfinite(theta[j]) &&
                      residual[j] <= options.tolerance * std::abs(theta[j]);
      if (ok) converged.push_back(j);
      if (ok && j < required) ++n_required_converged;
    }
    result.restart_seconds += block_krylov_detail::seconds_since(clock);
    return n_required_converged == required;
  };
  for (int cycle = 0;; ++cycle) {
    // After the first cycle the Ritz pairs are also checked after every block: the last
    // required pairs often converge a few blocks into a cycle (on the coach models the last one
    // or two of 60–70), and a Rayleigh–Ritz of H (m ≤ ncv ≈ 200) costs milliseconds against a
    // block solve. The first cycle always fills the basis (no early stop on a small space).
    bool done = false;
    while (m + p <= ncv) {
      if (!run.expand(inverse, m, result)) {
        result.breakdown = true;
        break;
      }
      if (cycle > 0 && m + p <= ncv && assess(m)) {
        done = true;
        break;
      }
    }
    if (m == 0) return result;
    if (!done) done = assess(m);
    result.converged = done;
    if (options.on_cycle) options.on_cycle(cycle, n_required_converged, required);
    if (cycle == 0 && !done && !result.breakdown && options.stop_after_first_cycle &&
        options.stop_after_first_cycle(theta)) {
      result.stopped = true;
      result.theta = theta;
      return result;
    }
    const auto clock = block_krylov_detail::Clock::now();
    if (result.converged || result.breakdown || cycle >= options.max_restarts) {
      result.theta.resize(static_cast<Index>(converged.size()));
      Eigen::MatrixXd Y_selected(m, static_cast<Index>(converged.size()));
      for (std::size_t j = 0; j < converged.size(); ++j) {
        result.theta[static_cast<Index>(j)] = theta[converged[j]];
        Y_selected.col(static_cast<Index>(j)) = Y.col(converged[j]);
      }
      result.vectors = run.take_ritz_vectors(m, Y_selected, result.theta);
      result.restart_seconds += block_krylov_detail::seconds_since(clock);
      return result;
    }
    run.restart(m, keep, theta, Y);
    result.restart_seconds += block_krylov_detail::seconds_since(clock);
    m = keep;
    ++result.n_restarts;
  }
}

}  // namespace carbody
