add_library(robogame_field STATIC potential_field.cpp)
    target_link_libraries(robogame_field PUBLIC robogame_core PRIVATE robogame_warnings)
