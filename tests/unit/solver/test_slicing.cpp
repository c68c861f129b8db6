/// Spectrum slicing in solve_modal_band (modal_solver.hpp, "Many modes") against closed-form
/// spectra (chain_matrices.hpp) and a dense reference solve: many slices, repeated eigenvalues at
/// and across slice boundaries, six rigid modes, the capped band, and per-slice Sturm counts.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <carbody/core/error.hpp>
#include <carbody/solver/modal_solver.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "chain_matrices.hpp"

namespace carbody {
namespace {

/// Eigensolver inside the slices for the parameterised tests: 0 = Spectra single-vector Lanczos,
/// p > 0 = block Krylov–Schur with p-vector blocks (ModalOptions::block_size).
int g_block_size = 0;

class SpectrumSlicing : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override { g_block_size = GetParam(); }
  void TearDown() override { g_block_size = 0; }
};

ModalOptions sliced_options(double fmax_hz, int slice_modes) {
  ModalOptions options;
  if (g_block_size > 0) {
    options.block_size = g_block_size;
  } else {
    options.krylov = KrylovMethod::SpectraLanczos;
  }
  options.fmax_hz = fmax_hz;
  options.verbose = false;
  options.slice_modes = slice_modes;
  options.max_modes = 1000;
  return options;
}

/// ‖ΦᵀMΦ − I‖max computed here, independently of the solver's own check.
double mass_orthonormality_error(const SparseMatrix& M, const Eigen::MatrixXd& modes) {
  const Eigen::MatrixXd mass_modes = M.selfadjointView<Eigen::Lower>() * modes;
  const Eigen::MatrixXd gram = modes.transpose() * mass_modes;
  return (gram - Eigen::MatrixXd::Identity(modes.cols(), modes.cols())).cwiseAbs().maxCoeff();
}

/// Largest ‖Kφ − ω²Mφ‖ / max(‖Kφ‖, ω²‖Mφ‖, floor·‖Mφ‖), computed here.
double max_relative_residual(const SparseMatrix& K, const SparseMatrix& M,
                             const ModalResult& result, double floor) {
  double worst = 0.0;
  for (int j = 0; j < result.n_modes(); ++j) {
    const Eigen::VectorXd phi = result.modes.col(j);
    const Eigen::VectorXd K_phi = K.selfadjointView<Eigen::Lower>() * phi;
    const Eigen::VectorXd M_phi = M.selfadjointView<Eigen::Lower>() * phi;
    const double scale =
        std::max({K_phi.norm(), std::abs(result.omega2[j]) * M_phi.norm(), floor * M_phi.norm()});
    worst = std::max(worst, (K_phi - result.omega2[j] * M_phi).norm() / scale);
  }
  return worst;
}

/// Eigenvalues against the reference, ω² to `relative` of max(ω², scale).
void expect_matches(const ModalResult& result, const std::vector<double>& reference,
                    int expected_count, double relative, double scale) {
  ASSERT_EQ(result.n_modes(), expected_count);
  for (int j = 0; j < expected_count; ++j) {
    const double exact = reference[static_cast<std::size_t>(j)];
    EXPECT_NEAR(result.omega2[j], exact, relative * std::max(std::abs(exact), scale))
        << "mode " << j + 1;
  }
}

/// The slice records tile the band: the first slice on CHOLMOD at σ₀ < 0, MUMPS after; contiguous
/// boundaries; each slice's modes = difference of its boundary counts, and those counts equal the
/// number of reference eigenvalues below each boundary (an independent check of every count).
void expect_consistent_slices(const ModalResult& result, double omega2_max,
                              const std::vector<double>& reference) {
  ASSERT_GE(result.n_slices(), 1);
  EXPECT_EQ(result.slices.front().factorization, "cholmod_llt");
  EXPECT_LT(result.slices.front().shift_omega2, 0.0);
  EXPECT_EQ(result.slices.front().sturm_lower, 0);
  int total = 0;
  for (std::size_t k = 0; k < result.slices.size(); ++k) {
    const ModalSlice& slice = result.slices[k];
    SCOPED_TRACE("slice " + std::to_string(k + 1));
    if (k > 0) {
      EXPECT_EQ(slice.factorization, "mumps_ldlt");
      EXPECT_DOUBLE_EQ(slice.lower_omega2, result.slices[k - 1].upper_omega2);
      EXPECT_EQ(slice.sturm_lower, result.slices[k - 1].sturm_upper);
      EXPECT_DOUBLE_EQ(slice.shift_omega2, slice.lower_omega2);
    }
    EXPECT_LT(slice.lower_omega2, slice.upper_omega2);
    EXPECT_EQ(slice.n_modes, slice.sturm_upper - slice.sturm_lower);
    EXPECT_EQ(slice.sturm_upper, test::count_below(reference, slice.upper_omega2));
    EXPECT_GE(slice.n_runs, 1);
    EXPECT_GT(slice.n_solves, 0);
    for (int j = slice.sturm_lower; j < slice.sturm_upper && j < result.n_modes(); ++j) {
      EXPECT_GT(result.omega2[j], slice.lower_omega2) << "mode " << j + 1;
      EXPECT_LT(result.omega2[j], slice.upper_omega2) << "mode " << j + 1;
    }
    total += slice.n_modes;
  }
  if (!result.capped) {
    EXPECT_EQ(total, result.n_modes());
    EXPECT_DOUBLE_EQ(result.slices.back().upper_omega2, omega2_max);
  }
}

double omega2_of(double frequency_hz) { return std::pow(2.0 * kPi * frequency_hz, 2); }

std::vector<double> repeated(const std::vector<double>& single, int copies) {
  std::vector<double> values;
  for (double value : single)
    for (int c = 0; c < copies; ++c) values.push_back(value);
  return values;
}

TEST_P(SpectrumSlicing, FreeFreeGridWith200ModesInSeveralSlicesMatchesTheClosedForm) {
  // 60 × 60 spring grid, free-free: one rigid mode and double eigenvalues (square symmetry).
  const int side = 60;
  const double k = 1e6, m = 1.0;
  const SparseMatrix K = test::free_free_grid_stiffness(side, k);
  const SparseMatrix M = test::lumped_mass(side * side, m);
  const std::vector<double> analytic = test::free_free_grid_omega2(side, k, m);
  int above = 200;
  while (analytic[above] - analytic[above - 1] < 1e-6 * analytic[above]) ++above;
  const double fmax = test::hz_between(analytic[above - 1], analytic[above]);
  const ModalResult result = solve_modal_band(K, M, sliced_options(fmax, 40));
  ASSERT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_EQ(result.sturm_count, above);
  EXPECT_GE(result.n_slices(), 4);
  expect_matches(result, analytic, above, 1e-9, analytic[1]);
  expect_consistent_slices(result, omega2_of(fmax), analytic);
  EXPECT_LT(result.max_residual, 1e-8);
  EXPECT_LT(max_relative_residual(K, M, result, std::abs(result.shift_omega2)), 1e-8);
  EXPECT_LT(mass_orthonormality_error(M, result.modes), 1e-8);
  EXPECT_LT(std::abs(result.omega2[0]), 1e-8 * analytic[1]);  // rigid mode, first slice
  // Bounded basis: no run asks for many more modes than a slice holds.
  for (const ModalSlice& slice : result.slices) EXPECT_LE(slice.n_requested, 2 * 40);
}

TEST_P(SpectrumSlicing, FixedFreeChainWith160ModesAndTheirShapes) {
  const int n = 2000;
  const double k = 1e6, m = 2.0;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, k);
  const SparseMatrix M = test::lumped_mass(n, m);
  const std::vector<double> analytic = test::fixed_free_chain_omega2(n, k, m);
  const double fmax = test::hz_between(analytic[159], analytic[160]);
  const ModalResult result = solve_modal_band(K, M, sliced_options(fmax, 30));
  ASSERT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_EQ(result.sturm_count, 160);
  EXPECT_GE(result.n_slices(), 4);
  expect_matches(result, analytic, 160, 1e-9, 0.0);
  expect_consistent_slices(result, omega2_of(fmax), analytic);
  for (int j : {1, 31, 77, 120, 160}) {  // modes from different slices, 1-based
    Eigen::VectorXd exact = test::fixed_free_chain_mode(n, j);
    exact /= std::sqrt(m * exact.squaredNorm());
    EXPECT_NEAR(std::abs(m * exact.dot(result.modes.col(j - 1))), 1.0, 1e-9) << "mode " << j;
  }
  EXPECT_LT(mass_orthonormality_error(M, result.modes), 1e-8);
}

TEST_P(SpectrumSlicing, RandomGridPairsAgreeWithADenseReferenceSolve) {
  // Two identical copies of a 28 × 28 free-free grid with random springs and masses (no closed
  // form, every eigenvalue double, two rigid modes): ~170 modes below fmax. Reference: dense
  // symmetric eigensolve of M^-1/2 K M^-1/2 (M diagonal).
  const int side = 28, copies = 2;
  std::mt19937_64 generator(7);
  std::uniform_real_distribution<double> factor(0.5, 1.5);
  std::vector<Eigen::Triplet<double>> k_entries;
  auto spring = [&](int a, int b, double stiffness) {
    k_entries.emplace_back(a, a, stiffness);
    k_entries.emplace_back(b, b, stiffness);
    k_entries.emplace_back(std::max(a, b), std::min(a, b), -stiffness);
  };
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      const int node = i * side + j;
      if (j + 1 < side) spring(node, node + 1, 1e6 * factor(generator));
      if (i + 1 < side) spring(node, node + side, 1e6 * factor(generator));
    }
  }
  SparseMatrix K_one(side * side, side * side);
  K_one.setFromTriplets(k_entries.begin(), k_entries.end());
  Eigen::VectorXd masses(side * side);
  for (int i = 0; i < masses.size(); ++i) masses[i] = factor(generator);
  std::vector<double> mass_diagonal(masses.data(), masses.data() + masses.size());
  const SparseMatrix M_one = test::lower_tridiagonal(mass_diagonal, 0.0);
  const SparseMatrix K = test::block_diagonal(K_one, copies);
  const SparseMatrix M = test::block_diagonal(M_one, copies);

  const SparseMatrix K_full = K_one.selfadjointView<Eigen::Lower>();
  const Eigen::VectorXd scaling = masses.cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd A = scaling.asDiagonal() * Eigen::MatrixXd(K_full) * scaling.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense(A, Eigen::EigenvaluesOnly);
  ASSERT_EQ(dense.info(), Eigen::Success);
  const Eigen::VectorXd single_values = dense.eigenvalues();
  const std::vector<double> single(single_values.data(),
                                   single_values.data() + single_values.size());
  const std::vector<double> reference = repeated(single, copies);
  const double fmax = test::hz_between(single[84], single[85]);  // 85 × 2 = 170 modes
  const ModalResult result = solve_modal_band(K, M, sliced_options(fmax, 40));
  ASSERT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_EQ(result.sturm_count, 170);
  EXPECT_GE(result.n_slices(), 3);
  expect_matches(result, reference, 170, 1e-9, single[2]);
  expect_consistent_slices(result, omega2_of(fmax), reference);
  for (std::size_t s = 1; s < result.slices.size(); ++s)  // no boundary splits a pair
    EXPECT_EQ(result.slices[s].sturm_lower % copies, 0) << "boundary " << s;
  EXPECT_LT(max_relative_residual(K, M, result, std::abs(result.shift_omega2)), 1e-8);
  EXPECT_LT(mass_orthonormality_error(M, result.modes), 1e-8);
}

TEST_P(SpectrumSlicing, BoundariesFallBetweenRepeatedEigenvaluesNotInsideThem) {
  // Six fixed-free chains: every eigenvalue six-fold. With 9 modes per slice the natural
  // boundary (after mode 9) is inside the second cluster (modes 7–12): it must move to a gap.
  const int n = 150, copies = 6;
  const double k = 1e6, m = 1.0;
  const SparseMatrix K = test::block_diagonal(test::fixed_free_chain_stiffness(n, k), copies);
  const SparseMatrix M = test::block_diagonal(test::lumped_mass(n, m), copies);
  const std::vector<double> single = test::fixed_free_chain_omega2(n, k, m);
  const std::vector<double> analytic = repeated(single, copies);
  const double fmax = test::hz_between(single[19], single[20]);  // 20 distinct, 120 modes
  ModalOptions options = sliced_options(fmax, 9);
  options.max_attempts = 6;
  const ModalResult result = solve_modal_band(K, M, options);
  ASSERT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_EQ(result.sturm_count, 20 * copies);
  EXPECT_GE(result.n_slices(), 5);
  expect_matches(result, analytic, 20 * copies, 1e-9, 0.0);
  expect_consistent_slices(result, omega2_of(fmax), analytic);
  for (std::size_t s = 1; s < result.slices.size(); ++s)
    EXPECT_EQ(result.slices[s].sturm_lower % copies, 0) << "boundary " << s;
  EXPECT_LT(mass_orthonormality_error(M, result.modes), 1e-8);
}

TEST_P(SpectrumSlicing, SixRigidModesStayInTheFirstSlice) {
  // Six free-free chains: six rigid modes (like a free car body) plus six-fold elastic modes.
  const int n = 200, copies = 6;
  const double k = 2e6, m = 1.5;
  const SparseMatrix K = test::block_diagonal(test::free_free_chain_stiffness(n, k), copies);
  const SparseMatrix M = test::block_diagonal(test::lumped_mass(n, m), copies);
  const std::vector<double> single = test::free_free_chain_omega2(n, k, m);
  const std::vector<double> analytic = repeated(single, copies);
  const double fmax = test::hz_between(single[14], single[15]);  // 90 modes
  ModalOptions options = sliced_options(fmax, 20);
  options.max_attempts = 6;
  const ModalResult result = solve_modal_band(K, M, options);
  ASSERT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_GE(result.n_slices(), 3);
  expect_matches(result, analytic, 15 * copies, 1e-9, single[1]);
  expect_consistent_slices(result, omega2_of(fmax), analytic);
  EXPECT_GE(result.slices.front().n_modes, copies);
  for (int j = 0; j < copies; ++j) EXPECT_LT(std::abs(result.omega2[j]), 1e-8 * single[1]);
  // The rigid modes span every chain's uniform translation.
  for (int c = 0; c < copies; ++c) {
    Eigen::VectorXd constant = Eigen::VectorXd::Zero(n * copies);
    constant.segment(c * n, n).setConstant(1.0 / std::sqrt(n * m));
    const Eigen::VectorXd weights = result.modes.leftCols(copies).transpose() * (m * constant);
    EXPECT_NEAR(weights.norm(), 1.0, 1e-8) << "chain " << c;
  }
  EXPECT_LT(mass_orthonormality_error(M, result.modes), 1e-8);
}

TEST_P(SpectrumSlicing, CappedBandWithSeveralSlicesCertifiesAtTheMidpoint) {
  const int n = 1500;
  const double k = 1e6, m = 1.0;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, k);
  const SparseMatrix M = test::lumped_mass(n, m);
  const std::vector<double> analytic = test::fixed_free_chain_omega2(n, k, m);
  ModalOptions options = sliced_options(test::hz_between(analytic[299], analytic[300]), 40);
  options.max_modes = 130;
  const ModalResult result = solve_modal_band(K, M, options);
  ASSERT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_TRUE(result.capped);
  EXPECT_EQ(result.n_modes(), 130);
  EXPECT_EQ(result.sturm_count, 130);
  EXPECT_NEAR(result.sturm_shift_omega2, 0.5 * (analytic[129] + analytic[130]),
              1e-8 * analytic[130]);
  EXPECT_GE(result.n_slices(), 3);
  EXPECT_GE(result.slices.back().sturm_upper, 131);  // the slices cover mode 131
  EXPECT_LT(result.slices.back().upper_omega2, omega2_of(options.fmax_hz));  // not the band
  expect_matches(result, analytic, 130, 1e-9, 0.0);
  expect_consistent_slices(result, omega2_of(options.fmax_hz), analytic);
  EXPECT_LT(result.max_residual, 1e-8);
}

TEST_P(SpectrumSlicing, CapInsideALaterClusterBacksOffToTheGapBelowIt) {
  // Five free chains: rigid modes 1–5, then five-fold clusters. max_modes = 48 falls inside the
  // cluster of modes 46–50 (the 10th distinct eigenvalue): 45 modes are reported.
  const int n = 100, copies = 5;
  const double k = 1e5, m = 1.0;
  const SparseMatrix K = test::block_diagonal(test::free_free_chain_stiffness(n, k), copies);
  const SparseMatrix M = test::block_diagonal(test::lumped_mass(n, m), copies);
  const std::vector<double> single = test::free_free_chain_omega2(n, k, m);
  ModalOptions options = sliced_options(test::hz_between(single[19], single[20]), 15);
  options.max_modes = 48;
  options.max_attempts = 6;
  const ModalResult result = solve_modal_band(K, M, options);
  ASSERT_EQ(result.status, ModalStatus::Converged) << result.message;
  EXPECT_TRUE(result.capped);
  EXPECT_EQ(result.n_modes(), 45);
  EXPECT_EQ(result.sturm_count, 45);
  EXPECT_GT(result.sturm_shift_omega2, single[8]);
  EXPECT_LT(result.sturm_shift_omega2, single[9]);
  EXPECT_NE(result.message.find("splits a repeated eigenvalue"), std::string::npos)
      << result.message;
  EXPECT_GE(result.n_slices(), 2);
}

TEST_P(SpectrumSlicing, SlicedAndSingleShiftSolvesAgree) {
  // The same band with one shift (allow_slicing = false) and with many slices: same eigenvalues,
  // same shapes (up to sign), same certificate. Consistent mass: M not diagonal.
  const int n = 800;
  const double k = 3e5, m = 1.0;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, k);
  const SparseMatrix M = test::consistent_rod_mass(n, m);
  const std::vector<double> analytic = test::consistent_rod_omega2(n, k, m);
  const double fmax = test::hz_between(analytic[89], analytic[90]);
  ModalOptions single_options = sliced_options(fmax, 25);
  single_options.allow_slicing = false;
  const ModalResult one = solve_modal_band(K, M, single_options);
  const ModalResult many = solve_modal_band(K, M, sliced_options(fmax, 25));
  ASSERT_EQ(one.status, ModalStatus::Converged) << one.message;
  ASSERT_EQ(many.status, ModalStatus::Converged) << many.message;
  EXPECT_EQ(one.n_slices(), 1);
  EXPECT_GE(many.n_slices(), 3);
  ASSERT_EQ(one.n_modes(), 90);
  ASSERT_EQ(many.n_modes(), 90);
  expect_consistent_slices(many, omega2_of(fmax), analytic);
  for (int j = 0; j < 90; ++j) {
    EXPECT_NEAR(one.omega2[j], many.omega2[j], 1e-10 * analytic[static_cast<std::size_t>(j)]);
    const Eigen::VectorXd M_phi = M.selfadjointView<Eigen::Lower>() * one.modes.col(j);
    EXPECT_NEAR(std::abs(many.modes.col(j).dot(M_phi)), 1.0, 1e-8) << "mode " << j + 1;
  }
}

TEST(SpectrumSlicingOptions, SelectedAutomaticallyForManyModesOnly) {
  // Default options (slice_modes = 0): 150 modes are sliced, 40 modes use the single shift.
  const int n = 3000;
  const double k = 1e6, m = 1.0;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, k);
  const SparseMatrix M = test::lumped_mass(n, m);
  const std::vector<double> analytic = test::fixed_free_chain_omega2(n, k, m);
  ModalOptions options;
  options.verbose = false;
  options.fmax_hz = test::hz_between(analytic[149], analytic[150]);
  const ModalResult many = solve_modal_band(K, M, options);
  ASSERT_EQ(many.status, ModalStatus::Converged) << many.message;
  EXPECT_GE(many.n_slices(), 2);
  expect_matches(many, analytic, 150, 1e-9, 0.0);
  expect_consistent_slices(many, omega2_of(options.fmax_hz), analytic);
  options.fmax_hz = test::hz_between(analytic[39], analytic[40]);
  const ModalResult few = solve_modal_band(K, M, options);
  ASSERT_EQ(few.status, ModalStatus::Converged) << few.message;
  EXPECT_EQ(few.n_slices(), 1);
  expect_matches(few, analytic, 40, 1e-9, 0.0);
}

TEST(SpectrumSlicingOptions, SliceAndBlockOptionsAreValidated) {
  const SparseMatrix K = test::fixed_free_chain_stiffness(10, 1.0);
  const SparseMatrix M = test::lumped_mass(10, 1.0);
  EXPECT_THROW(solve_modal_band(K, M, sliced_options(1.0, -1)), InputError);
  ModalOptions options = sliced_options(1.0, 0);
  options.krylov = KrylovMethod::BlockKrylovSchur;
  for (const int block_size : {-2, 0}) {
    options.block_size = block_size;
    EXPECT_THROW(solve_modal_band(K, M, options), InputError) << "block_size " << block_size;
  }
}

INSTANTIATE_TEST_SUITE_P(LanczosKind, SpectrumSlicing, ::testing::Values(0, 8),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return info.param == 0 ? std::string("SingleVector")
                                                  : "Block" + std::to_string(info.param);
                         });

}  // namespace
}  // namespace carbody
