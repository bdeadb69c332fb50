// The case log (docs/storage.md, "The case log"): its blob codec, the replay of its rows and the fold into
// the cases table.

#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "hal/store/database.hpp"
#include "hal/store/database_internal.hpp"

namespace robogame::store {
namespace detail {
namespace {

// ---- The case log's blob: u32 updates, u32 removals, then per update id, player, x, y, heading, psi (bit
// patterns), visits (u32 each), updated_ns, wall_ns (i64 each), then per removal the id (u32); little-endian.
constexpr std::size_t kLogHeaderBytes = 8;
constexpr std::size_t kLogUpdateBytes = 7 * 4 + 2 * 8;
constexpr std::size_t kLogRemovalBytes = 4;

void put_u32(std::vector<std::byte>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) {
    out.push_back(static_cast<std::byte>((v >> (8 * i)) & 0xFFU));
  }
}
void put_u64(std::vector<std::byte>& out, std::uint64_t v) {
  put_u32(out, static_cast<std::uint32_t>(v & 0xFFFFFFFFU));
  put_u32(out, static_cast<std::uint32_t>(v >> 32));
}
std::uint32_t get_u32(const std::byte* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) {
    v = (v << 8) | static_cast<std::uint32_t>(p[i]);
  }
  return v;
}
std::uint64_t get_u64(const std::byte* p) {
  return static_cast<std::uint64_t>(get_u32(p)) | (static_cast<std::uint64_t>(get_u32(p + 4)) << 32);
}

}  // namespace

void encode_case_log(std::span<const CaseUpdate> cases, std::span<const cbr::CaseId> removed,
                     std::vector<std::byte>& out) {
  out.clear();
  out.reserve(kLogHeaderBytes + cases.size() * kLogUpdateBytes + removed.size() * kLogRemovalBytes);
  put_u32(out, static_cast<std::uint32_t>(cases.size()));
  put_u32(out, static_cast<std::uint32_t>(removed.size()));
  for (const CaseUpdate& u : cases) {
    const cbr::Case& c = u.value;
    put_u32(out, c.id);
    put_u32(out, c.player);
    for (const float f : {c.x, c.y, c.heading, c.psi}) {
      put_u32(out, std::bit_cast<std::uint32_t>(f));
    }
    put_u32(out, c.visits);
    put_u64(out, static_cast<std::uint64_t>(c.updated_ns));
    put_u64(out, static_cast<std::uint64_t>(u.wall_ns));
  }
  for (const cbr::CaseId id : removed) {
    put_u32(out, id);
  }
}

// Decodes a case log blob. Returns false (outputs empty) when its framing is wrong.
bool decode_case_log(std::span<const std::byte> blob, std::vector<CaseUpdate>& cases,
                     std::vector<cbr::CaseId>& removed) {
  cases.clear();
  removed.clear();
  if (blob.size() < kLogHeaderBytes) {
    return false;
  }
  const std::uint64_t n = get_u32(blob.data());
  const std::uint64_t r = get_u32(blob.data() + 4);
  if (blob.size() != kLogHeaderBytes + n * kLogUpdateBytes + r * kLogRemovalBytes) {
    return false;
  }
  const std::byte* p = blob.data() + kLogHeaderBytes;
  for (std::uint64_t i = 0; i < n; ++i, p += kLogUpdateBytes) {
    CaseUpdate u;
    u.value.id = get_u32(p);
    u.value.player = get_u32(p + 4);
    u.value.x = std::bit_cast<float>(get_u32(p + 8));
    u.value.y = std::bit_cast<float>(get_u32(p + 12));
    u.value.heading = std::bit_cast<float>(get_u32(p + 16));
    u.value.psi = std::bit_cast<float>(get_u32(p + 20));
    u.value.visits = get_u32(p + 24);
    u.value.updated_ns = static_cast<std::int64_t>(get_u64(p + 28));
    u.wall_ns = static_cast<std::int64_t>(get_u64(p + 36));
    cases.push_back(u);
  }
  for (std::uint64_t i = 0; i < r; ++i, p += kLogRemovalBytes) {
    removed.push_back(get_u32(p));
  }
  return true;
}

std::uint32_t crc_of_log(std::int64_t seq, std::span<const std::byte> blob) {
  return RowChecksum().add_i64(seq).add_bytes(blob).value();
}
bool read_log_row(const Statement& st, std::int64_t& seq, std::span<const std::byte>& blob) {
  seq = st.i64(0);
  blob = st.blob(1);
  return static_cast<std::uint32_t>(st.i64(2)) == crc_of_log(seq, blob);
}

// Applies every case log row, in order, to `state`. Returns SQLITE_DONE, SQLite's code, or SQLITE_CORRUPT
// with `bad_seq` for a row whose checksum or framing is wrong.
int apply_case_log(sqlite3* db, CaseState& state, std::int64_t& bad_seq) {
  Statement st(db, kSelectCaseLog);
  if (st.prepare_rc() != SQLITE_OK) {
    return st.prepare_rc();
  }
  int rc = SQLITE_ROW;
  while ((rc = st.step()) == SQLITE_ROW) {
    std::span<const std::byte> blob;
    if (!read_log_row(st, bad_seq, blob) || !state.apply(blob)) {
      return SQLITE_CORRUPT;
    }
  }
  return rc;
}

}  // namespace detail

using namespace detail;

Status Database::write_period(GameId game, const PsiSample* psi, std::span<const CaseUpdate> cases,
                              std::span<const cbr::CaseId> removed) {
  if (!cases.empty() || !removed.empty()) {
    std::vector<std::byte> blob;
    encode_case_log(cases, removed, blob);
    if (const int rc = append_case_log(db_, blob); rc != SQLITE_DONE) {
      return error("store case changes", rc);
    }
    std::int64_t rows = 0;
    if (const int rc = count_rows(db_, "SELECT count(*) FROM case_log", rows); rc != SQLITE_DONE) {
      return error("count case log rows", rc);
    }
    if (rows >= case_log_fold_rows_) {
      if (Status s = fold_case_log(); !s.is_ok()) {
        return s;
      }
    }
  }
  if (game != 0 && psi != nullptr) {
    if (const int rc = insert_psi(db_, game, *psi); rc != SQLITE_DONE) {
      return error("store PSI sample", rc);
    }
  }
  return Status::ok();
}

Status Database::fold_case_log() {
  CaseState log;
  std::int64_t seq = 0;
  if (const int rc = apply_case_log(db_, log, seq); rc == SQLITE_CORRUPT) {
    return Status::error(StatusCode::kCorrupt, "case_log row " + std::to_string(seq) + " is damaged");
  } else if (rc != SQLITE_DONE) {
    return error("read case log", rc);
  }
  // Deletions first (a case updated after its removal is in `sorted()` again), then the updates in key
  // order, so that they walk the b-tree's pages once each.
  if (const int rc = delete_cases(db_, log.removed_ids()); rc != SQLITE_DONE) {
    return error("fold case log: remove evicted cases", rc);
  }
  if (const int rc = insert_cases(db_, log.sorted()); rc != SQLITE_DONE) {
    return error("fold case log: store case updates", rc);
  }
  if (Status s = exec("DELETE FROM case_log", "fold case log: empty it"); !s.is_ok()) {
    return s;
  }
  return Status::ok();
}

}  // namespace robogame::store
