// The contact pair loop, written once as a template around a small force-law kernel (HOOMD's
// evaluator pattern): the kernel gives the normal law of one overlapping pair; the loop does the
// geometry, the incremental tangential spring with Coulomb slip, the dashpot, torques and the
// energy bookkeeping. One virtual call per step (ContactStyle::compute), none per contact, no
// allocation; particle data read straight from the SoA arrays.
//
// Conventions (the neighbour list is a half list oriented tag[i] < tag[j], history by tag pair):
//   n      = (xj - xi) / |xj - xi|, overlap delta = ri + rj - |xj - xi|
//   u      = velocity of j's contact point relative to i's = (vj - vi) - (ri wi + rj wj) x n
//   ut     = u - (u.n) n                      relative tangential velocity (LAMMPS's vtr, sign flipped)
//   hist   = [Fs(3), fd_prev]: Fs is the shear force ON j (on i: -Fs), PFC/LAMMPS incremental form
//            Fs <- rotate(Fs) - ks ut dt, |Fs| <= mu Fn; fd_prev is the dashpot force of the
//            previous step (present only when the style has a dashpot, history_size() == 4).
//            In 2D, Fs = fs t with t = z x n, and slot 2 (Fs_z, always 0 in the plane) keeps the signed
//            size fs instead: carried to the new tangent exactly, with no square root.
//   force on j = (Fn + fd) n + Fs, on i the opposite; torque on i = -ri n x Fs, on j = -rj n x Fs.
// The Coulomb limit uses the elastic normal force (PFC; the dashpot does not raise it). The dashpot
// may pull at the end of a collision (PFC linear model, dashpot mode 0, and LAMMPS), so the
// restitution of the spring-dashpot is exactly exp(-pi beta / sqrt(1 - beta^2)).
//
// Energy (PFC energy tracking, so that `ebalance` closes): over a step the particles move from
// x_n to x_n+1 and velocity Verlet changes their kinetic energy by exactly the trapezoid work
// 0.5 (F_n + F_n+1) . (x_n+1 - x_n) (plus a bounded term that telescopes). Hence
//   slip    += -0.5 (Fs_old + Fs_new) . (ut dt) - (0.5 |Fs_new|^2 - 0.5 |Fs_old|^2) / ks  (slipping steps)
//   damping += -0.5 (fd_prev + fd_now) (vn dt)
// and, when sim.energy.tally, contact_strain += strain_n + 0.5 |Fs|^2 / ks.
// At the force computation of the run set-up no time has passed: forces are evaluated but the
// shear spring is not incremented and nothing is dissipated (LAMMPS's `history_update = 0` at setup).
#pragma once
#include <cmath>

#include <fmt/format.h>

#include <array>
#include <atomic>
#include <concepts>
#include <vector>

#include "core/chunks.hpp"
#include "core/simd.hpp"
#include "core/simulation.hpp"

namespace cleave::contact {

// What a kernel returns for one overlapping pair.
struct NormalLaw {
  double fn;      // elastic normal force (>= 0, repulsive)
  double ks;      // tangential stiffness (N/m)
  double cn;      // normal dashpot coefficient (N s/m), 0 for none
  double strain;  // elastic energy stored in the normal spring
};

// True during the force computation of Simulation::setup_run (no step has been taken yet).
inline bool setup_call(const Simulation& sim) { return sim.step == sim.run_start; }

// The normal law of W pairs at once (a kernel that has `lanes<W>(ri, rj, delta, inv_rsum)`: the same
// operations as its operator(), lane by lane; for laws without a dashpot).
template <int W>
struct NormalLawLanes {
  simd::Vd<W> fn, ks, strain;
};
template <class Kernel>
concept LaneKernel = requires(const Kernel& k, simd::Vd<1> v) {
  { k.template lanes<1>(v, v, v, v) } -> std::same_as<NormalLawLanes<1>>;
};

// Forces of W touching pairs in the plane (no dashpot, no rolling resistance, no periodic x or y):
// pair c = c0 + l of the block's list is pair q = lv[c] of the neighbour list, between its row prow[q]
// and nbr[q]. The shear spring is updated in the history; the force on j and the two torques go to
// fo[4][W]; the slip energy of lane l to es[l] (returned: the bits of the lanes that slipped) and,
// when tallying, its strain energy to et[l], for the caller to add in pair order.
template <int W, class Kernel>
inline int plane_lanes(const Kernel& law, const double* X, const double* Y, const double* VX, const double* VY,
                        const double* WZ, const double* R, const int* nbr, const int* lv, const int* prow, int c0,
                        double* hist, bool update, bool tally, double dt, double mu, double (*fo)[W], double* es,
                        double* et, int* jo) {
  using namespace simd;
  using V = Vd<W>;
  int ii[W], jj[W];
  double* h[W];
  for (int l = 0; l < W; ++l) {
    const int q = lv[c0 + l];
    ii[l] = prow[q];
    jj[l] = nbr[q];
    jo[l] = jj[l];
    h[l] = hist + static_cast<size_t>(q) * 3;
  }
  const V xi = gather<W>(X, ii), yi = gather<W>(Y, ii), ri = gather<W>(R, ii);
  const V dx = gather<W>(X, jj) - xi, dy = gather<W>(Y, jj) - yi;
  const V rj = gather<W>(R, jj), rsum = ri + rj;
  const V d2 = dx * dx + dy * dy;
  // One division for 1/d and 1/(ri + rj), as in the scalar loop.
  const V d = simd::sqrt<W>(d2), rinv = 1.0 / (d * rsum);
  const V inv = rsum * rinv, inv_rsum = d * rinv;
  const V nx = dx * inv, ny = dy * inv;
  const V delta = rsum - d;
  const NormalLawLanes<W> L = law.template lanes<W>(ri, rj, delta, inv_rsum);
  const V Wz = ri * gather<W>(WZ, ii) + rj * gather<W>(WZ, jj);
  const V vrx = gather<W>(VX, jj) - gather<W>(VX, ii), vry = gather<W>(VY, jj) - gather<W>(VY, ii);
  const V tx = -ny, ty = nx;
  V fs = field<W>(h, 2);
  const V ks = L.ks;
  int slipped = 0;
  if (update) {
    const V f0 = fs;
    const V ut = vrx * tx + vry * ty - Wz;  // u . t (W x n = Wz t)
    fs -= ks * ut * dt;
    const V fmax = mu * L.fn;
    const Vm<W> slip = fs * fs > fmax * fmax;
    slipped = bits<W>(slip);
    if (slipped) {
      fs = sel<W>(slip, simd::copysign<W>(fmax, fs), fs);
      const V w = -0.5 * (f0 + fs) * ut * dt;
      const V e = w - keep<W>(ks > 0.0, 0.5 * (fs * fs - f0 * f0) / ks);
      for (int l = 0; l < W; ++l) es[l] = e[l];
    }
  }
  const V sx = fs * tx, sy = fs * ty;
  put<W>(h, 0, sx);
  put<W>(h, 1, sy);
  put<W>(h, 2, fs);
  const V fnt = L.fn + 0.0;  // (+ the dashpot force, 0 here, as the scalar loop adds it)
  const V f0v = fnt * nx + sx, f1v = fnt * ny + sy, f2v = -ri * fs, f3v = -rj * fs;
  for (int l = 0; l < W; ++l) {
    fo[0][l] = f0v[l]; fo[1][l] = f1v[l]; fo[2][l] = f2v[l]; fo[3][l] = f3v[l];
  }
  if (tally) {
    const V e = L.strain + keep<W>(ks > 0.0, 0.5 * fs * fs / ks);
    for (int l = 0; l < W; ++l) et[l] = e[l];
  }
  return slipped;
}

// Kernel requirements: `NormalLaw operator()(ri, rj, mi, mj, delta, inv_rsum) const` (inv_rsum =
// 1 / (ri + rj), from the division the loop shares with 1 / d) and members `mu`, `mu_r`.
// FD: the style has a normal dashpot (its force of the last step in the history); ROLL: rolling
// resistance. Both are template arguments so that the common loop (no dashpot, no rolling) carries
// neither their code nor their branches.
template <bool D2, bool FD, bool ROLL, class Kernel>
void pair_loop(Simulation& sim, const Kernel& law_in) {
  // A local copy: the force stores cannot alias it, so its fields stay in registers.
  const Kernel law = law_in;
  auto& p = sim.particles;
  auto& nl = sim.neighbor;
  const Domain& dom = sim.domain;
  // History: [Fs(3)] [+ previous dashpot force (1)] [+ rolling moment (3) when law.mu_r > 0].
  constexpr bool has_roll = ROLL, has_fd = FD;
  constexpr int roll_at = has_fd ? 4 : 3;
  constexpr int hs = roll_at + (has_roll ? 3 : 0);
  const bool update = !setup_call(sim);
  const bool tally = sim.energy.tally;
  const double dt = sim.dt;
  const double mu = law.mu;
  const size_t n = p.size();
  constexpr bool kLanes2 = D2 && !FD && !ROLL && LaneKernel<Kernel>;
  if (nl.first.size() != n + 1) return;  // no list yet (nothing to do before the first build)
  if (nl.hsize != hs)
    throw RuntimeError(fmt::format("contact history of {} values per pair, the loop expects {}", nl.hsize, hs));

  const double *X = p.x.data(), *Y = p.y.data(), *Z = p.z.data();
  const double *VX = p.vx.data(), *VY = p.vy.data(), *VZ = p.vz.data();
  const double *WX = p.wx.data(), *WY = p.wy.data(), *WZ = p.wz.data();
  const double *R = p.radius.data(), *M = p.mass.data();
  const int* first = nl.first.data();
  const int* nbr = nl.nbr.data();
  double* hist = nl.hist.data();
  char* touch = nl.touch.data();

  // Rows run by ownership chunks (core/chunks.hpp), the energies summed in block order. Each pair's
  // force goes straight to row i and, when j is in i's chunk, to j; otherwise j's terms go to the
  // pair's cross slot, added after all chunks. The same bits for any thread count.
  constexpr int S = D2 ? 4 : 9;
  constexpr int XS = par::CrossTerms::stride(D2 ? 2 : 3);
  const par::Chunks chunks(n, D2 ? 2 : 3, sim.chunks);
  par::CrossTerms& cross = nl.cross_terms(D2 ? 2 : 3, chunks);
  const int* xslot = cross.slot.data();
  const int* prow = nl.pair_rows();
  double* xbuf = cross.buf.data();
  std::array<size_t, par::kMaxChunks + 1> rows{};
  for (int c = 0; c <= chunks.K; ++c) rows[static_cast<size_t>(c)] = chunks.lo(c);
  double *FX = p.fx.data(), *FY = p.fy.data(), *FZ = p.fz.data();
  double *TX = p.tx.data(), *TY = p.ty.data(), *TZ = p.tz.data();
  std::atomic<bool> coincident{false};
  double esum[3] = {0, 0, 0};  // slip, damping, strain
  par::chunk_reduce<3>(chunks, rows.data(), nl.scratch, [&](size_t lo, size_t hi, double* es) {
  double e_slip = 0, e_damp = 0, e_strain = 0, e_damp_off = 0;
  // Pass 1: which pairs of the block touch. In a loaded bonded packing about half the pairs of the
  // list touch, in no pattern a branch predictor can learn, so testing the overlap in the force
  // loop costs a misprediction for every other pair. Here the touching pairs are listed without a
  // branch (`live`, by row); only a pair that starts or stops touching takes one (rare), to start
  // or clear its history. Pass 2 computes the forces of the listed pairs in the very order and with
  // the very operations of a single loop: the same bits.
  thread_local std::vector<int> live, lrow;
  live.resize(static_cast<size_t>(first[hi] - first[lo]));
  lrow.resize(hi - lo + 1);
  int* lv = live.data();
  int nlive = 0;
  // Pair q of row i: whether it touches, the start or end of a contact (rare), and its place in the list.
  auto test_pair = [&](size_t i, int q, int j, double dx, double dy, double dz, double d2, bool on) {
    if (d2 == 0.0) [[unlikely]] {  // reported after the loop (no exception may leave a thread)
      coincident = true;
      on = false;
    }
    if (on != (touch[q] != 0)) [[unlikely]] {
      double* h = hist + static_cast<size_t>(q) * hs;
      // The dashpot of a pair that just separated acted over the first half of this step (its
      // force was in the last kick). (A coincident pair is an error, reported after the loop.)
      if (has_fd && !on && update && h[3] != 0.0 && d2 > 0.0) {
        const double inv = 1.0 / std::sqrt(d2);
        const double vn = ((VX[j] - VX[i]) * dx + (VY[j] - VY[i]) * dy + (D2 ? 0.0 : (VZ[j] - VZ[i]) * dz)) * inv;
        e_damp_off += -0.5 * h[3] * vn * dt;
      }
      // A new contact starts with an unloaded shear spring; a separated one forgets its spring.
      for (int k = 0; k < hs; ++k) h[k] = 0.0;
      touch[q] = on ? 1 : 0;
    }
    lv[nlive] = q;
    nlive += on ? 1 : 0;
  };
  // In the plane without periodic x or y: one flat pass over the block's pairs, simd::kLanes at a
  // time across row ends (the row of each pair from NeighborList::pair_rows), with no remainder per
  // row; a group where a lane starts or stops touching (or is coincident) takes test_pair lane by
  // lane, in order. The live pairs come out in the same order as row by row (and lrow, where the
  // scalar pass 2 needs it, is found from their rows).
  const bool plane_lanes1 = D2 && !dom.periodic[0] && !dom.periodic[1];
  // Pass 2 in lanes: the plane without dashpot or rolling resistance, no periodic x or y.
  const bool lanes2 = kLanes2 && plane_lanes1;
  if (D2 && plane_lanes1) {
    constexpr int W = simd::kLanes;
    using V = simd::Vd<W>;
    const int q1 = first[hi];
    int q = first[lo];
    for (; q + W <= q1; q += W) {
      const int* ii = prow + q;
      const int* jj = nbr + q;
      const V dx = simd::gather<W>(X, jj) - simd::gather<W>(X, ii);
      const V dy = simd::gather<W>(Y, jj) - simd::gather<W>(Y, ii);
      const V rsum = simd::gather<W>(R, ii) + simd::gather<W>(R, jj);
      const V d2 = dx * dx + dy * dy;
      const int on = simd::bits<W>(d2 < rsum * rsum);
      int was = 0;
      for (int l = 0; l < W; ++l) was |= (touch[q + l] != 0) << l;
      if (on != was || simd::any<W>(d2 == 0.0)) [[unlikely]] {
        for (int l = 0; l < W; ++l)
          test_pair(static_cast<size_t>(ii[l]), q + l, jj[l], dx[l], dy[l], 0.0, d2[l], (on >> l) & 1);
        continue;
      }
      for (int l = 0; l < W; ++l) {
        lv[nlive] = q + l;
        nlive += (on >> l) & 1;
      }
    }
    for (; q < q1; ++q) {
      const size_t i = static_cast<size_t>(prow[q]);
      const int j = nbr[q];
      const double dx = X[j] - X[i], dy = Y[j] - Y[i];
      const double rsum = R[i] + R[j];
      const double d2 = dx * dx + dy * dy;
      test_pair(i, q, j, dx, dy, 0.0, d2, d2 < rsum * rsum);
    }
    // (Only the scalar pass 2 reads lrow; the lane pass 2 takes each pair's row from prow. The search's loop exit is a
    // misprediction for about every other row, so it is skipped when nothing reads it.)
    if (!lanes2) {
      int c = 0;
      for (size_t i = lo; i < hi; ++i) {
        while (c < nlive && static_cast<size_t>(prow[lv[c]]) < i) ++c;
        lrow[i - lo] = c;
      }
    }
  } else
  for (size_t i = lo; i < hi; ++i) {
    lrow[i - lo] = nlive;
    const double xi = X[i], yi = Y[i], zi = D2 ? 0.0 : Z[i], ri = R[i];
    int q = first[i];
    for (; q < first[i + 1]; ++q) {
      const int j = nbr[q];
      const double dx = dom.min_image(0, X[j] - xi), dy = dom.min_image(1, Y[j] - yi),
                   dz = D2 ? 0.0 : dom.min_image(2, Z[j] - zi);
      const double rsum = ri + R[j];
      const double d2 = dx * dx + dy * dy + dz * dz;
      test_pair(i, q, j, dx, dy, dz, d2, d2 < rsum * rsum);
    }
  }
  lrow[hi - lo] = nlive;

  // Pass 2: the forces of the touching pairs. In the plane without dashpot or rolling resistance (the
  // PFC2D-style specimen), simd::kLanes pairs at a time (plane_lanes), their sums then added pair by
  // pair and row by row in the order of the loop below: the same bits.
  bool lanes_done = false;
  if constexpr (kLanes2) {
    if (lanes2) {
      lanes_done = true;
      constexpr int W = simd::kLanes;
      size_t row = lo;
      double o0 = 0, o1 = 0, o5 = 0;  // row `row`'s own sum, added at the row's end
      // The row's sum goes to its particle when the next live pair is in another row, without a
      // branch: a loop or test on the row change mispredicts for about every other pair (rows hold
      // one or two live pairs), so every pair stores the row's force back, changed only at a row
      // change. Rows with no live pair are skipped (a flush loop over every row would add +0.0 to
      // them, which changes nothing: a force summed from +0.0 by zero_forces is never -0.0).
      auto apply = [&](int c, int l, int slipped, const auto& fo, const double* es, const double* et,
                       const int* jo) {
        const size_t r = static_cast<size_t>(prow[lv[c]]);
        const bool chg = r != row;
        const double s0 = FX[row] + o0, s1 = FY[row] + o1, s5 = TZ[row] + o5;
        FX[row] = simd::pick(chg, s0, FX[row]);
        FY[row] = simd::pick(chg, s1, FY[row]);
        TZ[row] = simd::pick(chg, s5, TZ[row]);
        o0 = simd::pick(chg, 0.0, o0);
        o1 = simd::pick(chg, 0.0, o1);
        o5 = simd::pick(chg, 0.0, o5);
        row = r;
        if ((slipped >> l) & 1) e_slip += es[l];
        if (tally) e_strain += et[l];
        o0 -= fo[0][l]; o1 -= fo[1][l]; o5 += fo[2][l];
        const int j = jo[l], xs = xslot[lv[c]];
        if (xs < 0) {
          FX[j] += fo[0][l]; FY[j] += fo[1][l]; TZ[j] += fo[3][l];
        } else {
          double* t = xbuf + static_cast<size_t>(xs) * XS;
          t[0] = fo[0][l]; t[1] = fo[1][l]; t[2] = fo[3][l];
        }
      };
      int c = 0;
      {
        double fo[4][W], es[W] = {}, et[W] = {};
        int jo[W];
        for (; c + W <= nlive; c += W) {
          const int sl = plane_lanes<W>(law, X, Y, VX, VY, WZ, R, nbr, lv, prow, c, hist, update, tally, dt, mu, fo,
                                        es, et, jo);
          for (int l = 0; l < W; ++l) apply(c + l, l, sl, fo, es, et, jo);
        }
      }
      {
        double fo[4][1], es[1] = {}, et[1] = {};
        int jo[1];
        for (; c < nlive; ++c) {
          const int sl = plane_lanes<1>(law, X, Y, VX, VY, WZ, R, nbr, lv, prow, c, hist, update, tally, dt, mu, fo,
                                        es, et, jo);
          apply(c, 0, sl, fo, es, et, jo);
        }
      }
      for (; row < hi; ++row) {
        FX[row] += o0; FY[row] += o1; TZ[row] += o5;
        o0 = o1 = o5 = 0;
      }
    }
  }
  if (!lanes_done)
  for (size_t i = lo; i < hi; ++i) {
    const double xi = X[i], yi = Y[i], zi = D2 ? 0.0 : Z[i], ri = R[i];
    double own[6] = {0, 0, 0, 0, 0, 0};  // row i's own sum (F; T), added at the row's end
    for (int c = lrow[i - lo]; c < lrow[i - lo + 1]; ++c) {
      const int q = lv[c];
      const int j = nbr[q];
      const double dx = dom.min_image(0, X[j] - xi), dy = dom.min_image(1, Y[j] - yi),
                   dz = D2 ? 0.0 : dom.min_image(2, Z[j] - zi);
      const double rj = R[j], rsum = ri + rj;
      const double d2 = dx * dx + dy * dy + dz * dz;
      double* h = hist + static_cast<size_t>(q) * hs;
      // One division for 1/d and 1/(ri + rj) (the loop is bound by the divider; both depend on
      // positions only, so a restarted run's set-up finds the very same values).
      const double d = std::sqrt(d2), rinv = 1.0 / (d * rsum);
      const double inv = rsum * rinv, inv_rsum = d * rinv;
      const double nx = dx * inv, ny = dy * inv, nz = dz * inv;
      const double delta = rsum - d;
      const NormalLaw L = law(ri, rj, M[i], M[j], delta, inv_rsum);

      // Relative velocity of j's contact point with respect to i's.
      const double Wx = D2 ? 0.0 : ri * WX[i] + rj * WX[j], Wy = D2 ? 0.0 : ri * WY[i] + rj * WY[j],
                   Wz = ri * WZ[i] + rj * WZ[j];
      const double vrx = VX[j] - VX[i], vry = VY[j] - VY[i], vrz = D2 ? 0.0 : VZ[j] - VZ[i];
      const double vn = vrx * nx + vry * ny + vrz * nz;
      // W x n
      const double cx = Wy * nz - Wz * ny, cy = Wz * nx - Wx * nz, cz = D2 ? 0.0 : Wx * ny - Wy * nx;
      const double ux = vrx - cx, uy = vry - cy, uz = vrz - cz;
      const double un = ux * nx + uy * ny + uz * nz;
      const double utx = ux - un * nx, uty = uy - un * ny, utz = D2 ? 0.0 : uz - un * nz;

      // Dashpot.
      double fd = 0.0;
      if constexpr (has_fd) {
        fd = -L.cn * vn;
        if (update) e_damp += -0.5 * (h[3] + fd) * vn * dt;
        h[3] = fd;
      }

      // Shear spring: rotate the stored force onto the current tangent plane (keeping its size),
      // add the increment, cap by Coulomb.
      double sx, sy, sz = 0.0;
      const double ks = L.ks;
      double fo[S];
      if constexpr (D2) {
        // In the plane the shear force is fs t with t = z x n = (-ny, nx), and hist[2] (the z
        // component, always 0 in 2D) keeps the signed size fs: the rotation onto the new tangent
        // keeps fs, exactly, with no square root. hist[0..1] hold the vector fs t for dumps.
        const double tx = -ny, ty = nx;
        double fs = h[2];
        if (update) {
          const double f0 = fs;
          const double ut = vrx * tx + vry * ty - Wz;  // u . t (W x n = Wz t)
          fs -= ks * ut * dt;
          const double fmax = mu * L.fn;
          if (fs * fs > fmax * fmax) {
            fs = std::copysign(fmax, fs);
            const double w = -0.5 * (f0 + fs) * ut * dt;
            e_slip += w - (ks > 0.0 ? 0.5 * (fs * fs - f0 * f0) / ks : 0.0);
          }
        }
        sx = fs * tx; sy = fs * ty;
        h[0] = sx; h[1] = sy; h[2] = fs;
        // force on j, torques on i and j: n x Fs = fs z
        const double fnt = L.fn + fd;
        fo[0] = fnt * nx + sx; fo[1] = fnt * ny + sy; fo[2] = -ri * fs; fo[3] = -rj * fs;
        if (tally) e_strain += L.strain + (ks > 0.0 ? 0.5 * fs * fs / ks : 0.0);
      } else {
        // At the set-up evaluation the geometry is the one the force was last rotated to, so it is
        // used as stored (a restarted run then recomputes the very same forces, bit for bit) unless
        // the particles were moved between runs.
        sx = h[0]; sy = h[1]; sz = h[2];
        const double s2 = sx * sx + sy * sy + sz * sz;
        const double sn = sx * nx + sy * ny + sz * nz;
        if (s2 > 0.0 && (update || sn * sn > 1e-24 * s2)) {
          sx -= sn * nx; sy -= sn * ny; sz -= sn * nz;
          const double p2 = sx * sx + sy * sy + sz * sz;
          if (p2 > 0.0) {
            const double scale = std::sqrt(s2 / p2);
            sx *= scale; sy *= scale; sz *= scale;
          }
        }
        if (update) {
          const double ox = sx, oy = sy, oz = sz, o2 = sx * sx + sy * sy + sz * sz;
          sx -= ks * utx * dt; sy -= ks * uty * dt; sz -= ks * utz * dt;
          const double fmax = mu * L.fn;
          const double f2 = sx * sx + sy * sy + sz * sz;
          if (f2 > fmax * fmax) {
            const double scale = fmax > 0.0 ? fmax / std::sqrt(f2) : 0.0;
            sx *= scale; sy *= scale; sz *= scale;
            const double w = -0.5 * ((ox + sx) * utx + (oy + sy) * uty + (oz + sz) * utz) * dt;
            const double n2 = sx * sx + sy * sy + sz * sz;
            e_slip += w - (ks > 0.0 ? 0.5 * (n2 - o2) / ks : 0.0);
          }
        }
        h[0] = sx; h[1] = sy; h[2] = sz;
        // Forces and torques: force on j, torques on i and on j (n x Fs).
        const double fnt = L.fn + fd;
        const double mx = ny * sz - nz * sy, my = nz * sx - nx * sz, mz = nx * sy - ny * sx;
        fo[0] = fnt * nx + sx; fo[1] = fnt * ny + sy; fo[2] = fnt * nz + sz;
        fo[3] = -ri * mx; fo[4] = -ri * my; fo[5] = -ri * mz;
        fo[6] = -rj * mx; fo[7] = -rj * my; fo[8] = -rj * mz;
        if (tally) e_strain += L.strain + (ks > 0.0 ? 0.5 * (sx * sx + sy * sy + sz * sz) / ks : 0.0);
      }

      // Rolling resistance (PFC's rolling-resistance linear model): an incremental moment
      // Mr -= kr (w_j - w_i)_bending dt with kr = ks Rbar^2, Rbar = ri rj / (ri + rj), capped at
      // mu_r Rbar Fn; +Mr acts on j, -Mr on i. Work beyond the cap is slip dissipation.
      if constexpr (has_roll) {
        double* m = h + roll_at;
        const double rb = ri * rj / rsum, kr = ks * rb * rb;
        double dwx = D2 ? 0.0 : WX[j] - WX[i], dwy = D2 ? 0.0 : WY[j] - WY[i], dwz = WZ[j] - WZ[i];
        double mx = D2 ? 0.0 : m[0], my = D2 ? 0.0 : m[1], mz = m[2];
        if constexpr (!D2) {  // bending only: no twist about the normal; keep the moment in the plane
          const double wn = dwx * nx + dwy * ny + dwz * nz;
          dwx -= wn * nx; dwy -= wn * ny; dwz -= wn * nz;
          const double m2 = mx * mx + my * my + mz * mz, mn = mx * nx + my * ny + mz * nz;
          if (m2 > 0.0 && update) {
            mx -= mn * nx; my -= mn * ny; mz -= mn * nz;
            const double p2 = mx * mx + my * my + mz * mz;
            if (p2 > 0.0) { const double sc = std::sqrt(m2 / p2); mx *= sc; my *= sc; mz *= sc; }
          }
        }
        if (update) {
          const double ox = mx, oy = my, oz = mz, o2 = mx * mx + my * my + mz * mz;
          mx -= kr * dwx * dt; my -= kr * dwy * dt; mz -= kr * dwz * dt;
          const double mmax = law.mu_r * rb * L.fn;
          const double m2 = mx * mx + my * my + mz * mz;
          if (m2 > mmax * mmax) {
            const double sc = mmax > 0.0 ? mmax / std::sqrt(m2) : 0.0;
            mx *= sc; my *= sc; mz *= sc;
            const double w = -0.5 * ((ox + mx) * dwx + (oy + my) * dwy + (oz + mz) * dwz) * dt;
            e_slip += w - (kr > 0.0 ? 0.5 * (mx * mx + my * my + mz * mz - o2) / kr : 0.0);
          }
        }
        m[0] = mx; m[1] = my; m[2] = mz;
        if constexpr (D2) {
          fo[2] -= mz; fo[3] += mz;
        } else {
          fo[3] -= mx; fo[4] -= my; fo[5] -= mz;
          fo[6] += mx; fo[7] += my; fo[8] += mz;
        }
        if (tally && kr > 0.0) e_strain += 0.5 * (mx * mx + my * my + mz * mz) / kr;
      }
      const int xs = xslot[q];
      if constexpr (D2) {
        own[0] -= fo[0]; own[1] -= fo[1]; own[5] += fo[2];
        if (xs < 0) {
          FX[j] += fo[0]; FY[j] += fo[1]; TZ[j] += fo[3];
        } else {
          double* t = xbuf + static_cast<size_t>(xs) * XS;
          t[0] = fo[0]; t[1] = fo[1]; t[2] = fo[3];
        }
      } else {
        own[0] -= fo[0]; own[1] -= fo[1]; own[2] -= fo[2];
        own[3] += fo[3]; own[4] += fo[4]; own[5] += fo[5];
        if (xs < 0) {
          FX[j] += fo[0]; FY[j] += fo[1]; FZ[j] += fo[2];
          TX[j] += fo[6]; TY[j] += fo[7]; TZ[j] += fo[8];
        } else {
          double* t = xbuf + static_cast<size_t>(xs) * XS;
          t[0] = fo[0]; t[1] = fo[1]; t[2] = fo[2]; t[3] = fo[6]; t[4] = fo[7]; t[5] = fo[8];
        }
      }
    }
    FX[i] += own[0]; FY[i] += own[1]; TZ[i] += own[5];
    if constexpr (!D2) { FZ[i] += own[2]; TX[i] += own[3]; TY[i] += own[4]; }
  }
  es[0] += e_slip; es[1] += e_damp + e_damp_off; es[2] += e_strain;
  }, [&](int c) { cross.add(p, D2 ? 2 : 3, rows[static_cast<size_t>(c)], rows[static_cast<size_t>(c) + 1], touch); },
  esum);
  if (coincident) {
    for (size_t i = 0; i < n; ++i)
      for (int q = first[i]; q < first[i + 1]; ++q) {
        const int j = nbr[q];
        const double dx = dom.min_image(0, X[j] - X[i]), dy = dom.min_image(1, Y[j] - Y[i]),
                     dz = D2 ? 0.0 : dom.min_image(2, Z[j] - Z[i]);
        if (dx * dx + dy * dy + dz * dz == 0.0)
          throw RuntimeError(fmt::format("step {}: particles {} and {} are at the same position; the contact "
                                         "normal is undefined", sim.step, p.tag[i], p.tag[j]));
      }
  }
  sim.energy.slip += esum[0];
  sim.energy.damping += esum[1];
  if (tally) sim.energy.contact_strain += esum[2];
}

// Dispatches on the dimension.
template <class Kernel>
void run_pair_loop(Simulation& sim, const Kernel& law) {
  // History: [Fs(3)] [+ previous dashpot force (1)] [+ rolling moment (3) when law.mu_r > 0].
  const bool roll = law.mu_r > 0.0;
  const bool fd = sim.neighbor.hsize - (roll ? 3 : 0) >= 4;
  const bool d2 = sim.domain.dimension == 2;
  if (d2) {
    if (roll) fd ? pair_loop<true, true, true>(sim, law) : pair_loop<true, false, true>(sim, law);
    else fd ? pair_loop<true, true, false>(sim, law) : pair_loop<true, false, false>(sim, law);
  } else {
    if (roll) fd ? pair_loop<false, true, true>(sim, law) : pair_loop<false, false, true>(sim, law);
    else fd ? pair_loop<false, true, false>(sim, law) : pair_loop<false, false, false>(sim, law);
  }
}

}  // namespace cleave::contact
