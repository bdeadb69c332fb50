#include <algorithm>
#include <array>
#include <cstdio>
#include <span>
#include <string_view>
#include <vector>

#include "app/robogame-tool/command.hpp"

namespace robogame::tool {
namespace {

constexpr std::size_t kMaxCommands = 32;
std::array<Command, kMaxCommands>& command_table() {
  static std::array<Command, kMaxCommands> table{};
  return table;
}
std::size_t& command_count() {
  static std::size_t count = 0;
  return count;
}

void print_usage(std::FILE* out) {
  std::fprintf(out, "usage: robogame-tool COMMAND [ARGS...]\n\ncommands:\n");
  for (const Command& c : registered_commands()) {
    std::fprintf(out, "  %-14.*s %.*s\n", static_cast<int>(c.name.size()), c.name.data(),
                 static_cast<int>(c.summary.size()), c.summary.data());
  }
  std::fprintf(out, "\n'robogame-tool COMMAND --help' describes one command.\n");
}

}  // namespace

CommandRegistration::CommandRegistration(const Command& command) {
  if (command_count() < kMaxCommands) {
    command_table()[command_count()++] = command;
  }
}

std::span<const Command> registered_commands() {
  auto& table = command_table();
  std::sort(table.begin(), table.begin() + static_cast<std::ptrdiff_t>(command_count()),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  return {table.data(), command_count()};
}

}  // namespace robogame::tool

int main(int argc, char** argv) {
  using robogame::tool::registered_commands;
  std::vector<std::string_view> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "-h" || args[0] == "--help" || args[0] == "help") {
    robogame::tool::print_usage(args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  for (const auto& c : registered_commands()) {
    if (c.name == args[0]) {
      return c.run(std::span<const std::string_view>(args).subspan(1));
    }
  }
  std::fprintf(stderr, "robogame-tool: unknown command '%.*s'\n", static_cast<int>(args[0].size()),
               args[0].data());
  robogame::tool::print_usage(stderr);
  return 2;
}
