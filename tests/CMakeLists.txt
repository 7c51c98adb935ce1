# Tests mirror the source tree: tests/core for core/, tests/io for io/, tests/server for server/...
# demcal_add_test(<name> SOURCES <files...> [LIBS <targets...>] [LABELS <labels...>] [ONE_PROCESS])
#   LABELS: "slow" for long physics runs (fast fidelity), "integration" for tests that start
#   processes or servers. The sanitizer run (make test-asan) skips both labels. A single test is
#   labelled slow by its name: put "Slow" in its suite or test name (e.g. TEST(UcsSlow, ...)).
#   ONE_PROCESS: the *Slow* cases run as one ctest test, in one process, for suites whose slow
#   cases share expensive runs through a static cache (each case in its own process would
#   recompute them); the other cases stay one test each.
find_package(GTest REQUIRED)
include(GoogleTest)

#   Under DEMCAL_SANITIZE an executable labelled slow or integration is not built at all: the
#   sanitizer run skips those labels, and compiling them instrumented was a third of CI's time.
#   Guard anything that refers to such a target with if(DEMCAL_FULL_TESTS).
if(DEMCAL_SANITIZE)
  set(DEMCAL_FULL_TESTS OFF)
else()
  set(DEMCAL_FULL_TESTS ON)
endif()

function(demcal_add_test name)
  cmake_parse_arguments(T "ONE_PROCESS" "" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT DEMCAL_FULL_TESTS AND ("slow" IN_LIST T_LABELS OR "integration" IN_LIST T_LABELS))
    return()
  endif()
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main demcal_warnings)
  target_compile_definitions(${name} PRIVATE
    DEMCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DEMCAL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # Labels per test, not per executable: a test whose suite or name contains "Slow" is labelled
  # slow (and skipped under ASan); every other test gets only the executable's LABELS.
  if(T_ONE_PROCESS)
    add_test(NAME ${name}.Slow COMMAND ${name} --gtest_filter=*Slow*)
    set_tests_properties(${name}.Slow PROPERTIES LABELS "slow;${T_LABELS}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "*Slow*"
      PROPERTIES LABELS "slow;${T_LABELS}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Slow*"
    PROPERTIES LABELS "${T_LABELS}")
endfunction()

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(runner)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/server/CMakeLists.txt)
  add_subdirectory(server)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/client/CMakeLists.txt)
  add_subdirectory(client)
endif()
add_subdirectory(web)
