# The onset of fluidisation of a small bed (1000 beads) against Ergun, unresolved CFD-DEM on 2
# ranks: two packed and two fluidised runs, each settling the same bed dry first. About 100 s.
if(TARGET pstac AND TARGET pstac_coupling)
  pstac_validation_script(coupled_fluidisation run_fluidisation.sh fluidisation 1200)
endif()
