// A results directory (harness/README.md): context.json (the header: commit,
// build, host, CPU, date, command lines) and runs.jsonl (one bguard-run v2
// JSON object per line, appended and fsync'ed one at a time).
#pragma once

#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bguard::harness {

inline constexpr const char* kRunsFile = "runs.jsonl";
inline constexpr const char* kContextFile = "context.json";

/// Appends rows to RESULTS_DIR/runs.jsonl. Each append is one write(2) of the
/// whole line followed by fsync(2), so a SIGKILL of the driver loses at most the
/// rows still in flight. Opening truncates a torn last line (a write cut short
/// by a kill) back to the last complete row.
class RowWriter {
 public:
  explicit RowWriter(const std::string& dir);  ///< throws IoError
  ~RowWriter();
  RowWriter(const RowWriter&) = delete;
  RowWriter& operator=(const RowWriter&) = delete;
  /// `line` is one JSON object without newline; throws IoError.
  void append(const std::string& line);

 private:
  int fd_ = -1;
  std::string path_;
};

/// Reads a bguard-run v1 row (no "variant"; key "DATASET/INSTANCE|BACKEND|MU")
/// as the v2 row of variant "bg/BACKEND": key, variant, construction and
/// construction_used "bg", o_point "midpoint" (v1 had BG elements only).
/// Other rows are left as they are. Returns whether the row was changed.
bool upgrade_row(nlohmann::json& row);

/// Every complete, parsable row of `path` in file order, v1 rows upgraded
/// (upgrade_row). Unparsable lines (a torn write) are skipped and counted in
/// *skipped. A missing file is empty.
std::vector<nlohmann::json> read_rows(const std::string& path, std::size_t* skipped = nullptr);

/// The keys of `rows`.
std::set<std::string> row_keys(const std::vector<nlohmann::json>& rows);

/// The context header of this process: commit (at build and, when the source
/// tree is a git checkout, at run time), build type, compiler, host, CPU,
/// UTC date and the command line.
nlohmann::ordered_json make_context(int argc, char** argv);

/// Writes dir/context.json. A first run stores `ctx` with sessions = [ctx];
/// a resumed run keeps the first header and appends `ctx` to "sessions", so
/// every invocation that contributed rows stays on record. Atomic (temp + rename).
void write_context(const std::string& dir, const nlohmann::ordered_json& ctx, const nlohmann::json& options);

/// Records the end of the last session in dir/context.json: its wall time in
/// seconds, the rows it wrote and whether it ran to completion.
void finish_context(const std::string& dir, double wall_s, std::size_t rows_written, bool completed);

/// The source tree this binary was built from (reports/ lives there).
std::string source_dir();

}  // namespace bguard::harness
