#pragma once
/// `DIR/open_in_paraview.py`: a ParaView Python script (paraview.simple, ParaView ≥ 5.9) written
/// beside modes.pvd (io/vtk_writer.hpp) that opens the mode animation ready to look at:
///   - reads modes.pvd, warps it by `displacement` (Warp By Vector, scale factor 1: the step
///     files carry amplitude · sin(2πk/N) · normalised mode, amplitude in metres) and colours the
///     warped surface by |displacement| on the fixed range [0, amplitude]; the undeformed model
///     stays as a faint wireframe;
///   - sets the time to the peak phase (k = N/4) of the first flexible mode (the first mode after
///     the rigid ones), so a bending mode is seen at full deflection;
///   - puts the camera isometrically on the side: looking at the −y side wall from the front end
///     and above (view direction (−0.55, 1, −0.5) normalised, z up), so vertical bending, lateral
///     bending and torsion can all be told apart (a view from the top hides vertical bending);
///   - annotates the mode number, frequency and shape label (from the step files' field data and
///     the labels below).
/// Usage: `paraview --script=DIR/open_in_paraview.py` (GUI; press Play to animate), or
/// `pvpython|pvbatch DIR/open_in_paraview.py [--mode M] [--phase K] [--screenshot FILE.png]
/// [--size W H]` for a picture without a GUI (pvbatch under `xvfb-run -a` on a headless machine).
#include <string>
#include <vector>

namespace carbody {

struct ParaviewScriptMode {
  int number = 0;  ///< 1-based, as in modes.csv
  double frequency_hz = 0.0;
  std::string label;  ///< "1st vertical bending (0.84)"; empty when not labelled
};

struct ParaviewScriptOptions {
  std::vector<ParaviewScriptMode> modes;  ///< the animated modes, in order (modes.pvd)
  int first_flexible_mode = 1;            ///< 1-based: the default mode shown
  int phase_steps = 16;                   ///< N of modes.pvd (timestep = mode + k/N)
  double amplitude = 1.0;                 ///< peak |displacement| of the step files [m]
};

/// Writes the script to `path` atomically (core/atomic_file.hpp).
void write_paraview_script(const std::string& path, const ParaviewScriptOptions& options);

}  // namespace carbody
