#pragma once

namespace stitchlab::bench {

struct DashboardBenchOptions {
  int jobs = 100'000;
  int repetitions = 5;
};

// Starts an in-process coordinator with the dashboard on a fresh SQLite file, fills it with one
// sweep of `jobs` finished probe jobs (each with a result) and a second small sweep, signs in
// over HTTP and prints, per page, the median and worst answer time of `repetitions` requests
// (the first request of a sweep page, which computes its report, apart), with `target
// dashboard_PAGE_ms VALUE` lines. Returns the exit code.
int RunDashboardBench(const DashboardBenchOptions& options);

}  // namespace stitchlab::bench
