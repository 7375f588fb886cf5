#include "sim/rollout_figure.h"

#include <iterator>

namespace stitchlab::sim {
namespace {

// Tableau-10.
constexpr Rgb kPalette[] = {{0.12, 0.47, 0.71}, {1.00, 0.50, 0.05}, {0.17, 0.63, 0.17},
                            {0.84, 0.15, 0.16}, {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29},
                            {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50}, {0.74, 0.74, 0.13},
                            {0.09, 0.75, 0.81}};

}  // namespace

Rgb GroupColour(int group) { return kPalette[static_cast<size_t>(group) % std::size(kPalette)]; }

Rgb FigureColour(const RolloutFigure& figure, int group) {
  if (group >= 0 && static_cast<size_t>(group) < figure.colours.size()) {
    return figure.colours[group];
  }
  return GroupColour(group);
}

}  // namespace stitchlab::sim
