#pragma once
/// Universal File Format (UFF/UNV, the ASCII exchange format of modal-test software; record
/// layouts of the University of Cincinnati SDRL dataset descriptions): mode shapes as dataset 55
/// "Data at Nodes", node coordinates as dataset 2411 (or the older 15), units as dataset 164.
///
/// Writer (`carbody solve` writes DIR/modes.unv):
///  - 164: units code 1 "SI", factors 1 (length m, force N, temperature K);
///  - 2411: every mesh node, record 1 (4I10) id, 1, 1, 11; record 2 (1P3D25.16) x y z [m];
///  - one 55 per mode: ID line 1 "carbody modes of <model file>", 2 the normalisation, 3 "NONE",
///    4 the mode label text (post/mode_labels.hpp), 5 "Mode N, frequency F Hz"; record 6
///    (6I10) = 1 structural, 2 normal mode, 3 six-DOF vector, 8 displacement, 2 real, 6 values;
///    record 7 (8I10) = 2, 4, load case 1, mode number; record 8 (6E13.5) = frequency [Hz], modal
///    mass (1: mass-normalised), viscous and hysteretic damping (0); then per node record 9 (I10)
///    the node id and record 10 (6E13.5) UX UY UZ [m] RX RY RZ [rad] of the mass-normalised mode.
///    Single precision (6 significant digits): the format of the specification, read by every
///    UFF reader. Lines are the specification's fixed columns, separated by "    -1" lines.
///
/// Reader: datasets 15, 2411, 164 and 55 with analysis type 2 (normal mode), real data (data type
/// 2 single precision in 13-column fields, or 4 double precision separated by blanks, D or E
/// exponents), data characteristic 2 (X Y Z) or 3 (X Y Z RX RY RZ); every other dataset is
/// skipped. Coordinates and translations are converted to SI with dataset 164's length factor
/// (SI = file value / factor). Nodes without coordinates (no 15/2411 in the file) are read with NaN
/// coordinates and matched by id. Labels are ID line 4 ("" when it is NONE). Limitations: nodal
/// displacement coordinate systems of 2411 other than the global one are not applied (an error);
/// a node missing from a dataset 55 has zero values there (note 9 of the specification), so UFF
/// cannot mark an unmeasured direction: use the CSV test-data format (io/test_modes_csv.hpp) for
/// single-axis sensors. Errors name the file and line (InputError).
#include <carbody/core/modal_outcome.hpp>
#include <carbody/core/mode_shape_set.hpp>
#include <carbody/model/model.hpp>
#include <string>
#include <vector>

namespace carbody {

struct UffHeader {
  std::string model_file;     ///< for ID line 1
  std::string normalisation;  ///< for ID line 2
};

/// Writes `shapes` (every point must have the three translation channels; the three rotations,
/// when present at every point, make it a six-DOF dataset) as 164 + 2411 + one 55 per mode,
/// atomically (core/atomic_file.hpp).
void write_uff(const std::string& path, const ModeShapeSet& shapes, const UffHeader& header);

/// The FE mode shapes `nodal_modes` (6·n_nodes × n_modes, node-major as SolveOutcome::nodal_modes,
/// frequencies `frequency_hz`) as a set with six channels per node of `mesh`, UX UY UZ RX RY RZ
/// in global axes; damping 0, `labels` padded with "" to one per mode. Throws InputError when the
/// sizes disagree.
ModeShapeSet nodal_mode_shapes(const Mesh& mesh, const Eigen::MatrixXd& nodal_modes,
                               const std::vector<double>& frequency_hz,
                               const std::vector<std::string>& labels);

/// DIR/modes.unv of `carbody solve`: the mass-normalised modes of `outcome` at every node of
/// `model.mesh` (nodal_mode_shapes of outcome.nodal_modes), labels from outcome.labels.
void write_uff_modes(const std::string& path, const Model& model, const SolveOutcome& outcome);

/// Reads datasets 15/2411/164/55 as described above. Throws InputError naming file and line.
ModeShapeSet read_uff(const std::string& path);

}  // namespace carbody
