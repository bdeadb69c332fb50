# Small types shared by the whole core: header-only.
add_library(robogame_core INTERFACE)
target_link_libraries(robogame_core INTERFACE Eigen3::Eigen)
# Fixed-size Eigen only: a heap allocation by Eigen asserts (Debug builds). On the interface, so that every
# translation unit that includes a firmware header compiles Eigen the same way.
target_compile_definitions(robogame_core INTERFACE EIGEN_NO_MALLOC)

# A switch's edges and level -> flapping and stuck verdicts (the cup switch's adapter feeds it).
add_library(robogame_switch_monitor STATIC switch_monitor.cpp)
target_link_libraries(robogame_switch_monitor PUBLIC robogame_core PRIVATE robogame_warnings)
