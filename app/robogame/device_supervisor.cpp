#include "app/robogame/device_supervisor.hpp"

#include <spdlog/spdlog.h>

namespace robogame::app {

const char* device_state_name(DeviceState state) {
  switch (state) {
    case DeviceState::kMissing:
      return "missing";
    case DeviceState::kFault:
      return "fault";
    case DeviceState::kOk:
      return "ok";
  }
  return "?";
}

DeviceSupervisor::~DeviceSupervisor() {
  opener_.stop();
  for (std::size_t i = count_; i > 0; --i) {
    entries_[i - 1].device->cleanup();
  }
}

bool DeviceSupervisor::add(LifecycleDevice& device) {
  if (count_ == kMaxDevices) {
    return false;
  }
  const std::size_t index = count_++;
  Entry& e = entries_[index];
  e.device = &device;
  e.backoff = Backoff(params_.reopen_min, params_.reopen_max);
  opener_.set_job(index, [this, index](core::TimePoint now) { configure_job(index, now); });
  return true;
}

bool DeviceSupervisor::start(core::TimePoint now) {
  bool all = true;
  for (std::size_t i = 0; i < count_; ++i) {
    configure_job(i, now);
    take_configured(entries_[i], now);
    all = all && entries_[i].phase == Phase::kActive;
  }
  opener_.start();
  return all;
}

void DeviceSupervisor::configure_job(std::size_t index, core::TimePoint now) {
  Entry& e = entries_[index];
  e.device->cleanup();  // a lost device's leftovers (the old bus, its CAN log's thread) go first
  e.configured = e.device->configure(now, !e.failure_logged);
  if (!e.configured) {
    e.failure_logged = true;
  } else if (e.failure_logged) {
    spdlog::info("{}: opened again", e.device->name());
    e.failure_logged = false;
  }
}

void DeviceSupervisor::take_configured(Entry& e, core::TimePoint now) {
  if (e.configured && e.device->activate(now)) {
    e.phase = Phase::kActive;
    e.last = DeviceReturn::kFault;  // until its first read
    ++e.activations;
    e.backoff.succeeded();
    return;
  }
  e.phase = Phase::kUnconfigured;  // cleaned up by the next configure job
  e.backoff.failed(now);
}

void DeviceSupervisor::lost(Entry& e, core::TimePoint now, controller::Inputs* in) {
  e.phase = Phase::kUnconfigured;
  e.last = DeviceReturn::kLost;
  ++e.losses;
  e.failure_logged = true;  // the adapter said why it was lost; the failed reopens that follow stay quiet
  e.backoff.failed(now);
  if (in != nullptr) {
    e.device->fill_absent(*in);
  }
}

void DeviceSupervisor::read(core::TimePoint now, controller::Inputs& in) {
  for (std::size_t i = 0; i < count_; ++i) {
    Entry& e = entries_[i];
    if (e.phase == Phase::kConfiguring && opener_.done(i)) {
      opener_.release(i);
      take_configured(e, now);
    }
    if (e.phase == Phase::kUnconfigured && e.backoff.due(now) && opener_.request(i, now)) {
      e.phase = Phase::kConfiguring;
    }
    if (e.phase != Phase::kActive) {
      e.last = DeviceReturn::kLost;
      e.device->fill_absent(in);
      continue;
    }
    e.last = e.device->read(now, in);
    if (e.last == DeviceReturn::kLost) {
      lost(e, now, &in);
    }
  }
}

void DeviceSupervisor::write(core::TimePoint now, const controller::Outputs& out) {
  for (std::size_t i = 0; i < count_; ++i) {
    Entry& e = entries_[i];
    if (e.phase != Phase::kActive) {
      continue;
    }
    const DeviceReturn r = e.device->write(now, out);
    if (r == DeviceReturn::kLost) {
      lost(e, now, nullptr);
    } else if (r > e.last) {
      e.last = r;
    }
  }
}

bool DeviceSupervisor::deactivate_step(core::TimePoint now) {
  for (std::size_t i = 0; i < count_; ++i) {
    Entry& e = entries_[i];
    if (e.phase != Phase::kActive) {
      continue;
    }
    if (!e.device->deactivate(now)) {
      return false;  // this one needs another period; the later ones wait for it
    }
    e.phase = Phase::kInactive;
  }
  return true;
}

DeviceState DeviceSupervisor::state(std::size_t index) const {
  const Entry& e = entries_[index];
  if (e.phase != Phase::kActive) {
    return DeviceState::kMissing;
  }
  return e.last == DeviceReturn::kOk ? DeviceState::kOk : DeviceState::kFault;
}

}  // namespace robogame::app
