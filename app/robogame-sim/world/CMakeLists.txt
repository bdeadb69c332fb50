# Geometry of the simulated world: a laser ray caster over circles and segments, and walking people.
add_library(robogame_sim_world STATIC ray_caster.cpp walking_person.cpp)
target_link_libraries(robogame_sim_world PUBLIC robogame_core PRIVATE robogame_warnings)
