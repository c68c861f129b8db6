#pragma once
/// Sturm (inertia) count: the number of eigenvalues ω² < s of K φ = ω² M φ equals the number of
/// negative pivots of the symmetric indefinite LDLᵀ of K − sM (Sylvester's law of inertia; M SPD).
/// Backend: MUMPS 5.5 sequential, SYM = 2 (general symmetric), INFOG(12) = number of negative
/// pivots. Cost: about one sparse factorisation.
///
/// The same factorisation is also a shift-invert operator y = (K − sM)⁻¹ x for an interior shift,
/// where K − sM is indefinite and CHOLMOD's LLᵀ does not exist: MumpsShiftInvert keeps the factor
/// for solves, so a spectrum slice that starts at s gets its count and its operator from one
/// factorisation (modal_solver.hpp).
/// Why MUMPS and not CHOLMOD's LDLᵀ for indefinite shifts: CHOLMOD's supernodal factorisation is
/// LLᵀ only, and its simplicial LDLᵀ has no pivoting (unstable for indefinite K − sM) and no
/// BLAS-3: 9.2 s against 4.3 s for MUMPS on an 82k-DOF shell box (solver_bench, this machine).
/// Both classes live in this file because they are one MUMPS factorisation with two uses.
#include <Eigen/Dense>
#include <carbody/core/dense_blas.hpp>
#include <carbody/core/types.hpp>
#include <memory>
#include <string>
#include <vector>

namespace carbody {

struct SturmCountResult {
  bool ok = false;           ///< MUMPS succeeded
  int negative_pivots = -1;  ///< eigenvalues below the shift
  int null_pivots = 0;       ///< (near-)zero pivots detected: the shift is (close to) an eigenvalue
  std::string message;       ///< MUMPS error (INFOG(1), INFOG(2)) when !ok
};

/// MUMPS LDLᵀ (with pivoting) of A = K − sM, kept for solves y = A⁻¹ x. Operator concept as
/// CholmodShiftInvert (rows(), perform_op(), block solve()). K, M: lower triangles, kept by
/// reference. The METIS ordering of the first factorisation is reused for later shifts (the
/// pattern of K − sM does not depend on s), so only the first one pays for the ordering.
class MumpsShiftInvert {
 public:
  using Scalar = double;
  MumpsShiftInvert(const SparseMatrix& K, const SparseMatrix& M);
  MumpsShiftInvert(SparseMatrix&& K, const SparseMatrix& M) = delete;
  MumpsShiftInvert(const SparseMatrix& K, SparseMatrix&& M) = delete;
  MumpsShiftInvert(SparseMatrix&& K, SparseMatrix&& M) = delete;
  MumpsShiftInvert(const MumpsShiftInvert&) = delete;
  MumpsShiftInvert& operator=(const MumpsShiftInvert&) = delete;
  ~MumpsShiftInvert();

  /// What a factorisation is for. CountOnly: MUMPS discards the factors as it computes them
  /// (ICNTL(31) = 1; the inertia INFOG(12) is still exact), so only the active fronts are held:
  /// at millions of DOF the count then needs a fraction of the factor's memory, and no factor is
  /// kept afterwards (factorized() is false, solve() is refused).
  enum class Use { Solves, CountOnly };
  /// Factorises K − s M (releasing a previous factor first) and returns its inertia. On failure
  /// `ok` is false, the message names INFOG(1), INFOG(2), and no factor is kept.
  SturmCountResult factorize(double shift_omega2, Use use = Use::Solves);
  /// Frees the factor (the ordering is kept).
  void release();
  /// Uses `pivot_order` (0-based: pivot_order[k] is the k-th equation eliminated, a permutation
  /// of 0 … rows() − 1, e.g. CHOLMOD's fill-reducing order of the same pattern) as the ordering of
  /// the next factorisations (PERM_IN, ICNTL(7) = 1) instead of MUMPS' own METIS run. Any
  /// symmetric permutation leaves the inertia unchanged (a congruence); only fill and time
  /// depend on it. An empty vector, or one of the wrong size, is ignored.
  void use_pivot_order(const std::vector<int>& pivot_order);
  bool factorized() const;
  double shift() const { return m_shift; }
  Eigen::Index rows() const { return m_K.rows(); }
  Eigen::Index cols() const { return m_K.cols(); }
  /// y = (K − sM)⁻¹ x (x_in, y_out: arrays of rows() entries). Requires factorized().
  void perform_op(const double* x_in, double* y_out) const;
  /// Block solve Y = (K − sM)⁻¹ X (one MUMPS solve with X.cols() right-hand sides).
  /// Throws NumericalError if MUMPS fails.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& X) const;
  /// Block solve into the caller's storage, Y of X's size (a column block of a larger matrix is
  /// fine: MUMPS solves in place with LRHS = its leading dimension).
  void solve_into(const ConstBlockRef& X, BlockRef Y) const;
  long n_solves() const { return m_n_solves; }
  /// Entries of the current factor (INFOG(29)); 0 when not factorised.
  double factor_entries() const { return m_factor_entries; }

 private:
  struct Instance;  // the MUMPS structure, kept out of this header (dmumps_c.h)
  const SparseMatrix& m_K;
  const SparseMatrix& m_M;
  std::unique_ptr<Instance> m_instance;
  std::vector<int> m_ordering;  ///< SYM_PERM of the first analysis (1-based), reused as PERM_IN
  double m_shift = 0.0;
  double m_factor_entries = 0.0;
  mutable long m_n_solves = 0;
};

/// Inertia of K − shift·M (a count-only MUMPS factorisation, see MumpsShiftInvert::Use). K, M:
/// lower triangles, same dimension.
SturmCountResult sturm_count(const SparseMatrix& K, const SparseMatrix& M, double shift_omega2);
/// The same count with a fill-reducing pivot order already computed for the pattern of K ∪ M
/// (MumpsShiftInvert::use_pivot_order; empty: MUMPS orders with METIS).
SturmCountResult sturm_count(const SparseMatrix& K, const SparseMatrix& M, double shift_omega2,
                             const std::vector<int>& pivot_order);

}  // namespace carbody
