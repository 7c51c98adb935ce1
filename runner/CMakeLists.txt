add_executable(demcal-run demcal_run_main.cpp)
target_link_libraries(demcal-run PRIVATE demcal_io demcal_warnings)
