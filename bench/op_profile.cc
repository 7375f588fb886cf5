#include "bench/op_profile.h"

#include <ATen/record_function.h>

#include <algorithm>
#include <chrono>
#include <map>

namespace stitchlab::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct Frame {
  std::string name;
  Clock::time_point start;
  double children = 0;  // seconds spent in ops this one called
};

struct Recorder {
  std::vector<Frame> stack;
  std::map<std::string, OpTime> totals;
};
thread_local Recorder* recording = nullptr;

std::unique_ptr<at::ObserverContext> OnStart(const at::RecordFunction& fn) {
  if (recording != nullptr) recording->stack.push_back({fn.name(), Clock::now(), 0});
  return nullptr;
}

void OnEnd(const at::RecordFunction& fn, at::ObserverContext*) {
  if (recording == nullptr || recording->stack.empty()) return;
  Frame frame = std::move(recording->stack.back());
  recording->stack.pop_back();
  const double seconds = std::chrono::duration<double>(Clock::now() - frame.start).count();
  OpTime& total = recording->totals[frame.name];
  total.name = frame.name;
  total.seconds += seconds - frame.children;
  ++total.calls;
  if (!recording->stack.empty()) recording->stack.back().children += seconds;
}

}  // namespace

OpProfile ProfileOps(const std::function<void()>& run) {
  Recorder recorder;
  recording = &recorder;
  const at::CallbackHandle handle =
      at::addThreadLocalCallback(at::RecordFunctionCallback(&OnStart, &OnEnd));
  const auto start = Clock::now();
  run();
  const double total = std::chrono::duration<double>(Clock::now() - start).count();
  at::removeCallback(handle);
  recording = nullptr;
  OpProfile profile;
  profile.total_seconds = total;
  profile.other_seconds = total;
  for (auto& [name, op] : recorder.totals) {
    profile.other_seconds -= op.seconds;
    profile.ops.push_back(op);
  }
  std::sort(profile.ops.begin(), profile.ops.end(),
            [](const OpTime& a, const OpTime& b) { return a.seconds > b.seconds; });
  return profile;
}

}  // namespace stitchlab::bench
