// Distributed assembly of the reduced K and M (distributed_system.hpp).
#include <petscmat.h>

#include <algorithm>
#include <carbody/assembly/assembler.hpp>
#include <carbody/assembly/element_loop.hpp>
#include <carbody/core/error.hpp>
#include <carbody/core/rigid_offset.hpp>
#include <carbody/distributed/distributed_system.hpp>

namespace carbody {

namespace {

/// This rank's rows as CSR: the upper triangle (columns ≥ the row, global PETSc numbering, sorted)
/// on the node-level pattern, with K and M values.
struct LocalRows {
  int first = 0;  ///< first owned PETSc row
  std::vector<PetscInt> row_start;
  std::vector<PetscInt> columns;
  std::vector<PetscScalar> k_values, m_values;
  int n_rows() const { return static_cast<int>(row_start.size()) - 1; }
  /// Index of entry (row, column) in columns (the pattern guarantees it exists).
  PetscInt entry(int row, int column) const {
    const PetscInt* begin = columns.data() + row_start[row - first];
    const PetscInt* end = columns.data() + row_start[row - first + 1];
    const PetscInt* it = std::lower_bound(begin, end, column);
    CARBODY_ASSERT(it != end && *it == column);
    return static_cast<PetscInt>(it - columns.data());
  }
};

/// The pattern of the owned rows: node a's equations couple to its own (columns ≥ the row) and to
/// every equation of a node b coupled by an element whose first PETSc row is after a's.
LocalRows local_pattern(const Model& model, const DofMap& dofs, const EquationPartition& partition,
                        int rank) {
  const int n_nodes = model.mesh.n_nodes();
  const int first = partition.first_row[rank], last = partition.first_row[rank + 1];
  std::vector<int> n_owned(n_nodes, 0), node_first_row(n_nodes, -1);
  for (int e = 0; e < dofs.n_equations(); ++e) {
    const int node = dofs.owner(e).first;
    ++n_owned[node];
    const int row = partition.petsc_row[e];
    node_first_row[node] = node_first_row[node] < 0 ? row : std::min(node_first_row[node], row);
  }
  auto owned = [&](int node) {
    return n_owned[node] > 0 && node_first_row[node] >= first && node_first_row[node] < last;
  };
  std::vector<std::vector<int>> neighbours(n_nodes);  // filled for owned nodes only
  std::vector<int> owners;
  for_each_element_nodes(model, [&](const int* nodes, int n) {
    equation_owner_nodes(dofs, nodes, n, owners);
    for (int a : owners) {
      if (!owned(a)) continue;
      for (int b : owners) {
        if (node_first_row[b] >= node_first_row[a]) neighbours[a].push_back(b);
      }
    }
  });
  // Owned nodes in row order.
  std::vector<int> owned_nodes;
  for (int node = 0; node < n_nodes; ++node)
    if (owned(node)) owned_nodes.push_back(node);
  std::sort(owned_nodes.begin(), owned_nodes.end(),
            [&](int a, int b) { return node_first_row[a] < node_first_row[b]; });

  LocalRows rows;
  rows.first = first;
  rows.row_start.assign(static_cast<std::size_t>(last - first) + 1, 0);
  for (int a : owned_nodes) {
    auto& list = neighbours[a];
    std::sort(list.begin(), list.end(),
              [&](int x, int y) { return node_first_row[x] < node_first_row[y]; });
    list.erase(std::unique(list.begin(), list.end()), list.end());
    for (int k = 0; k < n_owned[a]; ++k) {
      const int row = node_first_row[a] + k;
      for (int b : list) {
        for (int column = node_first_row[b]; column < node_first_row[b] + n_owned[b]; ++column)
          if (column >= row) rows.columns.push_back(column);
      }
      rows.row_start[row - first + 1] = static_cast<PetscInt>(rows.columns.size());
    }
    std::vector<int>().swap(list);
  }
  rows.k_values.assign(rows.columns.size(), 0.0);
  rows.m_values.assign(rows.columns.size(), 0.0);
  return rows;
}

/// The massless-DOF policy of the serial assembler (assembler.hpp), over all ranks.
int apply_mass_floor(const DofMap& dofs, const EquationPartition& partition, LocalRows& rows) {
  double sums[4] = {0.0, 0.0, 0.0, 0.0};  // translation, rotation sums; then counts
  std::vector<PetscInt> diagonal(static_cast<std::size_t>(rows.n_rows()));
  for (int i = 0; i < rows.n_rows(); ++i) {
    const int row = rows.first + i;
    diagonal[i] = rows.entry(row, row);
    const int kind = dofs.owner(partition.original_equation[row]).second < 3 ? 0 : 1;
    if (rows.m_values[diagonal[i]] > 0.0) {
      sums[kind] += rows.m_values[diagonal[i]];
      sums[2 + kind] += 1.0;
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, sums, 4, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  int n_floor = 0;
  for (int i = 0; i < rows.n_rows(); ++i) {
    if (rows.m_values[diagonal[i]] > 0.0) continue;
    const int kind = dofs.owner(partition.original_equation[rows.first + i]).second < 3 ? 0 : 1;
    double floor = sums[2 + kind] > 0.0 ? sums[kind] / sums[2 + kind] : 0.0;
    if (floor <= 0.0) floor = sums[3 - kind] > 0.0 ? sums[1 - kind] / sums[3 - kind] : 1.0;
    rows.m_values[diagonal[i]] = 1e-6 * floor;
    ++n_floor;
  }
  MPI_Allreduce(MPI_IN_PLACE, &n_floor, 1, MPI_INT, MPI_SUM, PETSC_COMM_WORLD);
  return n_floor;
}

/// M's rows without its roundoff entries (is_roundoff_mass_entry, the serial assembler's rule;
/// the diagonal stays): a pattern that is a subset of K's. `rows.m_values` is released.
struct MassRows {
  std::vector<PetscInt> row_start, columns;
  std::vector<PetscScalar> values;
};
MassRows without_roundoff(const EquationPartition& partition, LocalRows& rows) {
  // The diagonal of every row, all ranks' (the columns of the owned rows reach other ranks').
  const int n_ranks = static_cast<int>(partition.first_row.size()) - 1;
  std::vector<int> counts(static_cast<std::size_t>(n_ranks)), offsets(counts.size());
  for (int r = 0; r < n_ranks; ++r) {
    offsets[r] = partition.first_row[r];
    counts[r] = partition.first_row[r + 1] - partition.first_row[r];
  }
  std::vector<double> own(static_cast<std::size_t>(rows.n_rows()));
  for (int i = 0; i < rows.n_rows(); ++i)
    own[i] = rows.m_values[rows.entry(rows.first + i, rows.first + i)];
  std::vector<double> diagonal(static_cast<std::size_t>(partition.first_row.back()));
  MPI_Allgatherv(own.data(), rows.n_rows(), MPI_DOUBLE, diagonal.data(), counts.data(),
                 offsets.data(), MPI_DOUBLE, PETSC_COMM_WORLD);
  MassRows mass;
  mass.row_start.assign(static_cast<std::size_t>(rows.n_rows()) + 1, 0);
  for (int i = 0; i < rows.n_rows(); ++i) {
    const int row = rows.first + i;
    for (PetscInt k = rows.row_start[i]; k < rows.row_start[i + 1]; ++k) {
      const PetscInt column = rows.columns[k];
      const double value = rows.m_values[k];
      if (column == row || !is_roundoff_mass_entry(value, diagonal[row], diagonal[column])) {
        mass.columns.push_back(column);
        mass.values.push_back(value);
      }
    }
    mass.row_start[i + 1] = static_cast<PetscInt>(mass.columns.size());
  }
  std::vector<PetscScalar>().swap(rows.m_values);
  return mass;
}

/// An MPISBAIJ matrix (block size 1) from this rank's upper-triangle CSR rows.
Mat create_matrix(int n_rows, int n, const std::vector<PetscInt>& row_start,
                  const std::vector<PetscInt>& columns, const std::vector<PetscScalar>& values) {
  Mat A = nullptr;
  check_petsc(MatCreate(PETSC_COMM_WORLD, &A), "MatCreate");
  check_petsc(MatSetSizes(A, n_rows, n_rows, n, n), "MatSetSizes");
  check_petsc(MatSetType(A, MATMPISBAIJ), "MatSetType");
  check_petsc(MatMPISBAIJSetPreallocationCSR(A, 1, row_start.data(), columns.data(), values.data()),
              "MatMPISBAIJSetPreallocationCSR");
  check_petsc(MatSetOption(A, MAT_SYMMETRIC, PETSC_TRUE), "MatSetOption");
  return A;
}

}  // namespace

DistributedSystem::~DistributedSystem() {
  MatDestroy(&pencil.K);
  MatDestroy(&pencil.M);
}

void assemble_distributed(const Model& model, const DofMap& dofs, MassScheme mass_scheme,
                          const EquationPartition& partition, DistributedSystem& system) {
  PetscMPIInt rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  LocalRows rows = local_pattern(model, dofs, partition, rank);
  const int first = partition.first_row[rank], last = partition.first_row[rank + 1];
  auto owns_row = [&](int row) { return row >= first && row < last; };

  // Which elements this rank computes: those touching its rows, and those whose rigid-body mass
  // it counts — each element once over all ranks, by the rank owning the first row it touches
  // (rank 0 for an element that touches none).
  struct Share {
    bool touches_mine = false;
    bool counts_rigid_mass = false;
  };
  auto share_of = [&](const auto& nodes) {
    Share share;
    int first_touched = -1;
    for (int node : nodes) {
      for (int d = 0; d < kDofsPerNode; ++d) {
        const auto [begin, end] = dofs.terms(node, d);
        for (const DofTerm* t = begin; t != end; ++t) {
          const int row = partition.petsc_row[t->equation];
          if (first_touched < 0 || row < first_touched) first_touched = row;
          share.touches_mine = share.touches_mine || owns_row(row);
        }
      }
    }
    share.counts_rigid_mass = first_touched < 0 ? rank == 0 : owns_row(first_touched);
    return share;
  };
  std::vector<std::pair<const DofTerm*, const DofTerm*>> local_terms;
  Share share;  // of the element being visited: skip() runs right before its visitor
  auto skip = [&](const auto& nodes) {
    share = share_of(nodes);
    return !share.touches_mine && !share.counts_rigid_mass;
  };
  for_each_element(model, mass_scheme, skip, [&](const auto& nodes, const auto& matrices) {
    constexpr int n_local =
        static_cast<int>(std::tuple_size<std::decay_t<decltype(nodes)>>::value) * kDofsPerNode;
    local_terms.resize(n_local);
    for (int a = 0; a < n_local; ++a)
      local_terms[a] = dofs.terms(nodes[a / kDofsPerNode], a % kDofsPerNode);
    const bool counts_rigid_mass = share.counts_rigid_mass;
    const bool has_k = !matrices.K.isZero(0.0);
    const bool has_m = !matrices.M.isZero(0.0);
    for (int b = 0; b < n_local; ++b) {
      for (const DofTerm* tb = local_terms[b].first; tb != local_terms[b].second; ++tb) {
        const int column = partition.petsc_row[tb->equation];
        for (int a = 0; a < n_local; ++a) {
          for (const DofTerm* ta = local_terms[a].first; ta != local_terms[a].second; ++ta) {
            const int row = partition.petsc_row[ta->equation];
            if (row > column || !owns_row(row)) continue;  // upper triangle of the owned rows
            const double c = ta->coefficient * tb->coefficient;
            const PetscInt index = rows.entry(row, column);
            if (has_k) rows.k_values[index] += c * matrices.K(a, b);
            if (has_m) rows.m_values[index] += c * matrices.M(a, b);
          }
        }
      }
    }
    if (has_m && counts_rigid_mass) {
      Eigen::Matrix<double, n_local, 6> R;
      for (std::size_t k = 0; k < nodes.size(); ++k) {
        R.template middleRows<6>(kDofsPerNode * k) =
            rigid_offset_transform(model.mesh.coordinates(nodes[k]));
      }
      system.rigid_body_mass.noalias() += R.transpose() * matrices.M * R;
    }
  });
  MPI_Allreduce(MPI_IN_PLACE, system.rigid_body_mass.data(), 36, MPI_DOUBLE, MPI_SUM,
                PETSC_COMM_WORLD);
  system.n_mass_floor_dofs = apply_mass_floor(dofs, partition, rows);
  system.local_nonzeros = static_cast<long>(rows.columns.size());
  MPI_Allreduce(&system.local_nonzeros, &system.total_nonzeros, 1, MPI_LONG, MPI_SUM,
                PETSC_COMM_WORLD);

  const int n = dofs.n_equations();
  system.pencil.original_equation = partition.original_equation;
  system.pencil.K = create_matrix(rows.n_rows(), n, rows.row_start, rows.columns, rows.k_values);
  std::vector<PetscScalar>().swap(rows.k_values);
  const MassRows mass = without_roundoff(partition, rows);
  system.pencil.M = create_matrix(rows.n_rows(), n, mass.row_start, mass.columns, mass.values);
}

Eigen::MatrixXd DistributedOperator::apply(const Eigen::Ref<const Eigen::MatrixXd>& X) const {
  Eigen::MatrixXd Y(X.rows(), X.cols());
  Vec x = nullptr, y = nullptr;
  check_petsc(MatCreateVecs(m_A, &x, &y), "MatCreateVecs");
  {
    ModeGatherer gatherer(y, m_original_equation);
    for (Eigen::Index j = 0; j < X.cols(); ++j) {
      scatter_local(X.col(j), x, m_original_equation);
      check_petsc(MatMult(m_A, x, y), "MatMult");
      gatherer.gather(y, Y.col(j));
    }
  }
  VecDestroy(&x);
  VecDestroy(&y);
  return Y;
}

}  // namespace carbody
