/// Band modal solver against closed-form spectra (chain_matrices.hpp), plus failure statuses.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <carbody/core/error.hpp>
#include <carbody/solver/modal_solver.hpp>
#include <chrono>
#include <cmath>
#include <vector>

#include "chain_matrices.hpp"

namespace carbody {
namespace {

ModalOptions quiet_options(double fmax_hz) {
  ModalOptions options;
  options.fmax_hz = fmax_hz;
  options.verbose = false;
  return options;
}

double omega2_of(double frequency_hz) { return std::pow(2.0 * kPi * frequency_hz, 2); }

/// ‖ΦᵀMΦ − I‖max computed here, independently of compute_modal_residuals.
double mass_orthonormality_error(const SparseMatrix& M, const Eigen::MatrixXd& modes) {
  const Eigen::MatrixXd mass_modes = M.selfadjointView<Eigen::Lower>() * modes;
  const Eigen::MatrixXd gram = modes.transpose() * mass_modes;
  return (gram - Eigen::MatrixXd::Identity(modes.cols(), modes.cols())).cwiseAbs().maxCoeff();
}

/// Checks the result against the analytic eigenvalues: same count below fmax and each ω² to
/// `relative` of max(ω², reference_scale).
void expect_matches_analytic(const ModalResult& result, const std::vector<double>& analytic,
                             int expected_count, double relative, double reference_scale) {
  ASSERT_EQ(result.n_modes(), expected_count);
  for (int j = 0; j < expected_count; ++j) {
    const double exact = analytic[static_cast<std::size_t>(j)];
    EXPECT_NEAR(result.omega2[j], exact, relative * std::max(exact, reference_scale))
        << "mode " << j + 1;
  }
}

TEST(ModalSolver, FixedFreeChain1000DofBandMatchesAnalytic) {
  const int n = 1000;
  const double k = 1e6, m = 1.0;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, k);
  const SparseMatrix M = test::lumped_mass(n, m);
  const std::vector<double> analytic = test::fixed_free_chain_omega2(n, k, m);
  const double fmax = test::hz_between(analytic[29], analytic[30]);  // 30 modes below fmax
  const int expected = test::count_below(analytic, omega2_of(fmax));
  ASSERT_EQ(expected, 30);

  const auto start = std::chrono::steady_clock::now();
  const ModalResult result = solve_modal_band(K, M, quiet_options(fmax));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  RecordProperty("solve_seconds", std::to_string(seconds));
  std::printf(
      "[ timing   ] 1000-DOF chain, %d modes below %.3f Hz: %.3f s (factorise %.4f s, "
      "Lanczos %.4f s, Sturm %.4f s, %d solves, %d attempt(s))\n",
      result.n_modes(), fmax, seconds, result.timings.factorize, result.timings.lanczos,
      result.timings.sturm, result.n_operator_applications, result.n_attempts);

  EXPECT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_FALSE(result.capped);
  EXPECT_EQ(result.sturm_count, expected);
  EXPECT_DOUBLE_EQ(result.sturm_shift_omega2, omega2_of(fmax));
  EXPECT_DOUBLE_EQ(result.shift_omega2, -omega2_of(0.1 * fmax));
  expect_matches_analytic(result, analytic, expected, 1e-9, 0.0);
  EXPECT_LT(result.max_residual, 1e-8);
  EXPECT_LT(result.max_orthogonality_error, 1e-8);
  EXPECT_LT(mass_orthonormality_error(M, result.modes), 1e-8);
  EXPECT_GT(result.n_operator_applications, 0);
  EXPECT_GE(result.timings.factorize, 0.0);
  for (int j = 1; j < result.n_modes(); ++j) EXPECT_LE(result.omega2[j - 1], result.omega2[j]);
}

TEST(ModalSolver, EveryEigensolverAndAMemoryBoundBasisGiveTheAnalyticBand) {
  // The single-shift band through Spectra (block size 0 below) and the block Krylov–Schur with
  // blocks of 1, 4 and 16, and with a basis capped by max_basis_gb down to its floor nev + 2p: the
  // same 30 analytic eigenvalues, certified.
  const int n = 1000;
  const double k = 1e6, m = 1.0;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, k);
  const SparseMatrix M = test::lumped_mass(n, m);
  const std::vector<double> analytic = test::fixed_free_chain_omega2(n, k, m);
  const double fmax = test::hz_between(analytic[29], analytic[30]);
  struct Variant {
    int block_size;
    double max_basis_gb;
  };
  for (const Variant variant :
       {Variant{0, 4.0}, Variant{1, 4.0}, Variant{4, 4.0}, Variant{16, 4.0}, Variant{4, 1e-9}}) {
    ModalOptions options = quiet_options(fmax);
    if (variant.block_size > 0) {
      options.block_size = variant.block_size;
    } else {
      options.krylov = KrylovMethod::SpectraLanczos;
    }
    options.max_basis_gb = variant.max_basis_gb;
    const ModalResult result = solve_modal_band(K, M, options);
    SCOPED_TRACE("block_size " + std::to_string(variant.block_size) + ", max_basis_gb " +
                 std::to_string(variant.max_basis_gb));
    EXPECT_EQ(result.status, ModalStatus::Converged) << result.message;
    EXPECT_EQ(result.sturm_count, 30);
    expect_matches_analytic(result, analytic, 30, 1e-9, 0.0);
    EXPECT_LT(result.max_residual, 1e-8);
    EXPECT_LT(mass_orthonormality_error(M, result.modes), 1e-8);
    ASSERT_EQ(result.shift_invert_residual.size(), 30);
    EXPECT_LE(result.max_shift_invert_residual, 1e-8);
  }
}

TEST(ModalSolver, ModeShapesMatchAnalyticFixedFreeChainModes) {
  const int n = 300;
  const double k = 5e5, m = 3.0;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, k);
  const SparseMatrix M = test::lumped_mass(n, m);
  const std::vector<double> analytic = test::fixed_free_chain_omega2(n, k, m);
  const ModalResult result =
      solve_modal_band(K, M, quiet_options(test::hz_between(analytic[7], analytic[8])));
  ASSERT_EQ(result.status, ModalStatus::Converged) << result.message;
  ASSERT_EQ(result.n_modes(), 8);
  for (int j = 1; j <= 8; ++j) {
    Eigen::VectorXd exact = test::fixed_free_chain_mode(n, j);
    exact /= std::sqrt(m * exact.squaredNorm());  // φᵀMφ = 1 with M = mI
    const Eigen::VectorXd computed = result.modes.col(j - 1);
    // Same shape up to sign: |φ_exactᵀ M φ| = 1.
    EXPECT_NEAR(std::abs(m * exact.dot(computed)), 1.0, 1e-10) << "mode " << j;
  }
}

TEST(ModalSolver, FreeFreeChainKeepsTheRigidMode) {
  const int n = 400;
  const double k = 2e6, m = 1.5;
  const SparseMatrix K = test::free_free_chain_stiffness(n, k);
  const SparseMatrix M = test::lumped_mass(n, m);
  const std::vector<double> analytic = test::free_free_chain_omega2(n, k, m);  // j = 0 rigid
  const double fmax = test::hz_between(analytic[11], analytic[12]);
  const ModalResult result = solve_modal_band(K, M, quiet_options(fmax));
  EXPECT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_EQ(result.sturm_count, 12);
  // The rigid mode has ω² ≈ 0 (possibly slightly negative): compare on the scale of mode 2.
  expect_matches_analytic(result, analytic, 12, 1e-9, analytic[1]);
  EXPECT_LT(std::abs(result.omega2[0]), 1e-8 * analytic[1]);
  // Rigid mode: uniform translation, φ = 1/sqrt(n m).
  const double uniform = 1.0 / std::sqrt(n * m);
  EXPECT_LT((result.modes.col(0).cwiseAbs() - Eigen::VectorXd::Constant(n, uniform)).norm(),
            1e-8 * std::sqrt(static_cast<double>(n)) * uniform);
  EXPECT_LT(result.max_residual, 1e-8);
  EXPECT_LT(result.max_orthogonality_error, 1e-8);
}

TEST(ModalSolver, SixFoldDegenerateClustersAreAllFound) {
  // Six independent free-free chains: 6 rigid modes (like a free car body) and every elastic
  // eigenvalue repeated 6 times. A single-vector Krylov space sees one direction per distinct
  // eigenvalue in exact arithmetic: the Sturm certificate must force all copies out.
  const int n = 100, copies = 6;
  const double k = 1e6, m = 1.0;
  const SparseMatrix K = test::block_diagonal(test::free_free_chain_stiffness(n, k), copies);
  const SparseMatrix M = test::block_diagonal(test::lumped_mass(n, m), copies);
  const std::vector<double> single = test::free_free_chain_omega2(n, k, m);
  std::vector<double> analytic;
  for (double value : single)
    for (int c = 0; c < copies; ++c) analytic.push_back(value);
  const double fmax = test::hz_between(single[3], single[4]);  // j = 0..3: 24 modes
  const ModalResult result = solve_modal_band(K, M, quiet_options(fmax));
  EXPECT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_EQ(result.sturm_count, 4 * copies);
  expect_matches_analytic(result, analytic, 4 * copies, 1e-9, single[1]);
  EXPECT_LT(result.max_residual, 1e-8);
  EXPECT_LT(mass_orthonormality_error(M, result.modes), 1e-8);
}

TEST(ModalSolver, TwentyFoldClusterIsCompletedByDeflatedRetries) {
  // Multiplicity 20 exceeds what one Lanczos run usually resolves from roundoff alone.
  const int n = 60, copies = 20;
  const double k = 1e5, m = 1.0;
  const SparseMatrix K = test::block_diagonal(test::fixed_free_chain_stiffness(n, k), copies);
  const SparseMatrix M = test::block_diagonal(test::lumped_mass(n, m), copies);
  const std::vector<double> single = test::fixed_free_chain_omega2(n, k, m);
  std::vector<double> analytic;
  for (double value : single)
    for (int c = 0; c < copies; ++c) analytic.push_back(value);
  ModalOptions options = quiet_options(test::hz_between(single[1], single[2]));  // 40 modes
  options.max_attempts = 6;
  const ModalResult result = solve_modal_band(K, M, options);
  EXPECT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_EQ(result.sturm_count, 2 * copies);
  expect_matches_analytic(result, analytic, 2 * copies, 1e-9, 0.0);
  EXPECT_LT(result.max_residual, 1e-8);
  EXPECT_LT(mass_orthonormality_error(M, result.modes), 1e-8);
  RecordProperty("attempts", result.n_attempts);
}

TEST(ModalSolver, SquareGridFindsRigidModeAndDoubleEigenvalues) {
  // 2D free-free spring grid: a plate-like spectrum with a rigid mode and symmetric pairs.
  const int side = 40;
  const double k = 1e6, m = 1.0;
  const SparseMatrix K = test::free_free_grid_stiffness(side, k);
  const SparseMatrix M = test::lumped_mass(side * side, m);
  const std::vector<double> analytic = test::free_free_grid_omega2(side, k, m);
  // Put fmax in a gap between distinct eigenvalues about 60 modes up.
  int above = 60;
  while (analytic[above] - analytic[above - 1] < 1e-6 * analytic[above]) ++above;
  const double fmax = test::hz_between(analytic[above - 1], analytic[above]);
  const ModalResult result = solve_modal_band(K, M, quiet_options(fmax));
  EXPECT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_EQ(result.sturm_count, above);
  expect_matches_analytic(result, analytic, above, 1e-9, analytic[1]);
  EXPECT_LT(result.max_residual, 1e-8);
  EXPECT_LT(mass_orthonormality_error(M, result.modes), 1e-8);
}

TEST(ModalSolver, ConsistentMassRodMatchesAnalytic) {
  // Steel rod, 10 m, A = 1e-4 m², 400 linear elements, fixed-free, consistent mass.
  const int n = 400;
  const double length = 10.0, area = 1e-4, young = 2.1e11, density = 7850.0;
  const double h = length / n;
  const double k = young * area / h, m = density * area * h;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, k);
  const SparseMatrix M = test::consistent_rod_mass(n, m);
  const std::vector<double> analytic = test::consistent_rod_omega2(n, k, m);
  const double fmax = 2000.0;  // continuous rod: f_j = (2j − 1) c / (4 L), c = sqrt(E/ρ)
  const int expected = test::count_below(analytic, omega2_of(fmax));
  const ModalResult result = solve_modal_band(K, M, quiet_options(fmax));
  EXPECT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_EQ(result.sturm_count, expected);
  expect_matches_analytic(result, analytic, expected, 1e-9, 0.0);
  // The discrete rod converges to the continuous one: first mode within 0.1 %.
  const double f1_continuous = std::sqrt(young / density) / (4.0 * length);
  EXPECT_NEAR(std::sqrt(result.omega2[0]) / (2.0 * kPi), f1_continuous, 1e-3 * f1_continuous);
  EXPECT_LT(result.max_residual, 1e-8);
  EXPECT_LT(mass_orthonormality_error(M, result.modes), 1e-8);
}

TEST(ModalSolver, CappedBandReportsMaxModesCertifiedAtTheMidpoint) {
  const int n = 500;
  const double k = 1e6, m = 1.0;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, k);
  const SparseMatrix M = test::lumped_mass(n, m);
  const std::vector<double> analytic = test::fixed_free_chain_omega2(n, k, m);
  ModalOptions options = quiet_options(test::hz_between(analytic[59], analytic[60]));  // 60 modes
  options.max_modes = 20;
  const ModalResult result = solve_modal_band(K, M, options);
  EXPECT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_TRUE(result.capped);
  EXPECT_EQ(result.sturm_count, 20);
  EXPECT_GT(result.sturm_shift_omega2, analytic[19]);
  EXPECT_LT(result.sturm_shift_omega2, analytic[20]);
  EXPECT_NEAR(result.sturm_shift_omega2, 0.5 * (analytic[19] + analytic[20]), 1e-8 * analytic[20]);
  expect_matches_analytic(result, analytic, 20, 1e-9, 0.0);
  EXPECT_LT(result.max_residual, 1e-8);
  EXPECT_LT(result.max_orthogonality_error, 1e-8);
}

TEST(ModalSolver, CapInsideARepeatedEigenvalueBacksOffBelowTheCluster) {
  // 6 free chains: modes 1-6 rigid, 7-12 one repeated eigenvalue. max_modes = 8 would split it.
  const int n = 50, copies = 6;
  const double k = 1e5, m = 1.0;
  const SparseMatrix K = test::block_diagonal(test::free_free_chain_stiffness(n, k), copies);
  const SparseMatrix M = test::block_diagonal(test::lumped_mass(n, m), copies);
  const std::vector<double> single = test::free_free_chain_omega2(n, k, m);
  ModalOptions options = quiet_options(test::hz_between(single[3], single[4]));
  options.max_modes = 8;
  const ModalResult result = solve_modal_band(K, M, options);
  EXPECT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_TRUE(result.capped);
  EXPECT_EQ(result.n_modes(), 6);
  EXPECT_EQ(result.sturm_count, 6);
  EXPECT_GT(result.sturm_shift_omega2, 0.0);
  EXPECT_LT(result.sturm_shift_omega2, single[1]);
}

TEST(ModalSolver, CapInsideTheLowestRepeatedEigenvalueReportsCopiesCertifiedAboveIt) {
  // 6 free chains: modes 1-6 rigid (ω² = 0, six copies). max_modes = 3 splits the lowest cluster:
  // there is no gap below it to back off to, so the count goes above it (ν = 6 between modes 6
  // and 7) and 3 of its copies are reported: max_modes 3 on a free body.
  const int n = 50, copies = 6;
  const double k = 1e5, m = 1.0;
  const SparseMatrix K = test::block_diagonal(test::free_free_chain_stiffness(n, k), copies);
  const SparseMatrix M = test::block_diagonal(test::lumped_mass(n, m), copies);
  const std::vector<double> single = test::free_free_chain_omega2(n, k, m);
  ModalOptions options = quiet_options(test::hz_between(single[3], single[4]));
  options.max_modes = 3;
  const ModalResult result = solve_modal_band(K, M, options);
  ASSERT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_TRUE(result.capped);
  ASSERT_EQ(result.n_modes(), 3);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(result.omega2[j], 0.0, 1e-9 * single[1]);
  EXPECT_EQ(result.sturm_count, 6);
  EXPECT_GT(result.sturm_shift_omega2, 0.0);
  EXPECT_LT(result.sturm_shift_omega2, single[1]);
  EXPECT_LT(result.max_orthogonality_error, 1e-8);
}

TEST(ModalSolver, NoEigenvalueBelowFmaxIsAnEmptyConvergedResult) {
  const int n = 100;
  const double k = 1e6, m = 1.0;
  const std::vector<double> analytic = test::fixed_free_chain_omega2(n, k, m);
  const double fmax = 0.5 * std::sqrt(analytic[0]) / (2.0 * kPi);
  const ModalResult result = solve_modal_band(test::fixed_free_chain_stiffness(n, k),
                                              test::lumped_mass(n, m), quiet_options(fmax));
  EXPECT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_EQ(result.n_modes(), 0);
  EXPECT_EQ(result.sturm_count, 0);
  EXPECT_EQ(result.modes.rows(), n);
  EXPECT_EQ(result.modes.cols(), 0);
}

TEST(ModalSolver, TinyProblemWithEveryModeInTheBandUsesTheDenseFallback) {
  const int n = 5;
  const double k = 100.0, m = 0.25;
  const std::vector<double> analytic = test::fixed_free_chain_omega2(n, k, m);
  const double fmax = 1.1 * std::sqrt(analytic.back()) / (2.0 * kPi);
  const SparseMatrix M = test::lumped_mass(n, m);
  const ModalResult result =
      solve_modal_band(test::fixed_free_chain_stiffness(n, k), M, quiet_options(fmax));
  EXPECT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_EQ(result.sturm_count, n);
  expect_matches_analytic(result, analytic, n, 1e-12, 0.0);
  EXPECT_LT(mass_orthonormality_error(M, result.modes), 1e-12);
}

TEST(ModalSolver, SmallProblemWhereTheMarginReachesN) {
  // n = 30 and 20 modes wanted: nev + margin leaves no room for a Lanczos subspace < n.
  const int n = 30;
  const double k = 1e3, m = 1.0;
  const std::vector<double> analytic = test::free_free_chain_omega2(n, k, m);
  const ModalResult result =
      solve_modal_band(test::free_free_chain_stiffness(n, k), test::lumped_mass(n, m),
                       quiet_options(test::hz_between(analytic[19], analytic[20])));
  EXPECT_EQ(result.status, ModalStatus::Converged) << result.message;
  expect_matches_analytic(result, analytic, 20, 1e-10, analytic[1]);
}

TEST(ModalSolver, IndefiniteStiffnessGivesFactorizationFailedNotACrash) {
  // K − 1e4·M has eigenvalues far below σ = −(2π·0.1·fmax)²: K − σM is indefinite.
  const int n = 300;
  const SparseMatrix M = test::lumped_mass(n, 1.0);
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, 1e6) - 1e4 * M;
  ModalResult result;
  EXPECT_NO_THROW(result = solve_modal_band(K, M, quiet_options(5.0)));
  EXPECT_EQ(result.status, ModalStatus::FactorizationFailed) << result.message;
  EXPECT_FALSE(result.message.empty());
  EXPECT_EQ(result.n_modes(), 0);
}

TEST(ModalSolver, MassWithoutPositiveDiagonalGivesFactorizationFailed) {
  // A lumped mass with a zero (missing rotary inertia) and a negative entry.
  const int n = 200;
  std::vector<double> mass(static_cast<std::size_t>(n), 1.0);
  mass[17] = 0.0;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, 1e6);
  ModalResult result;
  EXPECT_NO_THROW(result =
                      solve_modal_band(K, test::lower_tridiagonal(mass, 0.0), quiet_options(20.0)));
  EXPECT_EQ(result.status, ModalStatus::FactorizationFailed);
  EXPECT_NE(result.message.find("17"), std::string::npos) << result.message;
  mass[17] = -2.0;
  EXPECT_NO_THROW(result =
                      solve_modal_band(K, test::lower_tridiagonal(mass, 0.0), quiet_options(20.0)));
  EXPECT_EQ(result.status, ModalStatus::FactorizationFailed);
}

TEST(ModalSolver, IndefiniteMassWithPositiveDiagonalIsNeverReportedConverged) {
  // M = I + 1.5 (e_i e_j + e_j e_i) blocks: positive diagonal, but eigenvalues 1 ± 1.5.
  const int n = 200;
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) entries.emplace_back(i, i, 1.0);
  for (int i = 0; i + 1 < n; i += 2) entries.emplace_back(i + 1, i, 1.5);
  SparseMatrix M(n, n);
  M.setFromTriplets(entries.begin(), entries.end());
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, 1e6);
  ModalResult result;
  EXPECT_NO_THROW(result = solve_modal_band(K, M, quiet_options(20.0)));
  EXPECT_NE(result.status, ModalStatus::Converged) << result.message;
}

/// 20 copies of a fixed-free chain (every eigenvalue 20-fold), band with the 2 lowest: 40 modes.
struct TwentyFoldCluster {
  SparseMatrix K, M;
  double fmax_hz;
  TwentyFoldCluster() {
    const int n = 60, copies = 20;
    const double k = 1e5, m = 1.0;
    K = test::block_diagonal(test::fixed_free_chain_stiffness(n, k), copies);
    M = test::block_diagonal(test::lumped_mass(n, m), copies);
    const std::vector<double> single = test::fixed_free_chain_omega2(n, k, m);
    fmax_hz = test::hz_between(single[1], single[2]);
  }
};

TEST(ModalSolver, NonConvergenceIsAStatusNotAnException) {
  // One restart and no retry: Spectra stops early. Its stale "converged" flags must not leak into
  // the result: wrong pairs are rejected by their residual, and the status is NotConverged.
  const TwentyFoldCluster problem;
  ModalOptions options = quiet_options(problem.fmax_hz);
  options.max_iterations = 1;
  options.max_attempts = 1;
  ModalResult result;
  EXPECT_NO_THROW(result = solve_modal_band(problem.K, problem.M, options));
  EXPECT_EQ(result.status, ModalStatus::NotConverged) << result.message;
  EXPECT_FALSE(result.message.empty());
  EXPECT_EQ(result.n_attempts, 1);
  EXPECT_LT(result.max_residual, 1e-6);  // whatever is returned is a verified eigenpair
}

TEST(ModalSolver, MissingCopiesWithoutRetryAreASturmMismatch) {
  // Without retries the single Lanczos run misses copies of the 20-fold eigenvalue (roundoff alone
  // has to create them); the certificate must catch it and name both numbers. Single-vector
  // Lanczos (KrylovMethod::SpectraLanczos): a block of 8 resolves copies 8 at a time.
  const TwentyFoldCluster problem;
  ModalOptions options = quiet_options(problem.fmax_hz);
  options.max_attempts = 1;
  options.krylov = KrylovMethod::SpectraLanczos;
  const ModalResult result = solve_modal_band(problem.K, problem.M, options);
  if (result.status == ModalStatus::Converged) {
    GTEST_SKIP() << "this Lanczos run resolved all 40 copies at once: no mismatch to report";
  }
  EXPECT_EQ(result.status, ModalStatus::SturmMismatch) << result.message;
  EXPECT_NE(result.message.find("Sturm count 40"), std::string::npos) << result.message;
  EXPECT_LT(result.n_modes(), 40);
  EXPECT_EQ(result.sturm_count, 40);
}

TEST(ModalSolver, InvalidOptionsAreInputErrors) {
  const SparseMatrix K = test::fixed_free_chain_stiffness(10, 1.0);
  const SparseMatrix M = test::lumped_mass(10, 1.0);
  ModalOptions options = quiet_options(0.0);
  EXPECT_THROW(solve_modal_band(K, M, options), InputError);
  options = quiet_options(1.0);
  options.max_modes = 0;
  EXPECT_THROW(solve_modal_band(K, M, options), InputError);
  options = quiet_options(1.0);
  options.shift_fraction = 0.0;
  EXPECT_THROW(solve_modal_band(K, M, options), InputError);
  EXPECT_THROW(solve_modal_band(K, test::lumped_mass(11, 1.0), quiet_options(1.0)), InputError);
}

TEST(ModalSolver, ResidualsOfAnalyticPairsAndOfAPerturbedEigenvalue) {
  // Exact eigenpairs of the fixed-free chain: residual and M-orthonormality at roundoff level;
  // a 1 % error in ω² gives the relative residual 0.01/1.01 (denominator max(‖Kφ‖, ω²‖Mφ‖)).
  const int n = 50, n_modes = 5;
  const double k = 4.0, m = 2.0;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, k);
  const SparseMatrix M = test::lumped_mass(n, m);
  const std::vector<double> analytic = test::fixed_free_chain_omega2(n, k, m);
  ModalResult pairs;
  pairs.omega2.resize(n_modes);
  pairs.modes.resize(n, n_modes);
  for (int j = 1; j <= n_modes; ++j) {
    Eigen::VectorXd phi = test::fixed_free_chain_mode(n, j);
    pairs.modes.col(j - 1) = phi / std::sqrt(m * phi.squaredNorm());
    pairs.omega2[j - 1] = analytic[static_cast<std::size_t>(j - 1)];
  }
  compute_modal_residuals(K, M, pairs);
  ASSERT_EQ(pairs.relative_residual.size(), n_modes);
  EXPECT_LT(pairs.max_residual, 1e-12);
  EXPECT_LT(pairs.max_orthogonality_error, 1e-12);

  pairs.omega2[2] *= 1.01;
  compute_modal_residuals(K, M, pairs);
  EXPECT_NEAR(pairs.relative_residual[2], 0.01 / 1.01, 1e-12);
  EXPECT_NEAR(pairs.max_residual, 0.01 / 1.01, 1e-12);
}

TEST(ModalSolver, ShiftInvertResidualOfAnExactModeWithAPerturbedValueIsAnalytic) {
  // Exact eigenvector φ of eigenvalue λ paired with ω² = λ(1 + δ): C φ = φ/(λ − σ), so
  // ρ = |ω² − λ| / (λ − σ) = λδ/(λ − σ); δ = 0 gives roundoff only.
  const int n = 200;
  const double k = 1e6, m = 1.0;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, k);
  const SparseMatrix M = test::lumped_mass(n, m);
  const std::vector<double> analytic = test::fixed_free_chain_omega2(n, k, m);
  Eigen::MatrixXd modes(n, 3);
  Eigen::VectorXd exact(3), perturbed(3);
  const double sigma = -0.25 * analytic[0];
  const double delta = 1e-4;
  for (int j = 0; j < 3; ++j) {
    modes.col(j) = test::fixed_free_chain_mode(n, j + 1);
    exact[j] = analytic[static_cast<std::size_t>(j)];
    perturbed[j] = exact[j] * (1.0 + delta);
  }
  const Eigen::VectorXd rho_exact = shift_invert_residuals(K, M, sigma, exact, modes);
  const Eigen::VectorXd rho = shift_invert_residuals(K, M, sigma, perturbed, modes);
  for (int j = 0; j < 3; ++j) {
    EXPECT_LT(rho_exact[j], 1e-10) << "mode " << j + 1;
    EXPECT_NEAR(rho[j], exact[j] * delta / (exact[j] - sigma), 1e-9) << "mode " << j + 1;
  }
}

TEST(ModalSolver, SmallProblemsFallBackToSpectraAndTheResultSaysWhichSolverRan) {
  // The block basis (2.5 nev + 2p columns) must stay below half the space: 200 DOF with 30 modes
  // go to Spectra's single-vector Lanczos, 1000 DOF to the block Krylov–Schur; both certified.
  const double k = 1e6, m = 1.0;
  for (const int n : {200, 1000}) {
    const SparseMatrix K = test::fixed_free_chain_stiffness(n, k);
    const SparseMatrix M = test::lumped_mass(n, m);
    const std::vector<double> analytic = test::fixed_free_chain_omega2(n, k, m);
    const double fmax = test::hz_between(analytic[29], analytic[30]);
    const ModalResult result = solve_modal_band(K, M, quiet_options(fmax));
    EXPECT_EQ(result.status, ModalStatus::Converged) << result.message;
    expect_matches_analytic(result, analytic, 30, 1e-9, 0.0);
    if (n == 200) {
      EXPECT_EQ(result.eigensolver, "block Krylov-Schur, p = 8 (Spectra Lanczos fallback)");
    } else {
      EXPECT_EQ(result.eigensolver, "block Krylov-Schur, p = 8");
    }
  }
}

TEST(ModalSolver, StatusNames) {
  EXPECT_STREQ(to_string(ModalStatus::Converged), "converged");
  EXPECT_STREQ(to_string(ModalStatus::SturmMismatch), "sturm_mismatch");
  EXPECT_STREQ(to_string(ModalStatus::NotConverged), "not_converged");
  EXPECT_STREQ(to_string(ModalStatus::FactorizationFailed), "factorization_failed");
}

}  // namespace
}  // namespace carbody
