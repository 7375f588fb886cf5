#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "render/png.h"
#include "sim/maze.h"
#include "sim/rollout_figure.h"

namespace stitchlab::sim {

// A maze figure: the rollouts, over the maze from above.
struct MazeFigure : RolloutFigure {
  int pixels = 800;  // width and height of the maze area.
};

// Writes a PNG of the maze from above: blocks, intersections, start (green) and goal (red)
// markers, and the rollouts, with a title and a legend, to a file or to bytes. Returns the
// error Cairo reported.
absl::Status RenderMazePng(const Maze& maze, const MazeFigure& figure,
                           const render::PngTarget& target);

}  // namespace stitchlab::sim
