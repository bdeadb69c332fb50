# The simulated world: scene files, robot base, person and player models, cup and ball (docs/simulator.md),
# on the shared geometry and laser of robogame_sim_world.
add_library(robogame_sim STATIC scene.cpp robot_plant.cpp person_body.cpp player.cpp world.cpp
            bystander.cpp)
target_link_libraries(robogame_sim PUBLIC robogame_sim_world robogame_core robogame_controller
                      PkgConfig::TOMLPLUSPLUS PRIVATE robogame_files robogame_warnings)
