// The force-law kernel of contact_style hertz (contact/pair_loop.hpp), in its own header for the
// tests that drive the pair loop directly.
#pragma once
#include <cmath>

#include "contact/pair_kernel.hpp"

namespace cleave::contact {

struct HertzKernel {
  double estar, gstar, mu;
  double mu_r = 0.0;  // no rolling resistance in this style
  // R* = ri rj / (ri + rj), a = sqrt(R* delta): Fn = 4/3 E* a delta, ks = 8 G* a, strain 2/5 Fn delta.
  template <int W>
  NormalLaw<W> lanes(V<W> ri, V<W> rj, V<W>, V<W>, V<W> delta, V<W>) const {
    const V<W> rstar = ri * rj / (ri + rj);
    const V<W> a = simd::sqrt<W>(rstar * delta);
    const V<W> fn = 4.0 / 3.0 * estar * a * delta;
    return {fn, 8.0 * gstar * a, simd::broadcast<W>(0.0), 0.4 * fn * delta};
  }
};

}  // namespace cleave::contact
