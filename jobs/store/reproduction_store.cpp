// The reproductions table of the job store (schema migration 6): one row per reproduction,
// its validated request and the ids of the studies it submitted, as JSON text.
#include "jobs/store/job_store.hpp"

namespace porodem {
namespace {

constexpr const char* kReproductionColumns = "id, request, studies, created_at";

ReproductionRecord read_reproduction(Statement& s) {
  ReproductionRecord r;
  r.id = s.integer(0);
  r.request = nlohmann::json::parse(s.text(1), nullptr, false);
  r.studies = nlohmann::json::parse(s.text(2), nullptr, false);
  r.created_at = s.text(3);
  return r;
}

}  // namespace

std::int64_t JobStore::insert_reproduction(const nlohmann::json& request, const nlohmann::json& studies) {
  std::lock_guard lock(write_mutex_);
  writer_.prepare("INSERT INTO reproductions (request, studies, created_at) VALUES (?1, ?2, ?3)")
      .bind(1, request.dump())
      .bind(2, studies.dump())
      .bind(3, utc_now_iso())
      .run();
  return writer_.last_insert_id();
}

std::optional<ReproductionRecord> JobStore::reproduction(std::int64_t id) {
  std::lock_guard lock(read_mutex_);
  auto s = reader_.prepare(std::string("SELECT ") + kReproductionColumns +
                           " FROM reproductions WHERE id = ?1");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_reproduction(s);
}

std::vector<ReproductionRecord> JobStore::reproductions(std::int64_t limit, std::int64_t offset) {
  std::lock_guard lock(read_mutex_);
  auto s = reader_.prepare(std::string("SELECT ") + kReproductionColumns +
                           " FROM reproductions ORDER BY id DESC LIMIT ?1 OFFSET ?2");
  s.bind(1, limit).bind(2, offset);
  std::vector<ReproductionRecord> out;
  while (s.step()) out.push_back(read_reproduction(s));
  return out;
}

std::int64_t JobStore::count_reproductions() {
  std::lock_guard lock(read_mutex_);
  auto s = reader_.prepare("SELECT COUNT(*) FROM reproductions");
  s.step();
  return s.integer(0);
}

}  // namespace porodem
