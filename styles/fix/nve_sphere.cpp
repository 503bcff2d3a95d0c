// fix ID GROUP nve/sphere [damp/local ALPHA] [damp/viscous GAMMA]
//
// Velocity Verlet for translation and rotation of spheres/disks (LAMMPS nve/sphere):
//   v += dt/2 F/m, w += dt/2 T/I;  x += dt v   (initial_integrate)
//   v += dt/2 F/m, w += dt/2 T/I               (final_integrate, with the new forces)
// In 2D only x, y, vx, vy and wz move (vz, wx, wy stay 0).
//
// damp/local ALPHA: PFC's local non-viscous damping. Each force and torque component gets
// Fd = -ALPHA |F| sign(v) (sign of the velocity at the half step). The damping force of a force
// evaluation is used in both half kicks around it (stored per particle), so the scheme stays
// time-symmetric and its work (trapezoid rule over the displacement v dt) goes to energy.damping;
// with it the energy balance closes.
// damp/viscous GAMMA: mass-proportional viscous damping Fd = -GAMMA m v, Td = -GAMMA I w (GAMMA in
// 1/s), handled the same way (for a force-proportional LAMMPS-style F -= gamma v see fix viscous).
//
// Extension over LAMMPS: particles in the group of a fix that prescribes their motion
// (Fix::integrates(), e.g. fix move) are skipped, instead of being integrated twice.
#include <cmath>

#include "core/parallel.hpp"
#include "core/simulation.hpp"

namespace cleave {
namespace {

// Branch-free sign (velocity signs are random, so a branch here mispredicts half the time).
inline double sgn(double v) { return static_cast<double>((v > 0) - (v < 0)); }

// One component of the damping force: local (PFC) -alpha |F| sign(v) plus viscous -c v (c = gamma m
// or gamma I), from the force component F and the velocity component v.
inline double damp(double alpha, double c, double F, double v) { return -alpha * std::abs(F) * sgn(v) - c * v; }

class FixNVESphere : public Fix {
 public:
  static constexpr const char* doc =
      "fix ID GROUP nve/sphere [damp/local ALPHA] [damp/viscous GAMMA]  (velocity Verlet, translation and "
      "rotation; PFC local damping Fd = -ALPHA |F| sign(v); viscous Fd = -GAMMA m v; skips particles moved by "
      "fix move)";

  explicit FixNVESphere(StyleArgs& a) : Fix(a) {
    while (!a.args.done()) {
      std::string kw = a.args.keyword({"damp/local", "damp/viscous"});
      if (kw == "damp/local") alpha_ = a.args.number("damp/local", Quantity::None, Check::OpenFraction);
      else gamma_ = a.args.number("damp/viscous (1/s)", Quantity::None, Check::NonNegative);
    }
    damped_ = alpha_ > 0 || gamma_ > 0;
    name_ = "nve:" + id;
    inv_name_ = "nve:inv:" + id;
  }

  void init(Simulation& sim) override {
    skip_ = 0;
    for (auto& f : sim.fixes)
      if (f.get() != this && f->integrates()) skip_ |= f->groupbit;
    if (damped_) sim.particles.add_peratom(name_, 6);
  }

  // The damping forces for the first half kick of the run, from the set-up forces.
  void setup(Simulation& sim) override {
    fill_inverse(sim);
    if (damped_) damping_forces(sim);
  }

  void initial_integrate(Simulation& sim) override {
    if (sim.domain.dimension == 2) integrate_first<true>(sim);
    else integrate_first<false>(sim);
  }

  void final_integrate(Simulation& sim) override {
    if (sim.domain.dimension == 2) integrate_second<true>(sim);
    else integrate_second<false>(sim);
  }

 private:
  // dt/2 over mass and inertia per particle (0 for particles this fix does not move), refreshed at
  // every run set-up: a division per particle and half step less in the loops below.
  void fill_inverse(Simulation& sim) {
    auto& p = sim.particles;
    double* inv = p.add_peratom(inv_name_, 2).data();
    const double dth = 0.5 * sim.dt;
    for (size_t i = 0; i < p.size(); ++i) {
      const bool on = selected(p, i);
      inv[2 * i] = on ? dth / p.mass[i] : 0.0;
      inv[2 * i + 1] = on ? dth / p.inertia[i] : 0.0;
    }
    inv_dt_ = sim.dt;
  }
  const double* inverse(Simulation& sim) {
    auto* v = sim.particles.peratom(inv_name_);
    if (!v || v->size() != 2 * sim.particles.size() || inv_dt_ != sim.dt) fill_inverse(sim);
    return sim.particles.peratom(inv_name_)->data();
  }

  // Raw pointers to the particle arrays: the compiler may then keep values in registers across the
  // stores of a loop (through std::vector members it must assume that a store may move the data).
  struct Arrays {
    double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz;
    const double *fx, *fy, *fz, *tx, *ty, *tz, *mass, *inertia;
    explicit Arrays(Particles& p)
        : x(p.x.data()), y(p.y.data()), z(p.z.data()), vx(p.vx.data()), vy(p.vy.data()), vz(p.vz.data()),
          wx(p.wx.data()), wy(p.wy.data()), wz(p.wz.data()), fx(p.fx.data()), fy(p.fy.data()), fz(p.fz.data()),
          tx(p.tx.data()), ty(p.ty.data()), tz(p.tz.data()), mass(p.mass.data()), inertia(p.inertia.data()) {}
  };

  // Blocks of particles run on all threads; the damping work is summed in a fixed block order
  // (core/parallel.hpp), so the result has the same bits for any thread count.
  template <bool D2>
  void integrate_first(Simulation& sim) {
    auto& p = sim.particles;
    const double dt = sim.dt;
    const double* __restrict inv = inverse(sim);
    const double* __restrict fd = damped_ ? p.add_peratom(name_, 6).data() : nullptr;
    const Arrays A(p);
    double edamp = 0;
    par::block_reduce<1>(p.size(), scratch_, [&](size_t lo, size_t hi, double* e) {
      double ed = 0;
      for (size_t i = lo; i < hi; ++i) {
        const double im = inv[2 * i], ii = inv[2 * i + 1];
        if (im == 0.0) continue;
        double fx = A.fx[i], fy = A.fy[i], tz = A.tz[i];
        double fz = D2 ? 0.0 : A.fz[i], tx = D2 ? 0.0 : A.tx[i], ty = D2 ? 0.0 : A.ty[i];
        const double* g = fd ? fd + 6 * i : nullptr;
        if (g) {
          fx += g[0]; fy += g[1]; tz += g[5];
          if (!D2) { fz += g[2]; tx += g[3]; ty += g[4]; }
        }
        const double vx = A.vx[i] + im * fx, vy = A.vy[i] + im * fy, wz = A.wz[i] + ii * tz;
        A.vx[i] = vx; A.vy[i] = vy; A.wz[i] = wz;
        double vz = 0, wx = 0, wy = 0;
        if constexpr (!D2) {  // (in 2D they stay 0: no stores)
          vz = A.vz[i] + im * fz; wx = A.wx[i] + ii * tx; wy = A.wy[i] + ii * ty;
          A.vz[i] = vz; A.wx[i] = wx; A.wy[i] = wy;
        }
        if (g) {
          double w = g[0] * vx + g[1] * vy + g[5] * wz;
          if (!D2) w += g[2] * vz + g[3] * wx + g[4] * wy;
          ed -= 0.5 * dt * w;
        }
        A.x[i] += dt * vx;
        A.y[i] += dt * vy;
        if (!D2) A.z[i] += dt * vz;
      }
      e[0] += ed;
    }, &edamp);
    sim.energy.damping += edamp;
  }

  template <bool D2>
  void integrate_second(Simulation& sim) {
    auto& p = sim.particles;
    const double dth = 0.5 * sim.dt;
    const double* __restrict inv = inverse(sim);
    double* __restrict fd = damped_ ? p.add_peratom(name_, 6).data() : nullptr;
    const Arrays A(p);
    const double alpha = alpha_, gamma = gamma_;
    const bool viscous = gamma != 0.0;  // (else mass and inertia are not read: less memory traffic)
    double edamp = 0;
    par::block_reduce<1>(p.size(), scratch_, [&](size_t lo, size_t hi, double* e) {
      double ed = 0;
      for (size_t i = lo; i < hi; ++i) {
        const double im = inv[2 * i], ii = inv[2 * i + 1];
        if (im == 0.0) {
          if (fd) for (int k = 0; k < 6; ++k) fd[6 * i + k] = 0;
          continue;
        }
        double fx = A.fx[i], fy = A.fy[i], tz = A.tz[i];
        double fz = D2 ? 0.0 : A.fz[i], tx = D2 ? 0.0 : A.tx[i], ty = D2 ? 0.0 : A.ty[i];
        double vx = A.vx[i], vy = A.vy[i], wz = A.wz[i];
        double vz = D2 ? 0.0 : A.vz[i], wx = D2 ? 0.0 : A.wx[i], wy = D2 ? 0.0 : A.wy[i];
        if (fd) {  // new damping forces from these forces and the half-step velocities, then their work
          double* g = fd + 6 * i;
          const double gm = viscous ? gamma * A.mass[i] : 0.0, gi = viscous ? gamma * A.inertia[i] : 0.0;
          const double g0 = damp(alpha, gm, fx, vx), g1 = damp(alpha, gm, fy, vy), g5 = damp(alpha, gi, tz, wz);
          double g2 = 0, g3 = 0, g4 = 0;
          if constexpr (!D2) {
            g2 = damp(alpha, gm, fz, vz);
            g3 = damp(alpha, gi, tx, wx);
            g4 = damp(alpha, gi, ty, wy);
          }
          g[0] = g0; g[1] = g1; g[5] = g5;
          if constexpr (!D2) { g[2] = g2; g[3] = g3; g[4] = g4; }  // (0 in 2D since set-up)
          double w = g0 * vx + g1 * vy + g5 * wz;
          if (!D2) w += g2 * vz + g3 * wx + g4 * wy;
          ed -= dth * w;
          fx += g0; fy += g1; tz += g5;
          if (!D2) { fz += g2; tx += g3; ty += g4; }
        }
        A.vx[i] = vx + im * fx;
        A.vy[i] = vy + im * fy;
        A.wz[i] = wz + ii * tz;
        if constexpr (!D2) {
          A.vz[i] = vz + im * fz;
          A.wx[i] = wx + ii * tx;
          A.wy[i] = wy + ii * ty;
        }
      }
      e[0] += ed;
    }, &edamp);
    sim.energy.damping += edamp;
  }

  bool selected(const Particles& p, size_t i) const {
    return (p.mask[i] & groupbit) && !(p.mask[i] & skip_) && p.mass[i] > 0;
  }

  // Fd of particle i from its current force and velocity (the half-step velocity inside a step).
  void damping_force(const Particles& p, size_t i, bool d2, double* g) const {
    const double gm = gamma_ * p.mass[i], gi = gamma_ * p.inertia[i];
    g[0] = damp(alpha_, gm, p.fx[i], p.vx[i]);
    g[1] = damp(alpha_, gm, p.fy[i], p.vy[i]);
    g[5] = damp(alpha_, gi, p.tz[i], p.wz[i]);
    if (d2) {
      g[2] = g[3] = g[4] = 0;
    } else {
      g[2] = damp(alpha_, gm, p.fz[i], p.vz[i]);
      g[3] = damp(alpha_, gi, p.tx[i], p.wx[i]);
      g[4] = damp(alpha_, gi, p.ty[i], p.wy[i]);
    }
  }

  void damping_forces(Simulation& sim) {
    auto& p = sim.particles;
    double* fd = p.add_peratom(name_, 6).data();
    const bool d2 = sim.domain.dimension == 2;
    for (size_t i = 0; i < p.size(); ++i) {
      if (selected(p, i)) damping_force(p, i, d2, fd + 6 * i);
      else for (int k = 0; k < 6; ++k) fd[6 * i + k] = 0;
    }
  }

  double alpha_ = 0, gamma_ = 0;
  bool damped_ = false;
  uint32_t skip_ = 0;
  std::string name_, inv_name_;
  double inv_dt_ = 0;
  std::vector<double> scratch_;
};

}  // namespace

CLEAVE_REGISTER(Fix, "nve/sphere", FixNVESphere)

}  // namespace cleave
