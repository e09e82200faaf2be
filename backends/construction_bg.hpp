// The `bg` construction: polynomial Bézier Guarding, BG 2020 Sec. 3.2-3.3.
// Guardability is Def. 3.1 (curve_axis.hpp), the guards and the four-corner
// envelope are make_guarded() (piece.hpp, Def. 3.3-3.5), the element net is
// Sec. 3.3.1 (curved_element.hpp), the self-check the Prop. 3.9 premise
// (net_sectors.hpp).
#pragma once

#include <string>

#include "backends/construction.hpp"
#include "backends/curved_element.hpp"
#include "backends/net_sectors.hpp"
#include "backends/short_curved_net.hpp"

namespace bguard {

template <Backend B>
struct BgConstruction {
  using FT = typename B::FT;
  static constexpr ConstructionId id = ConstructionId::bg;
  using Context = ConstructionContext<B>;

  static bool guardable(const Piece<B>& p, const Context&) { return curve_axis<B>(p.c).has_value(); }
  static bool make_guarded(Piece<B>& p, const Context& ctx) { return bguard::make_guarded(p, ctx.mu, ctx.failure, ctx.short_choices); }

  static std::string element(const Piece<B>& p, int side, const Context& ctx, Vec2<FT>* net, FT* weights,
                             bool self_check) {
    const int n = int(p.c.size()) - 1;
    // Exact backend: a short certified net (short_curved_net.hpp, issue 10),
    // else the paper's net with short row points (curved_element.hpp).
    if constexpr (std::is_same_v<B, ExactBackend>)
      if (ctx.short_choices && n >= 2) {
        const bool ok = side == 0 ? short_curved_element_net(p.c, p.left, net)
                                  : short_curved_element_net(reversed(p.c), p.right, net);
        if (ok) {
          if (weights)
            for (std::size_t k = 0; k < triangle_point_count(n); ++k) weights[k] = FT(1);
          return "";
        }
      }
    const RowPoints rows = is_exact_number_v<FT> && ctx.short_choices ? RowPoints::short_t : RowPoints::midpoint;
    const bool ok = side == 0 ? curved_element_net<B>(p.c, p.left, net, rows)
                              : curved_element_net<B>(reversed(p.c), p.right, net, rows);
    if (!ok)
      return "has a degenerate net construction: two of its lines are parallel, or the tip is not above the "
             "control polygon and r (Sec. 3.3.1)";
    if (self_check && !satisfies_prop39<B>(net, n)) return "violates the Prop. 3.9 premise";
    if (weights)
      for (std::size_t k = 0; k < triangle_point_count(n); ++k) weights[k] = FT(1);
    return "";
  }
};


}  // namespace bguard
