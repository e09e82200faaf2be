#include "harness/merge.hpp"

#include <cstdio>
#include <filesystem>
#include <map>

#include "core/errors.hpp"
#include "core/file_io.hpp"
#include "harness/results.hpp"

namespace bguard::harness {

namespace fs = std::filesystem;

int merge_results(const std::string& out, const std::vector<std::string>& parts, const nlohmann::ordered_json& context) {
  std::map<std::string, nlohmann::json> rows;
  nlohmann::ordered_json doc, merged = nlohmann::ordered_json::array();
  std::size_t repeats = 0;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "bguard bench merge: cannot create %s: %s\n", out.c_str(), ec.message().c_str());
    return kExitIo;
  }
  for (const auto& p : parts) {
    const fs::path ctx = fs::path(p) / kContextFile, runs = fs::path(p) / kRunsFile;
    if (!fs::exists(runs)) {
      std::fprintf(stderr, "bguard bench merge: %s is not a results directory (no %s)\n", p.c_str(), kRunsFile);
      return kExitUsage;
    }
    nlohmann::ordered_json c = nlohmann::ordered_json::object();
    try {
      if (fs::exists(ctx)) c = nlohmann::ordered_json::parse(read_file(ctx.string()));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bguard bench merge: %s: %s\n", ctx.string().c_str(), e.what());
      return kExitUsage;
    }
    if (doc.is_null()) doc = c;
    c["path"] = fs::absolute(p).string();
    merged.push_back(c);
    std::size_t torn = 0;
    for (auto& r : read_rows(runs.string(), &torn)) {
      const std::string k = r["key"].get<std::string>();
      if (rows.count(k)) { ++repeats; continue; }
      rows.emplace(k, std::move(r));
    }
    // Saved meshes travel with their rows (paths in rows are relative).
    if (fs::exists(fs::path(p) / "meshes") && fs::absolute(p) != fs::absolute(out))
      fs::copy(fs::path(p) / "meshes", fs::path(out) / "meshes",
               fs::copy_options::recursive | fs::copy_options::skip_existing, ec);
  }
  if (!doc.is_object()) doc = nlohmann::ordered_json::object();
  doc.erase("sessions");
  doc["format"] = "bguard-results";
  doc["version"] = 1;
  doc["merged_from"] = merged;
  doc["merge"] = context;
  std::string text;
  for (const auto& [k, r] : rows) text += r.dump() + "\n";
  try {
    write_file_atomically((fs::path(out) / kRunsFile).string(), text);
    write_file_atomically((fs::path(out) / kContextFile).string(), doc.dump(1) + "\n");
  } catch (const IoError& e) {
    std::fprintf(stderr, "bguard bench merge: %s\n", e.what());
    return kExitIo;
  }
  std::fprintf(stderr, "bguard bench merge: %zu parts, %zu rows%s -> %s\n", parts.size(), rows.size(),
               repeats ? (" (" + std::to_string(repeats) + " repeated keys dropped: overlapping parts?)").c_str() : "",
               out.c_str());
  return kExitOk;
}

}  // namespace bguard::harness
