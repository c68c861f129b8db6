#pragma once
/// ParaView output of a modal solve: every mode in one VTK XML unstructured grid, and an
/// animation series that ParaView plays with Warp By Vector without any setup.
///
/// Files (all written atomically: VTK writes `name.tmp.<pid>`, which is then renamed):
///  - `DIR/modes.vtu`: the model and all modes. VTK's vtkXMLUnstructuredGridWriter, appended
///    binary, zlib-compressed (level 1), Int32 connectivity, UInt64 block headers.
///  - `DIR/modes_anim/mode_MMM_step_KK.vtu` and `DIR/modes.pvd`: for the first
///    VtkOutputOptions::max_animated_modes modes (default 20; later modes are in modes.vtu only),
///    N = phase_steps (default 16) phase steps of one period. Step k of mode m (1-based) carries
///    one point array `displacement` = amplitude · sin(2πk/N) · (normalised translation of mode m),
///    set as the active vectors, and is listed in modes.pvd with
///        timestep = m + k/N,
///    so the integer part of ParaView's time is the mode number. Steps with the same sin(2πk/N)
///    (k and N/2 − k, the zero crossings) share one file: for N = 16 each mode writes 9 files.
///    Field data of a step file: mode_number, frequency_hz, phase_factor = sin(2πk/N). The step
///    files are LZ4-compressed (5× faster to write than zlib, ~1.7× larger; src/io/vtk_writer.cpp).
///    Stale step files (same naming pattern) of an earlier run are removed; modes.pvd is written
///    last, so it never lists a missing file.
///  - `DIR/open_in_paraview.py` with modes.pvd (io/paraview_script.hpp): opens the animation
///    warped, coloured, camera isometric from the side; removed when no modes are animated.
///
/// Cells of modes.vtu, in this order:
///  1. every Mesh cell, index for index (so quality arrays and Mesh::cells() line up): Quad4 →
///     VTK_QUAD, Tri3 → VTK_TRIANGLE, Line2 → VTK_LINE, Point1 → VTK_VERTEX;
///  2. one VTK_VERTEX per point mass, at its node (the centre-of-mass offset is not drawn);
///  3. one VTK_LINE per spring between its nodes, a VTK_VERTEX at node_a for a grounded spring;
///  4. for each rigid link (RBE2 and RBE3), one VTK_LINE from `master` to each of its `nodes`.
///
/// Point data (node_id, then per mode, in mode order):
///  - `mode_007_12.14Hz` (3 components): the translations UX UY UZ [-] of mode 7 at 12.14 Hz;
///  - `mode_007_12.14Hz_rotation` (3 components): RX RY RZ, scaled by the same factor.
///  Normalisation: displayed = scale_factors[i] · (mass-normalised φ_i expanded to the nodes,
///  DofMap::expand), with |scale| = 1 / max over nodes of |(UX, UY, UZ)|, so the largest
///  translation magnitude is 1; the sign makes the largest component positive. A mode without
///  translation (max |u| < 1e-6 · max |θ| · model diagonal) is scaled to max |θ| = 1 instead
///  (scale_basis 1). Dependent DOFs (RBE2/RBE3) carry the constrained motion; fixed and inactive
///  DOFs are 0.
///
/// Cell data: element_kind (VtkElementKind, legend in field data element_kind_legend), group_id
/// (index into Mesh::groups(): the group of the cell's shell/beam section, else the first group
/// holding the cell, −1 for none; names in group_names), section_id (shells 0…S−1 in Model::shells
/// order, then beams S…S+B−1; −1 for none; names in section_names), thickness [m] (NaN except
/// shells), element_id (external mesh id, −1 for masses/springs/links), entity_index (mesh cell
/// index, or the index in Model::point_masses / springs / rigid_links; names in point_mass_names,
/// spring_names, rigid_link_names) and, with a quality report, every ShellMetric array named by
/// its key (NaN where not applicable, as in QualityReport; a metric that applies to no cell
/// at all, e.g. a triangle metric on a quad-only mesh, is not written) plus quality_status (0 pass,
/// 1 warn, 2 fail, −1 not a mesh cell).
///
/// Field data: mode_number, frequencies_hz, omega2 [rad²/s²], generalized_mass (when the
/// participation table has one per mode), effective_mass (6 components x y z rx ry rz, when
/// present), scale_factors, scale_basis (0 translation, 1 rotation), mode_array_names,
/// normalization (a sentence), solve_status, model_file, the legends above, and the shape labels
/// (mode_labels, mode_label_fractions, mode_secondary_labels, mode_secondary_label_fractions,
/// mode_shape_fractions; post/mode_labels.hpp).
///
/// Precision: mode and displacement arrays are Float32 unless double_precision (7 significant
/// digits are plenty for display and halve the size); modes.vtu points are Float64, step-file
/// points Float32.
#include <carbody/io/modal_output.hpp>
#include <carbody/model/model.hpp>
#include <carbody/quality/quality_report.hpp>
#include <string>

namespace carbody {

/// Kinds of cells in modes.vtu (cell data `element_kind`).
enum class VtkElementKind : int {
  MeshOnly = 0,  ///< mesh cell without a shell/beam section (e.g. a Gmsh physical point or edge)
  Shell = 1,
  Beam = 2,
  PointMass = 3,
  Spring = 4,
  Rbe2 = 5,
  Rbe3 = 6,
};
inline constexpr int kNumVtkElementKinds = 7;

/// "mesh_only", "shell", "beam", "point_mass", "spring", "rbe2", "rbe3".
const char* element_kind_name(VtkElementKind kind);

struct VtkOutputOptions {
  int max_animated_modes = 20;       ///< modes with animation files (the first ones); 0: no .pvd
  int phase_steps = 16;              ///< N phase steps per period, ≥ 2
  double animation_amplitude = 1.0;  ///< peak |displacement| in the step files [m]
  bool double_precision = false;     ///< Float64 instead of Float32 mode/displacement arrays
};

/// Name of the translation point array of mode `mode` (0-based) of `n_modes`: "mode_007_12.14Hz"
/// (the number is 1-based, zero-padded to max(3, digits of n_modes); frequency with 2 decimals).
/// The rotation array appends "_rotation".
std::string mode_array_name(int mode, double frequency_hz, int n_modes);

/// Writes modes.vtu, modes_anim/ and modes.pvd into `out_dir` (created if missing), as described
/// above. `quality` may be null (no quality arrays); when given it must describe model.mesh.
/// The shapes are outcome.nodal_modes (one column per eigenvalue). Throws InputError for
/// inconsistent inputs and NumericalError when a file cannot be written.
void write_mode_files(const std::string& out_dir, const Model& model, const SolveOutcome& outcome,
                      const quality::QualityReport* quality, const VtkOutputOptions& options = {});

}  // namespace carbody
