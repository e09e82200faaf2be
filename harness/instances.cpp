#include "harness/instances.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "core/file_io.hpp"

namespace bguard::harness {

namespace fs = std::filesystem;

std::vector<Instance> list_dataset(const std::string& dir_text) {
  std::error_code ec;
  const fs::path dir = fs::absolute(fs::path(dir_text), ec).lexically_normal();
  if (ec || !fs::is_directory(dir)) throw IoError("dataset folder '" + dir_text + "' does not exist");
  std::string dataset = dir.filename().string();
  if (dataset.empty()) dataset = dir.parent_path().filename().string();
  std::vector<fs::path> files;
  const fs::path manifest = dir / "manifest.json";
  bool listed = false;
  if (fs::exists(manifest)) {
    nlohmann::json m;
    try {
      m = nlohmann::json::parse(read_file(manifest.string()));
    } catch (const nlohmann::json::exception& e) {
      throw IoError(manifest.string() + ": not valid JSON: " + e.what());
    }
    if (m.is_object()) {
      for (const char* k : {"dataset", "name"})
        if (m.contains(k) && m[k].is_string() && !m[k].get<std::string>().empty()) {
          dataset = m[k].get<std::string>();
          break;
        }
      if (m.contains("instances") && m["instances"].is_array()) {
        listed = true;
        for (const auto& e : m["instances"]) {
          std::string f;
          if (e.is_string()) f = e.get<std::string>();
          else if (e.is_object())
            for (const char* k : {"file", "path", "name"})
              if (e.contains(k) && e[k].is_string()) { f = e[k].get<std::string>(); break; }
          if (f.empty()) continue;
          fs::path p = dir / f;
          if (!fs::exists(p) && fs::exists(dir / (f + ".json"))) p = dir / (f + ".json");
          if (!fs::exists(p)) throw IoError(manifest.string() + ": listed instance '" + f + "' does not exist");
          files.push_back(p);
        }
      }
    }
  }
  if (!listed)
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ".json" && e.path().filename() != "manifest.json")
        files.push_back(e.path());
  std::vector<Instance> out;
  std::set<std::string> names;
  for (const auto& f : files) {
    Instance i{dataset, f.stem().string(), fs::absolute(f).lexically_normal().string()};
    if (!names.insert(i.name).second) throw IoError("dataset '" + dataset + "': two instances named '" + i.name + "'");
    out.push_back(std::move(i));
  }
  std::sort(out.begin(), out.end(), [](const Instance& a, const Instance& b) { return a.name < b.name; });
  return out;
}

}  // namespace bguard::harness
