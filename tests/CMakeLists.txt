find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per tested header, as in the source tree.
function(stitchlab_test name source)
  add_executable(${name} ${source} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

stitchlab_test(unknown_fields_test proto/unknown_fields_test.cc)
target_link_libraries(unknown_fields_test PRIVATE stitchlab_proto)
stitchlab_test(sweep_file_test sweep/sweep_file_test.cc)
target_link_libraries(sweep_file_test PRIVATE stitchlab_sweep)
stitchlab_test(sweep_file_errors_test sweep/sweep_file_errors_test.cc)
target_link_libraries(sweep_file_errors_test PRIVATE stitchlab_sweep)
stitchlab_test(sweep_overrides_test sweep/sweep_overrides_test.cc)
target_link_libraries(sweep_overrides_test PRIVATE stitchlab_sweep)
stitchlab_test(shipped_sweeps_test sweep/shipped_sweeps_test.cc)
target_link_libraries(shipped_sweeps_test PRIVATE stitchlab_sweep)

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
stitchlab_test(bad_input_test integration/bad_input_test.cc)
target_link_libraries(bad_input_test PRIVATE stitchlab_sweep stitchlab_server)
target_compile_definitions(bad_input_test PRIVATE STITCHLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
stitchlab_test(storage_faults_test integration/storage_faults_test.cc)
target_link_libraries(storage_faults_test PRIVATE stitchlab_server)
stitchlab_test(cluster_test integration/cluster_test.cc)
target_link_libraries(cluster_test PRIVATE stitchlab_client stitchlab_server PkgConfig::HTTPLIB)
stitchlab_test(cli_test integration/cli_test.cc)
target_link_libraries(cli_test PRIVATE stitchlab_client stitchlab_server)
# Not in the default run (deploy/test.sh excludes the label): `ctest -L soak`.
add_executable(soak_test integration/soak_test.cc)
target_link_libraries(soak_test PRIVATE GTest::gtest GTest::gtest_main GTest::gmock stitchlab_client
  stitchlab_server PkgConfig::HTTPLIB)
target_include_directories(soak_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME soak_test COMMAND soak_test)
set_tests_properties(soak_test PROPERTIES LABELS soak TIMEOUT 1500 RUN_SERIAL TRUE)
foreach(test cluster_test cli_test soak_test)
  target_compile_definitions(${test} PRIVATE STITCHLABD="$<TARGET_FILE:stitchlabd>"
    STITCHLAB_WORKER="$<TARGET_FILE:stitchlab-worker>" STITCHLAB_CLI="$<TARGET_FILE:stitchlab>")
  add_dependencies(${test} stitchlabd stitchlab-worker stitchlab)
endforeach()
stitchlab_test(result_filter_test results/result_filter_test.cc)
target_link_libraries(result_filter_test PRIVATE stitchlab_client)
stitchlab_test(table_test results/table_test.cc)
target_link_libraries(table_test PRIVATE stitchlab_client)
stitchlab_test(sweep_run_test report/sweep_run_test.cc)
target_link_libraries(sweep_run_test PRIVATE stitchlab_report)
stitchlab_test(progress_log_test client/progress_log_test.cc)
target_link_libraries(progress_log_test PRIVATE stitchlab_client)
stitchlab_test(figures_test report/figures_test.cc)
target_link_libraries(figures_test PRIVATE stitchlab_report)
stitchlab_test(verdict_test report/verdict_test.cc)
target_link_libraries(verdict_test PRIVATE stitchlab_report)
stitchlab_test(auth_test server/auth_test.cc)
target_link_libraries(auth_test PRIVATE stitchlab_server)
stitchlab_test(sweep_store_test storage/sweep_store_test.cc)
target_link_libraries(sweep_store_test PRIVATE stitchlab_storage)
stitchlab_test(tls_test integration/tls_test.cc)
target_link_libraries(tls_test PRIVATE stitchlab_server)
stitchlab_test(catalog_test server/catalog_test.cc)
target_link_libraries(catalog_test PRIVATE stitchlab_server)
stitchlab_test(dashboard_cache_test server/dashboard_cache_test.cc)
target_link_libraries(dashboard_cache_test PRIVATE stitchlab_server)
stitchlab_test(operator_metrics_test server/operator_metrics_test.cc)
target_link_libraries(operator_metrics_test PRIVATE stitchlab_server)
stitchlab_test(logging_test common/logging_test.cc)
target_link_libraries(logging_test PRIVATE stitchlab_common spdlog::spdlog)
stitchlab_test(metrics_test metrics/metrics_test.cc)
target_link_libraries(metrics_test PRIVATE stitchlab_metrics)
stitchlab_test(maze_test sim/maze_test.cc)
target_link_libraries(maze_test PRIVATE stitchlab_sim)
stitchlab_test(episode_test sim/episode_test.cc)
target_link_libraries(episode_test PRIVATE stitchlab_sim)
stitchlab_test(maze_gc_test sim/maze_gc_test.cc)
target_link_libraries(maze_gc_test PRIVATE stitchlab_sim)
stitchlab_test(block_stack_test sim/block_stack_test.cc)
target_link_libraries(block_stack_test PRIVATE stitchlab_sim)
stitchlab_test(well_plate_test sim/well_plate_test.cc)
target_link_libraries(well_plate_test PRIVATE stitchlab_sim)
stitchlab_test(lights_test sim/lights_test.cc)
target_link_libraries(lights_test PRIVATE stitchlab_sim)
stitchlab_test(didactic_test sim/didactic_test.cc)
target_link_libraries(didactic_test PRIVATE stitchlab_sim)
stitchlab_test(skip_planning_test sim/skip_planning_test.cc)
target_link_libraries(skip_planning_test PRIVATE stitchlab_sim)
stitchlab_test(scene_render_test sim/scene_render_test.cc)
target_link_libraries(scene_render_test PRIVATE stitchlab_sim)
stitchlab_test(maze_render_test sim/maze_render_test.cc)
target_link_libraries(maze_render_test PRIVATE stitchlab_sim)

# Planner tests: LibTorch translation units reuse the planner library's precompiled header.
function(stitchlab_planner_test name source)
  stitchlab_test(${name} ${source})
  target_link_libraries(${name} PRIVATE stitchlab_planner)
  target_precompile_headers(${name} REUSE_FROM stitchlab_planner)
endfunction()
include(worker/planner/models.cmake)
include(worker/planner/diffusion.cmake)
include(worker/planner/analysis.cmake)
include(worker/study.cmake)
stitchlab_test(npz_writer_test client/npz_writer_test.cc)
target_link_libraries(npz_writer_test PRIVATE stitchlab_client)
stitchlab_test(render_test render/render_test.cc)
target_link_libraries(render_test PRIVATE stitchlab_render)
stitchlab_test(charts_test render/charts_test.cc)
target_link_libraries(charts_test PRIVATE stitchlab_render)

# A real single-node Slurm cluster runs the worker array script (tests/slurm/, needs root and
# Debian's slurm-wlm; skipped otherwise).
add_test(NAME slurm_array_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_array_test.sh
  $<TARGET_FILE:stitchlabd> $<TARGET_FILE:stitchlab-worker> $<TARGET_FILE:stitchlab>
  ${PROJECT_SOURCE_DIR}/deploy/slurm/stitchlab-workers.sbatch)
set_tests_properties(slurm_array_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 420 RUN_SERIAL TRUE)

# The Python client against a real coordinator and worker, compared with the CLI's JSON
# (Debian's interpreter: its python3-grpcio, python3-pandas and python3-numpy).
add_test(NAME python_client_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/client_test.py
          $<TARGET_FILE:stitchlabd> $<TARGET_FILE:stitchlab-worker> $<TARGET_FILE:stitchlab>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(python_client_test PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python" TIMEOUT 600)

# The layout against the build's target graph: includes within link closures, forbidden
# dependencies, cycles, file sizes, docs/architecture.md's target list (tests/layout/).
add_test(NAME layout_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout.py ${PROJECT_SOURCE_DIR}
          ${CMAKE_COMMAND})
set_tests_properties(layout_test PROPERTIES TIMEOUT 300)

# The docs' result tables equal what docs/results/regenerate.py computes from the committed CSVs,
# every sweep file the docs cite validates, and each CSV's command gives exactly its jobs.
add_test(NAME docs_results_test
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/docs/results/regenerate.py --check
          --cli $<TARGET_FILE:stitchlab>)
set_tests_properties(docs_results_test PROPERTIES TIMEOUT 300)

# The web dashboard in headless Chromium, against a real coordinator and worker (tests/dashboard/).
add_test(NAME dashboard_browser_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/dashboard_test.py
          $<TARGET_FILE:stitchlabd> $<TARGET_FILE:stitchlab-worker> $<TARGET_FILE:stitchlab>
          ${PROJECT_SOURCE_DIR})
set_tests_properties(dashboard_browser_test PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
