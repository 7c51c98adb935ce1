cmake_minimum_required(VERSION 3.21)
project(demcal VERSION 0.1.0 LANGUAGES CXX)

# Layers, bottom to top (each depends only on the ones before it):
#   demcal_core        the DEM engine and scenes: standard library, Eigen, OpenMP; no JSON, HTTP, SQL
#   demcal_io          JSON <-> the core's Def/Result structs, the scene registry (nlohmann-json)
#   demcal-run         runner executable: one job's JSON in, its result JSON out
#   demcal_web         the web view's pages and chart library, embedded (web/, npm at build time)
#   demcal_server_lib  HTTP/JSON job server (Boost.Beast, SQLite, spdlog) -> demcal-server
#   demcal             thin HTTP client (CLI11, Boost.Beast)

option(DEMCAL_WERROR "Treat compiler warnings as errors" ON)
option(DEMCAL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DEMCAL_OPENMP "Parallel force computation with OpenMP" ON)
option(DEMCAL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DEMCAL_BUILD_BENCH "Build the benchmark executables" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ccache (a Debian package installed by deploy/install-deps.sh) makes rebuilds and CI reruns cheap.
option(DEMCAL_CCACHE "Compile through ccache when it is installed" ON)
find_program(DEMCAL_CCACHE_PROGRAM ccache)
if(DEMCAL_CCACHE AND DEMCAL_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${DEMCAL_CCACHE_PROGRAM})
endif()

# Layering enforced by the include path: a layer's include root is a folder in the build tree
# holding one link, <root>/<layer> -> the layer's sources, so "core/engine/world.h" resolves
# from anything that links demcal_core, while core itself cannot reach "io/..." or "server/...".
function(demcal_layer_includes target layer)
  set(root ${CMAKE_BINARY_DIR}/layers/${layer})
  if(NOT EXISTS ${root}/${layer})
    file(MAKE_DIRECTORY ${root})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${layer} ${root}/${layer} SYMBOLIC)
  endif()
  target_include_directories(${target} PUBLIC ${root})
endfunction()

# Every target gets the same warning set through this interface library.
add_library(demcal_warnings INTERFACE)
target_compile_options(demcal_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${DEMCAL_WERROR}>:-Werror>)

# The sanitizer build is compiled without optimisation (-O0, line tables only): instrumented -O2
# code of the header-heavy layers (Beast, nlohmann-json, GoogleTest) costs about 4x the compile
# time of -O0 (server/session.cpp: 164 s against 40 s of CPU) for no extra checking. The core's loops keep -O1 (core/CMakeLists.txt) so its unit tests
# stay quick under ASan.
if(DEMCAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
if(DEMCAL_OPENMP)
  find_package(OpenMP REQUIRED)
endif()

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(runner)
foreach(layer web server client)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

if(DEMCAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DEMCAL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
