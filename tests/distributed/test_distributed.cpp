// The distributed backend (--backend slepc) against the serial one, run under `mpirun -np 2`
// (ctest distributed_*): the same frequencies to 1e-8 relative mode by mode, the same Sturm
// counts at the same certificate points, and a certificate that still fails when a computed mode
// is withheld. Every rank also runs the serial solve (the reference) on the same model.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <carbody/assembly/element_loop.hpp>
#include <carbody/core/error.hpp>
#include <carbody/distributed/distributed_system.hpp>
#include <carbody/distributed/petsc_session.hpp>
#include <carbody/pipeline/solve_pipeline.hpp>
#include <carbody/solver/sturm_count.hpp>
#include <cmath>
#include <sstream>

#include "../support/msh_writer.hpp"

using namespace carbody;
using namespace carbody::testing;

namespace {

/// Frequencies (Hz) of two solves equal to `relative` of the highest one (rigid modes are zero to
/// roundoff in both, so they are compared against the scale of the band).
void expect_same_modes(const SolveOutcome& serial, const SolveOutcome& distributed,
                       double relative = 1e-8) {
  ASSERT_TRUE(serial.ok()) << serial.message;
  ASSERT_TRUE(distributed.ok()) << distributed.message;
  ASSERT_EQ(serial.modal.n_modes(), distributed.modal.n_modes());
  // Rigid modes are zero to roundoff in both: each below the rigid-mode threshold.
  ASSERT_EQ(serial.rigid.found, distributed.rigid.found);
  for (int i = 0; i < serial.rigid.found; ++i) {
    EXPECT_LT(frequency_hz(distributed.modal.omega2[i]), distributed.rigid.threshold_hz);
  }
  for (int i = serial.rigid.found; i < serial.modal.n_modes(); ++i) {
    const double a = frequency_hz(serial.modal.omega2[i]);
    const double b = frequency_hz(distributed.modal.omega2[i]);
    EXPECT_NEAR(a, b, relative * a) << "mode " << i + 1;
  }
  ASSERT_EQ(serial.modal.certificate.size(), distributed.modal.certificate.size());
  for (std::size_t k = 0; k < serial.modal.certificate.size(); ++k)
    EXPECT_EQ(serial.modal.certificate[k].count, distributed.modal.certificate[k].count)
        << serial.modal.certificate[k].what;
  EXPECT_EQ(serial.modal.sturm_count, distributed.modal.sturm_count);
  EXPECT_NEAR(serial.mass.mass, distributed.mass.mass, 1e-12 * serial.mass.mass);
  EXPECT_LE(distributed.modal.max_shift_invert_residual, 1e-8);
}

/// The directory of this rank's files: ranks write their own copies (no shared files).
std::string rank_directory(const std::string& name) {
  return fresh_directory(name + "_rank" + std::to_string(PetscSession::rank()));
}

// A free-free steel bar (the beams regression's): 6 rigid modes, repeated bending pairs.
Model free_free_beam() {
  const std::string dir = rank_directory("distributed_beam");
  line_mesh(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 0, 0), 40).write(dir + "/beam.msh");
  write_text(dir + "/model.yaml",
             "mesh: beam.msh\nmaterials:\n  steel: {E: 2.1e11, nu: 0.3, rho: 7850}\n"
             "beams:\n  - {group: beam, material: steel, area: 0.006, Iy: 1.8e-6, Iz: 5.0e-6, "
             "J: 4.2e-6, orientation: [0, 1, 0]}\nanalysis: {modes: 16}\n");
  return read_model(dir + "/model.yaml");
}

// A closed square tube of quads (2 × 1 × 1 m, 0.01 m steel), simply supported at both ends
// (translations of the end rings fixed): a supported shell box, a band request.
Model supported_shell_box() {
  const std::string dir = rank_directory("distributed_box");
  constexpr int kAlong = 16, kAround = 16;  // 4 quads per side
  MshFile msh;
  auto node_id = [&](int i, int k) { return static_cast<long>(i * kAround + (k % kAround) + 1); };
  for (int i = 0; i <= kAlong; ++i) {
    for (int k = 0; k < kAround; ++k) {
      const int side = k / 4;
      const double s = (k % 4) / 4.0;
      const double corners[5][2] = {
          {-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}, {-0.5, -0.5}};
      const double y = corners[side][0] + s * (corners[side + 1][0] - corners[side][0]);
      const double z = corners[side][1] + s * (corners[side + 1][1] - corners[side][1]);
      msh.nodes.emplace_back(node_id(i, k), Eigen::Vector3d(2.0 * i / kAlong, y, z));
    }
  }
  for (int i = 0; i < kAlong; ++i) {
    for (int k = 0; k < kAround; ++k)
      msh.elements.push_back(
          {3, 1, {node_id(i, k), node_id(i + 1, k), node_id(i + 1, k + 1), node_id(i, k + 1)}});
  }
  for (int k = 0; k < kAround; ++k) {
    msh.elements.push_back({15, 2, {node_id(0, k)}});
    msh.elements.push_back({15, 2, {node_id(kAlong, k)}});
  }
  msh.physical_names = {{2, 1, "skin"}, {0, 2, "ends"}};
  msh.write(dir + "/box.msh");
  write_text(dir + "/model.yaml",
             "mesh: box.msh\nmaterials:\n  steel: {E: 2.1e11, nu: 0.3, rho: 7850}\n"
             "shells:\n  - {group: skin, material: steel, thickness: 0.01}\n"
             "boundary:\n  - {group: ends, fix: [ux, uy, uz]}\n"
             "analysis: {fmax: 400, max_modes: 100}\n");
  return read_model(dir + "/model.yaml");
}

Model bundled(const std::string& relative) {
  return read_model(std::string(CARBODY_SOURCE_DIR) + "/" + relative);
}

TEST(Distributed, RunsOnSeveralRanks) {
  // The point of the suite: the ctest command starts it with mpirun -np 2.
  EXPECT_GE(PetscSession::size(), 2) << "run under mpirun -np 2 (ctest does)";
}

TEST(Distributed, FreeFreeBeamLowestModesAsSerial) {
  const Model model = free_free_beam();
  const SolveOutcome serial = solve_model(model, false, Backend::Serial);
  const SolveOutcome distributed = solve_model(model, false, Backend::Slepc);
  expect_same_modes(serial, distributed);
  EXPECT_EQ(distributed.rigid.found, 6);
}

TEST(Distributed, SupportedShellBoxBandAsSerial) {
  const Model model = supported_shell_box();
  const SolveOutcome serial = solve_model(model, false, Backend::Serial);
  const SolveOutcome distributed = solve_model(model, false, Backend::Slepc);
  EXPECT_GT(serial.modal.n_modes(), 10);
  expect_same_modes(serial, distributed);
}

TEST(Distributed, UnderframeWithRbe3SpringAndMassAsSerial) {
  const Model model = bundled("meshes/examples/underframe/underframe.yaml");
  expect_same_modes(solve_model(model, false, Backend::Serial),
                    solve_model(model, false, Backend::Slepc));
}

TEST(Distributed, DefaultCoachAsSerial) {
  const Model model = bundled("meshes/icf_coach/coach.yaml");
  const SolveOutcome distributed = solve_model(model, false, Backend::Slepc);
  expect_same_modes(solve_model(model, false, Backend::Serial), distributed);
  // Every rank's rows, factor and own phase times, for summary.json's `ranks`.
  ASSERT_EQ(static_cast<int>(distributed.ranks.size()), PetscSession::size());
  long rows = 0;
  for (const RankUsage& rank : distributed.ranks) {
    rows += rank.rows;
    EXPECT_GT(rank.factor.entries, 0.0);
    ASSERT_FALSE(rank.timings.empty());
    double krylov = 0.0;
    for (const auto& [phase, seconds] : rank.timings)
      if (phase == "lanczos") krylov = seconds;
    EXPECT_GT(krylov, 0.0);
  }
  EXPECT_EQ(rows, distributed.n_equations);
}

TEST(Distributed, OutOfCoreFactorGivesTheSameModesInLessMemory) {
  const Model model = bundled("meshes/icf_coach/coach.yaml");
  const SolveOutcome serial = solve_model(model, false, Backend::Serial);
  const SolveOutcome on_disk = solve_model(model, false, Backend::Slepc, true);
  expect_same_modes(serial, on_disk);
  // MUMPS' in-core memory of the out-of-core factorisation (INFO(16)) is below its in-core
  // estimate (INFO(15)) on every rank: the factors went to disk.
  ASSERT_EQ(static_cast<int>(on_disk.modal.factor_per_rank.size()), PetscSession::size());
  for (const auto& rank : on_disk.modal.factor_per_rank)
    EXPECT_LT(rank.used_mb, 0.8 * rank.estimated_mb);
  // The serial backend has no out-of-core factor: an input error, not a silent in-core solve.
  EXPECT_THROW(solve_model(model, false, Backend::Serial, true), InputError);
}

TEST(Distributed, SturmCountsEqualTheSerialCounts) {
  const Model model = supported_shell_box();
  const DofMap dofs(model, active_dofs(model));
  const AssembledSystem serial = assemble(model, dofs, model.analysis.mass);
  const EquationPartition partition = partition_equations(model, dofs);
  DistributedSystem distributed;
  assemble_distributed(model, dofs, model.analysis.mass, partition, distributed);
  EXPECT_GT(partition.first_row[1], 0);  // both ranks own rows
  EXPECT_LT(partition.first_row[1], dofs.n_equations());
  for (double f_hz : {10.0, 80.0, 150.0, 320.0, 1000.0}) {
    const double shift = std::pow(2.0 * kPi * f_hz, 2);
    const SturmCountResult expected = sturm_count(serial.K, serial.M, shift);
    const SturmCountResult counted = distributed_sturm_count(distributed.pencil, shift);
    ASSERT_TRUE(counted.ok) << counted.message;
    EXPECT_EQ(expected.negative_pivots, counted.negative_pivots) << f_hz << " Hz";
  }
}

TEST(Distributed, WithheldModeFailsTheCertificate) {
  // The certificate must not trust the eigensolver: one computed pair withheld from every
  // attempt (a mode the Krylov run "missed") leaves the Sturm count one above the pairs found.
  const Model model = supported_shell_box();
  const DofMap dofs(model, active_dofs(model));
  const EquationPartition partition = partition_equations(model, dofs);
  DistributedSystem system;
  assemble_distributed(model, dofs, model.analysis.mass, partition, system);
  ModalOptions options;
  options.verbose = false;
  options.withhold_mode_for_testing = 3;
  const ModalResult result =
      solve_modal_distributed(system.pencil, model.analysis.request, options);
  EXPECT_EQ(result.status, ModalStatus::SturmMismatch) << result.message;
  options.withhold_mode_for_testing = -1;
  const ModalResult honest =
      solve_modal_distributed(system.pencil, model.analysis.request, options);
  EXPECT_EQ(honest.status, ModalStatus::Converged) << honest.message;
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const PetscSession session;
  // Only rank 0 reports; every rank runs every test (the solves are collective).
  if (PetscSession::rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int status = RUN_ALL_TESTS();
  MPI_Allreduce(MPI_IN_PLACE, &status, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
  return status;
}
