/// The Nastran reader's analysis settings (BdfBuilder, bdf_builder.hpp): PARAM (WTMASS, COUPMASS
/// and the ignored ones), the mass scheme, SOL, and the EIGRL/EIGR card METHOD selects as the
/// modal request.
#include <carbody/core/error.hpp>
#include <carbody/core/limits.hpp>
#include <set>

#include "bdf_builder.hpp"

namespace carbody::bdf_detail {

using namespace deck;

// --- PARAM ---------------------------------------------------------------------------------
void BdfBuilder::read_params() {
  static const std::set<std::string> harmless = {
      "POST",   "POSTEXT",  "GRDPNT",  "OGEOM",  "PATVER",   "NOCOMPS",
      "GPWG",   "LAMA",     "OUGCORD", "PRGPST", "MAXRATIO", "BAILOUT",
      "SOLLIB", "SPARSTOR", "EQCHECK", "RCONDK", "LANCMETH", "AUTOQSET"};
  for (const Card* card : cards("PARAM")) {
    const std::string name = card->text(0);
    if (name == "WTMASS") {
      m_wtmass = card->real(1, "V1 (WTMASS)");
      CARBODY_REQUIRE(m_wtmass > 0.0, card->where() << ": PARAM WTMASS must be > 0");
    } else if (name == "COUPMASS") {
      m_coupled_mass = card->integer(1, "V1 (COUPMASS)") > 0;
    } else if (name == "AUTOSPC") {
      if (card->text(1) == "NO") {
        m_notes.push_back(
            "PARAM AUTOSPC NO: carbody still removes DOFs with neither stiffness nor mass "
            "(they carry no mode)");
      }
    } else if (name == "K6ROT") {
      m_notes.push_back("PARAM K6ROT ignored: the shells use carbody's own drilling stabilisation");
    } else if (name == "SNORM") {
      m_notes.push_back("PARAM SNORM ignored: shell normals are per element");
    } else if (harmless.count(name) || name.rfind("PRT", 0) == 0) {
      continue;
    } else {
      m_notes.push_back("PARAM " + name + " ignored (" + location(card->file, card->line) + ")");
    }
  }
}

// --- solution sequence -----------------------------------------------------------------------
void BdfBuilder::check_solution() const {
  // Buckling: MSC SOL 105 / SEBUCKL (and the old SOL 5), MYSTRAN SOL 5 / BUCKLING. Its METHOD
  // selects an EIGRL/EIGB whose V1, V2 are load factors, and its eigenvalues are load factors.
  static const std::set<std::string> buckling = {"105", "SEBUCKL", "5", "BUCKLING"};
  const std::string& sol = m_deck.control.sol;
  CARBODY_REQUIRE(!buckling.count(sol),
                  m_deck.control.sol_where
                      << ": SOL " << sol
                      << " is a buckling analysis (its eigenvalues are load factors, its EIGRL V1 "
                         "and V2 too), not normal modes; carbody solves normal modes: write SOL "
                         "103 and an EIGRL in Hz to solve the deck's model for its modes");
}

bool BdfBuilder::craig_bampton_solution() const {
  const std::string& sol = m_deck.control.sol;
  return sol == "31" || sol == "GEN CB MODEL" || sol == "GENCBMODEL";
}

// --- eigenvalue method -----------------------------------------------------------------------
void BdfBuilder::read_method() {
  m_model.analysis.mass = m_coupled_mass ? MassScheme::Consistent : MassScheme::LumpedTranslational;
  if (!m_coupled_mass && !m_model.shells.empty()) {
    m_notes.push_back(
        "no PARAM COUPMASS > 0: lumped mass as Nastran lumps it (its default): shells translation "
        "only, no rotary inertia (mass scheme lumped_translational, core/types.hpp)");
  }
  if (!m_deck.control.sol.empty() && m_deck.control.sol != "103" &&
      m_deck.control.sol != "SEMODES" && m_deck.control.sol != "3" && !craig_bampton_solution()) {
    m_notes.push_back("SOL " + m_deck.control.sol + ": solved as normal modes (SOL 103)");
  }
  std::map<long, const Card*> methods;
  for (const char* name : {"EIGRL", "EIGR"}) {
    for (const Card* card : cards(name)) methods[card->id(0, "SID")] = card;
  }
  const Card* method = nullptr;
  if (m_deck.control.method) {
    const auto it = methods.find(*m_deck.control.method);
    CARBODY_REQUIRE(it != methods.end(), m_path
                                             << ": case control METHOD = " << *m_deck.control.method
                                             << " but no EIGRL or EIGR has that set id");
    method = it->second;
  } else if (methods.size() == 1) {
    method = methods.begin()->second;
    m_notes.push_back(method->where() +
                      ": no METHOD in the case control, the only eigenvalue card is used");
  } else if (!methods.empty()) {
    m_notes.push_back(
        "no METHOD selects an eigenvalue card: the default band (every mode "
        "below " +
        std::to_string(kDefaultFmaxHz) + " Hz) applies");
  }
  if (!method) return;
  std::optional<double> v1, v2;
  std::optional<long> nd;
  std::string norm;
  bool top_binds = true;  // false: the tridiagonal EIGR methods with ND (below)
  if (method->name == "EIGRL") {
    v1 = method->optional_real(1, "V1");
    v2 = method->optional_real(2, "V2");
    nd = method->optional_integer(3, "ND");
    norm = method->text(7);
  } else {
    v1 = method->optional_real(2, "F1");
    v2 = method->optional_real(3, "F2");
    nd = method->optional_integer(5, "ND");
    norm = method->text(8);
    // The tridiagonal methods find every root and ND vectors: with ND given, the ND lowest, F2
    // not binding (MSC's EIGR: "ND: desired number of eigenvectors"; pyNastran pt145, GIV with
    // F2 = 0.1 Hz and ND = 6: MSC's six lowest roots are all above F2). F1 is kept as the lower
    // end (every deck at hand has F1 = 0).
    static const std::set<std::string> kTridiagonal = {"GIV",  "MGIV", "HOU",
                                                       "MHOU", "AHOU", "AGIV"};
    if (nd && *nd > 0 && v2 && kTridiagonal.count(to_upper(method->text(1)))) {
      m_notes.push_back(method->where() + ": METHOD = " + method->text(1) +
                        " with ND: the ND lowest roots (the tridiagonal methods give ND vectors "
                        "whatever F2; F2 = " +
                        method->text(3) + " Hz not used)");
      top_binds = false;
    }
  }
  // The MSC Quick Reference Guide, EIGRL remark on V1, V2, ND (core/modal_request.hpp): ND
  // alone = the ND lowest, V1/V2 = every root in the range, both = the ND lowest in it; V1
  // blank = −∞; V1 alone or nothing = the lowest root. EIGR F1, F2, ND are read the same way.
  const bool eigrl = method->name == "EIGRL";
  ModalRequest& request = m_model.analysis.request;
  request.source = {"deck", method->where()};
  if (v1 && *v1 > 0.0) {
    request.f_low_hz = *v1;
  } else if (v1) {
    m_notes.push_back(method->where() + ": " + (eigrl ? "V1" : "F1") + " = " +
                      method->text(eigrl ? 1 : 2) +
                      " Hz <= 0: the range starts at -infinity (rigid modes included)");
  }
  if (v2 && top_binds) {
    CARBODY_REQUIRE(*v2 > 0.0, method->where() << ": " << (eigrl ? "V2" : "F2") << " = " << *v2
                                               << " Hz must be > 0");
    CARBODY_REQUIRE(!request.f_low_hz || *request.f_low_hz < *v2,
                    method->where()
                        << ": " << (eigrl ? "V1" : "F1") << " = " << *v1 << " Hz must be below "
                        << (eigrl ? "V2" : "F2") << " = " << *v2 << " Hz");
    request.f_high_hz = *v2;
  }
  if (nd) {
    CARBODY_REQUIRE(*nd > 0, method->where() << ": ND = " << *nd << " must be > 0");
    request.n_modes = static_cast<int>(*nd);
  } else if (!v2) {
    request.n_modes = 1;
    m_notes.push_back(method->where() + ": no ND and no " + (eigrl ? "V2" : "F2") +
                      ": the lowest root only (Nastran's rule)");
  }
  if (norm == "MAX") {
    m_notes.push_back(method->where() + ": NORM = MAX: carbody's mode shapes are mass-normalised");
  }
}

}  // namespace carbody::bdf_detail
