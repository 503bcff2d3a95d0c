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

#include "core/simulation.hpp"

namespace cleave {
namespace {

inline double sgn(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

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
  }

  void init(Simulation& sim) override {
    skip_ = 0;
    for (auto& f : sim.fixes)
      if (f.get() != this && f->integrates()) skip_ |= f->groupbit;
    if (damped_) sim.particles.add_peratom(name_, 6);
  }

  // The damping forces for the first half kick of the run, from the set-up forces.
  void setup(Simulation& sim) override {
    if (damped_) damping_forces(sim);
  }

  void initial_integrate(Simulation& sim) override {
    auto& p = sim.particles;
    const double dt = sim.dt, dth = 0.5 * dt;
    const bool d2 = sim.domain.dimension == 2;
    const double* fd = damped_ ? sim.particles.add_peratom(name_, 6).data() : nullptr;
    double edamp = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      if (!selected(p, i)) continue;
      const double im = dth / p.mass[i], ii = dth / p.inertia[i];
      double fx = p.fx[i], fy = p.fy[i], fz = p.fz[i], tx = p.tx[i], ty = p.ty[i], tz = p.tz[i];
      const double* g = fd ? fd + 6 * i : nullptr;
      if (g) { fx += g[0]; fy += g[1]; fz += g[2]; tx += g[3]; ty += g[4]; tz += g[5]; }
      p.vx[i] += im * fx;
      p.vy[i] += im * fy;
      p.wz[i] += ii * tz;
      if (d2) {
        p.vz[i] = 0; p.wx[i] = 0; p.wy[i] = 0;
      } else {
        p.vz[i] += im * fz;
        p.wx[i] += ii * tx;
        p.wy[i] += ii * ty;
      }
      if (g) edamp -= dth * (g[0] * p.vx[i] + g[1] * p.vy[i] + g[2] * p.vz[i] + g[3] * p.wx[i] + g[4] * p.wy[i] +
                             g[5] * p.wz[i]);
      p.x[i] += dt * p.vx[i];
      p.y[i] += dt * p.vy[i];
      if (!d2) p.z[i] += dt * p.vz[i];
    }
    sim.energy.damping += edamp;
  }

  void final_integrate(Simulation& sim) override {
    auto& p = sim.particles;
    const double dth = 0.5 * sim.dt;
    const bool d2 = sim.domain.dimension == 2;
    double* fd = damped_ ? p.add_peratom(name_, 6).data() : nullptr;
    double edamp = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      if (!selected(p, i)) {
        if (fd) for (int k = 0; k < 6; ++k) fd[6 * i + k] = 0;
        continue;
      }
      const double im = dth / p.mass[i], ii = dth / p.inertia[i];
      double fx = p.fx[i], fy = p.fy[i], fz = p.fz[i], tx = p.tx[i], ty = p.ty[i], tz = p.tz[i];
      if (fd) {  // new damping forces from these forces and the half-step velocities, then their work
        double* g = fd + 6 * i;
        damping_force(p, i, d2, g);
        edamp -= dth * (g[0] * p.vx[i] + g[1] * p.vy[i] + g[2] * p.vz[i] + g[3] * p.wx[i] + g[4] * p.wy[i] +
                        g[5] * p.wz[i]);
        fx += g[0]; fy += g[1]; fz += g[2]; tx += g[3]; ty += g[4]; tz += g[5];
      }
      p.vx[i] += im * fx;
      p.vy[i] += im * fy;
      p.wz[i] += ii * tz;
      if (!d2) {
        p.vz[i] += im * fz;
        p.wx[i] += ii * tx;
        p.wy[i] += ii * ty;
      }
    }
    sim.energy.damping += edamp;
  }

 private:
  bool selected(const Particles& p, size_t i) const {
    return (p.mask[i] & groupbit) && !(p.mask[i] & skip_) && p.mass[i] > 0;
  }

  // Fd of particle i from its current force and velocity (the half-step velocity inside a step).
  void damping_force(const Particles& p, size_t i, bool d2, double* g) const {
    const double gm = gamma_ * p.mass[i], gi = gamma_ * p.inertia[i];
    g[0] = -alpha_ * std::abs(p.fx[i]) * sgn(p.vx[i]) - gm * p.vx[i];
    g[1] = -alpha_ * std::abs(p.fy[i]) * sgn(p.vy[i]) - gm * p.vy[i];
    g[5] = -alpha_ * std::abs(p.tz[i]) * sgn(p.wz[i]) - gi * p.wz[i];
    if (d2) {
      g[2] = g[3] = g[4] = 0;
    } else {
      g[2] = -alpha_ * std::abs(p.fz[i]) * sgn(p.vz[i]) - gm * p.vz[i];
      g[3] = -alpha_ * std::abs(p.tx[i]) * sgn(p.wx[i]) - gi * p.wx[i];
      g[4] = -alpha_ * std::abs(p.ty[i]) * sgn(p.wy[i]) - gi * p.wy[i];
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
  std::string name_;
};

}  // namespace

CLEAVE_REGISTER(Fix, "nve/sphere", FixNVESphere)

}  // namespace cleave
