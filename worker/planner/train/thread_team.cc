#include "worker/planner/train/thread_team.h"

#include <utility>

#include "worker/planner/torch.h"

namespace stitchlab::planner {

ThreadTeam::ThreadTeam(int size) : errors_(size) {
  // set_num_threads also changes the process-wide setting that new threads start from: the
  // caller's is put back once every team thread has taken its own.
  const int callers = at::get_num_threads();
  threads_.reserve(size);
  for (int i = 0; i < size; ++i) threads_.emplace_back([this, i] { Loop(i); });
  {
    std::unique_lock<std::mutex> lock(mutex_);
    work_done_.wait(lock, [&] { return started_ == size; });
  }
  at::set_num_threads(callers);
}

ThreadTeam::~ThreadTeam() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (std::thread& thread : threads_) thread.join();
}

void ThreadTeam::Run(const std::function<void(int)>& task) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = &task;
    running_ = size();
    ++generation_;
  }
  work_ready_.notify_all();
  {
    std::unique_lock<std::mutex> lock(mutex_);
    work_done_.wait(lock, [this] { return running_ == 0; });
    task_ = nullptr;
  }
  for (std::exception_ptr& error : errors_) {
    if (error) std::rethrow_exception(std::exchange(error, nullptr));
  }
}

void ThreadTeam::Loop(int index) {
  // get_num_threads first: LibTorch sets a thread's OpenMP team size on its first parallel call,
  // from the process-wide setting, which would undo an earlier set_num_threads(1).
  at::get_num_threads();
  at::set_num_threads(1);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++started_;
  }
  work_done_.notify_one();
  uint64_t seen = 0;
  while (true) {
    const std::function<void(int)>* task = nullptr;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_ready_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      task = task_;
    }
    try {
      (*task)(index);
    } catch (...) {
      errors_[index] = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --running_;
    }
    work_done_.notify_one();
  }
}

}  // namespace stitchlab::planner
