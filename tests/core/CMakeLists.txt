demcal_add_test(test_core_engine SOURCES
  test_contact_model.cpp
  test_collision.cpp
  test_bonded_pair.cpp
  test_energy.cpp
  test_stability.cpp
  test_determinism.cpp
  LIBS demcal_core)
demcal_add_test(test_core_analysis SOURCES
  test_paper_formulas.cpp
  test_attenuation_theory.cpp
  test_wave_analysis.cpp
  test_root_finding.cpp
  LIBS demcal_core)
demcal_add_test(test_core_slow SOURCES test_energy_slow.cpp LIBS demcal_core LABELS slow)
