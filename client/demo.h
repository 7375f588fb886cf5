#pragma once

#include <string>
#include <vector>

namespace stitchlab::client {

struct DemoOptions {
  std::string dir = "stitchlab-demo";  // database, tokens, logs and the sweep file go here.
  // One worker running `slots` jobs at once with `threads` threads each: on two cores the two
  // train jobs side by side, one thread each, are the fastest way through the study.
  int threads = 1;
  int slots = 2;
  std::string sweep_file;              // empty: the embedded demo study (docs/sweeps/demo.yaml).
  std::vector<std::string> overrides;  // --set PATH=VALUE, applied to the sweep file
  std::string progress = "auto";       // as CliContext::progress.
  // Serve the web dashboard on this HOST:PORT while the demo runs and, after it, until Ctrl-C;
  // empty: no dashboard.
  std::string ui_listen;
};

// The embedded default: starts stitchlabd on a fresh SQLite file and one stitchlab-worker as
// child processes, submits the demo study (or `sweep_file`), shows its progress, writes the
// report (DIR/report-STAMP/report.md), prints the table per configuration, what each
// configuration did (report/verdict.h: computed from the results), its wall time and training
// rates, stops both processes and says where the database is; with `ui_listen`, the coordinator
// also serves the dashboard and keeps serving it after the demo until SIGINT or SIGTERM. Returns
// the exit code.
int RunDemo(const DemoOptions& options);

}  // namespace stitchlab::client
