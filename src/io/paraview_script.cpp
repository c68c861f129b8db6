#include <carbody/core/atomic_file.hpp>
#include <carbody/io/paraview_script.hpp>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace carbody {

namespace {

/// A Python string literal: double quotes, backslash escapes, non-printable bytes as \xNN.
std::string python_string(const std::string& text) {
  std::string literal = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      literal += '\\';
      literal += c;
    } else if (byte < 0x20 || byte == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      literal += escaped;
    } else {
      literal += c;  // UTF-8 bytes pass through: the script is UTF-8
    }
  }
  return literal + "\"";
}

// The script body: the parts that depend on the run are the constants written before it.
constexpr const char* kScript = R"PY(
import argparse
import math
import os
import sys

from paraview.simple import (ColorBy, GetActiveCamera, GetActiveViewOrCreate, GetAnimationScene,
                             GetColorTransferFunction, GetScalarBar, PVDReader, PythonAnnotation,
                             Render, ResetCamera, SaveScreenshot, Show, WarpByVector)

view = GetActiveViewOrCreate("RenderView")  # first: the render window before any data

try:
    HERE = os.path.dirname(os.path.abspath(__file__))
except NameError:  # `paraview --script=` runs the file without __file__
    HERE = WRITTEN_IN
if not os.path.exists(os.path.join(HERE, "modes.pvd")):
    HERE = WRITTEN_IN

parser = argparse.ArgumentParser(description="carbody mode animation in ParaView")
parser.add_argument("--mode", type=int, default=FIRST_FLEXIBLE_MODE,
                    help="mode shown (1-based, one of the animated modes)")
parser.add_argument("--phase", type=int, default=PHASE_STEPS // 4,
                    help="phase step k of N (N/4: peak deflection)")
parser.add_argument("--screenshot", help="write a PNG of the view and stop")
parser.add_argument("--size", type=int, nargs=2, default=[1600, 800], metavar=("W", "H"))
args, _ = parser.parse_known_args(sys.argv[1:])
numbers = [number for number, _, _ in MODES]
if args.mode not in numbers:
    sys.exit("open_in_paraview.py: mode %d is not animated (modes %d..%d are; all modes are in "
             "modes.vtu)" % (args.mode, numbers[0], numbers[-1]))

reader = PVDReader(registrationName="modes.pvd", FileName=os.path.join(HERE, "modes.pvd"))
warp = WarpByVector(registrationName="warped by displacement", Input=reader)
warp.Vectors = ["POINTS", "displacement"]
warp.ScaleFactor = 1.0

undeformed = Show(reader, view)
undeformed.SetRepresentationType("Wireframe")
undeformed.ColorArrayName = ["POINTS", ""]
undeformed.AmbientColor = undeformed.DiffuseColor = [0.5, 0.5, 0.5]
undeformed.Opacity = 0.25
display = Show(warp, view)
display.SetRepresentationType("Surface")
ColorBy(display, ("POINTS", "displacement", "Magnitude"))
lut = GetColorTransferFunction("displacement")
lut.AutomaticRescaleRangeMode = "Never"
lut.RescaleTransferFunction(0.0, AMPLITUDE)
display.SetScalarBarVisibility(view, True)
bar = GetScalarBar(lut, view)
bar.Title = "|displacement| [m]"
bar.ComponentTitle = ""
bar.TitleFontSize = bar.LabelFontSize = 12
bar.WindowLocation = "Any Location"
bar.Orientation = "Horizontal"
bar.Position = [0.32, 0.04]
bar.ScalarBarLength = 0.36
bar.RangeLabelFormat = "%.1f"

# Mode, frequency (field data of the step files) and the shape label (a tuple indexed by the mode
# number: PythonAnnotation expressions take no dict literal).
labels = ", ".join(repr(label) for _, _, label in MODES)
annotation = PythonAnnotation(registrationName="mode", Input=warp)
annotation.ArrayAssociation = "Field Data"
annotation.Expression = ("'mode %%d   %%.2f Hz   %%s' %% (mode_number[0], frequency_hz[0], "
                         "(%s, '')[int(mode_number[0]) - %d])" % (labels, numbers[0]))
annotation_display = Show(annotation, view)
annotation_display.FontSize = 14

scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
time = args.mode + float(args.phase) / PHASE_STEPS
scene.AnimationTime = time
view.ViewTime = time

# Camera: isometric from the side (the -y side wall, from the front end and above), z up.
reader.UpdatePipeline(time)
x0, x1, y0, y1, z0, z1 = reader.GetDataInformation().GetBounds()
center = [(x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2]
radius = 0.5 * math.sqrt((x1 - x0) ** 2 + (y1 - y0) ** 2 + (z1 - z0) ** 2) + AMPLITUDE
direction = [0.55, -1.0, 0.5]
norm = math.sqrt(sum(d * d for d in direction))
view.CameraFocalPoint = center
view.CameraPosition = [c + 2.6 * radius * d / norm for c, d in zip(center, direction)]
view.CameraViewUp = [0.0, 0.0, 1.0]
view.CameraViewAngle = 30.0
view.OrientationAxesVisibility = 1
ResetCamera(view)  # fit the model, keeping the direction
GetActiveCamera().Dolly(1.5)
Render(view)

if args.screenshot:
    SaveScreenshot(args.screenshot, view, ImageResolution=args.size)
    print("open_in_paraview.py: wrote %s (mode %d, t = %g)" % (args.screenshot, args.mode, time))
)PY";

}  // namespace

void write_paraview_script(const std::string& path, const ParaviewScriptOptions& options) {
  std::error_code ignored;
  const std::string directory =
      std::filesystem::absolute(std::filesystem::path(path), ignored).parent_path().string();
  write_file_atomically(path, [&](std::ostream& out) {
    out << "# Written by carbody solve: opens modes.pvd (beside this file) in ParaView, warped by\n"
        << "# the displacement, coloured by its magnitude, camera isometric from the side.\n"
        << "#   paraview --script=open_in_paraview.py          (GUI; press Play to animate)\n"
        << "#   pvbatch open_in_paraview.py --mode 8 --screenshot mode8.png\n"
        << "# Time t = mode + k/" << options.phase_steps
        << ": phase step k of that mode. All modes are in modes.vtu.\n";
    out << std::setprecision(17);
    out << "WRITTEN_IN = " << python_string(directory) << "\n";
    out << "FIRST_FLEXIBLE_MODE = " << options.first_flexible_mode << "\n";
    out << "PHASE_STEPS = " << options.phase_steps << "\n";
    out << "AMPLITUDE = " << options.amplitude << "\n";
    out << "MODES = [  # (mode, frequency [Hz], shape label)\n";
    for (const ParaviewScriptMode& mode : options.modes) {
      out << "    (" << mode.number << ", " << std::setprecision(6) << mode.frequency_hz << ", "
          << python_string(mode.label) << "),\n";
    }
    out << "]\n" << kScript;
  });
}

}  // namespace carbody
