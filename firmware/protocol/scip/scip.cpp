#include "firmware/protocol/scip/scip.hpp"

namespace robogame::protocol::scip {

StatusClass classify_status(std::string_view status) {
  if (status.size() == 1) {
    return status[0] == '0' ? StatusClass::kScip1Ok : StatusClass::kScip1Error;
  }
  if (status.size() != 2) {
    return StatusClass::kCommandError;
  }
  const bool digits = status[0] >= '0' && status[0] <= '9' && status[1] >= '0' && status[1] <= '9';
  if (!digits) {
    return StatusClass::kCommandError;  // "0A".."0Z" and the like: refused parameters
  }
  const int code = (status[0] - '0') * 10 + (status[1] - '0');
  if (code == 0) {
    return StatusClass::kOk;
  }
  if (code == 99) {
    return StatusClass::kScanData;
  }
  if (code == 98) {
    return StatusClass::kResumed;
  }
  if (code >= 50) {
    return StatusClass::kHardwareFault;
  }
  if (code >= 21) {
    return StatusClass::kStopped;
  }
  return StatusClass::kCommandError;
}

std::string_view to_string(StatusClass c) {
  switch (c) {
    case StatusClass::kOk:
      return "ok";
    case StatusClass::kScanData:
      return "scan_data";
    case StatusClass::kCommandError:
      return "command_error";
    case StatusClass::kStopped:
      return "stopped";
    case StatusClass::kHardwareFault:
      return "hardware_fault";
    case StatusClass::kResumed:
      return "resumed";
    case StatusClass::kScip1Ok:
      return "scip1_ok";
    case StatusClass::kScip1Error:
      return "scip1_error";
  }
  return "unknown";
}

RangeError range_error(std::uint32_t raw_mm) {
  if (raw_mm >= kMinValidRangeMm) {
    return RangeError::kNone;
  }
  switch (raw_mm) {
    case 0:
      return RangeError::kPossiblyFar;
    case 1:
    case 2:
    case 3:
    case 4:
    case 5:
      return RangeError::kLowIntensity;
    case 6:
      return RangeError::kPossiblyAt5700;
    case 7:
      return RangeError::kNeighbourError;
    case 9:
      return RangeError::kRepeatedError;
    case 16:
      return RangeError::kPossiblyAt4096;
    case 19:
      return RangeError::kNotMeasurable;
    default:
      return RangeError::kOther;
  }
}

std::string_view to_string(RangeError e) {
  switch (e) {
    case RangeError::kNone:
      return "none";
    case RangeError::kPossiblyFar:
      return "possibly_far";
    case RangeError::kLowIntensity:
      return "low_intensity";
    case RangeError::kPossiblyAt5700:
      return "possibly_at_5700mm";
    case RangeError::kNeighbourError:
      return "neighbour_error";
    case RangeError::kRepeatedError:
      return "repeated_error";
    case RangeError::kPossiblyAt4096:
      return "possibly_at_4096mm";
    case RangeError::kNotMeasurable:
      return "not_measurable";
    case RangeError::kOther:
      return "other";
  }
  return "unknown";
}

std::int64_t TimestampUnwrapper::unwrap(std::uint32_t raw) {
  raw &= kTimestampModulus - 1U;
  if (!started_) {
    started_ = true;
    last_raw_ = raw;
    base_ = 0;
    return raw;
  }
  constexpr auto kHalf = static_cast<std::int64_t>(kTimestampModulus / 2U);
  const std::int64_t step = static_cast<std::int64_t>(raw) - static_cast<std::int64_t>(last_raw_);
  if (step < -kHalf) {
    base_ += kTimestampModulus;  // wrapped forwards
  } else if (step > kHalf && base_ >= static_cast<std::int64_t>(kTimestampModulus)) {
    base_ -= kTimestampModulus;  // a late sample from before the last wrap
  }
  last_raw_ = raw;
  return base_ + raw;
}

}  // namespace robogame::protocol::scip
