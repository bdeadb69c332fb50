# robogame-rig: the simulator's world (robogame_sim) in real time behind the emulated devices, with fault
# injection and its own safety-envelope check (docs/rig.md).
add_library(robogame_rig STATIC rig.cpp rig_config.cpp rig_command.cpp envelope_monitor.cpp)
target_link_libraries(robogame_rig PUBLIC robogame_sim robogame_emu_drives robogame_emu_cup robogame_emu_head robogame_face_file robogame_urg_emulator
                                          robogame_config robogame_motion robogame_hal_clock
                      PRIVATE robogame_warnings)

add_executable(robogame-rig rig_main.cpp)
target_link_libraries(robogame-rig PRIVATE robogame_rig robogame_process robogame_cli robogame_warnings)
