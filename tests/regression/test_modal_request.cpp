// Every deck answers what it asks (core/modal_request.hpp): a tiny CBEAM cantilever solved as its
// EIGRL asks, and `carbody export` followed by `carbody solve` reproducing the original modes with
// no option, on free and supported models with each kind of request.
// References: MSC Nastran 2019 on the CBAR twin of the cantilever (vtpasquale/NASTRAN_CoFE,
// testing/system_verification/003_svanberg_bar, modes.f06: bending and axial modes, identical for
// CBEAM and CBAR on this prismatic beam) and the closed-form torsion of the lumped chain; the
// round trip compares carbody with itself on an exactly exported model (identity, not output).
#include <gtest/gtest.h>

#include <carbody/pipeline/export_pipeline.hpp>
#include <carbody/pipeline/solve_pipeline.hpp>
#include <cmath>
#include <sstream>

#include "../support/msh_writer.hpp"

using namespace carbody;
using namespace carbody::testing;

namespace {

std::string write_deck(const std::string& name, const std::string& text,
                       const std::string& extension = ".bdf") {
  const std::string dir = fresh_directory("request_" + name);
  const std::string path = dir + "/" + name + extension;
  write_text(path, text);
  return path;
}

/// Five CBEAM elements, 1 m each, clamped at grid 1 (30 free DOFs), the section and material of
/// the CoFE Svanberg cantilever, shear-rigid as its PBAR (PBEAM K1 = K2 = 0); Nastran's lumped
/// mass (no COUPMASS). `eigrl` is the card.
std::string cantilever_deck(const std::string& eigrl) {
  std::ostringstream deck;
  deck << "SOL 103\nCEND\nMETHOD = 1\nSPC = 1\nBEGIN BULK\n" << eigrl << "\n";
  deck << "MAT1,1,1.44+9,,0.33,5.37078819\n";
  deck << "PBEAM,1,1,15000.,2500.,250.,,25000.,,+P1\n+P1,,,,,,,,,+P2\n+P2,0.,0.\n";
  for (int g = 1; g <= 6; ++g) deck << "GRID," << g << ",," << g - 1 << ".,0.,0.\n";
  for (int e = 1; e <= 5; ++e) deck << "CBEAM," << e << ",1," << e << "," << e + 1 << ",0.,1.,0.\n";
  deck << "SPC1,1,123456,1\nENDDATA\n";
  return deck.str();
}

/// The cantilever's expected 10 lowest modes [Hz]: MSC Nastran's CBAR modes 1–7 and 8–9 (as the
/// CBEAM's 1–7 and 9–10) and, as mode 8, the first torsion mode of the lumped chain: 5 springs
/// GJ/L, polar inertias ρ(I1 + I2)L per interior grid and half of it at the tip, which is half of
/// a fixed–fixed chain of 10: ω₁ = 2√(k/J) sin(π/20).
std::vector<double> cantilever_reference() {
  const double G = 1.44e9 / (2.0 * 1.33), k = G * 25000.0, J = 5.37078819 * (2500.0 + 250.0);
  const double torsion = 2.0 * std::sqrt(k / J) * std::sin(kPi / 20.0) / (2.0 * kPi);
  return {46.4644,  146.9333, 279.0229, 752.9903, 815.3514,
          882.3479, 1405.45,  torsion,  2059.242, 2366.242};
}

TEST(DeckRequest, ATinyCbeamCantileverGivesTheTenLowestModesItsEigrlAsks) {
  const std::vector<double> reference = cantilever_reference();
  // EIGRL ND = 10 alone, and with a V2 that does not bind (a band top far above mode 10).
  for (const char* card : {"EIGRL,1,,,10", "EIGRL,1,,1.+5,10"}) {
    SCOPED_TRACE(card);
    Model model = read_model(write_deck("cbeam", cantilever_deck(card)));
    EXPECT_EQ(model.analysis.request.n_modes, std::optional<int>(10));
    const SolveOutcome outcome = solve_model(model, false);
    ASSERT_TRUE(outcome.ok()) << outcome.status << ": " << outcome.message;
    ASSERT_EQ(outcome.modal.n_modes(), 10);
    EXPECT_EQ(outcome.n_equations, 30);
    for (int i = 0; i < 10; ++i) {
      EXPECT_NEAR(frequency_hz(outcome.modal.omega2[i]), reference[i], 2e-3 * reference[i])
          << "mode " << i + 1;
    }
    ASSERT_EQ(outcome.modal.certificate.size(), 1u);
    EXPECT_EQ(outcome.modal.certificate[0].count, 10);
    EXPECT_LT(outcome.modal.max_shift_invert_residual, 1e-8);
  }
}

/// A 0.6 × 0.3 m steel plate (6 × 3 CQUAD4, t = 5 mm, consistent mass), free or clamped along
/// x = 0, asking `eigrl`. `skew`: the grids of the edge x = 0.6 in a CORD2R frame no global axis
/// matches (CD), their local component 2 fixed (a skew roller: an exact skew support).
std::string plate_deck(const std::string& eigrl, bool clamped, bool skew = false) {
  std::ostringstream deck;
  deck << "SOL 103\nCEND\nMETHOD = 1\n" << (clamped ? "SPC = 1\n" : "") << "BEGIN BULK\n";
  deck << eigrl << "\nPARAM,COUPMASS,1\nMAT1,1,2.1+11,,0.3,7850.\nPSHELL,1,1,0.005,1,,1\n";
  auto id = [](int i, int j) { return 1 + i + 7 * j; };
  if (skew) deck << "CORD2R,2,,0.,0.,0.,0.3,0.2,1.\n,1.,0.5,0.1\n";
  for (int j = 0; j <= 3; ++j)
    for (int i = 0; i <= 6; ++i)
      deck << "GRID," << id(i, j) << ",," << 0.1 * i << "," << 0.1 * j << ",0."
           << (skew && i == 6 ? ",2" : "") << "\n";
  int element = 1;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 6; ++i)
      deck << "CQUAD4," << element++ << ",1," << id(i, j) << "," << id(i + 1, j) << ","
           << id(i + 1, j + 1) << "," << id(i, j + 1) << "\n";
  if (clamped) deck << "SPC1,1,123456,1,8,15,22\n";
  if (skew) deck << "SPC1,1,2,7,14,21,28\n";
  deck << "ENDDATA\n";
  return deck.str();
}

TEST(DeckRequest, SolvingTheExportOfAModelReproducesItsModesWithNoOption) {
  struct Case {
    const char* name;
    std::string deck;
  };
  const std::vector<Case> cases = {
      {"free_lowest", plate_deck("EIGRL,1,,,12", false)},               // 6 rigid + 6 elastic
      {"clamped_band", plate_deck("EIGRL,1,,400.", true)},              // every mode below 400 Hz
      {"clamped_band_lowest", plate_deck("EIGRL,1,5.,2000.,4", true)},  // lower end and count
      {"free_band", plate_deck("EIGRL,1,,300.", false)},                // rigid modes in the band
      {"skew_roller", plate_deck("EIGRL,1,,,8", true, true)},           // exact skew support
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = write_deck(c.name, c.deck);
    const SolveOutcome original = solve_model(read_model(path), false);
    ASSERT_TRUE(original.ok()) << original.message;
    ASSERT_GT(original.modal.n_modes(), 2);

    ExportOptions options;
    options.model_path = path;
    options.out_path = path + ".inp";
    options.quiet = true;
    ASSERT_EQ(run_export(options), 0);
    const Model exported = read_model(options.out_path);
    EXPECT_EQ(exported.skew_supports.size(), read_model(path).skew_supports.size());
    const SolveOutcome again = solve_model(exported, false);
    ASSERT_TRUE(again.ok()) << again.message;
    EXPECT_EQ(again.modal.request.source.kind, "deck");
    ASSERT_EQ(again.modal.n_modes(), original.modal.n_modes()) << again.modal.message;
    for (int i = 0; i < original.modal.n_modes(); ++i) {
      const double a = original.modal.omega2[i], b = again.modal.omega2[i];
      // Rigid modes (ω² ≈ 0) agree to roundoff on the scale of the band.
      EXPECT_NEAR(b, a, 1e-8 * std::max(a, original.modal.omega2[original.modal.n_modes() - 1]))
          << "mode " << i + 1;
    }
  }
}

TEST(DeckRequest, TheRigidModesOfAFreePlateAreTheSixRigidBodyMotionsWithTheirFullMass) {
  // The 0.6 × 0.3 m, 5 mm steel plate: m = ρ t a b; inertias about its centre (principal axes x,
  // y, z by symmetry) m (b² + t²)/12, m (a² + t²)/12 (the solid plate's: the shells' rotary
  // inertia ρ t³/12 per area is the t² term) and m (a² + b²)/12 + m t²/12 about z (the shell
  // model's rotary inertia is isotropic, shell_drilling.hpp, so the drilling rotation carries it
  // too: 5.6e-5 above the solid plate's value).
  const double a = 0.6, b = 0.3, t = 0.005, m = 7850.0 * t * a * b;
  const double reference[6] = {m,
                               m,
                               m,
                               m * (b * b + t * t) / 12.0,
                               m * (a * a + t * t) / 12.0,
                               m * (a * a + b * b + t * t) / 12.0};
  const SolveOutcome o =
      solve_model(read_model(write_deck("rigid", plate_deck("EIGRL,1,,,8", false))), false);
  ASSERT_TRUE(o.ok()) << o.message;
  ASSERT_EQ(o.rigid.found, 6);
  const char* names[6] = {"longitudinal", "sway", "bounce", "roll", "pitch", "yaw"};
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE(names[i]);
    EXPECT_EQ(o.labels[i].label, std::string("rigid: ") + names[i]);
    for (int j = 0; j < 6; ++j) {
      const double expected = i == j ? reference[j] : 0.0;
      EXPECT_NEAR(o.participation.effective_mass(i, j), expected, 1e-7 * reference[j])
          << "direction " << j;
    }
  }
}

}  // namespace

namespace {

TEST(DeckRequest, ABandAboveZeroOnAFreePlateGivesItsElasticModesWithoutTheRigidOnes) {
  // EIGRL V1 = 1 Hz, ND = 6: the 6 lowest modes above 1 Hz, the rigid modes outside the band.
  // Reference: the elastic modes 7–12 of the same plate asked for its 12 lowest modes (the same
  // model under another request: rigid modes included, so the band's lower end is what differs).
  const SolveOutcome all =
      solve_model(read_model(write_deck("free_all", plate_deck("EIGRL,1,,,12", false))), false);
  ASSERT_TRUE(all.ok()) << all.status << ": " << all.message;
  ASSERT_EQ(all.modal.n_modes(), 12);
  const SolveOutcome band =
      solve_model(read_model(write_deck("free_band", plate_deck("EIGRL,1,1.,,6", false))), false);
  ASSERT_TRUE(band.ok()) << band.status << ": " << band.message;
  EXPECT_EQ(band.rigid.expected, 0);
  EXPECT_EQ(band.rigid.found, 0);
  ASSERT_EQ(band.modal.n_modes(), 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(band.modal.omega2[i], all.modal.omega2[6 + i], 1e-8 * all.modal.omega2[11])
        << "mode " << i + 1;
  }
}

}  // namespace
