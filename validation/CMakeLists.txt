# Validations: each script runs onion on a paper test, computes its error against the
# reference (analytic, or the paper's number), writes a PNG figure into its folder under
# build/<preset>/validation/ and fails if a check fails. Label `validation`; the slow
# full-resolution ones also carry `long` and stay out of the default suite.
if(NOT ONION_PYTHON)
  message(STATUS "onion: validations skipped (no python3 with numpy, scipy, matplotlib, h5py)")
  return()
endif()

function(onion_validation name script)
  cmake_parse_arguments(V "LONG" "" "" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${name})
  add_test(NAME validation.${name}
           COMMAND ${ONION_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script}
                   --onion $<TARGET_FILE:onion> --out ${out})
  set(labels validation)
  if(V_LONG)
    list(APPEND labels long)
  endif()
  set_tests_properties(validation.${name} PROPERTIES LABELS "${labels}")
endfunction()

onion_validation(polytrope_equilibrium polytrope/equilibrium.py)
onion_validation(polytrope_modes polytrope/modes.py)
onion_validation(polytrope_shock polytrope/shock.py)
onion_validation(polytrope_resolution polytrope/resolution.py)
onion_validation(cooling_fig1 cooling/fig1.py)
onion_validation(cooling_equilibrium cooling/equilibrium.py)
onion_validation(cooling_photoionization cooling/photoionization.py)
onion_validation(cooling_compton cooling/compton.py)
onion_validation(cooling_table_accuracy cooling/table_accuracy.py)
onion_validation(cooling_spectrum cooling/spectrum.py)
onion_validation(dark_blackhole dark/blackhole.py)
onion_validation(dark_discreteness dark/discreteness.py)
onion_validation(dark_reflect dark/reflect.py)
onion_validation(cosmology_fig6 cosmology/fig6.py)
onion_validation(cosmology_fig7 cosmology/fig7.py)
onion_validation(cosmology_outer_mass cosmology/outer_mass.py)
onion_validation(cosmology_mixed cosmology/mixed.py)
onion_validation(cosmology_bertschinger cosmology/bertschinger.py)
onion_validation(energy_isochoric energy/isochoric.py)
onion_validation(energy_isobaric energy/isobaric.py)
onion_validation(energy_collapse energy/collapse.py LONG)
onion_validation(cooled_mass_fig11 cooled_mass/fig11.py LONG)
