#include "bench/planner_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "worker/planner/diffusion/diffusion.h"
#include "worker/planner/models/model_factory.h"
#include "worker/planner/precision.h"

namespace stitchlab::bench {
namespace {

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

struct Case {
  const char* name;
  planner::ModelOptions options;
  // CleanDiffuser on Debian's python3-torch 1.13 with OpenBLAS, 2 threads, on this machine class
  // at full speed; a --reference file measured in the same session replaces them.
  double reference_train, reference_forward;
};

std::vector<Case> Cases() {
  Case unet{"U-Net 64 x(1,2,4,8)", {}, 1.24, 5.6};
  unet.options.architecture = planner::Architecture::kUNet;
  Case dit{"DiT 256x8, 4 heads, E 128", {}, 0.36, 1.3};
  dit.options.architecture = planner::Architecture::kDiT;
  Case eqnet{"Eq-Net 256/15/10", {}, 0.60, 1.8};
  eqnet.options.architecture = planner::Architecture::kEqNet;
  return {unet, dit, eqnet};
}

template <typename F>
double RatePerSecond(int repetitions, int per_run, F&& run) {
  run();  // warm-up: allocator, oneDNN primitives.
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
absl::StatusOr<ReferenceRates> ReadReference(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError("--reference: cannot read " + path);
  static const std::regex line_pattern(
      R"re("model": "([^"]+)", "threads": (\d+),.*"train": ([0-9.eE+-]+), "forward": ([0-9.eE+-]+))re");
  ReferenceRates rates;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::smatch m;
    if (!std::regex_search(line, m, line_pattern)) {
      return absl::InvalidArgumentError("--reference " + path + ":" + std::to_string(number) +
                                        ": not a reference_bench.py line");
    }
    rates[{m[1].str(), std::stoi(m[2].str())}] = {std::stod(m[3].str()), std::stod(m[4].str())};
  }
  return rates;
}

}  // namespace

int RunPlannerBench(const PlannerBenchOptions& options) {
  constexpr int64_t kStateDim = 2, kHorizon = 128, kTrainBatch = 64, kForwardBatch = 50;
  auto diffusion = planner::Diffusion::Create({});
  if (!diffusion.ok()) return 1;
  ReferenceRates reference;
  if (!options.reference.empty()) {
    auto read = ReadReference(options.reference);
    if (!read.ok()) {
      std::fprintf(stderr, "bench: %s\n", read.status().ToString().c_str());
      return 1;
    }
    reference = *std::move(read);
  }
  std::printf("planner benchmark: state_dim %lld, horizon %lld; medians of %d runs\n",
              static_cast<long long>(kStateDim), static_cast<long long>(kHorizon),
              options.repetitions);
  std::printf("%-28s %7s %14s %14s %10s %10s\n", "model", "threads", "train steps/s", "forward/s",
              "vs py train", "vs py fwd");
  for (const Case& c : Cases()) {
    if (std::string(c.name).rfind(options.only, 0) != 0) continue;
    torch::manual_seed(0);
    auto model = planner::MakeDenoiser(c.options, kStateDim, kHorizon);
    if (!model.ok()) {
      std::fprintf(stderr, "bench: %s\n", model.status().ToString().c_str());
      return 1;
    }
    torch::optim::AdamW optimizer((*model)->parameters(),
                                  torch::optim::AdamWOptions(2e-4).weight_decay(1e-5));
    torch::Generator generator = at::detail::createCPUGenerator(1);
    const torch::Tensor x0 = torch::randn({kTrainBatch, kHorizon, kStateDim}) * 0.5;
    const torch::Tensor mask = torch::zeros({kTrainBatch, kHorizon, kStateDim}, torch::kBool);
    const torch::Tensor noisy = torch::randn({kForwardBatch, kHorizon, kStateDim});
    const torch::Tensor t = torch::full({kForwardBatch}, 0.5);
    for (int threads : {1, 2}) {
      for (bool bf16 : {false, true}) {
        if (bf16 && !options.bf16) continue;
        torch::set_num_threads(threads);
        (*model)->train();
        const double train = RatePerSecond(options.repetitions, options.train_steps, [&] {
          optimizer.zero_grad();
          torch::Tensor loss;
          {
            planner::ScopedBf16Compute compute(bf16);
            loss = diffusion->Loss(**model, x0, mask, generator);
          }
          loss.backward();
          optimizer.step();
        });
        (*model)->eval();
        const double forward = RatePerSecond(options.repetitions, options.forward_calls, [&] {
          torch::InferenceMode inference;
          planner::ScopedBf16Compute compute(bf16);
          (*model)->forward(noisy, t);
        });
        std::printf("%-28s %7s %14.2f %14.2f", c.name,
                    (std::to_string(threads) + (bf16 ? " bf16" : "")).c_str(), train, forward);
        if (const auto it = reference.find({c.name, threads}); it != reference.end()) {
          std::printf(" %9.2fx %9.2fx", train / it->second.train, forward / it->second.forward);
        } else if (options.reference.empty() && threads == 2) {
          std::printf(" %9.2fx %9.2fx", train / c.reference_train, forward / c.reference_forward);
        }
        std::printf("\n");
        std::fflush(stdout);
      }
    }
  }
  if (!options.reference.empty()) {
    std::printf("reference: %s (Python, same machine; ratios per thread count)\n",
                options.reference.c_str());
    return 0;
  }
  std::printf(
      "reference (Python, 2 threads, full-speed machine): train U-Net 1.24, DiT 0.36, "
      "Eq-Net 0.60 steps/s; forward U-Net 5.6, DiT 1.3, Eq-Net 1.8 calls/s\n");
  return 0;
}

}  // namespace stitchlab::bench
