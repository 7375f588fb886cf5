#include "worker/study/chunk_overlaps.h"

namespace stitchlab::worker {

std::vector<int32_t> ChunkOverlaps::CentreSteps() const {
  std::vector<int32_t> steps;
  for (int64_t c = 1; c < chunks; ++c) {
    steps.push_back(static_cast<int32_t>((c * (horizon - overlap) + overlap / 2) * skip));
  }
  return steps;
}

bool ChunkOverlaps::Contains(int64_t step) const {
  for (int64_t c = 1; c < chunks; ++c) {
    const int64_t first = c * (horizon - overlap) * skip;
    if (step >= first && step <= first + (overlap - 1) * skip) return true;
  }
  return false;
}

double ChunkOverlaps::Share() const {
  return static_cast<double>((chunks - 1) * ((overlap - 1) * skip + 1)) / Steps();
}

double ChunkOverlaps::FirstChunkShare() const {
  return static_cast<double>(FirstOverlapStep()) / Steps();
}

OverlapKills CountOverlapKills(const std::vector<sim::Rollout>& rollouts,
                               const ChunkOverlaps& overlaps) {
  OverlapKills kills;
  kills.overlap_share = overlaps.Share();
  kills.first_chunk_share = overlaps.FirstChunkShare();
  int64_t killed = 0, in_overlap = 0, in_first = 0;
  for (const sim::Rollout& rollout : rollouts) {
    if (rollout.fatal_entry_step < 0) continue;
    ++killed;
    in_overlap += overlaps.Contains(rollout.fatal_entry_step);
    in_first += rollout.fatal_entry_step < overlaps.FirstOverlapStep();
  }
  if (!rollouts.empty()) kills.killed_rate = static_cast<double>(killed) / rollouts.size();
  if (killed > 0) {
    kills.killed_in_overlap_rate = static_cast<double>(in_overlap) / killed;
    kills.killed_in_first_chunk_rate = static_cast<double>(in_first) / killed;
  }
  return kills;
}

}  // namespace stitchlab::worker
