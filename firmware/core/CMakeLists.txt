# Small types shared by the whole core: header-only.
add_library(robogame_core INTERFACE)
target_link_libraries(robogame_core INTERFACE Eigen3::Eigen)
