#pragma once
/// What a normal-modes analysis asks the eigensolver for: the N lowest modes, every mode in a band
/// [f_low, f_high] (either end open), or the N lowest modes in a band. Plain data, filled by the
/// readers (Nastran EIGRL/EIGR, Abaqus/CalculiX *FREQUENCY, the YAML `analysis:` keys) and the CLI
/// (`--modes`, `--fmin`, `--fmax`), read by the eigensolver (solver/modal_solver.hpp) and the
/// writers. The mapping of each format onto it is in docs/model-format.md ("Modal request").
///
/// Meaning (the table of the MSC Nastran Quick Reference Guide, EIGRL remark "number and type of
/// roots found", applied to every format):
///  - n_modes only                      the n_modes lowest modes;
///  - a band only                       every mode in the band (at most max_modes, a safety cap);
///  - n_modes and a band                the n_modes lowest modes in the band (fewer when the band
///                                      holds fewer);
///  - nothing                           every mode below kDefaultFmaxHz (the default band).
/// An open lower end is −∞ (rigid modes included); an open upper end is +∞. Frequencies in Hz;
/// a band end f maps to the eigenvalue ω² = (2πf)².
#include <optional>
#include <string>
#include <vector>

namespace carbody {

/// The band upper end used when nothing asks for anything [Hz].
constexpr double kDefaultFmaxHz = 25.0;
/// The safety cap on the number of modes of a band request without a mode count.
constexpr int kDefaultMaxModes = 300;

/// Where a request came from, for messages and summary.json.
struct RequestSource {
  /// "default" (nothing asked), "deck" (a .bdf/.inp card), "yaml" (model file keys) or "cli".
  std::string kind = "default";
  /// The card, key or options, e.g. "beam.bdf:14 EIGRL 1", "coach.yaml:40 analysis",
  /// "--modes 10"; a CLI override names what it overrides.
  std::string where;
};

struct ModalRequest {
  std::optional<double> f_low_hz;    ///< lower band end [Hz]; empty: −∞
  std::optional<double> f_high_hz;   ///< upper band end [Hz]; empty: +∞
  std::optional<int> n_modes;        ///< N: the N lowest modes (in the band when one is given)
  int max_modes = kDefaultMaxModes;  ///< cap on a band request without n_modes
  RequestSource source;

  /// True when something asks for modes (a band end or a count).
  bool asks() const { return f_low_hz.has_value() || f_high_hz.has_value() || n_modes.has_value(); }
  /// The request the solver gets: this one, or the default band below kDefaultFmaxHz when it asks
  /// for nothing (source kind "default").
  ModalRequest resolved() const {
    if (asks()) return *this;
    ModalRequest band = *this;
    band.f_high_hz = kDefaultFmaxHz;
    band.source = {"default", "no eigenvalue request: every mode below 25 Hz"};
    return band;
  }
  /// The upper frequency of interest of consumers that need a finite band (reduction, the
  /// rigid-mode threshold before a solve): f_high, else kDefaultFmaxHz.
  double band_top_hz() const { return f_high_hz.value_or(kDefaultFmaxHz); }
};

/// "the 10 lowest modes", "every mode in [1, 50] Hz", "the 10 lowest modes below 50 Hz", …
std::string describe(const ModalRequest& request);

/// Every inconsistency of a request, one line each (empty: valid): band ends finite and ≥ 0 with
/// f_low < f_high, n_modes ≥ 1, max_modes ≥ 1.
std::vector<std::string> request_problems(const ModalRequest& request);

}  // namespace carbody
