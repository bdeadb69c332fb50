# The service: wiring, configuration and the fixed-rate loop.
add_library(robogame_service STATIC service_loop.cpp tick_stats.cpp builtin_world.cpp control_protocol.cpp
                                    control_server.cpp robot_devices.cpp device_opener.cpp
                                    device_supervisor.cpp device_adapters.cpp)
target_link_libraries(robogame_service PUBLIC robogame_controller robogame_hal_clock robogame_hal_realtime robogame_hal_systemd robogame_drive robogame_urg
                             robogame_game_store robogame_json
                             robogame_gpio robogame_head spdlog::spdlog
                      PRIVATE robogame_files robogame_warnings)

add_executable(robogame main.cpp)
target_compile_definitions(robogame PRIVATE ROBOGAME_VERSION="${PROJECT_VERSION}")
target_link_libraries(robogame PRIVATE robogame_cli robogame_service robogame_config robogame_face_file robogame_leg_model robogame_logging robogame_process
                                       robogame_warnings)
