# A torque-driven rotor in a viscous annulus against the circular Couette flow: an immersed DEM
# mesh spun by the fluid's torque fed back to its motion, 2 ranks. Default run: cells of 1 mm
# (a gap of 10 cells, about 50 s); label long: also cells of 2/3 mm, the convergence and its
# extrapolation (about 6 minutes more).
if(TARGET pstac AND TARGET pstac_coupling)
  pstac_validation_script(coupled_rotor run_rotor.sh rotor 900)
  pstac_validation_script(coupled_rotor_refined run_rotor.sh rotor_refined 3600 LABEL long
                          ARGS refined)
endif()
