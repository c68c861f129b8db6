/// solve_modal with each kind of request (core/modal_request.hpp) against closed-form chain spectra
/// (chain_matrices.hpp): what is found, and which Sturm counts certify it.
#include <gtest/gtest.h>

#include <carbody/core/error.hpp>
#include <carbody/solver/modal_solver.hpp>
#include <cmath>
#include <vector>

#include "chain_matrices.hpp"

namespace carbody {
namespace {

ModalOptions quiet() {
  ModalOptions options;
  options.verbose = false;
  return options;
}

double omega2_of(double frequency_hz) { return std::pow(2.0 * kPi * frequency_hz, 2); }

void expect_modes(const ModalResult& result, const std::vector<double>& analytic, int first,
                  int count) {
  ASSERT_EQ(result.status, ModalStatus::Converged) << result.message;
  ASSERT_EQ(result.n_modes(), count) << result.message;
  for (int j = 0; j < count; ++j) {
    const double exact = analytic[static_cast<std::size_t>(first + j)];
    EXPECT_NEAR(result.omega2[j], exact, 1e-9 * exact) << "mode " << first + j + 1;
  }
}

struct Chain {
  static constexpr int n = 1000;
  SparseMatrix K = test::fixed_free_chain_stiffness(n, 1e6);
  SparseMatrix M = test::lumped_mass(n, 1.0);
  std::vector<double> analytic = test::fixed_free_chain_omega2(n, 1e6, 1.0);
};

TEST(ModalRequest, TheNLowestWithoutABandAreCertifiedByOneCountInTheGapAboveMode_N) {
  const Chain chain;
  ModalRequest request;
  request.n_modes = 10;
  const ModalResult result = solve_modal(chain.K, chain.M, request, quiet());
  expect_modes(result, chain.analytic, 0, 10);
  ASSERT_EQ(result.certificate.size(), 1u);
  EXPECT_EQ(result.certificate[0].count, 10);
  EXPECT_GT(result.certificate[0].omega2, chain.analytic[9]);
  EXPECT_LT(result.certificate[0].omega2, chain.analytic[10]);
  EXPECT_FALSE(result.capped);
}

/// The 8 lowest modes of a 1000-DOF fixed-free chain of springs k and unit masses, with its
/// analytic eigenvalues.
struct EightLowestOfAChain {
  explicit EightLowestOfAChain(double k)
      : analytic(test::fixed_free_chain_omega2(1000, k, 1.0)),
        result(solve_modal(test::fixed_free_chain_stiffness(1000, k), test::lumped_mass(1000, 1.0),
                           eight_lowest(), quiet())) {}
  static ModalRequest eight_lowest() {
    ModalRequest request;
    request.n_modes = 8;
    return request;
  }
  std::vector<double> analytic;
  ModalResult result;
};

TEST(ModalRequest, TheNLowestOfAStiffModelAreFoundWhateverTheDefaultBand) {
  // Every mode far above the 25 Hz default band (the lowest at ~80 Hz): the N lowest are still
  // the N lowest, and the shift is placed from their band (σ = −0.01 ω²_9 from the first cycle's
  // Ritz values, an upper bound), not from 25 Hz: the trial near zero would leave θ_1/θ_9 large.
  const EightLowestOfAChain chain(1e12);
  const std::vector<double>& analytic = chain.analytic;
  const ModalResult& result = chain.result;
  ASSERT_GT(analytic[0], omega2_of(50.0));
  expect_modes(result, analytic, 0, 8);
  EXPECT_LE(result.shift_omega2, -0.01 * analytic[8] * (1.0 - 1e-12));
  EXPECT_GT(result.shift_omega2, -0.01 * analytic[8] * 1.1);
  EXPECT_GT(result.n_estimate_operator_applications, 0);
}

TEST(ModalRequest, TheNLowestNearTheTrialShiftKeepIt) {
  // The 8 lowest modes at 0.23-3.5 Hz (a 1000-DOF chain, k scaled), the trial shift −(2.5 Hz)²:
  // neither far below their band (|σ| < 3 ω²_9) nor near zero against it (0.01 ω²_9 < 16 |σ|):
  // one factorisation, the trial kept, the analytic modes.
  const double k = omega2_of(3.5) / test::fixed_free_chain_omega2(1000, 1.0, 1.0)[7];  // mode 8
  const EightLowestOfAChain chain(k);
  const ModalResult& result = chain.result;
  expect_modes(result, chain.analytic, 0, 8);
  EXPECT_DOUBLE_EQ(result.shift_omega2, -omega2_of(2.5));
  EXPECT_EQ(result.n_estimate_operator_applications, 0);
}

TEST(ModalRequest, TheNLowestOfASoftModelRefineATrialShiftFarBelowThem) {
  // The 8 lowest modes at 0.02-0.2 Hz, the trial shift at −(2.5 Hz)², ~10⁴ times their ω² below
  // zero: shift-invert there barely separates them (θ ratios near 1). The first cycle's Ritz
  // values place σ = −0.01 ω²_9 (their ω²_9 is an upper bound, here ~6x the exact one: |σ| ≥ 0.01
  // ω²_9), the factor is recomputed there, and the modes are the analytic ones.
  const EightLowestOfAChain chain(1e4);
  const std::vector<double>& analytic = chain.analytic;
  const ModalResult& result = chain.result;
  ASSERT_LT(3.0 * analytic[8], omega2_of(2.5));
  expect_modes(result, analytic, 0, 8);
  EXPECT_LE(result.shift_omega2, -0.01 * analytic[8] * (1.0 - 1e-12));
  EXPECT_GT(result.shift_omega2, -0.01 * omega2_of(2.5));  // moved 100x nearer zero at least
  EXPECT_GT(result.n_estimate_operator_applications, 0);
  EXPECT_GT(result.n_operator_applications, result.n_estimate_operator_applications);
}

TEST(ModalRequest, TheNLowestBelowABandTopThatBindsFirstAreTheBandCertifiedAtItsTop) {
  const Chain chain;
  ModalRequest request;
  request.n_modes = 20;
  request.f_high_hz = test::hz_between(chain.analytic[5], chain.analytic[6]);  // 6 modes
  const ModalResult result = solve_modal(chain.K, chain.M, request, quiet());
  expect_modes(result, chain.analytic, 0, 6);
  ASSERT_EQ(result.certificate.size(), 1u);
  EXPECT_EQ(result.certificate[0].what, "band top");
  EXPECT_EQ(result.certificate[0].count, 6);
  EXPECT_DOUBLE_EQ(result.certificate[0].omega2, omega2_of(*request.f_high_hz));
}

TEST(ModalRequest, ABandWithBothEndsIsCertifiedByTheCountsAtBothEnds) {
  const Chain chain;
  ModalRequest request;
  request.f_low_hz = test::hz_between(chain.analytic[3], chain.analytic[4]);     // 4 below
  request.f_high_hz = test::hz_between(chain.analytic[11], chain.analytic[12]);  // 12 below
  const ModalResult result = solve_modal(chain.K, chain.M, request, quiet());
  expect_modes(result, chain.analytic, 4, 8);
  ASSERT_EQ(result.certificate.size(), 2u);
  EXPECT_EQ(result.certificate[0].what, "band bottom");
  EXPECT_EQ(result.certificate[0].count, 4);
  EXPECT_EQ(result.certificate[1].what, "band top");
  EXPECT_EQ(result.certificate[1].count, 12);
}

TEST(ModalRequest, TheNLowestAboveALowerEndCountTheLowerEndAndTheGap) {
  const Chain chain;
  ModalRequest request;
  request.f_low_hz = test::hz_between(chain.analytic[2], chain.analytic[3]);  // 3 below
  request.n_modes = 5;
  const ModalResult result = solve_modal(chain.K, chain.M, request, quiet());
  expect_modes(result, chain.analytic, 3, 5);
  ASSERT_EQ(result.certificate.size(), 2u);
  EXPECT_EQ(result.certificate[0].count, 3);
  EXPECT_EQ(result.certificate[1].count, 8);  // between modes 8 and 9 from the bottom
}

TEST(ModalRequest, ABandCapBindingFirstReportsTheCapAsCapped) {
  const Chain chain;
  ModalRequest request;
  request.f_high_hz = test::hz_between(chain.analytic[59], chain.analytic[60]);
  request.max_modes = 20;
  const ModalResult result = solve_modal(chain.K, chain.M, request, quiet());
  expect_modes(result, chain.analytic, 0, 20);
  EXPECT_TRUE(result.capped);
  ASSERT_EQ(result.certificate.size(), 1u);
  EXPECT_EQ(result.certificate[0].count, 20);
}

TEST(ModalRequest, MoreModesThanTheModelHasGiveEveryMode) {
  const int n = 12;
  const SparseMatrix K = test::fixed_free_chain_stiffness(n, 1e6);
  const SparseMatrix M = test::lumped_mass(n, 1.0);
  ModalRequest request;
  request.n_modes = 20;
  const ModalResult result = solve_modal(K, M, request, quiet());
  expect_modes(result, test::fixed_free_chain_omega2(n, 1e6, 1.0), 0, n);
}

TEST(ModalRequest, AnEmptyRequestIsTheDefaultBandAndAnInconsistentOneIsAnInputError) {
  const Chain chain;
  const ModalResult result = solve_modal(chain.K, chain.M, ModalRequest{}, quiet());
  EXPECT_EQ(result.request.f_high_hz, std::optional<double>(kDefaultFmaxHz));
  EXPECT_EQ(result.request.source.kind, "default");
  expect_modes(result, chain.analytic, 0, test::count_below(chain.analytic, omega2_of(25.0)));

  ModalRequest inverted;
  inverted.f_low_hz = 10.0;
  inverted.f_high_hz = 5.0;
  EXPECT_THROW(solve_modal(chain.K, chain.M, inverted, quiet()), InputError);
  ModalRequest none;
  none.n_modes = 0;
  EXPECT_THROW(solve_modal(chain.K, chain.M, none, quiet()), InputError);
  EXPECT_FALSE(request_problems(inverted).empty());
  ModalRequest lowest_below;
  lowest_below.f_high_hz = 50.0;
  lowest_below.n_modes = 12;
  EXPECT_EQ(describe(lowest_below), "the 12 lowest modes below 50 Hz");
}

}  // namespace
}  // namespace carbody
