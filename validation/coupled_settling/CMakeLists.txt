# A single sphere settling to its terminal velocity (Schiller-Naumann), unresolved CFD-DEM on
# 2 ranks: one-way and two-way, and the two-way run on 1 and 4 ranks (rank independence). Seconds.
if(TARGET pstac AND TARGET pstac_coupling)
  pstac_validation_script(coupled_settling_sphere run_settling.sh settling 600)
endif()
