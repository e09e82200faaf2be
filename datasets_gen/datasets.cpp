// Dataset registry, parameter validation, instance dispatch and writing.
#include "datasets_gen/datasets.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/curve_io.hpp"
#include "core/file_io.hpp"
#include "datasets_gen/named.hpp"
#include "datasets_gen/random_sets.hpp"

namespace bguard::gen {

namespace {
using json = nlohmann::ordered_json;
}

const std::vector<DatasetInfo>& all_datasets() {
  static const std::vector<DatasetInfo> v = {
      {"A", DatasetKind::random, "closed C0 boundary loop of 50 curves with (sharp) corners", 50, 3, "BG Sec. 5.2 (A)"},
      {"B", DatasetKind::random, "closed C1 boundary loop of 50 curves without corners", 50, 3, "BG Sec. 5.2 (B)"},
      {"C", DatasetKind::random, "100 isolated random curves spread uniformly over a rectangle", 100, 3, "BG Sec. 5.2 (C)"},
      {"D", DatasetKind::random, "about 100 curves: random curves split at their crossings (valence-4 branch points)", 100, 3,
       "BG Sec. 5.2 (D)"},
      {"ABCD", DatasetKind::random, "group: A, B, C and D into DIR/A ... DIR/D", 0, 3, "BG Sec. 5.2"},
      {"sweep-10", DatasetKind::sweep, "C-style instances of 9..11 curves (Table 3 timing sweep)", 10, 3, "BG Table 3"},
      {"sweep-100", DatasetKind::sweep, "C-style instances of 90..110 curves (Table 3 timing sweep)", 100, 3, "BG Table 3"},
      {"sweep-1000", DatasetKind::sweep, "C-style instances of 900..1100 curves (Table 3 timing sweep)", 1000, 3, "BG Table 3"},
      {"sweep-10000", DatasetKind::sweep, "C-style instances of 9000..11000 curves (Table 3, beyond)", 10000, 3, "BG Table 3"},
      {"bg-fig3", DatasetKind::named, "the two curved triangles without a regular map of their order (quadratic, cubic)", 0, 0,
       "BG Fig. 3 / 18"},
      {"bg-fig15", DatasetKind::named, "a single degree-10 curve", 0, 0, "BG Fig. 15"},
      {"bg-fig16", DatasetKind::named, "spiral-like arrangement of 411 cubics with a narrow passage", 0, 0, "BG Fig. 16"},
      {"bg-fig17", DatasetKind::named, "boundary, interface and feature curves with branch points and a hole", 0, 0,
       "BG Fig. 17"},
      {"bg-fig19", DatasetKind::named, "two curves meeting at a 1e-30 degree corner", 0, 0, "BG Fig. 19"},
      {"bg-figures", DatasetKind::named, "group: every BG figure above", 0, 0, "BG Sec. 5.1"},
      {"rbg-fig7", DatasetKind::named, "the cubic (0,0),(1,1),(2,-1),(3,0) with the five weight vectors of the grid", 0, 0,
       "RBG Fig. 7"},
      {"rbg-fig8", DatasetKind::named, "region between an ellipse and a circle: 8 exact rational quadratics", 0, 0, "RBG Fig. 8"},
      {"rbg-fig9-spiral", DatasetKind::named, "Fibonacci spiral of 13 rational quadratics", 0, 0, "RBG Fig. 9 left"},
      {"rbg-fig9-gear", DatasetKind::named, "gear-like part of 532 rational curves running close to each other", 0, 0,
       "RBG Fig. 9 right"},
      {"rbg-fig10", DatasetKind::named, "zig-zag series of 7 rational cubics, inner weights 1e-3 .. 1e3", 0, 0, "RBG Fig. 10"},
      {"rbg-figures", DatasetKind::named, "group: every RBG figure above", 0, 0, "RBG Sec. 5"},
  };
  return v;
}

const DatasetInfo* find_dataset(const std::string& name) {
  std::string n = name;
  if (n.size() == 1 && n[0] >= 'a' && n[0] <= 'd') n[0] = char(n[0] - 'a' + 'A');
  if (n == "abcd") n = "ABCD";
  for (const auto& d : all_datasets())
    if (d.name == n) return &d;
  return nullptr;
}

std::vector<std::string> group_members(const std::string& name) {
  if (name == "ABCD") return {"A", "B", "C", "D"};
  if (name == "bg-figures") return {"bg-fig3", "bg-fig15", "bg-fig16", "bg-fig17", "bg-fig19"};
  if (name == "rbg-figures") return {"rbg-fig7", "rbg-fig8", "rbg-fig9-spiral", "rbg-fig9-gear", "rbg-fig10"};
  return {};
}

std::string validate(GenParams& p) {
  const DatasetInfo* d = find_dataset(p.dataset);
  if (!d) return "unknown dataset '" + p.dataset + "' (bguard gen --list names them)";
  p.dataset = d->name;
  if (p.size <= 0) return "--size must be positive";
  if (d->kind == DatasetKind::named) {
    if (p.degree || p.curves || p.rational)
      return "--degree, --curves and --rational apply to random datasets and sweeps, not to the named figure '" + d->name + "'";
    if (p.count) return "--count applies to random datasets and sweeps; a named figure has a fixed number of instances";
    return "";
  }
  if (p.degree == 0) p.degree = 3;
  if (p.degree < 1 || p.degree > 20) return "--degree must be in 1..20";
  if (p.dataset == "B" && p.degree < 2) return "dataset B (C1 loop) needs --degree >= 2";
  if (p.dataset == "ABCD" && p.degree < 2) return "ABCD contains B (C1 loop), which needs --degree >= 2";
  if (p.curves == 0) p.curves = d->default_curves;
  if (d->kind == DatasetKind::random && p.dataset != "ABCD" && p.curves < (p.dataset == "D" ? 5u : 3u))
    return "--curves must be at least 3 (D: 5)";
  if (p.curves > 100000) return "--curves must be at most 100000";
  if (p.count == 0) {
    if (d->kind == DatasetKind::random) p.count = 1000;
    else p.count = p.curves >= 10000 ? 10 : 100;
  }
  if (p.count > 1000000) return "--count must be at most 1000000";
  return "";
}

std::size_t instance_count(const GenParams& p) {
  const DatasetInfo* d = find_dataset(p.dataset);
  if (d && d->kind == DatasetKind::named) return named_instances(p.dataset).size();
  return p.count;
}

bool prove(const CurveSet& set, InputCheckResult* result) {
  InputCheckResult r = check_input_assumptions(set);
  const bool ok = r.ok();
  if (result) *result = std::move(r);
  return ok;
}

namespace {
std::string index_name(const std::string& ds, std::size_t i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "_%04zu", i);
  return ds + buf;
}
}  // namespace

Instance generate_instance(const GenParams& p, std::size_t index) {
  const DatasetInfo* d = find_dataset(p.dataset);
  if (!d) throw std::invalid_argument("unknown dataset " + p.dataset);
  if (d->kind == DatasetKind::named) {
    auto all = named_instances(p.dataset);
    Instance in;
    in.name = all.at(index).name;
    in.set = std::move(all.at(index).set);
    InputCheckResult r;
    if (!prove(in.set, &r))
      throw std::runtime_error("named instance " + in.name + " fails the input checks: " + r.violations.front().message);
    in.proof = r.stats;
    return in;
  }
  // Instance seed: the user seed, the dataset, the index and every parameter
  // that changes the geometry, mixed by splitmix64 (the lattice does not
  // depend on --size, which only scales the coordinates).
  std::uint64_t st = p.seed;
  std::uint64_t s = splitmix64(st);
  s ^= fnv1a(p.dataset);
  st = s;
  s = splitmix64(st) ^ (std::uint64_t(index) * 0x9E3779B97F4A7C15ull);
  st = s ^ (std::uint64_t(p.degree) << 48) ^ (std::uint64_t(p.curves) << 8) ^ (p.rational ? 1u : 0u) ^
       (std::uint64_t(kSeedEpoch) << 40);
  Rng rng(splitmix64(st));
  RandomParams rp;
  rp.degree = p.degree;
  rp.curves = p.curves;
  rp.rational = p.rational;
  rp.unit = p.size / Rational(mpz_class(kLattice));
  rp.unit.canonicalize();
  Instance in;
  if (d->kind == DatasetKind::sweep) {
    // Curve count uniform in [0.9 N, 1.1 N] (Table 3: "+-10%").
    const std::int64_t lo = std::int64_t(p.curves) - std::int64_t(p.curves) / 10;
    const std::int64_t hi = std::int64_t(p.curves) + std::int64_t(p.curves) / 10;
    rp.curves = std::size_t(rng.range(lo, hi));
    in = generate_C(rng, rp);
  } else if (p.dataset == "A") {
    in = generate_A(rng, rp);
  } else if (p.dataset == "B") {
    in = generate_B(rng, rp);
  } else if (p.dataset == "C") {
    in = generate_C(rng, rp);
  } else if (p.dataset == "D") {
    in = generate_D(rng, rp);
  } else {
    throw std::invalid_argument("group dataset " + p.dataset + " has no instances of its own");
  }
  in.name = index_name(p.dataset, index);
  return in;
}

namespace {


WriteSummary write_one(const GenParams& p, const std::string& dir, int jobs,
                       const std::function<void(const std::string&, std::size_t, std::size_t)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const DatasetInfo& d = *find_dataset(p.dataset);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("cannot create directory " + dir + ": " + ec.message());
  const std::size_t K = instance_count(p);
  struct Row {
    std::string file;
    std::size_t curves = 0, rejections = 0, pieces = 0;
    std::vector<std::size_t> degrees;
    bool rational = false;
    std::string domain;
  };
  std::vector<Row> rows(K);
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex mu;
  std::exception_ptr err;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= K) return;
      {
        std::lock_guard<std::mutex> lk(mu);
        if (err) return;
      }
      try {
        Instance in = generate_instance(p, i);
        Row r;
        r.file = in.name + ".json";
        r.curves = in.set.curves.size();
        r.rejections = in.rejections;
        r.pieces = in.proof.pieces;
        for (const auto& c : in.set.curves) {
          if (std::find(r.degrees.begin(), r.degrees.end(), c.degree()) == r.degrees.end()) r.degrees.push_back(c.degree());
          r.rational = r.rational || !c.is_polynomial();
        }
        std::sort(r.degrees.begin(), r.degrees.end());
        r.domain = to_string(in.set.domain);
        write_file_atomically((std::filesystem::path(dir) / r.file).string(), curves_to_json(in.set));
        rows[i] = std::move(r);
        const std::size_t n = done.fetch_add(1) + 1;
        if (progress) {
          std::lock_guard<std::mutex> lk(mu);
          progress(p.dataset, n, K);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lk(mu);
        if (!err) err = std::current_exception();
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  const int J = std::max(1, std::min<int>(jobs, int(K)));
  for (int j = 1; j < J; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (err) std::rethrow_exception(err);

  json m;
  m["format"] = "bguard-dataset-manifest";
  m["version"] = 1;
  m["dataset"] = d.name;
  m["description"] = d.description;
  m["paper"] = d.paper;
  m["generator"] = "bguard gen";
  m["generator_version"] = kGeneratorVersion;
  m["seed"] = p.seed;
  json par;
  par["count"] = K;
  if (d.kind != DatasetKind::named) {
    par["degree"] = p.degree;
    par["curves"] = p.curves;
    par["rational"] = p.rational;
  }
  par["size"] = rational_to_string(p.size);
  m["parameters"] = par;
  m["proof"] = "every instance satisfies BG Sec. 3.1 (a), (b), (c), proven by check_input_assumptions (exact)";
  std::size_t total_curves = 0, total_rej = 0;
  json inst = json::array();
  for (const auto& r : rows) {
    json e;
    e["file"] = r.file;
    e["curves"] = r.curves;
    e["degrees"] = r.degrees;
    e["rational"] = r.rational;
    e["domain"] = r.domain;
    e["rejections"] = r.rejections;
    e["guardable_pieces"] = r.pieces;
    inst.push_back(e);
    total_curves += r.curves;
    total_rej += r.rejections;
  }
  m["totals"] = {{"instances", K}, {"curves", total_curves}, {"rejections", total_rej}};
  m["instances"] = inst;
  write_file_atomically((std::filesystem::path(dir) / "manifest.json").string(), m.dump(1) + "\n");
  WriteSummary s;
  s.instances = K;
  s.curves = total_curves;
  s.rejections = total_rej;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace

WriteSummary write_dataset(const GenParams& p, const std::string& out_dir, int jobs,
                           const std::function<void(const std::string&, std::size_t, std::size_t)>& progress) {
  const auto members = group_members(p.dataset);
  if (members.empty()) return write_one(p, out_dir, jobs, progress);
  WriteSummary total;
  for (const auto& m : members) {
    GenParams q = p;
    q.dataset = m;
    if (find_dataset(m)->kind != DatasetKind::random) q.count = 0;
    q.curves = p.dataset == "ABCD" ? 0 : p.curves;  // each member's default
    if (p.dataset == "ABCD" && p.curves) q.curves = p.curves;
    const std::string err = validate(q);
    if (!err.empty()) throw std::invalid_argument(err);
    const WriteSummary s = write_one(q, (std::filesystem::path(out_dir) / m).string(), jobs, progress);
    total.instances += s.instances;
    total.curves += s.curves;
    total.rejections += s.rejections;
    total.seconds += s.seconds;
  }
  return total;
}

}  // namespace bguard::gen
