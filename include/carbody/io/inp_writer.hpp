#pragma once
/// CalculiX input deck (.inp) of a Model for a normal-modes solve: `carbody export MODEL --format
/// inp`. Written so that CalculiX 2.20 (`ccx`) runs it AND carbody's own reader (io/inp_reader.hpp)
/// reads it back: both codes then solve the same model, and a frequency comparison measures the
/// element formulations only (validation/calculix/coach_vs_ccx.py). SI units, flat deck.
///
/// Mapping (Model → deck → what read_inp() gives back):
///  - nodes → *NODE with their ids (NSET=NALL); shell cells → S4 (Quad4) / S3 (Tri3), beam cells →
///    B31, numbered 1..n_cells in mesh order; one ELSET and one *SHELL SECTION / *BEAM SECTION per
///    property (per orientation for beams); *MATERIAL + *ELASTIC + *DENSITY per distinct material.
///  - shell section: thickness, OFFSET = −offset/thickness: exact. A membrane-only section
///    (ShellSection::membrane_only) → M3D4 / M3D3 cells with a *MEMBRANE SECTION (elset MB_…),
///    read back as the same membranes (CalculiX's own M3D4 is expanded to a brick layer, so its
///    frequencies differ slightly from carbody's). (A Model shell has one thickness
///    and no nonstructural mass: the coach generator already folds a region's bending thickness and
///    smeared mass into an equivalent plate t, E_eq, ρ_eq, generators/coach_generator.hpp, which
///    the deck carries unchanged.)
///  - beam section: CalculiX 2.20 expands B31 into bricks and takes only SECTION=RECT for it (tried
///    on a cantilever: BOX and PIPE "can only be used for B32R elements", CIRC "use quadratic
///    elements", I "unknown section", GENERAL "can only be used for U1 elements", and U1 stops in
///    *FREQUENCY: "e_c3d_u1: no dynamic or buckling calculation"). The section is written as the
///    rectangle with the beam's radii of gyration, b (local z, n2) = √(12 Iy/A), a (local y, n1) =
///    √(12 Iz/A), and a material of its own with E' = E A/(ab) and ρ' = (ρA + m_ns)/(ab), so that
///    EA, EIy, EIz and the mass per length (nonstructural mass included) are EXACT. What is not: GJ
///    becomes G'J_rect (ν kept; a solid rectangle is far stiffer in torsion than an open profile),
///    the shear areas Cowper's rectangle (carbody re-reads RECT as a Timoshenko beam; a GENERAL
///    section was shear-rigid), and the section's rotary inertia ρ'I = (ρA + m_ns) I/A:
///    APPROXIMATION, with the GJ ratio in the note, unless the section already is that rectangle
///    (then exact). n1 = the beam's orientation vector v (the same local frame). Rigid end offsets
///    and pin releases cannot be written: InputError.
///  - rods → T3D2 + *SOLID SECTION (the area; the non-structural mass folded into the density):
///    exact. A rod with torsion stiffness (J > 0, Nastran CROD/CONROD) has no T3D2 counterpart:
///    InputError.
///  - point masses (merged per node: mass, centre of gravity, inertia tensor): CalculiX 2.20 has no
///    ROTARYI element ("ROTARYI is an unknown element type"), so a mass with inertia or an offset
///    is written EXACTLY as 6 MASS elements of m/6 at c ± a_k e_k, where c is the centre of
///    gravity, e_k the eigenvectors of the second moment S = tr(J)/2·I − J and a_k = √(3 λ_k / m)
///    (then Σ m_i = m, Σ m_i r_i = 0, Σ m_i r_i r_iᵀ = S about c, hence the same 6×6 rigid-body
///    mass), tied rigidly to the node (added to the node's *RIGID BODY when it is an RBE2 master,
///    else a new *RIGID BODY). Needs S ⪰ 0 (J satisfies the triangle inequality, true for any real
///    body) and m > 0; otherwise InputError. A mass without inertia and offset is one MASS element.
///  - springs: one SPRING2 (between nodes) or SPRING1 (to ground) per translational direction with
///    k > 0, in global axes (spring axes must be the global axes: InputError otherwise). Rotational
///    terms are LEFT OUT with a note: ccx 2.20 accepts SPRING1/SPRING2 on DOFs 4–6 but they have no
///    effect (tried: a plate's frequencies identical to 7 digits with 1e8 N·m/rad). Damping is not
///    written (undamped modes).
///  - RBE2 on all 6 DOFs → *RIGID BODY, NSET, REF NODE = master; on translations only →
///    *SURFACE TYPE=NODE + *COUPLING + *KINEMATIC (one line per DOF); other patterns: InputError.
///  - RBE3 → DCOUP3D element on the reference node + *DISTRIBUTING COUPLING with the weights.
///    CalculiX takes the reference translations as the weighted mean of the coupling nodes'
///    translations, whatever the reference's position (inp_reader.hpp); carbody's RBE3 adds the
///    fitted rotation times the arm from the weighted centroid. The reference node is therefore
///    written AT the weighted centroid, together with every element-free node coincident with it
///    (the other end of a zero-length mount spring), so that both codes solve the same deck:
///    APPROXIMATION when it moves (the note gives the largest move). ccx makes the FIRST listed
///    coupling node the dependent term of its equations ("dof 1 of node … is already used" when two
///    couplings start with the same node), so each coupling starts with a node of positive weight
///    that no other constraint (RBE2 slave, support, earlier coupling) uses.
///  - supports → *BOUNDARY (node, first, last DOF) on an NSET per support; skew supports → the
///    same with a *TRANSFORM, TYPE=R on the NSET (a = the first local axis, b = the second; a
///    left-handed frame is read back with the third axis reversed, the same constraint). A spring
///    at a skew-supported node is an InputError (*TRANSFORM would turn its DOFs too).
///  - *STEP / *FREQUENCY with n_modes and no upper frequency (ccx would drop the modes above it,
///    so a slightly stiffer ccx mesh would lose its last modes); solve with `--fmax` in carbody.
/// Mass: the deck is consistent mass (CalculiX's only scheme); a lumped model gets a note, and so
/// does a rod with Nastran's coupled mass (T3D2's is the shape-function one, elements/rod.hpp).
/// A static (Guyan) reduction of the model (ASET/OMIT of a Nastran deck) is not written: the deck
/// is the full model, with a note.
/// Numbers: 14 significant digits (relative rounding 5e-15): ccx reads at most 20 characters per
/// field, so 17 digits with an exponent would be cut.
/// Limitation of the comparison, not of the deck: ccx 2.20's B31–shell junction is stiffer than
/// beam theory (validation/README.md, "CalculiX cross-check of the coach").
/// Every approximation is returned as a note and written as a `**` comment at the top.
#include <carbody/model/model.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace carbody {

struct InpExportOptions {
  int n_modes = 10;      ///< *FREQUENCY: number of eigenfrequencies (> 0)
  double fmin_hz = 0.0;  ///< *FREQUENCY: lower frequency of interest [Hz] (0: none written)
  double fmax_hz = 0.0;  ///< band the deck is meant for (comment only; 0: not stated)
  std::string command;   ///< command line that made the deck (comment only)
};

/// Writes the deck of `model` to `out`; returns the approximation notes (empty: exact export).
/// Throws InputError naming the entity for what CalculiX cannot represent (see above).
std::vector<std::string> write_inp(const Model& model, std::ostream& out,
                                   const InpExportOptions& options);

/// As above, to `path` (atomically, core/atomic_file.hpp).
std::vector<std::string> write_inp_file(const Model& model, const std::string& path,
                                        const InpExportOptions& options);

}  // namespace carbody
