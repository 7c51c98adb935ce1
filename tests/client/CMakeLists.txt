# CLI tests: argument handling without a network (also under ASan+UBSan), and the CLI against a
# live demcal-server ("integration").
demcal_add_test(test_client_unit
  SOURCES test_client_unit.cpp
  LIBS demcal_client_lib)

if(DEMCAL_FULL_TESTS)
  demcal_add_test(test_cli_live
    SOURCES test_cli_live.cpp
    LIBS demcal_client_lib
    LABELS integration)
  add_dependencies(test_cli_live demcal demcal-server fake_runner)
endif()
