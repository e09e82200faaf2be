#include "harness/tasks.hpp"

#include <charconv>
#include <set>

#include "core/errors.hpp"

namespace bguard::harness {

std::string variant_key(const std::string& dataset, const std::string& instance, const Variant& v) {
  return dataset + "/" + instance + "|" + v.name() + "|" + v.mu;
}

std::string Task::key() const { return variant_key(instance.dataset, instance.name, variant); }

std::vector<Variant> make_variants(const std::vector<ConstructionId>& constructions,
                                   const std::vector<std::string>& backends, const std::vector<OPoint>& o_points,
                                   const std::vector<std::string>& mus, const Step3Option& step3) {
  static const std::vector<OPoint> bg_o{OPoint::midpoint};
  std::vector<Variant> out;
  for (const ConstructionId c : constructions)
    for (const auto& b : backends)
      for (const OPoint o : c == ConstructionId::bg ? bg_o : o_points)  // bg has no point o
        for (const auto& mu : mus) out.push_back(Variant{c, b, mu, o, step3});
  return out;
}

std::vector<Task> make_tasks(const std::vector<std::vector<Instance>>& datasets, const std::vector<Variant>& variants,
                             int save_meshes) {
  std::vector<Task> out;
  std::set<std::string> keys;
  for (const auto& ds : datasets) {
    int pos = 0;
    for (const auto& inst : ds) {
      for (const auto& v : variants) {
        Task t{inst, v, pos < save_meshes};
        if (!keys.insert(t.key()).second) throw IoError("two runs with the same key '" + t.key() + "'");
        out.push_back(std::move(t));
      }
      ++pos;
    }
  }
  return out;
}

std::string mesh_file_name(const Task& t) {
  std::string v = t.variant.name();
  for (char& c : v) {
    if (c == '/' || c == '+') c = '.';
    else if (c == '=') c = '-';
  }
  return t.instance.name + "." + v + ".mu" + t.variant.mu + ".mesh.json";
}

std::optional<Shard> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  Shard s;
  const char* b = text.data();
  const char* e = b + text.size();
  auto r1 = std::from_chars(b, b + slash, s.k);
  auto r2 = std::from_chars(b + slash + 1, e, s.n);
  if (r1.ec != std::errc() || r1.ptr != b + slash || r2.ec != std::errc() || r2.ptr != e) return std::nullopt;
  if (s.n < 1 || s.k < 1 || s.k > s.n) return std::nullopt;
  return s;
}

std::uint64_t key_hash(const std::string& key) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : key) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : text + ",") {
    if (c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else if (c != ' ') {
      cur += c;
    }
  }
  return out;
}

}  // namespace bguard::harness
