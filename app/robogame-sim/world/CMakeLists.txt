# The simulated world's geometry, shared by the simulator, the perception tests and the rig: segments and
# circles, the URG-04LX laser model (fast whole-scan ray casting, noise, dropouts), rooms, the walking
# person's legs, seeded random numbers. No TOML, no controller: scene files are read by robogame_sim.
add_library(robogame_sim_world STATIC geometry.cpp scene.cpp laser_model.cpp gait.cpp)
target_link_libraries(robogame_sim_world PUBLIC robogame_core PRIVATE robogame_warnings)
