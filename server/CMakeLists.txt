# The coordinator: scheduler and catalog (plain C++ over storage), the gRPC services, auth.
add_library(stitchlab_server
  auth.cc
  blob_transfer.cc
  catalog.cc
  coordinator.cc
  scheduler.cc
  scheduler_steering.cc
  user_service.cc
  worker_service.cc
)
target_link_libraries(stitchlab_server PUBLIC stitchlab_storage stitchlab_proto gRPC::grpc++
  spdlog::spdlog absl::synchronization absl::time)

add_executable(stitchlabd stitchlabd_main.cc)
target_link_libraries(stitchlabd PRIVATE stitchlab_server CLI11::CLI11)
