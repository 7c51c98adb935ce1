# demcal_io: JSON <-> the core's Def/Result structs, and the scene registry. The only layer that
# knows both the core and JSON; the runner and the server build on it.
add_library(demcal_io STATIC
  csv_export.cpp
  custom_json.cpp
  genesis_json.cpp
  ucs_json.cpp
  job.cpp
  param_table.cpp
  platen_loading_rows.cpp
  json_reader.cpp
  model_json.cpp
  provenance.cpp
  scene_registry.cpp
  snapshot_json.cpp
  vtk_export.cpp
  static_json.cpp
  wave_json.cpp
)
demcal_layer_includes(demcal_io io)
target_link_libraries(demcal_io PUBLIC demcal_core nlohmann_json::nlohmann_json PRIVATE demcal_warnings)
set_source_files_properties(provenance.cpp PROPERTIES COMPILE_DEFINITIONS
  "DEMCAL_VERSION=\"${PROJECT_VERSION}\";DEMCAL_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\"")
# The git revision goes into every result's provenance: read at build time, not configure time.
set(demcal_generated ${CMAKE_BINARY_DIR}/generated)
add_custom_target(demcal_git_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${demcal_generated}/demcal_git_revision.h
          -P ${CMAKE_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${demcal_generated}/demcal_git_revision.h
  COMMENT "git revision for provenance" VERBATIM)
add_dependencies(demcal_io demcal_git_revision)
target_include_directories(demcal_io PRIVATE ${demcal_generated})
