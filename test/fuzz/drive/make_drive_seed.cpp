// Writes the seed of fuzz_drive's corpus from a recorded bring-up: DriveBus and the rig's emulated drives on
// a socketpair for `ticks` ticks with the candump mirror on; every frame the drives sent is written as a
// frame record, each tick boundary as a tick record with the drives silent, so that the fuzzer replays the
// drives itself. Usage: make_drive_seed OUT [TICKS]   (not part of a run; the seed is committed)

#include <sys/socket.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/robogame-rig/emulators/drives/emulated_drive_bus.hpp"
#include "hal/drive/drive_bus.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: make_drive_seed OUT [TICKS]\n");
    return 2;
  }
  const int ticks = argc > 2 ? std::atoi(argv[2]) : 150;
  const std::string log_path = std::string(argv[1]) + ".candump";
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds) != 0) {
    return 1;
  }
  robogame::hal::drive::DriveParams params;
  robogame::hal::can::CanParams can;
  can.log_path = log_path;
  std::string error;
  auto transport = robogame::hal::can::CanTransport::adopt(
      fds[0], can, robogame::hal::drive::DriveBus::receive_filters(params), error);
  auto emulator = robogame::rig::EmulatedDriveBus::adopt(fds[1], {}, error);
  if (!transport || !emulator) {
    std::fprintf(stderr, "make_drive_seed: %s\n", error.c_str());
    return 1;
  }
  robogame::hal::drive::DriveBus bus(params, *transport);
  auto now = robogame::core::time_from_ns(1'000'000'000);
  for (int i = 0; i < ticks; ++i) {
    bus.read(now);
    bus.write(now, {500.0, -500.0, 250.0});
    emulator->step(now);
    now += std::chrono::milliseconds(20);
  }
  transport->flush_log();
  transport.reset();

  // Log lines: "(SECONDS) can0 ID#DATA". The drives' frames are those the master's filters accept: not
  // NMT (0x000), SYNC (0x080), RPDO1 (0x200+), SDO requests (0x600+) or the master's heartbeat.
  std::ifstream log(log_path);
  std::vector<unsigned char> seed{0x00};  // header: no bring-up by the emulator, zero setpoints
  std::string line;
  std::string last_stamp;
  while (std::getline(log, line)) {
    std::istringstream in(line);
    std::string stamp, iface, frame;
    in >> stamp >> iface >> frame;
    const auto hash = frame.find('#');
    if (hash == std::string::npos) {
      continue;
    }
    const unsigned id = static_cast<unsigned>(std::stoul(frame.substr(0, hash), nullptr, 16));
    const bool from_drive = (id >= 0x081 && id < 0x100) || (id >= 0x180 && id < 0x200) ||
                            (id >= 0x280 && id < 0x300) || (id >= 0x580 && id < 0x600) ||
                            (id >= 0x700 && id != 0x700U + params.master_node_id);
    if (stamp != last_stamp && !last_stamp.empty()) {
      seed.push_back(0xC0);  // one tick, the emulated drives silent
    }
    last_stamp = stamp;
    if (!from_drive) {
      continue;
    }
    const std::string hex = frame.substr(hash + 1);
    seed.push_back(0x01);
    seed.push_back(static_cast<unsigned char>(id & 0xFF));
    seed.push_back(static_cast<unsigned char>(id >> 8));
    seed.push_back(static_cast<unsigned char>(hex.size() / 2));
    for (std::size_t b = 0; b < 8; ++b) {
      seed.push_back(
          b * 2 < hex.size() ? static_cast<unsigned char>(std::stoul(hex.substr(b * 2, 2), nullptr, 16)) : 0);
    }
  }
  std::remove(log_path.c_str());
  std::ofstream out(argv[1], std::ios::binary);
  out.write(reinterpret_cast<const char*>(seed.data()), static_cast<std::streamsize>(seed.size()));
  std::printf("make_drive_seed: %zu bytes, bus %s\n", seed.size(), bus.running() ? "running" : "not running");
  return out ? 0 : 1;
}
