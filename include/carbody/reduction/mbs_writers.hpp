#pragma once
/// Exporters of a ReducedBody for multibody codes (format notes and sources: docs/mbs-export.md).
/// Every file is written atomically (core/atomic_file.hpp).
///
///  - MBDyn modal element FEM file (`.fem`, read by `mbdyn/struct/modal.cc` ReadModal): record
///    groups 1–10, 12 (exact rigid-body inertia of the FE mass) and 13 (modal damping); 9, 10 and
///    13 diagonal with exact zeros for an orthonormalised basis. Never group 11 (diagonal lumped
///    mass): MBDyn would build its inertia invariants from that lump, and for a basis that is
///    M-orthonormal in the consistent FE mass Φᵀ M_lumped Φ ≠ I, so the invariants would contradict
///    group 9 (docs/mbs-export.md). Without it MBDyn uses group 12 with the modal mass, exact for a
///    basis M-orthogonal to the rigid modes (I3 = I4 = 0). Mode shapes: six components per node,
///    rotations linearised. With it `<stem>.mbd` (free-floating) and `<stem>_clamped.mbd`
///    (interface nodes clamped), ready for `mbdyn -f`.
///  - SID_FEM (Wallrapp 1993, SIMPACK/FEMBS ASCII): refmod, frame (origin, phi, psi, AP per node),
///    mdCM, J, Ct, Cr, Me, Gr, Ge, Oe, ksigma, Ke, De as Taylor blocks (order, nrow, ncol, nq, nqn,
///    structure; nonzero m0(i,j) and m1(i,k,j) entries, mode k in the middle, Fortran D exponents),
///    all built from the invariants of modal_invariants.hpp.
///  - JSON + Matrix Market: `<stem>.json` describes everything (nodes, shapes, modes, rigid body,
///    invariants I1–I4 and I6–I8 inline, checks) and names the binary-free matrix files
///    `<stem>_mass.mtx`, `_stiffness.mtx`, `_damping.mtx`, `_shapes.mtx`, `_I5.mtx`, `_I9.mtx`
///    (MatrixMarket "array real general", column-major).
#include <carbody/core/output_registry.hpp>
#include <carbody/reduction/reduced_body.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace carbody {

void write_mbdyn_fem(std::ostream& out, const ReducedBody& body);

/// How the MBDyn input holds the body: free-floating on its modal node (the six rigid modes at
/// zero frequency, then the body's elastic frequencies), or with every interface node clamped to
/// the ground through a static structural node and a `clamp` joint.
enum class MbdynSupport { FreeFloating, InterfaceClamped };

/// An MBDyn input file (`.mbd`) that loads `fem_file` (the .fem beside it, relative: MBDyn changes
/// into the input file's directory) with `damping from file` and runs one eigenanalysis at t = 0
/// with LAPACK (`mbdyn -f DIR/<stem>.mbd`). Syntax as read by MBDyn's parser (struct/modal.cc
/// ReadModal, base/solver.cc eigenanalysis). A body without a floating frame (raw Craig–Bampton)
/// is loaded `clamped` at its reference: its basis already carries the interface's rigid motion.
void write_mbdyn_input(std::ostream& out, const ReducedBody& body, const std::string& fem_file,
                       MbdynSupport support);
void write_sid_fem(std::ostream& out, const ReducedBody& body);

/// The formats of `carbody reduce --format` (core/output_registry.hpp), in this order: "mbdyn"
/// (DIR/<name>.fem + <name>.mbd + <name>_clamped.mbd, the latter when the body has an interface
/// node), "sid" (.SID_FEM), "json" (the .mtx files, then .json).
const OutputRegistry<ReducedBody>& reduced_body_writers();

/// Creates DIR and writes the `formats` (names of reduced_body_writers()) in the order given;
/// returns the paths written. InputError for a name that is not a format.
std::vector<std::string> write_reduced_body(const std::string& directory, const ReducedBody& body,
                                            const std::vector<std::string>& formats);

/// Dense MatrixMarket "array real general" (column-major values, 17 significant digits).
void write_matrix_market(std::ostream& out, const Eigen::MatrixXd& matrix,
                         const std::string& comment);

}  // namespace carbody
