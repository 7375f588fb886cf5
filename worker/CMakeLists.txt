add_subdirectory(planner)

# The worker: lease loop, job sessions (heartbeats, fenced writes), runners by job kind.
add_library(stitchlab_worker
  collect_runner.cc
  task_runtime.cc
  job_session.cc
  local_run.cc
  probe_runner.cc
  runner.cc
  worker.cc
  worker_client.cc
)
target_link_libraries(stitchlab_worker PUBLIC stitchlab_rpc stitchlab_proto stitchlab_sim
  stitchlab_common spdlog::spdlog)

add_subdirectory(study)

add_executable(stitchlab-worker worker_main.cc)
target_link_libraries(stitchlab-worker PRIVATE stitchlab_study stitchlab_sweep CLI11::CLI11)
