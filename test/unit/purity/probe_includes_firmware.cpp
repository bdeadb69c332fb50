// The control for probe_includes_hal.cpp: compiled the same way, firmware headers are found, and the
// firmware is compiled with EIGEN_NO_MALLOC.
#include "firmware/core/vec2.hpp"
#include "firmware/perception/kalman.hpp"

#ifndef EIGEN_NO_MALLOC
#error "firmware is compiled without EIGEN_NO_MALLOC"
#endif

double probe_norm() {
  return robogame::core::Vec2{3.0, 4.0}.norm();
}
