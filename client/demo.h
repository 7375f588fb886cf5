#pragma once

#include <string>

namespace stitchlab::client {

struct DemoOptions {
  std::string dir = "stitchlab-demo";  // database, tokens, logs and the sweep file go here.
  int threads = 2;
};

// The embedded default: starts stitchlabd on a fresh SQLite file and one stitchlab-worker as
// child processes, submits the demo sweep, shows its progress, prints the result table, stops
// both processes and says where the database is. Returns the exit code.
int RunDemo(const DemoOptions& options);

}  // namespace stitchlab::client
