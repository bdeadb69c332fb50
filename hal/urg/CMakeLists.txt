# Hokuyo URG-04LX driver: SCIP 2.0 over a serial port, non-blocking, with fault recovery.
add_library(robogame_urg STATIC urg_driver.cpp clock_mapper.cpp)
target_link_libraries(robogame_urg PUBLIC robogame_scip robogame_serial robogame_core PRIVATE robogame_warnings)
