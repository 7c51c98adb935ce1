# demcal_core: the DEM engine and the scenes. Standard library, Eigen and OpenMP only: no JSON,
# no HTTP, no SQL (those live in io/ and server/).
add_library(demcal_core STATIC
  # engine
  contact_model.cpp
  neighbor_grid.cpp
  world.cpp
  probes.cpp
  # scenes
  scene_custom.cpp
  specimen.cpp
  genesis_scene.cpp
  scene_ucs.cpp
  scene_wave.cpp
  scene_sweep.cpp
  # analysis (pure functions over numbers and histories)
  paper_formulas.cpp
  attenuation_theory.cpp
  wave_analysis.cpp
  root_finding.cpp
)
target_include_directories(demcal_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(demcal_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE demcal_warnings)
if(DEMCAL_OPENMP)
  target_link_libraries(demcal_core PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(demcal_core PUBLIC DEMCAL_HAVE_OPENMP=1)
endif()
