// Clip-art datasets (issue 13; BG Sec. 5.3): real SVG clip art converted and
// cleaned, and ABCD instances with injected mess for CI-sized tests.
//
// BG Sec. 5.3 meshes "around 20K cubic curve configurations from clipart
// files" after TriWild's clean-up; that collection is not public. The Debian
// package openclipart-svg (public-domain clip art) is: `bguard gen clipart
// --source openclipart` imports every SVG file of it (core/svg_import.hpp),
// cleans it (clean/clean.hpp) and writes one instance per file that the
// clean-up certifies, with a manifest row for every file (also the rejected
// ones, with their reason).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "clean/clean.hpp"
#include "datasets_gen/datasets.hpp"

namespace bguard::gen {

// ---------------------------------------------------------------- real clip art

struct ClipartOptions {
  std::string source_dir;          ///< the SVG files (recursively), e.g. openclipart_dir()
  std::string out_dir;
  int jobs = 2;                    ///< files converted at once (one process each)
  std::size_t limit = 0;           ///< 0: every file; else the first `limit` in sorted path order
  double timeout_s = 60;           ///< wall clock per file; then the file is a "timeout" row
  std::size_t memory_bytes = std::size_t(2) << 30;  ///< RLIMIT_AS per file (0: none); then an "oom" row
  bool progress = true;            ///< progress on stderr
  /// 0: none; else no file is started after this many seconds, and the files
  /// not started are rows with status "not_started". Files are started in a
  /// fixed pseudo-random order (FNV-1a of the path), so those converted are
  /// a uniform sample of the corpus, the same on every machine.
  double time_budget_s = 0;
  /// Arcs (rational curves): kept (the file goes to rational/) or
  /// approximated by polynomial cubics with a proven bound within the
  /// clean-up's tolerance (clean/approximate_rational.hpp; the file goes to
  /// poly/ and its rows say how many curves were approximated).
  clean::RationalMode arcs = clean::RationalMode::keep;
  /// The clean-up's --coordinates (clean/double_coordinates.hpp).
  clean::CoordinateMode coordinates = clean::CoordinateMode::nearest_double;
};

/// One file's outcome (a manifest row).
struct ClipartRow {
  std::string source;              ///< the SVG file
  std::string file;                ///< written instance (relative to out_dir), empty when rejected
  std::string status;              ///< "ok" | "rejected" | "not_started" (time budget)
  std::string reason_class;        ///< rejected: short reason (grouped in the summary)
  std::string reason;              ///< rejected: the full message (file, element, why)
  std::size_t curves_in = 0, curves_out = 0, rational_out = 0;
  std::size_t approximated_arcs = 0;  ///< rational curves replaced by cubic chains (ClipartOptions::arcs)
  std::vector<std::size_t> degrees;
  std::map<std::string, std::size_t> changes;            ///< clean-up changes by kind
  std::map<std::string, std::size_t> violations_before;  ///< Sec. 3.1 check of the imported curves, by kind
  std::map<std::string, std::size_t> notes;              ///< import notes (strokes not imported, ...), by kind
  double ms = 0;                   ///< import + clean-up + write, measured in the converting process
  double wall_ms = 0;              ///< the process's wall clock, measured by the driver
  /// The process's CPU time (user + system, wait4's rusage), measured by the
  /// driver: independent of the machine's load, unlike ms and wall_ms.
  double cpu_ms = 0;
};

struct ClipartSummary {
  std::size_t files = 0, ok = 0, rejected = 0, not_started = 0, curves_in = 0, curves_out = 0, polynomial = 0, rational = 0;
  /// approximate: the polynomial instances with approximated arcs, and those arcs.
  std::size_t approximated_instances = 0, approximated_arcs = 0;
  std::map<std::string, std::size_t> rejected_by_reason, changes_by_kind, notes_by_kind;
  double median_ms = 0, p99_ms = 0, max_ms = 0, total_s = 0;
  double cpu_median_ms = 0, cpu_p99_ms = 0, cpu_max_ms = 0, cpu_total_s = 0;  ///< the same in CPU time (cpu_ms)
};

/// Where the Debian package openclipart-svg put its SVG files (the common
/// directory of `dpkg -L openclipart-svg`'s .svg entries); empty when the
/// package is not installed.
std::string openclipart_dir();

/// Every .svg file under `dir`, sorted by path.
std::vector<std::string> list_svg_files(const std::string& dir);

/// Converts and cleans one SVG file in this process (no limits beyond the
/// import's own); `out_path` receives the cleaned curves when the file is
/// accepted. Never throws for bad input: the row says why.
ClipartRow convert_clipart_file(const std::string& svg, const std::string& out_path,
                                clean::RationalMode arcs = clean::RationalMode::keep,
                                clean::CoordinateMode coordinates = clean::CoordinateMode::nearest_double);

/// Converts every file of opt.source_dir into opt.out_dir: instances in
/// `poly/` (every curve polynomial: BG's Table 2 and mu table) and
/// `rational/` (arcs kept rational: the RBG constructions), each with a
/// bguard-dataset-manifest, and `manifest.json` (bguard-clipart-manifest,
/// docs/formats.md) with a row per file and the summary. Each file runs in
/// its own process under opt.timeout_s and opt.memory_bytes. Throws IoError
/// when the output cannot be written.
ClipartSummary convert_clipart(const ClipartOptions& opt);

/// The summary as text for the terminal.
std::string clipart_summary_text(const ClipartSummary& s);

// ---------------------------------------------------------------- injected mess

/// The kinds of mess `clipart-like` injects, one per kind the clean-up handles.
enum class DefectKind {
  point_curve,          ///< all control points equal (a point-like curve)
  irregular_start,      ///< first two control points coincide
  irregular_end,        ///< last two control points coincide
  duplicate,            ///< an exact copy of a curve
  reversed_duplicate,   ///< a copy in the opposite direction
  collinear_overlap,    ///< two straight pieces overlapping on a common line
  crossing_exact,       ///< a line crossing a curve at a rational point of both
  crossing_irrational,  ///< a line crossing a curve at an irrational parameter
  zero_angle,           ///< a curve leaving a curve's endpoint along its tangent
  overlap_nonzero,      ///< an overlapping closed contour, fill rule nonzero
  overlap_evenodd,      ///< an overlapping closed contour, fill rule evenodd
};
inline constexpr DefectKind kAllDefectKinds[] = {
    DefectKind::point_curve,        DefectKind::irregular_start,     DefectKind::irregular_end,
    DefectKind::duplicate,          DefectKind::reversed_duplicate,  DefectKind::collinear_overlap,
    DefectKind::crossing_exact,     DefectKind::crossing_irrational, DefectKind::zero_angle,
    DefectKind::overlap_nonzero,    DefectKind::overlap_evenodd};
const char* to_string(DefectKind k);
/// The clean-up log kinds (clean/) that repair (or reject) the defect.
std::vector<std::string> expected_log_kinds(DefectKind k);

struct Defect {
  DefectKind kind;
  std::size_t curve = 0;             ///< the injected (or changed) curve's position in the written file
  std::vector<std::size_t> curves;   ///< every curve the defect added or changed (the contour's four lines)
  long target = -1;                  ///< the base curve it is made from / crosses / touches, or -1
  std::string parameters;            ///< what was done, in words with exact numbers
};

struct MessyInstance {
  std::string name;                  ///< e.g. "clipart-like_0007"
  std::string base;                  ///< the ABCD member it starts from ("A", "B", "C" or "D")
  CurveSet set;                      ///< the messy curves (fails BG Sec. 3.1 by design)
  FillRule rule = FillRule::nonzero;
  std::vector<Defect> defects;
};

/// Instance `index` of `bguard gen clipart-like` (deterministic in seed and
/// index): an ABCD instance (member index % 4, --count-many curves per
/// member default) with `defects_per_instance` defects, the kinds cycling
/// through kAllDefectKinds so that every kind occurs among any 11
/// consecutive instances. `only` (when set) injects that kind only.
MessyInstance generate_messy_instance(std::uint64_t seed, std::size_t index, std::size_t curves = 0,
                                      const DefectKind* only = nullptr);

/// Writes `count` instances and manifest.json (bguard-clipart-like-manifest:
/// every defect with instance, curve, kind and parameters).
WriteSummary write_clipart_like(std::uint64_t seed, std::size_t count, std::size_t curves, const std::string& out_dir,
                                int jobs);

}  // namespace bguard::gen
