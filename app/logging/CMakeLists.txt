add_library(robogame_logging STATIC logging.cpp)
target_link_libraries(robogame_logging PUBLIC spdlog::spdlog PkgConfig::LIBSYSTEMD PRIVATE robogame_warnings)
