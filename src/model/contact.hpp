// Contact styles: the force law between touching particles (and a particle and a wall).
// A style loops over the whole neighbour list itself inside compute(), so the per-contact work is
// an inlined kernel: one virtual call per step, none per contact.
#pragma once
#include "core/registry.hpp"

namespace cleave {

struct WallLaw {
  double kn = 0, ks = 0, mu = 0;
};

class ContactStyle {
 public:
  static constexpr const char* kind = "contact";
  explicit ContactStyle(StyleArgs&) {}
  virtual ~ContactStyle() = default;

  // Doubles of history per neighbour pair (tangential spring, ...); kept across rebuilds by tag pair.
  virtual int history_size() const = 0;
  // Adds contact forces and torques for every pair of sim.neighbor; accumulates slip dissipation in
  // sim.energy; when sim.energy.tally is set also stores the contact strain energy.
  virtual void compute(Simulation& sim) = 0;
  // Normal stiffness of a contact between radii ri and rj (rj <= 0: a wall), for timestep estimates.
  virtual double normal_stiffness(double ri, double rj, const Simulation& sim) const = 0;
  // The law a wall uses with a particle of radius r unless the wall sets its own.
  virtual WallLaw wall_law(double r, const Simulation& sim) const = 0;
  // Largest distance beyond touching at which the style still acts (0 for purely repulsive laws).
  virtual double interaction_gap() const { return 0.0; }
};

}  // namespace cleave
