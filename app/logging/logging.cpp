#include "app/logging/logging.hpp"

#include <spdlog/async.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/systemd_sink.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <memory>

namespace robogame::logging {
namespace {
// Queue slots of the logging thread; when full, the oldest message is dropped rather than blocking the loop.
constexpr std::size_t kQueueSlots = 4096;
}  // namespace

Destination detect_destination() {
  const char* stream = std::getenv("JOURNAL_STREAM");
  return (stream != nullptr && *stream != '\0') ? Destination::kJournal : Destination::kTerminal;
}

bool setup_logging(std::string_view level_name, Destination destination, std::string& error) {
  const spdlog::level::level_enum level = spdlog::level::from_str(std::string(level_name));
  // from_str maps unknown names to "off"; only accept "off" when it was asked for.
  if (level == spdlog::level::off && level_name != "off") {
    error = "unknown log level \"" + std::string(level_name) +
            "\": one of trace, debug, info, warn, error, critical, off";
    return false;
  }
  spdlog::init_thread_pool(kQueueSlots, 1);
  spdlog::sink_ptr sink;
  if (destination == Destination::kJournal) {
    // The journal adds its own timestamp and priority: keep the message plain.
    sink = std::make_shared<spdlog::sinks::systemd_sink_mt>("robogame");
    sink->set_pattern("%v");
  } else {
    sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
    sink->set_pattern("%Y-%m-%d %H:%M:%S.%e %^%l%$ %v");
  }
  auto logger = std::make_shared<spdlog::async_logger>("robogame", sink, spdlog::thread_pool(),
                                                       spdlog::async_overflow_policy::overrun_oldest);
  logger->set_level(level);
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(logger);
  return true;
}

void shutdown_logging() {
  // shutdown() drains the queue and joins the logging thread; afterwards a plain synchronous logger takes
  // over so that a late log call (from a destructor, say) still prints instead of hitting a null logger.
  spdlog::shutdown();
  spdlog::set_default_logger(
      std::make_shared<spdlog::logger>("robogame", std::make_shared<spdlog::sinks::stderr_color_sink_mt>()));
}

}  // namespace robogame::logging
