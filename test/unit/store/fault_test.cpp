// Injected file-system faults (EIO, ENOSPC on write, fsync and rename; power cuts): the game goes on, the
// error is reported, nothing acknowledged is lost.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "hal/store/io_vfs.hpp"
#include "hal/store/store.hpp"
#include "test/support/fault_vfs.hpp"
#include "test/unit/store/store_fixture.hpp"
#include "test/unit/store/verify.hpp"

namespace robogame::store {
namespace {

using testing::FaultPlan;
using testing::FaultSpec;
using testing::FaultVfs;
using testing::GameShape;
using testing::TempDir;

// Collects acknowledgements from the writer thread.
struct Acks {
  std::mutex mutex;
  std::set<GameId> ids;
  std::set<GameId> snapshot() {
    std::lock_guard lock(mutex);
    return ids;
  }
};

StoreParams fault_params(const std::string& path, Acks& acks) {
  StoreParams p;
  p.database.path = path;
  p.database.vfs = FaultVfs::instance().name();
  p.retry_backoff = std::chrono::milliseconds(1);
  p.on_game_durable = [&acks](GameId id) {
    std::lock_guard lock(acks.mutex);
    acks.ids.insert(id);
  };
  return p;
}

GameShape small_game() {
  GameShape shape;
  shape.path_samples = 120;
  shape.evaluation_periods = 2;
  return shape;
}

enum class Op { kWrite, kSync };
struct FaultCase {
  Op op;
  int error;
  const char* name;
};

// Both tests: a store on the fault VFS in a fresh directory, acknowledgements collected in `acks_`.
class InjectedFault : public ::testing::TestWithParam<FaultCase> {
 protected:
  void SetUp() override {
    FaultVfs::instance().clear_faults();
    auto status = Status::ok();
    OpenReport report;
    store_ = Store::open(fault_params(path(), acks_), status, report);
    ASSERT_TRUE(status.is_ok()) << status.message;
    store_->start();
  }
  void TearDown() override {
    store_.reset();
    FaultVfs::instance().clear_faults();
  }
  std::string path() const { return dir_.file("game.db"); }
  // Plays `games` small games and waits until the writer has handled them all.
  void play(int games) {
    for (int i = 0; i < games; ++i) {
      testing::play_game(*store_, 1, small_game());
    }
    ASSERT_TRUE(store_->wait_idle(std::chrono::seconds(30)));
  }

  TempDir dir_;
  Acks acks_;
  std::unique_ptr<Store> store_;
};

FaultPlan plan_for(const FaultCase& c, std::uint64_t after, std::uint64_t count) {
  FaultPlan plan;
  FaultSpec spec{after, count, c.error};
  (c.op == Op::kWrite ? plan.write : plan.sync) = spec;
  return plan;
}

// A single failed operation: the transaction is retried on a reopened connection and commits.
TEST_P(InjectedFault, OneFailureIsRetriedAndReportedAndLosesNothing) {
  play(3);
  const std::uint64_t injected_before = FaultVfs::instance().faults_injected();
  FaultVfs::instance().set_plan(plan_for(GetParam(), 3, 1));
  play(3);
  const StoreCounters c = store_->counters();
  EXPECT_EQ(FaultVfs::instance().faults_injected() - injected_before, 1U);
  EXPECT_EQ(c.commit_failures, 1U);
  EXPECT_EQ(c.events_lost, 0U);
  EXPECT_EQ(c.games_durable, 6U);
  const std::string error = store_->last_error();
  EXPECT_NE(error.find(GetParam().error == ENOSPC && GetParam().op == Op::kWrite ? "full" : "I/O"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("errno " + std::to_string(GetParam().error)), std::string::npos) << error;
  store_.reset();
  FaultVfs::instance().clear_faults();
  EXPECT_EQ(testing::expect_acknowledged_present(path(), acks_.snapshot()), 6U);
}

// A lasting fault: events are given up (counted, reported), the producer is never blocked, and once the
// fault clears the store commits again. What was acknowledged before stays.
TEST_P(InjectedFault, LastingFailureLosesOnlyUnacknowledgedEventsAndRecovers) {
  play(2);
  const std::set<GameId> before = acks_.snapshot();
  ASSERT_EQ(before.size(), 2U);
  FaultVfs::instance().set_plan(plan_for(GetParam(), 0, 1'000'000));
  play(2);
  EXPECT_EQ(acks_.snapshot(), before);  // nothing acknowledged while the disk refuses
  EXPECT_GT(store_->counters().events_lost, 0U);
  EXPECT_FALSE(store_->last_error().empty());
  FaultVfs::instance().clear_faults();
  play(2);
  EXPECT_EQ(acks_.snapshot().size(), 4U);
  store_.reset();
  testing::expect_acknowledged_present(path(), acks_.snapshot());
}

INSTANTIATE_TEST_SUITE_P(
    WriteAndSync, InjectedFault,
    ::testing::Values(FaultCase{Op::kWrite, EIO, "WriteEio"}, FaultCase{Op::kWrite, ENOSPC, "WriteEnospc"},
                      FaultCase{Op::kSync, EIO, "SyncEio"}, FaultCase{Op::kSync, ENOSPC, "SyncEnospc"}),
    [](const ::testing::TestParamInfo<FaultCase>& param_info) { return param_info.param.name; });

// Power cut after N writes, for many N: everything not synced is dropped. After "power comes back", the file
// opens without repair and holds every acknowledged game.
TEST(PowerCut, EveryAcknowledgedGameSurvivesACutAfterAnyNumberOfWrites) {
  std::size_t cuts = 0;
  std::size_t acked_total = 0;
  for (std::uint64_t n = 1; n < 450; n += 11) {
    TempDir dir;
    Acks acks;
    FaultPlan plan;
    plan.power_cut_after_writes = n;
    FaultVfs::instance().set_plan(plan);
    {
      auto status = Status::ok();
      OpenReport report;
      auto store = Store::open(fault_params(dir.file("game.db"), acks), status, report);
      store->start();
      for (int i = 0; i < 20 && !FaultVfs::instance().power_was_cut(); ++i) {  // until the cut, mostly
        testing::play_game(*store, 2, small_game());
        store->wait_idle(std::chrono::seconds(30));
      }
      store->wait_idle(std::chrono::seconds(30));
    }
    cuts += FaultVfs::instance().power_was_cut() ? 1 : 0;
    FaultVfs::instance().clear_faults();
    const std::set<GameId> acked = acks.snapshot();
    acked_total += acked.size();
    SCOPED_TRACE("power cut after " + std::to_string(n) + " writes");
    testing::expect_acknowledged_present(dir.file("game.db"), acked);
  }
  EXPECT_GT(cuts, 30U);         // the cut really happened in most of the 41 runs
  EXPECT_GT(acked_total, 50U);  // and games were acknowledged before it
}

// rename(2) faults on the move-aside path: the store says why and runs without persistence (no crash, no
// silent loss: nothing is acknowledged); with a working rename the next start moves the file aside.
int g_rename_errno = 0;
int faulty_rename(const char* from, const char* to) {
  if (g_rename_errno != 0) {
    errno = g_rename_errno;
    return -1;
  }
  return ::rename(from, to);
}

class RenameFault : public ::testing::TestWithParam<int> {};

TEST_P(RenameFault, CorruptFileThatCannotBeMovedAsideDisablesPersistenceWithAReason) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  {
    std::ofstream garbage(path, std::ios::binary);
    for (int i = 0; i < 4096; ++i) {
      garbage.put(static_cast<char>((i * 37) & 0xFF));
    }
  }
  StoreParams p;
  p.database.path = path;
  p.database.rename = faulty_rename;
  g_rename_errno = GetParam();
  Status status;
  OpenReport report;
  {
    auto store = Store::open(p, status, report);
    EXPECT_EQ(status.code, StatusCode::kIoError);
    EXPECT_NE(status.message.find("cannot move"), std::string::npos) << status.message;
    EXPECT_NE(status.message.find(std::strerror(GetParam())), std::string::npos) << status.message;
    EXPECT_TRUE(store->counters().disabled);
    store->start();
    const GameId id = store->reserve_game_id();
    EXPECT_EQ(store->submit_game_end(StoredGame{id, 1, 0, 0, 0, GameResult::kPositive, 1, 0.5F, 0.5F}),
              SubmitResult::kDisabled);
    EXPECT_EQ(store->counters().games_durable, 0U);
  }
  EXPECT_TRUE(std::filesystem::exists(path));  // left for a person to look at
  g_rename_errno = 0;
  auto store = Store::open(p, status, report);
  ASSERT_TRUE(status.is_ok()) << status.message;
  EXPECT_TRUE(report.moved_aside);
  EXPECT_TRUE(std::filesystem::exists(report.moved_to));
  store->start();
  testing::play_game(*store, 1, small_game());
  ASSERT_TRUE(store->wait_idle(std::chrono::seconds(30)));
  EXPECT_EQ(store->counters().games_durable, 1U);
}

INSTANTIATE_TEST_SUITE_P(Errors, RenameFault, ::testing::Values(EIO, ENOSPC));

// Names in `dir` that contain ".corrupt-": the files a start moved aside.
std::vector<std::string> moved_aside_files(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().filename().string().find(".corrupt-") != std::string::npos) {
      out.push_back(entry.path().string());
    }
  }
  return out;
}

// A file with one finished game and one game whose end never came (state running), closed cleanly.
// Returns the running game's id; `cases` gets the number of cases the file holds.
GameId make_file_with_a_running_game(const std::string& path, std::size_t& cases) {
  StoreParams p;
  p.database.path = path;
  Status status;
  OpenReport report;
  auto store = Store::open(p, status, report);
  EXPECT_TRUE(status.is_ok()) << status.message;
  store->start();
  testing::play_game(*store, 1, small_game());
  const GameId running = store->reserve_game_id();
  StoredGame game;
  game.id = running;
  game.player = 1;
  game.psi_start = 0.5F;
  EXPECT_EQ(store->submit_game_start(game), SubmitResult::kQueued);
  const std::vector<CaseUpdate> updates = {testing::make_case(1, 900, running, 0)};
  EXPECT_EQ(store->submit_evaluation(running, PsiSample{0, 60'000, 0.6F}, updates), SubmitResult::kQueued);
  EXPECT_TRUE(store->wait_idle(std::chrono::seconds(30)));
  store.reset();
  std::unique_ptr<Database> db;
  EXPECT_TRUE(Database::open_read_only(path, db).is_ok());
  cases = 0;
  EXPECT_TRUE(db->for_each_case([&](const CaseUpdate&) { ++cases; }).is_ok());
  return running;
}

// Issue 19, case 2: a start on a full disk used to move the sound file aside (the failed write marking the
// interrupted game abandoned was taken for damage), and the next start began from nothing.
TEST(StartUp, AFullDiskAtStartKeepsTheFileAndItsCasesAndMarksTheGameLater) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  std::size_t cases = 0;
  const GameId running = make_file_with_a_running_game(path, cases);
  ASSERT_GT(cases, 1U);

  Acks acks;
  FaultPlan full;
  full.write = {0, 1'000'000, ENOSPC};
  FaultVfs::instance().set_plan(full);
  Status status;
  OpenReport report;
  auto store = Store::open(fault_params(path, acks), status, report);
  ASSERT_TRUE(status.is_ok()) << status.message;
  EXPECT_FALSE(report.moved_aside) << report.problem;
  EXPECT_TRUE(moved_aside_files(dir.path()).empty());
  EXPECT_EQ(report.games_to_mark_abandoned, std::vector<GameId>{running});
  EXPECT_FALSE(store->counters().disabled);
  std::vector<cbr::Case> arena(cases + 10);
  std::size_t count = 0;
  std::size_t total = 0;
  ASSERT_TRUE(store->load_cases(0, arena, count, total).is_ok());
  EXPECT_EQ(count, cases);  // the case base survives the start
  EXPECT_EQ(store->reserve_game_id(), running + 1);

  // Space again: the next game is stored, and with it the interrupted one is marked abandoned.
  FaultVfs::instance().clear_faults();
  store->start();
  const GameId next = testing::play_game(*store, 1, small_game());
  ASSERT_TRUE(store->wait_idle(std::chrono::seconds(30)));
  EXPECT_EQ(acks.snapshot(), std::set<GameId>{next});
  store.reset();
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::open_read_only(path, db).is_ok());
  std::map<GameId, GameResult> results;
  ASSERT_TRUE(db->for_each_game(0, [&](const StoredGame& g) { results[g.id] = g.result; }).is_ok());
  EXPECT_EQ(results.size(), 3U);
  EXPECT_EQ(results[running], GameResult::kAbandoned);
  EXPECT_NE(results[next], GameResult::kRunning);
}

// Issue 19, case 3: a database the service's user cannot write (root's, mode 0644) was opened read-only by
// SQLite without a word; start-up looked fine and every game was then lost. Now open() refuses it, naming
// the cause, and leaves the file alone. As root (CI) file modes do not apply to the test process, so the
// open runs in a child that has given up root for the unprivileged uid 65534; otherwise the file is made
// 0444 for the test's own user.
// A path that names a directory, a FIFO or a device: a device has no size and passed for an empty file, so
// SQLite wrote a new database (and PATH-journal, PATH.lock beside it) into whatever was there.
TEST(StartUp, APathThatIsNotARegularFileIsRefusedAndNothingIsCreatedBesideIt) {
  TempDir dir;
  const std::string fifo = dir.file("game.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  const std::string folder = dir.file("game.dir");
  ASSERT_TRUE(std::filesystem::create_directory(folder));
  const std::string link = dir.file("link.db");
  std::filesystem::create_symlink(fifo, link);
  for (const auto& [path, kind] : {std::pair{fifo, "a FIFO"}, {folder, "a directory"}, {link, "a FIFO"}}) {
    SCOPED_TRACE(path);
    DatabaseParams params;
    params.path = path;
    std::unique_ptr<Database> db;
    OpenReport report;
    const Status s = Database::open(params, db, report);
    EXPECT_EQ(s.code, StatusCode::kInvalid) << s.message;
    EXPECT_NE(s.message.find(std::string(kind) + ", not a regular file"), std::string::npos) << s.message;
    EXPECT_EQ(db, nullptr);
    EXPECT_FALSE(report.moved_aside);
    EXPECT_FALSE(report.was_empty_file);
    std::unique_ptr<Database> reader;
    EXPECT_EQ(Database::open_read_only(path, reader).code, StatusCode::kInvalid);
    EXPECT_EQ(Database::open_copy(path, reader).code, StatusCode::kInvalid);
    for (const char* companion : {".lock", "-journal", "-wal"}) {
      EXPECT_FALSE(std::filesystem::exists(path + companion)) << companion;
    }
  }
  // The store disables persistence with the reason.
  StoreParams params;
  params.database.path = fifo;
  Status status;
  OpenReport report;
  auto store = Store::open(params, status, report);
  EXPECT_EQ(status.code, StatusCode::kInvalid);
  EXPECT_NE(status.message.find("not a regular file"), std::string::npos) << status.message;
}

TEST(StartUp, ADatabaseThisProcessCannotWriteIsRefusedAtOpenAndLeftInPlace) {
  TempDir dir;
  const std::string path = dir.file("game.db");
  std::size_t cases = 0;
  make_file_with_a_running_game(path, cases);
  const auto size_before = std::filesystem::file_size(path);
  const bool root = ::geteuid() == 0;
  if (root) {
    ASSERT_EQ(::chown(dir.path().c_str(), 65534, 65534), 0) << std::strerror(errno);  // the service's dir
    ASSERT_EQ(::chmod(dir.path().c_str(), 0755), 0);
    ASSERT_EQ(::chown((path + ".lock").c_str(), 65534, 65534), 0);  // the service's, as it left it
    ASSERT_EQ(::chmod(path.c_str(), 0644), 0);                      // root's file
  } else {
    ASSERT_EQ(::chmod(path.c_str(), 0444), 0);
  }
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(pipe_fds[0]);
    if (root && (::setgid(65534) != 0 || ::setuid(65534) != 0)) {
      ::_exit(3);
    }
    DatabaseParams params;
    params.path = path;
    std::unique_ptr<Database> db;
    OpenReport report;
    const Status s = Database::open(params, db, report);
    const std::string text = std::string(status_code_name(s.code)) + "|" +
                             (report.moved_aside ? "moved" : "kept") + "|" + s.message;
    const ssize_t written = ::write(pipe_fds[1], text.data(), text.size());
    ::_exit(written == static_cast<ssize_t>(text.size()) ? 0 : 4);
  }
  ::close(pipe_fds[1]);
  std::string text;
  char buffer[512];
  for (ssize_t n = 0; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;) {
    text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(pipe_fds[0]);
  int wait_status = 0;
  ASSERT_EQ(::waitpid(child, &wait_status, 0), child);
  ASSERT_TRUE(WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0) << wait_status;
  EXPECT_EQ(text.substr(0, text.find('|', text.find('|') + 1)), "io-error|kept") << text;
  EXPECT_NE(text.find("is read-only for this process"), std::string::npos) << text;
  EXPECT_TRUE(moved_aside_files(dir.path()).empty());
  EXPECT_EQ(std::filesystem::file_size(path), size_before);
  ::chmod(path.c_str(), 0644);
}

}  // namespace
}  // namespace robogame::store
