# Reading a whole input file (configuration, scene, face file) with a size cap, regular files only.
add_library(robogame_files STATIC regular_file.cpp)
target_link_libraries(robogame_files PRIVATE robogame_warnings)
