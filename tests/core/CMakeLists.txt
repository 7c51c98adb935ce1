demcal_add_test(test_core_engine SOURCES
  test_contact_model.cpp
  test_collision.cpp
  test_bonded_pair.cpp
  test_energy.cpp
  test_stability.cpp
  test_determinism.cpp
  test_wave_chain.cpp
  test_sweep_calibrate.cpp
  test_extremes.cpp
  test_contact_list.cpp
  test_contact_store.cpp
  test_timestep_estimate.cpp
  test_local_damping.cpp
  test_min_image.cpp
  test_pair_geometry.cpp
  test_block_forces.cpp
  test_neighbor_grid.cpp
  test_body_update.cpp
  LIBS demcal_core)
demcal_add_test(test_core_analysis SOURCES
  test_paper_formulas.cpp
  test_attenuation_theory.cpp
  test_wave_analysis.cpp
  test_root_finding.cpp
  test_wave_diagnostics.cpp
  test_fits.cpp
  LIBS demcal_core)
demcal_add_test(test_core_slow SOURCES test_energy_slow.cpp LIBS demcal_core LABELS slow)
demcal_add_test(test_core_genesis SOURCES test_genesis.cpp test_morton_order.cpp LIBS demcal_core demcal_io)
add_dependencies(test_core_genesis demcal-run)
demcal_add_test(test_core_ucs SOURCES test_ucs.cpp LIBS demcal_core demcal_io ONE_PROCESS)
demcal_add_test(test_core_switching SOURCES test_switching.cpp LIBS demcal_core)
demcal_add_test(test_core_switching_slow SOURCES test_switching_slow.cpp LIBS demcal_core)
demcal_add_test(test_core_snapshot SOURCES test_snapshot.cpp LIBS demcal_core)
# ONE_PROCESS: the slow cases share their expensive runs (the seed-1 UCS run, the biaxial base run).
demcal_add_test(test_core_static SOURCES test_static.cpp LIBS demcal_core ONE_PROCESS)
demcal_add_test(test_core_calibrate_static SOURCES test_calibrate_static.cpp LIBS demcal_core ONE_PROCESS)
