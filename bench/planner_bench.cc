#include "bench/planner_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "bench/op_profile.h"
#include "bench/planner_cases.h"
#include "bench/roofline.h"
#include "worker/planner/analysis/flop_count.h"
#include "worker/planner/diffusion/diffusion.h"
#include "worker/planner/models/model_factory.h"
#include "worker/planner/precision.h"
#include "worker/planner/train/trainer.h"

namespace stitchlab::bench {
namespace {

using planner::Kernels;

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

template <typename F>
double RatePerSecond(int repetitions, int per_run, F&& run) {
  run();  // warm-up: allocator, oneDNN primitives, packed weights.
  std::vector<double> rates;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < per_run; ++i) run();
    rates.push_back(
        per_run / std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return Median(rates);
}

struct ReferenceRate {
  double train = 0, forward = 0;
};
using ReferenceRates = std::map<std::pair<std::string, int>, ReferenceRate>;

// The JSON lines of bench/python_reference/reference_bench.py, keyed by (model, threads).
absl::StatusOr<ReferenceRates> ParseReference(std::istream& in, const std::string& origin) {
  static const std::regex line_pattern(
      R"re("model": "([^"]+)", "threads": (\d+),.*"train": ([0-9.eE+-]+), "forward": ([0-9.eE+-]+))re");
  ReferenceRates rates;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::smatch m;
    if (!std::regex_search(line, m, line_pattern)) {
      return absl::InvalidArgumentError(
          absl::StrCat(origin, ":", number, ": not a reference_bench.py line: ", line));
    }
    rates[{m[1].str(), std::stoi(m[2].str())}] = {std::stod(m[3].str()), std::stod(m[4].str())};
  }
  return rates;
}

absl::StatusOr<ReferenceRates> RunPythonPeer(const PlannerBenchOptions& options) {
  const std::string command =
      absl::StrCat("/usr/bin/python3 ", options.source_dir,
                   "/bench/python_reference/reference_bench.py --repetitions ", options.repetitions,
                   " --only '", options.only, "'");
  std::fprintf(stderr, "bench: running the Python peer: %s\n", command.c_str());
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return absl::InternalError("bench: cannot start " + command);
  std::string output;
  char buffer[4096];
  for (size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) output.append(buffer, n);
  if (pclose(pipe) != 0) {
    return absl::FailedPreconditionError(
        "bench: the Python peer failed (Debian's python3-torch installed?): " + command);
  }
  std::istringstream in(output);
  return ParseReference(in, "python peer");
}

// A trainer as a train job runs one (window sampling, loss, backward, AdamW, EMA) on random
// walks, with seed-0 weights, with the job's compute choices (worker/study/train_runner.cc): on
// the fast path the fused update and, where they pay (or as `data_parallel` forces),
// data-parallel steps; on the reference path neither.
absl::StatusOr<std::unique_ptr<planner::Trainer>> BenchTrainer(const PlannerCase& c,
                                                               Kernels kernels, bool bf16,
                                                               const std::string& data_parallel) {
  planner::ModelOptions model_options = c.model;
  model_options.kernels = kernels;
  auto model = planner::MakeSeededDenoiser(model_options, c.state_dim, c.horizon, 0);
  if (!model.ok()) return model.status();
  torch::manual_seed(1);
  std::vector<torch::Tensor> walks;
  for (int i = 0; i < 8; ++i) {
    walks.push_back(torch::randn({c.horizon + 64, c.state_dim}).cumsum(0));
  }
  planner::TrainOptions options;
  options.steps = 1'000'000;  // the learning rate barely moves while timed
  options.batch_size = c.train_batch;
  options.horizon = c.horizon;
  options.skip = 1;
  auto trainer = planner::Trainer::Create(*std::move(model), "bench", walks, {}, options);
  if (trainer.ok()) {
    const bool fast = kernels == Kernels::kFast;
    const bool shares = data_parallel == "auto"
                            ? planner::DataParallelPays(model_options, c.state_dim)
                            : fast && data_parallel == "on";
    (*trainer)->SetCompute(bf16, shares, fast);
  }
  return trainer;
}

// One timed configuration's figures.
struct Figures {
  double train = 0, forward = 0;  // steps/s, calls/s
};

struct Row {
  int threads;
  bool bf16;
  Kernels kernels;
};

std::string Label(const Row& row) {
  return absl::StrCat(row.threads, "t ", row.bf16 ? "bf16" : "f32 ",
                      row.kernels == Kernels::kFast ? " fast" : " ref");
}

class Bench {
 public:
  explicit Bench(const PlannerBenchOptions& options) : options_(options) {}

  int Run();

 private:
  // Times one case on one row; the model is rebuilt from seed 0 for each kernels choice.
  absl::StatusOr<Figures> Time(const PlannerCase& c, const Row& row);
  // Prints where one thread's train step spends its time, per LibTorch op (self time).
  absl::Status Profile(const PlannerCase& c, Kernels kernels, bool bf16);
  void Target(const std::string& key, double value) { targets_.emplace_back(key, value); }

  PlannerBenchOptions options_;
  Roofline roofline_;
  std::vector<std::pair<std::string, double>> targets_;
};

absl::StatusOr<Figures> Bench::Time(const PlannerCase& c, const Row& row) {
  torch::set_num_threads(row.threads);
  absl::StatusOr<std::unique_ptr<planner::Trainer>> trainer =
      BenchTrainer(c, row.kernels, row.bf16, options_.data_parallel);
  if (!trainer.ok()) return trainer.status();
  planner::DenoiserImpl& model = *(*trainer)->model();
  absl::Status failed;
  Figures f;
  f.train = RatePerSecond(options_.repetitions, options_.train_steps, [&] {
    if (absl::StatusOr<double> loss = (*trainer)->Step(); !loss.ok()) failed = loss.status();
  });
  if (!failed.ok()) return failed;
  torch::manual_seed(2);
  const torch::Tensor noisy = torch::randn({c.forward_batch, c.horizon, c.state_dim});
  const torch::Tensor t = torch::full({c.forward_batch}, 500.0);
  model.eval();
  f.forward = RatePerSecond(options_.repetitions, options_.forward_calls, [&] {
    torch::InferenceMode inference;
    planner::ScopedBf16Compute compute(row.bf16);
    model.forward(noisy, t);
  });
  return f;
}

absl::Status Bench::Profile(const PlannerCase& c, Kernels kernels, bool bf16) {
  torch::set_num_threads(1);
  absl::StatusOr<std::unique_ptr<planner::Trainer>> trainer =
      BenchTrainer(c, kernels, bf16, options_.data_parallel);
  if (!trainer.ok()) return trainer.status();
  absl::Status failed;
  const auto step = [&] {
    if (absl::StatusOr<double> loss = (*trainer)->Step(); !loss.ok()) failed = loss.status();
  };
  step();
  constexpr int kSteps = 5;
  const OpProfile profile = ProfileOps([&] {
    for (int i = 0; i < kSteps; ++i) step();
  });
  if (!failed.ok()) return failed;
  std::printf("  profile, %s path%s, 1 thread: %.1f ms per train step\n",
              kernels == Kernels::kFast ? "fast" : "reference", bf16 ? ", BF16 compute" : "",
              1e3 * profile.total_seconds / kSteps);
  double shown = 0;
  for (size_t i = 0; i < profile.ops.size() && i < 14; ++i) {
    const OpTime& op = profile.ops[i];
    shown += op.seconds;
    std::printf("    %-44s %6.1f%% %8.2f ms %6d calls\n", op.name.c_str(),
                100 * op.seconds / profile.total_seconds, 1e3 * op.seconds / kSteps,
                op.calls / kSteps);
  }
  const double rest = profile.total_seconds - profile.other_seconds - shown;
  std::printf("    %-44s %6.1f%% %8.2f ms\n", "(other LibTorch ops)",
              100 * rest / profile.total_seconds, 1e3 * rest / kSteps);
  std::printf("    %-44s %6.1f%% %8.2f ms\n", "(outside LibTorch ops: fast-path kernels, glue)",
              100 * profile.other_seconds / profile.total_seconds,
              1e3 * profile.other_seconds / kSteps);
  return absl::OkStatus();
}

int Bench::Run() {
  absl::StatusOr<std::vector<PlannerCase>> cases = PlannerCases(options_.sweeps);
  if (!cases.ok()) {
    std::fprintf(stderr, "bench: %s\n", cases.status().ToString().c_str());
    return 1;
  }
  ReferenceRates python;
  if (!options_.reference.empty()) {
    std::ifstream in(options_.reference);
    if (!in) {
      std::fprintf(stderr, "bench: --reference: cannot read %s\n", options_.reference.c_str());
      return 1;
    }
    auto read = ParseReference(in, options_.reference);
    if (!read.ok()) {
      std::fprintf(stderr, "bench: %s\n", read.status().ToString().c_str());
      return 1;
    }
    python = *std::move(read);
  } else if (options_.python) {
    auto read = RunPythonPeer(options_);
    if (!read.ok()) {
      std::fprintf(stderr, "bench: %s\n", read.status().ToString().c_str());
      return 1;
    }
    python = *std::move(read);
  }
  std::printf(
      "planner benchmark: medians of %d runs; train = one Trainer::Step as a train job runs it "
      "(window draw, forward, ε-loss, backward, AdamW, EMA) at the case's batch, forward = one "
      "call at batch 50 (inference mode); GFLOP counted from the "
      "convolutions and matrix products the reference path dispatches; roofline = those ops at "
      "each shape's fastest kernel, this run\n",
      options_.repetitions);
  for (const PlannerCase& c : *cases) {
    if (c.name.rfind(options_.only, 0) != 0 && c.key.rfind(options_.only, 0) != 0) continue;
    torch::set_num_threads(1);
    planner::ModelOptions counted = c.model;
    counted.kernels = Kernels::kReference;
    torch::manual_seed(0);
    auto model = planner::MakeDenoiser(counted, c.state_dim, c.horizon);
    auto diffusion = planner::Diffusion::Create({});
    if (!model.ok() || !diffusion.ok()) {
      std::fprintf(stderr, "bench: %s: %s\n", c.name.c_str(),
                   (model.ok() ? diffusion.status() : model.status()).ToString().c_str());
      return 1;
    }
    torch::Generator generator = at::detail::createCPUGenerator(1);
    const torch::Tensor x0 = torch::randn({c.train_batch, c.horizon, c.state_dim});
    const torch::Tensor noisy = torch::randn({c.forward_batch, c.horizon, c.state_dim});
    const std::vector<planner::CountedOp> train_ops = planner::CountOps(
        [&] { diffusion->Loss(**model, x0, torch::Tensor(), generator).backward(); });
    const std::vector<planner::CountedOp> forward_ops = planner::CountOps([&] {
      torch::InferenceMode inference;
      (*model)->forward(noisy, torch::full({c.forward_batch}, 500.0));
    });
    const double train_gflop = planner::TotalFlops(train_ops) / 1e9;
    const double forward_gflop = planner::TotalFlops(forward_ops) / 1e9;
    std::printf(
        "\n%s [%s] (%s): %.2fM parameters, horizon %lld, train batch %lld: %.3f GFLOP per train "
        "step, %.3f per forward call\n",
        c.name.c_str(), c.key.c_str(), c.source.c_str(), planner::CountParameters(**model) / 1e6,
        static_cast<long long>(c.horizon), static_cast<long long>(c.train_batch), train_gflop,
        forward_gflop);
    std::printf("  %-13s %8s %8s %7s %7s %8s %8s %7s %7s %9s %9s\n", "", "train/s", "GFLOP/s",
                "%roof", "x ref", "fwd/s", "GFLOP/s", "%roof", "x ref", "x py trn", "x py fwd");
    std::map<std::tuple<int, bool, Kernels>, Figures> figures;
    for (int threads : {1, 2}) {
      for (bool bf16 : {false, true}) {
        if (bf16 && !options_.bf16) continue;
        torch::set_num_threads(threads);
        const double roof_train = roofline_.ModelRate(train_ops, bf16);
        const double roof_forward = roofline_.ModelRate(forward_ops, bf16);
        for (Kernels kernels : {Kernels::kReference, Kernels::kFast}) {
          const Row row{threads, bf16, kernels};
          absl::StatusOr<Figures> f = Time(c, row);
          if (!f.ok()) {
            std::fprintf(stderr, "bench: %s: %s\n", c.name.c_str(), f.status().ToString().c_str());
            return 1;
          }
          figures[{threads, bf16, kernels}] = *f;
          const Figures& base = figures[{threads, false, Kernels::kReference}];
          const double train_rate = f->train * train_gflop,
                       forward_rate = f->forward * forward_gflop;
          std::printf("  %-13s %8.2f %8.1f %6.1f%% %6.2fx %8.2f %8.1f %6.1f%% %6.2fx",
                      Label(row).c_str(), f->train, train_rate, 100 * train_rate / roof_train,
                      f->train / base.train, f->forward, forward_rate,
                      100 * forward_rate / roof_forward, f->forward / base.forward);
          const std::string level = bf16 ? "bf16" : "f32";
          const std::string prefix = absl::StrCat(c.key, "_", level, "_", threads, "t_");
          if (const auto it = python.find({c.name, threads}); it != python.end()) {
            std::printf(" %8.2fx %8.2fx", f->train / it->second.train,
                        f->forward / it->second.forward);
            if (kernels == Kernels::kFast) {
              Target(prefix + "train_speedup_vs_python", f->train / it->second.train);
              Target(prefix + "forward_speedup_vs_python", f->forward / it->second.forward);
            }
          }
          std::printf("\n");
          std::fflush(stdout);
          if (kernels == Kernels::kFast) {
            Target(prefix + "train_pct_roofline", 100 * train_rate / roof_train);
            Target(prefix + "forward_pct_roofline", 100 * forward_rate / roof_forward);
            Target(prefix + "train_speedup_vs_reference", f->train / base.train);
            Target(prefix + "forward_speedup_vs_reference", f->forward / base.forward);
          }
        }
        std::printf("  %-13s %8s %8.1f %7s %7s %8s %8.1f   (roofline, %dt %s)\n", "", "",
                    roof_train, "", "", "", roof_forward, threads, bf16 ? "bf16" : "f32");
      }
    }
    if (options_.profile) {
      // The reference and the fast path in float32, and with --bf16 the fast path under BF16.
      for (const auto& [kernels, bf16] : std::vector<std::pair<Kernels, bool>>{
               {Kernels::kReference, false}, {Kernels::kFast, false}, {Kernels::kFast, true}}) {
        if (bf16 && !options_.bf16) continue;
        if (absl::Status status = Profile(c, kernels, bf16); !status.ok()) {
          std::fprintf(stderr, "bench: %s: %s\n", c.name.c_str(), status.ToString().c_str());
          return 1;
        }
      }
    }
    Target(c.key + "_f32_2t_train_gflop_per_step", train_gflop);
    Target(c.key + "_f32_train_2t_over_1t",
           figures[{2, false, Kernels::kFast}].train / figures[{1, false, Kernels::kFast}].train);
    std::printf(
        "  sample job: %lld denoiser calls per executed plan (%lld windows of %lld steps)\n",
        static_cast<long long>(c.plans_per_rollout * c.sample_steps),
        static_cast<long long>(c.plans_per_rollout), static_cast<long long>(c.sample_steps));
    for (bool bf16 : {false, true}) {
      if (bf16 && !options_.bf16) continue;
      // A sample job of 200 executed plans on one core, in batches of 50, from the forward rate
      // (the sampler's own arithmetic per step is negligible beside the network): 500 DDPM
      // steps per plan, or a chunked or closed-loop case's windows per rollout × its steps.
      Target(
          absl::StrCat(c.key, bf16 ? "_bf16" : "_f32", "_1t_sample_job_seconds"),
          4.0 * c.plans_per_rollout * c.sample_steps / figures[{1, bf16, Kernels::kFast}].forward);
    }
  }
  std::printf("\n");
  for (const auto& [key, value] : targets_) std::printf("target %s %.4g\n", key.c_str(), value);
  return 0;
}

}  // namespace

int RunPlannerBench(const PlannerBenchOptions& options) { return Bench(options).Run(); }

}  // namespace stitchlab::bench
