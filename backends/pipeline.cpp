#include "backends/pipeline.hpp"

#include <bit>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <unordered_map>

#include "backends/bisect_until_guardable.hpp"
#include "backends/construction_bg.hpp"
#include "backends/construction_rbg.hpp"
#include "backends/domain_sides.hpp"
#include "backends/element_fallback.hpp"
#include "backends/flip_double_guard_triangles.hpp"
#include "backends/net_sectors.hpp"
#include "backends/resolve_envelope_conflicts.hpp"
#include "backends/short_choices.hpp"
#include "backends/straight_element.hpp"
#include "core/memory_budget.hpp"
#include "backends/triangulate_domain.hpp"
#include "core/input_checks.hpp"

namespace bguard {

const char* step_name(Step s) {
  switch (s) {
    case Step::input: return "input";
    case Step::bisect_until_guardable: return "step1_bisect_until_guardable";
    case Step::resolve_envelope_conflicts: return "step2_resolve_envelope_conflicts";
    case Step::triangulate: return "step3_triangulate";
    case Step::curved_elements: return "step4_curved_elements";
    case Step::straight_elements: return "step5_straight_elements";
    case Step::optimize: return "step6_optimize";
  }
  return "?";
}

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string curve_label(const CurveSet& set, std::size_t k) {
  std::string s = "curve " + std::to_string(k);
  if (set.curves[k].id != std::to_string(k)) s += " (id \"" + set.curves[k].id + "\")";
  return s;
}

template <Backend B, class C>
class Mesher {
 public:
  using FT = typename B::FT;
  using MFT = typename B::MeshFT;  // the finished mesh's numbers
  using V = Vec2<FT>;

  Mesher(const CurveSet& set, const PipelineOptions& opt) : set_(set), opt_(opt) {}

  /// The pipeline as a list of named stages (BG Sec. 3.4 steps 1-5), each
  /// timed and counted as its own StageStats; a later stage (optimisation)
  /// appends itself here.
  PipelineResult<MFT> run() {
    const auto t_all = Clock::now();
    predicate_stats() = {};
    res_.stats.input_curves = set_.curves.size();
    res_.construction = C::id;
    struct StageFn {
      const char* key;
      Step step;
      bool (Mesher::*fn)();
    };
    static constexpr StageFn kStages[] = {{"input_checks", Step::input, &Mesher::prepare},
                                          {"step1", Step::bisect_until_guardable, &Mesher::step1},
                                          {"step2", Step::resolve_envelope_conflicts, &Mesher::step2},
                                          {"step3", Step::triangulate, &Mesher::step3},
                                          {"step4", Step::curved_elements, &Mesher::step4},
                                          {"step5", Step::straight_elements, &Mesher::step5}};
    try {
      bool ok = true;
      auto run_stage = [&](const StageFn& st) {
        current_ = st.step;
        stage_ = &res_.stats.stage(st.key);
        const PredicateStats before = predicate_stats();
        const FallbackStats fb_before = fallback_stats();
        const auto t0 = Clock::now();
        ok = (this->*st.fn)();
        stage_->ms += ms_since(t0);  // a retried stage (below) counts both runs' time
        stage_->predicates.invocations += predicate_stats().invocations - before.invocations;
        stage_->predicates.exact_fallbacks += predicate_stats().exact_fallbacks - before.exact_fallbacks;
        count_constructions(fb_before);
      };
      for (const StageFn& st : kStages) {
        run_stage(st);
        if (!ok) break;
      }
      // Float backend, step (5) failed: a straight triangle's net, even built
      // exactly and rounded to nearest, is certified irregular (a sliver
      // thinner than the doubles' spacing at its far end, BG Fig. 19). BG
      // Sec. 3.4 (3) allows any triangulation of the straight region that
      // keeps the guarding triangles, so steps (3)-(5) run again with step
      // (3) refined (Ruppert, guard edges protected): first only around the
      // failed triangles, then everywhere. The mesh fails only if that fails
      // too (issue 11: fail only where no double mesh was found).
      if constexpr (std::is_same_v<FT, double>)
        for (int attempt = 1; !ok && attempt <= 2 && retry_with_refinement(attempt); ++attempt)
          for (std::size_t k = 3; k < std::size(kStages); ++k) {
            run_stage(kStages[k]);
            if (!ok) break;
          }
      if (ok) {
        res_.ok = true;
        assemble();
      }
    } catch (const std::exception& e) {
      // Non-finite float constructions reach the predicates as exceptions:
      // the step that was running fails, with the reason.
      fail(current_, std::string("numerical failure: ") + e.what());
    }
    res_.stats.predicates = predicate_stats();
    res_.stats.ms_total = ms_since(t_all);
    res_.stats.degree = degree_;
    return std::move(res_);
  }

 private:
  bool fail(Step s, std::string why) {
    res_.ok = false;
    res_.failed_step = s;
    res_.reason = std::move(why);
    return false;
  }

  /// The float backend's exact constructions during the stage (float_fallback.hpp),
  /// as stage counters beside the predicates' exact fallbacks.
  void count_constructions(const FallbackStats& before) {
    if constexpr (std::is_same_v<FT, double>) {
      if (current_ == Step::input) return;
      const FallbackStats& now = fallback_stats();
      stage_->count("exact_intersections") = now.intersections - before.intersections;
      if (current_ <= Step::resolve_envelope_conflicts) stage_->count("exact_guards") = now.guards - before.guards;
      if (current_ >= Step::curved_elements) {
        stage_->count("exact_nets") = now.nets - before.nets;
        stage_->count("det_certified_nets") = now.det_certified - before.det_certified;
      }
    }
  }

  /// Prepares the step-5 retry `attempt` (1: refine around the failed
  /// straight triangles, 2: refine everywhere): false when there is none to
  /// make (another step failed, or no self-check; a requested refinement,
  /// --step3 cdt, already ran with the user's criteria). Steps (3)-(5)
  /// start again from the pieces of step (2).
  bool retry_with_refinement(int attempt) {
    if (res_.failed_step != Step::straight_elements || !self_check_ || failed_straight_boxes_.empty() ||
        opt_.step3.refine)
      return false;
    if (first_failure_.empty()) first_failure_ = res_.reason;
    // The retried stages' counters describe the run that is kept; their
    // times add up both (run()).
    const std::size_t failed = res_.stats.count("step5", "failed_straight_before_retry") + failed_straight_boxes_.size();
    for (const char* k : {"step3", "step4", "step5"}) res_.stats.stage(k).counts.clear();
    res_.stats.stage("step3").count("refinement_retries") = std::size_t(attempt);
    res_.stats.stage("step5").count("failed_straight_before_retry") = failed;
    retry_regions_ = attempt == 1 ? std::move(failed_straight_boxes_) : std::vector<ExactBox>{};
    failed_straight_boxes_.clear();
    vertices_.clear();
    vertex_index_.clear();
    guards_.clear();
    guard_edges_.clear();
    edge_points_.clear();
    straight_.clear();
    curved_nets_.clear();
    straight_nets_.clear();
    curved_weights_.clear();
    res_.ok = false;
    res_.reason.clear();
    return true;
  }

  // --- input: format constraints of the polynomial pipeline, Sec. 3.1 checks, domain sides
  bool prepare() {
    for (std::size_t k = 0; k < set_.curves.size(); ++k)
      if (!set_.curves[k].is_polynomial()) {
        if (!is_rational_construction(C::id))
          return fail(Step::input, curve_label(set_, k) + ": is a rational curve (non-constant weights); construction " +
                                       to_string(C::id) + " (BG 2020) meshes polynomial curves only: use " +
                                       "--construction rbg, rbg-conepair, rbg-visibility or auto");
        rational_ = true;
      }
    if (opt_.check_input) {
      const InputCheckResult chk = check_input_assumptions(set_);
      if (!chk.ok()) {
        std::string why = chk.violations.front().message;
        if (chk.violations.size() > 1) why += " (and " + std::to_string(chk.violations.size() - 1) + " more violations)";
        return fail(Step::input, why);
      }
    }
    // Rational meshes are one order higher: every rational piece is written
    // in its unit-end-weight form (core/rational_bezier.hpp, the exact
    // replacement of RBG Lemma 1), polynomial curves are elevated to match.
    degree_ = int(set_.max_degree()) + (rational_ ? 1 : 0);
    exact_curves_.reserve(set_.curves.size());
    hom_curves_.resize(set_.curves.size());
    exact_forms_.resize(set_.curves.size());
    integral_curves_.resize(set_.curves.size());
    for (std::size_t k = 0; k < set_.curves.size(); ++k) {
      const InputCurve& c = set_.curves[k];
      if (c.is_polynomial()) {
        exact_curves_.push_back(elevate_to(restrict_to(c.poles, c.t_start, c.t_end), std::size_t(degree_)));
      } else {
        hom_curves_[k] = restrict_to(elevate_to(homogeneous(c), set_.max_degree()), c.t_start, c.t_end);
        // The form from integer homogeneous points (one reduction per number,
        // not one per operation): the same rationals, a tenth of rbg/float's
        // instructions on rational D before (issue 9).
        integral_curves_[k] = integral(*hom_curves_[k]);
        exact_forms_[k] = unit_end_weight_form(*integral_curves_[k]);
        exact_curves_.push_back(exact_forms_[k].p);
      }
    }
    const DomainMode requested = opt_.domain != DomainMode::auto_detect ? opt_.domain : set_.domain;
    sides_ = decide_domain_sides(set_, exact_curves_, requested, &hom_curves_);
    if (!sides_.error.empty())
      return fail(Step::input, (sides_.error_curve >= 0 ? curve_label(set_, std::size_t(sides_.error_curve)) + ": " : "") +
                                   sides_.error);
    res_.domain = sides_.mode;
    ctx_.mu = B::from_rational(opt_.mu);
    ctx_.o_point = opt_.o_point;
    ctx_.short_choices = opt_.short_choices;
    self_check_ = opt_.self_check == SelfCheck::always ||
                  (opt_.self_check == SelfCheck::automatic && !is_exact_number_v<FT>);
    return true;
  }

  // --- step (1)
  bool step1() {
    std::vector<Piece<B>> roots(exact_curves_.size());
    CurveSet as_rounded = set_;  // the input as the backend's numbers hold it
    bool rounded = false;
    for (std::size_t k = 0; k < exact_curves_.size(); ++k) {
      InputCurve& r = as_rounded.curves[k];
      r.weights.clear();
      if (hom_curves_[k]) {
        roots[k].hom = std::move(integral_curves_[k]);
        set_rational_form(roots[k], exact_forms_[k]);
        for (std::size_t i = 0; i < roots[k].w.size(); ++i) {
          r.weights.push_back(B::to_rational(roots[k].w[i]));
          rounded = rounded || r.weights.back() != exact_forms_[k].w[i];
        }
      } else {
        roots[k].c = B::curve_points(exact_curves_[k], roots[k].companion);
      }
      r.poles.clear();
      for (const auto& p : roots[k].c) r.poles.push_back({B::to_rational(p.x), B::to_rational(p.y)});
      r.t_start = 0;
      r.t_end = 1;
      rounded = rounded || r.poles != exact_curves_[k];
    }
    // A backend that rounds the input (float: "p/q" coordinates, crops,
    // elevated mixed degrees) may round two valid curves into touching ones;
    // then no bisection separates their envelopes. Check the rounded curves
    // with the same exact Sec. 3.1 checks and fail at once, naming them.
    if (rounded && opt_.check_input) {
      const CurveSet& r = as_rounded;
      const InputCheckResult chk = check_input_assumptions(r);
      if (!chk.ok())
        return fail(Step::bisect_until_guardable,
                    std::string("rounded to the ") + B::name + " backend's numbers, the input violates BG Sec. 3.1: " +
                        chk.violations.front().message + " (the exact backend meshes it as given)");
    }
    for (std::size_t k = 0; k < exact_curves_.size(); ++k) {
      Piece<B>& root = roots[k];
      root.curve = k;
      root.s0 = set_.curves[k].t_start;
      root.s1 = set_.curves[k].t_end;
      root.guard_left = sides_.sides[k].left;
      root.guard_right = sides_.sides[k].right;
      const std::size_t first = pieces_.size();
      count_fallbacks();
      if (std::string err = bisect_until_guardable<B, C>(root, ctx_, opt_, pieces_, stage_->count("bisections"));
          !err.empty())
        return fail(Step::bisect_until_guardable, curve_label(set_, k) + ": " + err);
      // The initial width w_hat (Sec. 3.2) is each guardable curve's width as
      // step (2) starts; it stays fixed under the bisections of step (2).
      for (std::size_t i = first; i < pieces_.size(); ++i) {
        Piece<B>& p = pieces_[i];
        p.w_hat = B::norm(p.c.front() - p.c.back());
        res_.stats.max_depth = std::max(res_.stats.max_depth, p.depth);
        std::string measured;
        ctx_.failure = &measured;
        const bool guarded = C::make_guarded(p, ctx_);
        ctx_.failure = nullptr;
        if (!guarded)
          return fail(Step::bisect_until_guardable,
                      curve_label(set_, k) + ": the guard construction on [" + rational_to_string(p.s0) + ", " +
                          rational_to_string(p.s1) + "] degenerated: " +
                          (measured.empty() ? std::string("the element placement is empty") : measured));
      }
    }
    stage_->count("pieces") = pieces_.size();
    return true;
  }

  /// RBG App. A placements that are Sec. 3.3's are counted in the current
  /// stage (rbg_appendix_placement.hpp).
  void count_fallbacks() {
    if constexpr (C::id == ConstructionId::rbg_conepair || C::id == ConstructionId::rbg_visibility)
    {
      ctx_.sec33_placements = &stage_->count("sec33_placements");
      ctx_.appendix_uncertified_placements = &stage_->count("appendix_uncertified_placements");
      if constexpr (!std::is_same_v<B, ExactBackend>)
        ctx_.appendix_exact_placements = &stage_->count("appendix_exact_placements");
    }
  }

  // --- step (2)
  bool step2() {
    count_fallbacks();
    if (std::string err = resolve_envelope_conflicts<B, C>(pieces_, ctx_, opt_, *stage_, res_.stats.max_depth);
        !err.empty())
      return fail(Step::resolve_envelope_conflicts, err);
    res_.stats.pieces = pieces_.size();
    stage_->count("pieces") = pieces_.size();
    return true;
  }

  std::size_t vertex_id(const V& p) {
    auto [it, inserted] = vertex_index_.try_emplace(p, vertices_.size());
    if (inserted) vertices_.push_back(p);
    return it->second;
  }

  static std::pair<std::size_t, std::size_t> key(std::size_t a, std::size_t b) { return {std::min(a, b), std::max(a, b)}; }

  // --- step (3)
  bool step3() {
    std::size_t& splits = stage_->count("split_triangles");
    std::vector<std::pair<std::size_t, std::size_t>> constraints;
    for (std::size_t i = 0; i < pieces_.size(); ++i) {
      const Piece<B>& p = pieces_[i];
      const std::size_t a = vertex_id(p.c.front()), b = vertex_id(p.c.back());
      for (int side = 0; side < 2; ++side) {
        if (!(side == 0 ? p.guard_left : p.guard_right)) continue;
        const std::size_t o = vertex_id(p.tip[std::size_t(side)]);
        // Guarding triangle, counter-clockwise: left (p_0, p_n, o_l), right (p_n, p_0, o_r).
        guards_.push_back(GuardTri{i, side, side == 0 ? a : b, side == 0 ? b : a, o});
        constraints.push_back({a, o});
        constraints.push_back({o, b});
        guard_edges_.insert(key(a, o));
        guard_edges_.insert(key(o, b));
      }
    }
    const std::size_t guard_count = constraints.size();
    if (sides_.mode == DomainMode::bbox) {
      // A rectangle strictly around all envelopes, 10% margin.
      V lo = pieces_.front().envelope[0], hi = lo;
      for (const auto& p : pieces_)
        for (const V& v : p.envelope) {
          if (B::compare(v.x, lo.x) < 0) lo.x = v.x;
          if (B::compare(v.y, lo.y) < 0) lo.y = v.y;
          if (B::compare(v.x, hi.x) > 0) hi.x = v.x;
          if (B::compare(v.y, hi.y) > 0) hi.y = v.y;
        }
      FT size = hi.x - lo.x;
      if (B::compare(hi.y - lo.y, size) > 0) size = hi.y - lo.y;
      const FT margin = size / FT(10);
      rect_ = {V(FT(lo.x - margin), FT(lo.y - margin)), V(FT(hi.x + margin), FT(hi.y + margin))};
      if constexpr (is_exact_number_v<FT>) if (opt_.short_choices) {
        // Any rectangle strictly around the envelopes will do: the simplest
        // rationals between 5% and 10% margin (issue 10: short numbers).
        const FT half = margin / FT(2);
        rect_ = {V(B::between(rect_[0].x, FT(lo.x - half)), B::between(rect_[0].y, FT(lo.y - half))),
                 V(B::between(FT(hi.x + half), rect_[1].x), B::between(FT(hi.y + half), rect_[1].y))};
      }
      const std::size_t c0 = vertex_id(rect_[0]), c1 = vertex_id(V(rect_[1].x, rect_[0].y)), c2 = vertex_id(rect_[1]),
                        c3 = vertex_id(V(rect_[0].x, rect_[1].y));
      constraints.insert(constraints.end(), {{c0, c1}, {c1, c2}, {c2, c3}, {c3, c0}});
    }
    DomainTriangulation tri;
    const bool refine = opt_.step3.refine || retry_regions_.has_value();
    if (!refine) {
      tri = triangulate_domain<B>(vertices_, constraints);
    } else {
      // Delaunay refinement of the straight region (issue 12): BG Sec. 3.4
      // (3) asks only for a triangulation that keeps the guarding triangles;
      // with an angle criterion no long sliver runs from a sharp corner to
      // the rectangle (Fig. 19's float failure was such a sliver, thinner
      // than an ulp at its far end).
      Step3Refinement crit;
      const double rad = opt_.step3.angle_degrees() * std::numbers::pi / 180;
      crit.min_sin2 = rational_from_double(std::sin(rad) * std::sin(rad));  // the exact bound is this rational
      const Rational size = opt_.step3.size_value();
      crit.max_edge2 = size * size;
      crit.guard_constraints = guard_count;  // the rectangle's sides come after the guard edges
      crit.max_points = opt_.max_pieces;
      crit.short_points = opt_.short_choices;
      if (retry_regions_) crit.regions = *retry_regions_;  // empty: everywhere
      const std::size_t before = vertices_.size();
      tri = refine_domain<B>(vertices_, constraints, crit);
      for (std::size_t i = before; i < vertices_.size(); ++i) vertex_index_.emplace(vertices_[i], i);
      const RefinementCounts& rc = tri.refinement;
      stage_->count("steiner_points") = rc.steiner_points;
      stage_->count("rectangle_splits") = rc.rectangle_splits;
      stage_->count("refused_guard") = rc.refused_guard;
      if constexpr (std::is_same_v<FT, double>) stage_->count("refused_rounding") = rc.refused_rounding;
      stage_->count("refused_unreached") = rc.refused_unreached;
      stage_->count("bad_triangles_left") = rc.bad_left;
    }
    if (!tri.error.empty()) return fail(Step::triangulate, tri.error);
    // A triangle edge-adjacent to two guarding triangles is fixed by a flip
    // where its neighbour allows (flip_double_guard_triangles.hpp: two
    // elements fewer than a split). Not after a refinement, whose
    // triangles keep their angle criterion.
    if (!refine)
      stage_->count("flipped_triangles") = flip_double_guard_triangles<B>(tri.faces, vertices_, guard_edges_);
    // Split the remaining triangles edge-adjacent to two (or three) guarding
    // triangles at their centroid, so every straight triangle touches at most one (Sec. 3.4 (3)).
    for (const auto& f : tri.faces) {
      int g = 0;
      for (int e = 0; e < 3; ++e) g += guard_edges_.count(key(f[e], f[(e + 1) % 3])) ? 1 : 0;
      if (g < 2) {
        straight_.push_back(f);
        continue;
      }
      const V& a = vertices_[f[0]];
      const V& b = vertices_[f[1]];
      const V& c = vertices_[f[2]];
      V m{FT((FT(a.x + b.x) + c.x) / FT(3)), FT((FT(a.y + b.y) + c.y) / FT(3))};
      if constexpr (is_exact_number_v<FT>) if (opt_.short_choices) m = short_split_point(a, b, c, std::move(m));
      const std::size_t before = vertices_.size();
      const std::size_t mi = vertex_id(m);
      if (mi < before) return fail(Step::triangulate, "centroid of a split triangle coincides with a vertex (rounding)");
      straight_.push_back({f[0], f[1], mi});
      straight_.push_back({f[1], f[2], mi});
      straight_.push_back({f[2], f[0], mi});
      ++splits;
    }
    stage_->count("triangles") = tri.faces.size();
    return true;
  }

  /// Exact backend: the split point of Sec. 3.4 (3) can be any point
  /// strictly inside the triangle (it only has to make three positively
  /// oriented triangles): the centroid rounded to a dyadic grid finer than a
  /// quarter of the triangle's inradius, if that point is strictly inside
  /// (decided exactly) and shorter; else the centroid (issue 10).
  static V short_split_point(const V& a, const V& b, const V& c, V m) {
    using namespace short_choice;
    const double ax = to_double(a.x), ay = to_double(a.y), bx = to_double(b.x), by = to_double(b.y),
                 cx = to_double(c.x), cy = to_double(c.y);
    const double area2 = std::abs((bx - ax) * (cy - ay) - (by - ay) * (cx - ax));
    const double perimeter = std::hypot(bx - ax, by - ay) + std::hypot(cx - bx, cy - by) + std::hypot(ax - cx, ay - cy);
    const auto k = grid_for(area2 / perimeter / 4);  // inradius = 2 area / perimeter
    if (!k) return m;
    V r = round_dyadic(m, *k);
    if (bits(r) >= bits(m)) return m;
    if (B::orientation(a, b, r) > 0 && B::orientation(b, c, r) > 0 && B::orientation(c, a, r) > 0) return r;
    return m;
  }

  /// Edge control points of mesh edge (u -> v), n+1 points; stored once per
  /// undirected edge in direction min -> max.
  void store_edge(std::size_t u, std::size_t v, std::vector<V> pts) {
    if (u > v) {
      std::reverse(pts.begin(), pts.end());
      std::swap(u, v);
    }
    edge_points_.emplace(std::make_pair(u, v), std::move(pts));
  }
  const std::vector<V>& edge(std::size_t u, std::size_t v, bool& reversed_out) {
    reversed_out = u > v;
    auto it = edge_points_.find(key(u, v));
    if (it == edge_points_.end()) {  // an edge between straight triangles: uniform (linear) points
      const V& a = vertices_[std::min(u, v)];
      const V& b = vertices_[std::max(u, v)];
      it = edge_points_.emplace(key(u, v), linear_edge<B>(a, b, degree_)).first;
    }
    return it->second;
  }

  /// The exact bounding box of a triangle's corners.
  ExactBox box_of(const std::array<std::size_t, 3>& f) const {
    auto q = [&](std::size_t i) { return Vec2<Rational>{B::to_rational(vertices_[i].x), B::to_rational(vertices_[i].y)}; };
    return exact_box(q(f[0]), q(f[1]), q(f[2]));
  }

  /// A straight element's interior points (straight_element.hpp).
  void straight_interior(const std::array<std::size_t, 3>& f, V* net) {
    straight_element_interior<B>(vertices_[f[0]], vertices_[f[1]], vertices_[f[2]], degree_, net);
  }

  // --- step (4)
  bool step4() {
    ctx_.sec33_placements = nullptr;  // step 4 rebuilds the placements step 1-2 counted
    ctx_.appendix_exact_placements = nullptr;
    ctx_.appendix_uncertified_placements = nullptr;
    const int n = degree_;
    const std::size_t m = triangle_point_count(n);
    curved_nets_.resize(guards_.size() * m);
    if (rational_) curved_weights_.resize(guards_.size() * m);
    for (std::size_t g = 0; g < guards_.size(); ++g) {
      if (memory_.exceeded()) return fail(Step::curved_elements, memory_.reason());
      const GuardTri& gt = guards_[g];
      const Piece<B>& p = pieces_[gt.piece];
      V* net = &curved_nets_[g * m];
      std::string why =
          C::element(p, gt.side, ctx_, net, rational_ ? &curved_weights_[g * m] : nullptr, self_check_);
      if constexpr (std::is_same_v<FT, double>)
        if (!why.empty() && self_check_)  // the certified path (element_fallback.hpp)
          why = exact_curved_element<C>(p, gt.side, ctx_, net, rational_ ? &curved_weights_[g * m] : nullptr, n);
      if (!why.empty())
        return fail(Step::curved_elements, curve_label(set_, p.curve) + ": guarding triangle on [" +
                                               rational_to_string(p.s0) + ", " + rational_to_string(p.s1) + "] (" +
                                               (gt.side == 0 ? "left" : "right") + " side) " + why);
      // Straight edges b->c (p_n -> o) and c->a (o -> p_0), shared with straight triangles.
      std::vector<V> bc, ca;
      for (int t = 0; t <= n; ++t) {
        bc.push_back(net[bernstein_index(n, 0, n - t)]);
        ca.push_back(net[bernstein_index(n, t, 0)]);
      }
      store_edge(gt.b, gt.o, std::move(bc));
      store_edge(gt.o, gt.a, std::move(ca));
    }
    res_.stats.curved_elements = guards_.size();
    stage_->count("elements") = guards_.size();
    return true;
  }

  // --- step (5)
  bool step5() {
    const int n = degree_;
    const std::size_t m = triangle_point_count(n);
    straight_nets_.resize(straight_.size() * m);
    for (std::size_t s = 0; s < straight_.size(); ++s) {
      if (memory_.exceeded()) return fail(Step::straight_elements, memory_.reason());
      auto& f = straight_[s];
      // Rotate so that the guard edge, if any, is (a, b).
      for (int r = 0; r < 3; ++r) {
        if (guard_edges_.count(key(f[0], f[1]))) break;
        std::rotate(f.begin(), f.begin() + 1, f.end());
      }
      V* net = &straight_nets_[s * m];
      // Edges a->b (i from n down: layout (n-t, t, 0)), b->c ((0, n-t, t)), c->a ((t, 0, n-t)).
      for (int e = 0; e < 3; ++e) {
        bool rev = false;
        const auto& pts = edge(f[e], f[(e + 1) % 3], rev);
        for (int t = 0; t <= n; ++t) {
          const V& v = pts[rev ? n - t : t];
          const int i = e == 0 ? n - t : (e == 1 ? 0 : t);
          const int j = e == 0 ? t : (e == 1 ? n - t : 0);
          net[bernstein_index(n, i, j)] = v;
        }
      }
      straight_interior(f, net);
      if (self_check_ && !satisfies_prop39<B>(net, n)) {
        std::string why = "its net violates the Prop. 3.9 premise";
        if constexpr (std::is_same_v<FT, double>)  // the certified path (element_fallback.hpp)
          why = exact_straight_element(vertices_[f[0]], vertices_[f[1]], vertices_[f[2]], n, net);
        if (!why.empty()) {
          // Every failed triangle is recorded (its box is where a retry
          // refines step 3); the first one is the message.
          if (failed_straight_boxes_.empty())
            fail(Step::straight_elements,
                 "straight triangle " + std::to_string(s) + " with corners " +
                     float_fallback::point_string(convert<double>(vertices_[f[0]])) + ", " +
                     float_fallback::point_string(convert<double>(vertices_[f[1]])) + ", " +
                     float_fallback::point_string(convert<double>(vertices_[f[2]])) + ": " + why);
          failed_straight_boxes_.push_back(box_of(f));
        }
      }
    }
    if (!failed_straight_boxes_.empty()) {
      if (retry_regions_)
        res_.reason += std::string(" (after step 3 was refined ") +
                       (retry_regions_->empty() ? "everywhere" : "around the failed triangles") +
                       "; before that: " + first_failure_ + ")";
      return false;
    }
    res_.stats.straight_elements = straight_.size();
    stage_->count("elements") = straight_.size();
    return true;
  }

  void assemble() {
    Mesh<MFT>& mesh = res_.mesh;
    mesh.degree = degree_;
    mesh.domain = sides_.mode;
    // The backend's working numbers become the mesh's (B::to_mesh): the
    // exact backend's inline rationals become GMP rationals here, once.
    // Converted in place (B::to_mesh into the vector's new element): a
    // returned GMP temporary would cost an allocation per move.
    auto point = [](V& v) -> Vec2<MFT> {
      if constexpr (std::is_same_v<MFT, FT>) return std::move(v);
      else return {B::to_mesh(v.x), B::to_mesh(v.y)};
    };
    auto put = [](std::vector<Vec2<MFT>>& out, V& v) {
      if constexpr (std::is_same_v<MFT, FT>) {
        out.push_back(std::move(v));
      } else {
        Vec2<MFT>& dst = out.emplace_back();
        B::to_mesh(v.x, dst.x);
        B::to_mesh(v.y, dst.y);
      }
    };
    auto number = [](const FT& v) -> MFT { return B::to_mesh(v); };
    if (sides_.mode == DomainMode::bbox) mesh.rectangle = {point(rect_[0]), point(rect_[1])};
    mesh.vertices.reserve(vertices_.size());
    for (V& v : vertices_) put(mesh.vertices, v);
    vertices_.clear();
    const std::size_t m = triangle_point_count(degree_);
    mesh.triangles.reserve(guards_.size() + straight_.size());
    mesh.control_points.reserve((guards_.size() + straight_.size()) * m);
    // CurveEdge's GMP members have no noexcept moves: a growing vector would
    // copy them all (callgrind: 2 % of exact D 1,000's pipeline).
    mesh.curve_edges.reserve(guards_.size());
    for (std::size_t g = 0; g < guards_.size(); ++g) {
      const GuardTri& gt = guards_[g];
      const Piece<B>& p = pieces_[gt.piece];
      mesh.triangles.push_back({std::int64_t(gt.a), std::int64_t(gt.b), std::int64_t(gt.o)});
      mesh.curved.push_back(1);
      for (std::size_t k = g * m; k < (g + 1) * m; ++k) put(mesh.control_points, curved_nets_[k]);
      if (rational_)
        for (std::size_t k = g * m; k < (g + 1) * m; ++k) mesh.weights.push_back(number(curved_weights_[k]));
      CurveEdge& ce = mesh.curve_edges.emplace_back();
      ce.triangle = std::int64_t(g);
      ce.edge = 0;
      ce.curve = std::int64_t(p.curve);
      ce.t0 = gt.side == 0 ? p.s0 : p.s1;
      ce.t1 = gt.side == 0 ? p.s1 : p.s0;
    }
    for (std::size_t s = 0; s < straight_.size(); ++s) {
      const auto& f = straight_[s];
      mesh.triangles.push_back({std::int64_t(f[0]), std::int64_t(f[1]), std::int64_t(f[2])});
      mesh.curved.push_back(0);
      for (std::size_t k = s * m; k < (s + 1) * m; ++k) put(mesh.control_points, straight_nets_[k]);
      if (rational_) mesh.weights.insert(mesh.weights.end(), m, MFT(1));  // RBG Sec. 4: unit weights
    }
    res_.stats.vertices = mesh.vertices.size();
    count_number_sizes(mesh);
  }

  /// PipelineStats::numbers of the written mesh (every coordinate and weight).
  void count_number_sizes(const Mesh<MFT>& mesh) {
    auto& n = res_.stats.numbers;
    n = {};
    auto add_bits = [&n](std::size_t nb, std::size_t db) {
      ++n.count;
      n.numerator_bits_total += nb, n.denominator_bits_total += db;
      n.numerator_bits_max = std::max(n.numerator_bits_max, nb);
      n.denominator_bits_max = std::max(n.denominator_bits_max, db);
    };
    if constexpr (std::is_same_v<FT, InlineRational>) {
      // The working nets hold the mesh's values (assemble() copied them):
      // their sizes without GMP (mpz_sizeinbase on every mesh number was 1.3 %
      // of exact D 1,000's pipeline in callgrind). The same numbers counted:
      // the curved nets, the straight nets, then the weights.
      (void)mesh;
      const std::size_t m = triangle_point_count(degree_);
      auto add = [&](const FT& v) { add_bits(v.numerator_bits(), v.denominator_bits()); };
      for (std::size_t k = 0; k < guards_.size() * m; ++k) add(curved_nets_[k].x), add(curved_nets_[k].y);
      for (std::size_t k = 0; k < straight_.size() * m; ++k) add(straight_nets_[k].x), add(straight_nets_[k].y);
      if (rational_) {
        for (std::size_t k = 0; k < guards_.size() * m; ++k) add(curved_weights_[k]);
        for (std::size_t k = 0; k < straight_.size() * m; ++k) add_bits(1, 1);  // the unit weights: 1 / 1
      }
      return;
    }
    auto add = [&add_bits](const MFT& v) {
      std::size_t nb, db;
      if constexpr (std::is_same_v<MFT, Rational>) {
        nb = sgn(v) == 0 ? 0 : mpz_sizeinbase(v.get_num_mpz_t(), 2);
        db = mpz_sizeinbase(v.get_den_mpz_t(), 2);
      } else {
        // v = m 2^e with m odd: |m| has nb bits, the denominator 2^-e (e < 0)
        // has 1 - e bits. Read from the IEEE fields (frexp/ldexp calls were a
        // tenth of rbg/float's pipeline on rational C).
        if (v == 0 || !std::isfinite(v)) {
          nb = 0, db = 1;
        } else {
          const auto bits = std::bit_cast<std::uint64_t>(v);
          const int field = int((bits >> 52) & 0x7ff);
          std::uint64_t mi = bits & ((std::uint64_t(1) << 52) - 1);
          long e = -1074;  // subnormal: mi 2^-1074
          if (field != 0) mi |= std::uint64_t(1) << 52, e = long(field) - 1075;
          const int tz = std::countr_zero(mi);  // mi > 0: strip its trailing zeros at once
          mi >>= tz, e += tz;
          nb = std::size_t(std::bit_width(mi)) + (e > 0 ? std::size_t(e) : 0);
          db = e < 0 ? std::size_t(1 - e) : 1;
        }
      }
      add_bits(nb, db);
    };
    for (const auto& p : mesh.control_points) add(p.x), add(p.y);
    for (const auto& w : mesh.weights) add(w);
  }

  struct GuardTri {
    std::size_t piece;
    int side;  // 0 left, 1 right
    std::size_t a, b, o;
  };

  const CurveSet& set_;
  const PipelineOptions& opt_;
  MemoryBudget memory_{opt_.max_memory};
  Step current_ = Step::input;  ///< the step running, for failures raised as exceptions
  PipelineResult<MFT> res_;
  int degree_ = 1;
  bool rational_ = false;  ///< any rational input curve: a rational mesh of order n_max + 1
  ConstructionContext<B> ctx_;
  StageStats* stage_ = nullptr;  ///< the running stage's figures
  bool self_check_ = true;
  std::vector<Poly<Rational>> exact_curves_;  ///< per curve: the exact (element-form) control points
  std::vector<std::optional<HomogeneousCurve>> hom_curves_;  ///< rational curves: exact homogeneous restriction
  std::vector<std::optional<IntegralHomogeneousCurve>> integral_curves_;  ///< the same, integer homogeneous (moved into step 1's roots)
  std::vector<RationalPoly<Rational>> exact_forms_;  ///< rational curves: its unit-end-weight form (points = exact_curves_)
  DomainSides sides_;
  std::vector<Piece<B>> pieces_;
  std::vector<V> vertices_;
  /// Hashes a point's exact value (a lookup per guard corner in step 3: an
  /// ordered map compared rationals, 1.5 % of exact D 1,000 in callgrind).
  struct PointHash {
    static std::size_t of(double v) { return std::hash<double>{}(v); }  // +0 and -0 alike, as ==
    static std::size_t of(const InlineRational& v) { return v.hash(); }
    std::size_t operator()(const V& p) const { return of(p.x) * 0x9E3779B97F4A7C15ull ^ of(p.y); }
  };
  std::unordered_map<V, std::size_t, PointHash> vertex_index_;
  std::vector<GuardTri> guards_;
  std::set<std::pair<std::size_t, std::size_t>> guard_edges_;
  std::map<std::pair<std::size_t, std::size_t>, std::vector<V>> edge_points_;
  std::vector<std::array<std::size_t, 3>> straight_;
  std::array<V, 2> rect_{};
  std::vector<V> curved_nets_, straight_nets_;
  std::vector<FT> curved_weights_;
  // The float backend's step-5 retry (retry_with_refinement).
  std::vector<ExactBox> failed_straight_boxes_;  ///< boxes of the straight triangles that failed
  /// Set while steps (3)-(5) are retried: where step (3) refines (empty: everywhere).
  std::optional<std::vector<ExactBox>> retry_regions_;
  std::string first_failure_;  ///< the first attempt's message, kept for the final one
};

}  // namespace

ConstructionId resolve_construction(ConstructionId requested, const CurveSet& input) {
  if (requested != ConstructionId::automatic) return requested;
  for (const auto& c : input.curves)
    if (!c.is_polynomial()) return ConstructionId::rbg;
  return ConstructionId::bg;
}

template <Backend B>
PipelineResult<typename B::MeshFT> run_pipeline(const CurveSet& input, const PipelineOptions& opt) {
  try {
    switch (resolve_construction(opt.construction, input)) {
      case ConstructionId::rbg:
        return Mesher<B, RbgConstruction<B>>(input, opt).run();
      case ConstructionId::rbg_conepair:
        return Mesher<B, RbgConstruction<B, ConstructionId::rbg_conepair>>(input, opt).run();
      case ConstructionId::rbg_visibility:
        return Mesher<B, RbgConstruction<B, ConstructionId::rbg_visibility>>(input, opt).run();
      default:
        return Mesher<B, BgConstruction<B>>(input, opt).run();
    }
  } catch (const std::exception& e) {
    PipelineResult<typename B::MeshFT> r;
    r.failed_step = Step::input;
    r.reason = std::string("internal error: ") + e.what();
    return r;
  }
}

template PipelineResult<Rational> run_pipeline<ExactBackend>(const CurveSet&, const PipelineOptions&);
template PipelineResult<double> run_pipeline<FloatBackend>(const CurveSet&, const PipelineOptions&);

}  // namespace bguard
