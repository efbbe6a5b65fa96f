// relief-exact's search: the first point where a ray meets the height field, found by descending the
// max-mip chain of max_mip_chain.h (Tevs, Ihrke & Seidel 2008, "Maximum mipmaps for fast, accurate,
// and scalable dynamic height field rendering"; Drobot 2009, "Quadtree displacement mapping with
// height blending"). Per lane, at its current level: a cell whose bound the ray does not reach is
// stepped over whole and the lane climbs a level; a cell it may hit makes it descend; at level 0 the
// hit is solved in closed form against the cell's bilinear patch (or flat texel) and polished by one
// Newton step. Lanes traverse independently: each has its own level and position, masks freeze the
// lanes that are done (they stop fetching: GatherGoingCells), and the loop ends when none is left.
//
// A ray is X(t) = X0 + t D in level-0 cell units with depth z(t) = z0 + t dz, t in [0, t_max]; it
// hits where z(t) >= d(X(t)). The view ray enters at the polygon (z0 = 0, dz = 1, D = -g, t = depth);
// the shadow ray leaves the hit towards the light (dz = -1) and is occluded if it hits at all.
//
// Step cap: after `step_cap` iterations a lane still searching gives up the hierarchy and finishes
// with a relief-style search from its last safe point (the traversal is conservative: the ray has not
// met the surface before t): `fallback_layers` linear steps over [t, t_max] on the level-0 surface,
// then `refine_steps` bisections. So no height map costs more than step_cap + fallback_layers +
// refine_steps fetches per pixel.
#if defined(KNURL_TECHNIQUES_HEIGHT_FIELD_TRAVERSAL_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_TECHNIQUES_HEIGHT_FIELD_TRAVERSAL_INL_H_
#undef KNURL_TECHNIQUES_HEIGHT_FIELD_TRAVERSAL_INL_H_
#else
#define KNURL_TECHNIQUES_HEIGHT_FIELD_TRAVERSAL_INL_H_
#endif

#include <algorithm>
#include <array>
#include <utility>

#include <hwy/highway.h>

#include "rasterizer/fragments-inl.h"
#include "techniques/height_search-inl.h"
#include "techniques/max_mip_chain.h"
#include "techniques/texture_sampler-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

#if HWY_TARGET != HWY_SCALAR

// A ray that has just stepped out of a cell sits on its boundary; it picks the cell it enters by
// looking this far past the boundary along the axis it crossed, in level-0 cells per cell of texture
// size: 2^-19 W is 16 float ulps at the 2W a ray reaches, and 1/512 texel at W = 1024. Only the cell
// choice moves: the new cell is tested from the ray's true position, so nothing in it is skipped.
constexpr float kCellNudgePerSize = 1.0f / 524288.0f;
// The shadow ray starts this far (in depth) above the hit, so the surface it leaves does not occlude
// it: a quarter of one 8-bit height step.
constexpr float kShadowStartOffset = 1.0e-3f;
// Where the view ray starts its descent by default: level 0, the texel it enters. Most rays of a
// typical wall hit within a few texels of their start, and a ray that travels further climbs as it
// leaves parent cells (start levels 0 to 4 measured on bench-wall: README, relief-exact).
constexpr int kExactStartLevel = 0;

// relief-exact's batches per group (ExactViewHits): traversals stepped in turn to hide each other's
// fetch latency (README, relief-exact).
constexpr size_t kExactGroup = 4;

struct TraversalRay {
  VF x0, y0;   // start, level-0 cell units
  VF dx, dy;   // travel per unit of t
  VF z0, dz;   // depth at t = 0 and its change per unit of t
  VF t_max;
};

struct TraversalHit {
  VF t;         // the hit, or where the ray stopped
  MF found;     // the ray met the surface in [0, t_max]
  VF steps;     // hierarchy iterations (+ fallback fetches) per lane
  MF capped;    // the lane hit the step cap and used the fallback
};

// 2^level as float, from the exponent bits (levels are small non-negative integers).
HWY_INLINE VF Exp2Level(VI level, int sign) {
  const DF df;
  const DI di;
  const VI exponent = sign > 0 ? hn::Add(level, hn::Set(di, 127)) : hn::Sub(hn::Set(di, 127), level);
  return hn::BitCast(df, hn::ShiftLeft<23>(exponent));
}

// One axis of the cell at `level` around the (nudged) coordinate x: its index inside the tile and
// its extent [lo, hi] in unwrapped level-0 units. Repeat wrap: tiles of `size0` cells. On a
// power-of-two size every level's cells tile the texture exactly (levels past the size have one
// cell, as wide as 2^level, bounding the whole repeating field), so the index wraps by a mask.
struct CellAxis {
  VI index;
  VF lo, hi;
};
HWY_INLINE CellAxis CellAlong(VF x, VF size0, VF inv_size0, VF cell, VF inv_cell, VF cells_in_level,
                              bool power_of_two) {
  const DF df;
  const DI di;
  CellAxis a;
  if (power_of_two) {
    const VF i = hn::Floor(hn::Mul(x, inv_cell));
    a.index = hn::And(hn::ConvertTo(di, i), hn::Sub(hn::ConvertTo(di, cells_in_level), hn::Set(di, 1)));
    a.lo = hn::Mul(i, cell);
    a.hi = hn::Add(a.lo, cell);
    return a;
  }
  const VF tile = hn::Mul(hn::Floor(hn::Mul(x, inv_size0)), size0);
  const VF local = hn::Sub(x, tile);
  const VF last = hn::Sub(cells_in_level, hn::Set(df, 1.0f));
  const VF i = hn::Min(hn::Max(hn::Floor(hn::Mul(local, inv_cell)), hn::Zero(df)), last);
  a.index = hn::ConvertTo(di, i);
  a.lo = hn::MulAdd(i, cell, tile);
  a.hi = hn::Add(tile, hn::Min(hn::Mul(hn::Add(i, hn::Set(df, 1.0f)), cell), size0));
  return a;
}

// m.level_offset[level] on every lane: permutes of the 16-entry table held in registers (one on
// AVX-512) instead of a gather, which costs a load per lane on every traversal step.
HWY_INLINE VI LevelOffsetOf(const MaxMipView& m, VI level) {
  const DI di;
  const size_t lanes = hn::Lanes(di);
  const auto in_part = hn::IndicesFromVec(di, hn::And(level, hn::Set(di, static_cast<int32_t>(lanes - 1))));
  VI offset = hn::TableLookupLanes(hn::Load(di, m.level_offset), in_part);
  for (size_t base = lanes; base < static_cast<size_t>(kMaxMipLevels); base += lanes) {
    const VI part = hn::TableLookupLanes(hn::Load(di, m.level_offset + base), in_part);
    offset = hn::IfThenElse(hn::Gt(level, hn::Set(di, static_cast<int32_t>(base) - 1)), part, offset);
  }
  return offset;
}

// The cells of the lanes still searching. AVX-512's masked gather loads nothing for the others;
// elsewhere (Highway 1.0 has no masked gather) they all load one fixed, cached cell.
HWY_INLINE VU GatherGoingCells(const uint32_t* cells, VI index, MF going) {
#if HWY_TARGET <= HWY_AVX3
  return VU{_mm512_mask_i32gather_epi32(_mm512_setzero_si512(), going.raw, index.raw, cells, 4)};
#else
  return GatherTexels(cells, hn::IfThenElseZero(hn::RebindMask(DI(), going), index));
#endif
}

// floor(v) as an integer (|v| < 2^31). AVX-512 converts with round-down in one instruction; elsewhere
// Floor then a conversion (which Highway follows with an overflow fix-up).
HWY_INLINE VI FloorToInt(VF v) {
#if HWY_TARGET <= HWY_AVX3
  return VI{_mm512_cvt_roundps_epi32(v.raw, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)};
#else
  return hn::ConvertTo(DI(), hn::Floor(v));
#endif
}

// CellAlong for a power-of-two size: the level has 2^shift cells across (shift = log2 size - level,
// at least 0), so the index wraps by a mask and rows are found by a shift.
HWY_INLINE CellAxis CellAlongPowerOfTwo(VF x, VF cell, VF inv_cell, VI shift) {
  const DF df;
  const DI di;
  CellAxis a;
  const VI i = FloorToInt(hn::Mul(x, inv_cell));
  a.index = hn::And(i, hn::Sub(hn::Set(di, 1) << shift, hn::Set(di, 1)));
  a.lo = hn::Mul(hn::ConvertTo(df, i), cell);
  a.hi = hn::Add(a.lo, cell);
  return a;
}

// How a ray leaves cells along one axis: through hi where it moves forward (or not at all), else
// through lo; the parameter per unit of distance is 1/d, or a huge one where d = 0 (x0 < hi then,
// so the exit lies far beyond any t_max).
struct ExitAxis {
  MF forward;
  VF far_side;  // 1 where forward, else 0: the exit of [lo, lo + w) is lo + far_side w
  VF inv_d;
};
HWY_INLINE ExitAxis ExitAxisOf(VF d) {
  const DF df;
  const MF forward = hn::Ge(d, hn::Zero(df));
  return ExitAxis{forward, hn::IfThenElseZero(forward, hn::Set(df, 1.0f)),
                  hn::IfThenElse(hn::Eq(d, hn::Zero(df)), hn::Set(df, 3.0e38f), hn::Div(hn::Set(df, 1.0f), d))};
}
// Parameter t where the ray from x0 leaves [lo, hi].
HWY_INLINE VF ExitAlong(const ExitAxis& axis, VF x0, VF lo, VF hi) {
  return hn::Mul(hn::Sub(hn::IfThenElse(axis.forward, hi, lo), x0), axis.inv_d);
}

// Depth at X on the level-0 surface, from the chain's level-0 cells: bilinear from the four corners,
// or the texel's own depth on the texel-flat surface (its four bytes are equal).
HWY_INLINE VF Level0Depth(const MaxMipView& m, VF x, VF y) {
  const DF df;
  const DI di;
  const VF w = hn::Set(df, m.width), h = hn::Set(df, m.height);
  const VF one = hn::Set(df, 1.0f);
  const CellAxis cx = CellAlong(x, w, hn::Set(df, 1.0f / m.width), one, one, w, m.power_of_two);
  const CellAxis cy = CellAlong(y, h, hn::Set(df, 1.0f / m.height), one, one, h, m.power_of_two);
  const VI index = hn::Add(hn::Mul(cy.index, hn::Set(di, m.level_width[0])), cx.index);
  const VU cell = GatherTexels(m.cells, index);
  const VF fx = hn::Min(hn::Max(hn::Sub(x, cx.lo), hn::Zero(df)), one);
  const VF fy = hn::Min(hn::Max(hn::Sub(y, cy.lo), hn::Zero(df)), one);
  const VF per_byte = hn::Set(df, kPerByte);  // per texel: scaling after the blend would move the hits' last bits
  const VF top = Lerp(hn::Mul(TexelByte<0>(cell), per_byte), hn::Mul(TexelByte<8>(cell), per_byte), fx);
  const VF bottom = Lerp(hn::Mul(TexelByte<16>(cell), per_byte), hn::Mul(TexelByte<24>(cell), per_byte), fx);
  return Lerp(top, bottom, fy);
}

// The step-cap fallback (see the header): linear steps over [t, t_max] until the ray is at or below
// the level-0 surface, then bisection of the last step.
HWY_INLINE void FallbackSearch(const MaxMipView& m, const TraversalRay& r, int layers, int refine_steps,
                               TraversalHit& hit) {
  const DF df;
  const MF lanes = hit.capped;
  const auto below = [&](VF t) {
    const VF depth = Level0Depth(m, hn::MulAdd(t, r.dx, r.x0), hn::MulAdd(t, r.dy, r.y0));
    return hn::Ge(hn::MulAdd(t, r.dz, r.z0), depth);
  };
  const VF step = hn::Div(hn::Max(hn::Sub(r.t_max, hit.t), hn::Zero(df)), hn::Set(df, static_cast<float>(layers)));
  VF lo = hit.t, hi = hit.t;
  MF going = lanes;
  MF met = hn::And(lanes, below(hit.t));
  going = hn::AndNot(met, going);
  for (int i = 0; i < layers && !hn::AllFalse(df, going); ++i) {
    lo = hn::IfThenElse(going, hi, lo);
    hi = hn::IfThenElse(going, hn::Min(hn::Add(hi, step), r.t_max), hi);
    hit.steps = hn::IfThenElse(going, hn::Add(hit.steps, hn::Set(df, 1.0f)), hit.steps);
    const MF now = hn::And(going, below(hi));
    met = hn::Or(met, now);
    going = hn::AndNot(now, going);
  }
  for (int i = 0; i < refine_steps; ++i) {
    const VF mid = hn::Mul(hn::Add(lo, hi), hn::Set(df, 0.5f));
    const MF mid_below = below(mid);
    hi = hn::IfThenElse(mid_below, mid, hi);
    lo = hn::IfThenElse(mid_below, lo, mid);
  }
  hit.steps = hn::IfThenElse(met, hn::Add(hit.steps, hn::Set(df, static_cast<float>(refine_steps))), hit.steps);
  hit.t = hn::IfThenElse(lanes, hn::IfThenElse(met, hi, r.t_max), hit.t);
  hit.found = hn::Or(hit.found, met);
}

// The first root of F(tau) = a tau^2 + b tau + c in [0, dt] of a cell the ray meets, 0 if it is met
// at entry (c >= 0). For c < 0 (Numerical Recipes 5.6's cancellation-free forms): for b > 0 it is
// 2c / -(b + sqrt(disc)) whatever the sign of a (a = 0: -c / b); for b <= 0 only a convex F (a > 0)
// comes back up, at (sqrt(disc) - b) / 2a. Then one Newton step on F, kept inside the cell.
HWY_INLINE VF CellRoot(VF a, VF b, VF c, VF dt) {
  const DF df;
  const VF zero = hn::Zero(df);
  const VF disc = hn::NegMulAdd(hn::Mul(hn::Set(df, 4.0f), a), c, hn::Mul(b, b));
  const VF root_disc = hn::Sqrt(hn::Max(disc, zero));
  const MF rising = hn::Gt(b, zero);
  const VF numerator = hn::IfThenElse(rising, hn::Mul(hn::Set(df, -2.0f), c), hn::Sub(root_disc, b));
  const VF denominator = hn::IfThenElse(rising, hn::Add(b, root_disc), hn::Add(a, a));
  VF tau = hn::Min(hn::Max(hn::Div(numerator, denominator), zero), dt);  // NaN (no root) -> 0 by Max
  const VF value = hn::MulAdd(tau, hn::MulAdd(a, tau, b), c);
  const VF slope = hn::MulAdd(hn::Add(a, a), tau, b);
  const VF newton = hn::Sub(tau, hn::Div(value, slope));
  tau = hn::IfThenElse(hn::Gt(slope, zero), hn::Min(hn::Max(newton, zero), dt), tau);
  return hn::IfThenElseZero(hn::Lt(c, zero), tau);
}

// log2 of a power of two (of the next one up otherwise).
HWY_INLINE int CeilLog2(int n) {
  int k = 0;
  while ((1 << k) < n) ++k;
  return k;
}

// One batch of rays descending the chain (see the header), one iteration per Step() (or per
// Fetch() + Advance(), to interleave several traversals: ExactViewHits).
class MaxMipTraversal {
 public:
  MaxMipTraversal(const MaxMipView& m, const TraversalRay& r, int start_level, MF active)
      : m_(m), r_(r) {
    const DF df;
    const DI di;
    const VF zero = hn::Zero(df);
    size_x_ = hn::Set(df, m.width), size_y_ = hn::Set(df, m.height);
    inv_size_x_ = hn::Set(df, 1.0f / m.width), inv_size_y_ = hn::Set(df, 1.0f / m.height);
    top_ = hn::Set(di, m.level_count - 1);
    log2_size_x_ = hn::Set(di, CeilLog2(static_cast<int>(m.width)));
    log2_size_y_ = hn::Set(di, CeilLog2(static_cast<int>(m.height)));
    exit_x_ = ExitAxisOf(r.dx), exit_y_ = ExitAxisOf(r.dy);
    // Depth in byte units: z and its rate scaled by 255 (F scales with them; its roots do not).
    const VF bytes = hn::Set(df, 255.0f);
    z0_bytes_ = hn::Mul(r.z0, bytes), dz_bytes_ = hn::Mul(r.dz, bytes);
    // A flat cell's bound d is met where z = d, tau = (d - z) / dz; |dz| = 1, so 1 / dz = dz.
    tau_per_c_ = hn::Mul(r.dz, hn::Set(df, -1.0f / 255.0f));
    const VF nudge = hn::Set(df, kCellNudgePerSize * std::max(m.width, m.height) + 1.0f / 65536.0f);
    nudge_dx_ = hn::CopySign(nudge, r.dx), nudge_dy_ = hn::CopySign(nudge, r.dy);
    x_forward_ = hn::IfThenElseZero(hn::RebindMask(di, hn::Gt(r.dx, zero)), hn::Set(di, 1));
    y_forward_ = hn::IfThenElseZero(hn::RebindMask(di, hn::Gt(r.dy, zero)), hn::Set(di, 1));
    nudge_x_ = nudge_y_ = t_now_ = steps_ = zero;
    root_a_ = root_b_ = root_c_ = root_dt_ = zero;
    found_ = hn::FirstN(df, 0);
    level_ = hn::Min(hn::Set(di, start_level), top_);
    going_ = active;
  }

  HWY_INLINE bool Going() const { return !hn::AllFalse(DF(), going_); }

  // A step in two halves: the fetch of the cell each lane stands in, and the advance that tests it.
  // Apart, other traversals' advances can run while this one's fetch is in flight.
  struct Cell {
    VU bytes;
    VI index_x, index_y;  // the cell's index inside its tile and level
    VF fx, fy;            // the ray's offset from the cell's low corner, level-0 units
    VF exit_x, exit_y;    // t where the ray leaves the cell's column, row
  };
  HWY_INLINE void Step() { Advance(Fetch()); }

  HWY_INLINE Cell Fetch() const {
    const DI di;
    const VF t = t_now_;
    const VF x = hn::MulAdd(t, r_.dx, r_.x0), y = hn::MulAdd(t, r_.dy, r_.y0);
    const VF cell = Exp2Level(level_, 1), inv_cell = Exp2Level(level_, -1);
    CellAxis cx, cy;
    VF exit_x, exit_y;
    VI row;
    if (m_.power_of_two) {
      const VI shift_x = hn::Max(hn::Sub(log2_size_x_, level_), hn::Zero(di));
      const VI shift_y = hn::Max(hn::Sub(log2_size_y_, level_), hn::Zero(di));
      cx = CellAlongPowerOfTwo(hn::Add(x, nudge_x_), cell, inv_cell, shift_x);
      cy = CellAlongPowerOfTwo(hn::Add(y, nudge_y_), cell, inv_cell, shift_y);
      // Cells are `cell` wide: the far side is one fused step from lo.
      exit_x = hn::Mul(hn::Sub(hn::MulAdd(exit_x_.far_side, cell, cx.lo), r_.x0), exit_x_.inv_d);
      exit_y = hn::Mul(hn::Sub(hn::MulAdd(exit_y_.far_side, cell, cy.lo), r_.y0), exit_y_.inv_d);
      row = cy.index << shift_x;
    } else {
      // Level k has ceil(W / 2^k) cells across (max_mip_chain.h); W 2^-k is exact in float.
      const VF level_w = hn::Ceil(hn::Mul(size_x_, inv_cell)), level_h = hn::Ceil(hn::Mul(size_y_, inv_cell));
      cx = CellAlong(hn::Add(x, nudge_x_), size_x_, inv_size_x_, cell, inv_cell, level_w, false);
      cy = CellAlong(hn::Add(y, nudge_y_), size_y_, inv_size_y_, cell, inv_cell, level_h, false);
      exit_x = ExitAlong(exit_x_, r_.x0, cx.lo, cx.hi), exit_y = ExitAlong(exit_y_, r_.y0, cy.lo, cy.hi);
      row = hn::Mul(cy.index, hn::ConvertTo(di, level_w));
    }
    const VI index = hn::Add(LevelOffsetOf(m_, level_), hn::Add(row, cx.index));
    return Cell{GatherGoingCells(m_.cells, index, going_), cx.index, cy.index, hn::Sub(x, cx.lo), hn::Sub(y, cy.lo),
                exit_x, exit_y};
  }

  HWY_INLINE void Advance(const Cell& fetched) {
    const DF df;
    const DI di;
    const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
    const VF t = t_now_;
    const VF fx = fetched.fx, fy = fetched.fy;
    const VF exit_x = fetched.exit_x, exit_y = fetched.exit_y;
    const VU bytes = fetched.bytes;  // depth in byte units (0..255): the traversal works in those
    const VF d00 = TexelByte<0>(bytes), d10 = TexelByte<8>(bytes);
    const VF d01 = TexelByte<16>(bytes), d11 = TexelByte<24>(bytes);

    // Where the ray leaves the cell (or its end).
    const VF t_out = hn::Max(hn::Min(hn::Min(exit_x, exit_y), r_.t_max), t);
    const VF dt = hn::Sub(t_out, t);

    // Inside the cell, F(tau) = z(t + tau) - d(X(t + tau)) = C + B tau + A tau^2: d is bilinear,
    // d00 + e fx + f fy + g fx fy, and fx, fy move linearly with tau. Coarse cells and texel-flat
    // texels have four equal bytes (e = f = g = 0): F is linear and the hit is where z reaches d.
    const VF e = hn::Sub(d10, d00), f = hn::Sub(d01, d00);
    const VF g = hn::Sub(hn::Add(d00, d11), hn::Add(d10, d01));
    const VF d_in = hn::MulAdd(hn::Mul(g, fx), fy, hn::MulAdd(f, fy, hn::MulAdd(e, fx, d00)));
    const VF c = hn::Sub(hn::MulAdd(t, dz_bytes_, z0_bytes_), d_in);
    const VF b = hn::Sub(dz_bytes_, hn::MulAdd(g, hn::MulAdd(fx, r_.dy, hn::Mul(fy, r_.dx)),
                                          hn::MulAdd(e, r_.dx, hn::Mul(f, r_.dy))));
    const VF a = hn::Neg(hn::Mul(g, hn::Mul(r_.dx, r_.dy)));
    const auto value = [&](VF tau) { return hn::MulAdd(tau, hn::MulAdd(a, tau, b), c); };
    const VF disc = hn::NegMulAdd(hn::Mul(hn::Set(df, 4.0f), a), c, hn::Mul(b, b));
    const MF at_entry = hn::Ge(c, zero);
    const MF at_exit = hn::Ge(value(dt), zero);
    // A concave F (a < 0) may rise above 0 and fall back inside the cell. Its peak -b / 2a lies in
    // (0, dt) iff 0 < b < -2a dt, and F there, c - b^2 / 4a, is >= 0 iff b^2 - 4ac >= 0.
    const MF at_peak = hn::And(hn::And(hn::Lt(a, zero), hn::Gt(b, zero)),
                               hn::And(hn::Lt(b, hn::Mul(hn::Set(df, -2.0f), hn::Mul(a, dt))), hn::Ge(disc, zero)));
    const MF met = hn::And(going_, hn::Or(at_entry, hn::Or(at_exit, at_peak)));
    const MF leaf = hn::RebindMask(df, hn::Eq(level_, hn::Zero(di)));
    const MF done = hn::And(met, leaf);
    const MF descend = hn::AndNot(leaf, met);
    const MF advance = hn::AndNot(met, going_);

    // A descending lane moves to where z reaches the coarse cell's bound (F linear, b = dz = +-1).
    // Only this cheap step feeds the next iteration's fetch.
    const VF tau_coarse = hn::IfThenElseZero(hn::Not(at_entry), hn::Min(hn::Max(hn::Mul(c, tau_per_c_), zero), dt));
    // The exact root of a finished lane is solved once after the loop, from the cell's F kept here.
    root_a_ = hn::IfThenElse(done, a, root_a_);
    root_b_ = hn::IfThenElse(done, b, root_b_);
    root_c_ = hn::IfThenElse(done, c, root_c_);
    root_dt_ = hn::IfThenElse(done, dt, root_dt_);

    t_now_ = hn::IfThenElse(descend, hn::Add(t, tau_coarse), hn::IfThenElse(advance, t_out, t));
    // Advanced lanes sit on the boundary they crossed; a lane descending where it stands keeps its
    // nudge (it is still on that boundary); one that moved inside the cell needs none.
    const MF stays = hn::Eq(tau_coarse, zero);
    nudge_x_ = hn::IfThenElse(advance, hn::IfThenElseZero(hn::Le(exit_x, t_out), nudge_dx_),
                             hn::IfThenElseZero(stays, nudge_x_));
    nudge_y_ = hn::IfThenElse(advance, hn::IfThenElseZero(hn::Le(exit_y, t_out), nudge_dy_),
                             hn::IfThenElseZero(stays, nudge_y_));
    level_ = hn::IfThenElse(hn::RebindMask(di, descend), hn::Sub(level_, hn::Set(di, 1)), level_);
    // A lane entering a sibling stays on its level: the parent it would climb to was met already
    // (that is why the lane is down here) and would only send it back down. It climbs when it
    // leaves the parent: across the parent's far side, from an odd index moving up or an even one
    // moving down.
    const VI one_i = hn::Set(di, 1);
    const MF parent_x = hn::RebindMask(df, hn::Eq(hn::And(fetched.index_x, one_i), x_forward_));
    const MF parent_y = hn::RebindMask(df, hn::Eq(hn::And(fetched.index_y, one_i), y_forward_));
    const MF leaves_parent = hn::Or(hn::And(hn::Le(exit_x, t_out), parent_x), hn::And(hn::Le(exit_y, t_out), parent_y));
    level_ = hn::IfThenElse(hn::RebindMask(di, hn::And(advance, leaves_parent)),
                            hn::Min(hn::Add(level_, one_i), top_), level_);
    steps_ = hn::IfThenElse(going_, hn::Add(steps_, one), steps_);
    found_ = hn::Or(found_, done);
    const MF ended = hn::And(advance, hn::Ge(t_out, r_.t_max));  // left the slab without a hit
    going_ = hn::AndNot(hn::Or(done, ended), going_);
  }

  // The hit after the last Step(): lanes still going hit the step cap and take the fallback.
  HWY_INLINE TraversalHit Finish(int fallback_layers, int refine_steps) const {
    TraversalHit hit;
    // A finished lane's t_now_ stayed at the entry of the cell it hit.
    const VF hit_t = hn::Add(t_now_, CellRoot(root_a_, root_b_, root_c_, root_dt_));
    // Found lanes end at their exact hit; the others where they stopped (t_max, or the capped
    // lanes' last safe point, where the fallback resumes).
    hit.t = hn::IfThenElse(found_, hit_t, t_now_);
    hit.found = found_;
    hit.steps = steps_;
    hit.capped = going_;
    if (!hn::AllFalse(DF(), going_)) FallbackSearch(m_, r_, fallback_layers, refine_steps, hit);
    return hit;
  }

 private:
  const MaxMipView& m_;
  const TraversalRay& r_;
  VF size_x_, size_y_, inv_size_x_, inv_size_y_, nudge_dx_, nudge_dy_;
  ExitAxis exit_x_, exit_y_;
  VF z0_bytes_, dz_bytes_, tau_per_c_;
  VI top_;
  VI log2_size_x_, log2_size_y_;  // used on power-of-two sizes
  VI x_forward_, y_forward_;  // 1 on lanes whose ray moves towards +x (+y), else 0
  VF nudge_x_, nudge_y_;  // on lanes sitting on the boundary they just crossed
  VF t_now_;              // each lane's position along its ray, carried from one Step to the next
  VF root_a_, root_b_, root_c_, root_dt_;  // F in the cell where each finished lane hit
  VF steps_;
  MF found_, going_;
  VI level_;
};

// The first t in [0, t_max] with z(t) >= d(X(t)) on the lanes in `active` (see the header).
HWY_INLINE TraversalHit TraverseMaxMip(const MaxMipView& m, const TraversalRay& r, int start_level, int step_cap,
                                       int fallback_layers, int refine_steps, MF active) {
  MaxMipTraversal a(m, r, start_level, active);
  for (int i = 0; i < step_cap && a.Going(); ++i) a.Step();
  return a.Finish(fallback_layers, refine_steps);
}

// Per-pixel constants of relief-exact's searches.
struct ExactSearchSettings {
  float scale;         // height scale, UV units per unit of depth
  int step_cap;        // hierarchy iterations per ray before the fallback
  int fallback_layers; // the fallback's linear steps
  int refine_steps;    // the fallback's bisections
  int start_level = kExactStartLevel;
};

struct ExactHit {
  VF u, v, depth;  // the hit in UV, and its depth below the polygon
  VF steps;
  MF capped;
};

// Level-0 cell coordinate of texture coordinate u on the chosen surface.
HWY_INLINE VF CellCoordinate(const MaxMipView& m, VF u, float size) {
  const DF df;
  const VF x = hn::Mul(u, hn::Set(df, size));
  return m.surface == ExactSurface::kBilinear ? hn::Sub(x, hn::Set(df, 0.5f)) : x;
}

// The view ray of tangent-space direction (vx, vy, vz) (towards the eye) entering at (u, v): the
// parallax family's ray uv(s) = uv - s scale v.xy / max(v.z, kMinViewZ), s = depth.
struct ExactViewRay {
  VF u, v;    // entry
  VF gu, gv;  // UV per unit of depth
  TraversalRay ray;
};
HWY_INLINE ExactViewRay MakeExactViewRay(const MaxMipView& m, VF u, VF v, VF vx, VF vy, VF vz,
                                         const ExactSearchSettings& s) {
  const DF df;
  const VF travel = hn::Div(hn::Set(df, s.scale), hn::Max(vz, hn::Set(df, kMinViewZ)));
  ExactViewRay e;
  e.u = u, e.v = v;
  e.gu = hn::Mul(vx, travel), e.gv = hn::Mul(vy, travel);
  // Start inside the first tile: a whole number of tiles changes nothing on a repeating field and
  // keeps the cell coordinates small (float precision).
  const VF u_start = hn::Sub(u, hn::Floor(u)), v_start = hn::Sub(v, hn::Floor(v));
  TraversalRay& r = e.ray;
  r.x0 = CellCoordinate(m, u_start, m.width);
  r.y0 = CellCoordinate(m, v_start, m.height);
  r.dx = hn::Neg(hn::Mul(e.gu, hn::Set(df, m.width)));
  r.dy = hn::Neg(hn::Mul(e.gv, hn::Set(df, m.height)));
  r.z0 = hn::Zero(df);
  r.dz = hn::Set(df, 1.0f);
  r.t_max = hn::Set(df, 1.0f);  // d <= 1: the ray meets the floor by depth 1 at the latest
  return e;
}
HWY_INLINE ExactHit HitAlong(const ExactViewRay& e, const TraversalHit& t) {
  ExactHit hit;
  hit.depth = t.t;
  hit.u = hn::NegMulAdd(t.t, e.gu, e.u);
  hit.v = hn::NegMulAdd(t.t, e.gv, e.v);
  hit.steps = t.steps;
  hit.capped = t.capped;
  return hit;
}

// The view-ray hits of N batches at once. A lone traversal is latency-bound: every step waits for
// the cell fetch the previous step chose. N traversals are independent chains; stepping them in
// turn lets the core compute the others' advances while one's fetch is in flight. A traversal that
// ends drops out and the rest go on in turn.
template <size_t N>
HWY_INLINE void ExactViewHits(const MaxMipView& m, const ExactViewRay (&rays)[N], const MF (&active)[N],
                              const ExactSearchSettings& s, ExactHit (&hits)[N]) {
  auto traversals = [&]<size_t... kI>(std::index_sequence<kI...>) {
    return std::array<MaxMipTraversal, N>{MaxMipTraversal(m, rays[kI].ray, s.start_level, active[kI])...};
  }(std::make_index_sequence<N>());
  MaxMipTraversal::Cell cells[N];
  int steps[N] = {};
  bool going[N];
  bool any = false;
  for (size_t i = 0; i < N; ++i) {
    going[i] = s.step_cap > 0 && traversals[i].Going();
    if (going[i]) cells[i] = traversals[i].Fetch(), any = true;
  }
  while (any) {
    any = false;
    for (size_t i = 0; i < N; ++i) {
      if (!going[i]) continue;
      traversals[i].Advance(cells[i]);
      going[i] = ++steps[i] < s.step_cap && traversals[i].Going();
      if (going[i]) cells[i] = traversals[i].Fetch(), any = true;
    }
  }
  for (size_t i = 0; i < N; ++i) hits[i] = HitAlong(rays[i], traversals[i].Finish(s.fallback_layers, s.refine_steps));
}

// Hard self-shadowing by the same traversal: the ray from the hit towards the tangent-space light
// (lx, ly, lz) rises to the polygon (depth 0); 0 if it meets the surface on the way, else 1.
// Lights below the horizon (lz <= 0) shadow, as SelfShadow does.
HWY_INLINE VF ExactSelfShadow(const MaxMipView& m, const ExactHit& hit, VF lx, VF ly, VF lz,
                              const ExactSearchSettings& s, MF active) {
  const DF df;
  const MF facing = hn::Gt(lz, hn::Zero(df));
  const VF travel = hn::Div(hn::Set(df, s.scale), hn::Max(lz, hn::Set(df, kMinViewZ)));
  const VF u_start = hn::Sub(hit.u, hn::Floor(hit.u)), v_start = hn::Sub(hit.v, hn::Floor(hit.v));
  TraversalRay r;
  r.x0 = CellCoordinate(m, u_start, m.width);
  r.y0 = CellCoordinate(m, v_start, m.height);
  r.dx = hn::Mul(hn::Mul(lx, travel), hn::Set(df, m.width));
  r.dy = hn::Mul(hn::Mul(ly, travel), hn::Set(df, m.height));
  r.z0 = hn::Sub(hit.depth, hn::Set(df, kShadowStartOffset));
  r.dz = hn::Set(df, -1.0f);
  r.t_max = r.z0;  // the ray is above every surface point once it reaches depth 0
  const MF going = hn::And(active, hn::And(facing, hn::Gt(r.z0, hn::Zero(df))));
  // Shadow rays start on the surface: begin at level 0, where the surface they leave is resolved.
  const TraversalHit t = TraverseMaxMip(m, r, 0, s.step_cap, s.fallback_layers, 0, going);
  const VF lit = hn::IfThenElseZero(hn::Not(t.found), hn::Set(df, 1.0f));
  return hn::IfThenElse(facing, lit, hn::Zero(df));
}

#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
