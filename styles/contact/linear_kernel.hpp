// The force-law kernel of contact_style linear (contact/pair_loop.hpp), in its own header for the
// tests that drive the pair loop directly.
#pragma once
#include <cmath>
#include <numbers>

#include "contact/pair_kernel.hpp"

namespace cleave::contact {

struct LinearKernel {
  bool emod_form;
  double kn, ks, emod, kratio, mu, beta;
  bool d2;
  double thickness;
  double mu_r = 0.0;        // rolling-resistance coefficient (0: off)
  double inv_kratio = 0.0;  // 1 / kratio (set with kratio)

  // The normal stiffness: kn, or PFC's emod form kn = A E / L with A = 2 r t in 2D, pi r^2 in 3D,
  // r = min(ri, rj). `per_length(a)` is a / L: in the pair loop a times its 1 / (ri + rj) (no division
  // per contact), for a wall (L = r) a / r.
  template <int W, class PerLength>
  V<W> kn_lanes(V<W> ri, V<W> rj, PerLength per_length) const {
    if (!emod_form) return simd::broadcast<W>(kn);
    const V<W> r = simd::sel<W>(rj < ri, rj, ri);  // std::min(ri, rj)
    const V<W> a = d2 ? 2.0 * r * thickness : std::numbers::pi * r * r;
    return per_length(a * emod);
  }
  template <int W>
  V<W> ks_lanes(V<W> knv) const {
    return emod_form ? knv * inv_kratio : simd::broadcast<W>(ks);
  }
  // kn of a pair (rj > 0) or of a particle against a wall (rj = 0).
  double kn_of(double ri, double rj) const {
    const double L = rj > 0 ? ri + rj : ri;
    const V<1> r1{ri}, r2{rj > 0 ? rj : ri};
    return kn_lanes<1>(r1, r2, [L](V<1> a) { return a / L; })[0];
  }
  double ks_of(double knv) const { return ks_lanes<1>(V<1>{knv})[0]; }

  // The law of W overlapping pairs; a normal dashpot c = 2 beta sqrt(m* kn), m* = mi mj / (mi + mj),
  // when beta > 0.
  template <int W>
  NormalLaw<W> lanes(V<W> ri, V<W> rj, V<W> mi, V<W> mj, V<W> delta, V<W> inv_rsum) const {
    const V<W> k = kn_lanes<W>(ri, rj, [inv_rsum](V<W> a) { return a * inv_rsum; });
    V<W> cn = simd::broadcast<W>(0.0);
    if (beta > 0.0) {
      const V<W> meff = mi * mj / (mi + mj);
      cn = 2.0 * beta * simd::sqrt<W>(meff * k);
    }
    return {k * delta, ks_lanes<W>(k), cn, 0.5 * k * delta * delta};
  }
};

}  // namespace cleave::contact
