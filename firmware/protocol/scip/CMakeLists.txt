# SCIP 2.0 codec (Hokuyo URG laser scanners): pure, allocation-free, incremental.
add_library(robogame_scip STATIC decoder.cpp encoder.cpp scip.cpp)
target_link_libraries(robogame_scip PUBLIC robogame_core PRIVATE robogame_warnings)
