#pragma once

#include "firmware/controller/inputs.hpp"
#include "firmware/controller/outputs.hpp"
#include "firmware/core/time.hpp"

namespace robogame::controller {

struct ControllerParams {
  core::Duration laser_timeout = core::from_seconds(0.3);
  core::Duration drives_timeout = core::from_seconds(0.1);
  core::Duration cup_timeout = core::from_seconds(1.0);
};

// One tick of the whole pipeline. Pure: no I/O, no allocation, no clock of its own.
class Controller {
 public:
  explicit Controller(const ControllerParams& params) : params_(params) {}

  // Computes this tick's outputs from the inputs. Never fails: any stale input or fault yields zero
  // velocity with the reasons set in out.stop_reasons.
  void step(const Inputs& in, Outputs& out);

 private:
  std::uint32_t stale_reasons(const Inputs& in) const;

  ControllerParams params_;
};

}  // namespace robogame::controller
