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
  return find_row("reproductions", kReproductionColumns, id, read_reproduction);
}

std::vector<ReproductionRecord> JobStore::reproductions(std::int64_t limit, std::int64_t offset) {
  return page_rows("reproductions", kReproductionColumns, "id DESC", limit, offset, read_reproduction);
}

std::int64_t JobStore::count_reproductions() { return count_rows("reproductions"); }

}  // namespace porodem
