/// Symmetric lower-triangle sparse × dense products (see core/sparse_product.hpp).
#include <carbody/core/error.hpp>
#include <carbody/core/sparse_product.hpp>

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace carbody {

namespace {

using Index = Eigen::Index;
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

constexpr Index kMaxChunk = 16;      ///< columns per pass over A
constexpr Index kQuadraticBlock = 32;  ///< columns per block in symmetric_quadratic_forms

/// Y[:, first:first+w] = A X[:, first:first+w] through the row-major buffers of one thread.
void chunk_product(const SparseMatrix& lower, const Eigen::Ref<const Eigen::MatrixXd>& X,
                   Eigen::Ref<Eigen::MatrixXd> Y, Index first, Index w, RowMajorMatrix& x_rows,
                   RowMajorMatrix& y_rows) {
  const Index n = lower.rows();
  x_rows = X.middleCols(first, w);
  y_rows.setZero(n, w);
  double own[kMaxChunk];
  const int* outer = lower.outerIndexPtr();
  const int* inner = lower.innerIndexPtr();
  const double* values = lower.valuePtr();
  const bool compressed = lower.isCompressed();
  for (Index col = 0; col < lower.outerSize(); ++col) {
    const double* x_col = x_rows.data() + col * w;
    for (Index j = 0; j < w; ++j) own[j] = 0.0;
    const Index begin = outer[col];
    const Index end = compressed ? outer[col + 1] : begin + lower.innerNonZeroPtr()[col];
    for (Index k = begin; k < end; ++k) {
      const Index row = inner[k];
      const double a = values[k];
      if (row == col) {
        for (Index j = 0; j < w; ++j) own[j] += a * x_col[j];
      } else if (row > col) {
        double* y_row = y_rows.data() + row * w;
        const double* x_row = x_rows.data() + row * w;
        for (Index j = 0; j < w; ++j) {
          y_row[j] += a * x_col[j];
          own[j] += a * x_row[j];
        }
      }
    }
    double* y_col = y_rows.data() + col * w;
    for (Index j = 0; j < w; ++j) y_col[j] += own[j];
  }
  Y.middleCols(first, w) = y_rows;
}

}  // namespace

void symmetric_lower_product(const SparseMatrix& lower, const Eigen::Ref<const Eigen::MatrixXd>& X,
                             Eigen::Ref<Eigen::MatrixXd> Y, int max_threads) {
  CARBODY_REQUIRE(lower.rows() == lower.cols() && X.rows() == lower.rows() &&
                      Y.rows() == X.rows() && Y.cols() == X.cols(),
                  "symmetric_lower_product: A is " << lower.rows() << "x" << lower.cols() << ", X "
                                                   << X.rows() << "x" << X.cols() << ", Y "
                                                   << Y.rows() << "x" << Y.cols());
  const Index cols = X.cols();
  if (cols == 0) return;
  if (cols == 1) {
    Y.col(0).noalias() = lower.selfadjointView<Eigen::Lower>() * X.col(0);
    return;
  }
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (max_threads > 0) threads = std::min(threads, max_threads);
  // Chunk width: all columns in one pass when a thread has at most kMaxChunk of them; at least
  // 2 columns per chunk (a 1-column chunk streams A for one column, like Eigen).
  const Index per_thread = (cols + threads - 1) / threads;
  const Index width = std::clamp(per_thread, std::min<Index>(2, cols), kMaxChunk);
  const Index n_chunks = (cols + width - 1) / width;
  threads = static_cast<int>(std::min<Index>(threads, n_chunks));
  std::atomic<Index> next{0};
  auto worker = [&] {
    RowMajorMatrix x_rows, y_rows;
    for (Index chunk = next++; chunk < n_chunks; chunk = next++) {
      const Index first = chunk * width;
      chunk_product(lower, X, Y, first, std::min(width, cols - first), x_rows, y_rows);
    }
  };
  if (threads <= 1) {
    worker();
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads - 1));
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& thread : pool) thread.join();
}

Eigen::MatrixXd symmetric_lower_product(const SparseMatrix& lower,
                                        const Eigen::Ref<const Eigen::MatrixXd>& X) {
  Eigen::MatrixXd Y(X.rows(), X.cols());
  symmetric_lower_product(lower, X, Y);
  return Y;
}

Eigen::VectorXd symmetric_quadratic_forms(const SparseMatrix& lower,
                                          const Eigen::Ref<const Eigen::MatrixXd>& X) {
  Eigen::VectorXd forms(X.cols());
  Eigen::MatrixXd AX;
  for (Index first = 0; first < X.cols(); first += kQuadraticBlock) {
    const Index w = std::min(kQuadraticBlock, X.cols() - first);
    AX.resize(X.rows(), w);
    symmetric_lower_product(lower, X.middleCols(first, w), AX);
    forms.segment(first, w) = X.middleCols(first, w).cwiseProduct(AX).colwise().sum().transpose();
  }
  return forms;
}

}  // namespace carbody
