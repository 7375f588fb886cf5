#pragma once

#include <cstdint>
#include <vector>

#include "sim/trajectory.h"

namespace stitchlab::worker {

// Where a stitched plan of `chunks` chunks of `horizon` states, neighbours overlapping by
// `overlap`, taken every `skip` control steps, has its overlaps: chunk c − 1 and chunk c share
// plan states [c·(horizon − overlap), c·(horizon − overlap) + overlap), c = 1 … chunks − 1.
struct ChunkOverlaps {
  int64_t chunks = 0, horizon = 0, overlap = 0, skip = 1;

  // The stitched plan's control steps: (states − 1)·skip + 1 for its
  // chunks·horizon − (chunks − 1)·overlap states.
  int64_t Steps() const { return (chunks * horizon - (chunks - 1) * overlap - 1) * skip + 1; }
  // The control step at the centre of each overlap (what rollout figures ring).
  std::vector<int32_t> CentreSteps() const;
  // Whether control step `step` lies within an overlap (from its first state to its last).
  bool Contains(int64_t step) const;
  // The share of the plan's Steps() that lie within overlaps.
  double Share() const;
  // The first overlap's first control step: before it lie the first chunk's own states.
  int64_t FirstOverlapStep() const { return (horizon - overlap) * skip; }
  // The share of the plan's control steps before the first overlap.
  double FirstChunkShare() const;
};

// How the executions of chunked plans were killed relative to the overlaps (the paper finds
// that CompDiffuser's overlap points steer the point agent into blocks): the fraction of
// rollouts killed; of those, the fraction whose fatal run inside a block began within an
// overlap, and the fraction whose run began before the first overlap (in the first chunk's own
// states); and the shares of the plan that those parts cover, which the fractions would be if
// kills fell evenly along the plan.
struct OverlapKills {
  double killed_rate = 0;
  double killed_in_overlap_rate = 0;  // 0 when none was killed, as the next.
  double killed_in_first_chunk_rate = 0;
  double overlap_share = 0;
  double first_chunk_share = 0;
};
OverlapKills CountOverlapKills(const std::vector<sim::Rollout>& rollouts,
                               const ChunkOverlaps& overlaps);

}  // namespace stitchlab::worker
