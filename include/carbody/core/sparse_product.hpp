#pragma once
/// Products with symmetric sparse matrices stored as their LOWER triangle (types.hpp convention).
///
/// Y = A X, A = L + Lᵀ − diag(L) for the stored lower triangle L. Why not Eigen's
/// `A.selfadjointView<Lower>() * X`: for a dense X of several columns Eigen streams A once per
/// column, and at millions of DOF A (1.5 GB for K of the paper-size coach) is far larger than the
/// caches, so the product is memory-bound and costs ~0.3 s per column there. Here the columns of X
/// are taken in chunks through row-major copies: A is streamed once per chunk, each entry updates
/// a contiguous row of the chunk (measured on a 40k-DOF shell box: 1.5 ms per column against
/// 2.1 ms for Eigen with 8 columns). The chunks are spread over the hardware threads
/// (std::thread::hardware_concurrency, at most `max_threads` when > 0): each chunk has its own
/// output rows, so no synchronisation is needed. A single column goes to Eigen's product.
/// Memory: two n × w row-major buffers per thread, w = chunk width (≤ 16).
#include <carbody/core/types.hpp>

#include <Eigen/Dense>

namespace carbody {

/// Y = A X with A given by its lower triangle (entries above the diagonal are ignored).
/// Y must have the shape of X and must not alias it.
void symmetric_lower_product(const SparseMatrix& lower, const Eigen::Ref<const Eigen::MatrixXd>& X,
                             Eigen::Ref<Eigen::MatrixXd> Y, int max_threads = 0);

/// Y = A X as a new matrix.
Eigen::MatrixXd symmetric_lower_product(const SparseMatrix& lower,
                                        const Eigen::Ref<const Eigen::MatrixXd>& X);

/// The diagonal of XᵀAX (one entry per column of X, e.g. the generalised masses φᵢᵀMφᵢ), computed
/// blockwise with the product above: O(n · block) memory.
Eigen::VectorXd symmetric_quadratic_forms(const SparseMatrix& lower,
                                          const Eigen::Ref<const Eigen::MatrixXd>& X);

}  // namespace carbody
