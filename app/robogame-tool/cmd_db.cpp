// robogame-tool db: inspect a game database offline.
//   db check PATH                      exit 0 when sound, 1 with the reason when not
//   db stats PATH                      cases per player, mean PSI, games
//   db export PATH --table cases|games CSV with a header on stdout
//   db report PATH --player ID [--figure OUT.png] [--script PLOT.py]
//                                      a caregiver's report: games played/won/lost, active minutes, distance
//                                      walked, PSI trend; the figure is drawn by scripts/plot_report.py
// While the service has the file, each reads a consistent copy the service writes (db-copy, --socket PATH).
// Exit codes: 0 done, 1 the database is unsound or unreadable, 2 bad usage, 3 the figure failed.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli/cli.hpp"
#include "app/robogame-tool/command.hpp"
#include "app/robogame-tool/control_client.hpp"
#include "app/robogame/control_protocol.hpp"
#include "hal/store/database.hpp"
#include "hal/store/path_codec.hpp"

extern char** environ;

namespace robogame::tool {
namespace {

using store::Database;
using store::GameResult;
using store::Status;
using store::StoredGame;

int usage_error(const char* why) {
  std::fprintf(stderr, "robogame-tool db: %s\n", why);
  return 2;
}

// The service's control socket, for reading a live file through a copy (--socket, set once by run_db).
std::string control_socket = kDefaultControlSocket;

// Asks the service (which holds the file) for a consistent copy of it, in the socket's directory, and opens
// the copy. The copy's name is removed at once: the open descriptor keeps it readable to the end of the
// command.
Status open_through_service(std::unique_ptr<Database>& db) {
  char unique[48];
  std::snprintf(unique, sizeof unique, "%d-%08x", static_cast<int>(::getpid()),
                static_cast<unsigned>(std::chrono::steady_clock::now().time_since_epoch().count()));
  const std::string name = std::string(app::kCopyPrefix) + unique;
  const auto slash = control_socket.find_last_of('/');
  const std::string copy =
      (slash == std::string::npos ? std::string(".") : control_socket.substr(0, slash)) + "/" + name;
  std::string reply;
  std::string error;
  if (!control_request(control_socket, "db-copy " + name, reply, error)) {
    return Status::error(store::StatusCode::kBusy, error);
  }
  if (reply != "ok") {
    return Status::error(store::StatusCode::kBusy, "the service could not write a copy: " +
                                                       reply.substr(reply.rfind("error: ", 0) == 0 ? 7 : 0));
  }
  Status s = Database::open_copy(copy, db);
  ::unlink(copy.c_str());  // fails without write access to the directory; the service replaces it next time
  return s;
}

// Opens the file and pins one snapshot for the whole command, so that check, stats, export or report never
// mix two states of it. While a service has the file (it holds PATH.lock and SQLite's exclusive lock), the
// command reads a consistent copy that the service writes on request (db-copy on its control socket).
int open_or_fail(const std::string& path, std::unique_ptr<Database>& db) {
  Status s = Database::open_read_only(path, db);
  if (s.code == store::StatusCode::kBusy) {
    const std::string held = s.message;
    s = open_through_service(db);
    if (!s.is_ok()) {
      std::fprintf(stderr,
                   "%s: %s, and no copy could be had from it through %s (%s); run this as a user who may use "
                   "that socket (--socket PATH for another), or stop the service\n",
                   path.c_str(), held.c_str(), control_socket.c_str(), s.message.c_str());
      return 1;
    }
  }
  if (s.is_ok()) {
    s = db->begin_snapshot();
  }
  if (!s.is_ok()) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), s.message.c_str());
    return 1;
  }
  return 0;
}

double seconds(std::int64_t ns) {
  return static_cast<double>(ns) / 1e9;
}

int run_check(const std::string& path) {
  std::unique_ptr<Database> db;
  if (int rc = open_or_fail(path, db); rc != 0) {
    return rc;
  }
  const Status s = db->check();
  if (!s.is_ok()) {
    std::printf("%s: NOT sound: %s\n", path.c_str(), s.message.c_str());
    return 1;
  }
  std::size_t cases = 0;
  std::size_t games = 0;
  db->for_each_case([&](const store::CaseUpdate&) { ++cases; });
  db->for_each_game(0, [&](const StoredGame&) { ++games; });
  std::printf("%s: sound (schema %d, %zu cases, %zu games)\n", path.c_str(), store::kSchemaVersion, cases,
              games);
  return 0;
}

int run_stats(const std::string& path) {
  std::unique_ptr<Database> db;
  if (int rc = open_or_fail(path, db); rc != 0) {
    return rc;
  }
  struct PerPlayer {
    std::size_t cases = 0;
    double psi_sum = 0.0;
    std::size_t games = 0;
  };
  std::map<cbr::PlayerId, PerPlayer> players;
  Status s = db->for_each_case([&](const store::CaseUpdate& u) {
    PerPlayer& p = players[u.value.player];
    ++p.cases;
    p.psi_sum += static_cast<double>(u.value.psi);
  });
  if (s.is_ok()) {
    s = db->for_each_game(0, [&](const StoredGame& g) { ++players[g.player].games; });
  }
  if (!s.is_ok()) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), s.message.c_str());
    return 1;
  }
  std::vector<store::PlayerRecord> records;
  db->players(records);
  std::map<cbr::PlayerId, std::string> names;
  for (const auto& r : records) {
    names[r.id] = r.name;
  }
  std::printf("%-8s %-20s %8s %9s %7s\n", "player", "name", "cases", "mean_psi", "games");
  std::size_t total_cases = 0;
  double total_psi = 0.0;
  // A mean over no cases is no number: "-" rather than "nan".
  const auto mean_text = [](double sum, std::size_t n) {
    char text[32] = "-";
    if (n > 0) {
      std::snprintf(text, sizeof text, "%.3f", sum / static_cast<double>(n));
    }
    return std::string(text);
  };
  std::size_t total_games = 0;
  for (const auto& [id, p] : players) {
    std::printf("%-8u %-20s %8zu %9s %7zu\n", id, names.count(id) ? names[id].c_str() : "-", p.cases,
                mean_text(p.psi_sum, p.cases).c_str(), p.games);
    total_cases += p.cases;
    total_psi += p.psi_sum;
    total_games += p.games;
  }
  if (total_cases == 0) {
    std::printf("all: 0 cases, no PSI yet, %zu games\n", total_games);
  } else {
    std::printf("all: %zu cases, mean PSI %s\n", total_cases, mean_text(total_psi, total_cases).c_str());
  }
  return 0;
}

int run_export(const std::string& path, std::string_view table) {
  if (table != "cases" && table != "games") {
    return usage_error("--table must be cases or games");
  }
  std::unique_ptr<Database> db;
  if (int rc = open_or_fail(path, db); rc != 0) {
    return rc;
  }
  Status s;
  if (table == "cases") {
    std::printf("player,id,x,y,heading,psi,visits,updated_ns,updated_wall_ns\n");
    s = db->for_each_case([](const store::CaseUpdate& u) {
      const cbr::Case& c = u.value;
      std::printf("%u,%u,%.9g,%.9g,%.9g,%.9g,%u,%lld,%lld\n", c.player, c.id, static_cast<double>(c.x),
                  static_cast<double>(c.y), static_cast<double>(c.heading), static_cast<double>(c.psi),
                  c.visits, static_cast<long long>(c.updated_ns), static_cast<long long>(u.wall_ns));
    });
  } else {
    std::printf(
        "id,player,start_wall_ns,end_wall_ns,duration_s,result,evaluation_periods,psi_start,psi_end\n");
    s = db->for_each_game(0, [](const StoredGame& g) {
      std::printf("%llu,%u,%lld,%lld,%.3f,%s,%u,%.9g,%.9g\n", static_cast<unsigned long long>(g.id), g.player,
                  static_cast<long long>(g.start_wall_ns), static_cast<long long>(g.end_wall_ns),
                  seconds(g.duration_ns), store::game_result_name(g.result), g.evaluation_periods,
                  static_cast<double>(g.psi_start), static_cast<double>(g.psi_end));
    });
  }
  if (!s.is_ok()) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), s.message.c_str());
    return 1;
  }
  return 0;
}

// Least-squares slope of y over 0..n-1, or NaN for fewer than two points.
double slope(const std::vector<double>& y) {
  const auto n = static_cast<double>(y.size());
  if (y.size() < 2) {
    return std::nan("");
  }
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const auto x = static_cast<double>(i);
    sx += x;
    sy += y[i];
    sxx += x * x;
    sxy += x * y[i];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

int run_figure(const std::string& script, const std::string& games_csv, const std::string& path_csv,
               const std::string& out, cbr::PlayerId player) {
  const std::string python = "/usr/bin/python3";  // Debian's, which sees python3-matplotlib
  const std::string title = "player " + std::to_string(player);
  std::vector<const char*> argv = {python.c_str(),   script.c_str(), games_csv.c_str(),
                                   path_csv.c_str(), out.c_str(),    title.c_str(),
                                   nullptr};
  // The script's stderr goes to a pipe: on failure its last line (the exception, not the traceback) is
  // the one line the tool prints.
  int err_pipe[2];
  if (::pipe(err_pipe) != 0) {
    std::fprintf(stderr, "robogame-tool db report: cannot run %s: %s\n", python.c_str(),
                 std::strerror(errno));
    return 3;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, err_pipe[0]);
  pid_t pid = 0;
  const int spawned =
      posix_spawn(&pid, python.c_str(), &actions, nullptr, const_cast<char* const*>(argv.data()), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(err_pipe[1]);
  if (spawned != 0) {
    ::close(err_pipe[0]);
    std::fprintf(stderr, "robogame-tool db report: cannot run %s: %s\n", python.c_str(),
                 std::strerror(spawned));
    return 3;
  }
  std::string errors;
  char buffer[4096];
  for (ssize_t n = 0; (n = ::read(err_pipe[0], buffer, sizeof buffer)) > 0;) {
    errors.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(err_pipe[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string last;
    std::istringstream lines(errors);
    for (std::string line; std::getline(lines, line);) {
      if (line.find_first_not_of(" \t\r") != std::string::npos) {
        last = line.substr(line.find_first_not_of(" \t"));
      }
    }
    const std::string how = WIFEXITED(status) ? "exit code " + std::to_string(WEXITSTATUS(status))
                                              : "signal " + std::to_string(WTERMSIG(status));
    std::fprintf(stderr, "robogame-tool db report: the figure %s was not drawn: %s (%s, %s)\n", out.c_str(),
                 last.empty() ? "the script said nothing" : last.c_str(), script.c_str(), how.c_str());
    return 3;
  }
  std::printf("figure: %s\n", out.c_str());
  return 0;
}

int run_report(const std::string& path, cbr::PlayerId player, const std::string& figure,
               const std::string& script_arg) {
  std::unique_ptr<Database> db;
  if (int rc = open_or_fail(path, db); rc != 0) {
    return rc;
  }
  std::vector<StoredGame> games;
  Status s = db->for_each_game_of_player(player, [&](const StoredGame& g) { games.push_back(g); });
  if (!s.is_ok()) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), s.message.c_str());
    return 1;
  }
  std::size_t won = 0, lost = 0, abandoned = 0;
  double active_s = 0.0;
  double distance_m = 0.0;
  std::vector<double> psi_end;
  std::vector<double> distances;
  std::vector<store::PathSample> samples;
  std::vector<store::PathSample> last_path;
  for (const StoredGame& g : games) {
    won += g.result == GameResult::kPositive ? 1 : 0;
    lost += g.result == GameResult::kNegative ? 1 : 0;
    abandoned += g.result == GameResult::kAbandoned || g.result == GameResult::kRunning ? 1 : 0;
    active_s += seconds(g.duration_ns);
    double d = 0.0;
    if (db->path(g.id, samples).is_ok()) {
      d = store::person_distance_m(samples);
      if (!samples.empty()) {
        last_path = samples;
      }
    }
    distances.push_back(d);
    distance_m += d;
    if (g.result != GameResult::kRunning) {
      psi_end.push_back(static_cast<double>(g.psi_end));
    }
  }
  std::vector<store::PlayerRecord> records;
  db->players(records);
  std::string name = "-";
  for (const auto& r : records) {
    if (r.id == player) {
      name = r.name;
    }
  }
  std::printf("Session report for player %u (%s)\n", player, name.c_str());
  std::printf("  games played:     %zu (won %zu, lost %zu, abandoned %zu)\n", games.size(), won, lost,
              abandoned);
  std::printf("  active minutes:   %.1f\n", active_s / 60.0);
  std::printf("  distance walked:  %.1f m (from the tracked path)\n", distance_m);
  if (!psi_end.empty()) {
    const double trend = slope(psi_end);
    std::printf(
        "  PSI:              first game %.2f, last game %.2f, trend %+.3f per game (%s)\n", psi_end.front(),
        psi_end.back(), std::isnan(trend) ? 0.0 : trend,
        std::isnan(trend) || std::fabs(trend) < 0.005 ? "steady" : (trend > 0 ? "improving" : "declining"));
  } else {
    std::printf("  PSI:              no finished games\n");
  }

  if (figure.empty()) {
    return 0;
  }
  const std::string script = !script_arg.empty() ? script_arg : std::string(ROBOGAME_REPORT_SCRIPT);
  char games_csv[] = "/tmp/robogame-report-games-XXXXXX";
  char path_csv[] = "/tmp/robogame-report-path-XXXXXX";
  const int games_fd = mkstemp(games_csv);
  const int path_fd = mkstemp(path_csv);
  if (games_fd < 0 || path_fd < 0) {
    std::fprintf(stderr, "robogame-tool db report: cannot create temporary files\n");
    return 3;
  }
  std::FILE* gf = fdopen(games_fd, "w");
  std::FILE* pf = fdopen(path_fd, "w");
  std::fprintf(gf, "id,start_wall_ns,result,duration_s,distance_m,psi_start,psi_end\n");
  for (std::size_t i = 0; i < games.size(); ++i) {
    const StoredGame& g = games[i];
    std::fprintf(gf, "%llu,%lld,%s,%.3f,%.3f,%.6f,%.6f\n", static_cast<unsigned long long>(g.id),
                 static_cast<long long>(g.start_wall_ns), store::game_result_name(g.result),
                 seconds(g.duration_ns), distances[i], static_cast<double>(g.psi_start),
                 static_cast<double>(g.psi_end));
  }
  std::fprintf(pf, "t_s,person_x,person_y,robot_x,robot_y\n");
  for (const store::PathSample& p : last_path) {
    std::fprintf(pf, "%.3f,%.3f,%.3f,%.3f,%.3f\n", p.t_ms / 1000.0, static_cast<double>(p.person_x),
                 static_cast<double>(p.person_y), static_cast<double>(p.robot_x),
                 static_cast<double>(p.robot_y));
  }
  std::fclose(gf);
  std::fclose(pf);
  const int rc = run_figure(script, games_csv, path_csv, figure, player);
  ::unlink(games_csv);
  ::unlink(path_csv);
  return rc;
}

struct DbOptions {
  std::string path;
  std::string table;        // export
  std::int64_t player = 0;  // report
  std::string figure;       // report
  std::string script;       // report
  std::string socket = kDefaultControlSocket;
};

CommandRun setup_db(CLI::App& command) {
  auto o = std::make_shared<DbOptions>();
  command.require_subcommand(1);
  command.footer(
      "exit codes: 0 done, 1 the database is unsound or unreadable, 2 bad usage, 3 the figure failed");
  const auto add_path = [&o](CLI::App* sub) {
    sub->add_option("PATH", o->path, "the game database (SQLite)")->required();
    sub->add_option(
           "--socket", o->socket,
           std::string("the service's control socket, to read a live database through a copy (default ") +
               kDefaultControlSocket + ")")
        ->option_text("PATH");
    return sub;
  };
  CLI::App* check = add_path(command.add_subcommand("check", "whether the database is sound"));
  CLI::App* stats = add_path(command.add_subcommand("stats", "counts of cases, games and players"));
  CLI::App* exp = add_path(command.add_subcommand("export", "one table as CSV on stdout"));
  exp->add_option("--table", o->table, "cases or games")
      ->option_text("cases|games")
      ->required()
      ->check(cli::one_of({"cases", "games"}));
  CLI::App* report = add_path(command.add_subcommand("report", "a caregiver's session report of one player"));
  report->add_option("--player", o->player, "the player's id (0 or more; 0 is the unknown player)")
      ->option_text("ID")
      ->required()
      ->transform(cli::integer_in(0, std::numeric_limits<cbr::PlayerId>::max()));
  report->add_option("--figure", o->figure, "also draw the report's figure")->option_text("OUT.png");
  report->add_option("--script", o->script, "the figure script (default scripts/plot_report.py)")
      ->option_text("PLOT.py");
  return [o, check, stats, exp] {
    control_socket = o->socket;
    if (check->parsed()) {
      return run_check(o->path);
    }
    if (stats->parsed()) {
      return run_stats(o->path);
    }
    if (exp->parsed()) {
      return run_export(o->path, o->table);
    }
    return run_report(o->path, static_cast<cbr::PlayerId>(o->player), o->figure, o->script);
  };
}

const CommandRegistration kRegistration{
    {"db", "inspect a game database: check, stats, export, report", setup_db}};

}  // namespace
}  // namespace robogame::tool
