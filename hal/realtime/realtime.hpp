#pragma once
// Real time per thread: only the control loop's thread runs SCHED_FIFO; every helper thread (logger, store
// writer, device opener, CAN log writer, control server, signal reporter) stays SCHED_OTHER, so that a
// helper's fsync or a slow client never competes with the loop at its own priority.

#include <string>

namespace robogame::hal {

// Puts the calling thread under SCHED_OTHER (nice 0), whatever policy the process was started with (a
// unit with CPUSchedulingPolicy=, chrt). Called before any helper thread exists, so that they all inherit
// it. Returns false with `error` set ("sched_setscheduler(SCHED_OTHER): <strerror>") when refused.
bool make_this_thread_normal(std::string& error);

// Puts the calling thread under SCHED_FIFO at `priority` (1 to 99) with SCHED_RESET_ON_FORK: a thread it
// creates later starts as SCHED_OTHER. Returns false with `error` set ("SCHED_FIFO priority P: <strerror>",
// for example EPERM without CAP_SYS_NICE or RLIMIT_RTPRIO) when refused; the thread keeps its policy.
bool make_this_thread_realtime(int priority, std::string& error);

// Locks the process's pages in memory as they are touched (mlockall with MCL_CURRENT | MCL_FUTURE |
// MCL_ONFAULT): no page fault to disk on the loop's path, and the helpers' untouched stack reserves are
// not made resident. Returns false with `error` set ("mlockall: <strerror>", for example ENOMEM or EPERM
// under a small RLIMIT_MEMLOCK) when refused.
bool lock_memory(std::string& error);

}  // namespace robogame::hal
