#include "app/robogame/device_opener.hpp"

namespace robogame::app {

void DeviceOpener::stop() {
  if (thread_.joinable()) {
    stop_.store(true, std::memory_order_release);
    wake_.fetch_add(1, std::memory_order_release);
    wake_.notify_one();
    thread_.join();
  }
}

void DeviceOpener::start() {
  if (!thread_.joinable()) {
    thread_ = std::thread([this] { run(); });
  }
}

bool DeviceOpener::request(Job job, core::TimePoint now) {
  Slot& s = slots_[job];
  if (s.state.load(std::memory_order_acquire) != kIdle) {
    return false;
  }
  s.now_ns.store(core::to_ns(now), std::memory_order_relaxed);
  s.state.store(kRequested, std::memory_order_release);
  wake_.fetch_add(1, std::memory_order_release);
  wake_.notify_one();
  return true;
}

bool DeviceOpener::wait_until_settled(std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    bool pending = false;
    for (const Slot& s : slots_) {
      pending = pending || s.state.load(std::memory_order_acquire) == kRequested;
    }
    if (!pending) {
      return true;
    }
    if (std::chrono::steady_clock::now() >= deadline) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void DeviceOpener::run() {
  for (;;) {
    const std::uint32_t seen = wake_.load(std::memory_order_acquire);
    for (std::size_t j = 0; j < kJobCount; ++j) {
      Slot& s = slots_[j];
      if (s.state.load(std::memory_order_acquire) == kRequested) {
        if (jobs_[j]) {
          jobs_[j](core::time_from_ns(s.now_ns.load(std::memory_order_relaxed)));
        }
        jobs_run_.fetch_add(1, std::memory_order_relaxed);
        s.state.store(kDone, std::memory_order_release);
      }
    }
    if (stop_.load(std::memory_order_acquire)) {
      return;
    }
    wake_.wait(seen, std::memory_order_acquire);
  }
}

}  // namespace robogame::app
