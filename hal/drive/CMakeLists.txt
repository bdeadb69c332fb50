# The three wheel drives as CiA 402 drives in profile velocity mode: bring-up, cyclic setpoints, faults.
add_library(robogame_drive STATIC drive_bus.cpp)
target_link_libraries(robogame_drive PUBLIC robogame_can robogame_cia402 robogame_motion
                      robogame_core PRIVATE robogame_warnings)
