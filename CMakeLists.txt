cmake_minimum_required(VERSION 3.25)
project(stitchlab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(STITCHLAB_BUILD_TESTS "Build the GoogleTest suites" ON)
option(STITCHLAB_BUILD_BENCH "Build stitchlab-bench" ON)

find_package(Threads REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

include_directories(${PROJECT_SOURCE_DIR})

# Dependency order: common ← proto ← storage ← server; proto ← worker; proto ← client.
# sim/ (Bullet tasks, metrics) depends on nothing of ours; deploy/ and docs/ hold scripts and text.
add_subdirectory(common)
add_subdirectory(proto)
add_subdirectory(storage)
add_subdirectory(server)
add_subdirectory(worker)
add_subdirectory(client)
add_subdirectory(sim)
if(STITCHLAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(STITCHLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
