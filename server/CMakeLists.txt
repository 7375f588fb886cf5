# The coordinator: scheduler and catalog (plain C++ over storage), the gRPC services, auth, the
# operators' metrics endpoint (cpp-httplib).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
add_library(stitchlab_server
  auth.cc
  blob_transfer.cc
  catalog.cc
  coordinator.cc
  dashboard.cc
  dashboard_assets.cc
  dashboard_cache.cc
  dashboard_html.cc
  dashboard_pages.cc
  dashboard_reader.cc
  dashboard_report.cc
  dashboard_sessions.cc
  http_listen.cc
  metrics_http.cc
  operator_metrics.cc
  scheduler.cc
  scheduler_leases.cc
  scheduler_steering.cc
  user_service.cc
  worker_service.cc
)
target_link_libraries(stitchlab_server PUBLIC stitchlab_storage stitchlab_rpc stitchlab_proto stitchlab_sweep stitchlab_report stitchlab_results
  stitchlab_common gRPC::grpc++
  spdlog::spdlog absl::synchronization absl::time PRIVATE PkgConfig::HTTPLIB)

add_executable(stitchlabd stitchlabd_main.cc)
target_link_libraries(stitchlabd PRIVATE stitchlab_server CLI11::CLI11)
