#pragma once

namespace stitchlab::bench {

struct QueueBenchOptions {
  int jobs_per_run = 4000;
  int repetitions = 3;
  int blob_mib = 64;
};

// Starts an in-process coordinator on a fresh SQLite file (real gRPC over loopback) and prints
// lease+complete cycles per second with 1 and 8 concurrent workers, and blob upload/download
// MB/s, each the median of `repetitions` runs. Returns the exit code.
int RunQueueBench(const QueueBenchOptions& options);

}  // namespace stitchlab::bench
