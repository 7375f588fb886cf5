// The `stitchlab` command line against a real coordinator and worker: exit codes, error
// messages, result formats, blob download, and the demo.
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "absl/strings/str_split.h"
#include "common/sha256.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "testing/cluster.h"

namespace stitchlab {
namespace {

using testing::Cluster;
using ::testing::HasSubstr;
using ::testing::Not;

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    cluster_.StartCoordinator(/*lease_seconds=*/10);
    cluster_.StartWorker("cli-worker");
  }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_.File(name)) << text;
    return dir_.File(name);
  }
  // What NumPy reads from an exported dataset: "states shape, successes, primitives shape".
  std::string NumpyShapes(const std::string& npz) {
    std::ofstream(dir_.File("check.py"))
        << "import numpy as np\nd = np.load('" << npz << "')\n"
        << "print(d['states'].shape, int(d['succeeded'].sum()), d['primitives'].shape)\n";
    FILE* pipe = popen(("/usr/bin/python3 " + dir_.File("check.py") + " 2>&1").c_str(), "r");
    char buffer[256] = {0};
    std::string printed;
    while (pipe && fgets(buffer, sizeof(buffer), pipe)) printed += buffer;
    if (pipe) pclose(pipe);
    return printed;
  }
  testing::TempDir dir_;
  Cluster cluster_{dir_};
};

constexpr char kSweep[] = R"(name: cli
stages:
  probe: {kind: probe, sleep_seconds: 0.05, blob_bytes: 100}
parameters:
  probe.seed: {values: [1, 2, 3, 4]}
)";

TEST_F(CliTest, SubmitWatchResultsAndBlobDownload) {
  std::string out;
  ASSERT_EQ(cluster_.RunCli({"sweep", "submit", Write("cli.yaml", kSweep), "--watch"}, &out), 0)
      << out;
  EXPECT_THAT(out, HasSubstr("4 trials, 4 new jobs"));
  EXPECT_THAT(out, HasSubstr("succeeded: 4/4 succeeded"));

  ASSERT_EQ(cluster_.RunCli({"--format", "csv", "results", "cli", "--filter", "probe.seed>=3",
                             "--order-by", "-probe.seed"},
                            &out),
            0);
  std::vector<std::string> lines = absl::StrSplit(out, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 3u) << out;
  EXPECT_EQ(lines[0], "trial,stage,job,state,probe.seed,resumed_from,steps_run,value");
  EXPECT_THAT(lines[1], HasSubstr(",succeeded,4,"));
  EXPECT_THAT(lines[2], HasSubstr(",succeeded,3,"));

  ASSERT_EQ(cluster_.RunCli({"--format", "json", "results", "cli"}, &out), 0);
  EXPECT_THAT(out, HasSubstr("\"probe.seed\": 1"));

  ASSERT_EQ(cluster_.RunCli({"--format", "json", "jobs", "describe", lines[1].substr(8, 16)}, &out),
            0)
      << out;
  const size_t at = out.find("\"probe\": \"");
  ASSERT_NE(at, std::string::npos) << out;
  const std::string digest = out.substr(at + 10, 64);
  const std::string file = dir_.File("probe.bin");
  ASSERT_EQ(cluster_.RunCli({"blob", "get", digest, "-o", file}, &out), 0) << out;
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(bytes.size(), 100u);
  EXPECT_EQ(Sha256Hex(bytes), digest);
}

// Validating several files lists every stage's job and counts the work once, across files and
// against what the coordinator already stores.
TEST_F(CliTest, ValidateCountsJobsSharedAcrossFilesAndStoredAlready) {
  std::string out;
  const std::string first = Write("first.yaml", kSweep);  // probe seeds 1-4
  const std::string second = Write("second.yaml", R"(name: second
stages:
  probe: {kind: probe, sleep_seconds: 0.05, blob_bytes: 100}
parameters:
  probe.seed: {values: [3, 4, 5]}
)");
  ASSERT_EQ(cluster_.RunCli({"sweep", "submit", first, "--watch"}, &out), 0) << out;
  ASSERT_EQ(cluster_.RunCli({"sweep", "validate", first, second}, &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("4 distinct jobs: 4 probe\n"));
  EXPECT_THAT(out, HasSubstr("3 distinct jobs: 3 probe\n"));
  EXPECT_THAT(out, HasSubstr("2 files together: 7 trials, 5 distinct jobs: 5 probe\n"));
  EXPECT_THAT(out, HasSubstr("first.yaml: 4 distinct jobs, 4 of them stored already"));
  EXPECT_THAT(out, HasSubstr("second.yaml: 3 distinct jobs, 2 of them stored already"));
  // The job ids listed are the coordinator's.
  ASSERT_EQ(cluster_.RunCli({"--format", "csv", "results", "cli"}, &out), 0);
  std::vector<std::string> lines = absl::StrSplit(out, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 5u) << out;
  const std::string id = lines[1].substr(lines[1].find(",probe,") + 7, 16);
  ASSERT_EQ(cluster_.RunCli({"sweep", "validate", first}, &out), 0);
  EXPECT_THAT(out, HasSubstr("  job " + id + "\n"));
}

// `--set` runs a committed file with values changed; the stored sweep keeps the file's text and
// its overrides, and `sweep spec` prints the command that submits it again.
TEST_F(CliTest, OverridesAreAppliedRecordedAndPrintedBack) {
  std::string out;
  const std::string file = Write("cli.yaml", kSweep);
  ASSERT_EQ(cluster_.RunCli(
                {"sweep", "submit", file, "--set", "probe.blob_bytes=300", "--set",
                 "parameters.probe.seed={values: [7, 8]}", "--set", "name=cli-set", "--watch"},
                &out),
            0)
      << out;
  EXPECT_THAT(out, HasSubstr("sweep 1 (cli-set): 2 trials, 2 new jobs"));
  ASSERT_EQ(cluster_.RunCli({"sweep", "spec", "cli-set"}, &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("# regenerate: stitchlab sweep submit " + file +
                             " --set 'probe.blob_bytes=300' --set 'parameters.probe.seed={values: "
                             "[7, 8]}' --set 'name=cli-set'\n"));
  EXPECT_THAT(out, HasSubstr(kSweep));  // the file's own text, unedited
  // The overrides took effect: the probes' seeds and blob sizes.
  ASSERT_EQ(cluster_.RunCli({"--format", "csv", "results", "cli-set"}, &out), 0);
  EXPECT_THAT(out, HasSubstr(",succeeded,7,"));
  EXPECT_THAT(out, HasSubstr(",succeeded,8,"));
  const std::string job = out.substr(out.find(",probe,") + 7, 16);
  ASSERT_EQ(cluster_.RunCli({"--format", "json", "jobs", "describe", job}, &out), 0);
  EXPECT_THAT(out, HasSubstr("\"blob_bytes\": 300"));
  // A bad override is refused before anything is submitted, naming the argument.
  EXPECT_NE(cluster_.RunCli({"sweep", "submit", file, "--set", "probe.blob_bytes"}, &out), 0);
  EXPECT_THAT(out, HasSubstr("--set probe.blob_bytes: expected PATH=VALUE"));
  EXPECT_NE(cluster_.RunCli({"sweep", "submit", file, "--set", "probe.seed=3"}, &out), 0);
  EXPECT_THAT(out, HasSubstr("parameters sweeps probe.seed"));
  ASSERT_EQ(cluster_.RunCli({"sweep", "list"}, &out), 0);
  EXPECT_THAT(out, Not(HasSubstr(" cli ")));
}

TEST_F(CliTest, BadInputGetsClearErrorsAndExitCodes) {
  std::string out;
  const std::string bad = Write("bad.yaml", "name: bad\nstages:\n  p: {kind: probe, steps: -3}\n");
  EXPECT_EQ(cluster_.RunCli({"sweep", "validate", bad}, &out), 1);
  EXPECT_THAT(out, HasSubstr("bad.yaml:3:"));
  EXPECT_THAT(out, HasSubstr("p.steps"));

  EXPECT_EQ(cluster_.RunCli({"sweep", "list"}, &out, "wrong-token-0123456789"), 1);
  EXPECT_THAT(out, HasSubstr("UNAUTHENTICATED"));

  EXPECT_EQ(cluster_.RunCli({"results", "no-such-sweep"}, &out), 1);
  EXPECT_THAT(out, HasSubstr("sweep 'no-such-sweep' not found"));

  EXPECT_EQ(cluster_.RunCli({"jobs", "list", "--state", "sleeping"}, &out), 1);
  EXPECT_THAT(out, HasSubstr("--state: 'sleeping'"));

  // A sweep whose job fails for good: watch ends with exit code 3 and names the failure.
  const std::string failing =
      Write("fail.yaml", "name: doomed\nstages:\n  p: {kind: probe, fail_permanently: true}\n");
  EXPECT_EQ(cluster_.RunCli({"sweep", "submit", failing, "--watch"}, &out), 3) << out;
  EXPECT_THAT(out, HasSubstr("told to fail permanently"));
}

TEST_F(CliTest, CancellingASweepStopsItsHangingJobAndFreesTheWorker) {
  std::string out;
  const std::string hang =
      Write("hang.yaml",
            "name: hang\nstages:\n  p: {kind: probe, hang: true}\n  q: {kind: probe, after: p}\n");
  ASSERT_EQ(cluster_.RunCli({"sweep", "submit", hang}, &out), 0) << out;
  for (int i = 0; i < 100 && out.find("leased") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    cluster_.RunCli({"jobs", "list", "--sweep", "hang"}, &out);
  }
  ASSERT_THAT(out, HasSubstr("leased"));
  // `sweep status` counts p as running and q, which waits for it, as waiting; --state takes
  // those words as well as the states' own names.
  ASSERT_EQ(cluster_.RunCli({"jobs", "list", "--sweep", "hang", "--state", "running"}, &out), 0);
  EXPECT_THAT(out, HasSubstr(" leased "));
  EXPECT_THAT(out, Not(HasSubstr(" pending ")));
  ASSERT_EQ(cluster_.RunCli({"jobs", "list", "--sweep", "hang", "--state", "waiting"}, &out), 0);
  EXPECT_THAT(out, HasSubstr(" pending "));
  EXPECT_THAT(out, Not(HasSubstr(" leased ")));
  // `sweep priority` moves the waiting job q only (a negative priority is a value, not an
  // option).
  ASSERT_EQ(cluster_.RunCli({"sweep", "priority", "hang", "-3"}, &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("sweep hang: 1 waiting job moved to priority -3"));
  ASSERT_EQ(
      cluster_.RunCli({"--format", "json", "jobs", "list", "--sweep", "hang", "--state", "waiting"},
                      &out),
      0);
  EXPECT_THAT(out, HasSubstr("\"priority\": -3"));
  EXPECT_EQ(cluster_.RunCli({"sweep", "priority", "hang", "2000"}, &out), 1);
  EXPECT_THAT(out, HasSubstr("priority: must be in [-1000, 1000], got 2000"));
  ASSERT_EQ(cluster_.RunCli({"sweep", "cancel", "hang"}, &out), 0);
  EXPECT_THAT(out, HasSubstr("2 jobs cancelled"));
  // The worker learns of it from its next heartbeat (every 10/3 s) and takes the next sweep.
  ASSERT_EQ(cluster_.RunCli({"sweep", "submit", Write("next.yaml", kSweep), "--watch"}, &out), 0)
      << out;
  ASSERT_EQ(cluster_.RunCli({"sweep", "status", "hang"}, &out), 0);
  EXPECT_THAT(out, HasSubstr("2 cancelled"));
}

TEST_F(CliTest, CollectJobsRecordMazeDatasetsThatExportToNumpy) {
  std::string out;
  const std::string sweep = Write("collect.yaml", R"(name: collect
stages:
  maze: {kind: collect, task: {kind: maze, maze: {size: 5}}, count: 20, seed: 3}
  gc: {kind: collect, task: {kind: maze_gc}, count: 10, seed: 3}
)");
  ASSERT_EQ(cluster_.RunCli({"sweep", "submit", sweep, "--watch"}, &out), 0) << out;
  ASSERT_EQ(cluster_.RunCli({"--format", "csv", "results", "collect", "--order-by", "stage"}, &out),
            0);
  std::vector<std::string> lines = absl::StrSplit(out, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 3u) << out;
  EXPECT_EQ(lines[0],
            "trial,stage,job,state,distinct_paths,evaluation_pairs,success_rate,trajectories");
  // Maze-GC: 20 border intersections × 4 corners + 10 corner walks × 4 mirrorings.
  EXPECT_THAT(lines[1], HasSubstr(",gc,"));
  EXPECT_THAT(lines[1], HasSubstr(",1,120"));
  EXPECT_THAT(lines[2], HasSubstr(",maze,"));
  EXPECT_THAT(lines[2], HasSubstr(",,1,20"));  // no evaluation pairs; all 20 succeeded.

  const std::string job = lines[2].substr(lines[2].find(",maze,") + 6, 16);
  ASSERT_EQ(cluster_.RunCli({"--format", "json", "jobs", "describe", job}, &out), 0) << out;
  const size_t at = out.find("\"dataset\": \"");
  ASSERT_NE(at, std::string::npos) << out;
  const std::string npz = dir_.File("maze.npz");
  ASSERT_EQ(cluster_.RunCli({"dataset", "export", out.substr(at + 12, 64), "-o", npz}, &out), 0)
      << out;
  EXPECT_THAT(out, HasSubstr("20 trajectories, state_dim 2"));
  EXPECT_THAT(NumpyShapes(npz), HasSubstr("(20, 501, 2) 20 (20, 36)"));
}

// Manipulation datasets come out of the service the same way: Block-Stack with its 36
// (colour, level) primitives, Lights with its 16 lights, as NumPy arrays.
TEST_F(CliTest, CollectJobsRecordManipulationDatasetsThatExportToNumpy) {
  std::string out;
  const std::string sweep = Write("manipulation.yaml", R"(name: manipulation
stages:
  stack: {kind: collect, task: {kind: block_stack}, count: 2, seed: 1}
  lights: {kind: collect, task: {kind: lights, presses: 3}, count: 4, seed: 1}
)");
  ASSERT_EQ(cluster_.RunCli({"sweep", "submit", sweep, "--watch"}, &out), 0) << out;
  ASSERT_EQ(
      cluster_.RunCli({"--format", "csv", "results", "manipulation", "--order-by", "stage"}, &out),
      0);
  std::vector<std::string> lines = absl::StrSplit(out, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 3u) << out;
  EXPECT_EQ(lines[0], "trial,stage,job,state,distinct_paths,success_rate,trajectories");
  EXPECT_THAT(lines[1], HasSubstr(",lights,"));
  EXPECT_THAT(lines[1], HasSubstr(",succeeded,4,1,4"));  // 4 distinct sets of lights, all lit.
  EXPECT_THAT(lines[2], HasSubstr(",stack,"));
  EXPECT_THAT(lines[2], HasSubstr(",succeeded,2,1,2"));

  for (const auto& [stage, shape] : {std::pair{std::string(",stack,"), "(2, 1201, 4) 2 (2, 36)"},
                                     std::pair{std::string(",lights,"), "(4, 501, 4) 4 (4, 16)"}}) {
    const std::string& line = stage == ",stack," ? lines[2] : lines[1];
    const std::string job = line.substr(line.find(stage) + stage.size(), 16);
    ASSERT_EQ(cluster_.RunCli({"--format", "json", "jobs", "describe", job}, &out), 0) << out;
    const size_t at = out.find("\"dataset\": \"");
    ASSERT_NE(at, std::string::npos) << out;
    const std::string npz = dir_.File(job + ".npz");
    ASSERT_EQ(cluster_.RunCli({"dataset", "export", out.substr(at + 12, 64), "-o", npz}, &out), 0)
        << out;
    EXPECT_THAT(out, HasSubstr("state_dim 4"));
    EXPECT_THAT(NumpyShapes(npz), HasSubstr(shape)) << stage;
  }
}

// The end-to-end study: `stitchlab demo --sweep` starts a real coordinator and worker on
// loopback, runs collect → train → sample + analyze for two architectures, queries the results
// back over gRPC and writes the report.
TEST(DemoTest, TinyStudyRunsEndToEndAndWritesTheReport) {
  testing::TempDir dir;
  const std::string log = dir.File("demo.log");
  const std::string here = __FILE__;
  const std::string sweep = here.substr(0, here.rfind('/')) + "/../testdata/tiny-study.yaml";
  const auto start = std::chrono::steady_clock::now();
  auto demo = client::ChildProcess::Start(
      {STITCHLAB_CLI, "demo", "--dir", dir.File("demo"), "--threads", "1", "--sweep", sweep}, log);
  ASSERT_TRUE(demo.ok());
  ASSERT_EQ(demo->Wait(240'000).value_or(-1), 0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ifstream in(log);
  const std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // One collect job serves both trials: 1 + 2 × (train, sample, analyze).
  EXPECT_THAT(out, HasSubstr("succeeded: 7/7 succeeded")) << out;

  // Not a terminal: no redrawn bar, a line per state change (each of the 7 jobs changes state at
  // most 3 times: pending → ready → leased → succeeded; plus the first line), and per running job
  // (the demo's worker runs two at a time) at most one line per 30 s.
  EXPECT_EQ(out.find('\r'), std::string::npos);
  int state_lines = 0, job_lines = 0;
  std::string previous;
  const std::vector<std::string> lines = absl::StrSplit(out, '\n', absl::SkipEmpty());
  for (const std::string& line : lines) {
    if (line.rfind("[", 0) == 0) {
      ++state_lines;
      EXPECT_NE(line, previous) << "a repeated line is not a state change";
      previous = line;
    } else if (line.rfind("  ", 0) == 0 && line.find(" step ") != std::string::npos) {
      ++job_lines;
    }
  }
  EXPECT_GE(state_lines, 3) << out;
  EXPECT_LE(state_lines, 1 + 3 * 7) << out;
  EXPECT_LE(job_lines, 2 * static_cast<int>(seconds / 30) + 7) << out;
  EXPECT_THAT(out, HasSubstr("1 worker (2 jobs at once, 1 thread each)"));
  EXPECT_THAT(out, HasSubstr("what this run measured:\n"));
  EXPECT_THAT(out, HasSubstr("So this run "));
  EXPECT_THAT(out, HasSubstr("wall time "));
  EXPECT_THAT(out, HasSubstr("training ran at "));
  EXPECT_THAT(out, HasSubstr("database: " + dir.File("demo") + "/demo-"));
  const size_t table = out.find("per configuration");
  ASSERT_NE(table, std::string::npos) << out;
  EXPECT_NE(out.find("eqnet", table), std::string::npos);
  EXPECT_NE(out.find("unet", table), std::string::npos);

  const size_t at = out.find("report: ");
  ASSERT_NE(at, std::string::npos);
  const std::string report = out.substr(at + 8, out.find('\n', at) - at - 8);
  std::ifstream md_in(report);
  const std::string md((std::istreambuf_iterator<char>(md_in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(md, HasSubstr("# Sweep `tiny-study`"));
  EXPECT_THAT(md, HasSubstr("| eqnet | 1 |"));
  EXPECT_THAT(md, HasSubstr("| unet | 1 |"));
  const std::string folder = report.substr(0, report.rfind('/'));
  for (const char* figure : {"outcomes.png", "memorization.png", "loss.png",
                             "receptive-field-0.png", "receptive-field-1.png", "rollouts-0.png"}) {
    EXPECT_THAT(md, HasSubstr(std::string("](") + figure + ")")) << figure;
    std::ifstream png(folder + "/" + figure, std::ios::binary);
    char signature[4] = {0};
    png.read(signature, 4);
    EXPECT_EQ(std::string(signature + 1, 3), "PNG") << figure;
  }
  EXPECT_THAT(md, HasSubstr("| model | seeds | completion |"));
  EXPECT_THAT(md, HasSubstr("| locality_integral |"));
  EXPECT_THAT(md, HasSubstr("Brightness: |∂x̂0[centre]/∂x_t[j]|"));
  EXPECT_THAT(md, Not(HasSubstr("x_next")));

  // The printed follow-up starts a coordinator on a free port and queries the stored results.
  const size_t query = out.find("query it again");
  ASSERT_NE(query, std::string::npos) << out;
  std::vector<std::string> commands = absl::StrSplit(out.substr(query), '\n');
  ASSERT_GE(commands.size(), 4u);
  std::ofstream(dir.File("query.sh"))
      << "set -e\n"
      << commands[1] << "\ncoordinator=$!\n"
      << commands[2] << "\n"
      << commands[3] << " > " << dir.File("query.out") << "\nkill $coordinator\n";
  EXPECT_THAT(out, Not(HasSubstr("7070")));
  ASSERT_EQ(std::system(("timeout 60 bash " + dir.File("query.sh")).c_str()), 0) << out;
  std::ifstream query_in(dir.File("query.out"));
  const std::string results((std::istreambuf_iterator<char>(query_in)),
                            std::istreambuf_iterator<char>());
  EXPECT_THAT(results, HasSubstr("succeeded")) << results;
  EXPECT_THAT(results, HasSubstr("eqnet")) << results;
}

// A verb group without its verb lists the verbs, one line each, as --help does.
TEST(CliUsageTest, AGroupWithoutAVerbListsItsVerbs) {
  testing::TempDir dir;
  const std::string log = dir.File("usage.log");
  for (const std::vector<std::string>& args : {std::vector<std::string>{STITCHLAB_CLI, "sweep"},
                                               std::vector<std::string>{STITCHLAB_CLI}}) {
    auto cli = client::ChildProcess::Start(args, log);
    ASSERT_TRUE(cli.ok());
    EXPECT_EQ(cli->Wait(10'000).value_or(-1), 1);
    std::ifstream in(log);
    const std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_THAT(out, Not(HasSubstr("A subcommand is required"))) << out;
    if (args.size() == 2) {
      for (const char* verb : {"submit", "validate", "list", "status", "watch", "cancel"}) {
        EXPECT_THAT(out, ::testing::ContainsRegex(std::string("\n  ") + verb + " +[a-z]"))
            << verb << "\n"
            << out;
      }
    } else {
      for (const char* verb : {"sweep", "jobs", "results", "report", "demo"}) {
        EXPECT_THAT(out, ::testing::ContainsRegex(std::string("\n  ") + verb + " +[a-z]"))
            << verb << "\n"
            << out;
      }
    }
  }
}

}  // namespace
}  // namespace stitchlab
