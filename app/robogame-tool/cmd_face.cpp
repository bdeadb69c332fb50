// robogame-tool face: the head's expressions from a face file (config/face.txt format), in the terminal.
//   face list [--frames FILE]        every expression with its frames, and the situation map
//   face show NAME [--frames FILE]   the frames of one expression (NAME "all": every expression)
//   face check FILE                  validate a face file
// Without --frames the built-in copy of config/face.txt is used. Exit 0, or 2 for a usage error, an
// invalid file (one line per problem, FILE:LINE: what) or an unknown expression.
#include <cstdio>
#include <memory>
#include <string>

#include "app/face/face_file.hpp"
#include "app/robogame-tool/command.hpp"

namespace robogame::tool {
namespace {

constexpr int kExitUsage = 2;

// Loads the file (or the built-in copy) and prints every error. Returns false when there was one.
bool load(const std::string& path, face::FaceTable& table) {
  const auto errors = face_file::load_face_file(path, table);
  const std::string name = path.empty() ? std::string(face_file::kBuiltinName) : path;
  for (const auto& e : errors) {
    std::fprintf(stderr, "%s\n", face_file::format_error(name, e).c_str());
  }
  return errors.empty();
}

void print_expression(const face::FaceTable& t, std::uint8_t e) {
  const face::FaceExpression& x = t.expressions[e];
  std::string shown_for;
  for (std::size_t s = 0; s < face::kSituationCount; ++s) {
    if (t.expression_of[s] == e) {
      shown_for +=
          std::string(shown_for.empty() ? "" : ", ") + face::to_string(static_cast<face::Situation>(s));
    }
  }
  std::printf("%s (%s, %d frame%s; shown for: %s)\n", std::string(x.name_view()).c_str(),
              x.loop ? "loop" : "once", x.frame_count, x.frame_count == 1 ? "" : "s",
              shown_for.empty() ? "nothing" : shown_for.c_str());
  for (std::uint8_t k = 0; k < x.frame_count; ++k) {
    std::printf("  frame %d, %d ms\n", k + 1, x.frames[k].hold_ms);
    const std::string art = face_file::render(x.frames[k].bitmap);
    std::size_t start = 0;
    while (start < art.size()) {
      const std::size_t end = art.find('\n', start);
      std::printf("  |%s|\n", art.substr(start, end - start).c_str());
      start = end + 1;
    }
  }
}

int run_check(const std::string& path) {
  face::FaceTable table;
  if (!load(path, table)) {
    return kExitUsage;
  }
  std::printf("%s: %d expressions, every situation mapped\n", path.c_str(), table.expression_count);
  return 0;
}

int run_list(const std::string& frames) {
  face::FaceTable table;
  if (!load(frames, table)) {
    return kExitUsage;
  }
  for (std::uint8_t e = 0; e < table.expression_count; ++e) {
    const face::FaceExpression& x = table.expressions[e];
    std::printf("%-23s %s, %d frame%s\n", std::string(x.name_view()).c_str(), x.loop ? "loop" : "once",
                x.frame_count, x.frame_count == 1 ? "" : "s");
  }
  std::printf("\nsituation          expression\n");
  for (std::size_t s = 0; s < face::kSituationCount; ++s) {
    std::printf("%-18s %s\n", face::to_string(static_cast<face::Situation>(s)),
                std::string(table.name_of(table.expression_of[s])).c_str());
  }
  return 0;
}

int run_show(const std::string& name, const std::string& frames) {
  face::FaceTable table;
  if (!load(frames, table)) {
    return kExitUsage;
  }
  if (name == "all") {
    for (std::uint8_t e = 0; e < table.expression_count; ++e) {
      print_expression(table, e);
    }
    return 0;
  }
  const std::uint8_t e = table.find(name);
  if (e == face::kNoExpression) {
    std::fprintf(stderr, "robogame-tool face: no expression '%s' (robogame-tool face list)\n", name.c_str());
    return kExitUsage;
  }
  print_expression(table, e);
  return 0;
}

struct FaceOptions {
  std::string frames;  // "" = the built-in copy
  std::string name;    // show
  std::string file;    // check
};

CommandRun setup_face(CLI::App& command) {
  auto o = std::make_shared<FaceOptions>();
  command.require_subcommand(1);
  constexpr const char* kFramesHelp = "the face file (default: the built-in copy of config/face.txt)";
  CLI::App* list = command.add_subcommand("list", "every expression with its frames, and the situation map");
  list->add_option("--frames", o->frames, kFramesHelp)->option_text("FILE");
  CLI::App* show = command.add_subcommand("show", "the frames of one expression drawn (NAME all: every one)");
  show->add_option("NAME", o->name, "the expression, or all")->required();
  show->add_option("--frames", o->frames, kFramesHelp)->option_text("FILE");
  CLI::App* check = command.add_subcommand("check", "validate a face file: FILE:LINE per problem, exit 2");
  check->add_option("FILE", o->file, "the face file")->required();
  return [o, list, show] {
    if (list->parsed()) {
      return run_list(o->frames);
    }
    if (show->parsed()) {
      return run_show(o->name, o->frames);
    }
    return run_check(o->file);
  };
}

const CommandRegistration kRegistration{
    {"face", "the head's expressions: list, show NAME|all, check FILE (config/face.txt)", setup_face}};

}  // namespace
}  // namespace robogame::tool
