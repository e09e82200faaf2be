#include "harness/results.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "core/file_io.hpp"
#include "harness/tasks.hpp"

namespace bguard::harness {

namespace fs = std::filesystem;

RowWriter::RowWriter(const std::string& dir) : path_((fs::path(dir) / kRunsFile).string()) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError("cannot open " + path_ + ": " + std::strerror(errno));
  // Cut a torn last line: everything after the last '\n' is a row whose write
  // was interrupted; rewriting it later keeps the file one-object-per-line.
  const off_t size = ::lseek(fd_, 0, SEEK_END);
  off_t keep = size;
  char c = 0;
  while (keep > 0 && ::pread(fd_, &c, 1, keep - 1) == 1 && c != '\n') --keep;
  if (keep != size && ::ftruncate(fd_, keep) != 0) throw IoError("cannot truncate " + path_ + ": " + std::strerror(errno));
}

RowWriter::~RowWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void RowWriter::append(const std::string& line) {
  const std::string buf = line + "\n";
  std::size_t done = 0;
  while (done < buf.size()) {
    const ssize_t n = ::write(fd_, buf.data() + done, buf.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw IoError("cannot append to " + path_ + ": " + std::strerror(errno));
    done += std::size_t(n);
  }
  if (::fsync(fd_) != 0) throw IoError("cannot fsync " + path_ + ": " + std::strerror(errno));
}

bool upgrade_row(nlohmann::json& row) {
  if (!row.is_object() || row.contains("variant")) return false;
  const auto str = [&](const char* k) { return row.contains(k) && row[k].is_string(); };
  if (!str("dataset") || !str("instance") || !str("backend") || !str("mu")) return false;
  Variant v;
  v.construction = ConstructionId::bg;
  v.backend = row["backend"].get<std::string>();
  v.mu = row["mu"].get<std::string>();
  row["key"] = variant_key(row["dataset"].get<std::string>(), row["instance"].get<std::string>(), v);
  row["variant"] = v.name();
  row["construction"] = "bg";
  row["construction_used"] = "bg";
  row["o_point"] = to_string(v.o_point);
  return true;
}

std::vector<nlohmann::json> read_rows(const std::string& path, std::size_t* skipped) {
  std::vector<nlohmann::json> rows;
  std::size_t bad = 0;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    try {
      auto j = nlohmann::json::parse(line);
      if (j.is_object() && j.contains("key")) {
        upgrade_row(j);
        rows.push_back(std::move(j));
      }
      else ++bad;
    } catch (const nlohmann::json::exception&) {
      ++bad;
    }
  }
  if (skipped) *skipped = bad;
  return rows;
}

std::set<std::string> row_keys(const std::vector<nlohmann::json>& rows) {
  std::set<std::string> keys;
  for (const auto& r : rows) keys.insert(r["key"].get<std::string>());
  return keys;
}

void write_context(const std::string& dir, const nlohmann::ordered_json& ctx, const nlohmann::json& options) {
  const std::string path = (fs::path(dir) / kContextFile).string();
  nlohmann::ordered_json doc;
  nlohmann::ordered_json session = ctx;
  session["options"] = options;
  if (fs::exists(path)) {
    try {
      doc = nlohmann::ordered_json::parse(read_file(path));
    } catch (const nlohmann::json::exception&) {
      doc = nlohmann::ordered_json();
    }
  }
  if (!doc.is_object() || !doc.contains("sessions")) {
    doc = ctx;
    doc["format"] = "bguard-results";
    doc["version"] = 1;
    doc["options"] = options;
    doc["sessions"] = nlohmann::ordered_json::array();
  }
  doc["sessions"].push_back(session);
  write_file_atomically(path, doc.dump(1) + "\n");
}

void finish_context(const std::string& dir, double wall_s, std::size_t rows_written, bool completed) {
  const std::string path = (fs::path(dir) / kContextFile).string();
  try {
    auto doc = nlohmann::ordered_json::parse(read_file(path));
    if (!doc.contains("sessions") || doc["sessions"].empty()) return;
    auto& s = doc["sessions"].back();
    s["wall_s"] = wall_s;
    s["rows_written"] = rows_written;
    s["completed"] = completed;
    write_file_atomically(path, doc.dump(1) + "\n");
  } catch (const std::exception&) {
    // The header is informative; the rows are what counts.
  }
}

std::string source_dir() { return BGUARD_SOURCE_DIR; }

}  // namespace bguard::harness
