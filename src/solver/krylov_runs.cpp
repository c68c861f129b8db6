// Start vectors and basis sizes of the modal solver's Krylov runs (krylov_runs.hpp).
#include "krylov_runs.hpp"

#include <random>

namespace carbody::modal_detail {

Eigen::VectorXd start_vector(Index n, unsigned seed) {
  std::mt19937_64 generator(seed);
  std::uniform_real_distribution<double> uniform(-0.5, 0.5);
  Eigen::VectorXd v(n);
  for (Index i = 0; i < n; ++i) v[i] = uniform(generator);
  return v;
}

std::string eigensolver_name(const ModalOptions& options) {
  return options.krylov == KrylovMethod::BlockKrylovSchur
             ? "block Krylov-Schur, p = " + std::to_string(options.block_size)
             : std::string("Spectra Lanczos");
}

Index block_basis_columns(Index nev, Index p, Index n, double max_basis_gb) {
  const Index wanted = std::max((5 * nev + 1) / 2, nev + 2 * p) + p;
  const double column_gb = 8.0 * static_cast<double>(n) / 1e9;
  const Index budget = static_cast<Index>(max_basis_gb / column_gb) - p;
  return std::max(std::min(wanted, budget), nev + 2 * p);
}

}  // namespace carbody::modal_detail
