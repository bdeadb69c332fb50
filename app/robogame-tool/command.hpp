#pragma once
// robogame-tool is a set of subcommands. Each lives in its own cmd_*.cpp and registers itself with a
// static CommandRegistration, so adding a command touches no shared file.

#include <span>
#include <string_view>

namespace robogame::tool {

// Runs one subcommand with the arguments after its name. Returns the process exit code.
using CommandFunction = int (*)(std::span<const std::string_view> args);

struct Command {
  std::string_view name;
  std::string_view summary;  // one line for `robogame-tool --help`
  CommandFunction run;
};

// Registers a command at static-initialisation time.
struct CommandRegistration {
  explicit CommandRegistration(const Command& command);
};

// All registered commands, sorted by name.
std::span<const Command> registered_commands();

}  // namespace robogame::tool
