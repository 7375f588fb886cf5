// The sweep files the project ships (docs/sweep-files.md's example and docs/sweeps/) parse, run
// the whole pipeline, and share the jobs they are meant to share.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "proto/job_key.h"
#include "proto/names.h"
#include "proto/spec_validator.h"
#include "sweep/sweep_file.h"

namespace stitchlab {
namespace {

using ::testing::HasSubstr;
using ::testing::Pair;
using ::testing::UnorderedElementsAre;

const v1::StageSpec& StageOf(const v1::TrialSpec& trial, const std::string& name) {
  for (const v1::StageSpec& stage : trial.stages()) {
    if (stage.name() == name) return stage;
  }
  ADD_FAILURE() << "no stage " << name;
  return v1::StageSpec::default_instance();
}

// A path below the repository root, found from this file's location (tests/client/).
std::string RepoPath(const std::string& relative) {
  const std::string here = __FILE__;
  return here.substr(0, here.rfind('/') + 1) + "../../" + relative;
}

TEST(SweepFileTest, ReferenceExampleParses) {
  std::ifstream in(RepoPath("docs/sweep-files.md"));
  std::stringstream doc;
  doc << in.rdbuf();
  const std::string text = doc.str();
  const size_t begin = text.find("```yaml\n");
  ASSERT_NE(begin, std::string::npos);
  const size_t end = text.find("```", begin + 8);
  const absl::StatusOr<v1::SweepSpec> spec =
      ParseSweepText(text.substr(begin + 8, end - begin - 8), "sweep-files.md");
  ASSERT_TRUE(spec.ok()) << spec.status();
  ASSERT_EQ(spec->trials_size(), 24);
  EXPECT_EQ(spec->name(), "arch-compare");
  const v1::TrialSpec& last = spec->trials(23);
  EXPECT_EQ(last.params().at("train.model.architecture"), "unet");
  EXPECT_EQ(last.params().at("collect.seed"), "2");
  EXPECT_EQ(last.params().at("train.model.eqnet.depth"), "12");
  EXPECT_EQ(last.params_size(), 5);
  EXPECT_EQ(StageOf(last, "train").max_attempts(), 3);
  EXPECT_EQ(StageOf(last, "sample").spec().sample().sample().temperature(), 0.5);
}

// Every shipped sweep file (the demo, its calibration and the paper's experiments) expands, and
// every trial of a study file runs the pipeline collect → train → sample/analyze (the demo's
// calibration files only train and sample).
TEST(SweepFileTest, EveryShippedSweepFileParses) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(RepoPath("docs/sweeps"))) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const absl::StatusOr<v1::SweepSpec> spec = ParseSweepFile(entry.path().string());
    ASSERT_TRUE(spec.ok()) << spec.status();
    ASSERT_GT(spec->trials_size(), 0) << entry.path();
    const std::string file = entry.path().filename().string();
    if (file == "probe-demo.yaml" || file.rfind("demo-calibration", 0) == 0) continue;
    for (const v1::TrialSpec& trial : spec->trials()) {
      std::set<std::string> kinds;
      for (const v1::StageSpec& stage : trial.stages()) {
        kinds.insert(KindName(KindOf(stage.spec())));
      }
      EXPECT_EQ(kinds, (std::set<std::string>{"collect", "train", "sample", "analyze"}))
          << entry.path() << " trial " << trial.index();
    }
  }
  EXPECT_GE(files, 15);
}

// The ids of the jobs of one stage over all trials of a shipped sweep file.
std::set<std::string> StageJobIds(const std::string& file, const std::string& stage_name) {
  const absl::StatusOr<v1::SweepSpec> spec = ParseSweepFile(RepoPath("docs/sweeps/" + file));
  EXPECT_TRUE(spec.ok()) << file << ": " << spec.status();
  std::set<std::string> ids;
  if (!spec.ok()) return ids;
  for (const v1::TrialSpec& trial : spec->trials()) {
    for (const StageJob& job : TrialJobs(trial)) {
      if (job.stage->name() == stage_name) ids.insert(job.id);
    }
  }
  return ids;
}

size_t CountShared(const std::set<std::string>& a, const std::set<std::string>& b) {
  size_t shared = 0;
  for (const std::string& id : a) shared += b.count(id);
  return shared;
}

// The Maze 5×5 files write their stages alike, so a model trained for one experiment is reused by
// the others: a changed default in one file without the others would silently retrain.
TEST(SweepFileTest, MazeStudyFilesShareTheirTrainAndAnalyzeJobs) {
  const std::set<std::string> arch_train = StageJobIds("arch-compare-maze.yaml", "train");
  const std::set<std::string> arch_analyze = StageJobIds("arch-compare-maze.yaml", "analyze");
  ASSERT_EQ(arch_train.size(), 9u);  // 3 architectures × 3 seeds
  // Sampling steps and temperature vary the sample stage only: all their models are the
  // comparison's.
  for (const char* file : {"sampling-steps.yaml", "temperature.yaml"}) {
    const std::set<std::string> train = StageJobIds(file, "train");
    EXPECT_EQ(CountShared(train, arch_train), train.size()) << file;
    EXPECT_EQ(CountShared(StageJobIds(file, "analyze"), arch_analyze), train.size()) << file;
  }
  EXPECT_EQ(StageJobIds("sampling-steps.yaml", "train").size(), 3u);
  EXPECT_EQ(StageJobIds("temperature.yaml", "train").size(), 9u);
  // The ablations share their plain Eq-Net and U-Net variants (2 models × 3 seeds).
  for (const char* file :
       {"locality-vs-equivariance.yaml", "prediction-target.yaml", "time-form.yaml"}) {
    EXPECT_EQ(CountShared(StageJobIds(file, "train"), arch_train), 6u) << file;
  }
  // K = 0 of the Fourier-feature file is the comparison's plain Eq-Net (3 seeds).
  const std::set<std::string> fourier_train = StageJobIds("fourier-features.yaml", "train");
  EXPECT_EQ(fourier_train.size(), 9u);
  EXPECT_EQ(CountShared(fourier_train, arch_train), 3u);
  // The 10,000-step trials of the training-budget file are the Fourier file's Eq-Net + K = 8.
  const std::set<std::string> steps_train = StageJobIds("training-steps.yaml", "train");
  EXPECT_EQ(steps_train.size(), 6u);
  EXPECT_EQ(CountShared(steps_train, fourier_train), 3u);
  EXPECT_EQ(CountShared(StageJobIds("training-steps.yaml", "sample"),
                        StageJobIds("fourier-features.yaml", "sample")),
            3u);
  // The 5×5 data-scaling file's 50-demonstration point is the comparison's U-Net and the Fourier
  // file's Eq-Net + K = 8, seed 0 of each; its other sizes are new datasets, so new models.
  const std::set<std::string> scaling_train = StageJobIds("data-scaling-maze5.yaml", "train");
  EXPECT_EQ(scaling_train.size(), 10u);  // 2 architectures × 5 sizes
  EXPECT_EQ(CountShared(scaling_train, arch_train), 1u);
  EXPECT_EQ(CountShared(scaling_train, fourier_train), 1u);
  EXPECT_EQ(CountShared(StageJobIds("data-scaling-maze5.yaml", "sample"),
                        StageJobIds("fourier-features.yaml", "sample")),
            1u);
}

TEST(SweepFileTest, ProbeDemoFileParses) {
  const std::string path = RepoPath("docs/sweeps/probe-demo.yaml");
  const absl::StatusOr<v1::SweepSpec> spec = ParseSweepFile(path);
  ASSERT_TRUE(spec.ok()) << spec.status();
  EXPECT_EQ(spec->name(), "demo-probe");
  EXPECT_EQ(spec->source_path(), path);
  EXPECT_THAT(spec->source(), HasSubstr("synthetic probe jobs"));
  ASSERT_EQ(spec->trials_size(), 6);
  for (int i = 0; i < 6; ++i) {
    const v1::TrialSpec& trial = spec->trials(i);
    EXPECT_THAT(trial.params(), UnorderedElementsAre(Pair("probe.seed", absl::StrCat(i + 1))));
    ASSERT_EQ(trial.stages_size(), 1);
    EXPECT_EQ(trial.stages(0).name(), "probe");
    EXPECT_TRUE(trial.stages(0).depends_on().empty());
    const v1::ProbeConfig& probe = trial.stages(0).spec().probe().probe();
    EXPECT_EQ(probe.sleep_seconds(), 0.3);
    EXPECT_EQ(probe.steps(), 3);
    EXPECT_EQ(probe.blob_bytes(), 4096);
    EXPECT_EQ(probe.seed(), uint64_t(i + 1));
  }
}

// The analyze job's locality values go by their result names everywhere (docs/architecture.md,
// "The study's jobs"): no doc or sweep header speaks of a "locality integral" or the old
// locality_mean, which a reader could not match to a column.
TEST(SweepFileTest, DocsNameTheLocalityQuantitiesAsTheResultValuesDo) {
  std::vector<std::filesystem::path> files = {RepoPath("README.md")};
  for (const char* folder : {"docs", "docs/sweeps"}) {
    for (const auto& entry : std::filesystem::directory_iterator(RepoPath(folder))) {
      const std::string ext = entry.path().extension().string();
      if (ext == ".md" || ext == ".yaml") files.push_back(entry.path());
    }
  }
  ASSERT_GT(files.size(), 20u);
  int named = 0;
  for (const std::filesystem::path& file : files) {
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    std::string lower = text.str();
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    EXPECT_FALSE(std::regex_search(lower, std::regex("locality[\\s#]+integral"))) << file;
    EXPECT_EQ(lower.find("locality_mean"), std::string::npos) << file;
    named += lower.find("locality_integral") != std::string::npos;
  }
  EXPECT_GT(named, 5);
}

}  // namespace
}  // namespace stitchlab
