#pragma once
/// Parametric car body of an ICF coach (the seed paper's vehicle, docs/reference/SEED.md)
/// built on the Gmsh SDK: it writes a Gmsh mesh (shells + beams + equipment mount points) and the
/// model files of the free-free and the suspended body (docs/model-format.md). SI units (m, kg, N,
/// Pa, Hz).
///
/// Axes: x longitudinal, 0 at the body centre, +x towards end 2 ("front"); y lateral, +y left;
/// z up, 0 at the floor plane (top of the underframe). Bogie pivots at x = ±pivot_x.
///
/// Geometry (built with the geo kernel from 4-sided patches, so every beam lies on a patch edge and
/// shares its nodes with the shells):
///  - floor z = 0, |y| ≤ W/2; side walls y = ±W/2, 0 ≤ z ≤ z_c (cantrail); roof: circular arc
///    through (±W/2, z_c) and the crown (0, H); end walls x = ±L/2 under the roof arc.
///  - the patch grid is the product of the x-stations (body ends, ring frames, cross bearers,
///    window and door edges, equipment mounts) with the y-stations of the floor and the
///    z-stations of the walls; window and door openings are patches left out.
///  - patches are transfinite quads (all of them except the end-wall gables under the roof arc,
///    which are meshed by Frontal-Delaunay (Mesh.Algorithm 6) and recombined into quads).
///  - every curve has ceil(length / h) elements: one element size h for the whole body.
/// Beam groups are curves selected by position (sole bars at the floor edges, pillars at the ring
/// frames, ...), see beam_group_names(). Section convention: Iy bends out of the plane of the
/// panel a member stiffens (vertically for underframe members), Iz bends in that plane; beams lie
/// on the shell mid-surface (no offset).
///
/// Equipment item k (point mass at its centre of gravity, inertia of a uniform box unless given)
/// hangs on 4 zero-length mounts: leg node (RBE2 slave of the mass node, group Ek_leg_i) and frame
/// node (group Ek_frame_i) coincide at the mount point; the mount spring joins them; the frame node
/// is the reference of an RBE3 over the floor/underframe nodes of the mount's pad footprint
/// |x − x_m|, |y − y_m| ≤ max(pad_half_width, 1.01 h) (groups Ek_pads_i, union Ek_pads; at least 3
/// nodes spread in x and y, else InputError). Mount x not on a cross member adds an
/// equipment_bearers line there. Per-mount stiffness from the suspension frequency f:
///   k_z = m (2π f)² / 4,  k_y = lateral_ratio · k_z,  k_x = longitudinal_ratio · k_z,
/// so the item's bounce on a rigid body is at f (its bounce is uncoupled from its rotations when
/// the mounts are symmetric about the centre of gravity).
///
/// Mass: each shell region has a membrane thickness t_m, an optional bending thickness t_b (an
/// equivalent isotropic plate: t = √(t_b³/t_m), E_eq = E t_m / t, so E_eq t = E t_m and
/// E_eq t³ = E t_b³) and a nonstructural mass m_ns per area, smeared as an equivalent density
/// ρ_eq = (ρ t_m + m_ns)/t. Total mass of the model:
///   m = Σ_regions A_r (ρ t_m,r + m_ns,r) + Σ_beams ℓ_g (ρ A_g + m_ns,g) + Σ_items m_k.
/// Limitations: isotropic equivalent sheets (the corrugated trough floor is orthotropic), no beam
/// eccentricity, no tumblehome, straight side walls; the body is symmetric except the equipment.
/// Scaling: nodes ∝ 1/h²; h = 0.2 m (default) 8.5k nodes, h = 0.02 m 614k nodes in 12 s and
/// 0.29 GB (meshes/icf_coach/README.md).
/// Gmsh keeps global state: generate_coach() runs in one GmshSession (io/gmsh_session.hpp), which
/// serialises it against every other use of Gmsh in the process.
#include <array>
#include <carbody/core/types.hpp>
#include <carbody/model/section.hpp>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace carbody {

/// One shell region of the body (floor, side walls, roof, end walls).
struct CoachShellRegion {
  double thickness = 0.0;           ///< membrane-equivalent steel thickness t_m [m]
  double bending_thickness = 0.0;   ///< steel-equivalent bending thickness t_b [m]; 0: t_b = t_m
  double nonstructural_mass = 0.0;  ///< smeared mass per area m_ns [kg/m²]
};

/// Section of one beam group (beam3d.hpp conventions; orientation chosen by the generator).
struct CoachBeamSection {
  double area = 0.0;                ///< A [m²]
  double Iy = 0.0;                  ///< out-of-plane (underframe: vertical) bending [m⁴]
  double Iz = 0.0;                  ///< in-plane bending [m⁴]
  double J = 0.0;                   ///< torsion constant [m⁴]
  double nonstructural_mass = 0.0;  ///< [kg/m]
};

/// An underframe equipment item on 4 elastic mounts.
struct CoachEquipment {
  std::string name;  ///< E1..E7 (also the prefix of its groups)
  std::string description;
  double mass = 0.0;                      ///< [kg]
  Vec3 center_of_gravity = Vec3::Zero();  ///< [m]
  Vec3 box_size = Vec3::Zero();           ///< lx, ly, lz of the uniform box giving the inertia [m]
  std::optional<Vec6>
      inertia;  ///< Ixx Iyy Izz Ixy Iyz Ixz about the CG (overrides the box) [kg·m²]
  std::array<double, 2> mount_x{{0.0, 0.0}};  ///< x of the two mount rows [m]
  std::array<double, 2> mount_y{{0.0, 0.0}};  ///< y of the two mount columns [m]
  double mount_z = -0.1;                      ///< height of the mount points (rubber elements) [m]
  double suspension_frequency_hz = 0.0;       ///< vertical bounce frequency on a rigid body [Hz]
  std::optional<Vec3> mount_stiffness;  ///< kx ky kz per mount [N/m] (overrides the frequency)
  double lateral_ratio = 0.7;           ///< k_y / k_z
  double longitudinal_ratio = 0.7;      ///< k_x / k_z

  /// k_x, k_y, k_z of ONE mount [N/m] (from mount_stiffness or from the frequency, see header).
  Vec3 stiffness_per_mount() const;
  /// Inertia tensor about the CG [kg·m²] (given, or the uniform box m (l_j² + l_k²)/12).
  Mat3 inertia_tensor() const;
  /// The four mount points, order (x0,y0), (x0,y1), (x1,y0), (x1,y1).
  std::array<Vec3, 4> mount_points() const;
};

/// Secondary suspension of coach_suspended.yaml: one spring to ground per side and bogie, at the
/// body-bolster nodes x = ±pivot_x, y = ±lateral_half_spacing (the spring nests / side bearers).
struct CoachSecondarySuspension {
  double lateral_half_spacing = 1.0;  ///< [m]
  double k_vertical = 0.0;            ///< per spring [N/m]
  double k_lateral = 0.0;             ///< per spring [N/m]
  double k_longitudinal = 0.0;        ///< per spring [N/m]
};

struct CoachParameters {
  std::string title;
  std::string source;  ///< the parameter file (for messages and the model-file header)

  // Mesh
  double element_size = 0.20;    ///< h [m] (the default model's)
  double pad_half_width = 0.15;  ///< half width of a mount's pad footprint; at least 1.01 h [m]
  double msh_version = 4.1;      ///< 4.1 or 2.2

  // Body
  double length = 21.337;         ///< L over the end walls [m]
  double width = 3.245;           ///< W over the side walls [m]
  double cantrail_height = 2.30;  ///< z_c: floor to the side-wall / roof junction [m]
  double roof_height = 2.95;      ///< H: floor to the roof crown [m]
  double pivot_x = 7.315;         ///< bogie pivots at ±pivot_x [m]

  // Side walls (symmetric about x = 0 and y = 0)
  int window_count = 10;
  double window_pitch = 1.463;  ///< centre distance; windows centred on x = 0 [m]
  double window_width = 1.10;
  double window_sill = 0.80;            ///< z of the window bottom [m]
  double window_top = 1.55;             ///< z of the window top [m]
  std::vector<double> extra_windows_x;  ///< |x| of further windows (lavatories), mirrored [m]
  double extra_window_width = 0.60;
  double door_end_distance = 0.45;  ///< end wall to the outer edge of the entrance door [m]
  double door_width = 0.80;
  double door_height = 1.95;

  // End walls
  double end_door_width = 0.80;  ///< gangway door, centred on y = 0 [m]
  double end_door_height = 1.95;
  std::vector<double> end_posts_y;  ///< |y| of end-wall posts besides the door edges, mirrored [m]

  // Frames and underframe
  bool frames_at_window_piers =
      true;  ///< ring frame (pillar + carline + cross bearer) at each pier
  std::vector<double> extra_frames_x;  ///< |x| of further ring frames, mirrored [m]
  bool cross_bearers_at_window_centres = true;
  std::vector<double> extra_cross_bearers_x;  ///< |x|, mirrored [m]
  std::vector<double> floor_lines_y;  ///< |y| of longitudinal floor mesh lines, mirrored [m]

  // Materials and sections
  IsotropicMaterial steel{2.1e11, 0.3, 7850.0};
  std::map<std::string, CoachShellRegion> shells;  ///< floor, side_walls, roof, end_walls
  std::map<std::string, CoachBeamSection> beams;   ///< by beam group name (beam_group_names())

  std::vector<CoachEquipment> equipment;
  CoachSecondarySuspension secondary;

  // Analysis block of the written model files
  double fmax_hz = 25.0;
  int max_modes = 300;
};

/// The beam groups the generator knows, in output order.
const std::vector<std::string>& beam_group_names();

/// Reads a parameter file (meshes/icf_coach/coach_params.yaml documents every key). Unknown keys
/// and missing required keys are InputErrors naming the file and line; then validates.
CoachParameters read_coach_parameters(const std::string& path);

/// Checks ranges and geometric consistency (openings inside the walls, equipment mounts under the
/// floor, stations not closer than 0.02 m); throws one InputError listing every problem.
void validate_coach_parameters(const CoachParameters& parameters);

/// Roof arc of the cross-section: centre z and radius R of the circle through (±W/2, z_c) and
/// (0, H), and its length (W/2)² + (R − (H − z_c))² = R²  ⇒  R = ((W/2)² + s²) / (2s), s = H − z_c.
struct RoofArc {
  double center_z = 0.0;
  double radius = 0.0;
  double half_angle = 0.0;  ///< [rad]
  double length() const { return 2.0 * radius * half_angle; }
};
RoofArc roof_arc(const CoachParameters& parameters);

struct CoachGeneratorOptions {
  std::string out_dir = ".";  ///< writes out_dir/coach.msh, coach.yaml, coach_suspended.yaml
  std::optional<double> element_size;  ///< overrides parameters.element_size [m]
  bool binary = false;                 ///< binary .msh (large meshes)
  std::string parameters_reference;    ///< how the model-file header names the parameter file
};

/// What the generator produced, measured on the mesh.
struct CoachMeshSummary {
  double element_size = 0.0;
  long n_nodes = 0;  ///< all nodes, including the equipment mount nodes (not the CG nodes)
  long n_quads = 0;
  long n_triangles = 0;
  long n_beam_elements = 0;
  std::map<std::string, double> shell_area;   ///< by shell group [m²]
  std::map<std::string, double> beam_length;  ///< by beam group [m]
  double shell_mass = 0.0;                    ///< Σ A (ρ t_m)                [kg]
  double shell_nonstructural_mass = 0.0;      ///< Σ A m_ns          [kg]
  double beam_mass = 0.0;                     ///< Σ ℓ ρ A                     [kg]
  double beam_nonstructural_mass = 0.0;       ///< Σ ℓ m_ns          [kg]
  double equipment_mass = 0.0;                ///< Σ m_k                       [kg]
  double total_mass() const {
    return shell_mass + shell_nonstructural_mass + beam_mass + beam_nonstructural_mass +
           equipment_mass;
  }
  std::map<std::string, int> pads_per_mount;  ///< "E3_pads_1" → node count
  std::string mesh_path, model_path, suspended_model_path;
  double seconds = 0.0;  ///< wall time of the generation
};

/// Builds, meshes and writes the coach (see header). Throws InputError for bad parameters or an
/// unwritable directory, NumericalError if Gmsh fails.
CoachMeshSummary generate_coach(const CoachParameters& parameters,
                                const CoachGeneratorOptions& options);

/// Two-line report of a generation (counts, mass budget, files) for the CLI.
void print_coach_summary(std::ostream& out, const CoachMeshSummary& summary);

}  // namespace carbody
