#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace stitchlab::planner {

// A fixed team of threads, each running LibTorch with one intra-op thread, that run the shares
// of one piece of work side by side: Run(task) calls task(0) … task(size − 1), one per thread,
// and returns when all have. The threads live as long as the team, so what LibTorch and oneDNN
// keep per thread (primitive caches, scratchpads, autocast casts) is built once. Run is called
// by one thread at a time.
class ThreadTeam {
 public:
  explicit ThreadTeam(int size);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return static_cast<int>(threads_.size()); }
  // Rethrows, after every share has ended, the exception of the lowest-numbered share that threw.
  void Run(const std::function<void(int)>& task);

 private:
  void Loop(int index);

  std::mutex mutex_;
  std::condition_variable work_ready_, work_done_;
  const std::function<void(int)>* task_ = nullptr;  // guarded by mutex_
  uint64_t generation_ = 0;                         // guarded by mutex_: one per Run
  int running_ = 0;                                 // guarded by mutex_
  int started_ = 0;                                 // guarded by mutex_
  bool stopping_ = false;                           // guarded by mutex_
  std::vector<std::exception_ptr> errors_;          // one per share, written by its thread
  std::vector<std::thread> threads_;
};

}  // namespace stitchlab::planner
