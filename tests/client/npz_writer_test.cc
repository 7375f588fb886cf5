#include "client/npz_writer.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "testing/temp_dir.h"

namespace stitchlab::client {
namespace {

// Runs Debian's Python with NumPy on `script` and returns what it printed.
std::string Python(const std::string& script, const testing::TempDir& dir) {
  const std::string file = dir.File("check.py");
  std::ofstream(file) << script;
  const std::string command = "/usr/bin/python3 " + file + " 2>&1";
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[256];
  while (pipe && fgets(buffer, sizeof(buffer), pipe)) out += buffer;
  if (pipe) pclose(pipe);
  return out;
}

TEST(NpzWriterTest, NumpyLoadsTheDatasetArrays) {
  testing::TempDir dir;
  v1::Dataset dataset;
  dataset.set_state_dim(2);
  dataset.set_primitive_universe(4);
  auto* a = dataset.add_trajectories();
  a->set_length(3);
  for (float v : {0.f, 1.f, 2.f, 3.f, 4.f, 5.f}) a->add_states(v);
  a->add_primitives(0);
  a->add_primitives(3);
  a->set_succeeded(true);
  auto* b = dataset.add_trajectories();
  b->set_length(2);
  for (float v : {-1.f, -2.f, -3.f, -4.f}) b->add_states(v);
  b->add_primitives(1);
  b->set_goal(7);
  const std::string path = dir.File("data.npz");
  ASSERT_TRUE(WriteDatasetNpz(dataset, path).ok());
  const std::string out = Python(
      "import numpy as np\n"
      "d = np.load('" +
          path +
          "')\n"
          "print(sorted(d.files))\n"
          "print(d['states'].shape, d['states'].dtype, d['states'][1].tolist())\n"
          "print(d['lengths'].tolist(), d['succeeded'].tolist(), d['goal'].tolist())\n"
          "print(d['primitives'].astype(int).tolist())\n",
      dir);
  EXPECT_THAT(out, ::testing::HasSubstr(
                       "['goal', 'lengths', 'primitives', 'start', 'states', 'succeeded']"));
  // The shorter trajectory is padded with its last state.
  EXPECT_THAT(out,
              ::testing::HasSubstr("(2, 3, 2) float32 [[-1.0, -2.0], [-3.0, -4.0], [-3.0, -4.0]]"));
  EXPECT_THAT(out, ::testing::HasSubstr("[3, 2] [True, False] [0, 7]"));
  EXPECT_THAT(out, ::testing::HasSubstr("[[1, 0, 0, 1], [0, 1, 0, 0]]"));
}

TEST(NpzWriterTest, InconsistentDatasetIsRefused) {
  testing::TempDir dir;
  v1::Dataset dataset;
  dataset.set_state_dim(2);
  dataset.add_trajectories()->set_length(3);  // no states
  EXPECT_TRUE(absl::IsDataLoss(WriteDatasetNpz(dataset, dir.File("x.npz"))));
}

}  // namespace
}  // namespace stitchlab::client
