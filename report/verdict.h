#pragma once

// What a sweep's sampled plans say about each configuration, in the paper's terms, computed
// from its results: did it compose (novel and complete plans), memorize (complete plans that
// follow training paths), or not ground (plans that cross blocks)? The demo closes with this
// text, so what it says is what the run measured.

#include <string>
#include <vector>

#include "report/sweep_run.h"

namespace stitchlab::report {

// The thresholds, as fractions of executed plans (docs/demo.md states them).
inline constexpr double kComposedNovelAndComplete = 0.25;  // composed: at least this
inline constexpr double kMemorizedCompletion = 0.80;       // memorized: at least this complete,
inline constexpr double kMemorizedNovelty = 0.05;          //   at most this novel
inline constexpr double kGroundedCompletion = 0.50;        // below: not grounded

enum class Behaviour {
  kComposed,     // novel and complete ≥ kComposedNovelAndComplete
  kMemorized,    // completion ≥ kMemorizedCompletion, novelty ≤ kMemorizedNovelty
  kNotGrounded,  // completion < kGroundedCompletion, and not composed
  kBetween,      // grounded, but neither of the above
  kNoPlans,      // no sample job of the group succeeded
};

struct GroupVerdict {
  std::string label;
  Behaviour behaviour = Behaviour::kNoPlans;
  // The number of sample jobs behind the means, and the means over them.
  int seeds = 0;
  double completion = 0, novelty = 0, novel_and_complete = 0;
};

// One verdict per group, in group order, from the sample jobs' completion_rate, novelty_rate
// and novel_and_complete_rate.
std::vector<GroupVerdict> Verdicts(const SweepRun& run);

// A line per group saying what it did, with its numbers, then whether the paper's contrast (one
// configuration composing while another memorizes) appeared; when it did not, it says so, and
// what is missing.
std::string VerdictText(const std::vector<GroupVerdict>& verdicts);

}  // namespace stitchlab::report
