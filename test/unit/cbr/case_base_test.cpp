#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "firmware/cbr/case_base.hpp"
#include "firmware/core/angles.hpp"
#include "test/support/alloc_counter.hpp"

namespace robogame::cbr {
namespace {

const core::TimePoint kT0 = core::time_from_ns(1'000'000'000);

Observation obs(float x, float y, float h, PlayerId p = 1) {
  return Observation{p, x, y, h};
}

// The nearest case of the observation's player within the retrieval ellipse, by a scan of every case: the
// answer the index must give. Returns nullptr when no case is near enough.
const Case* nearest_by_scan(const CaseBase& base, const Observation& o) {
  const double rp = base.params().position_radius_m;
  const double rh = base.params().heading_radius_rad;
  double best = 1.0;
  const Case* expect = nullptr;
  for (const Case& c : base.cases()) {
    if (c.player != o.player) {
      continue;
    }
    const double dx = c.x - o.x;
    const double dy = c.y - o.y;
    const double dh = core::angle_difference(o.heading, c.heading);
    const double d2 = (dx * dx + dy * dy) / (rp * rp) + dh * dh / (rh * rh);
    if (d2 <= best && (expect == nullptr || d2 < best)) {
      best = d2;
      expect = &c;
    }
  }
  return expect;
}

TEST(UpdateRule, MatchesTheFormula) {
  EXPECT_FLOAT_EQ(updated_psi(0.5F, Outcome::kPositive, 40), 0.7F);
  EXPECT_FLOAT_EQ(updated_psi(0.5F, Outcome::kNegative, 40), 0.3F);
  EXPECT_FLOAT_EQ(updated_psi(0.2F, Outcome::kPositive, 20), static_cast<float>(0.2 + 0.2 * 0.8));
  EXPECT_EQ(updated_psi(0.37F, Outcome::kPositive, 0), 0.37F);
  EXPECT_EQ(updated_psi(0.37F, Outcome::kNegative, 0), 0.37F);
  EXPECT_EQ(updated_psi(0.37F, Outcome::kPositive, 100), 1.0F);
  EXPECT_EQ(updated_psi(0.37F, Outcome::kNegative, 100), 0.0F);
  // Out-of-range learning rates are clamped, out-of-range PSI is clamped into [0, 1].
  EXPECT_EQ(updated_psi(0.37F, Outcome::kNegative, 250), 0.0F);
  EXPECT_EQ(updated_psi(0.37F, Outcome::kNegative, -5), 0.37F);
  EXPECT_EQ(updated_psi(1.5F, Outcome::kPositive, 40), 1.0F);
}

TEST(CaseBase, CreatesACaseOnlyWhenNoneIsNear) {
  auto base = std::make_unique<CaseBaseStorage<64>>();
  const Match a = base->observe(obs(1.0F, 0.0F, 0.0F), 0.5F, kT0);
  ASSERT_TRUE(a.ok);
  EXPECT_TRUE(a.created);
  EXPECT_EQ(base->size(), 1U);
  // 0.2 m and 10 degrees away: d^2 = 0.25 + 0.11 < 1, same case.
  const Match b = base->observe(obs(1.2F, 0.0F, static_cast<float>(core::deg_to_rad(10))), 0.9F, kT0);
  EXPECT_FALSE(b.created);
  EXPECT_EQ(b.id, a.id);
  EXPECT_EQ(b.psi, 0.5F);
  // 0.45 m away: beyond the 0.4 m radius.
  const Match c = base->observe(obs(1.45F, 0.0F, 0.0F), 0.9F, kT0);
  EXPECT_TRUE(c.created);
  EXPECT_NE(c.id, a.id);
  EXPECT_EQ(c.psi, 0.9F);
  // Same place, heading 40 degrees off: beyond the 30 degree radius.
  const Match d = base->observe(obs(1.0F, 0.0F, static_cast<float>(core::deg_to_rad(40))), 0.5F, kT0);
  EXPECT_TRUE(d.created);
  EXPECT_EQ(base->size(), 3U);
}

TEST(CaseBase, HeadingDifferenceWrapsAroundPi) {
  auto base = std::make_unique<CaseBaseStorage<64>>();
  const Match a = base->observe(obs(0.5F, 0.5F, 3.10F), 0.5F, kT0);
  const Match b = base->observe(obs(0.5F, 0.5F, -3.10F), 0.5F, kT0);
  EXPECT_FALSE(b.created);
  EXPECT_EQ(a.id, b.id);
}

TEST(CaseBase, KeepsCasesPerPlayer) {
  auto base = std::make_unique<CaseBaseStorage<64>>();
  const Match a = base->observe(obs(1.0F, 0.0F, 0.0F, 7), 0.2F, kT0);
  const Match b = base->observe(obs(1.0F, 0.0F, 0.0F, 8), 0.8F, kT0);
  EXPECT_TRUE(b.created);
  EXPECT_NE(a.id, b.id);
  EXPECT_EQ(base->nearest(obs(1.0F, 0.0F, 0.0F, 7))->psi, 0.2F);
  EXPECT_EQ(base->nearest(obs(1.0F, 0.0F, 0.0F, 8))->psi, 0.8F);
  EXPECT_EQ(base->nearest(obs(1.0F, 0.0F, 0.0F, 9)), nullptr);
}

TEST(CaseBase, RejectsNonFiniteObservations) {
  auto base = std::make_unique<CaseBaseStorage<64>>();
  const Match m = base->observe(obs(NAN, 0.0F, 0.0F), 0.5F, kT0);
  EXPECT_FALSE(m.ok);
  EXPECT_EQ(base->size(), 0U);
  EXPECT_EQ(base->counters().rejected_inputs, 1U);
  EXPECT_EQ(base->nearest(obs(0.0F, INFINITY, 0.0F)), nullptr);
}

// The index must find exactly what a linear scan finds.
TEST(CaseBase, IndexAgreesWithBruteForce) {
  auto base = std::make_unique<CaseBaseStorage<20000>>();
  std::mt19937 rng(12345);
  std::uniform_real_distribution<float> pos(-4.0F, 4.0F);
  std::uniform_real_distribution<float> ang(-3.3F, 3.3F);
  std::uniform_int_distribution<int> player(0, 3);
  for (CaseId id = 1; id <= 15000; ++id) {
    Case c;
    c.id = id;
    c.player = static_cast<PlayerId>(player(rng));
    c.x = pos(rng);
    c.y = pos(rng);
    c.heading = static_cast<float>(core::wrap_angle(ang(rng)));
    c.psi = 0.5F;
    ASSERT_EQ(base->load(c), LoadStatus::kOk);
  }
  int found = 0;
  for (int q = 0; q < 3000; ++q) {
    const Observation o = obs(pos(rng), pos(rng), ang(rng), static_cast<PlayerId>(player(rng)));
    const Case* expect = nearest_by_scan(*base, o);
    const Case* got = base->nearest(o);
    ASSERT_EQ(got, expect) << "query " << q;
    found += got != nullptr ? 1 : 0;
  }
  EXPECT_GT(found, 300);  // the query set really exercises matches, not only misses
}

// The index under churn: a small full base keeps evicting (backward-shift deletion in the index) while
// cases are created in a few crowded places; after every step the index answers as a brute-force scan.
TEST(CaseBase, IndexStaysExactThroughEvictionsAndCrowdedBlocks) {
  CbrParams params;
  params.eviction_sample = 5;
  auto base = std::make_unique<CaseBaseStorage<300>>(params);
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> jitter(-0.9F, 0.9F);
  std::uniform_real_distribution<float> ang(-3.2F, 3.2F);
  std::uniform_int_distribution<int> spot(0, 3);
  std::uniform_int_distribution<int> player(1, 3);
  const std::array<std::array<float, 2>, 4> spots = {
      {{0.0F, 0.0F}, {0.79F, 0.81F}, {-2.0F, 1.6F}, {5.0F, -5.0F}}};
  int matched = 0;
  for (int step = 0; step < 6000; ++step) {
    if (step % 40 == 0) {
      base->begin_period();  // nothing is in use any more: every slot may be evicted again
    }
    const auto& centre = spots[static_cast<std::size_t>(spot(rng))];
    const Observation o =
        obs(centre[0] + jitter(rng), centre[1] + jitter(rng), ang(rng), static_cast<PlayerId>(player(rng)));
    const Case* expect = nearest_by_scan(*base, o);
    ASSERT_EQ(base->nearest(o), expect) << "step " << step;
    const Match m = base->observe(o, 0.5F, kT0);
    if (!m.ok) {
      ASSERT_TRUE(base->full());  // every sampled slot was in use this period: refused, nothing changed
      continue;
    }
    ASSERT_EQ(m.created, expect == nullptr) << "step " << step;
    matched += m.created ? 0 : 1;
    // Every stored case is found again at its own key.
    if (step % 500 == 0) {
      for (const Case& c : base->cases()) {
        const Case* self = base->nearest(obs(c.x, c.y, c.heading, c.player));
        ASSERT_NE(self, nullptr);
        EXPECT_EQ(self->id, c.id);
      }
    }
  }
  EXPECT_GT(base->counters().evicted, 1000U);  // the deletion path really ran
  EXPECT_GT(matched, 1000);
}

// Many loaded cases in one block (the store may hold any layout) make long runs in the index; retrieval
// stays exact and other blocks are unaffected.
TEST(CaseBase, ManyCasesInOneBlockStayExact) {
  auto base = std::make_unique<CaseBaseStorage<2000>>();
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> tiny(0.0F, 0.05F);
  std::uniform_real_distribution<float> ang(-3.1F, 3.1F);
  for (CaseId id = 1; id <= 1500; ++id) {
    Case c;
    c.id = id;
    c.player = 1;
    c.x = 0.1F + tiny(rng);
    c.y = 0.1F + tiny(rng);
    c.heading = ang(rng);
    c.psi = static_cast<float>(id % 100) / 100.0F;
    ASSERT_EQ(base->load(c), LoadStatus::kOk);
  }
  Case far;
  far.id = 5000;
  far.player = 1;
  far.x = 3.0F;
  far.y = 3.0F;
  ASSERT_EQ(base->load(far), LoadStatus::kOk);
  for (int q = 0; q < 200; ++q) {
    const Observation o = obs(0.1F + tiny(rng), 0.1F + tiny(rng), ang(rng));
    const Case* got = base->nearest(o);
    ASSERT_NE(got, nullptr);
    // No loaded case is nearer than the one returned.
    const double rp2 = base->params().position_radius_m * base->params().position_radius_m;
    const double rh2 = base->params().heading_radius_rad * base->params().heading_radius_rad;
    auto d2 = [&](const Case& c) {
      const double dx = c.x - o.x;
      const double dy = c.y - o.y;
      const double dh = core::angle_difference(o.heading, c.heading);
      return (dx * dx + dy * dy) / rp2 + dh * dh / rh2;
    };
    for (const Case& c : base->cases()) {
      ASSERT_GE(d2(c), d2(*got));
    }
  }
  EXPECT_EQ(base->nearest(obs(3.1F, 3.0F, 0.0F))->id, 5000U);
}

TEST(CaseBase, PeriodShiftMovesOnlyVisitedCasesAndClamps) {
  auto base = std::make_unique<CaseBaseStorage<64>>();
  const std::array<float, 3> psis = {0.05F, 0.5F, 0.97F};
  for (CaseId i = 0; i < 3; ++i) {
    Case c;
    c.id = i + 1;
    c.player = 1;
    c.x = static_cast<float>(2 * i);
    c.psi = psis[i];
    ASSERT_EQ(base->load(c), LoadStatus::kOk);
  }
  base->begin_period();
  ASSERT_TRUE(base->observe(obs(0.0F, 0.0F, 0.0F), 0.5F, kT0).ok);
  ASSERT_TRUE(base->observe(obs(4.0F, 0.0F, 0.0F), 0.5F, kT0).ok);
  EXPECT_EQ(base->end_period_shift(0.06F, kT0 + core::from_seconds(1.0)), 2U);
  EXPECT_FLOAT_EQ(base->cases()[0].psi, 0.11F);
  EXPECT_EQ(base->cases()[1].psi, 0.5F);  // not visited
  EXPECT_EQ(base->cases()[2].psi, 1.0F);  // clamped
  EXPECT_EQ(base->cases()[0].visits, 1U);
  EXPECT_EQ(base->cases()[0].updated_ns, core::to_ns(kT0 + core::from_seconds(1.0)));
  EXPECT_NEAR(base->mean_psi(), (0.11 + 0.5 + 1.0) / 3.0, 1e-6);
  base->begin_period();
  ASSERT_TRUE(base->observe(obs(0.0F, 0.0F, 0.0F), 0.5F, kT0).ok);
  EXPECT_EQ(base->end_period_shift(-0.5F, kT0), 1U);
  EXPECT_EQ(base->cases()[0].psi, 0.0F);  // clamped at 0
}

TEST(CaseBase, PeriodResultMovesVisitedCasesExactlyByTheRule) {
  auto base = std::make_unique<CaseBaseStorage<64>>();
  // Three cases with different PSI, loaded; one more that is not visited.
  const std::array<float, 4> psis = {0.1F, 0.5F, 0.9F, 0.3F};
  for (CaseId i = 0; i < 4; ++i) {
    Case c;
    c.id = i + 1;
    c.player = 1;
    c.x = static_cast<float>(i);
    c.psi = psis[i];
    ASSERT_EQ(base->load(c), LoadStatus::kOk);
  }
  for (const Outcome outcome : {Outcome::kPositive, Outcome::kNegative}) {
    for (const int rate : {0, 20, 40, 100}) {
      std::array<float, 4> before{};
      for (std::size_t i = 0; i < 4; ++i) {
        before[i] = base->cases()[i].psi;
      }
      base->begin_period();
      for (int tick = 0; tick < 5; ++tick) {  // visiting a case several times counts once
        for (int i = 0; i < 3; ++i) {
          ASSERT_TRUE(base->observe(obs(static_cast<float>(i), 0.05F, 0.0F), 0.5F, kT0).ok);
        }
      }
      EXPECT_EQ(base->visited_count(), 3U);
      const core::TimePoint t = kT0 + core::from_seconds(rate);
      EXPECT_EQ(base->end_period(outcome, rate, t), 3U);
      for (std::size_t i = 0; i < 3; ++i) {
        const double target = outcome == Outcome::kPositive ? 1.0 : 0.0;
        const double expected = before[i] + rate / 100.0 * (target - before[i]);
        EXPECT_FLOAT_EQ(base->cases()[i].psi, static_cast<float>(expected));
        EXPECT_EQ(base->cases()[i].updated_ns, core::to_ns(t));
      }
      EXPECT_EQ(base->cases()[3].psi, before[3]);  // not visited: untouched
      EXPECT_EQ(base->size(), 4U);
    }
  }
  EXPECT_EQ(base->cases()[0].visits, 8U);
  EXPECT_EQ(base->cases()[3].visits, 0U);
}

TEST(CaseBase, LearningRateZeroNeverChangesPsi) {
  auto base = std::make_unique<CaseBaseStorage<4096>>();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> pos(-3.0F, 3.0F);
  for (int period = 0; period < 200; ++period) {
    base->begin_period();
    for (int tick = 0; tick < 50; ++tick) {
      const Match m = base->observe(obs(pos(rng), pos(rng), pos(rng)), 0.5F, kT0);
      ASSERT_TRUE(m.ok);
      ASSERT_EQ(m.psi, 0.5F);
    }
    base->end_period((rng() & 1U) != 0U ? Outcome::kPositive : Outcome::kNegative, 0, kT0);
  }
  for (const Case& c : base->cases()) {
    ASSERT_EQ(c.psi, 0.5F);
  }
  EXPECT_DOUBLE_EQ(base->mean_psi(), 0.5);
}

TEST(CaseBase, DiscardedPeriodUpdatesNothing) {
  auto base = std::make_unique<CaseBaseStorage<64>>();
  base->begin_period();
  ASSERT_TRUE(base->observe(obs(1.0F, 0.0F, 0.0F), 0.5F, kT0).ok);
  EXPECT_EQ(base->discard_period(), 1U);
  EXPECT_EQ(base->end_period(Outcome::kPositive, 100, kT0), 0U);
  EXPECT_EQ(base->cases()[0].psi, 0.5F);
}

TEST(CaseBase, FullBaseEvictsTheLeastUsefulCaseNotInUse) {
  CbrParams params;
  params.eviction_sample = 8;
  auto base = std::make_unique<CaseBaseStorage<4>>(params);
  const std::array<std::uint32_t, 4> visits = {5, 1, 1, 9};
  const std::array<std::int64_t, 4> stamps = {10, 30, 20, 5};
  for (CaseId i = 0; i < 4; ++i) {
    Case c;
    c.id = i + 1;
    c.player = 1;
    c.x = static_cast<float>(i);
    c.visits = visits[i];
    c.updated_ns = stamps[i];
    ASSERT_EQ(base->load(c), LoadStatus::kOk);
  }
  EXPECT_EQ(base->load(Case{.id = 99}), LoadStatus::kFull);
  base->begin_period();
  // Fewest visits (1), then oldest (20 < 30): case 3 goes.
  const Match m = base->observe(obs(10.0F, 0.0F, 0.0F), 0.5F, kT0);
  ASSERT_TRUE(m.ok);
  EXPECT_TRUE(m.evicted);
  EXPECT_EQ(m.slot, 2U);
  EXPECT_EQ(m.id, 5U);
  EXPECT_EQ(base->nearest(obs(2.0F, 0.0F, 0.0F)), nullptr);
  EXPECT_EQ(base->nearest(obs(10.0F, 0.0F, 0.0F))->id, 5U);
  // The new case is in use this period, so the next victim is case 2 (1 visit).
  const Match m2 = base->observe(obs(20.0F, 0.0F, 0.0F), 0.5F, kT0);
  EXPECT_EQ(m2.slot, 1U);
  // Visit the two remaining old cases too: now every case is in use and nothing can be evicted.
  ASSERT_TRUE(base->observe(obs(0.0F, 0.0F, 0.0F), 0.5F, kT0).ok);
  ASSERT_TRUE(base->observe(obs(3.0F, 0.0F, 0.0F), 0.5F, kT0).ok);
  const Match refused = base->observe(obs(30.0F, 0.0F, 0.0F), 0.5F, kT0);
  EXPECT_FALSE(refused.ok);
  EXPECT_EQ(base->counters().refused_full, 1U);
  EXPECT_EQ(base->size(), 4U);
  EXPECT_EQ(base->counters().evicted, 2U);

  std::array<CaseChange, 8> out{};
  const std::size_t n = base->export_changes(out);
  ASSERT_EQ(n, 4U);  // two removals, two new cases
  EXPECT_EQ(out[0].kind, CaseChange::Kind::kRemove);
  EXPECT_EQ(out[1].kind, CaseChange::Kind::kRemove);
  EXPECT_EQ(out[0].value.id + out[1].value.id, 2U + 3U);
  EXPECT_EQ(out[2].kind, CaseChange::Kind::kUpsert);
  EXPECT_EQ(out[2].value.id, 5U);
  EXPECT_EQ(out[3].value.id, 6U);
}

TEST(CaseBase, ExportsEachChangedCaseOnceInChunks) {
  auto base = std::make_unique<CaseBaseStorage<64>>();
  base->begin_period();
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(base->observe(obs(static_cast<float>(i), 0.0F, 0.0F), 0.5F, kT0).ok);
  }
  EXPECT_EQ(base->pending_changes(), 10U);
  std::array<CaseChange, 4> chunk{};
  EXPECT_EQ(base->export_changes(chunk), 4U);
  EXPECT_EQ(chunk[0].value.id, 1U);
  EXPECT_EQ(base->pending_changes(), 6U);
  // The period result changes all ten again: the six not yet exported stay listed once.
  base->end_period(Outcome::kPositive, 40, kT0);
  EXPECT_EQ(base->pending_changes(), 10U);
  std::vector<CaseId> seen;
  std::size_t n = 0;
  while ((n = base->export_changes(chunk)) > 0) {
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(chunk[i].kind, CaseChange::Kind::kUpsert);
      EXPECT_FLOAT_EQ(chunk[i].value.psi, 0.7F);
      seen.push_back(chunk[i].value.id);
    }
  }
  std::sort(seen.begin(), seen.end());
  ASSERT_EQ(seen.size(), 10U);
  for (CaseId i = 0; i < 10; ++i) {
    EXPECT_EQ(seen[i], i + 1);
  }
  EXPECT_EQ(base->pending_changes(), 0U);
}

TEST(CaseBase, LoadRejectsBadCasesWithAReason) {
  auto base = std::make_unique<CaseBaseStorage<4>>();
  Case c;
  c.id = 0;
  EXPECT_EQ(base->load(c), LoadStatus::kInvalidId);
  c.id = 1;
  c.x = NAN;
  EXPECT_EQ(base->load(c), LoadStatus::kNotFinite);
  c.x = 0.0F;
  c.psi = 1.5F;
  EXPECT_EQ(base->load(c), LoadStatus::kPsiOutOfRange);
  c.psi = NAN;
  EXPECT_EQ(base->load(c), LoadStatus::kPsiOutOfRange);
  EXPECT_EQ(base->size(), 0U);
  EXPECT_EQ(base->counters().rejected_loads, 4U);
  c.psi = 0.25F;
  c.id = 41;
  EXPECT_EQ(base->load(c), LoadStatus::kOk);
  EXPECT_EQ(base->pending_changes(), 0U);  // loaded cases are already persisted
  // New cases get ids after the largest loaded one.
  EXPECT_EQ(base->observe(obs(3.0F, 0.0F, 0.0F), 0.5F, kT0).id, 42U);
  EXPECT_DOUBLE_EQ(base->mean_psi(), (0.25 + 0.5) / 2.0);
}

TEST(CaseBase, ClearReportsEveryCaseAsRemoved) {
  auto base = std::make_unique<CaseBaseStorage<8>>();
  for (CaseId i = 1; i <= 3; ++i) {
    ASSERT_EQ(base->load(Case{.id = i, .x = static_cast<float>(i)}), LoadStatus::kOk);
  }
  base->clear();
  EXPECT_EQ(base->size(), 0U);
  EXPECT_EQ(base->nearest(obs(1.0F, 0.0F, 0.0F)), nullptr);
  std::array<CaseChange, 8> out{};
  ASSERT_EQ(base->export_changes(out), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(out[i].kind, CaseChange::Kind::kRemove);
  }
}

TEST(CaseBase, RemovalOverflowAsksForAFullExport) {
  auto base = std::make_unique<CaseBaseStorage<8, 2>>();
  for (CaseId i = 1; i <= 3; ++i) {
    ASSERT_EQ(base->load(Case{.id = i, .x = static_cast<float>(i)}), LoadStatus::kOk);
  }
  base->clear();
  EXPECT_TRUE(base->needs_full_export());
  EXPECT_EQ(base->counters().removals_dropped, 1U);
  base->mark_all_exported();
  EXPECT_FALSE(base->needs_full_export());
  EXPECT_EQ(base->pending_changes(), 0U);
}

TEST(CaseBase, RetrievalAndUpdatesDoNotAllocate) {
  auto base = std::make_unique<CaseBaseStorage<2048>>();
  std::array<CaseChange, 16> out{};
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> pos(-3.0F, 3.0F);
  test::AllocationScope scope;
  for (int period = 0; period < 20; ++period) {
    base->begin_period();
    for (int i = 0; i < 200; ++i) {
      (void)base->observe(obs(pos(rng), pos(rng), pos(rng)), 0.5F, kT0);
    }
    base->end_period(Outcome::kNegative, 40, kT0);
    while (base->export_changes(out) > 0) {
    }
  }
  EXPECT_EQ(scope.allocations(), 0U);
  EXPECT_GT(base->size(), 100U);
}

}  // namespace
}  // namespace robogame::cbr
