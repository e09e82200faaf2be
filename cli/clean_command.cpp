// bguard clean CURVES.json|FILE.svg -o CLEAN.json [--log LOG.json] [--fill-rule nonzero|evenodd]
//              [--tolerance REL] [--rational keep|approximate] [--coordinates double|exact]
// The certified clean-up (clean/clean.hpp). Exit codes (core/errors.hpp): 0
// written; 2 usage; 3 invalid input (unreadable curves, a warning of an SVG
// read directly, nothing left after the clean-up); 5 I/O error; 6 internal
// error, including a result that fails the exact BG Sec. 3.1 check (which
// the clean-up guarantees by construction, so it is asserted here).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "clean/clean.hpp"
#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "core/curve_io.hpp"
#include "core/errors.hpp"
#include "core/file_io.hpp"
#include "core/input_checks.hpp"
#include "core/svg_import.hpp"

namespace bguard::cli {

namespace {

int usage(const char* why) {
  if (why) std::fprintf(stderr, "bguard clean: %s\n", why);
  std::fprintf(stderr,
               "usage: bguard clean CURVES.json|FILE.svg -o CLEAN.json [--log LOG.json]\n"
               "                    [--fill-rule nonzero|evenodd] [--tolerance REL] [--rational keep|approximate]\n"
               "                    [--coordinates double|exact]\n"
               "  --fill-rule: the rule of the closed loops of a JSON file for the union (default nonzero;\n"
               "               an SVG file's own rules are used)\n"
               "  --tolerance REL: largest geometric change, relative to the input's size (default 2^-20)\n"
               "  --rational: keep rational curves (arcs; default) or approximate them by polynomial cubics\n"
               "              within the tolerance, with a proven bound (docs/formats.md)\n"
               "  --coordinates: write the output's control points as the nearest doubles when the\n"
               "                rounded set passes the exact input check (default), or as exact rationals\n"
               "exit codes: 0 written, 2 usage, 3 invalid input or nothing left, 5 I/O error, 6 internal error\n");
  return kExitUsage;
}

}  // namespace

int run_clean(int argc, char** argv) {
  std::string input, out, log;
  FillRule rule = FillRule::nonzero;
  clean::CleanOptions opt;
  for (int i = 1; i < argc; ++i) {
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
    } else if (a == "--fill-rule") {
      if (!value() || (v != "nonzero" && v != "evenodd")) return usage("--fill-rule needs nonzero or evenodd");
      rule = v == "nonzero" ? FillRule::nonzero : FillRule::evenodd;
    } else if (a == "--tolerance") {
      const auto q = value() ? parse_decimal(v) : std::nullopt;
      if (!q || sgn(*q) <= 0 || *q >= 1) return usage("--tolerance needs a number in (0, 1)");
      opt.relative_tolerance = to_double(*q);
    } else if (a == "--rational") {
      if (!value() || (v != "keep" && v != "approximate")) return usage("--rational needs keep or approximate");
      opt.rational = v == "keep" ? clean::RationalMode::keep : clean::RationalMode::approximate;
    } else if (a == "--coordinates") {
      if (!value() || (v != "double" && v != "exact")) return usage("--coordinates needs double or exact");
      opt.coordinates = v == "double" ? clean::CoordinateMode::nearest_double : clean::CoordinateMode::exact;
    } else if (!a.empty() && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else if (input.empty()) {
      input = a;
    } else {
      return usage(("unexpected argument " + a).c_str());
    }
  }
  if (input.empty()) return usage("missing CURVES.json or FILE.svg");
  if (out.empty()) return usage("missing -o CLEAN.json");
  const auto t0 = std::chrono::steady_clock::now();
  CurveSet set;
  std::vector<clean::InputLoop> loops;
  std::vector<FillRule> rules;
  const auto read_input = [&] {
    if (has_svg_extension(input)) {
      // The SVG's shapes with their own fill rules (one shape per element).
      clean::SvgCleanInput in = clean::read_svg_for_clean(input);
      if (in.notes.has_warnings())
        throw InputError(input, -1, "",
                         in.notes.lines().front() + " (bguard import svg reports and leaves such parts out)");
      set = std::move(in.set);
      loops = std::move(in.loops);
      rules = std::move(in.rules);
    } else {
      set = read_curves(input);
      loops = clean::find_input_loops(set);
      rules = {rule};
    }
  };
  if (const auto code = exit_on_file_errors("bguard clean", read_input)) return *code;
  const clean::CleanResult r = clean::clean_curves(set, loops, rules, opt);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s: %zu curves (%zu closed loops) -> %zu curves; %zu changes; %.1f ms\n", input.c_str(),
              r.input_curves, r.loops, r.set.curves.size(), r.log.size(), ms);
  for (const auto& [kind, n] : r.counts) std::printf("  %zu x %s\n", n, kind.c_str());
  std::printf("  input check (BG Sec. 3.1) before:");
  if (r.violations_before.empty()) std::printf(" passed");
  for (const auto& [kind, n] : r.violations_before) std::printf(" %zu %s", n, kind.c_str());
  std::printf("\n");
  for (const auto& c : r.log)
    if (c.rejected) std::printf("  rejected: curve %ld (id \"%s\"): %s\n", c.curve, c.id.c_str(), c.reason.c_str());
  // The guarantee, asserted on the curves as written (an independent check of the result).
  const InputCheckResult after = check_input_assumptions(r.set);
  if (!after.ok()) {
    std::fprintf(stderr, "bguard clean: internal error: %s: the cleaned curves fail the BG Sec. 3.1 check: %s\n",
                 input.c_str(), after.violations.front().message.c_str());
    return kExitInternal;
  }
  std::printf("  input check (BG Sec. 3.1) after: passed\n");
  if (r.set.curves.empty()) {
    std::fprintf(stderr, "bguard clean: %s: nothing left after the clean-up (every curve dropped or rejected); nothing written\n",
                 input.c_str());
    return kExitInvalidInput;
  }
  try {
    write_file_atomically(out, curves_to_json(r.set));
    if (!log.empty()) write_file_atomically(log, clean::clean_log_json(r, input, out));
  } catch (const IoError& e) {
    std::fprintf(stderr, "bguard clean: %s\n", e.what());
    return kExitIo;
  }
  return kExitOk;
}

}  // namespace bguard::cli
