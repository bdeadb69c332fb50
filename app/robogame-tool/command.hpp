#pragma once
// robogame-tool is a set of subcommands. Each lives in its own cmd_*.cpp and registers itself with a
// static CommandRegistration, so adding a command touches no shared file:
//
//   CommandRun setup_thing(CLI::App& command) {
//     auto o = std::make_shared<ThingOptions>();
//     command.add_option("--in", o->in, "what is read")->required();
//     return [o] { return run_thing(*o); };
//   }
//   const CommandRegistration kRegistration{{"thing", "one line for robogame-tool --help", setup_thing}};
//
// The conventions (app/cli/cli.hpp) hold for every command: --help exits 0, a usage error is one line
// naming the option and exits 2.

#include <functional>
#include <span>
#include <string_view>

#include <CLI/CLI.hpp>

namespace robogame::tool {

// What runs a command once its command line parsed. Returns the process exit code.
using CommandRun = std::function<int()>;

// Declares the command's options, positionals and nested subcommands on `command` (already named, with
// its summary). Returns what runs it; the options it fills must outlive the parse (a shared_ptr captured
// by the returned function).
using CommandSetup = CommandRun (*)(CLI::App& command);

struct Command {
  std::string_view name;
  std::string_view summary;  // one line for `robogame-tool --help`
  CommandSetup setup;
};

// Registers a command at static-initialisation time.
struct CommandRegistration {
  explicit CommandRegistration(const Command& command);
};

// All registered commands, sorted by name.
std::span<const Command> registered_commands();

// The nested subcommand of `command` that the parse selected (face list, legs train, ...), or nullptr.
// Returns it.
const CLI::App* selected_subcommand(const CLI::App& command);

}  // namespace robogame::tool
