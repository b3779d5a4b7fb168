# The onset of fluidisation of a small bed (1000 beads) against Ergun, unresolved CFD-DEM on 2
# ranks: two packed and two fluidised runs, each settling the same bed dry first. About 100 s;
# label long since 2026-12-25 (the default run's time; the fixed bed, the settling sphere and the
# rotor stay in it): ctest -L long -R coupled_fluidisation.
if(TARGET pstac AND TARGET pstac_coupling)
  pstac_validation_script(coupled_fluidisation run_fluidisation.sh fluidisation 1200 LABEL long)
endif()
