#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "app/cli/cli.hpp"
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

const CLI::App* selected_subcommand(const CLI::App& command) {
  const auto selected = command.get_subcommands();
  return selected.empty() ? nullptr : selected.front();
}

}  // namespace robogame::tool

int main(int argc, char** argv) {
  using namespace robogame;
  CLI::App app("Offline tools of robogame. 'robogame-tool COMMAND --help' describes one command.",
               "robogame-tool");
  cli::configure(app, ROBOGAME_VERSION);
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, tool::CommandRun>> commands;
  for (const tool::Command& c : tool::registered_commands()) {
    CLI::App* command = app.add_subcommand(std::string(c.name), std::string(c.summary));
    commands.emplace_back(command, c.setup(*command));
  }
  // `robogame-tool help` as well as --help, as before.
  const char* help_argv[] = {argv[0], "--help"};
  const bool help_word = argc == 2 && std::string_view(argv[1]) == "help";
  if (auto code = help_word ? cli::parse(app, 2, help_argv) : cli::parse(app, argc, argv)) {
    return *code;
  }
  for (const auto& [command, run] : commands) {
    if (command->parsed()) {
      return run();
    }
  }
  return cli::kExitUsage;  // not reached: require_subcommand(1)
}
