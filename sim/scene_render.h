#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "render/png.h"
#include "sim/manipulation_task.h"
#include "sim/rollout_figure.h"

namespace stitchlab::sim {

// A scene figure: the gripper paths of the rollouts; the cubes and lights as the first rollout
// left them, their start poses faintly.
struct SceneFigure : RolloutFigure {
  int pixels = 480;  // width of each view.
};

// Writes a PNG of a manipulation scene, from above (x right, y up) and from the side (x right,
// z up) side by side: table areas, slabs, buttons (lit yellow), cubes in their colours (a cube
// not upright outlined in black), and the gripper paths, with a title and a legend.
absl::Status RenderScenePng(const ManipulationTask& task, const SceneFigure& figure,
                            const render::PngTarget& target);

// The colour of cube colour index i (red, green, blue, yellow, magenta, cyan, orange, brown,
// pink, then grey).
Rgb CubeColour(int colour);

}  // namespace stitchlab::sim
