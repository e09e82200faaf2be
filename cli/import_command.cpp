// bguard import svg FILE.svg -o CURVES.json [--as fill|curves] [--log LOG.json] [--strict] [--max-bytes N]
// bguard import font FONT.ttf|.otf --glyph NAME|U+XXXX|gid:N -o CURVES.json [--as fill|curves] [--log LOG.json] [--strict]
// Exit codes (core/errors.hpp): 0 written; 2 usage; 3 invalid or refused input
// (or, with --strict, a warning); 5 I/O error. A written file that BG Sec. 3.1
// refuses is still exit 0: the summary names what the mesher would need.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "core/curve_io.hpp"
#include "core/errors.hpp"
#include "core/file_io.hpp"
#include "core/font_import.hpp"
#include "core/svg_import.hpp"

namespace bguard::cli {

namespace {

int usage(const char* why) {
  if (why) std::fprintf(stderr, "bguard import: %s\n", why);
  std::fprintf(stderr,
               "usage: bguard import svg FILE.svg -o CURVES.json [--as fill|curves] [--log LOG.json]\n"
               "                         [--strict] [--max-bytes N]\n"
               "       bguard import font FONT.ttf|.otf --glyph NAME|U+XXXX|gid:N -o CURVES.json\n"
               "                         [--as fill|curves] [--log LOG.json] [--strict]\n"
               "  --as fill (default): the filled region (closed loops, roles from the fill rules, domain closed)\n"
               "  --as curves: every segment as drawn (open subpaths stay open, domain bbox)\n"
               "  --strict: a warning (a stroke, a skipped element, ...) is an error (exit 3)\n"
               "exit codes: 0 written, 2 usage, 3 invalid or refused input, 5 I/O error\n");
  return kExitUsage;
}

void print_summary(const ImportResult& r, const std::string& input, double ms) {
  std::size_t boundary = 0, interface = 0, dropped = 0;
  for (const auto& l : r.loops) {
    if (l.role == "boundary") ++boundary;
    else if (l.role == "interface") ++interface;
    else ++dropped;
  }
  std::printf("%s: %zu shapes, %zu segments -> %zu curves (%zu rational), domain %s", input.c_str(), r.shapes,
              r.segments, r.set.curves.size(), r.rational_segments, to_string(r.set.domain));
  if (r.set.domain == DomainMode::closed)
    std::printf("; loops: %zu boundary, %zu interface, %zu left out", boundary, interface, dropped);
  std::printf("; %.1f ms\n", ms);
  for (const auto& line : r.notes.lines()) std::printf("  %s\n", line.c_str());
  if (!r.checked) return;
  if (r.check_counts.empty()) {
    std::printf("  input check (BG Sec. 3.1): passed\n");
    return;
  }
  std::printf("  input check (BG Sec. 3.1): bguard mesh would refuse this file:");
  for (const auto& [kind, n] : r.check_counts) std::printf(" %zu %s", n, kind.c_str());
  std::printf("\n");
  for (const auto& m : r.check_messages) std::printf("    first: %s\n", m.c_str());
}

}  // namespace

int run_import(int argc, char** argv) {
  if (argc < 2) return usage("missing svg or font");
  const std::string kind = argv[1];
  if (kind == "-h" || kind == "--help") {
    usage(nullptr);
    return kExitOk;
  }
  if (kind != "svg" && kind != "font") return usage(("unknown import kind " + kind + " (svg or font)").c_str());
  std::string input, out, log, glyph;
  ImportAs as = ImportAs::fill;
  bool strict = false;
  SvgOptions svg;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    std::string v;
    auto value = [&] { return next_value(argc, argv, i, v); };
    if (a == "-h" || a == "--help") {
      usage(nullptr);
      return kExitOk;
    } else if (a == "-o") {
      if (!value()) return usage("-o needs a file");
      out = v;
    } else if (a == "--log") {
      if (!value()) return usage("--log needs a file");
      log = v;
    } else if (a == "--glyph" && kind == "font") {
      if (!value()) return usage("--glyph needs NAME, U+XXXX or gid:N");
      glyph = v;
    } else if (a == "--as") {
      if (!value() || (v != "fill" && v != "curves")) return usage("--as needs fill or curves");
      as = v == "fill" ? ImportAs::fill : ImportAs::curves;
    } else if (a == "--strict") {
      strict = true;
    } else if (a == "--max-bytes" && kind == "svg") {
      const auto n = value() ? parse_count(v, 1, ~0ULL) : std::nullopt;
      if (!n) return usage("--max-bytes needs a positive integer");
      svg.max_bytes = std::size_t(*n);
    } else if (!a.empty() && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else if (input.empty()) {
      input = a;
    } else {
      return usage(("unexpected argument " + a).c_str());
    }
  }
  if (input.empty()) return usage(kind == "svg" ? "missing FILE.svg" : "missing FONT file");
  if (out.empty()) return usage("missing -o CURVES.json");
  if (kind == "font" && glyph.empty()) return usage("missing --glyph NAME|U+XXXX|gid:N");
  svg.as = as;
  const auto t0 = std::chrono::steady_clock::now();
  ImportResult r;
  if (const auto code = exit_on_file_errors(
          "bguard import", [&] { r = kind == "svg" ? import_svg(input, svg) : import_font_glyph(input, glyph, as); }))
    return *code;
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  print_summary(r, input, ms);
  if (strict && r.notes.has_warnings()) {
    std::fprintf(stderr, "bguard import: %s: --strict: %s; nothing written\n", input.c_str(),
                 r.notes.lines().front().c_str());
    return kExitInvalidInput;
  }
  try {
    write_file_atomically(out, curves_to_json(r.set));
    if (!log.empty()) write_file_atomically(log, import_log_json(r, input));
  } catch (const IoError& e) {
    std::fprintf(stderr, "bguard import: %s\n", e.what());
    return kExitIo;
  }
  return kExitOk;
}

}  // namespace bguard::cli
