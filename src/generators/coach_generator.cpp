#include <gmsh.h>

#include <algorithm>
#include <carbody/core/atomic_file.hpp>
#include <carbody/core/error.hpp>
#include <carbody/core/file_system.hpp>
#include <carbody/core/yaml_reader.hpp>
#include <carbody/generators/coach_generator.hpp>
#include <carbody/io/gmsh_session.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <set>
#include <sstream>
#include <tuple>
#include <unordered_map>

namespace carbody {

namespace {

constexpr double kStationTolerance = 1e-6;   // stations closer than this are one station [m]
constexpr double kMinStationSpacing = 0.02;  // distinct stations closer than this make slivers [m]

const char* const kShellRegions[] = {"floor", "side_walls", "roof", "end_walls"};

// ------------------------------------------------------------------------------------------------
// Parameter file
// ------------------------------------------------------------------------------------------------

using ParameterReader = YamlReader;

void read_shell_regions(const ParameterReader& reader, const YAML::Node& node,
                        CoachParameters& params) {
  reader.check_keys(node, "shells",
                    {kShellRegions[0], kShellRegions[1], kShellRegions[2], kShellRegions[3]});
  for (const char* name : kShellRegions) {
    const std::string what = std::string("shells.") + name;
    const YAML::Node entry = reader.required(node, name, "shells");
    reader.check_keys(entry, what, {"thickness", "bending_thickness", "nonstructural_mass"});
    CoachShellRegion region;
    region.thickness = reader.required_number(entry, "thickness", what);
    region.bending_thickness = reader.number(entry, "bending_thickness", what, 0.0);
    region.nonstructural_mass = reader.number(entry, "nonstructural_mass", what, 0.0);
    params.shells[name] = region;
  }
}

void read_beam_sections(const ParameterReader& reader, const YAML::Node& node,
                        CoachParameters& params) {
  const auto& known = beam_group_names();
  reader.check_keys(node, "beams", std::set<std::string>(known.begin(), known.end()));
  for (const auto& entry : node) {
    const std::string name = entry.first.as<std::string>();
    const std::string what = "beams." + name;
    reader.check_keys(entry.second, what, {"area", "Iy", "Iz", "J", "nonstructural_mass"});
    CoachBeamSection section;
    section.area = reader.required_number(entry.second, "area", what);
    section.Iy = reader.required_number(entry.second, "Iy", what);
    section.Iz = reader.required_number(entry.second, "Iz", what);
    section.J = reader.required_number(entry.second, "J", what);
    section.nonstructural_mass = reader.number(entry.second, "nonstructural_mass", what, 0.0);
    params.beams[name] = section;
  }
}

void read_equipment(const ParameterReader& reader, const YAML::Node& list,
                    CoachParameters& params) {
  CARBODY_REQUIRE(list.IsSequence(), reader.where(list) << ": equipment must be a list of items");
  for (const auto& entry : list) {
    const std::string what = "equipment item at " + reader.where(entry);
    reader.check_keys(
        entry, what,
        {"name", "description", "mass", "cg", "box", "inertia", "mount_x", "mount_y", "mount_z",
         "suspension_frequency_hz", "mount_stiffness", "lateral_ratio", "longitudinal_ratio"});
    CoachEquipment item;
    item.name = reader.text(reader.required(entry, "name", what), what + ".name");
    if (entry["description"])
      item.description = reader.text(entry["description"], what + ".description");
    item.mass = reader.required_number(entry, "mass", what);
    item.center_of_gravity = reader.vector<3>(reader.required(entry, "cg", what), what + ".cg");
    if (entry["box"]) item.box_size = reader.vector<3>(entry["box"], what + ".box");
    if (entry["inertia"])
      item.inertia =
          reader.vector<6>(entry["inertia"], what + ".inertia (Ixx Iyy Izz Ixy Iyz Ixz)");
    const Eigen::Vector2d mx =
        reader.vector<2>(reader.required(entry, "mount_x", what), what + ".mount_x");
    const Eigen::Vector2d my =
        reader.vector<2>(reader.required(entry, "mount_y", what), what + ".mount_y");
    item.mount_x = {mx(0), mx(1)};
    item.mount_y = {my(0), my(1)};
    item.mount_z = reader.number(entry, "mount_z", what, item.mount_z);
    item.suspension_frequency_hz = reader.number(entry, "suspension_frequency_hz", what, 0.0);
    if (entry["mount_stiffness"])
      item.mount_stiffness = reader.vector<3>(entry["mount_stiffness"], what + ".mount_stiffness");
    item.lateral_ratio = reader.number(entry, "lateral_ratio", what, item.lateral_ratio);
    item.longitudinal_ratio =
        reader.number(entry, "longitudinal_ratio", what, item.longitudinal_ratio);
    params.equipment.push_back(item);
  }
}

// ------------------------------------------------------------------------------------------------
// Stations: the coordinates of the patch grid, and the member positions
// ------------------------------------------------------------------------------------------------

bool near(double a, double b) { return std::abs(a - b) < kStationTolerance; }

bool contains(const std::vector<double>& list, double value) {
  return std::any_of(list.begin(), list.end(), [&](double v) { return near(v, value); });
}

/// ±v for each v (0 once).
std::vector<double> mirrored(const std::vector<double>& magnitudes) {
  std::vector<double> values;
  for (double v : magnitudes) {
    values.push_back(std::abs(v));
    if (std::abs(v) > kStationTolerance) values.push_back(-std::abs(v));
  }
  return values;
}

/// Sorted, values within kStationTolerance merged.
std::vector<double> sorted_unique(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  std::vector<double> out;
  for (double v : values) {
    if (out.empty() || !near(out.back(), v)) out.push_back(v);
  }
  return out;
}

struct Opening {
  double x0, x1, z0, z1;
  bool contains(double x, double z) const { return x > x0 && x < x1 && z > z0 && z < z1; }
};

struct Stations {
  std::vector<double> x, y,
      z;  ///< patch grid: x everywhere, y on the floor and end walls, z on the walls
  std::vector<double> frames_x, bearers_x, bolsters_x, heads_x, equipment_bearers_x;
  std::vector<double> door_edges_x, window_edges_x, end_posts_y;
  std::vector<Opening> side_openings;            ///< windows and doors (both side walls)
  std::vector<std::pair<double, double>> doors;  ///< x ranges of the side doors
  std::vector<Opening> windows;
};

/// Spacing problems of a sorted station list, appended to `problems`.
void check_spacing(const std::vector<double>& stations, const char* axis,
                   std::vector<std::string>& problems) {
  for (std::size_t i = 1; i < stations.size(); ++i) {
    if (stations[i] - stations[i - 1] < kMinStationSpacing) {
      std::ostringstream text;
      text << axis << "-stations " << stations[i - 1] << " and " << stations[i]
           << " m are closer than " << kMinStationSpacing
           << " m (they would make sliver elements): move a window, door, frame, "
           << "cross bearer or equipment mount";
      problems.push_back(text.str());
    }
  }
}

Stations build_stations(const CoachParameters& params, std::vector<std::string>& problems) {
  Stations stations;
  const double half_length = 0.5 * params.length, half_width = 0.5 * params.width;
  // Windows centred on x = 0 at the pitch, plus the extra (lavatory) windows.
  std::vector<double> window_centres;
  for (int k = 0; k < params.window_count; ++k)
    window_centres.push_back((k - 0.5 * (params.window_count - 1)) * params.window_pitch);
  for (double c : window_centres)
    stations.windows.push_back({c - 0.5 * params.window_width, c + 0.5 * params.window_width,
                                params.window_sill, params.window_top});
  for (double c : mirrored(params.extra_windows_x)) {
    stations.windows.push_back({c - 0.5 * params.extra_window_width,
                                c + 0.5 * params.extra_window_width, params.window_sill,
                                params.window_top});
  }
  for (const auto& window : stations.windows) {
    stations.side_openings.push_back(window);
    stations.window_edges_x.push_back(window.x0);
    stations.window_edges_x.push_back(window.x1);
  }
  for (double sign : {-1.0, 1.0}) {
    const double outer = sign * (half_length - params.door_end_distance);
    const double inner = sign * (half_length - params.door_end_distance - params.door_width);
    const double x0 = std::min(outer, inner), x1 = std::max(outer, inner);
    stations.doors.emplace_back(x0, x1);
    stations.side_openings.push_back({x0, x1, 0.0, params.door_height});
    stations.door_edges_x.push_back(x0);
    stations.door_edges_x.push_back(x1);
  }
  // Ring frames: at the piers between and beside the windows, plus the extra ones.
  if (params.frames_at_window_piers && params.window_count > 0) {
    for (int k = 0; k <= params.window_count; ++k)
      stations.frames_x.push_back((k - 0.5 * params.window_count) * params.window_pitch);
  }
  for (double x : mirrored(params.extra_frames_x)) stations.frames_x.push_back(x);
  if (params.cross_bearers_at_window_centres) stations.bearers_x = window_centres;
  for (double x : mirrored(params.extra_cross_bearers_x)) stations.bearers_x.push_back(x);
  stations.bolsters_x = {-params.pivot_x, params.pivot_x};
  stations.heads_x = {-half_length, half_length};
  stations.frames_x = sorted_unique(stations.frames_x);
  stations.bearers_x = sorted_unique(stations.bearers_x);
  // Equipment mounts hang from a cross member; where there is none, an equipment bearer is added.
  for (const auto& item : params.equipment) {
    for (double x : item.mount_x) {
      if (!contains(stations.frames_x, x) && !contains(stations.bearers_x, x) &&
          !contains(stations.bolsters_x, x) && !contains(stations.heads_x, x)) {
        stations.equipment_bearers_x.push_back(x);
      }
    }
  }
  stations.equipment_bearers_x = sorted_unique(stations.equipment_bearers_x);

  std::vector<double> x = {-half_length, half_length, -params.pivot_x, params.pivot_x};
  for (const auto* list : {&stations.frames_x, &stations.bearers_x, &stations.equipment_bearers_x,
                           &stations.window_edges_x, &stations.door_edges_x}) {
    x.insert(x.end(), list->begin(), list->end());
  }
  stations.x = sorted_unique(x);
  check_spacing(stations.x, "x", problems);

  stations.end_posts_y = mirrored(params.end_posts_y);
  std::vector<double> y = {-half_width,
                           0.0,
                           half_width,
                           -0.5 * params.end_door_width,
                           0.5 * params.end_door_width,
                           -params.secondary.lateral_half_spacing,
                           params.secondary.lateral_half_spacing};
  for (double v : mirrored(params.floor_lines_y)) y.push_back(v);
  y.insert(y.end(), stations.end_posts_y.begin(), stations.end_posts_y.end());
  stations.y = sorted_unique(y);
  check_spacing(stations.y, "y", problems);

  std::vector<double> z = {0.0, params.cantrail_height, params.door_height, params.end_door_height};
  if (!stations.windows.empty()) {
    z.push_back(params.window_sill);
    z.push_back(params.window_top);
  }
  stations.z = sorted_unique(z);
  check_spacing(stations.z, "z", problems);
  return stations;
}

// ------------------------------------------------------------------------------------------------
// Geometry: a registry of geo-kernel points and curves so that patches share their edges
// ------------------------------------------------------------------------------------------------

enum class CurveKind { Line, RoofArc };

struct CurveRecord {
  Vec3 a, b;  ///< start and end in the stored orientation
  CurveKind kind = CurveKind::Line;
  double length = 0.0;
};

struct Surface {
  int tag = 0;
  bool transfinite = true;
};

class CoachGeometry {
 public:
  CoachGeometry(double element_size, const RoofArc& arc, double half_width, double cantrail_height)
      : m_h(element_size), m_arc(arc), m_half_width(half_width), m_cantrail(cantrail_height) {}

  int point(const Vec3& x) {
    const std::array<long long, 3> key{
        {std::llround(x.x() * 1e6), std::llround(x.y() * 1e6), std::llround(x.z() * 1e6)}};
    const auto it = m_points.find(key);
    if (it != m_points.end()) return it->second;
    const int tag = gmsh::model::geo::addPoint(x.x(), x.y(), x.z(), m_h);
    m_points.emplace(key, tag);
    m_point_coordinates[tag] = x;
    return tag;
  }

  /// Existing point at x, or 0.
  int find_point(const Vec3& x) const {
    const std::array<long long, 3> key{
        {std::llround(x.x() * 1e6), std::llround(x.y() * 1e6), std::llround(x.z() * 1e6)}};
    const auto it = m_points.find(key);
    return it == m_points.end() ? 0 : it->second;
  }

  /// Straight line a → b (signed tag: negative when the stored curve runs b → a).
  int line(const Vec3& a, const Vec3& b) {
    return curve(a, b, CurveKind::Line,
                 [&](int pa, int pb) { return gmsh::model::geo::addLine(pa, pb); });
  }

  /// Roof arc at station x from y = −W/2 to +W/2 (or reversed with `reverse`).
  int roof_arc(double x, bool reverse) {
    const Vec3 a(x, -m_half_width, m_cantrail), b(x, m_half_width, m_cantrail);
    const int tag = curve(a, b, CurveKind::RoofArc, [&](int pa, int pb) {
      const int centre = gmsh::model::geo::addPoint(x, 0.0, m_arc.center_z, m_h);
      m_arc_centres.push_back(centre);
      return gmsh::model::geo::addCircleArc(pa, centre, pb);
    });
    return reverse ? -tag : tag;
  }

  /// Adds a surface bounded by the closed loop of signed curve tags.
  void surface(const std::vector<int>& loop, bool filling, bool transfinite,
               const std::string& group) {
    const int wire = gmsh::model::geo::addCurveLoop(loop);
    const int tag = filling ? gmsh::model::geo::addSurfaceFilling({wire})
                            : gmsh::model::geo::addPlaneSurface({wire});
    m_surfaces[group].push_back({tag, transfinite});
  }

  /// Planar quadrilateral patch through four corners (in loop order).
  void quad(const Vec3& c0, const Vec3& c1, const Vec3& c2, const Vec3& c3,
            const std::string& group) {
    surface({line(c0, c1), line(c1, c2), line(c2, c3), line(c3, c0)}, false, true, group);
  }

  /// Sets the transfinite constraints (after synchronize): ceil(length / h) elements per curve.
  void set_mesh_constraints() const {
    for (const auto& [tag, curve] : m_curves) {
      const double cells =
          std::round(curve.length / m_h * 1e9) / 1e9;  // equal edges ⇒ equal counts
      const int n = std::max(1, static_cast<int>(std::ceil(cells - 1e-9)));
      gmsh::model::mesh::setTransfiniteCurve(tag, n + 1);
    }
    for (const auto& [group, surfaces] : m_surfaces) {
      for (const auto& surface : surfaces) {
        if (surface.transfinite) gmsh::model::mesh::setTransfiniteSurface(surface.tag);
        gmsh::model::mesh::setRecombine(2, surface.tag);
      }
    }
  }

  const std::map<int, CurveRecord>& curves() const { return m_curves; }
  const std::map<std::string, std::vector<Surface>>& surfaces() const { return m_surfaces; }
  const std::vector<int>& arc_centres() const { return m_arc_centres; }

 private:
  template <class Create>
  int curve(const Vec3& a, const Vec3& b, CurveKind kind, Create create) {
    const int pa = point(a), pb = point(b);
    const auto key = std::make_tuple(std::min(pa, pb), std::max(pa, pb), static_cast<int>(kind));
    const auto it = m_curve_keys.find(key);
    if (it != m_curve_keys.end())
      return (m_curves.at(it->second).a - a).norm() < 1e-9 ? it->second : -it->second;
    const int tag = create(pa, pb);
    CurveRecord record;
    record.a = a;
    record.b = b;
    record.kind = kind;
    record.length = kind == CurveKind::Line ? (b - a).norm() : m_arc.length();
    m_curves.emplace(tag, record);
    m_curve_keys.emplace(key, tag);
    return tag;
  }

  double m_h;
  RoofArc m_arc;
  double m_half_width, m_cantrail;
  std::map<std::array<long long, 3>, int> m_points;
  std::map<int, Vec3> m_point_coordinates;
  std::map<std::tuple<int, int, int>, int> m_curve_keys;
  std::map<int, CurveRecord> m_curves;
  std::map<std::string, std::vector<Surface>> m_surfaces;
  std::vector<int> m_arc_centres;
};

/// Builds every shell patch of the body (see header): floor, side walls, roof, end walls. Every
/// loop runs counter-clockwise seen from outside, so all element normals point out of the body.
void build_patches(const CoachParameters& params, const Stations& stations,
                   CoachGeometry& geometry) {
  const double half_length = 0.5 * params.length, half_width = 0.5 * params.width,
               zc = params.cantrail_height;
  const std::size_t nx = stations.x.size(), ny = stations.y.size(), nz = stations.z.size();
  for (std::size_t i = 0; i + 1 < nx; ++i) {
    const double x0 = stations.x[i], x1 = stations.x[i + 1];
    for (std::size_t j = 0; j + 1 < ny; ++j) {
      const double y0 = stations.y[j], y1 = stations.y[j + 1];
      geometry.quad(Vec3(x0, y0, 0), Vec3(x0, y1, 0), Vec3(x1, y1, 0), Vec3(x1, y0, 0),
                    "floor");  // normal −z
    }
    for (double side : {1.0, -1.0}) {
      const double y = side * half_width;
      const std::string group = side > 0 ? "side_wall_left" : "side_wall_right";
      for (std::size_t k = 0; k + 1 < nz; ++k) {
        const double z0 = stations.z[k], z1 = stations.z[k + 1];
        const double xm = 0.5 * (x0 + x1), zm = 0.5 * (z0 + z1);
        const bool open = std::any_of(stations.side_openings.begin(), stations.side_openings.end(),
                                      [&](const Opening& o) { return o.contains(xm, zm); });
        if (open) continue;
        if (side > 0) {
          geometry.quad(Vec3(x0, y, z0), Vec3(x0, y, z1), Vec3(x1, y, z1), Vec3(x1, y, z0),
                        group);  // normal +y
        } else {
          geometry.quad(Vec3(x0, y, z0), Vec3(x1, y, z0), Vec3(x1, y, z1), Vec3(x0, y, z1),
                        group);  // normal −y
        }
      }
    }
    // Roof: a cylindrical patch between the arcs at x0 and x1 (transfinite filling = exact
    // cylinder).
    geometry.surface({geometry.line(Vec3(x0, -half_width, zc), Vec3(x1, -half_width, zc)),
                      geometry.roof_arc(x1, false),
                      geometry.line(Vec3(x1, half_width, zc), Vec3(x0, half_width, zc)),
                      geometry.roof_arc(x0, true)},
                     true, true, "roof");
  }
  for (double end : {-1.0, 1.0}) {
    const double x = end * half_length;
    const std::string group = end > 0 ? "end_wall_front" : "end_wall_rear";
    for (std::size_t j = 0; j + 1 < ny; ++j) {
      const double y0 = stations.y[j], y1 = stations.y[j + 1];
      for (std::size_t k = 0; k + 1 < nz; ++k) {
        const double z0 = stations.z[k], z1 = stations.z[k + 1];
        const double ym = 0.5 * (y0 + y1), zm = 0.5 * (z0 + z1);
        if (std::abs(ym) < 0.5 * params.end_door_width && zm < params.end_door_height)
          continue;  // gangway door
        if (end > 0) {
          geometry.quad(Vec3(x, y0, z0), Vec3(x, y1, z0), Vec3(x, y1, z1), Vec3(x, y0, z1),
                        group);  // normal +x
        } else {
          geometry.quad(Vec3(x, y0, z0), Vec3(x, y0, z1), Vec3(x, y1, z1), Vec3(x, y1, z0),
                        group);  // normal −x
        }
      }
    }
    // Gable under the roof arc: not 4-sided, meshed unstructured and recombined.
    std::vector<int> loop;
    if (end > 0) {
      for (std::size_t j = 0; j + 1 < ny; ++j)
        loop.push_back(geometry.line(Vec3(x, stations.y[j], zc), Vec3(x, stations.y[j + 1], zc)));
      loop.push_back(geometry.roof_arc(x, true));
    } else {
      loop.push_back(geometry.roof_arc(x, false));
      for (std::size_t j = ny - 1; j > 0; --j)
        loop.push_back(geometry.line(Vec3(x, stations.y[j], zc), Vec3(x, stations.y[j - 1], zc)));
    }
    geometry.surface(loop, false, false, group);
  }
}

// ------------------------------------------------------------------------------------------------
// Beam groups: curves selected by position
// ------------------------------------------------------------------------------------------------

struct BeamGroupInfo {
  const char* name;
  Vec3 orientation;  ///< Nastran v vector: Iy bends out of the panel plane (see header)
};

const std::vector<BeamGroupInfo>& beam_group_info() {
  static const std::vector<BeamGroupInfo> info = {
      {"sole_bars", Vec3(0, 1, 0)},        {"centre_sill", Vec3(0, 1, 0)},
      {"cross_bearers", Vec3(1, 0, 0)},    {"body_bolsters", Vec3(1, 0, 0)},
      {"headstocks", Vec3(1, 0, 0)},       {"equipment_bearers", Vec3(1, 0, 0)},
      {"pillars", Vec3(1, 0, 0)},          {"door_posts", Vec3(1, 0, 0)},
      {"window_frames", Vec3(1, 0, 0)},    {"corner_posts", Vec3(1, 0, 0)},
      {"waist_rails", Vec3(0, 0, 1)},      {"lintels", Vec3(0, 0, 1)},
      {"door_headers", Vec3(0, 0, 1)},     {"cantrails", Vec3(0, 0, 1)},
      {"carlines", Vec3(1, 0, 0)},         {"end_carlines", Vec3(1, 0, 0)},
      {"end_posts", Vec3(0, 1, 0)},        {"end_rails", Vec3(0, 0, 1)},
      {"end_door_headers", Vec3(0, 0, 1)},
  };
  return info;
}

/// The beam group of a curve, or "" for a plain mesh line.
std::string classify_curve(const CurveRecord& curve, const CoachParameters& params,
                           const Stations& stations) {
  const double half_length = 0.5 * params.length, half_width = 0.5 * params.width;
  const Vec3 mid = 0.5 * (curve.a + curve.b);
  if (curve.kind == CurveKind::RoofArc) {
    if (near(std::abs(mid.x()), half_length)) return "end_carlines";
    return contains(stations.frames_x, mid.x()) ? "carlines" : "";
  }
  const bool along_x = !near(curve.a.x(), curve.b.x()), along_y = !near(curve.a.y(), curve.b.y()),
             along_z = !near(curve.a.z(), curve.b.z());
  const bool on_floor = near(curve.a.z(), 0.0) && near(curve.b.z(), 0.0);
  const bool on_side = near(std::abs(curve.a.y()), half_width) &&
                       near(std::abs(curve.b.y()), half_width) && near(curve.a.y(), curve.b.y());
  const bool on_end = near(std::abs(curve.a.x()), half_length) && near(curve.a.x(), curve.b.x());
  if (on_floor && along_x) {
    if (near(std::abs(mid.y()), half_width)) return "sole_bars";
    return near(mid.y(), 0.0) ? "centre_sill" : "";
  }
  if (on_floor && along_y) {
    if (contains(stations.heads_x, mid.x())) return "headstocks";
    if (contains(stations.bolsters_x, mid.x())) return "body_bolsters";
    if (contains(stations.frames_x, mid.x()) || contains(stations.bearers_x, mid.x()))
      return "cross_bearers";
    return contains(stations.equipment_bearers_x, mid.x()) ? "equipment_bearers" : "";
  }
  if (on_side && along_z) {
    if (near(std::abs(mid.x()), half_length)) return "corner_posts";
    if (contains(stations.frames_x, mid.x())) return "pillars";
    if (contains(stations.door_edges_x, mid.x())) return "door_posts";
    const bool window_edge =
        std::any_of(stations.windows.begin(), stations.windows.end(), [&](const Opening& window) {
          return (near(mid.x(), window.x0) || near(mid.x(), window.x1)) && mid.z() > window.z0 &&
                 mid.z() < window.z1;
        });
    return window_edge ? "window_frames" : "";
  }
  if (on_side && along_x) {
    if (near(mid.z(), params.cantrail_height)) return "cantrails";
    if (!stations.windows.empty() && near(mid.z(), params.window_sill)) return "waist_rails";
    if (!stations.windows.empty() && near(mid.z(), params.window_top)) return "lintels";
    if (near(mid.z(), params.door_height)) {
      const bool over_door = std::any_of(
          stations.doors.begin(), stations.doors.end(),
          [&](const auto& door) { return mid.x() > door.first && mid.x() < door.second; });
      if (over_door) return "door_headers";
    }
    return "";
  }
  if (on_end && along_z) {
    if (near(std::abs(mid.y()), half_width)) return "corner_posts";
    if (near(std::abs(mid.y()), 0.5 * params.end_door_width) ||
        contains(stations.end_posts_y, mid.y()))
      return "end_posts";
    return "";
  }
  if (on_end && along_y && !on_floor) {
    if (near(mid.z(), params.cantrail_height)) return "end_rails";
    if (near(mid.z(), params.end_door_height) && std::abs(mid.y()) < 0.5 * params.end_door_width)
      return "end_door_headers";
  }
  return "";
}

// ------------------------------------------------------------------------------------------------
// Output helpers
// ------------------------------------------------------------------------------------------------

std::string num(double value) {
  if (std::abs(value) < 1e-300) return "0";
  std::ostringstream text;
  text << std::setprecision(10) << value;
  return text.str();
}

std::string vec(const Vec3& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}

/// Equivalent isotropic plate of a region (see header): thickness t, modulus E_eq, density ρ_eq.
struct EquivalentPlate {
  double thickness, E, rho;
};

EquivalentPlate equivalent_plate(const CoachShellRegion& region, const IsotropicMaterial& steel) {
  const double tm = region.thickness,
               tb = region.bending_thickness > 0.0 ? region.bending_thickness : region.thickness;
  const double t = std::sqrt(tb * tb * tb / tm);
  return {t, steel.E * tm / t, (steel.rho * tm + region.nonstructural_mass) / t};
}

const char* region_of_group(const std::string& group) {
  if (group == "floor") return "floor";
  if (group == "roof") return "roof";
  if (group.rfind("side_wall", 0) == 0) return "side_walls";
  return "end_walls";
}

struct MountGroups {
  std::array<std::string, 4> legs, frames, pads;
};

MountGroups mount_groups(const CoachEquipment& item) {
  MountGroups groups;
  for (int i = 0; i < 4; ++i) {
    groups.legs[i] = item.name + "_leg_" + std::to_string(i + 1);
    groups.frames[i] = item.name + "_frame_" + std::to_string(i + 1);
    groups.pads[i] = item.name + "_pads_" + std::to_string(i + 1);
  }
  return groups;
}

void write_model_file(const std::string& path, const CoachParameters& params,
                      const CoachGeneratorOptions& options, const CoachMeshSummary& summary,
                      const std::vector<std::string>& beam_groups, bool suspended) {
  std::ostringstream out;  // written atomically at the end (core/atomic_file.hpp)
  const std::string parameter_file =
      options.parameters_reference.empty() ? params.source : options.parameters_reference;
  out << "# Generated by `carbody mesh coach --size " << num(summary.element_size) << "` from "
      << parameter_file << ": edit the parameters and regenerate, not this file.\n"
      << "# " << params.title << "; "
      << (suspended ? "on the secondary suspension (springs to ground at the body bolsters)"
                    : "free-free")
      << ", equipment E1..E" << params.equipment.size() << " on their mounts. SI units.\n"
      << "# Axes: x longitudinal (0 at the body centre, +x towards the front end), y left, z up (0 "
         "at the floor).\n"
      << "# Mesh: " << summary.n_nodes << " nodes, " << summary.n_quads << " quads, "
      << summary.n_triangles << " triangles, " << summary.n_beam_elements
      << " beam elements (element size " << num(summary.element_size) << " m).\n"
      << "# Mass budget measured on the mesh [kg]: shell steel "
      << num(std::round(summary.shell_mass)) << ", shell nonstructural "
      << num(std::round(summary.shell_nonstructural_mass)) << ", beam steel "
      << num(std::round(summary.beam_mass)) << ", beam nonstructural "
      << num(std::round(summary.beam_nonstructural_mass)) << ", equipment "
      << num(std::round(summary.equipment_mass)) << "; total "
      << num(std::round(summary.total_mass())) << ".\n";
  out << "title: \"" << params.title << (suspended ? " (secondary suspension)" : " (free-free)")
      << "\"\n";
  out << "units: SI\n";
  out << "mesh: " << std::filesystem::path(summary.mesh_path).filename().string() << "\n";

  out << "materials:\n";
  out << "  steel: {E: " << num(params.steel.E) << ", nu: " << num(params.steel.nu)
      << ", rho: " << num(params.steel.rho) << "}\n";
  for (const char* region : kShellRegions) {
    const CoachShellRegion& shell = params.shells.at(region);
    const EquivalentPlate plate = equivalent_plate(shell, params.steel);
    out << "  # " << region << ": steel t_m = " << num(shell.thickness * 1e3) << " mm";
    if (shell.bending_thickness > 0.0)
      out << ", bending as t_b = " << num(shell.bending_thickness * 1e3) << " mm steel";
    out << ", nonstructural " << num(shell.nonstructural_mass)
        << " kg/m²: t = sqrt(t_b³/t_m), E = E_steel t_m/t, "
        << "rho = (rho_steel t_m + m_ns)/t\n";
    out << "  " << region << "_equivalent: {E: " << num(plate.E) << ", nu: " << num(params.steel.nu)
        << ", rho: " << num(plate.rho) << "}\n";
  }

  out << "shells:\n";
  for (const auto& [group, area] : summary.shell_area) {
    const char* region = region_of_group(group);
    const EquivalentPlate plate = equivalent_plate(params.shells.at(region), params.steel);
    out << "  - {group: " << group << ", material: " << region
        << "_equivalent, thickness: " << num(plate.thickness) << "}   # "
        << num(std::round(area * 100) / 100) << " m²\n";
  }

  out << "beams:   # Iy bends out of the plane of the panel the member stiffens (underframe: "
         "vertically)\n";
  for (const auto& info : beam_group_info()) {
    if (std::find(beam_groups.begin(), beam_groups.end(), info.name) == beam_groups.end()) continue;
    const CoachBeamSection& section = params.beams.at(info.name);
    out << "  - {group: " << info.name << ", material: steel, area: " << num(section.area)
        << ", Iy: " << num(section.Iy) << ", Iz: " << num(section.Iz) << ", J: " << num(section.J)
        << ", orientation: " << vec(info.orientation);
    if (section.nonstructural_mass > 0.0)
      out << ", nonstructural_mass: " << num(section.nonstructural_mass);
    out << "}   # " << num(std::round(summary.beam_length.at(info.name) * 100) / 100) << " m\n";
  }

  if (!params.equipment.empty()) {
    out << "point_masses:   # equipment at the centre of gravity; inertia of a uniform box unless "
           "given\n";
    for (const auto& item : params.equipment) {
      const Mat3 J = item.inertia_tensor();
      out << "  - {name: " << item.name << ", position: " << vec(item.center_of_gravity)
          << ", mass: " << num(item.mass) << ", inertia: [" << num(J(0, 0)) << ", " << num(J(1, 1))
          << ", " << num(J(2, 2)) << ", " << num(J(0, 1)) << ", " << num(J(1, 2)) << ", "
          << num(J(0, 2)) << "]}   # " << item.description << "\n";
    }
    out << "springs:   # 4 zero-length mounts per item: leg node (item side) to frame node "
           "(underframe side)\n";
    for (const auto& item : params.equipment) {
      const Vec3 k = item.stiffness_per_mount();
      const double f_bounce = std::sqrt(4.0 * k.z() / item.mass) / (2.0 * kPi);
      out << "  # " << item.name << ": k per mount [kx, ky, kz] = " << vec(k)
          << " N/m; bounce on a rigid body "
          << "sqrt(4 kz/m)/2pi = " << num(std::round(f_bounce * 1000) / 1000) << " Hz\n";
      const MountGroups groups = mount_groups(item);
      for (int i = 0; i < 4; ++i) {
        out << "  - {name: " << item.name << "_mount_" << i + 1
            << ", from: {group: " << groups.legs[i] << "}, to: {group: " << groups.frames[i]
            << "}, stiffness: [" << num(k.x()) << ", " << num(k.y()) << ", " << num(k.z())
            << ", 0, 0, 0]}\n";
      }
    }
    if (suspended) {
      const auto& suspension = params.secondary;
      out << "  # Secondary suspension: one spring nest per side and bogie at x = ±"
          << num(params.pivot_x) << ", y = ±" << num(suspension.lateral_half_spacing)
          << " (k_c of the paper's Eq. 2 per side; see coach_params.yaml)\n";
      for (const char* group : {"secondary_rear", "secondary_front"}) {
        out << "  - {name: " << group << ", from: {group: " << group
            << "}, to: ground, stiffness: [" << num(suspension.k_longitudinal) << ", "
            << num(suspension.k_lateral) << ", " << num(suspension.k_vertical) << ", 0, 0, 0]}\n";
      }
    }
    out << "rigid_links:   # item rigid over its legs (RBE2); each frame node follows its pad "
           "footprint (RBE3)\n";
    for (const auto& item : params.equipment) {
      const MountGroups groups = mount_groups(item);
      out << "  - {type: rbe2, name: " << item.name << "_legs, master: " << item.name
          << ", slaves: {group: " << item.name << "_legs}}\n";
      for (int i = 0; i < 4; ++i) {
        out << "  - {type: rbe3, name: " << groups.pads[i]
            << ", reference: {group: " << groups.frames[i] << "}, group: " << groups.pads[i]
            << "}   # " << summary.pads_per_mount.at(groups.pads[i]) << " pads\n";
      }
    }
  } else if (suspended) {
    const auto& suspension = params.secondary;
    out << "springs:\n";
    for (const char* group : {"secondary_rear", "secondary_front"}) {
      out << "  - {name: " << group << ", from: {group: " << group << "}, to: ground, stiffness: ["
          << num(suspension.k_longitudinal) << ", " << num(suspension.k_lateral) << ", "
          << num(suspension.k_vertical) << ", 0, 0, 0]}\n";
    }
  }
  out << "analysis:\n  fmax: " << num(params.fmax_hz) << "\n  max_modes: " << params.max_modes
      << "\n";
  write_file_atomically(path, [&out](std::ostream& file) { file << out.str(); });
}

std::string gmsh_error() {
  std::string message;
  try {
    gmsh::logger::getLastError(message);
  } catch (...) {
  }
  return message.empty() ? "no message" : message;
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// Public functions
// ------------------------------------------------------------------------------------------------

const std::vector<std::string>& beam_group_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list;
    for (const auto& info : beam_group_info()) list.emplace_back(info.name);
    return list;
  }();
  return names;
}

Vec3 CoachEquipment::stiffness_per_mount() const {
  if (mount_stiffness) return *mount_stiffness;
  const double omega = 2.0 * kPi * suspension_frequency_hz;
  const double kz = mass * omega * omega / 4.0;
  return Vec3(longitudinal_ratio * kz, lateral_ratio * kz, kz);
}

Mat3 CoachEquipment::inertia_tensor() const {
  Mat3 J = Mat3::Zero();
  if (inertia) {
    const Vec6& components = *inertia;
    J << components(0), components(3), components(5), components(3), components(1), components(4),
        components(5), components(4), components(2);
    return J;
  }
  const Vec3 l2 = box_size.cwiseProduct(box_size);
  J.diagonal() << mass * (l2.y() + l2.z()) / 12.0, mass * (l2.x() + l2.z()) / 12.0,
      mass * (l2.x() + l2.y()) / 12.0;
  return J;
}

std::array<Vec3, 4> CoachEquipment::mount_points() const {
  return {Vec3(mount_x[0], mount_y[0], mount_z), Vec3(mount_x[0], mount_y[1], mount_z),
          Vec3(mount_x[1], mount_y[0], mount_z), Vec3(mount_x[1], mount_y[1], mount_z)};
}

RoofArc roof_arc(const CoachParameters& params) {
  const double half = 0.5 * params.width, rise = params.roof_height - params.cantrail_height;
  RoofArc arc;
  arc.radius = (half * half + rise * rise) / (2.0 * rise);
  arc.center_z = params.roof_height - arc.radius;
  arc.half_angle = std::asin(half / arc.radius);
  if (arc.center_z > params.cantrail_height)
    arc.half_angle = kPi - arc.half_angle;  // more than a half circle
  return arc;
}

CoachParameters read_coach_parameters(const std::string& path) {
  CARBODY_REQUIRE(path_exists(path), path << ": coach parameter file not found (--params)");
  const YAML::Node root = load_yaml_file(path, "coach parameter file");
  const ParameterReader reader(path);
  CoachParameters params;
  params.source = path;
  try {
    reader.check_keys(
        root, "the coach parameter file",
        {"title", "mesh", "body", "side_walls", "end_walls", "frames", "underframe", "material",
         "shells", "beams", "equipment", "secondary_suspension", "analysis"});
    if (root["title"]) params.title = reader.text(root["title"], "title");
    if (const YAML::Node m = root["mesh"]) {
      reader.check_keys(m, "mesh", {"size", "pad_half_width", "msh_version"});
      params.element_size = reader.number(m, "size", "mesh", params.element_size);
      params.pad_half_width = reader.number(m, "pad_half_width", "mesh", params.pad_half_width);
      params.msh_version = reader.number(m, "msh_version", "mesh", params.msh_version);
    }
    const YAML::Node body = reader.required(root, "body", "the coach parameter file");
    reader.check_keys(body, "body",
                      {"length", "width", "cantrail_height", "roof_height", "pivot_x"});
    params.length = reader.required_number(body, "length", "body");
    params.width = reader.required_number(body, "width", "body");
    params.cantrail_height = reader.required_number(body, "cantrail_height", "body");
    params.roof_height = reader.required_number(body, "roof_height", "body");
    params.pivot_x = reader.required_number(body, "pivot_x", "body");

    if (const YAML::Node side = root["side_walls"]) {
      reader.check_keys(side, "side_walls", {"windows", "extra_windows", "doors"});
      if (const YAML::Node w = side["windows"]) {
        reader.check_keys(w, "side_walls.windows", {"count", "pitch", "width", "sill", "top"});
        params.window_count =
            static_cast<int>(reader.integer(reader.required(w, "count", "side_walls.windows"),
                                            "side_walls.windows.count", 0, 1000));
        params.window_pitch = reader.number(w, "pitch", "side_walls.windows", params.window_pitch);
        params.window_width = reader.number(w, "width", "side_walls.windows", params.window_width);
        params.window_sill = reader.number(w, "sill", "side_walls.windows", params.window_sill);
        params.window_top = reader.number(w, "top", "side_walls.windows", params.window_top);
      }
      if (const YAML::Node w = side["extra_windows"]) {
        reader.check_keys(w, "side_walls.extra_windows", {"x", "width"});
        params.extra_windows_x = reader.numbers(w, "x", "side_walls.extra_windows");
        params.extra_window_width =
            reader.number(w, "width", "side_walls.extra_windows", params.extra_window_width);
      }
      if (const YAML::Node d = side["doors"]) {
        reader.check_keys(d, "side_walls.doors", {"end_distance", "width", "height"});
        params.door_end_distance = reader.required_number(d, "end_distance", "side_walls.doors");
        params.door_width = reader.required_number(d, "width", "side_walls.doors");
        params.door_height = reader.required_number(d, "height", "side_walls.doors");
      }
    }
    if (const YAML::Node end = root["end_walls"]) {
      reader.check_keys(end, "end_walls", {"door", "posts_y"});
      if (const YAML::Node d = end["door"]) {
        reader.check_keys(d, "end_walls.door", {"width", "height"});
        params.end_door_width = reader.required_number(d, "width", "end_walls.door");
        params.end_door_height = reader.required_number(d, "height", "end_walls.door");
      }
      params.end_posts_y = reader.numbers(end, "posts_y", "end_walls");
    }
    if (const YAML::Node f = root["frames"]) {
      reader.check_keys(f, "frames", {"at_window_piers", "extra_x"});
      params.frames_at_window_piers =
          reader.flag(f, "at_window_piers", "frames", params.frames_at_window_piers);
      params.extra_frames_x = reader.numbers(f, "extra_x", "frames");
    }
    if (const YAML::Node u = root["underframe"]) {
      reader.check_keys(
          u, "underframe",
          {"cross_bearers_at_window_centres", "extra_cross_bearers_x", "floor_lines_y"});
      params.cross_bearers_at_window_centres =
          reader.flag(u, "cross_bearers_at_window_centres", "underframe",
                      params.cross_bearers_at_window_centres);
      params.extra_cross_bearers_x = reader.numbers(u, "extra_cross_bearers_x", "underframe");
      params.floor_lines_y = reader.numbers(u, "floor_lines_y", "underframe");
    }
    const YAML::Node material = reader.required(root, "material", "the coach parameter file");
    reader.check_keys(material, "material", {"E", "nu", "rho"});
    params.steel.E = reader.required_number(material, "E", "material");
    params.steel.nu = reader.required_number(material, "nu", "material");
    params.steel.rho = reader.required_number(material, "rho", "material");
    read_shell_regions(reader, reader.required(root, "shells", "the coach parameter file"), params);
    if (const YAML::Node beams = root["beams"]) read_beam_sections(reader, beams, params);
    if (const YAML::Node equipment = root["equipment"]) read_equipment(reader, equipment, params);
    if (const YAML::Node sec = root["secondary_suspension"]) {
      reader.check_keys(sec, "secondary_suspension",
                        {"lateral_half_spacing", "k_vertical", "k_lateral", "k_longitudinal"});
      params.secondary.lateral_half_spacing =
          reader.required_number(sec, "lateral_half_spacing", "secondary_suspension");
      params.secondary.k_vertical =
          reader.required_number(sec, "k_vertical", "secondary_suspension");
      params.secondary.k_lateral = reader.required_number(sec, "k_lateral", "secondary_suspension");
      params.secondary.k_longitudinal =
          reader.required_number(sec, "k_longitudinal", "secondary_suspension");
    }
    if (const YAML::Node a = root["analysis"]) {
      reader.check_keys(a, "analysis", {"fmax", "max_modes"});
      params.fmax_hz = reader.number(a, "fmax", "analysis", params.fmax_hz);
      params.max_modes = static_cast<int>(
          reader.integer(a, "max_modes", "analysis", params.max_modes, 1, 100'000));
    }
  } catch (const YAML::Exception& error) {
    throw_yaml_input_error(path, error);
  }
  validate_coach_parameters(params);
  return params;
}

void validate_coach_parameters(const CoachParameters& params) {
  std::vector<std::string> problems;
  auto require = [&](bool ok, const std::string& message) {
    if (!ok) problems.push_back(message);
  };
  auto range = [&](double value, double low, double high, const std::string& what) {
    std::ostringstream text;
    text << what << " = " << value << " must lie in (" << low << ", " << high << ")";
    require(value > low && value < high, text.str());
  };
  const double half_length = 0.5 * params.length, half_width = 0.5 * params.width;
  range(params.element_size, 0.0, 2.0, "mesh.size [m]");
  range(params.pad_half_width, 0.0, 1.0, "mesh.pad_half_width [m]");
  require(params.msh_version == 4.1 || params.msh_version == 2.2,
          "mesh.msh_version must be 4.1 or 2.2");
  range(params.length, 1.0, 100.0, "body.length [m]");
  range(params.width, 0.5, 10.0, "body.width [m]");
  range(params.cantrail_height, 0.1, 10.0, "body.cantrail_height [m]");
  range(params.roof_height - params.cantrail_height, 0.0, half_width,
        "roof rise body.roof_height - body.cantrail_height [m]");
  range(params.pivot_x, 0.0, half_length, "body.pivot_x [m]");
  require(params.window_count >= 0, "side_walls.windows.count must be >= 0");
  if (params.window_count > 0 || !params.extra_windows_x.empty()) {
    range(params.window_sill, 0.0, params.cantrail_height, "side_walls.windows.sill [m]");
    range(params.window_top, params.window_sill, params.cantrail_height,
          "side_walls.windows.top [m]");
  }
  if (params.window_count > 0) {
    range(params.window_width, 0.0, params.length, "side_walls.windows.width [m]");
    if (params.window_count > 1)
      range(params.window_pitch, params.window_width, params.length,
            "side_walls.windows.pitch [m]");
  }
  if (!params.extra_windows_x.empty())
    range(params.extra_window_width, 0.0, params.length, "side_walls.extra_windows.width [m]");
  range(params.door_end_distance, 0.0, half_length, "side_walls.doors.end_distance [m]");
  range(params.door_width, 0.0, half_length - params.door_end_distance,
        "side_walls.doors.width [m]");
  range(params.door_height, 0.0, params.cantrail_height, "side_walls.doors.height [m]");
  range(params.end_door_width, 0.0, params.width, "end_walls.door.width [m]");
  range(params.end_door_height, 0.0, params.cantrail_height, "end_walls.door.height [m]");
  for (double y : params.end_posts_y) range(std::abs(y), 0.0, half_width, "end_walls.posts_y [m]");
  for (double y : params.floor_lines_y)
    range(std::abs(y), -1e-12, half_width, "underframe.floor_lines_y [m]");
  for (double x : params.extra_frames_x)
    range(std::abs(x), -1e-12, half_length, "frames.extra_x [m]");
  for (double x : params.extra_cross_bearers_x)
    range(std::abs(x), -1e-12, half_length, "underframe.extra_cross_bearers_x [m]");
  require(params.steel.E > 0.0 && params.steel.nu > -1.0 && params.steel.nu < 0.5 &&
              params.steel.rho >= 0.0,
          "material: E > 0, -1 < nu < 0.5 and rho >= 0 required");
  for (const char* region : kShellRegions) {
    const auto it = params.shells.find(region);
    if (it == params.shells.end()) {
      problems.push_back(std::string("shells.") + region + " is missing");
      continue;
    }
    range(it->second.thickness, 0.0, 0.1, std::string("shells.") + region + ".thickness [m]");
    require(it->second.bending_thickness >= 0.0 && it->second.bending_thickness < 0.5,
            std::string("shells.") + region + ".bending_thickness must lie in [0, 0.5) m");
    require(it->second.nonstructural_mass >= 0.0,
            std::string("shells.") + region + ".nonstructural_mass must be >= 0");
  }
  for (const auto& [name, section] : params.beams) {
    require(section.area > 0.0 && section.Iy > 0.0 && section.Iz > 0.0 && section.J > 0.0 &&
                section.nonstructural_mass >= 0.0,
            "beams." + name + ": area, Iy, Iz, J must be > 0 and nonstructural_mass >= 0");
  }
  std::set<std::string> names;
  for (const auto& item : params.equipment) {
    const std::string what = "equipment " + item.name;
    require(!item.name.empty() && item.name.find_first_of(" {}[],:#") == std::string::npos,
            what + ": the name must be non-empty without spaces or YAML punctuation");
    require(names.insert(item.name).second, what + " is defined twice");
    require(item.mass > 0.0, what + ": mass must be > 0");
    require((item.box_size.array() >= 0.0).all(), what + ": box sizes must be >= 0");
    require(!near(item.mount_x[0], item.mount_x[1]) && !near(item.mount_y[0], item.mount_y[1]),
            what + ": the two mount_x (and the two mount_y) must differ");
    for (double x : item.mount_x) range(x, -half_length, half_length, what + ".mount_x [m]");
    for (double y : item.mount_y) range(y, -half_width, half_width, what + ".mount_y [m]");
    range(item.mount_z, -5.0, 0.0, what + ".mount_z (below the floor) [m]");
    range(item.center_of_gravity.z(), -5.0, 0.0, what + ".cg z (below the floor) [m]");
    require(item.mount_stiffness || item.suspension_frequency_hz > 0.0,
            what + ": give suspension_frequency_hz > 0 or mount_stiffness");
    if (item.mount_stiffness)
      require((item.mount_stiffness->array() >= 0.0).all(),
              what + ": mount_stiffness must be >= 0");
    require(item.lateral_ratio >= 0.0 && item.longitudinal_ratio >= 0.0,
            what + ": stiffness ratios must be >= 0");
  }
  range(params.secondary.lateral_half_spacing, 0.0, half_width,
        "secondary_suspension.lateral_half_spacing [m]");
  require(params.secondary.k_vertical >= 0.0 && params.secondary.k_lateral >= 0.0 &&
              params.secondary.k_longitudinal >= 0.0,
          "secondary_suspension: stiffnesses must be >= 0");
  require(params.fmax_hz > 0.0 && params.max_modes > 0,
          "analysis: fmax > 0 and max_modes > 0 required");
  if (problems.empty()) {
    // Openings must not overlap (they share the z range [window sill, window top] with the doors).
    const Stations stations = build_stations(params, problems);
    for (std::size_t i = 0; i < stations.side_openings.size(); ++i) {
      const Opening& first = stations.side_openings[i];
      require(first.x0 > -half_length && first.x1 < half_length,
              "a side-wall opening reaches beyond the body ends");
      for (std::size_t j = i + 1; j < stations.side_openings.size(); ++j) {
        const Opening& second = stations.side_openings[j];
        const bool overlap =
            first.x0 < second.x1 - kStationTolerance && second.x0 < first.x1 - kStationTolerance &&
            first.z0 < second.z1 - kStationTolerance && second.z0 < first.z1 - kStationTolerance;
        std::ostringstream m;
        m << "side-wall openings [" << first.x0 << ", " << first.x1 << "] and [" << second.x0
          << ", " << second.x1 << "] m overlap";
        require(!overlap, m.str());
      }
    }
  }
  if (!problems.empty()) {
    std::ostringstream message;
    message << (params.source.empty() ? std::string("coach parameters") : params.source) << ": "
            << problems.size() << " problem(s):";
    for (const auto& problem : problems) message << "\n  - " << problem;
    throw InputError(message.str());
  }
}

CoachMeshSummary generate_coach(const CoachParameters& parameters,
                                const CoachGeneratorOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CoachParameters params = parameters;
  if (options.element_size) params.element_size = *options.element_size;
  validate_coach_parameters(params);
  std::vector<std::string> problems;
  const Stations stations = build_stations(params, problems);
  const double h = params.element_size;
  const RoofArc arc = roof_arc(params);

  prepare_output_directory(options.out_dir);
  CoachMeshSummary summary;
  summary.element_size = h;
  summary.mesh_path = (std::filesystem::path(options.out_dir) / "coach.msh").string();
  summary.model_path = (std::filesystem::path(options.out_dir) / "coach.yaml").string();
  summary.suspended_model_path =
      (std::filesystem::path(options.out_dir) / "coach_suspended.yaml").string();

  std::vector<std::string> beam_groups;
  {
    GmshSession session;
    std::string phase = "building the geometry";
    try {
      gmsh::model::add("icf_coach");
      CoachGeometry geometry(h, arc, 0.5 * params.width, params.cantrail_height);
      build_patches(params, stations, geometry);
      gmsh::model::geo::synchronize();
      phase = "setting the mesh constraints";
      geometry.set_mesh_constraints();

      // Physical groups: shells, beams (only groups with a section), support points.
      std::map<std::string, int> shell_tags;
      for (const auto& [group, surfaces] : geometry.surfaces()) {
        std::vector<int> tags;
        for (const auto& surface : surfaces) tags.push_back(surface.tag);
        const int tag = gmsh::model::addPhysicalGroup(2, tags);
        gmsh::model::setPhysicalName(2, tag, group);
        shell_tags[group] = tag;
      }
      std::map<std::string, std::vector<int>> beam_curves;
      for (const auto& [tag, curve] : geometry.curves()) {
        const std::string group = classify_curve(curve, params, stations);
        if (!group.empty() && params.beams.count(group)) beam_curves[group].push_back(tag);
      }
      for (const auto& info : beam_group_info()) {
        const auto it = beam_curves.find(info.name);
        if (it == beam_curves.end()) continue;
        const int tag = gmsh::model::addPhysicalGroup(1, it->second);
        gmsh::model::setPhysicalName(1, tag, info.name);
        beam_groups.emplace_back(info.name);
      }
      auto point_group = [&](const std::string& name, const std::vector<Vec3>& points) {
        std::vector<int> tags;
        for (const Vec3& x : points) {
          const int tag = geometry.find_point(x);
          CARBODY_ASSERT(tag > 0);
          tags.push_back(tag);
        }
        const int tag = gmsh::model::addPhysicalGroup(0, tags);
        gmsh::model::setPhysicalName(0, tag, name);
      };
      const double b = params.secondary.lateral_half_spacing;
      point_group("pivots", {Vec3(-params.pivot_x, 0, 0), Vec3(params.pivot_x, 0, 0)});
      point_group("secondary_rear", {Vec3(-params.pivot_x, -b, 0), Vec3(-params.pivot_x, b, 0)});
      point_group("secondary_front", {Vec3(params.pivot_x, -b, 0), Vec3(params.pivot_x, b, 0)});

      phase = "meshing";
      session.set_number("Mesh.Algorithm",
                         6);  // Frontal-Delaunay for the gables (8 crashes on 4.8)
      session.set_number("Mesh.RecombineAll", 1);
      session.set_number("Mesh.RecombinationAlgorithm", 1);  // blossom
      session.set_number("Mesh.ElementOrder", 1);
      session.set_number("Mesh.MeshSizeMax", h);
      gmsh::model::mesh::generate(2);

      // Node coordinates and the largest node / element tags.
      std::vector<std::size_t> node_tags;
      std::vector<double> xyz, parametric;
      gmsh::model::mesh::getNodes(node_tags, xyz, parametric, -1, -1, false, false);
      std::unordered_map<std::size_t, Vec3> coordinates;
      std::size_t max_node = 0, max_element = 0;
      for (std::size_t i = 0; i < node_tags.size(); ++i) {
        coordinates[node_tags[i]] = Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
        max_node = std::max(max_node, node_tags[i]);
      }
      std::set<std::size_t> used_nodes;
      {
        std::vector<int> types;
        std::vector<std::vector<std::size_t>> tags, nodes;
        gmsh::model::mesh::getElements(types, tags, nodes);
        for (const auto& list : tags) {
          for (std::size_t t : list) max_element = std::max(max_element, t);
        }
      }

      // Measured areas and lengths per group (quads split into two triangles).
      auto elements_of = [](int dim, const std::vector<int>& entities, auto&& visit) {
        for (int entity : entities) {
          std::vector<int> types;
          std::vector<std::vector<std::size_t>> tags, nodes;
          gmsh::model::mesh::getElements(types, tags, nodes, dim, entity);
          for (std::size_t t = 0; t < types.size(); ++t) visit(types[t], nodes[t]);
        }
      };
      for (const auto& [group_name, surfaces] : geometry.surfaces()) {
        const auto& group = group_name;  // a structured binding cannot be captured (C++17)
        std::vector<int> entities;
        for (const auto& surface : surfaces) entities.push_back(surface.tag);
        double area = 0.0;
        elements_of(2, entities, [&](int type, const std::vector<std::size_t>& nodes) {
          const int n = type == 3 ? 4 : 3;
          CARBODY_REQUIRE(type == 2 || type == 3,
                          "Gmsh produced element type " << type << " on " << group);
          for (std::size_t e = 0; e < nodes.size() / n; ++e) {
            const Vec3& a = coordinates.at(nodes[n * e]);
            const Vec3& b2 = coordinates.at(nodes[n * e + 1]);
            const Vec3& c = coordinates.at(nodes[n * e + 2]);
            area += 0.5 * (b2 - a).cross(c - a).norm();
            if (n == 4) area += 0.5 * (c - a).cross(coordinates.at(nodes[n * e + 3]) - a).norm();
            (n == 4 ? summary.n_quads : summary.n_triangles) += 1;
            for (int k = 0; k < n; ++k) used_nodes.insert(nodes[n * e + k]);
          }
        });
        summary.shell_area[group] = area;
      }
      for (const auto& group : beam_groups) {
        double length = 0.0;
        elements_of(1, beam_curves.at(group), [&](int, const std::vector<std::size_t>& nodes) {
          for (std::size_t e = 0; e < nodes.size() / 2; ++e) {
            length += (coordinates.at(nodes[2 * e + 1]) - coordinates.at(nodes[2 * e])).norm();
            ++summary.n_beam_elements;
          }
        });
        summary.beam_length[group] = length;
      }

      // Equipment: mount nodes (new) and pad footprints (existing floor nodes) as point entities.
      phase = "adding the equipment mounts";
      std::vector<std::size_t> floor_nodes;
      std::vector<double> floor_xyz;
      gmsh::model::mesh::getNodesForPhysicalGroup(2, shell_tags.at("floor"), floor_nodes,
                                                  floor_xyz);
      auto new_point = [&](const Vec3& x) {
        const int entity = gmsh::model::addDiscreteEntity(0);
        const std::size_t node = ++max_node;
        gmsh::model::mesh::addNodes(0, entity, {node}, {x.x(), x.y(), x.z()});
        gmsh::model::mesh::addElements(0, entity, {15}, {{++max_element}}, {{node}});
        return entity;
      };
      auto named_group = [&](const std::string& name, const std::vector<int>& entities) {
        const int tag = gmsh::model::addPhysicalGroup(0, entities);
        gmsh::model::setPhysicalName(0, tag, name);
      };
      const double pad = std::max(params.pad_half_width, 1.01 * h);
      for (const auto& item : params.equipment) {
        const MountGroups groups = mount_groups(item);
        const auto mounts = item.mount_points();
        std::vector<int> legs, item_pads;
        for (int i = 0; i < 4; ++i) {
          const int leg = new_point(mounts[i]);
          legs.push_back(leg);
          named_group(groups.legs[i], {leg});
          named_group(groups.frames[i], {new_point(mounts[i])});
          // One point entity per footprint, all its pad elements added at once (one entity per node
          // costs a Gmsh cache rebuild each: minutes at 600k nodes).
          std::vector<std::size_t> pads, pad_elements;
          double x_min = 1e9, x_max = -1e9, y_min = 1e9, y_max = -1e9;
          for (std::size_t n = 0; n < floor_nodes.size(); ++n) {
            const double x = floor_xyz[3 * n], y = floor_xyz[3 * n + 1];
            if (std::abs(x - mounts[i].x()) > pad || std::abs(y - mounts[i].y()) > pad) continue;
            pads.push_back(floor_nodes[n]);
            pad_elements.push_back(++max_element);
            x_min = std::min(x_min, x), x_max = std::max(x_max, x), y_min = std::min(y_min, y),
            y_max = std::max(y_max, y);
          }
          CARBODY_REQUIRE(pads.size() >= 3 && x_max - x_min > 1e-6 && y_max - y_min > 1e-6,
                          item.name << " mount " << i + 1 << " at " << vec(mounts[i])
                                    << ": the pad footprint ±" << pad << " m holds " << pads.size()
                                    << " floor node(s), not spread in x and y");
          const int footprint = gmsh::model::addDiscreteEntity(0);
          gmsh::model::mesh::addElements(0, footprint, {15}, {pad_elements}, {pads});
          summary.pads_per_mount[groups.pads[i]] = static_cast<int>(pads.size());
          named_group(groups.pads[i], {footprint});
          item_pads.push_back(footprint);
        }
        named_group(item.name + "_legs", legs);
        named_group(item.name + "_pads",
                    item_pads);  // overlapping footprints: the reader merges nodes
        summary.equipment_mass += item.mass;
      }
      summary.n_nodes =
          static_cast<long>(used_nodes.size()) + 8L * static_cast<long>(params.equipment.size());

      phase = "writing " + summary.mesh_path;
      session.set_number("Mesh.MshFileVersion", params.msh_version);
      session.set_number("Mesh.Binary", options.binary ? 1 : 0);
      session.set_number("Mesh.SaveAll", 0);
      // Atomic like every output; the temporary keeps the extension, Gmsh picks the format by it.
      write_path_atomically(
          summary.mesh_path, [](const std::string& temporary) { gmsh::write(temporary); }, ".msh");
    } catch (const InputError&) {
      throw;
    } catch (...) {
      throw NumericalError("coach generator: Gmsh failed while " + phase + ": " + gmsh_error());
    }
  }

  for (const auto& [group, area] : summary.shell_area) {
    const CoachShellRegion& shell = params.shells.at(region_of_group(group));
    summary.shell_mass += area * params.steel.rho * shell.thickness;
    summary.shell_nonstructural_mass += area * shell.nonstructural_mass;
  }
  for (const auto& [group, length] : summary.beam_length) {
    const CoachBeamSection& section = params.beams.at(group);
    summary.beam_mass += length * params.steel.rho * section.area;
    summary.beam_nonstructural_mass += length * section.nonstructural_mass;
  }
  write_model_file(summary.model_path, params, options, summary, beam_groups, false);
  write_model_file(summary.suspended_model_path, params, options, summary, beam_groups, true);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

void print_coach_summary(std::ostream& out, const CoachMeshSummary& summary) {
  out << "carbody mesh coach: element size " << num(summary.element_size)
      << " m: " << summary.n_nodes << " nodes, " << summary.n_quads << " quads, "
      << summary.n_triangles << " triangles, " << summary.n_beam_elements << " beam elements ("
      << std::fixed << std::setprecision(1) << summary.seconds << " s)\n";
  out << std::setprecision(0);
  out << "  mass [kg]: shells " << summary.shell_mass << " + shell nonstructural "
      << summary.shell_nonstructural_mass << " + beams " << summary.beam_mass
      << " + beam nonstructural " << summary.beam_nonstructural_mass << " + equipment "
      << summary.equipment_mass << " = " << summary.total_mass() << "\n";
  out << std::defaultfloat << std::setprecision(6);
  out << "  wrote " << summary.mesh_path << ", " << summary.model_path << ", "
      << summary.suspended_model_path << "\n";
}

}  // namespace carbody
