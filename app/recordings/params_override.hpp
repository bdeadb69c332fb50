#pragma once
// Sets perception parameters by name ("tracker.gate_base=0.4") for tuning runs of the offline tools.

#include <string>
#include <string_view>

#include "firmware/perception/params.hpp"

namespace robogame::recordings {

// Applies one `section.name=value` assignment. Returns false with `error` set for an unknown name or a
// value that is not a number (booleans take 0/1).
bool set_perception_param(perception::Params& params, std::string_view assignment, std::string& error);

// Every settable name with its current value, one `name=value` per line.
std::string describe_perception_params(const perception::Params& params);

}  // namespace robogame::recordings
