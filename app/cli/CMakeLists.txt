# The project's command-line conventions on CLI11: exit codes, one-line usage errors, checked numbers.
add_library(robogame_cli STATIC cli.cpp)
target_link_libraries(robogame_cli PUBLIC CLI11::CLI11 PRIVATE robogame_warnings)
