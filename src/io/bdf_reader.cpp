/// Nastran bulk-data reader (see bdf_reader.hpp). Three stages: lines (INCLUDE expanded, each with
/// file and line number) → cards (fields of every format aligned to small-field positions) →
/// model (coordinates resolved, properties per PID, constraints of the selected SPC set). The
/// first two stages are bdf_cards.cpp; the model stage is BdfBuilder (bdf_builder.hpp), whose
/// passes live one concept a file. This file holds the entry point, the builder's order of passes
/// and the card index.
#include <carbody/core/error.hpp>
#include <carbody/core/file_system.hpp>
#include <carbody/io/bdf_reader.hpp>
#include <map>
#include <set>
#include <string>

#include "bdf_builder.hpp"

namespace carbody {

namespace bdf_detail {

using namespace deck;

namespace {

const std::set<std::string> kNoEffectCards = {
    "FORCE", "FORCE1", "FORCE2", "MOMENT", "MOMENT1", "MOMENT2", "PLOAD", "PLOAD1", "PLOAD2",
    "PLOAD4", "GRAV", "LOAD", "ACCEL", "ACCEL1", "RFORCE", "TEMP", "TEMPD", "TEMPP1", "TEMPRB",
    "DLOAD", "RLOAD1", "RLOAD2", "TLOAD1", "TLOAD2", "DAREA", "DELAY", "DPHASE", "TABLED1",
    "TABLED2", "TABLED3", "TABLED4", "TABLEM1", "TABLEM2", "TABLEM3", "TABLEM4", "TABDMP1", "FREQ",
    "FREQ1", "FREQ2", "FREQ3", "FREQ4", "FREQ5", "TSTEP", "TSTEPNL", "NLPARM", "NLPCI", "MAT4",
    "MAT5", "USET", "USET1", "DEBUG", "MDLPRM", "EIGC", "EIGB", "SPCD", "DTI", "PLOTEL", "SET1",
    "SET3", "CDAMP1", "CDAMP2", "CVISC", "PDAMP", "PVISC", "PSHEAR", "PTUBE2", "PSOLID", "PTUBE",
    "PCOMP", "PCOMPG", "PLSOLID", "MAT2", "MAT8", "MAT9", "MATT1", "MATS1", "TEMPD", "NSM", "NSM1",
    "NSMADD", "OUTPUT", "SUPORT", "SUPORT1", "LSEQ", "RANDPS", "TABRND1", "CDAMP3", "CDAMP4",
    "CDAMP5",
    // Cards named C... that are no elements: congruence (NASTRAN-95), output, loads, heat.
    "CNGRNT", "CBARAO", "CLOAD", "CONV", "CONVM",
    // Aeroelastic model (SOL 144/145/146): the structural modes are computed without it.
    "AERO", "AEROS", "CAERO1", "CAERO2", "CAERO3", "CAERO4", "CAERO5", "PAERO1", "PAERO2", "PAERO3",
    "PAERO4", "PAERO5", "SPLINE1", "SPLINE2", "SPLINE3", "SPLINE4", "SPLINE5", "SPLINE6", "SPLINE7",
    "SET2", "MKAERO1", "MKAERO2", "FLFACT", "FLUTTER", "AEFACT", "AELIST", "AESURF", "AESURFS",
    "AESTAT", "AECOMP", "AELINK", "AEPARM", "TRIM", "GUST", "DIVERG", "MONPNT1", "MONPNT3",
    "MONDSP1",
    // Design optimisation (SOL 200): the analysis model is the deck's initial design.
    "DESVAR", "DLINK", "DVPREL1", "DVPREL2", "DVMREL1", "DVMREL2", "DVCREL1", "DVCREL2", "DVGRID",
    "DRESP1", "DRESP2", "DRESP3", "DCONSTR", "DCONADD", "DSCREEN", "DOPTPRM", "DEQATN", "DTABLE"};
/// Named in the messages that reject an element card.
constexpr const char* kSupportedElements =
    "(supported elements: CQUAD4, CTRIA3, CQUADR, CTRIAR, CQUAD8, CTRIA6, CBAR, CBEAM, CROD, "
    "CONROD, CBUSH, CELAS1/2, CONM1/2, CMASS1/2, RBE2, RBE3, RBAR)";
const std::set<std::string> kUnsupportedCards = {
    "CTUBE",   "CQUAD",   "CSHEAR", "CHEXA",   "CPENTA", "CTETRA", "CPYRAM", "CBEND",
    "CELAS3",  "CELAS4",  "CMASS3", "CMASS4",  "CGAP",   "CWELD",  "CFAST",  "CSEAM",
    "RBAR1",   "RBE1",    "RROD",   "RSPLINE", "RTRPLT", "GENEL",  "SPOINT", "EPOINT",
    "CBUSH1D", "CBUSH2D", "CONM3",  "DMIG",    "CORD3G"};

}  // namespace

BdfBuilder::BdfBuilder(const std::string& path, const DeckOptions& options)
    : m_path(path), m_units(options.units) {
  m_deck = read_deck(path);
  m_notes = m_deck.notes;
}

Model BdfBuilder::build() {
  m_model.source = m_path;
  m_model.input_units = m_units.name;
  check_solution();
  index_cards();
  read_params();
  read_coordinates();
  read_grids();
  read_materials();
  read_properties();
  read_shells();
  read_beams();
  read_rods();
  read_masses();
  read_springs();
  read_rigid_links();
  read_constraints();
  read_static_reduction();
  read_method();
  m_model.notes = m_notes;
  validate(m_model);
  return std::move(m_model);
}

// --- card index ---------------------------------------------------------------------------
void BdfBuilder::index_cards() {
  std::map<std::string, std::pair<int, std::string>> no_effect, unknown;
  static const std::set<std::string> handled = {
      "GRID",   "GRDSET", "CORD2R", "CORD2C", "CORD2S", "CORD1R", "CORD1C", "CORD1S", "MAT1",
      "PSHELL", "PBAR",   "PBARL",  "PBEAM",  "PBEAML", "PBUSH",  "PELAS",  "PMASS",  "CQUAD4",
      "CTRIA3", "CQUADR", "CTRIAR", "CQUAD8", "CTRIA6", "CBAR",   "CBEAM",  "CROD",   "CONROD",
      "PROD",   "BAROR",  "BEAMOR", "CONM2",  "CONM1",  "CMASS1", "CMASS2", "CELAS1", "CELAS2",
      "CBUSH",  "RBE2",   "RBE3",   "RBAR",   "SPC",    "SPC1",   "SPCADD", "EIGRL",  "EIGR",
      "PARAM",  "MPC",    "MPCADD", "ASET",   "ASET1",  "OMIT",   "OMIT1"};
  for (const Card& card : m_deck.cards) {
    if (handled.count(card.name)) {
      m_by_name[card.name].push_back(&card);
    } else if (kUnsupportedCards.count(card.name)) {
      CARBODY_REQUIRE(false, card.where()
                                 << ": card " << card.name
                                 << " is not supported by carbody and would change the modes "
                                 << kSupportedElements);
    } else if (kNoEffectCards.count(card.name)) {
      // SUPORT: the boundary set of SOL 31, and refused with a static reduction.
      m_by_name[card.name].push_back(&card);
      if (card.name == "SUPORT" && craig_bampton_solution()) continue;
      auto& entry = no_effect[card.name];
      if (entry.first++ == 0) entry.second = location(card.file, card.line);
    } else {
      // Nastran's connection cards (C...) define elements (and CORDs coordinate systems):
      // skipping one would drop its stiffness and mass, so an unknown one is an error, not a
      // warning.
      CARBODY_REQUIRE(card.name[0] != 'C',
                      card.where() << ": card " << card.name
                                   << " is unknown to carbody; a card named C... defines an "
                                      "element (or a coordinate system), and skipping it "
                                      "would change the modes "
                                   << kSupportedElements);
      auto& entry = unknown[card.name];
      if (entry.first++ == 0) entry.second = location(card.file, card.line);
    }
  }
  for (const auto& [name, entry] : no_effect) {
    m_notes.push_back("skipped " + std::to_string(entry.first) + " " + name +
                      " card(s), no effect on real " + "eigenvalues (first at " + entry.second +
                      ")");
  }
  for (const auto& [name, entry] : unknown) {
    m_notes.push_back("warning: unknown card " + name + " at " + entry.second + " skipped (" +
                      std::to_string(entry.first) +
                      " occurrence(s)); check that it does not affect the modes");
  }
}

const std::vector<const Card*>& BdfBuilder::cards(const std::string& name) {
  static const std::vector<const Card*> none;
  const auto it = m_by_name.find(name);
  return it == m_by_name.end() ? none : it->second;
}

}  // namespace bdf_detail

Model read_bdf(const std::string& path, const deck::DeckOptions& options) {
  CARBODY_REQUIRE(path_exists(path), path << ": Nastran deck not found");
  bdf_detail::BdfBuilder builder(path, options);
  return builder.build();
}

}  // namespace carbody
