# Serial ports through libserialport (opened by name, raw 8N1, non-blocking reads, hang-up by poll()).
pkg_check_modules(LIBSERIALPORT REQUIRED IMPORTED_TARGET libserialport)
add_library(robogame_serial STATIC serial_port.cpp)
target_link_libraries(robogame_serial PUBLIC PkgConfig::LIBSERIALPORT PRIVATE robogame_warnings)
