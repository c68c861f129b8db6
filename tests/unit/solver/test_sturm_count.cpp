/// Sturm counts against problems with a known spectrum (diagonal pencils, spring-mass chains).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <carbody/core/error.hpp>
#include <carbody/solver/cholmod_shift_invert.hpp>
#include <carbody/solver/sturm_count.hpp>
#include <numeric>
#include <vector>

#include "chain_matrices.hpp"

namespace carbody {
namespace {

/// Consistent-mass rod (fixed–free chain, n elements) at a shift halfway between modes
/// `below` and `below + 1`: K − sM is indefinite with `below` negative pivots; A = K − sM dense.
struct IndefiniteRod {
  SparseMatrix K, M;
  double shift = 0.0;
  Eigen::MatrixXd A;
};

IndefiniteRod indefinite_rod(int n, double stiffness, double mass, int below) {
  IndefiniteRod rod;
  rod.K = test::fixed_free_chain_stiffness(n, stiffness);
  rod.M = test::consistent_rod_mass(n, mass);
  const std::vector<double> omega2 = test::consistent_rod_omega2(n, stiffness, mass);
  rod.shift = 0.5 * (omega2[below - 1] + omega2[below]);
  const SparseMatrix K_full = rod.K.selfadjointView<Eigen::Lower>();
  const SparseMatrix M_full = rod.M.selfadjointView<Eigen::Lower>();
  rod.A = Eigen::MatrixXd(K_full) - rod.shift * Eigen::MatrixXd(M_full);
  return rod;
}

TEST(SturmCount, DiagonalPencilCountsRatiosBelowShift) {
  // K = diag(k_i), M = diag(m_i): eigenvalues k_i/m_i = 1, 2, ..., 10 (in scrambled order).
  const std::vector<double> ratio = {7, 3, 10, 1, 5, 9, 2, 8, 4, 6};
  std::vector<double> k_diag, m_diag;
  for (std::size_t i = 0; i < ratio.size(); ++i) {
    const double mass = 0.5 + static_cast<double>(i);
    m_diag.push_back(mass);
    k_diag.push_back(ratio[i] * mass);
  }
  const SparseMatrix K = test::lower_tridiagonal(k_diag, 0.0);
  const SparseMatrix M = test::lower_tridiagonal(m_diag, 0.0);
  for (int below = 0; below <= 10; ++below) {
    const SturmCountResult count = sturm_count(K, M, below + 0.5);
    ASSERT_TRUE(count.ok) << count.message;
    EXPECT_EQ(count.negative_pivots, below) << "shift " << below + 0.5;
    EXPECT_EQ(count.null_pivots, 0);
  }
}

TEST(SturmCount, FixedFreeChainMatchesAnalyticSpectrum) {
  const int n = 200;
  const double k = 1e6, m = 2.0;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, k);
  const SparseMatrix M = test::lumped_mass(n, m);
  const std::vector<double> omega2 = test::fixed_free_chain_omega2(n, k, m);
  // Shifts in the middle of the gaps below eigenvalue j (1-based) must count j − 1.
  for (int j : {1, 2, 3, 10, 57, 150, 200}) {
    const double shift = j == 1 ? 0.5 * omega2[0] : 0.5 * (omega2[j - 2] + omega2[j - 1]);
    const SturmCountResult count = sturm_count(K, M, shift);
    ASSERT_TRUE(count.ok) << count.message;
    EXPECT_EQ(count.negative_pivots, j - 1) << "shift between modes " << j - 1 << " and " << j;
  }
  const SturmCountResult all = sturm_count(K, M, 1.01 * omega2.back());
  EXPECT_EQ(all.negative_pivots, n);
}

TEST(SturmCount, GivenPivotOrderCountsTheSame) {
  // Any symmetric permutation is a congruence: CHOLMOD's fill-reducing order of the pattern, or
  // the reversed sequence, gives MUMPS the same inertia as its own METIS order.
  const int n = 300;
  const double k = 1e6, m = 2.0;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, k);
  const SparseMatrix M = test::consistent_rod_mass(n, m);
  const std::vector<double> omega2 = test::consistent_rod_omega2(n, k, m);
  CholmodShiftInvert cholmod(K, M);
  EXPECT_TRUE(cholmod.pivot_order().empty());
  cholmod.set_shift(-1.0);
  const std::vector<int> fill_order = cholmod.pivot_order();
  ASSERT_EQ(static_cast<int>(fill_order.size()), n);
  std::vector<int> reversed(n);
  std::iota(reversed.rbegin(), reversed.rend(), 0);
  for (int below : {1, 17, 150}) {
    const double shift = 0.5 * (omega2[below - 1] + omega2[below]);
    for (const std::vector<int>& order : {fill_order, reversed, std::vector<int>{}}) {
      const SturmCountResult count = sturm_count(K, M, shift, order);
      ASSERT_TRUE(count.ok) << count.message;
      EXPECT_EQ(count.negative_pivots, below);
    }
  }
  std::vector<int> repeated = reversed;
  repeated[0] = repeated[1];
  EXPECT_THROW(sturm_count(K, M, omega2[0], repeated), InputError);
}

TEST(SturmCount, ConsistentMassRodMatchesAnalyticSpectrum) {
  // Non-diagonal M: the count is of the generalized problem, not of K alone.
  const int n = 120;
  const double k = 2.1e11 * 1e-4 / 0.05, m = 7850.0 * 1e-4 * 0.05;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, k);
  const SparseMatrix M = test::consistent_rod_mass(n, m);
  const std::vector<double> omega2 = test::consistent_rod_omega2(n, k, m);
  for (int below : {0, 1, 5, 40, 119}) {
    const double shift = below == 0 ? 0.5 * omega2[0] : 0.5 * (omega2[below - 1] + omega2[below]);
    const SturmCountResult count = sturm_count(K, M, shift);
    ASSERT_TRUE(count.ok) << count.message;
    EXPECT_EQ(count.negative_pivots, below);
  }
}

TEST(SturmCount, FreeFreeChainCountsTheRigidMode) {
  // K singular; at a small positive shift the rigid mode (ω² = 0) is below it.
  const int n = 50;
  const double k = 1e5, m = 1.0;
  const SparseMatrix K = test::free_free_chain_stiffness(n, k);
  const SparseMatrix M = test::lumped_mass(n, m);
  const std::vector<double> omega2 = test::free_free_chain_omega2(n, k, m);
  EXPECT_EQ(sturm_count(K, M, 0.5 * omega2[1]).negative_pivots, 1);
  EXPECT_EQ(sturm_count(K, M, 0.5 * (omega2[6] + omega2[7])).negative_pivots, 7);
  EXPECT_EQ(sturm_count(K, M, -0.5 * omega2[1]).negative_pivots, 0);
}

TEST(SturmCount, BlockDiagonalCopiesCountEveryRepeatedEigenvalue) {
  const int n = 40, copies = 6;
  const double k = 1e4, m = 1.0;
  const SparseMatrix K = test::block_diagonal(test::free_free_chain_stiffness(n, k), copies);
  const SparseMatrix M = test::block_diagonal(test::lumped_mass(n, m), copies);
  const std::vector<double> omega2 = test::free_free_chain_omega2(n, k, m);
  EXPECT_EQ(sturm_count(K, M, 0.5 * (omega2[2] + omega2[3])).negative_pivots, 3 * copies);
}

TEST(SturmCount, UpperTriangleEntriesAreIgnored) {
  // A full symmetric input gives the same count as its lower triangle (MUMPS would otherwise sum
  // the (i, j) and (j, i) entries).
  const int n = 80;
  const double k = 1.0, m = 1.0;
  const SparseMatrix K_lower = test::fixed_free_chain_stiffness(n, k);
  const SparseMatrix K_full = K_lower.selfadjointView<Eigen::Lower>();
  const SparseMatrix M = test::lumped_mass(n, m);
  const std::vector<double> omega2 = test::fixed_free_chain_omega2(n, k, m);
  const double shift = 0.5 * (omega2[29] + omega2[30]);
  EXPECT_EQ(sturm_count(K_lower, M, shift).negative_pivots, 30);
  EXPECT_EQ(sturm_count(K_full, M, shift).negative_pivots, 30);
}

TEST(SturmCount, ShiftOnAnEigenvalueReportsANullPivot) {
  // K = diag(1, 2, 3), M = I, s = 2: K − sM = diag(−1, 0, 1), one negative and one null pivot.
  const SparseMatrix K = test::lower_tridiagonal({1.0, 2.0, 3.0}, 0.0);
  const SparseMatrix M = test::lumped_mass(3, 1.0);
  const SturmCountResult count = sturm_count(K, M, 2.0);
  ASSERT_TRUE(count.ok) << count.message;
  EXPECT_EQ(count.negative_pivots, 1);
  EXPECT_EQ(count.null_pivots, 1);
}

TEST(MumpsShiftInvert, SolvesAnIndefiniteShiftLikeADenseSolve) {
  // Consistent-mass rod at a shift between modes 20 and 21: K − sM indefinite, 20 negative pivots.
  const int n = 150;
  const IndefiniteRod rod = indefinite_rod(n, 2e5, 0.7, 20);
  const double shift = rod.shift;
  const Eigen::MatrixXd& A = rod.A;
  MumpsShiftInvert factor(rod.K, rod.M);
  EXPECT_FALSE(factor.factorized());
  const SturmCountResult count = factor.factorize(shift);
  ASSERT_TRUE(count.ok) << count.message;
  EXPECT_EQ(count.negative_pivots, 20);
  EXPECT_TRUE(factor.factorized());
  EXPECT_DOUBLE_EQ(factor.shift(), shift);
  EXPECT_GT(factor.factor_entries(), 0.0);
  Eigen::MatrixXd X(n, 3);
  for (int c = 0; c < 3; ++c) X.col(c) = Eigen::VectorXd::LinSpaced(n, -1.0 + c, 2.0 * c);
  const Eigen::MatrixXd Y = factor.solve(X);
  const Eigen::MatrixXd reference = A.fullPivLu().solve(X);
  EXPECT_LT((Y - reference).norm(), 1e-9 * reference.norm());
  Eigen::VectorXd y(n);
  factor.perform_op(X.col(1).data(), y.data());
  EXPECT_LT((y - reference.col(1)).norm(), 1e-9 * reference.col(1).norm());
  EXPECT_EQ(factor.n_solves(), 4);
}

TEST(MumpsShiftInvert, SolveIntoWritesAColumnBlockOfALargerMatrix) {
  // The solution lands in columns [2, 5) of a wider matrix (leading dimension n, MUMPS's LRHS),
  // the other columns untouched, and equals a dense solve of the indefinite K − sM.
  const int n = 80;
  const IndefiniteRod rod = indefinite_rod(n, 3e4, 0.4, 7);
  MumpsShiftInvert factor(rod.K, rod.M);
  ASSERT_TRUE(factor.factorize(rod.shift).ok);
  Eigen::MatrixXd X(n, 3);
  for (int c = 0; c < 3; ++c) X.col(c) = Eigen::VectorXd::LinSpaced(n, 0.5 * c, 1.0 - c);
  Eigen::MatrixXd basis = Eigen::MatrixXd::Constant(n, 7, -3.0);
  factor.solve_into(X, basis.middleCols(2, 3));
  const Eigen::MatrixXd reference = rod.A.fullPivLu().solve(X);
  EXPECT_LT((basis.middleCols(2, 3) - reference).norm(), 1e-9 * reference.norm());
  EXPECT_TRUE((basis.leftCols(2).array() == -3.0).all());
  EXPECT_TRUE((basis.rightCols(2).array() == -3.0).all());
  EXPECT_EQ(factor.n_solves(), 3);
}

TEST(MumpsShiftInvert, ReusedOrderingGivesTheSameCountsAndSolvesAtOtherShifts) {
  const int n = 200;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, 1e6);
  const SparseMatrix M = test::lumped_mass(n, 2.0);
  const std::vector<double> omega2 = test::fixed_free_chain_omega2(n, 1e6, 2.0);
  MumpsShiftInvert factor(K, M);
  for (int below : {57, 3, 150, 0}) {  // the first factorisation computes the ordering
    const double shift = below == 0 ? -1.0 : 0.5 * (omega2[below - 1] + omega2[below]);
    const SturmCountResult count = factor.factorize(shift);
    ASSERT_TRUE(count.ok) << count.message;
    EXPECT_EQ(count.negative_pivots, below);
    const Eigen::VectorXd x = Eigen::VectorXd::Ones(n);
    const Eigen::VectorXd y = factor.solve(x);
    const Eigen::VectorXd K_y = K.selfadjointView<Eigen::Lower>() * y;
    const Eigen::VectorXd M_y = M.selfadjointView<Eigen::Lower>() * y;
    const Eigen::VectorXd residual = K_y - shift * M_y - x;
    EXPECT_LT(residual.norm(), 1e-8 * x.norm()) << "shift below mode " << below + 1;
  }
  factor.release();
  EXPECT_FALSE(factor.factorized());
  EXPECT_EQ(factor.factor_entries(), 0.0);
  EXPECT_THROW(factor.solve(Eigen::MatrixXd::Ones(n, 1)), InputError);
}

TEST(SturmCount, EmptyProblemAndDimensionErrors) {
  const SparseMatrix empty(0, 0);
  const SturmCountResult count = sturm_count(empty, empty, 1.0);
  EXPECT_TRUE(count.ok);
  EXPECT_EQ(count.negative_pivots, 0);
  EXPECT_THROW(sturm_count(test::lumped_mass(3, 1.0), test::lumped_mass(4, 1.0), 1.0), InputError);
}

}  // namespace
}  // namespace carbody
