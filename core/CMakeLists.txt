# demcal_core: the DEM engine and the scenes. Standard library, Eigen and OpenMP only: no JSON,
# no HTTP, no SQL (those live in io/ and server/). Its include root holds only core/ (see
# demcal_layer_includes in the top CMakeLists), so an #include "io/..." here does not compile.
add_library(demcal_core STATIC
  # engine/: bodies, contacts, the world's step, the neighbour grid, probes
  engine/contact_model.cpp
  engine/contact_store.cpp
  engine/plausibility.cpp
  engine/neighbor_grid.cpp
  engine/world.cpp
  engine/pair_geometry.cpp
  engine/block_forces.cpp
  engine/body_update.cpp
  engine/probes.cpp
  engine/snapshot.cpp
  engine/timestep_estimate.cpp
  # scenes/: one file per scene (plain functions over plain Def/Result structs)
  scenes/scene_custom.cpp
  scenes/morton_order.cpp
  scenes/placement_grid.cpp
  scenes/specimen.cpp
  scenes/specimen_cache.cpp
  scenes/genesis_scene.cpp
  scenes/platen_rig.cpp
  scenes/scene_ucs.cpp
  scenes/scene_biaxial.cpp
  scenes/scene_brazilian.cpp
  scenes/scene_calibrate_static.cpp
  scenes/scene_wave.cpp
  scenes/scene_sweep.cpp
  scenes/scene_calibrate.cpp
  scenes/scene_wave_knobs.cpp
  # analysis/: pure functions over numbers and histories
  analysis/paper_formulas.cpp
  analysis/attenuation_theory.cpp
  analysis/wave_analysis.cpp
  analysis/wave_diagnostics.cpp
  analysis/root_finding.cpp
  analysis/fits.cpp
)
demcal_layer_includes(demcal_core core)
target_link_libraries(demcal_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE demcal_warnings)
# The vectorised contact geometry, force law and body updates (engine/pair_geometry.cpp explains): errno and FP
# traps, and no fused multiply-add, so that the values are the scalar code's.
set_source_files_properties(engine/pair_geometry.cpp engine/block_forces.cpp engine/body_update.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
if(DEMCAL_SANITIZE)
  target_compile_options(demcal_core PRIVATE -O1)
endif()
if(DEMCAL_OPENMP)
  target_link_libraries(demcal_core PUBLIC OpenMP::OpenMP_CXX)
  target_compile_definitions(demcal_core PUBLIC DEMCAL_HAVE_OPENMP=1)
endif()
