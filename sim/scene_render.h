#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "sim/manipulation_task.h"
#include "sim/maze_render.h"

namespace stitchlab::sim {

struct SceneFigure {
  std::string title;
  int pixels = 480;  // width of each view.
  // Gripper paths to draw, each in its group's colour (successful solid, failed dashed); the
  // cubes and lights are drawn as the first rollout left them, the start poses faintly.
  std::vector<Rollout> rollouts;
  std::vector<std::string> legend;
  std::vector<int> groups;
  std::vector<Rgb> colours;  // optional: group g's colour, replacing GroupColour(g).
};

// Writes a PNG of a manipulation scene, from above (x right, y up) and from the side (x right,
// z up) side by side: table areas, slabs, buttons (lit yellow), cubes in their colours (a cube
// not upright outlined in black), and the gripper paths, with a title and a legend.
absl::Status RenderScenePng(const ManipulationTask& task, const SceneFigure& figure,
                            const std::string& path);

// The colour of cube colour index i (red, green, blue, yellow, magenta, cyan, orange, brown,
// pink, then grey).
Rgb CubeColour(int colour);

}  // namespace stitchlab::sim
