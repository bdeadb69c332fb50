# The simulated world: scene, robot base, laser, person and player models, cup and ball (docs/simulator.md).
add_library(robogame_sim STATIC geometry.cpp scene.cpp laser_model.cpp robot_plant.cpp person_body.cpp
                                      player.cpp world.cpp)
target_link_libraries(robogame_sim PUBLIC robogame_core robogame_controller PkgConfig::TOMLPLUSPLUS
                      PRIVATE robogame_warnings)
