#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/robogame/builtin_world.hpp"
#include "app/robogame/control_protocol.hpp"
#include "app/robogame/control_server.hpp"
#include "app/robogame/service_loop.hpp"
#include "hal/clock/monotonic_clock.hpp"

namespace robogame::app {
namespace {

TEST(ControlProtocol, RequestsChangeOperatorState) {
  OperatorState state;
  EXPECT_EQ(handle_control_request("player 42", state), "ok");
  EXPECT_EQ(state.player_id.load(), 42U);
  EXPECT_EQ(handle_control_request("pause", state), "ok");
  EXPECT_TRUE(state.paused.load());
  EXPECT_EQ(handle_control_request("stop", state), "ok");
  EXPECT_TRUE(state.stopped.load());
  EXPECT_EQ(handle_control_request("resume\r", state), "ok");
  EXPECT_FALSE(state.paused.load());
  EXPECT_FALSE(state.stopped.load());
}

TEST(ControlProtocol, MalformedRequestsAreRefusedWithAReason) {
  OperatorState state;
  state.player_id = 7;
  EXPECT_EQ(handle_control_request("player", state).rfind("error: player needs an id", 0), 0U);
  EXPECT_EQ(handle_control_request("player -1", state).rfind("error: player needs an id", 0), 0U);
  EXPECT_EQ(handle_control_request("player 99999999999", state).rfind("error: player needs an id", 0), 0U);
  EXPECT_EQ(handle_control_request("player 3x", state).rfind("error: player needs an id", 0), 0U);
  EXPECT_EQ(state.player_id.load(), 7U);  // nothing changed by a refused request
  EXPECT_EQ(handle_control_request("pause now", state), "error: pause takes no argument");
  EXPECT_FALSE(state.paused.load());
  EXPECT_EQ(handle_control_request("dance", state).rfind("error: unknown request 'dance'", 0), 0U);
  EXPECT_EQ(handle_control_request("", state).rfind("error: empty request", 0), 0U);
}

// Found by fuzz_control: a refused request's bytes were echoed as they were, so a form feed or carriage
// return in it broke the reply line.
TEST(ControlProtocol, ARefusalQuotesOnlyPrintableBytes) {
  OperatorState state;
  EXPECT_EQ(handle_control_request("stat\x0c\rus", state),
            "error: unknown request 'stat\\x0C\\x0Dus'; one of status, player ID, pause, resume, stop, "
            "db-copy NAME");
  EXPECT_EQ(handle_control_request("player 4\x01", state),
            "error: player needs an id from 0 to 4294967295, got '4\\x01'");
  EXPECT_EQ(handle_control_request(std::string_view("pa\0se", 5), state)
                .rfind("error: unknown request 'pa\\x00se'", 0),
            0U);
  EXPECT_EQ(state.player_id.load(), 0U);
}

// db-copy hands a checked file name to the copier and returns its reply; a name that could leave the
// socket's directory or that is not a copy's never reaches it.
TEST(ControlProtocol, DbCopyPassesOnlyACopysFileNameToTheCopier) {
  OperatorState state;
  std::vector<std::string> asked;
  const DatabaseCopier copier = [&asked](std::string_view name) {
    asked.emplace_back(name);
    return std::string("ok");
  };
  EXPECT_EQ(handle_control_request("db-copy robogame-db-copy-12-ab", state, copier), "ok");
  for (const char* bad :
       {"db-copy", "db-copy robogame-db-copy-", "db-copy ../robogame-db-copy-1",
        "db-copy robogame-db-copy-1/../../etc/x", "db-copy robogame-db-copy-1.db", "db-copy other-name"}) {
    EXPECT_EQ(handle_control_request(bad, state, copier).rfind("error: db-copy needs a file name", 0), 0U)
        << bad;
  }
  EXPECT_EQ(asked, (std::vector<std::string>{"robogame-db-copy-12-ab"}));
  EXPECT_EQ(handle_control_request("db-copy robogame-db-copy-1", state),
            "error: db-copy: this service has no store");
}

TEST(ControlProtocol, StatusReportsThePublishedSnapshot) {
  OperatorState state;
  StatusSnapshot s;
  s.ticks = 12;
  s.player_id = 3;
  s.paused = true;
  state.publish(s);
  const std::string json = handle_control_request("status", state);
  EXPECT_NE(json.find("\"ticks\":12"), std::string::npos) << json;
  EXPECT_NE(json.find("\"player\":3"), std::string::npos) << json;
  EXPECT_NE(json.find("\"paused\":true"), std::string::npos) << json;
}

// The status is JSON a script can parse (nlohmann-json writes it), velocities to 3 decimals.
TEST(ControlProtocol, StatusIsValidJsonWithEveryField) {
  OperatorState state;
  StatusSnapshot s;
  s.ticks = 18446744073709551615ULL;
  s.overruns = 2;
  s.stop_reasons = 0x80;
  s.player_id = 4294967295U;
  s.stopped = true;
  s.command_vx = 0.12349;
  s.command_vy = -0.5;
  s.command_omega = 1.0 / 3.0;
  state.publish(s);
  const auto status = nlohmann::json::parse(handle_control_request("status", state));
  EXPECT_EQ(status.at("ticks").get<std::uint64_t>(), 18446744073709551615ULL);
  EXPECT_EQ(status.at("overruns").get<std::uint64_t>(), 2U);
  EXPECT_EQ(status.at("stop_reasons").get<unsigned>(), 0x80U);
  EXPECT_EQ(status.at("player").get<std::uint32_t>(), 4294967295U);
  EXPECT_FALSE(status.at("paused").get<bool>());
  EXPECT_TRUE(status.at("stopped").get<bool>());
  EXPECT_DOUBLE_EQ(status.at("command").at("vx").get<double>(), 0.123);
  EXPECT_DOUBLE_EQ(status.at("command").at("vy").get<double>(), -0.5);
  EXPECT_DOUBLE_EQ(status.at("command").at("omega").get<double>(), 0.333);
}

std::string ask(const std::string& path, const std::string& request) {
  const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path.c_str());
  if (connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return "<connect failed>";
  }
  EXPECT_EQ(send(fd, request.data(), request.size(), 0), static_cast<ssize_t>(request.size()));
  std::string reply;
  char buf[512];
  ssize_t n = 0;
  while ((n = read(fd, buf, sizeof buf)) > 0) {
    reply.append(buf, static_cast<std::size_t>(n));
  }
  close(fd);
  return reply;
}

class ControlServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/robogame-ctl-XXXXXX";
    dir_ = mkdtemp(tmpl);
    path_ = dir_ + "/control.sock";
  }
  void TearDown() override { rmdir(dir_.c_str()); }
  std::string dir_;
  std::string path_;
};

TEST_F(ControlServerTest, ServesRequestsWithTheConfiguredMode) {
  OperatorState state;
  ControlServer server(state);
  std::string error;
  ASSERT_EQ(server.start({path_, "", 0660}, error), ControlStart::kListening) << error;
  struct stat st {};
  ASSERT_EQ(stat(path_.c_str(), &st), 0);
  EXPECT_TRUE(S_ISSOCK(st.st_mode));
  EXPECT_EQ(st.st_mode & 0777, 0660U);
  EXPECT_EQ(ask(path_, "player 5\n"), "ok\n");
  EXPECT_EQ(state.player_id.load(), 5U);
  EXPECT_EQ(ask(path_, std::string(300, 'x') + "\n"), "error: request longer than 128 bytes\n");
  EXPECT_EQ(ask(path_, "stop\n"), "ok\n");
  EXPECT_TRUE(state.stopped.load());
  server.stop();
  EXPECT_NE(access(path_.c_str(), F_OK), 0);  // socket file removed
}

TEST_F(ControlServerTest, UnknownGroupIsAClearError) {
  OperatorState state;
  ControlServer server(state);
  std::string error;
  EXPECT_EQ(server.start({path_, "no-such-group-robogame", 0660}, error), ControlStart::kFailed);
  EXPECT_NE(error.find("no group named 'no-such-group-robogame'"), std::string::npos) << error;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// [control] socket set to the database's name by mistake: the server used to unlink whatever was there,
// so the database went. A file that is not a socket is an error naming the path, and stays as it was.
TEST_F(ControlServerTest, ARegularFileAtThePathIsAnErrorAndIsNeverRemoved) {
  {
    std::ofstream f(path_);
    f << "the database";
  }
  OperatorState state;
  ControlServer server(state);
  std::string error;
  EXPECT_EQ(server.start({path_, "", 0660}, error), ControlStart::kFailed);
  EXPECT_NE(error.find(path_ + ": a regular file is there, not a socket"), std::string::npos) << error;
  server.stop();
  EXPECT_EQ(file_text(path_), "the database");
  unlink(path_.c_str());
}

// A socket file left by a killed run (nobody answers) is replaced.
TEST_F(ControlServerTest, AStaleSocketIsReplaced) {
  const int stale = socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path_.c_str());
  ASSERT_EQ(bind(stale, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  close(stale);  // the file stays, nobody listens
  OperatorState state;
  ControlServer server(state);
  std::string error;
  ASSERT_EQ(server.start({path_, "", 0660}, error), ControlStart::kListening) << error;
  EXPECT_EQ(ask(path_, "player 2\n"), "ok\n");
  server.stop();
  EXPECT_NE(access(path_.c_str(), F_OK), 0);
}

// A second service on the same configuration: the first one's socket answers, so the second is refused
// and the first keeps its socket, also after the second is gone.
TEST_F(ControlServerTest, ASocketThatAnswersIsAnotherInstanceAndIsLeftAlone) {
  OperatorState first_state;
  ControlServer first(first_state);
  std::string error;
  ASSERT_EQ(first.start({path_, "", 0660}, error), ControlStart::kListening) << error;
  {
    OperatorState second_state;
    ControlServer second(second_state);
    EXPECT_EQ(second.start({path_, "", 0660}, error), ControlStart::kInUse);
    EXPECT_NE(error.find("another robogame instance is answering on it"), std::string::npos) << error;
  }
  EXPECT_EQ(ask(path_, "player 9\n"), "ok\n");
  EXPECT_EQ(first_state.player_id.load(), 9U);
  first.stop();
  EXPECT_NE(access(path_.c_str(), F_OK), 0);
}

// At exit the server removes only the socket it bound itself: one that replaced it since stays.
TEST_F(ControlServerTest, StopLeavesAloneASocketThatIsNotItsOwn) {
  OperatorState state;
  ControlServer server(state);
  std::string error;
  ASSERT_EQ(server.start({path_, "", 0660}, error), ControlStart::kListening) << error;
  ASSERT_EQ(unlink(path_.c_str()), 0);
  const int other = socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path_.c_str());
  ASSERT_EQ(bind(other, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  server.stop();
  struct stat st {};
  EXPECT_EQ(lstat(path_.c_str(), &st), 0) << "the other process's socket was removed";
  close(other);
  unlink(path_.c_str());
}

int connect_to(const std::string& path) {
  const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path.c_str());
  if (connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

// Reads until the server closes or `limit` passes; returns what came.
std::string read_reply(int fd, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  std::string reply;
  char buf[512];
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
    pollfd pfd{fd, POLLIN, 0};
    if (left.count() <= 0 || poll(&pfd, 1, static_cast<int>(left.count())) <= 0) {
      return reply;
    }
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n <= 0) {
      return reply;
    }
    reply.append(buf, static_cast<std::size_t>(n));
  }
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Issue 19 case 6: a client sending a byte every 0.2 s used to restart the server's timeout with every
// byte and hold it for as long as it kept sending. The request's deadline is fixed when it is accepted.
TEST_F(ControlServerTest, ARequestHasOneDeadlineHoweverSlowlyItsBytesCome) {
  OperatorState state;
  ControlServer server(state);
  std::string error;
  ASSERT_EQ(server.start({path_, "", 0660}, error), ControlStart::kListening) << error;
  const int fd = connect_to(path_);
  ASSERT_GE(fd, 0);
  const auto start = std::chrono::steady_clock::now();
  std::string reply;
  while (reply.empty() && seconds_since(start) < 4.0) {
    [[maybe_unused]] const ssize_t sent = send(fd, "s", 1, MSG_NOSIGNAL);
    reply = read_reply(fd, std::chrono::milliseconds(200));
  }
  const double held_s = seconds_since(start);
  close(fd);
  EXPECT_EQ(reply, "error: no complete request line within 1000 ms\n");
  EXPECT_LT(held_s, 1.6) << "the slow client held the server for " << held_s << " s";
}

// Silent clients take a slot each but do not delay the others: a status is answered at once.
TEST_F(ControlServerTest, SilentClientsDoNotDelayAnother) {
  OperatorState state;
  ControlServer server(state);
  std::string error;
  ASSERT_EQ(server.start({path_, "", 0660}, error), ControlStart::kListening) << error;
  std::vector<int> silent;
  for (std::size_t i = 0; i + 1 < ControlServer::kMaxClients; ++i) {
    silent.push_back(connect_to(path_));
    ASSERT_GE(silent.back(), 0);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // all of them accepted
  const auto start = std::chrono::steady_clock::now();
  const std::string reply = ask(path_, "status\n");
  const double waited_s = seconds_since(start);
  EXPECT_EQ(reply.rfind("{\"ticks\":", 0), 0U) << reply;
  EXPECT_LT(waited_s, 0.8) << "status waited " << waited_s << " s behind silent clients";
  for (const int fd : silent) {
    close(fd);
  }
}

// A client that gave up (closed its connection) before its request was read does not have it run later,
// while a client still waiting in the backlog is served once a slot frees, within its own deadline.
TEST_F(ControlServerTest, ARequestWhoseClientHasGoneIsNotExecuted) {
  OperatorState state;
  ControlServer server(state);
  std::string error;
  ASSERT_EQ(server.start({path_, "", 0660}, error), ControlStart::kListening) << error;
  std::vector<int> silent;
  for (std::size_t i = 0; i < ControlServer::kMaxClients; ++i) {
    silent.push_back(connect_to(path_));
    ASSERT_GE(silent.back(), 0);
  }
  // Every slot taken (300 ms: generous for a loaded machine).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const int gave_up = connect_to(path_);
  ASSERT_GE(gave_up, 0);  // waits in the backlog
  ASSERT_EQ(send(gave_up, "pause\n", 6, MSG_NOSIGNAL), 6);
  close(gave_up);
  const int waiting = connect_to(path_);
  ASSERT_GE(waiting, 0);
  ASSERT_EQ(send(waiting, "player 9\n", 9, MSG_NOSIGNAL), 9);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(read_reply(waiting, std::chrono::milliseconds(3000)), "ok\n");
  EXPECT_LT(seconds_since(start), 1.6);
  close(waiting);
  EXPECT_EQ(state.player_id.load(), 9U);
  EXPECT_FALSE(state.paused.load()) << "the abandoned pause was executed";
  EXPECT_EQ(server.requests_abandoned(), 1U);
  for (const int fd : silent) {
    close(fd);
  }
}

// A client that shuts down only its sending side (echo status | nc -U -N) still gets its reply.
TEST_F(ControlServerTest, AHalfClosedClientIsStillAnswered) {
  OperatorState state;
  ControlServer server(state);
  std::string error;
  ASSERT_EQ(server.start({path_, "", 0660}, error), ControlStart::kListening) << error;
  const int fd = connect_to(path_);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(send(fd, "pause", 5, MSG_NOSIGNAL), 5);
  ASSERT_EQ(shutdown(fd, SHUT_WR), 0);
  EXPECT_EQ(read_reply(fd, std::chrono::milliseconds(2000)), "ok\n");
  close(fd);
  EXPECT_TRUE(state.paused.load());
  EXPECT_EQ(server.requests_abandoned(), 0U);
}

TEST(ServiceLoopOperator, PauseAndStopGiveZeroVelocityOnTheSameTick) {
  BuiltinWorld world;
  OperatorState state;
  ServiceLoop loop({50.0, 60.0}, controller::ControllerParams{}, world, {nullptr, &state});
  const core::TimePoint t0 = core::time_from_ns(5'000'000'000);
  loop.tick(t0, t0, 0);
  EXPECT_EQ(loop.last_outputs().stop_reasons & controller::kStopHeld, 0U);
  state.paused = true;
  loop.tick(t0 + loop.period(), t0 + loop.period(), 0);
  EXPECT_NE(loop.last_outputs().stop_reasons & controller::kStopHeld, 0U);
  EXPECT_EQ(loop.last_outputs().command, core::Twist2{});
  EXPECT_TRUE(state.read().paused);
  EXPECT_EQ(state.read().ticks, 2U);
}

// The pause is the core's hold: the robot roaming at speed stops on the tick it is paused and on every
// tick after, with the hold as the only stop reason and the face paused, and on resume the command rises
// from the zero that was sent, within the acceleration limit, never straight back to the speed it had.
// The same for stop. (What the hold does to the game: test/unit/game and test/unit/controller.)
TEST(ServiceLoopOperator, PauseAndStopHoldTheRobotAndResumeRampsUpFromZero) {
  const controller::ControllerParams params;
  BuiltinWorld world;
  OperatorState state;
  ServiceLoop loop({50.0, 60.0}, params, world, {nullptr, &state});
  const double dt = 0.02;
  // From the real clock on, as the loop measures its work with it: the synthetic ticks then run ahead of
  // it and none counts as an overrun.
  core::TimePoint now = hal::monotonic_now();
  auto tick = [&] {
    loop.tick(now, now, 0);
    now += loop.period();
  };
  for (std::atomic<bool>* request : {&state.paused, &state.stopped}) {
    for (int i = 0; i < 150; ++i) {  // 3 s of roaming: up to speed
      tick();
    }
    const core::Twist2 moving = loop.last_outputs().command;
    ASSERT_GT(std::hypot(moving.vx, moving.vy), 0.1);
    const std::uint64_t transitions = loop.last_outputs().telemetry.transitions;
    *request = true;
    for (int i = 0; i < 100; ++i) {  // held for 2 s
      tick();
      EXPECT_EQ(loop.last_outputs().command, core::Twist2{});
      EXPECT_EQ(loop.last_outputs().stop_reasons, controller::kStopHeld);
      EXPECT_EQ(loop.last_outputs().face.situation, face::Situation::kPaused);
    }
    EXPECT_EQ(loop.last_outputs().telemetry.transitions, transitions);
    EXPECT_EQ(state.read().stop_reasons, controller::kStopHeld);
    *request = false;
    core::Twist2 previous;
    for (int i = 0; i < 10; ++i) {
      tick();
      const core::Twist2 c = loop.last_outputs().command;
      EXPECT_EQ(loop.last_outputs().stop_reasons, controller::kStopNone);
      EXPECT_LE(std::hypot(c.vx - previous.vx, c.vy - previous.vy),
                params.limits.max_linear_accel * dt + 1e-9);
      EXPECT_LE(std::abs(c.omega - previous.omega), params.limits.max_angular_accel * dt + 1e-9);
      previous = c;
    }
    EXPECT_GT(std::hypot(previous.vx, previous.vy), 0.0);  // moving again
  }
}

// Sees the player id that the loop hands to the core.
class PlayerProbe final : public Devices {
 public:
  void read(core::TimePoint now, controller::Inputs& in) override {
    world.read(now, in);
    last_player = in.player_id;
  }
  void write(core::TimePoint now, const controller::Outputs& out) override { world.write(now, out); }
  BuiltinWorld world;
  cbr::PlayerId last_player = 99;
};

TEST(ServiceLoopOperator, PlayerIdReachesTheCoreInputs) {
  PlayerProbe devices;
  OperatorState state;
  ServiceLoop loop({50.0, 60.0}, controller::ControllerParams{}, devices, {nullptr, &state});
  const core::TimePoint t0 = core::time_from_ns(5'000'000'000);
  loop.tick(t0, t0, 0);
  state.player_id = 12;
  loop.tick(t0 + loop.period(), t0 + loop.period(), 0);
  loop.tick(t0 + loop.period() * 2, t0 + loop.period() * 2, 0);
  EXPECT_EQ(devices.last_player, 12U);
  EXPECT_EQ(state.read().player_id, 12U);
}

}  // namespace
}  // namespace robogame::app
