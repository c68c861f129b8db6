/// Band modal solver (see modal_solver.hpp): all K φ = ω² M φ with ω² ≤ (2π fmax)², certified.
///
/// Algorithm and the reasoning behind each step:
///  1. Count first. N = ν(K − ω²max M), the number of negative pivots of the LDLᵀ of K − ω²max M
///     (sturm_count.hpp), is by Sylvester's law of inertia the exact number of eigenvalues below
///     ω²max = (2π fmax)². Knowing N before the eigensolve turns "all modes up to fmax" into "the
///     lowest N modes", which a shift-invert Lanczos can be asked for, and it gives the
///     completeness proof independently of the Lanczos convergence test.
///  2. Spectral transformation (Ericsson & Ruhe, "The spectral transformation Lanczos method",
///     Math. Comp. 35 (1980) 1251–1268): Lanczos in the M-inner product on C = (K − σM)⁻¹ M, whose
///     eigenvalues θ = 1/(ω² − σ) are largest for the ω² nearest σ. σ = −(2π·shift_fraction·fmax)²
///     < 0 lies below every eigenvalue of a stable model (ω² ≥ 0), so K − σM is SPD even when K is
///     singular (free-free: six rigid modes at ω² = 0) and a supernodal Cholesky factor suffices;
///     the largest θ are then exactly the lowest ω², rigid modes included, and θ separates them
///     well because |σ| is small against ω²max (θ ratio (ω²_j − σ)/(ω²_i − σ)).
///     Spectra needs B = M SPD: it is the inner product of the Lanczos basis (ArnoldiOp.h).
///     nev = N + margin (max(N/10, 4)): the last wanted Ritz value converges at a rate set by its
///     gap to the first unwanted one; with the margin the band-edge modes (N−1, N) are no longer
///     the last wanted ones and converge to full accuracy, and a cluster straddling fmax is
///     resolved. The margin modes above fmax are computed and dropped; the block eigensolver stops
///     as soon as the N lowest have converged (the margin ones need not: BlockKrylovSchurOptions::
///     required).
///     ncv = max(2·nev + 1, nev + 20) (ARPACK's recommended ncv ≥ 2·nev), capped at n.
///  3. Certificate: the number of computed pairs with ω² ≤ ω²max must equal N. Together with small
///     residuals (each is an eigenpair: the shift-invert residual ρ = ‖Cφ − θφ‖_M/(θ‖φ‖_M) ≤ 1e-8,
///     see kShiftInvertResidualLimit for why not ‖Kφ − ω²Mφ‖) and M-orthonormality (they are
///     distinct), this proves no
///     mode of the band was missed — the "don't trust converged" rule of STYLE.md. Missing modes (a
///     repeated eigenvalue of which Lanczos found only some copies, or band-edge modes that did not
///     converge) trigger a retry: the modes found so far are locked and deflated (the operator
///     becomes (I − ΦΦᵀM)·C, which has the same eigenvectors and θ = 0 on span Φ), the start vector
///     changes, and the margin and subspace grow (options.max_attempts counts all runs, the first
///     included). Deflation is what makes repeated eigenvalues (six rigid modes, symmetric panels)
///     reliable: a single-vector Krylov space holds only one direction per distinct eigenvalue in
///     exact arithmetic, whatever its size.
///  4. Capped band (N > max_modes): the lowest max_modes + 1 modes are computed and the Sturm count
///     is taken at s = (ω²_k + ω²_{k+1})/2, k = max_modes. ν(K − sM) = k proves that the k reported
///     modes are exactly the k lowest. If ω²_k and ω²_{k+1} are one repeated eigenvalue (relative
///     gap < kClusterRelativeGap) no shift separates them, so k is lowered to the last gap below
///     the cluster and the message says so; when there is none (the cap falls in the lowest
///     cluster asked for, e.g. max_modes 3 on a free body with six rigid modes), the count is taken
///     above the cluster and max_modes of its copies are reported, as for a mode count N.
///  5. Tiny problems, where the requested subspace would be (almost) the whole space, use a dense
///     generalized eigensolver instead (n ≤ kDenseMaxDofs); the same certificate applies.
///  6. Many modes (N > 1.5 slices, ModalOptions::slice_modes): the single shift above needs a
///     Lanczos basis of ~2N vectors whose full reorthogonalisation costs ~ n·(2N)² per restart (at
///     90k DOF and 201 modes: 111 s of Lanczos against 1.6 s of factorisation). The band is then
///     solved slice by slice (solve_sliced below): slice 1 on the CHOLMOD factor at σ₀, every later
///     slice on the MUMPS LDLᵀ of K − b_k M at its lower boundary b_k, whose inertia is the count
///     ν(b_k) that certifies the slice below it; each slice is certified by ν(b_{k+1}) − ν(b_k) and
///     the last boundary is fmax (count N), so the certificate is the same as above.
///     Inside a slice the eigensolver is the block Krylov–Schur of block_krylov_schur.hpp (block
///     solves; ModalOptions::block_size) or Spectra (block_size = 0).
///  7. Eigensolver: the block Krylov–Schur of block_krylov_schur.hpp (block solves of
///     ModalOptions::block_size vectors, basis bounded by max_basis_gb) on the single shift as in
///     the slices; Spectra's single-vector Lanczos with block_size = 0, and as the fallback when
///     the block basis would not fit in a small space. The factor is freed before the final
///     residual check; the returned modes are moved, not copied (n × N is 2.4 GB at 3.7M DOF and
///     80 modes).
/// Limitations: each slice boundary costs one MUMPS factorisation, so the sliced solve wall is
/// ≳ (number of slices + 1) factorisations; the modes found are held in memory (n × N), as in the
/// result.
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <carbody/core/dense_blas.hpp>
#include <carbody/core/error.hpp>
#include <carbody/core/process_memory.hpp>
#include <carbody/core/sparse_product.hpp>
#include <carbody/core/timing.hpp>
#include <carbody/solver/block_krylov_schur.hpp>
#include <carbody/solver/cholmod_shift_invert.hpp>
#include <carbody/solver/modal_solver.hpp>
#include <carbody/solver/sturm_count.hpp>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <vector>

namespace carbody {

const char* to_string(ModalStatus status) {
  switch (status) {
    case ModalStatus::Converged:
      return "converged";
    case ModalStatus::SturmMismatch:
      return "sturm_mismatch";
    case ModalStatus::NotConverged:
      return "not_converged";
    case ModalStatus::FactorizationFailed:
      return "factorization_failed";
  }
  return "unknown";
}

namespace {

using Index = Eigen::Index;
using MassProduct = Spectra::SparseSymMatProd<double, Eigen::Lower>;

/// Largest problem solved densely when the Krylov subspace would cover (nearly) the whole space.
/// Dense cost ~ 10 n³ flop: 2000 DOF take a few seconds.
constexpr Index kDenseMaxDofs = 2000;
/// Two computed eigenvalues closer than this (relative to max(|ω²|, |σ|)) are one repeated
/// eigenvalue: eigenvalues come out to ~1e-10 relative, symmetric copies agree to ~1e-12.
constexpr double kClusterRelativeGap = 1e-6;
/// Acceptance of a computed pair: its shift-invert residual ρ (shift_invert_residuals) and the
/// M-orthogonality error of the set must not exceed this. The Krylov iterations converge to
/// ρ ≤ ModalOptions::tolerance (1e-10); 100× leaves room for roundoff in the check itself.
constexpr double kShiftInvertResidualLimit = 1e-8;
/// Gross-error limit on the reported relative residual ‖Kφ − ω²Mφ‖/‖Kφ‖ (relative_residuals).
/// Not the acceptance test: on fine shell meshes this residual has a roundoff floor. φ carries
/// components of relative size ~ε along the stiffest modes (membrane and drilling, λ_max/ω² ~
/// 1e11 at 2 cm shells), which K amplifies: measured max 1.2e-8 at 176k DOF (h = 0.1 m coach),
/// 7e-8 at 615k (h = 0.05), above 1e-6 for some modes at 3.68M (h = 0.02), growing like h^-2.5,
/// for pairs whose ρ is 1e-10. ρ is computed with (K − σM)⁻¹, which damps those components.
constexpr double kResidualLimit = 1e-4;
/// Limit on max |ΦᵀMΦ − I| of the returned modes.
constexpr double kOrthogonalityLimit = 1e-6;
/// Columns per block in the residual check: bounds the work matrices to n × kResidualBlock.
constexpr Index kResidualBlock = 32;

/// Columns per block of the checks made while a factor is alive (verified_pairs,
/// shift_invert_residuals_with): kResidualBlock, but each n × width work matrix (six of them:
/// the M products, the residual block, and CHOLMOD's kept solution and solve workspace,
/// CholmodShiftInvert::solve_into) held to ~400 MB, 2.4 GB in all: at 3.68M DOF 13 columns (the
/// checks run after the 4 GB Krylov basis has become the 2.3 GB of modes). Measured on the
/// paper-size coach: verification 56.6 → 46.5 s against 8 columns, the run's peak RSS 18.28 →
/// 18.69 GB, now set by the checks (Krylov phase 17.68 GB); validation/BENCHMARKS.md.
Index verification_block_width(Index n) {
  constexpr double kWorkMatrixBytes = 4e8;
  const Index width = static_cast<Index>(kWorkMatrixBytes / (8.0 * std::max<Index>(n, 1)));
  return std::clamp<Index>(width, 8, kResidualBlock);
}

/// Progress lines on stderr, one write per line so that they do not interleave.
class ProgressLog {
 public:
  explicit ProgressLog(bool enabled) : m_enabled(enabled) {}
  template <typename... Parts>
  void operator()(const Parts&... parts) const {
    if (!m_enabled) return;
    std::ostringstream line;
    line << "[carbody solver] ";
    (line << ... << parts);
    line << '\n';
    std::cerr << line.str();
  }

 private:
  bool m_enabled;
};

/// Eigenpairs sorted by ascending ω² (columns of `modes` match `omega2`).
struct EigenPairs {
  Eigen::VectorXd omega2;
  Eigen::MatrixXd modes;
  /// Shift-invert residual ρ of each pair (shift_invert_residuals below), once verified.
  Eigen::VectorXd residual;
  Index size() const { return omega2.size(); }
};

/// Concatenates two sets and sorts them by ascending ω².
EigenPairs merge_sorted(EigenPairs first, EigenPairs second, Index n) {
  // One side empty (the first run, or nothing new): no copy of the n × N modes.
  if (second.size() == 0 && first.modes.rows() == n) return first;
  if (first.size() == 0 && second.modes.rows() == n) return second;
  const Index total = first.size() + second.size();
  std::vector<Index> order(static_cast<std::size_t>(total));
  std::iota(order.begin(), order.end(), Index{0});
  auto value = [&](Index i) {
    return i < first.size() ? first.omega2[i] : second.omega2[i - first.size()];
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](Index a, Index b) { return value(a) < value(b); });
  EigenPairs merged;
  merged.omega2.resize(total);
  merged.modes.resize(n, total);
  merged.residual.resize(total);
  auto residual_of = [](const EigenPairs& pairs, Index i) {
    return i < pairs.residual.size() ? pairs.residual[i] : 0.0;
  };
  for (Index j = 0; j < total; ++j) {
    const Index i = order[static_cast<std::size_t>(j)];
    merged.omega2[j] = value(i);
    merged.modes.col(j) =
        i < first.size() ? first.modes.col(i) : second.modes.col(i - first.size());
    merged.residual[j] =
        i < first.size() ? residual_of(first, i) : residual_of(second, i - first.size());
  }
  return merged;
}

/// Deterministic start vector (uniform in [−½, ½]); a new seed per attempt gives a new Krylov
/// space.
Eigen::VectorXd start_vector(Index n, unsigned seed) {
  std::mt19937_64 generator(seed);
  std::uniform_real_distribution<double> uniform(-0.5, 0.5);
  Eigen::VectorXd v(n);
  for (Index i = 0; i < n; ++i) v[i] = uniform(generator);
  return v;
}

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
std::string eigensolver_name(const ModalOptions& options) {
  return options.block_size > 0 ? "block Krylov-Schur, p = " + std::to_string(options.block_size)
                                : std::string("Spectra Lanczos");
}

/// Columns of a block Krylov–Schur basis for nev wanted pairs with blocks of p: ncv =
/// max(2.5 nev, nev + 2p) + p, but the basis (ncv + p columns of n doubles) is held within
/// max_basis_gb, down to nev + 2p: at 3.7M DOF one column is 29 MB, and 2.5 × 80 of them would
/// not fit next to the factor in 24 GB. A smaller ncv costs restarts, not accuracy. Measured on the
/// coach at 176k DOF (58 modes, nev 63, p = 8; block solves / Lanczos s): ncv = 2 nev + p 52 /
/// 15.0 s, 2.5 nev + p 45 / 12.6 s, 3 nev + p 49 / 14.1 s (fewer restarts, longer
/// orthogonalisation); p = 16 needs more vectors (560 at 2.5 nev), p = 4 more block solves (77).
Index block_basis_columns(Index nev, Index p, Index n, double max_basis_gb) {
  const Index wanted = std::max((5 * nev + 1) / 2, nev + 2 * p) + p;
  const double column_gb = 8.0 * static_cast<double>(n) / 1e9;
  const Index budget = static_cast<Index>(max_basis_gb / column_gb) - p;
  return std::max(std::min(wanted, budget), nev + 2 * p);
}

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

/// Dense generalized eigensolve of the whole pencil for tiny problems. K − σM is checked with a
/// dense LLᵀ so that the outcome (FactorizationFailed) is the same as on the CHOLMOD path.
bool solve_dense(const SparseMatrix& K, const SparseMatrix& M, double sigma, EigenPairs& pairs,
                 std::string& error) {
  const SparseMatrix K_full = K.selfadjointView<Eigen::Lower>();
  const SparseMatrix M_full = M.selfadjointView<Eigen::Lower>();
  const Eigen::MatrixXd K_dense(K_full);
  const Eigen::MatrixXd M_dense(M_full);
  Eigen::LLT<Eigen::MatrixXd> shifted(K_dense - sigma * M_dense);
  if (shifted.info() != Eigen::Success) {
    std::ostringstream message;
    message << "K - sigma M is not positive definite for sigma = " << sigma
            << " rad^2/s^2 (dense LL^T, n = " << K.rows()
            << "): M not positive definite, or K has an eigenvalue below sigma";
    error = message.str();
    return false;
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(
      K_dense, M_dense, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (solver.info() != Eigen::Success) {
    error = "dense generalized eigensolve failed: M is not positive definite";
    return false;
  }
  pairs.omega2 = solver.eigenvalues();  // ascending
  pairs.modes = solver.eigenvectors();  // φᵀ M φ = 1
  return true;
}

/// Scales each mode to φᵀMφ = 1 and fixes its sign (largest-magnitude entry positive), so that
/// repeated runs give the same shapes.
void mass_normalise(const SparseMatrix& M, Eigen::MatrixXd& modes) {
  const Eigen::VectorXd modal_masses = symmetric_quadratic_forms(M, modes);
  for (Index j = 0; j < modes.cols(); ++j) {
    auto phi = modes.col(j);
    const double modal_mass = modal_masses[j];
    if (modal_mass > 0.0) phi /= std::sqrt(modal_mass);
    Index largest = 0;
    phi.cwiseAbs().maxCoeff(&largest);
    if (phi[largest] < 0.0) phi = -phi;
  }
}

/// First equation with a non-positive (or non-finite) diagonal mass, or −1. M_ii > 0 is necessary
/// for M SPD (and sufficient for a lumped, diagonal M): it catches the common case of a lumped mass
/// without rotary inertia cheaply, before any factorisation.
Index first_non_positive_mass_diagonal(const SparseMatrix& M, double& value) {
  for (Index col = 0; col < M.outerSize(); ++col) {
    value = 0.0;
    for (SparseMatrix::InnerIterator it(M, col); it; ++it) {
      if (it.row() == col) value = it.value();
    }
    if (!(value > 0.0) || !std::isfinite(value)) return col;
  }
  return -1;
}

/// Relative residuals ‖Kφ − ω²Mφ‖ / max(‖Kφ‖, |ω²|‖Mφ‖, |σ|‖Mφ‖) of the pairs, blockwise.
/// The |σ|‖Mφ‖ floor: for a rigid mode Kφ ≈ 0 and ω² ≈ 0, so the first two terms only compare
/// roundoff with roundoff; |σ| = (2π shift_fraction fmax)² is the scale of the band and of the
/// shift-invert accuracy, which makes the residual of a rigid mode meaningful.
/// If `gram_error` is given, it receives max |ΦᵀMΦ − I| (computed from the same products).
Eigen::VectorXd relative_residuals(const SparseMatrix& K, const SparseMatrix& M,
                                   const Eigen::VectorXd& omega2, const Eigen::MatrixXd& modes,
                                   double shift_scale, double* gram_error) {
  const Index n_modes = omega2.size();
  Eigen::VectorXd relative(n_modes);
  if (gram_error) *gram_error = 0.0;
  SymmetricLowerProduct K_product(K), M_product(M);
  Eigen::MatrixXd K_block, M_block;
  for (Index first = 0; first < n_modes; first += kResidualBlock) {
    const Index width = std::min(kResidualBlock, n_modes - first);
    const auto block = modes.middleCols(first, width);
    K_block.resize(block.rows(), width);
    M_block.resize(block.rows(), width);
    K_product.apply(block, K_block);
    M_product.apply(block, M_block);
    for (Index j = 0; j < width; ++j) {
      const double value = omega2[first + j];
      const double residual = (K_block.col(j) - value * M_block.col(j)).norm();
      const double mass_norm = M_block.col(j).norm();
      const double scale =
          std::max({K_block.col(j).norm(), std::abs(value) * mass_norm, shift_scale * mass_norm});
      relative[first + j] = scale > 0.0 ? residual / scale : residual;
    }
    if (gram_error) {
      // Columns first..first+width of ΦᵀMΦ − I.
      Eigen::MatrixXd gram = gemm_tn(modes, M_block);
      for (Index j = 0; j < width; ++j) gram(first + j, j) -= 1.0;
      *gram_error = std::max(*gram_error, gram.cwiseAbs().maxCoeff());
    }
  }
  return relative;
}

/// Keeps the columns (and values) of `pairs` listed in `keep` (ascending), in place.
void keep_columns(EigenPairs& pairs, const std::vector<Index>& keep) {
  for (std::size_t j = 0; j < keep.size(); ++j) {
    const Index from = keep[j], to = static_cast<Index>(j);
    if (from == to) continue;
    pairs.omega2[to] = pairs.omega2[from];
    pairs.modes.col(to) = pairs.modes.col(from);
    if (pairs.residual.size() > from) pairs.residual[to] = pairs.residual[from];
  }
  const Index kept = static_cast<Index>(keep.size());
  pairs.omega2.conservativeResize(kept);
  if (pairs.residual.size() > 0) pairs.residual.conservativeResize(kept);
  pairs.modes.conservativeResize(pairs.modes.rows(), kept);  // column-major: shrinks in place
}

/// Shift-invert residuals ρ_i = ‖C φ_i − θ_i φ_i‖_M / (|θ_i| ‖φ_i‖_M) of pairs (ω²_i, φ_i), with
/// C = (K − σM)⁻¹ M and θ_i = 1/(ω²_i − σ): the residual the Lanczos iterations converge (in the
/// same M-norm; Ericsson & Ruhe 1980), computed with the operator's factor, blockwise (one block
/// solve and two M products per verification_block_width columns). Unlike ‖Kφ − ω²Mφ‖ it is not
/// amplified by roundoff components along the stiffest modes (C damps them by their θ ≈ 0), so it
/// measures convergence also on meshes with millions of DOF.
template <typename Inverse>
Eigen::VectorXd shift_invert_residuals_with(const Inverse& inverse, const SparseMatrix& M,
                                            double sigma, const Eigen::VectorXd& omega2,
                                            const Eigen::MatrixXd& modes) {
  const Index count = omega2.size();
  Eigen::VectorXd rho(count);
  Eigen::MatrixXd mass_block, residual_block, R;
  // M products with transient buffers: kept ones (~2.5 n × 16 doubles) would stay resident through
  // the block solves, next to the factor, where this check sets the run's peak RSS (1.2 GB more
  // at 3.68M DOF, against 20 GB).
  const Index block_width = verification_block_width(M.rows());
  for (Index first = 0; first < count; first += block_width) {
    const Index width = std::min(block_width, count - first);
    const auto block = modes.middleCols(first, width);
    mass_block.resize(block.rows(), width);
    symmetric_lower_product(M, block, mass_block);
    const Eigen::VectorXd mass_norm2 = block.cwiseProduct(mass_block).colwise().sum().transpose();
    R.resize(block.rows(), width);
    inverse.solve_into(mass_block, R);  // C φ
    Eigen::VectorXd theta(width);
    for (Index j = 0; j < width; ++j) {
      theta[j] = 1.0 / (omega2[first + j] - sigma);
      R.col(j) -= theta[j] * block.col(j);
    }
    residual_block.resize(block.rows(), width);
    symmetric_lower_product(M, R, residual_block);
    for (Index j = 0; j < width; ++j) {
      const double r2 = std::max(R.col(j).dot(residual_block.col(j)), 0.0);
      const double scale = std::abs(theta[j]) * std::sqrt(std::max(mass_norm2[j], 0.0));
      rho[first + j] = scale > 0.0 && std::isfinite(theta[j])
                           ? std::sqrt(r2) / scale
                           : std::numeric_limits<double>::infinity();
    }
  }
  return rho;
}

/// Verifies the pairs of one Lanczos run before they count towards the certificate or are locked:
///  - each vector is M-orthogonalised against the locked modes (twice, classical Gram–Schmidt):
///    within a repeated eigenvalue this keeps an eigenvector, and a vector that is (almost) a
///    copy of a locked one (remaining M-norm < ½) is dropped as a duplicate;
///  - a pair whose shift-invert residual ρ exceeds kShiftInvertResidualLimit is dropped:
///    convergence flags can be stale when a run stops on max_iterations, and a wrong pair must
///    neither be counted nor deflated. ρ is computed with `inverse`, the factor of the run at σ.
/// Blockwise (verification_block_width columns, BLAS-3 against the locked modes) and in place:
/// `pairs` is consumed, the accepted ones are returned in its storage with their ρ.
template <typename Inverse>
EigenPairs verified_pairs(const Inverse& inverse, double sigma, const SparseMatrix& M,
                          const EigenPairs& locked, EigenPairs pairs, Index& n_rejected,
                          double& seconds) {
  const auto start = Clock::now();
  const Index count = pairs.size();
  std::vector<Index> keep;
  Eigen::MatrixXd mass_block;
  SymmetricLowerProduct M_product(M);
  const Index block_width = verification_block_width(M.rows());
  for (Index first = 0; first < count; first += block_width) {
    const Index width = std::min(block_width, count - first);
    auto block = pairs.modes.middleCols(first, width);
    mass_block.resize(block.rows(), width);
    for (int pass = 0; pass < 2 && locked.size() > 0; ++pass) {
      M_product.apply(block, mass_block);
      subtract_product(block, locked.modes, gemm_tn(locked.modes, mass_block));
    }
    M_product.apply(block, mass_block);
    for (Index j = 0; j < width; ++j) {
      const double modal_mass = block.col(j).dot(mass_block.col(j));
      if (!(modal_mass > 0.25)) continue;  // duplicate of a locked mode (or M-indefinite)
      block.col(j) /= std::sqrt(modal_mass);
      keep.push_back(first + j);
    }
  }
  M_product.release();  // not kept through the block solves below: the factor is alive (peak RSS)
  pairs.residual.resize(0);
  keep_columns(pairs, keep);
  pairs.residual = shift_invert_residuals_with(inverse, M, sigma, pairs.omega2, pairs.modes);
  std::vector<Index> good;
  for (Index j = 0; j < pairs.size(); ++j)
    if (pairs.residual[j] <= kShiftInvertResidualLimit) good.push_back(j);
  keep_columns(pairs, good);
  n_rejected = count - pairs.size();
  seconds += seconds_since(start);
  return pairs;
}

enum class Verdict { Certified, Missing, Contradiction };

// --- Spectrum slicing (modal_solver.hpp)
// -----------------------------------------------------------

/// Modes certified per slice when ModalOptions::slice_modes = 0. The single-shift Lanczos costs
/// ~ n·ncv² per restart with ncv ≈ 2.2 N (reorthogonalisation: 111 s of 113 s for 201 modes at 90k
/// DOF); a slice of S modes costs ~ n·(2.5 S)² plus one factorisation, so S is a few dozen.
constexpr Index kAutoSliceModes = 60;
/// Slicing is used when the modes wanted exceed this many slices (one slice of up to 1.5 S is one
/// shift, exactly the single-shift solver).
constexpr double kSlicingThreshold = 1.5;

Index slice_size_of(const ModalOptions& options) {
  return options.slice_modes > 0 ? Index{options.slice_modes} : kAutoSliceModes;
}

/// Index of the first pair with ω² > limit (ascending pairs), size() when there is none.
Index first_above(const EigenPairs& pairs, double limit) {
  Index first = 0;
  while (first < pairs.size() && !(pairs.omega2[first] > limit)) ++first;
  return first;
}

/// Pairs of `pairs` with ω² > limit (ascending input, ascending output).
EigenPairs pairs_above(const EigenPairs& pairs, double limit) {
  const Index first = first_above(pairs, limit);
  EigenPairs above;
  above.omega2 = pairs.omega2.tail(pairs.size() - first);
  above.modes = pairs.modes.rightCols(pairs.size() - first);
  if (pairs.residual.size() == pairs.size())
    above.residual = pairs.residual.tail(pairs.size() - first);
  return above;
}

Index count_in(const EigenPairs& pairs, double lower, double upper) {
  Index count = 0;
  for (Index j = 0; j < pairs.size(); ++j)
    if (pairs.omega2[j] > lower && pairs.omega2[j] < upper) ++count;
  return count;
}

/// The common end of both band solves: a result the solver called converged is downgraded to
/// NotConverged when its eigenpairs fail the residual or M-orthogonality check; the message gets
/// the reader's notes; the verdict is logged.
ModalResult finish_result(ModalResult result, std::ostringstream& message, const std::string& notes,
                          const ProgressLog& log) {
  if (result.status == ModalStatus::Converged &&
      (result.max_shift_invert_residual > kShiftInvertResidualLimit ||
       result.max_orthogonality_error > kOrthogonalityLimit ||
       result.max_residual > kResidualLimit)) {
    result.status = ModalStatus::NotConverged;
    message << " But the eigenpairs fail the check: max shift-invert residual "
            << result.max_shift_invert_residual << " (limit " << kShiftInvertResidualLimit
            << "), max |Phi^T M Phi - I| " << result.max_orthogonality_error << " (limit "
            << kOrthogonalityLimit << "), max relative residual " << result.max_residual
            << " (limit " << kResidualLimit << ").";
  }
  message << notes;
  result.message = message.str();
  log(to_string(result.status), ": ", result.message, " max shift-invert residual ",
      result.max_shift_invert_residual, ", max relative residual ", result.max_residual,
      ", orthogonality ", result.max_orthogonality_error);
  return result;
}

/// Copies the verified shift-invert residuals of the first `kept` pairs into the result.
void set_shift_invert_residuals(ModalResult& result, const EigenPairs& pairs, Index kept) {
  result.shift_invert_residual = pairs.residual.size() >= kept
                                     ? Eigen::VectorXd(pairs.residual.head(kept))
                                     : Eigen::VectorXd::Zero(kept);
  result.max_shift_invert_residual = kept > 0 ? result.shift_invert_residual.maxCoeff() : 0.0;
}

/// The request (core/modal_request.hpp) as eigenvalue indices and certificate points. Modes are
/// computed from the bottom of the spectrum (σ < 0); those below the band's lower end (count_low of
/// them) are dropped at the end.
struct BandPlan {
  double omega2_low = -std::numeric_limits<double>::infinity();  ///< −∞: open
  double omega2_high = std::numeric_limits<double>::infinity();  ///< +∞: open
  int count_low = 0;  ///< ν(ω²_low): modes below the band (0 when open)
  /// The count at ω²_high was made before the eigensolve (n_band valid): the certificate is the
  /// band's when n_band ≤ k_max, else (gap) a count between modes k_max and k_max + 1.
  bool band_counted = false;
  int n_band = std::numeric_limits<int>::max() / 2;  ///< ν(ω²_high) when band_counted
  /// The certificate is a count in the gap between mode k_max and k_max + 1 (1-based, from the
  /// bottom) — or, when the band's top comes first (solve-first with a finite ω²_high), the count
  /// at ω²_high.
  bool gap = false;
  Index k_max = 0;                ///< last wanted mode from the bottom (count_low + N)
  Index wanted = 0;               ///< modes to compute from the bottom (k_max + 1 for a gap)
  bool cap_is_max_modes = false;  ///< N is the max_modes cap (the request has no n_modes)
  double f_low_hz() const { return frequency_hz(omega2_low); }
  double f_high_hz() const { return frequency_hz(omega2_high); }
};

/// Records one Sturm count of the certificate.
void add_certificate_point(ModalResult& result, const std::string& what, double omega2, int count) {
  for (const auto& point : result.certificate)
    if (point.omega2 == omega2 && point.count == count) return;
  result.certificate.push_back({what, omega2, count});
}

/// The band solved slice by slice (modal_solver.hpp, "Many modes"). Called after the Sturm count
/// at fmax; `result` carries σ₀, ω²max and the count timings. Slice k:
///  1. operator: CHOLMOD LLᵀ at σ₀ (k = 0) or the MUMPS LDLᵀ at its lower boundary b_k (computed
///     at the end of slice k − 1, with the count ν(b_k));
///  2. one Lanczos run for S + margin modes (all remaining ones if ≤ 1.5 S), with the found modes
///     of the last two slice widths below deflated (closer modes below b_k would otherwise be
///     re-found: |θ| = 1/|ω² − b_k| is largest on both sides of the shift); pairs at or below b_k
///     are dropped (that region is already certified complete);
///  3. upper boundary: fmax when the run reached beyond it, else the midpoint of the widest
///     relative gap between found modes S/2 … S + margin/2 above b_k, at least `guard` modes below
///     the highest one found (Lanczos converges roughly outward from the shift, so the last
///     converged values may have unconverged neighbours);
///  4. MUMPS LDLᵀ at the upper boundary: ν(upper) certifies the slice (modes found in the slice
///     = ν(upper) − ν(b_k)) and is the next slice's operator;
///  5. missing modes: the slice's own shift is refactorised (one factor alive at a time) and
///     re-run with every found mode of the window deflated and a new start vector, up to
///     max_attempts runs; then the upper factor is recomputed for the next slice.
ModalResult solve_sliced(const SparseMatrix& K, const SparseMatrix& M, const ModalOptions& options,
                         const ProgressLog& log, const BandPlan& plan, std::string notes,
                         ModalResult result) {
  const Index n = K.rows();
  const double sigma0 = result.shift_omega2;
  const double omega2_max =
      plan.band_counted ? plan.omega2_high : std::numeric_limits<double>::infinity();
  const int n_band = plan.n_band;
  const bool capped = plan.gap;
  const Index wanted = plan.wanted;
  const double scale = std::abs(sigma0);
  const Index slice_size = slice_size_of(options);
  constexpr double kInfinity = std::numeric_limits<double>::infinity();

  CholmodShiftInvert cholmod(K, M);
  MumpsShiftInvert mumps(K, M);
  EigenPairs found;
  found.omega2.resize(0);
  found.modes.resize(n, 0);
  auto solves = [&] { return cholmod.n_solves() + mumps.n_solves(); };

  // Factorises at a slice shift (CHOLMOD for the first slice, MUMPS with inertia otherwise),
  // releasing the previous factor first.
  auto factorize_at = [&](bool first, double shift, SturmCountResult& count, std::string& error,
                          double& seconds) {
    cholmod.release();
    mumps.release();
    const auto start = Clock::now();
    bool ok = true;
    if (first) {
      try {
        cholmod.set_shift(shift);
      } catch (const NumericalError& failure) {
        error = failure.what();
        ok = false;
      }
    } else {
      log("MUMPS LDL^T at ", frequency_hz(shift), " Hz (slice boundary, shift ", shift,
          " rad^2/s^2)");
      count = mumps.factorize(shift);
      if (!count.ok) {
        error = "MUMPS LDL^T of K - s M at the slice boundary s = " + std::to_string(shift) +
                " rad^2/s^2 failed: " + count.message;
        ok = false;
      }
    }
    seconds = seconds_since(start);
    result.timings.factorize += seconds;
    return ok;
  };

  bool last_run_converged = true;
  bool saw_non_finite = false;
  // One Lanczos run with the current factor at `shift`; keeps the verified pairs above keep_above.
  auto run_slice = [&](bool first, double shift, double keep_above, double deflate_above, Index nev,
                       unsigned seed, ModalSlice& record) -> Index {
    const EigenPairs deflation = pairs_above(found, deflate_above);
    const Index available = n - deflation.size();
    Index ncv = std::max(2 * nev + 1, nev + 20);
    ncv = std::min(ncv, available - 1);
    nev = std::min(nev, ncv - 2);
    if (nev < 1) {
      last_run_converged = false;
      return 0;
    }
    record.n_requested = record.n_runs == 0 ? static_cast<int>(nev) : record.n_requested;
    result.n_requested = static_cast<int>(nev);
    log("slice ", result.slices.size() + 1, " run ", record.n_runs + 1, ": shift ", shift,
        " rad^2/s^2, nev=", nev, ", ncv=", ncv, ", ", deflation.size(), " deflated");
    Eigen::VectorXd start = start_vector(n, seed);
    const long solves_before = solves();
    LanczosRun run;
    if (options.block_size > 0) {
      // Block Krylov–Schur: the wanted side is above the shift (θ > 0 ⇔ ω² > σ), the modes below
      // b_k are already certified.
      // All nev must converge here: the modes beyond the target place the next slice boundary.
      run = first ? run_block(cholmod, M, deflation.modes, nev, nev, shift, seed, options, log)
                  : run_block(mumps, M, deflation.modes, nev, nev, shift, seed, options, log);
      if (run.no_room) {
        last_run_converged = false;
        return 0;
      }
    } else if (first) {
      DeflatedShiftInvert<CholmodShiftInvert> op(cholmod, M, deflation.modes, shift);
      op.project(start.data());
      run = run_lanczos(op, M, nev, ncv, shift, start, options, log);
    } else {
      DeflatedShiftInvert<MumpsShiftInvert> op(mumps, M, deflation.modes, shift);
      op.project(start.data());
      run = run_lanczos(op, M, nev, ncv, shift, start, options, log);
    }
    ++record.n_runs;
    record.n_solves += solves() - solves_before;
    record.lanczos_seconds += run.lanczos_seconds;
    result.timings.lanczos += run.lanczos_seconds;
    last_run_converged = run.all_converged && run.error.empty();
    saw_non_finite = saw_non_finite || run.non_finite;
    Index n_rejected = 0;
    const EigenPairs verified =
        first ? verified_pairs(cholmod, shift, M, deflation, std::move(run.pairs), n_rejected,
                               result.timings.verification)
              : verified_pairs(mumps, shift, M, deflation, std::move(run.pairs), n_rejected,
                               result.timings.verification);
    if (n_rejected > 0) last_run_converged = false;
    EigenPairs fresh = pairs_above(verified, keep_above);
    log("  ", run.pairs.size(), " of ", nev, " converged in ", run.lanczos_seconds, " s, ",
        fresh.size(), " new above the lower boundary", run.error.empty() ? "" : " - " + run.error);
    const Index n_fresh = fresh.size();
    found = merge_sorted(std::move(found), std::move(fresh), n);
    return n_fresh;
  };

  auto fail = [&](ModalStatus status, const std::string& message) {
    cholmod.release();
    mumps.release();
    result.status = status;
    result.message = message + notes;
    const Index kept = count_in(found, -kInfinity, std::nextafter(omega2_max, kInfinity));
    result.omega2 = found.omega2.head(kept);
    result.modes = found.modes.leftCols(kept);
    set_shift_invert_residuals(result, found, kept);
    mass_normalise(M, result.modes);
    compute_modal_residuals(K, M, result);
    log(to_string(status), ": ", result.message);
    return result;
  };

  bool first = true;
  double lower = sigma0;  // lower boundary of the current slice (σ₀ for the first)
  int count_lower = 0;    // ν(lower): σ₀ lies below every eigenvalue (K − σ₀M SPD)
  double width_max = 0.0;
  ModalSlice record;
  record.shift_omega2 = sigma0;
  record.lower_omega2 = sigma0;
  record.factorization = "cholmod_llt";
  {
    SturmCountResult unused;
    std::string error;
    log("factorising K - sigma M (n=", n, ", nnz=", K.nonZeros(), " + ", M.nonZeros(),
        " lower), sigma=", sigma0, " rad^2/s^2; ", wanted, " modes in slices of ~", slice_size);
    if (!factorize_at(true, sigma0, unused, error, record.factorize_seconds))
      return fail(ModalStatus::FactorizationFailed, error);
  }
  for (int slice = 0;; ++slice) {
    const double shift = record.shift_omega2;
    const double keep_above = first ? -kInfinity : lower;
    const double deflate_above = first ? -kInfinity : lower - 2.0 * width_max;
    const Index remaining = (capped ? wanted : Index{n_band}) - count_lower;
    const bool take_all = static_cast<double>(remaining) <= kSlicingThreshold * slice_size;
    const Index target = take_all ? remaining : slice_size;
    const Index margin = std::max(target / 4, Index{8});
    const Index guard = std::max(margin / 2, Index{3});
    auto seed = [&](int run) {
      return 20240u + 1000u * static_cast<unsigned>(slice) + static_cast<unsigned>(run);
    };

    // 2./3. Runs until the boundary can be placed: fmax reached, or enough modes above b_k.
    double upper = omega2_max;
    int count_upper = n_band;
    bool at_fmax = false;
    Index nev = target + margin;
    for (;;) {
      run_slice(first, shift, keep_above, deflate_above, nev, seed(record.n_runs), record);
      // The values above b_k (the modes are not needed to place the boundary).
      const Eigen::VectorXd fresh_omega2 =
          found.omega2.tail(found.size() - first_above(found, keep_above));
      const Index F = fresh_omega2.size();
      Index below_fmax = 0;
      while (below_fmax < F && fresh_omega2[below_fmax] <= omega2_max) ++below_fmax;
      if (F > below_fmax || below_fmax >= Index{n_band} - count_lower) {
        at_fmax = true;
        break;
      }
      // Widest relative gap a_j | a_{j+1} (j 1-based) with j in [target/2, min(target + margin/2,
      // F − guard)]; a gap must exceed kClusterRelativeGap (one repeated eigenvalue otherwise).
      const Index hi = std::min(target + margin / 2, F - guard);
      // The last slice of a capped band should reach mode `wanted`: no early boundary there.
      const Index lo = std::max(Index{1}, std::min(take_all ? target : target / 2, hi));
      Index best = 0;
      double best_gap = 0.0;
      for (Index j = lo; j <= hi; ++j) {
        const double a = fresh_omega2[j - 1], b = fresh_omega2[j];
        const double gap = (b - a) / std::max({std::abs(a), std::abs(b), scale});
        if (gap > best_gap) {
          best_gap = gap;
          best = j;
        }
      }
      if (best > 0 && best_gap > kClusterRelativeGap) {
        upper = 0.5 * (fresh_omega2[best - 1] + fresh_omega2[best]);
        break;
      }
      if (record.n_runs >= options.max_attempts) {
        std::ostringstream message;
        message << "slice " << slice + 1 << " above " << frequency_hz(std::max(lower, 0.0))
                << " Hz: only " << F << " modes converged above its lower boundary after "
                << record.n_runs << " run(s), no boundary for the next slice.";
        return fail(last_run_converged ? ModalStatus::SturmMismatch : ModalStatus::NotConverged,
                    message.str());
      }
      nev = 2 * nev;  // too few modes converged above b_k: a larger subspace
    }

    // 4. Count at the upper boundary (and the next slice's operator).
    double upper_factorize_seconds = 0.0;
    if (!at_fmax) {
      SturmCountResult count;
      std::string error;
      if (!factorize_at(false, upper, count, error, upper_factorize_seconds))
        return fail(ModalStatus::FactorizationFailed, error);
      count_upper = count.negative_pivots;
      if (count.null_pivots > 0) {
        notes += " The slice boundary at " + std::to_string(frequency_hz(upper)) +
                 " Hz is numerically an eigenvalue (null pivots).";
      }
    }
    const Index expected = count_upper - count_lower;
    Index in_slice = count_in(found, keep_above, upper);
    log("slice ", slice + 1, " (", frequency_hz(std::max(lower, 0.0)), ", ", frequency_hz(upper),
        ") Hz: ", in_slice, " modes found, Sturm counts ", count_lower, " -> ", count_upper);

    // 5. Missing modes: re-run with the slice's own factor.
    bool upper_factor_lost = false;
    while (in_slice < expected && record.n_runs < options.max_attempts) {
      if (!at_fmax) {
        SturmCountResult unused;
        std::string error;
        double seconds = 0.0;
        if (!factorize_at(first, shift, unused, error, seconds))
          return fail(ModalStatus::FactorizationFailed, error);
        record.factorize_seconds += seconds;
        upper_factor_lost = true;
      }
      const Index missing = expected - in_slice;
      log("slice ", slice + 1, ": ", missing, " mode(s) missing, deflated re-run");
      const Index retry_margin = margin << (record.n_runs - 1);
      run_slice(first, shift, keep_above, deflate_above, missing + retry_margin,
                seed(record.n_runs), record);
      in_slice = count_in(found, keep_above, upper);
    }
    result.n_attempts = std::max(result.n_attempts, record.n_runs);
    if (in_slice != expected) {
      std::ostringstream message;
      message << "Sturm mismatch in slice " << slice + 1 << " ("
              << frequency_hz(std::max(lower, 0.0)) << ", " << frequency_hz(upper)
              << ") Hz: " << in_slice << " modes found, Sturm counts " << count_lower << " and "
              << count_upper << " give " << expected << ", after " << record.n_runs << " run(s).";
      if (!last_run_converged)
        message << " The Lanczos iteration did not converge all requested modes.";
      if (saw_non_finite) message << " Non-finite Ritz values: M may not be positive definite.";
      const ModalStatus status = in_slice < expected && !last_run_converged
                                     ? ModalStatus::NotConverged
                                     : ModalStatus::SturmMismatch;
      return fail(status, message.str());
    }
    record.upper_omega2 = upper;
    record.sturm_lower = count_lower;
    record.sturm_upper = count_upper;
    record.n_modes = static_cast<int>(expected);
    result.slices.push_back(record);
    width_max = std::max(width_max, upper - std::max(lower, 0.0));
    count_lower = count_upper;
    lower = upper;
    first = false;
    if (at_fmax || (capped && count_lower >= wanted)) break;

    record = ModalSlice{};
    record.shift_omega2 = upper;
    record.lower_omega2 = upper;
    record.factorization = "mumps_ldlt";
    record.factorize_seconds = upper_factorize_seconds;
    if (upper_factor_lost) {
      SturmCountResult count;
      std::string error;
      double seconds = 0.0;
      if (!factorize_at(false, upper, count, error, seconds))
        return fail(ModalStatus::FactorizationFailed, error);
      record.factorize_seconds += seconds;
      if (count.negative_pivots != count_upper) {
        return fail(ModalStatus::FactorizationFailed,
                    "MUMPS gave two different inertias at the same shift " + std::to_string(upper) +
                        " rad^2/s^2.");
      }
    }
  }
  cholmod.release();
  mumps.release();
  result.n_operator_applications = static_cast<int>(solves());
  result.eigensolver = eigensolver_name(options);

  // Certified: every mode below `lower` is in `found` (the slice counts add up to ν(lower)).
  Index kept = count_lower;
  result.sturm_count = n_band;
  result.sturm_shift_omega2 = omega2_max;
  std::ostringstream message;
  if (capped) {
    // As in the single-shift solver: back off below a repeated eigenvalue split by the cap, count
    // at the midpoint between mode k and k + 1.
    const Index k_max = plan.k_max;
    Index k = k_max;
    auto same_eigenvalue = [&](Index upper_index) {
      const double a = found.omega2[upper_index - 1], b = found.omega2[upper_index];
      return b - a <= kClusterRelativeGap * std::max({std::abs(a), std::abs(b), scale});
    };
    while (k >= 1 && same_eigenvalue(k)) --k;
    if (k == 0) {
      return fail(ModalStatus::SturmMismatch,
                  "capped band: the lowest " + std::to_string(k_max + 1) +
                      " modes are one repeated eigenvalue, no Sturm shift separates them.");
    }
    const double midpoint = 0.5 * (found.omega2[k - 1] + found.omega2[k]);
    const auto start = Clock::now();
    const SturmCountResult mid = sturm_count(K, M, midpoint);
    result.timings.sturm += seconds_since(start);
    log("Sturm count at ", frequency_hz(midpoint), " Hz (between modes ", k, " and ", k + 1,
        "): ", mid.negative_pivots);
    result.sturm_count = mid.negative_pivots;
    result.sturm_shift_omega2 = midpoint;
    result.capped = plan.cap_is_max_modes;
    add_certificate_point(result,
                          "between modes " + std::to_string(k) + " and " + std::to_string(k + 1),
                          midpoint, mid.negative_pivots);
    if (!mid.ok || mid.negative_pivots != k) {
      std::ostringstream failure;
      failure << "Sturm mismatch: " << k << " modes found below " << frequency_hz(midpoint)
              << " Hz, Sturm count " << mid.negative_pivots << " " << mid.message;
      return fail(ModalStatus::SturmMismatch, failure.str());
    }
    if (k < k_max) {
      notes += " The mode count " + std::to_string(k_max - plan.count_low) +
               " splits a repeated eigenvalue: " + std::to_string(k - plan.count_low) +
               " modes reported.";
    }
    kept = k;
    message << kept - plan.count_low << " lowest modes";
    if (plan.band_counted) message << " (of " << n_band - plan.count_low << " in the band)";
    message << ", certified by the Sturm count " << mid.negative_pivots << " at "
            << frequency_hz(midpoint) << " Hz";
  } else {
    CARBODY_ASSERT(count_lower == n_band);
    add_certificate_point(result, "band top", omega2_max, n_band);
    message << kept - plan.count_low << " modes below " << plan.f_high_hz()
            << " Hz, certified by the Sturm count " << n_band;
  }
  message << " (" << result.slices.size() << " slices, each certified by the Sturm counts at its"
          << " boundaries).";
  result.omega2 = found.omega2.head(kept);
  set_shift_invert_residuals(result, found, kept);
  found.modes.conservativeResize(n, kept);  // in place (column-major), no n × N copy
  result.modes = std::move(found.modes);
  found = EigenPairs{};
  mass_normalise(M, result.modes);
  compute_modal_residuals(K, M, result);
  result.status = ModalStatus::Converged;
  return finish_result(std::move(result), message, notes, log);
}

/// Refines the m lowest of a dense solve's pairs by two steps of subspace iteration with the
/// factor of K − σM, each followed by a Rayleigh–Ritz projection (Bathe, Finite Element
/// Procedures, 1996, §11.6): the dense eigensolver's eigenvalues carry an error ~ ε λ_max, large
/// relative to the lowest ones on a stiff model; each step divides the error components along a
/// mode j > m by (λ_j − σ)/(λ_i − σ). Nothing is changed when m covers the whole space (the
/// projection would be the dense problem again) or a projected problem fails.
template <typename Inverse>
void refine_lowest_pairs(const Inverse& inverse, const SparseMatrix& K, const SparseMatrix& M,
                         Index m, EigenPairs& pairs) {
  const Index n = K.rows();
  if (m <= 0 || m >= n || pairs.size() < m) return;
  Eigen::MatrixXd X = pairs.modes.leftCols(m);
  Eigen::VectorXd values;
  Eigen::MatrixXd MX(n, m), Y(n, m), KY(n, m), MY(n, m);
  for (int step = 0; step < 2; ++step) {
    symmetric_lower_product(M, X, MX);
    inverse.solve_into(MX, Y);
    // Unit M-norm columns: Y's columns scale like 1/(λ − σ), whose spread would make the projected
    // mass matrix ill-conditioned for its Cholesky factor.
    symmetric_lower_product(M, Y, MY);
    for (Index j = 0; j < m; ++j) {
      const double norm = std::sqrt(std::max(Y.col(j).dot(MY.col(j)), 0.0));
      if (norm > 0.0) Y.col(j) /= norm;
    }
    symmetric_lower_product(K, Y, KY);
    symmetric_lower_product(M, Y, MY);
    Eigen::MatrixXd K_reduced = Y.transpose() * KY, M_reduced = Y.transpose() * MY;
    K_reduced = 0.5 * (K_reduced + K_reduced.transpose()).eval();
    M_reduced = 0.5 * (M_reduced + M_reduced.transpose()).eval();
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> projected(
        K_reduced, M_reduced, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
    if (projected.info() != Eigen::Success) return;
    X = Y * projected.eigenvectors();
    values = projected.eigenvalues();
  }
  pairs.modes.leftCols(m) = X;
  pairs.omega2.head(m) = values;
}

/// A trial shift more than this many times the estimated ω² of the top wanted mode below zero is
/// refined (shift_for_lowest).
constexpr double kTrialShiftFarBelow = 3.0;
/// A trial shift nearer zero than the refined one by more than this factor is refined.
constexpr double kTrialShiftNearZero = 16.0;
/// Below this fraction of the trial |σ|, the top wanted ω² is taken as zero (only rigid modes
/// wanted): the trial is kept.
constexpr double kRigidFractionOfTrial = 1e-4;

/// Shift for a request of the N lowest modes, whose band is unknown before the solve, from the
/// first cycle of the run at the trial shift σ_t (run_block's stop_after_first_cycle). Its Ritz
/// value of the top wanted mode, ω²_N (an upper bound: Ritz θ ≤ θ_N on the wanted side), places
/// σ = −shift_fraction² ω²_N as for a band request; the factor is recomputed there only when the
/// trial is off in one of two ways:
///  - far below the band, |σ_t| > kTrialShiftFarBelow · ω²_N: the convergence of the top wanted
///    mode against the next, 1 − ρ ≈ δ ω²_N / (ω²_{N+1} − σ) (δ its relative gap), makes the
///    Krylov iterations grow like √(1 + |σ|/ω²_N), at the threshold about twice those at the
///    refined shift, more than a factorisation costs. Measured (validation/BENCHMARKS.md, the
///    35k-node box, the 30 lowest, |σ_t|/ω²_N = 0.62): 23 block solves at the trial against 20
///    after refactoring, where the factorisation costs about 14 block solves;
///  - near zero against the band, |σ| > kTrialShiftNearZero · |σ_t|: the rigid and lowest modes
///    (θ ≤ 1/|σ_t|) then dwarf the top wanted θ_N = 1/(ω²_N − σ_t), and the roundoff floor of the
///    wanted residuals, relative to the largest θ, rises with θ_1/θ_N — the free plate of
///    tests/regression (pyn_plate_py_freefree, elastic modes from 6.3 kHz, θ_1/θ_10 ~ 10⁷) is not
///    converged after three attempts at the 2.5 Hz trial.
/// Returns σ_t when it is kept (also when ω²_N < kRigidFractionOfTrial · |σ_t|: only rigid modes
/// wanted, a shift near 0 would make K − σM nearly singular on a free body; or when the cycle did
/// not reach mode N).
double shift_for_lowest(double trial, const Eigen::VectorXd& omega2, Index wanted,
                        double shift_fraction) {
  if (wanted < 1 || omega2.size() < wanted) return trial;
  const double top = omega2[wanted - 1];
  if (!(top > kRigidFractionOfTrial * -trial)) return trial;
  const double refined = -shift_fraction * shift_fraction * top;
  const bool far_below = -trial > kTrialShiftFarBelow * top;
  const bool near_zero = -refined > kTrialShiftNearZero * -trial;
  return far_below || near_zero ? refined : trial;
}

/// Drops the `count` lowest pairs (those below the band's lower end) from a finished result.
void drop_below_band(ModalResult& result, Index count) {
  if (count <= 0) return;
  const Index n_modes = result.omega2.size();
  const Index kept = std::max<Index>(n_modes - count, 0);
  result.omega2 = Eigen::VectorXd(result.omega2.tail(kept));
  result.modes = Eigen::MatrixXd(result.modes.rightCols(kept));
  if (result.relative_residual.size() == n_modes)
    result.relative_residual = Eigen::VectorXd(result.relative_residual.tail(kept));
  if (result.shift_invert_residual.size() == n_modes)
    result.shift_invert_residual = Eigen::VectorXd(result.shift_invert_residual.tail(kept));
  result.max_residual = kept > 0 ? result.relative_residual.maxCoeff() : 0.0;
  result.max_shift_invert_residual = kept > 0 ? result.shift_invert_residual.maxCoeff() : 0.0;
}

}  // namespace

ModalResult solve_modal_band(const SparseMatrix& K, const SparseMatrix& M,
                             const ModalOptions& options) {
  CARBODY_REQUIRE(options.fmax_hz > 0.0 && std::isfinite(options.fmax_hz),
                  "solve_modal_band: fmax_hz = " << options.fmax_hz << " must be > 0 [Hz]");
  ModalRequest request;
  request.f_high_hz = options.fmax_hz;
  request.max_modes = options.max_modes;
  request.source = {"api", "solve_modal_band"};
  return solve_modal(K, M, request, options);
}

ModalResult solve_modal(const SparseMatrix& K, const SparseMatrix& M, const ModalRequest& asked,
                        const ModalOptions& options) {
  CARBODY_REQUIRE(K.rows() == K.cols() && M.rows() == M.cols() && K.rows() == M.rows(),
                  "solve_modal: K (" << K.rows() << "x" << K.cols() << ") and M (" << M.rows()
                                     << "x" << M.cols() << ") must be square and of the same size");
  const ModalRequest request = asked.resolved();
  {
    const std::vector<std::string> problems = request_problems(request);
    CARBODY_REQUIRE(problems.empty(), "solve_modal: eigenvalue request ("
                                          << request.source.where << "): " << problems.front());
  }
  CARBODY_REQUIRE(
      options.shift_fraction > 0.0 && std::isfinite(options.shift_fraction),
      "solve_modal: shift_fraction = "
          << options.shift_fraction
          << " must be > 0 (sigma = -(2 pi shift_fraction f_ref)^2 < 0 keeps K - sigma M "
             "positive definite for a free-free model)");
  CARBODY_REQUIRE(options.tolerance > 0.0 && options.tolerance < 1.0,
                  "solve_modal: tolerance = " << options.tolerance << " must be in (0, 1)");
  CARBODY_REQUIRE(options.block_size >= 0,
                  "solve_modal: block_size = " << options.block_size
                                               << " must be >= 0 (0 = single-vector Lanczos)");
  CARBODY_REQUIRE(
      options.slice_modes >= 0,
      "solve_modal: slice_modes = " << options.slice_modes << " must be >= 0 (0 = automatic)");
  CARBODY_REQUIRE(options.max_iterations >= 1 && options.max_attempts >= 1,
                  "solve_modal: max_iterations = " << options.max_iterations
                                                   << " and max_attempts = " << options.max_attempts
                                                   << " must be >= 1");

  const ProgressLog log(options.verbose);
  const Index n = K.rows();
  constexpr double kInfinity = std::numeric_limits<double>::infinity();

  ModalResult result;
  result.request = request;
  result.modes.resize(n, 0);
  result.omega2.resize(0);
  auto finish_empty = [&](ModalStatus status, const std::string& message) {
    result.status = status;
    result.message = message;
    result.omega2.resize(0);
    result.modes.resize(n, 0);
    compute_modal_residuals(K, M, result);
    return result;
  };

  BandPlan plan;
  if (request.f_low_hz) plan.omega2_low = std::pow(2.0 * kPi * *request.f_low_hz, 2);
  if (request.f_high_hz) plan.omega2_high = std::pow(2.0 * kPi * *request.f_high_hz, 2);
  plan.cap_is_max_modes = !request.n_modes.has_value();
  const Index n_asked = request.n_modes ? Index{*request.n_modes} : Index{request.max_modes};
  result.sturm_shift_omega2 = plan.omega2_high;

  if (n == 0) {
    result.sturm_count = 0;
    return finish_empty(ModalStatus::Converged, "empty problem (no free DOF)");
  }

  {
    double diagonal = 0.0;
    const Index bad = first_non_positive_mass_diagonal(M, diagonal);
    if (bad >= 0) {
      std::ostringstream message;
      message << "M is not positive definite: M(" << bad << "," << bad << ") = " << diagonal
              << " at equation " << bad
              << " (a lumped mass without rotary inertia, or a DOF carrying no mass: choose a "
                 "rotary-inertia policy or remove the DOF)";
      return finish_empty(ModalStatus::FactorizationFailed, message.str());
    }
  }

  log("modal solve: ", describe(request), " (", request.source.where, "); n=", n,
      ", nnz(K)=", K.nonZeros(), ", nnz(M)=", M.nonZeros(), " (lower), RSS ", current_rss_gb(),
      " GB");
  auto counted_sturm = [&](double shift, SturmCountResult& count) {
    const auto start = Clock::now();
    count = sturm_count(K, M, shift);
    result.timings.sturm += seconds_since(start);
    return count.ok;
  };
  std::string notes;
  auto null_pivot_note = [&](const SturmCountResult& count, const char* where) {
    if (count.null_pivots > 0) {
      notes += std::string(" The ") + where + " coincides with an eigenvalue to roundoff (" +
               std::to_string(count.null_pivots) + " null pivot(s)): the count is ambiguous.";
    }
  };

  // --- 1. Counts the request needs before the solve: the lower end; the upper end only when many
  // modes are wanted (their number sizes the slices).
  if (request.f_low_hz) {
    SturmCountResult low;
    if (!counted_sturm(plan.omega2_low, low))
      return finish_empty(ModalStatus::FactorizationFailed,
                          "Sturm count at the band's lower end failed: " + low.message);
    plan.count_low = low.negative_pivots;
    null_pivot_note(low, "band's lower end");
    add_certificate_point(result, "band bottom", plan.omega2_low, plan.count_low);
    log("Sturm count at ", *request.f_low_hz, " Hz (band bottom): ", plan.count_low);
  }
  const Index slice_size = slice_size_of(options);
  const Index k_asked = std::min<Index>(plan.count_low + n_asked, n);
  const bool many = static_cast<double>(k_asked + 1) > kSlicingThreshold * slice_size;
  // A band whose cap cannot bind before most of the space (cap ≥ n/2) is a band: count first.
  const bool cap_is_loose = plan.cap_is_max_modes && 2 * k_asked >= n;
  if (request.f_high_hz && (many || cap_is_loose)) {
    SturmCountResult band_count;
    if (!counted_sturm(plan.omega2_high, band_count)) {
      return finish_empty(ModalStatus::FactorizationFailed,
                          "Sturm count at the band's upper end failed: " + band_count.message);
    }
    plan.band_counted = true;
    plan.n_band = band_count.negative_pivots;
    result.sturm_count = plan.n_band;
    null_pivot_note(band_count, "band's upper end");
    log("Sturm count at ", *request.f_high_hz, " Hz: ", plan.n_band, " (", result.timings.sturm,
        " s, RSS ", current_rss_gb(), " GB, peak ", peak_rss_gb(), " GB)");
    if (plan.n_band <= plan.count_low) {
      add_certificate_point(result, "band top", plan.omega2_high, plan.n_band);
      return finish_empty(ModalStatus::Converged, "no eigenvalue in the band (Sturm counts " +
                                                      std::to_string(plan.count_low) + " and " +
                                                      std::to_string(plan.n_band) + ")." + notes);
    }
    if (plan.n_band <= k_asked) {
      plan.wanted = plan.n_band;
    } else {
      plan.gap = true;
      plan.k_max = k_asked;
      plan.wanted = k_asked + 1;
      log(plan.n_band - plan.count_low, " modes in the band > ", n_asked, ": the ", n_asked,
          " lowest");
    }
  } else {
    // Solve first, then one count: between mode k_max and k_max + 1, or at the band's top when
    // the band holds fewer modes.
    plan.gap = true;
    plan.k_max = k_asked;
    plan.wanted = std::min<Index>(k_asked + 1, n);
  }

  // Shift σ = −(2π shift_fraction f_ref)²: f_ref the band top when the band binds (counted), else
  // a trial frequency refined from an estimate of the wanted modes (single-shift solve below).
  const double f_trial =
      request.f_high_hz ? std::min(*request.f_high_hz, kDefaultFmaxHz) : kDefaultFmaxHz;
  const bool shift_from_band = plan.band_counted && !plan.gap;
  double sigma = -std::pow(
      2.0 * kPi * options.shift_fraction * (shift_from_band ? *request.f_high_hz : f_trial), 2);
  result.shift_omega2 = sigma;

  {
    // Spectrum slicing for many modes, when the slices leave room in the space (n ≫ ncv).
    const Index slice_ncv = 2 * (slice_size + std::max(slice_size / 4, Index{8})) + 1;
    if (options.allow_slicing &&
        static_cast<double>(plan.wanted) > kSlicingThreshold * slice_size &&
        n > 4 * slice_ncv + plan.wanted && n > options.dense_max_equations) {
      ModalResult sliced = solve_sliced(K, M, options, log, plan, notes, result);
      drop_below_band(sliced, plan.count_low);
      return sliced;
    }
  }

  // --- 2./3./4. Eigensolve, certificate, retries ------------------------------------------------
  CholmodShiftInvert inverse(K, M);
  EigenPairs locked;
  locked.modes.resize(n, 0);
  EigenPairs accepted;  // certified pairs (sorted)
  Index accepted_count = 0;
  Verdict verdict = Verdict::Missing;
  bool last_run_converged = true;
  bool saw_non_finite = false;
  std::string failure;
  double certified_shift = plan.omega2_high;
  int certified_count = plan.n_band;
  Index missing = plan.wanted;
  std::optional<SturmCountResult> top_count;  // the count at ω²_high, once made
  bool band_bound = false;                    // the band's top, not the count, ended the request
  Index certified_gap_below = 0;              // the certificate's count lies above this mode

  // Applies the certificate to a sorted set of pairs (BandPlan).
  auto certify = [&](const EigenPairs& pairs) -> Verdict {
    Index below_top = 0;
    while (below_top < pairs.size() && pairs.omega2[below_top] <= plan.omega2_high) ++below_top;
    const bool top_first = !plan.band_counted && request.f_high_hz && below_top < pairs.size() &&
                           below_top <= plan.k_max;
    if (!plan.gap || top_first) {
      // Band: the modes found up to ω²_high must number ν(ω²_high).
      if (!plan.band_counted && !top_count) {
        SturmCountResult count;
        if (!counted_sturm(plan.omega2_high, count)) {
          failure = "Sturm count at the band's upper end failed: " + count.message;
          return Verdict::Contradiction;
        }
        null_pivot_note(count, "band's upper end");
        top_count = count;
      }
      const int band_count = plan.band_counted ? plan.n_band : top_count->negative_pivots;
      log("certificate: ", below_top, " modes with f <= ", plan.f_high_hz(), " Hz, Sturm count ",
          band_count);
      accepted_count = below_top;
      certified_shift = plan.omega2_high;
      certified_count = band_count;
      band_bound = true;
      if (below_top == band_count) return Verdict::Certified;
      std::ostringstream message;
      message << "Sturm mismatch: " << below_top << " modes found with f <= " << plan.f_high_hz()
              << " Hz, Sturm count " << band_count << ".";
      failure = message.str();
      missing = band_count - below_top;
      return below_top < band_count ? Verdict::Missing : Verdict::Contradiction;
    }
    band_bound = false;
    const Index k_max = plan.k_max;
    if (k_max >= n) {
      // Every mode of the model is wanted: there is no gap above the last one; the count at +∞
      // is n by definition, and n pairs that pass the checks are all of them.
      accepted_count = std::min(pairs.size(), n);
      certified_shift = kInfinity;
      certified_count = static_cast<int>(n);
      if (pairs.size() >= n) return Verdict::Certified;
      missing = n - pairs.size();
      failure = "only " + std::to_string(pairs.size()) + " of the model's " + std::to_string(n) +
                " modes converged.";
      return Verdict::Missing;
    }
    if (pairs.size() < k_max + 1) {
      missing = k_max + 1 - pairs.size();
      accepted_count = std::min(pairs.size(), k_max);  // returned uncertified if retries run out
      std::ostringstream message;
      message << "only " << pairs.size() << " converged modes, " << k_max + 1
              << " needed to place the Sturm count above mode " << k_max << ".";
      failure = message.str();
      return Verdict::Missing;
    }
    // Back off below a repeated eigenvalue that the count would split (kClusterRelativeGap).
    Index k = k_max;
    auto same_eigenvalue = [&](Index upper) {  // λ_upper and λ_upper+1 (1-based) coincide
      const double lower_value = pairs.omega2[upper - 1];
      const double upper_value = pairs.omega2[upper];
      const double scale =
          std::max({std::abs(lower_value), std::abs(upper_value), std::abs(sigma)});
      return upper_value - lower_value <= kClusterRelativeGap * scale;
    };
    // A cap (max_modes) inside a repeated eigenvalue backs off below it (further down), unless the
    // cluster is the lowest one asked for (max_modes 3 on a free body: the six rigid modes),
    // where nothing would be left; a count N, and such a cap, go above the cluster instead.
    Index below_cluster = k;
    while (below_cluster > plan.count_low && same_eigenvalue(below_cluster)) --below_cluster;
    if (same_eigenvalue(k) && (!plan.cap_is_max_modes || below_cluster == plan.count_low)) {
      // Mode N is one copy of a repeated eigenvalue: the count goes above the whole cluster and N
      // of its copies are reported (as asked; which copies is immaterial, they span one
      // eigenspace with the rest of the cluster).
      Index top = k;
      while (top + 1 < pairs.size() && same_eigenvalue(top)) ++top;
      if (top + 1 >= pairs.size() && same_eigenvalue(top)) {
        missing = std::max<Index>(4, top - k_max);
        accepted_count = k_max;
        failure = "mode " + std::to_string(k_max) +
                  " is in a repeated eigenvalue whose end was not reached by the converged modes.";
        return Verdict::Missing;
      }
      const double midpoint = 0.5 * (pairs.omega2[top - 1] + pairs.omega2[top]);
      SturmCountResult above;
      if (!counted_sturm(midpoint, above)) {
        failure = "Sturm count above the repeated eigenvalue failed: " + above.message;
        return Verdict::Contradiction;
      }
      log("Sturm count at ", frequency_hz(midpoint),
          " Hz (above the repeated eigenvalue, between "
          "modes ",
          top, " and ", top + 1, "): ", above.negative_pivots);
      certified_shift = midpoint;
      certified_count = above.negative_pivots;
      accepted_count = k_max;
      certified_gap_below = top;
      if (above.negative_pivots == top) {
        notes += " Mode " + std::to_string(k_max - plan.count_low) +
                 " is one copy of a repeated eigenvalue (modes up to " +
                 std::to_string(top - plan.count_low) +
                 "): the count is taken above it and the modes asked for are reported.";
        return Verdict::Certified;
      }
      std::ostringstream message;
      message << "Sturm mismatch: " << top << " modes found below " << frequency_hz(midpoint)
              << " Hz, Sturm count " << above.negative_pivots << ".";
      failure = message.str();
      missing = above.negative_pivots - top;
      return above.negative_pivots > top ? Verdict::Missing : Verdict::Contradiction;
    }
    k = below_cluster;
    const double midpoint = 0.5 * (pairs.omega2[k - 1] + pairs.omega2[k]);
    SturmCountResult mid_count;
    if (!counted_sturm(midpoint, mid_count)) {
      failure = "Sturm count between modes " + std::to_string(k) + " and " + std::to_string(k + 1) +
                " failed: " + mid_count.message;
      return Verdict::Contradiction;
    }
    log("Sturm count at ", frequency_hz(midpoint), " Hz (between modes ", k, " and ", k + 1,
        "): ", mid_count.negative_pivots);
    certified_shift = midpoint;
    certified_count = mid_count.negative_pivots;
    accepted_count = k;
    certified_gap_below = k;
    if (mid_count.negative_pivots == k) {
      if (k < k_max) {
        notes += " The mode count " + std::to_string(k_max - plan.count_low) +
                 " splits a repeated eigenvalue: " + std::to_string(k - plan.count_low) +
                 " modes reported.";
      }
      return Verdict::Certified;
    }
    std::ostringstream message;
    message << "Sturm mismatch: " << k << " modes found below " << frequency_hz(midpoint)
            << " Hz, Sturm count " << mid_count.negative_pivots << ".";
    failure = message.str();
    missing = mid_count.negative_pivots - k;
    return mid_count.negative_pivots > k ? Verdict::Missing : Verdict::Contradiction;
  };
  bool used_dense = false;
  bool block_failed = false;      // a block Krylov–Schur run failed: retries use Spectra
  bool spectra_fallback = false;  // Spectra ran although a block size was asked for
  for (int attempt = 1; attempt <= options.max_attempts; ++attempt) {
    result.n_attempts = attempt;
    const Index n_locked = locked.size();
    const Index need = std::max({plan.wanted - n_locked, missing, Index{1}});
    // Growth per retry: margin ×2, subspace ×1.5 on top of the ncv ≥ 2·nev rule.
    const Index margin = std::max(need / 10, Index{4}) << (attempt - 1);
    Index nev = need + margin;
    Index ncv = std::max(2 * nev + 1, nev + 20);
    ncv += (ncv * (attempt - 1)) / 2;
    const Index available = n - n_locked;  // dimension of the deflated space
    const bool whole_space = ncv >= available || nev >= available - 1;

    if ((whole_space && n <= kDenseMaxDofs) || n <= options.dense_max_equations) {
      log("dense generalized eigensolve (n=", n,
          "): the Lanczos subspace would be the whole space");
      result.n_requested = static_cast<int>(plan.wanted);
      const auto start = Clock::now();
      EigenPairs dense;
      std::string error;
      if (!solve_dense(K, M, sigma, dense, error)) {
        result.timings.factorize += seconds_since(start);
        return finish_empty(ModalStatus::FactorizationFailed, error);
      }
      result.timings.lanczos += seconds_since(start);
      accepted = std::move(dense);
      used_dense = true;
      // The same acceptance measure as the Krylov paths, with a factor of K − σM; the wanted
      // pairs are refined on it first (dense eigenvalues are accurate relative to the largest).
      try {
        inverse.set_shift(sigma);
        // The modes the certificate needs (those up to the band top, or the wanted ones) and a
        // margin, at most half the space: the higher dense pairs are accurate relative to
        // themselves already.
        const Index needed = std::min(plan.wanted, first_above(accepted, plan.omega2_high) + 1);
        refine_lowest_pairs(inverse, K, M, std::min<Index>(n / 2, needed + 8), accepted);
        accepted.residual =
            shift_invert_residuals_with(inverse, M, sigma, accepted.omega2, accepted.modes);
      } catch (const NumericalError& error) {
        return finish_empty(ModalStatus::FactorizationFailed, error.what());
      }
      last_run_converged = true;
      verdict = certify(accepted);
      break;  // exact up to roundoff: a retry cannot change the outcome
    }
    if (whole_space) {
      // Too large for the dense fallback: ask Spectra for what its nev < ncv <= n rules allow;
      // the certificate reports what is still missing.
      nev = std::min(nev, available - 2);
      ncv = std::min(n, std::max(ncv, nev + 1));
      if (nev < 1) {
        failure = "no room left for a Lanczos subspace (n = " + std::to_string(n) + ", " +
                  std::to_string(n_locked) + " modes locked).";
        break;
      }
    }
    ncv = std::min(ncv, n);
    result.n_requested = static_cast<int>(nev);

    if (attempt == 1) {
      log("factorising K - sigma M (n=", n, ", nnz=", K.nonZeros(), " + ", M.nonZeros(),
          " lower), sigma=", sigma, " rad^2/s^2");
      const auto factor_start = Clock::now();
      try {
        inverse.set_shift(sigma);
      } catch (const NumericalError& error) {
        result.timings.factorize += seconds_since(factor_start);
        log("factorisation failed: ", error.what());
        return finish_empty(ModalStatus::FactorizationFailed, error.what());
      }
      result.timings.factorize += seconds_since(factor_start);
      release_free_heap();  // the analysis' freed workspaces (METIS), see process_memory.hpp
      log("factorised in ", result.timings.factorize, " s (", inverse.factor_entries(),
          " entries in L, factor ", inverse.factor_gb(), " GB), RSS ", current_rss_gb(),
          " GB, peak ", peak_rss_gb(), " GB");
    }
    log("attempt ", attempt, " of ", options.max_attempts, ", ", n_locked, " locked mode(s)");
    const unsigned seed = 20240u + static_cast<unsigned>(attempt);

    LanczosRun run;
    // The block basis must leave most of the space outside it: on small problems (a basis of
    // more than half the DOFs) the block iteration runs into rank-deficient blocks while
    // Spectra's smaller single-vector basis is exact to roundoff.
    const bool block_fits =
        options.block_size > 0 &&
        2 * (block_basis_columns(nev, options.block_size, n, options.max_basis_gb) +
             options.block_size + n_locked) <=
            n;
    const bool use_block = block_fits && !whole_space && !block_failed;
    // The `need` lowest modes must converge; the margin modes above them need not (see
    // BlockKrylovSchurOptions::required): the certificate checks the count in the band.
    if (use_block && attempt == 1 && !shift_from_band) {
      // The N lowest: the first cycle at the trial shift decides whether to refactorise.
      double refined = sigma;
      run = run_block(
          inverse, M, locked.modes, nev, need, sigma, seed, options, log,
          [&](const Eigen::VectorXd& omega2) {
            refined = shift_for_lowest(sigma, omega2, plan.wanted, options.shift_fraction);
            if (refined != sigma) {
              log("first cycle: the ", plan.wanted, " lowest modes up to about ",
                  frequency_hz(omega2[plan.wanted - 1]), " Hz, far above the trial shift");
            }
            return refined != sigma;
          });
      if (run.stopped) {
        result.timings.lanczos += run.lanczos_seconds;
        result.n_estimate_operator_applications = static_cast<int>(inverse.n_solves());
        log("shift refined from ", sigma, " to ", refined, " rad^2/s^2");
        inverse.release();
        const auto refactor_start = Clock::now();
        try {
          inverse.set_shift(refined);
        } catch (const NumericalError& error) {
          result.timings.factorize += seconds_since(refactor_start);
          return finish_empty(ModalStatus::FactorizationFailed, error.what());
        }
        result.timings.factorize += seconds_since(refactor_start);
        sigma = refined;
        result.shift_omega2 = sigma;
        run = run_block(inverse, M, locked.modes, nev, need, sigma, seed, options, log);
      }
    } else if (use_block) {
      run = run_block(inverse, M, locked.modes, nev, need, sigma, seed, options, log);
    }
    if (!use_block || run.no_room) {
      if (options.block_size > 0) spectra_fallback = true;
      // Spectra on the factor already computed (the deflated operator's set_shift only checks σ).
      DeflatedShiftInvert<CholmodShiftInvert> deflated(inverse, M, locked.modes, sigma);
      Eigen::VectorXd start = start_vector(n, seed);
      deflated.project(start.data());
      run = run_lanczos(deflated, M, nev, ncv, sigma, start, options, log);
    }
    result.timings.lanczos += run.lanczos_seconds;
    last_run_converged = run.all_converged && run.error.empty();
    saw_non_finite = saw_non_finite || run.non_finite;
    log("Lanczos: ", run.pairs.size(), " of ", nev, " converged in ", run.lanczos_seconds, " s (",
        run.n_restarts, " restarts, ", inverse.n_solves(), " solves so far)",
        run.error.empty() ? "" : " - " + run.error);

    Index n_rejected = 0;
    if (!plan.gap) {
      // Pairs far above the band are dropped before the verification (each costs a share of a
      // block solve there): the lowest `margin` above ω²max stay, for a cluster at fmax and as
      // deflation for a retry.
      const Index in_band = first_above(run.pairs, plan.omega2_high);
      const Index keep = std::min(run.pairs.size(), in_band + margin);
      run.pairs.omega2.conservativeResize(keep);
      run.pairs.modes.conservativeResize(n, keep);
    }
    EigenPairs fresh = verified_pairs(inverse, sigma, M, locked, std::move(run.pairs), n_rejected,
                                      result.timings.verification);
    // A block run that did not converge or returned pairs failing the check: the retries use
    // Spectra's single-vector Lanczos instead (seen with a nearly massless structure, M almost
    // singular, where the block basis loses M-orthogonality).
    if (use_block && !run.no_room && (!run.all_converged || n_rejected > 0)) block_failed = true;
    if (n_rejected > 0) {
      log("rejected ", n_rejected,
          " Ritz pair(s): duplicate of a locked mode or shift-invert "
          "residual > ",
          kShiftInvertResidualLimit);
      last_run_converged = false;
    }
    EigenPairs candidates = merge_sorted(locked, std::move(fresh), n);
    verdict = certify(candidates);
    accepted = std::move(candidates);
    if (verdict != Verdict::Missing) break;
    // Lock everything that converged: deflating converged pairs above the band is harmless and
    // keeps the next run from spending its subspace on them.
    locked = accepted;
  }
  result.n_operator_applications = static_cast<int>(inverse.n_solves());
  result.eigensolver = used_dense ? "dense" : eigensolver_name(options);
  if (!used_dense && spectra_fallback) result.eigensolver += " (Spectra Lanczos fallback)";
  result.capped = plan.gap && !band_bound && plan.cap_is_max_modes;
  result.sturm_count = certified_count;
  result.sturm_shift_omega2 = certified_shift;
  if (verdict == Verdict::Certified && std::isfinite(certified_shift)) {
    add_certificate_point(result,
                          band_bound ? std::string("band top")
                                     : "between modes " + std::to_string(certified_gap_below) +
                                           " and " + std::to_string(certified_gap_below + 1),
                          certified_shift, certified_count);
  }
  inverse.release();  // the factor is the largest object: freed before the checks below
  locked = EigenPairs{};

  // --- 5. Normalise, residuals, status ----------------------------------------------------------
  const Index kept = std::min(accepted_count, accepted.size());
  result.omega2 = accepted.omega2.head(kept);
  set_shift_invert_residuals(result, accepted, kept);
  accepted.modes.conservativeResize(n, kept);  // in place (column-major), no n × N copy
  result.modes = std::move(accepted.modes);
  mass_normalise(M, result.modes);
  compute_modal_residuals(K, M, result);
  if (!used_dense) {
    ModalSlice slice;  // the whole band as one slice of the CHOLMOD factor at σ
    slice.shift_omega2 = sigma;
    slice.lower_omega2 = sigma;
    slice.upper_omega2 = certified_shift;
    slice.sturm_upper = certified_count;
    slice.n_modes = static_cast<int>(kept);
    slice.factorization = "cholmod_llt";
    slice.n_runs = result.n_attempts;
    slice.n_requested = result.n_requested;
    slice.n_solves = inverse.n_solves();
    slice.factorize_seconds = result.timings.factorize;
    slice.lanczos_seconds = result.timings.lanczos;
    result.slices.push_back(slice);
  }

  std::ostringstream message;
  if (verdict == Verdict::Certified) {
    result.status = ModalStatus::Converged;
    const Index reported = kept - plan.count_low;
    if (!std::isfinite(certified_shift) && !band_bound) {
      message << "all " << reported << " modes of the model (" << n << " equations).";
    } else if (!band_bound) {
      message << reported << " lowest modes";
      if (plan.band_counted) message << " (of " << plan.n_band - plan.count_low << " in the band)";
      message << ", certified by the Sturm count " << certified_count << " at "
              << frequency_hz(certified_shift) << " Hz.";
    } else {
      message << reported << " modes below " << plan.f_high_hz()
              << " Hz, certified by the Sturm count " << certified_count << ".";
    }
    if (plan.count_low > 0)
      message << " " << plan.count_low << " modes below " << plan.f_low_hz()
              << " Hz (Sturm count) are not reported.";
  } else {
    result.status = last_run_converged ? ModalStatus::SturmMismatch : ModalStatus::NotConverged;
    message << failure;
    if (!last_run_converged)
      message << " The Lanczos iteration did not converge all requested modes.";
    message << " After " << result.n_attempts << " attempt(s).";
    if (saw_non_finite) message << " Non-finite Ritz values: M may not be positive definite.";
  }
  drop_below_band(result, plan.count_low);
  return finish_result(std::move(result), message, notes, log);
}

void compute_modal_residuals(const SparseMatrix& K, const SparseMatrix& M, ModalResult& result) {
  const Index n_modes = result.omega2.size();
  CARBODY_REQUIRE(
      result.modes.cols() == n_modes && (n_modes == 0 || result.modes.rows() == K.rows()),
      "compute_modal_residuals: " << result.modes.rows() << "x" << result.modes.cols()
                                  << " modes for " << n_modes << " eigenvalues and " << K.rows()
                                  << " equations");
  // Denominator max(‖Kφ‖, |ω²|‖Mφ‖, |σ|‖Mφ‖) with σ = result.shift_omega2: see relative_residuals.
  const auto start = Clock::now();
  double gram_error = 0.0;
  result.relative_residual = relative_residuals(K, M, result.omega2, result.modes,
                                                std::abs(result.shift_omega2), &gram_error);
  result.max_residual = n_modes > 0 ? result.relative_residual.maxCoeff() : 0.0;
  result.max_orthogonality_error = gram_error;
  result.timings.verification += seconds_since(start);
}

Eigen::VectorXd shift_invert_residuals(const SparseMatrix& K, const SparseMatrix& M, double sigma,
                                       const Eigen::VectorXd& omega2,
                                       const Eigen::MatrixXd& modes) {
  CARBODY_REQUIRE(modes.cols() == omega2.size() && modes.rows() == K.rows(),
                  "shift_invert_residuals: " << modes.rows() << "x" << modes.cols() << " modes for "
                                             << omega2.size() << " eigenvalues and " << K.rows()
                                             << " equations");
  CholmodShiftInvert inverse(K, M);
  inverse.set_shift(sigma);
  return shift_invert_residuals_with(inverse, M, sigma, omega2, modes);
}

}  // namespace carbody
