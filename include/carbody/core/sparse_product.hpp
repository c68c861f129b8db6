#pragma once
/// Products with symmetric sparse matrices stored as their LOWER triangle (types.hpp convention).
///
/// Y = A X, A = L + Lᵀ − diag(L) for the stored lower triangle L. Why not Eigen's
/// `A.selfadjointView<Lower>() * X`: for a dense X of several columns Eigen streams A once per
/// column, and at millions of DOF A (1.5 GB for K of the paper-size coach) is far larger than the
/// caches, so the product is memory-bound and costs ~0.3 s per column there. Here the columns of X
/// are taken in passes of up to 16 through a row-major copy: A is streamed once per pass, each
/// entry updates a contiguous row of the pass, with a compile-time width (2, 4, 8 or 16, zero
/// padded) so that the row updates are vectorised. The stored columns of A are split into
/// entry-balanced ranges, one per hardware thread (std::thread::hardware_concurrency, at most
/// `max_threads` when > 0); thread t accumulates into its own buffer of the rows ≥ its first
/// column, and the buffers are summed by row ranges. Measured at 204k DOF (the coach, 8 columns,
/// 2 threads, 98 products in one eigensolve): 5.0 s with one chunk of columns per thread and a
/// runtime width, 2.0 s with this scheme. A single column goes to Eigen's product.
/// Memory: the row-major copy of the pass and one n × w buffer per thread (w ≤ 16).
#include <Eigen/Dense>
#include <carbody/core/types.hpp>
#include <vector>

namespace carbody {

/// Y = A X repeated with one matrix (an eigensolver's M): the thread ranges of A are computed
/// once (at the first product of several columns), and the row-major copy of X and the per-thread
/// buffers are kept between products, grown only when a wider pass needs more. A fresh buffer costs
/// page faults and zeroing on first touch (0.6–1 GB/s on this virtual machine,
/// tools/bench/memory_bench) on ~2.5 n × w doubles per product: at 615k DOF (the coach, 92 products
/// of 8 columns in one eigensolve) the products took 6.75 s of the 16.6–17.1 s orthogonalisation
/// with fresh buffers; kept, the orthogonalisation takes 13.2–13.8 s (validation/BENCHMARKS.md).
/// Memory: the buffers stay resident while the object lives (~2.5 n × w doubles, w ≤
/// 16). Keeps a reference to `lower`, which must outlive it. Not thread-safe: one object per
/// thread.
class SymmetricLowerProduct {
 public:
  explicit SymmetricLowerProduct(const SparseMatrix& lower, int max_threads = 0);

  /// Y = A X; Y must have the shape of X and must not alias it.
  void apply(const Eigen::Ref<const Eigen::MatrixXd>& X, Eigen::Ref<Eigen::MatrixXd> Y);

  /// Frees the kept buffers (the next apply() allocates them again).
  void release();

 private:
  const SparseMatrix& m_lower;
  int m_max_threads;
  std::vector<Eigen::Index> m_bounds;  ///< entry-balanced column ranges, one per thread (lazily)
  std::vector<double> m_x_rows;        ///< row-major copy of a pass of X (n × width)
  std::vector<std::vector<double>> m_partial;  ///< thread t: rows [c_t, n) × width
};

/// Y = A X with A given by its lower triangle (entries above the diagonal are ignored).
/// Y must have the shape of X and must not alias it. One product: SymmetricLowerProduct keeps its
/// buffers for repeated ones.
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
