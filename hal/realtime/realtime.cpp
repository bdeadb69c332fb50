#include "hal/realtime/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace robogame::hal {

namespace {
// Older C libraries do not define the flags of newer kernels.
#ifndef SCHED_RESET_ON_FORK
constexpr int kResetOnFork = 0x40000000;
#else
constexpr int kResetOnFork = SCHED_RESET_ON_FORK;
#endif
#ifndef MCL_ONFAULT
constexpr int kLockOnFault = 4;
#else
constexpr int kLockOnFault = MCL_ONFAULT;
#endif
}  // namespace

bool make_this_thread_normal(std::string& error) {
  sched_param sp{};
  sp.sched_priority = 0;
  // pid 0: on Linux the calling thread only, not the whole process.
  if (::sched_setscheduler(0, SCHED_OTHER, &sp) != 0) {
    error = std::string("sched_setscheduler(SCHED_OTHER): ") + std::strerror(errno);
    return false;
  }
  return true;
}

bool make_this_thread_realtime(int priority, std::string& error) {
  sched_param sp{};
  sp.sched_priority = priority;
  if (::sched_setscheduler(0, SCHED_FIFO | kResetOnFork, &sp) != 0) {
    error = "SCHED_FIFO priority ";
    error += std::to_string(priority);
    error += ": ";
    error += std::strerror(errno);
    return false;
  }
  return true;
}

bool lock_memory(std::string& error) {
  if (::mlockall(MCL_CURRENT | MCL_FUTURE | kLockOnFault) != 0) {
    error = std::string("mlockall: ") + std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace robogame::hal
