// Child of store_crash_test: stores games as fast as it can and writes "G <id>\n" to stdout once each game is
// acknowledged as durable. The parent kills it with SIGKILL at a random moment.
//   store_crash_child DATABASE SEED

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "hal/store/store.hpp"
#include "test/unit/store/store_fixture.hpp"

int main(int argc, char** argv) {
  using namespace robogame::store;
  if (argc != 3) {
    std::fprintf(stderr, "usage: store_crash_child DATABASE SEED\n");
    return 2;
  }
  StoreParams params;
  params.database.path = argv[1];
  params.on_game_durable = [](GameId id) {
    char line[32];
    const int n = std::snprintf(line, sizeof line, "G %llu\n", static_cast<unsigned long long>(id));
    if (::write(STDOUT_FILENO, line, static_cast<std::size_t>(n)) != n) {
      std::_Exit(3);
    }
  };
  Status status;
  OpenReport report;
  auto store = Store::open(params, status, report);
  if (!status.is_ok() || report.moved_aside) {
    std::fprintf(stderr, "crash child: start-up problem: %s %s\n", status.message.c_str(),
                 report.problem.c_str());
    return 1;
  }
  store->start();
  const auto seed = std::strtoull(argv[2], nullptr, 10);
  testing::GameShape shape;
  shape.path_samples = 20 + static_cast<std::uint32_t>(seed % 60);
  shape.evaluation_periods = 1 + static_cast<std::uint32_t>(seed % 4);
  for (;;) {
    testing::play_game(*store, static_cast<robogame::cbr::PlayerId>(1 + seed % 3), shape, seed);
  }
}
