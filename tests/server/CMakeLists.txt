# Server tests. Unlabelled (also run under ASan+UBSan): the store, the router as a function,
# target parsing. "integration": a real demcal-server on loopback, the OpenAPI lint (npm).
find_package(SQLite3 REQUIRED)

demcal_add_test(test_server_unit
  SOURCES test_job_store.cpp test_router.cpp test_target.cpp test_slurm_cli.cpp test_web.cpp
    test_child_process.cpp
  LIBS demcal_server_lib demcal_client_lib)

# Same protocol as demcal-run, behaviour chosen by the job's steps (see fake_runner.cpp).
add_executable(fake_runner fake_runner.cpp)
target_link_libraries(fake_runner PRIVATE nlohmann_json::nlohmann_json demcal_warnings)

# Everything below is integration (not built for the sanitizer run).
if(DEMCAL_FULL_TESTS)
  demcal_add_test(test_server_live
    SOURCES test_server_live.cpp
    LIBS demcal_client_lib SQLite::SQLite3
    LABELS integration)
  add_dependencies(test_server_live demcal-server fake_runner demcal-run)

  # The OpenAPI document is linted by a real validator (npm @apidevtools/swagger-parser, installed
  # into the build tree on first run), which also writes the schemas test_openapi_live checks
  # live responses against.
  add_test(NAME openapi_lint
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/openapi_lint.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(openapi_lint PROPERTIES LABELS integration FIXTURES_SETUP openapi_schemas TIMEOUT 600)

  add_executable(test_openapi_live test_openapi_live.cpp)
  target_include_directories(test_openapi_live PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(test_openapi_live PRIVATE demcal_client_lib GTest::gtest GTest::gtest_main demcal_warnings)
  target_compile_definitions(test_openapi_live PRIVATE
    DEMCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DEMCAL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(test_openapi_live demcal-server fake_runner)
  gtest_discover_tests(test_openapi_live DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS integration FIXTURES_REQUIRED openapi_schemas)

  # Issue 15's hostile inputs and races against a live server (fake_runner).
  demcal_add_test(test_server_hardening_live
    SOURCES test_server_hardening_live.cpp
    LIBS demcal_client_lib
    LABELS integration)
  add_dependencies(test_server_hardening_live demcal-server fake_runner)

  # A real single-node Slurm (slurm-wlm + munge from deploy/install-deps.sh) started per test;
  # skipped with the reason printed only when its daemons cannot start.
  demcal_add_test(test_slurm_live
    SOURCES test_slurm_live.cpp
    LIBS demcal_client_lib
    LABELS integration)
  add_dependencies(test_slurm_live demcal-server fake_runner demcal-run)
endif()
