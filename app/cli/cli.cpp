#include "app/cli/cli.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace robogame::cli {
namespace {

// "%g" without trailing noise: 31536000, 0.5, 1e+06.
std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// The deepest subcommand that the parse reached ("legs" in "legs trian"), and its command path
// ("robogame-tool legs").
const CLI::App& deepest_command(const CLI::App& app, std::string& path) {
  path = app.get_name();
  const CLI::App* current = &app;
  for (;;) {
    const auto selected = current->get_subcommands();
    if (selected.empty()) {
      return *current;
    }
    current = selected.front();
    path += ' ';
    path += current->get_name();
  }
}

}  // namespace

void configure(CLI::App& app, const std::string& version) {
  app.set_help_flag("-h,--help", "print this help and exit 0");
  // An option given twice keeps its last value, as the programs' own parsers did (scripts append options
  // to a command line); repeatable options say so with ->multi_option_policy(TakeAll).
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  if (!version.empty()) {
    app.set_version_flag("--version", app.get_name() + " " + version, "print the version and exit 0");
  }
}

std::string usage_error_line(const CLI::App& app, const CLI::Error& error) {
  std::string path;
  const CLI::App& command = deepest_command(app, path);
  // A mistyped command: CLI11 would only say that a subcommand is required; name the word instead.
  const auto commands = command.get_subcommands([](const CLI::App*) { return true; });
  std::vector<std::string> rest = command.remaining();
  if (rest.empty()) {
    rest = app.remaining(true);
  }
  if (!commands.empty() && !rest.empty() && !rest.front().starts_with('-')) {
    std::string line = path + ": '" + rest.front() + "' is not a command; the commands:";
    for (const CLI::App* c : commands) {
      line += ' ';
      line += c->get_name();
    }
    return line;
  }
  return path + ": " + error.what() + " (" + path + " --help lists the options)";
}

namespace {

// Runs parse_call; turns CLI11's exceptions into the conventions' exit codes.
template <typename ParseCall>
std::optional<int> parse_with(CLI::App& app, ParseCall parse_call, std::string& error) {
  try {
    parse_call();
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // the help of the command it followed, on stdout, exit 0
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    error = usage_error_line(app, e);
    return kExitUsage;
  }
  return std::nullopt;
}

}  // namespace

std::optional<int> parse_args(CLI::App& app, const std::vector<std::string>& args, std::string& error) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  return parse_with(
      app, [&] { app.parse(reversed); }, error);
}

std::optional<int> parse(CLI::App& app, int argc, const char* const* argv) {
  std::string error;
  const std::optional<int> code = parse_with(
      app, [&] { app.parse(argc, argv); }, error);
  if (!error.empty()) {
    std::cerr << error << '\n';
  }
  return code;
}

CLI::Validator number_in(double min, double max, const std::string& what, bool min_open) {
  const std::string range =
      std::string(min_open ? "(" : "[") + number_text(min) + ", " + number_text(max) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const std::string refusal = "'" + text + "' is not " + what + " in " + range;
        if (text.empty() || std::isspace(static_cast<unsigned char>(text.front())) != 0) {
          return refusal;
        }
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        // NaN fails every comparison; inf and 1e308 fail the upper bound.
        if (end != text.c_str() + text.size() || !std::isfinite(v) || !(min_open ? v > min : v >= min) ||
            !(v <= max)) {
          return refusal;
        }
        return {};
      },
      "NUMBER in " + range);
}

CLI::Validator integer_in(std::int64_t min, std::int64_t max) {
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        std::int64_t v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || ec != std::errc() || end != text.data() + text.size() || v < min || v > max) {
          return "'" + text + "' is not an integer in " + range;
        }
        text = std::to_string(v);  // CLI11 reads "010" as octal; the plain decimal is what was meant
        return {};
      },
      "INTEGER in " + range);
}

CLI::Validator one_of(const std::vector<std::string>& choices) {
  std::string listed;
  for (const std::string& c : choices) {
    listed += listed.empty() ? "" : ", ";
    listed += c;
  }
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        for (const std::string& c : choices) {
          if (text == c) {
            return {};
          }
        }
        return "'" + text + "' is not one of " + listed;
      },
      "one of " + listed);
}

CLI::Validator unsigned_integer() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
          return "'" + text + "' is not a non-negative integer";
        }
        text = std::to_string(v);
        return {};
      },
      "INTEGER >= 0");
}

}  // namespace robogame::cli
