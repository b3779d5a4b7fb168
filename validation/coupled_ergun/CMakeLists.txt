# The pressure drop through a fixed bed against Ergun (Gidaspow drag) and the Di Felice bed
# relation, unresolved CFD-DEM on 2 ranks, in the bed's core (3 %). About 20 s.
if(TARGET pstac AND TARGET pstac_coupling)
  pstac_validation_script(coupled_ergun_bed run_ergun.sh ergun 600)
endif()
