#pragma once
/// Modal test data as CSV: one row per mode and sensor channel.
///
///     mode,frequency_hz,damping_ratio,label,node,x,y,z,direction,value
///     1,8.64,0.012,lateral sway,,0.50,1.62,1.20,y,1.0
///     1,8.64,0.012,lateral sway,,0.50,1.62,1.20,0.7071 0 0.7071,0.31
///
/// A header row names the columns (any order, case-insensitive; '#' lines and blank lines are
/// skipped): `mode` (a positive integer), `frequency_hz`, `value` and `direction` are required;
/// `damping_ratio` (default 0) and `label` (default "") are optional; a sensor point is given by
/// `node` (an FE node id, matched by id when it has no coordinates) and/or `x`, `y`, `z` [m]
/// (matched to the nearest FE node within the compare tolerance). `direction` is x, y, z, -x, -y,
/// -z (translations), rx, ry, rz (rotations) or three numbers "dx dy dz" (a translation along
/// that vector, normalised). Rows with the same point and direction are one channel; every channel
/// needs a value in every mode, and every row of a mode the same frequency, damping and label.
/// Modes are ordered by `mode`. Errors name the file and line (InputError).
#include <carbody/core/mode_shape_set.hpp>
#include <string>

namespace carbody {

ModeShapeSet read_test_modes_csv(const std::string& path);

}  // namespace carbody
