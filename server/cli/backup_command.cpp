// `porodem backup --data DIR --out FILE`: a consistent copy of the job database while the
// service runs (SQLite's online backup; the data-folder lock is not needed and not taken).
// Restoring is the reverse with the service stopped: docs/OPERATIONS.md.
#include <filesystem>
#include <iostream>
#include <string>

#include "cli/commands.hpp"
#include "cli/parameter_flags.hpp"
#include "jobs/store/sqlite_database.hpp"

namespace porodem::cli {
namespace {

const char* kBackupUsage = R"(usage: porodem backup --data DIR --out FILE

  --data DIR   the service's data folder (holds porodem.db; env PORODEM_DATA, default ./data)
  --out FILE   the copy to write; must not exist yet

Copies the job database (jobs, studies, progress, summaries) while the service runs. The
result files under DIR/results are immutable once complete: copy them with any file tool
(cp -a, rsync). Restore: docs/OPERATIONS.md.
)";

}  // namespace

int backup_command(const Args& args) {
  return guarded("backup", [&]() -> int {
    const char* env = std::getenv("PORODEM_DATA");
    std::string data = env && *env ? env : "./data", out;
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (a == "--help" || a == "-h") {
        std::cout << kBackupUsage;
        return 0;
      }
      if (a != "--data" && a != "--out") throw UsageError("unknown argument \"" + a + "\" (see porodem backup --help)");
      if (i + 1 >= args.size()) throw UsageError("flag " + a + " needs a value");
      (a == "--data" ? data : out) = args[++i];
    }
    if (out.empty()) throw UsageError("--out FILE is required");
    const auto db = std::filesystem::path(data) / "porodem.db";
    if (!std::filesystem::exists(db))
      throw UsageError("--data " + data + " holds no porodem.db (is it a service's data folder?)");
    if (std::filesystem::exists(out))
      throw UsageError("--out " + out + " exists already; give a new file name");
    const int pages = backup_database(db.string(), out);
    std::cout << "porodem backup: " << db.string() << " -> " << out << " (" << pages << " pages)"
              << std::endl;
    return 0;
  });
}

}  // namespace porodem::cli
