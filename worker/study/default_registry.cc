#include "worker/study/default_registry.h"

#include "worker/collect_runner.h"
#include "worker/probe_runner.h"
#include "worker/study/analyze_runner.h"
#include "worker/study/sample_runner.h"
#include "worker/study/train_runner.h"

namespace stitchlab::worker {

std::unique_ptr<RunnerRegistry> DefaultRegistry() {
  auto registry = std::make_unique<RunnerRegistry>();
  registry->Register(v1::JOB_KIND_PROBE, std::make_unique<ProbeRunner>());
  registry->Register(v1::JOB_KIND_COLLECT, std::make_unique<CollectRunner>());
  registry->Register(v1::JOB_KIND_TRAIN, std::make_unique<TrainRunner>());
  registry->Register(v1::JOB_KIND_SAMPLE, std::make_unique<SampleRunner>());
  registry->Register(v1::JOB_KIND_ANALYZE, std::make_unique<AnalyzeRunner>());
  return registry;
}

}  // namespace stitchlab::worker
