# The cup switch: libgpiod 1.6 edge events (or a pipe from the rig), the level as read and its health.
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod)
add_library(robogame_gpio STATIC cup_switch.cpp)
target_link_libraries(robogame_gpio PUBLIC robogame_core robogame_switch_monitor PkgConfig::GPIOD
                      PRIVATE robogame_warnings)
