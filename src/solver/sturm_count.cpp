/// Sturm (inertia) count and shift-invert solves with MUMPS 5.5 on one process (see
/// sturm_count.hpp): the sequential library (libmumps-seq), or, in a build with the distributed
/// backend (CARBODY_MUMPS_MPI), the MPI library PETSc links, on MPI_COMM_SELF — one process holds
/// one MUMPS build (both define dmumps_c).
///
/// Sylvester's law of inertia: for M SPD, the pencil (K, M) has as many eigenvalues ω² < s as the
/// symmetric matrix A = K − sM has negative eigenvalues, and A = P L D Lᵀ Pᵀ (D block diagonal with
/// 1×1 and 2×2 pivots, L unit lower triangular) is a congruence, so that number is the number of
/// negative eigenvalues of D: MUMPS reports it as INFOG(12) for SYM = 2 (the Sturm sequence check;
/// Parlett, "The Symmetric Eigenvalue Problem", SIAM 1998, ch. 3 "Counting eigenvalues").
/// MUMPS' symmetric scaling (A → S A S, S > 0 diagonal) and pivoting (A → Pᵀ A P) are congruences
/// as well and preserve the inertia.
/// Solves: the factor is kept after JOB = 4 and JOB = 3 solves with it (dense centralised
/// right-hand sides, ICNTL(20) = ICNTL(21) = 0); the coordinate arrays are needed by MUMPS only up
/// to the factorisation (no iterative refinement, ICNTL(10) = 0, nor error analysis, ICNTL(11) =
/// 0), so they are freed right after it. Ordering reuse: after the first analysis MUMPS returns
/// its symmetric permutation SYM_PERM; later factorisations pass it as PERM_IN (ICNTL(7) = 1) and
/// skip METIS, whose cost grows like a large fraction of a factorisation at millions of DOF. A
/// caller holding a fill-reducing order of the same pattern (CHOLMOD's, use_pivot_order) gives it
/// before the first factorisation, which then skips METIS as well.
#include <dmumps_c.h>
#ifdef CARBODY_MUMPS_MPI
#include <mpi.h>
#endif

#include <algorithm>
#include <carbody/core/error.hpp>
#include <carbody/solver/sturm_count.hpp>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <type_traits>
#include <vector>

namespace carbody {

static_assert(std::is_same_v<MUMPS_INT, int>, "MumpsShiftInvert stores orderings as int");

namespace {

// Values from the MUMPS 5.5 user guide.
constexpr MUMPS_INT kJobInit = -1;
constexpr MUMPS_INT kJobEnd = -2;
constexpr MUMPS_INT kJobAnalyseFactorise = 4;
constexpr MUMPS_INT kSymGeneral = 2;     // symmetric, possibly indefinite: LDLᵀ with pivoting
constexpr MUMPS_INT kOrderingGiven = 1;  // ICNTL(7): PERM_IN
constexpr MUMPS_INT kOrderingMetis = 5;  // ICNTL(7)
constexpr MUMPS_INT kJobSolve = 3;
constexpr MUMPS_INT kErrorWorkspaceTooSmall = -9;
constexpr MUMPS_INT kErrorIntegerWorkspace = -8;
constexpr MUMPS_INT kErrorRealWorkspace = -14;
constexpr MUMPS_INT kErrorIntWorkspaceFact = -15;
constexpr MUMPS_INT kErrorWorkspaceEstimate = -17;
constexpr MUMPS_INT kErrorWorkspaceEstimate2 = -20;

/// The Fortran communicator of a one-process MUMPS instance. The MPI library's MPI_COMM_SELF
/// (MPI initialised here on first use when the program has not done it, and finalised at exit),
/// or the sequential library's stand-in for MPI_COMM_WORLD.
MUMPS_INT one_process_communicator() {
#ifdef CARBODY_MUMPS_MPI
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    std::atexit([] {
      int finalized = 0;
      MPI_Finalized(&finalized);
      if (!finalized) MPI_Finalize();
    });
  }
  return static_cast<MUMPS_INT>(MPI_Comm_c2f(MPI_COMM_SELF));
#else
  constexpr MUMPS_INT kUseCommWorld = -987654;  // Fortran MPI_COMM_WORLD (fake in libmpiseq)
  return kUseCommWorld;
#endif
}

/// 1-based accessors that read like the user guide: ICNTL(7) is icntl(id, 7).
MUMPS_INT& icntl(DMUMPS_STRUC_C& id, int index) { return id.icntl[index - 1]; }
MUMPS_INT infog(const DMUMPS_STRUC_C& id, int index) { return id.infog[index - 1]; }

/// Lower-triangle coordinate entries (1-based) of A = K − sM.
struct CoordinateMatrix {
  std::vector<MUMPS_INT> rows;
  std::vector<MUMPS_INT> cols;
  std::vector<double> values;
};

/// Merges column j of K and of M (Eigen keeps row indices sorted within a compressed column) into
/// one list, so a position present in both gives one entry K_ij − s M_ij. Entries above the
/// diagonal are skipped: the matrices store their lower triangle (types.hpp), and with SYM = 2
/// MUMPS would add an (i, j) and a (j, i) entry, doubling the off-diagonal terms of a full matrix.
CoordinateMatrix shifted_lower_coordinates(const SparseMatrix& K, const SparseMatrix& M,
                                           double shift) {
  CoordinateMatrix A;
  const auto reserve = static_cast<std::size_t>(K.nonZeros() + M.nonZeros());
  A.rows.reserve(reserve);
  A.cols.reserve(reserve);
  A.values.reserve(reserve);
  auto push = [&A](Eigen::Index row, Eigen::Index col, double value) {
    A.rows.push_back(static_cast<MUMPS_INT>(row + 1));
    A.cols.push_back(static_cast<MUMPS_INT>(col + 1));
    A.values.push_back(value);
  };
  for (Eigen::Index col = 0; col < K.outerSize(); ++col) {
    SparseMatrix::InnerIterator k_it(K, col);
    SparseMatrix::InnerIterator m_it(M, col);
    while (k_it && k_it.row() < col) ++k_it;
    while (m_it && m_it.row() < col) ++m_it;
    while (k_it || m_it) {
      if (k_it && (!m_it || k_it.row() < m_it.row())) {
        push(k_it.row(), col, k_it.value());
        ++k_it;
      } else if (m_it && (!k_it || m_it.row() < k_it.row())) {
        push(m_it.row(), col, -shift * m_it.value());
        ++m_it;
      } else {
        push(k_it.row(), col, k_it.value() - shift * m_it.value());
        ++k_it;
        ++m_it;
      }
    }
  }
  return A;
}

bool is_workspace_error(MUMPS_INT code) {
  return code == kErrorWorkspaceTooSmall || code == kErrorIntegerWorkspace ||
         code == kErrorRealWorkspace || code == kErrorIntWorkspaceFact ||
         code == kErrorWorkspaceEstimate || code == kErrorWorkspaceEstimate2;
}

}  // namespace

struct MumpsShiftInvert::Instance {
  DMUMPS_STRUC_C id{};
};

MumpsShiftInvert::MumpsShiftInvert(const SparseMatrix& K, const SparseMatrix& M) : m_K(K), m_M(M) {
  CARBODY_REQUIRE(K.rows() == K.cols() && M.rows() == M.cols() && K.rows() == M.rows(),
                  "MumpsShiftInvert: K (" << K.rows() << "x" << K.cols() << ") and M (" << M.rows()
                                          << "x" << M.cols()
                                          << ") must be square and of the same size");
  CARBODY_REQUIRE(K.rows() <= std::numeric_limits<MUMPS_INT>::max() - 1,
                  "MumpsShiftInvert: " << K.rows() << " equations exceed MUMPS' 32-bit order");
}

MumpsShiftInvert::~MumpsShiftInvert() { release(); }

bool MumpsShiftInvert::factorized() const { return m_instance != nullptr; }

void MumpsShiftInvert::release() {
  if (!m_instance) return;
  m_instance->id.job = kJobEnd;
  dmumps_c(&m_instance->id);
  m_instance.reset();
  m_factor_entries = 0.0;
}

void MumpsShiftInvert::use_pivot_order(const std::vector<int>& pivot_order) {
  const Eigen::Index n = m_K.rows();
  if (static_cast<Eigen::Index>(pivot_order.size()) != n) return;
  // PERM_IN(i) is the (1-based) position of equation i in the pivot sequence.
  std::vector<int> positions(pivot_order.size(), 0);
  for (std::size_t k = 0; k < pivot_order.size(); ++k) {
    const int equation = pivot_order[k];
    CARBODY_REQUIRE(equation >= 0 && equation < n && positions[equation] == 0,
                    "MumpsShiftInvert::use_pivot_order: entry "
                        << k << " (" << equation << ") is not a permutation of 0…" << n - 1);
    positions[equation] = static_cast<int>(k) + 1;
  }
  m_ordering = std::move(positions);
}

SturmCountResult MumpsShiftInvert::factorize(double shift_omega2, Use use) {
  release();
  m_shift = shift_omega2;
  SturmCountResult result;
  if (m_K.rows() == 0) {
    result.ok = true;
    result.negative_pivots = 0;
    return result;
  }

  CoordinateMatrix A = shifted_lower_coordinates(m_K, m_M, shift_omega2);

  auto instance = std::make_unique<Instance>();
  DMUMPS_STRUC_C& id = instance->id;
  id.job = kJobInit;
  id.par = 1;  // the host takes part in the factorisation (the only process here)
  id.sym = kSymGeneral;
  id.comm_fortran = one_process_communicator();
  dmumps_c(&id);
  if (infog(id, 1) < 0) {
    std::ostringstream message;
    message << "MUMPS initialisation failed: INFOG(1) = " << infog(id, 1)
            << ", INFOG(2) = " << infog(id, 2);
    result.message = message.str();
    return result;
  }

  // Quiet: no error, diagnostic or global-information streams, print level 0.
  icntl(id, 1) = -1;
  icntl(id, 2) = -1;
  icntl(id, 3) = -1;
  icntl(id, 4) = 0;
  const bool reuse_ordering = static_cast<Eigen::Index>(m_ordering.size()) == m_K.rows();
  if (reuse_ordering) {
    icntl(id, 7) = kOrderingGiven;
    id.perm_in = m_ordering.data();
  } else {
    icntl(id, 7) = kOrderingMetis;
  }
  // Null-pivot detection: a pivot below the CNTL(3) threshold (MUMPS default, relative to ‖A‖) is
  // reported in INFOG(28) instead of being counted with a roundoff-decided sign. A null pivot means
  // the shift coincides (to roundoff) with an eigenvalue, so the count is ambiguous by that many.
  icntl(id, 24) = 1;
  // Count only: the factors are discarded during the factorisation (inertia still in INFOG(12)).
  if (use == Use::CountOnly) icntl(id, 31) = 1;

  id.n = static_cast<MUMPS_INT>(m_K.rows());
  id.nnz = static_cast<MUMPS_INT8>(A.values.size());
  id.irn = A.rows.data();
  id.jcn = A.cols.data();
  id.a = A.values.data();

  // Analysis + factorisation; on a workspace under-estimate (pivoting can exceed the analysis
  // estimate) raise the relaxation ICNTL(14) [%] and retry, as the user guide recommends.
  constexpr int kMaxWorkspaceRetries = 4;
  for (int retry = 0;; ++retry) {
    id.job = kJobAnalyseFactorise;
    dmumps_c(&id);
    if (infog(id, 1) >= 0 || !is_workspace_error(infog(id, 1)) || retry == kMaxWorkspaceRetries)
      break;
    icntl(id, 14) = (icntl(id, 14) > 0 ? icntl(id, 14) : 20) * 2;
  }
  // MUMPS keeps no pointer to the coordinate arrays beyond the factorisation (see above).
  id.irn = nullptr;
  id.jcn = nullptr;
  id.a = nullptr;
  id.perm_in = nullptr;
  A = CoordinateMatrix{};

  if (infog(id, 1) < 0) {
    std::ostringstream message;
    message << "MUMPS LDL^T of K - s M (s = " << shift_omega2 << " rad^2/s^2, n = " << id.n
            << ", nnz = " << id.nnz << ") failed: INFOG(1) = " << infog(id, 1)
            << ", INFOG(2) = " << infog(id, 2)
            << " (-13: out of memory, -9/-8/-14/-15/-17/-20: workspace, see the MUMPS user guide)";
    result.message = message.str();
    id.job = kJobEnd;
    dmumps_c(&id);
    return result;
  }
  result.ok = true;
  result.negative_pivots = infog(id, 12);
  result.null_pivots = infog(id, 28);
  if (infog(id, 1) > 0) {
    std::ostringstream message;
    message << "MUMPS warning INFOG(1) = " << infog(id, 1) << ", INFOG(2) = " << infog(id, 2);
    result.message = message.str();
  }
  if (!reuse_ordering && id.sym_perm != nullptr) m_ordering.assign(id.sym_perm, id.sym_perm + id.n);
  // INFOG(29): entries in the factors, a negative value counts millions.
  const MUMPS_INT entries = infog(id, 29);
  m_factor_entries = entries >= 0 ? double(entries) : -1e6 * double(entries);
  if (use == Use::CountOnly) {
    id.job = kJobEnd;  // nothing to solve with: free MUMPS' remaining workspace now
    dmumps_c(&id);
    m_factor_entries = 0.0;
    return result;
  }
  m_instance = std::move(instance);
  return result;
}

void MumpsShiftInvert::perform_op(const double* x_in, double* y_out) const {
  const Eigen::Index n = rows();
  const Eigen::Map<const Eigen::MatrixXd> x(x_in, n, 1);
  Eigen::Map<Eigen::MatrixXd>(y_out, n, 1) = solve(x);
}

Eigen::MatrixXd MumpsShiftInvert::solve(const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd Y(X.rows(), X.cols());
  solve_into(X, Y);
  return Y;
}

void MumpsShiftInvert::solve_into(const ConstBlockRef& X, BlockRef Y) const {
  CARBODY_REQUIRE(m_instance != nullptr, "MumpsShiftInvert::solve: no factor (call factorize)");
  CARBODY_REQUIRE(X.rows() == rows() && Y.rows() == rows() && Y.cols() == X.cols(),
                  "MumpsShiftInvert::solve: right-hand sides "
                      << X.rows() << "x" << X.cols() << ", solution " << Y.rows() << "x" << Y.cols()
                      << ", operator " << rows());
  Y = X;  // MUMPS overwrites the right-hand sides with the solution
  if (X.cols() == 0) return;
  DMUMPS_STRUC_C& id = m_instance->id;
  id.nrhs = static_cast<MUMPS_INT>(X.cols());
  id.lrhs = static_cast<MUMPS_INT>(std::max(Y.outerStride(), Y.rows()));
  id.rhs = Y.data();
  id.job = kJobSolve;
  dmumps_c(&id);
  id.rhs = nullptr;
  if (infog(id, 1) < 0) {
    std::ostringstream message;
    message << "MUMPS solve with the LDL^T of K - s M (s = " << m_shift
            << " rad^2/s^2) failed: INFOG(1) = " << infog(id, 1) << ", INFOG(2) = " << infog(id, 2);
    throw NumericalError(message.str());
  }
  m_n_solves += static_cast<long>(X.cols());
}

SturmCountResult sturm_count(const SparseMatrix& K, const SparseMatrix& M, double shift_omega2) {
  CARBODY_REQUIRE(K.rows() == K.cols() && M.rows() == M.cols() && K.rows() == M.rows(),
                  "sturm_count: K (" << K.rows() << "x" << K.cols() << ") and M (" << M.rows()
                                     << "x" << M.cols() << ") must be square and of the same size");
  MumpsShiftInvert factor(K, M);
  return factor.factorize(shift_omega2, MumpsShiftInvert::Use::CountOnly);
}

SturmCountResult sturm_count(const SparseMatrix& K, const SparseMatrix& M, double shift_omega2,
                             const std::vector<int>& pivot_order) {
  CARBODY_REQUIRE(K.rows() == K.cols() && M.rows() == M.cols() && K.rows() == M.rows(),
                  "sturm_count: K (" << K.rows() << "x" << K.cols() << ") and M (" << M.rows()
                                     << "x" << M.cols() << ") must be square and of the same size");
  MumpsShiftInvert factor(K, M);
  factor.use_pivot_order(pivot_order);
  return factor.factorize(shift_omega2, MumpsShiftInvert::Use::CountOnly);
}

}  // namespace carbody
