# The configuration: one TOML file (toml++) read into typed structs, every value checked.
file(GLOB config_sections CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/section_*.cpp)
add_library(robogame_config STATIC config_reader.cpp load_config.cpp ${config_sections})
target_link_libraries(robogame_config PUBLIC PkgConfig::TOMLPLUSPLUS robogame_controller PRIVATE robogame_files robogame_warnings)
# The device sections carry the hal modules' own parameter structs.
target_link_libraries(robogame_config PUBLIC robogame_can robogame_drive robogame_gpio robogame_urg robogame_head)
target_link_libraries(robogame_config PUBLIC robogame_store)
