find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per tested header, as in the source tree.
function(stitchlab_test name source)
  add_executable(${name} ${source} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

stitchlab_test(sweep_file_test client/sweep_file_test.cc)
target_link_libraries(sweep_file_test PRIVATE stitchlab_sweep)

stitchlab_test(database_test storage/database_test.cc)
target_link_libraries(database_test PRIVATE stitchlab_storage)
stitchlab_test(blob_store_test storage/blob_store_test.cc)
target_link_libraries(blob_store_test PRIVATE stitchlab_storage)
stitchlab_test(metric_store_test storage/metric_store_test.cc)
target_link_libraries(metric_store_test PRIVATE stitchlab_storage)
stitchlab_test(scheduler_test server/scheduler_test.cc)
target_link_libraries(scheduler_test PRIVATE stitchlab_server)
stitchlab_test(service_test integration/service_test.cc)
target_link_libraries(service_test PRIVATE stitchlab_server)
stitchlab_test(cluster_test integration/cluster_test.cc)
target_link_libraries(cluster_test PRIVATE stitchlab_client stitchlab_server)
target_compile_definitions(cluster_test PRIVATE STITCHLABD="$<TARGET_FILE:stitchlabd>"
  STITCHLAB_WORKER="$<TARGET_FILE:stitchlab-worker>")
add_dependencies(cluster_test stitchlabd stitchlab-worker)
