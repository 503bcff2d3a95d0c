// Fixes act on a group at set points of every step (LAMMPS's fix hooks), and can expose values
// to variables and thermo as f_ID (scalar) and f_ID[i] (vector, 1-based).
#pragma once
#include <optional>
#include <string>

#include "core/registry.hpp"

namespace cleave {

class Restart;

class Fix {
 public:
  static constexpr const char* kind = "fix";
  explicit Fix(StyleArgs& a);
  virtual ~Fix() = default;

  virtual void init(Simulation&) {}               // before each run (after the deck changed things)
  virtual void setup(Simulation&) {}              // at run start, after the first force computation
  virtual void initial_integrate(Simulation&) {}  // first half of velocity Verlet
  virtual void post_force(Simulation&) {}         // after pair and bond forces (walls, setforce, gravity)
  virtual void final_integrate(Simulation&) {}    // second half
  virtual void end_of_step(Simulation&) {}        // after the step (halt checks, averaging)
  virtual std::optional<double> scalar() const { return std::nullopt; }
  virtual std::optional<double> vector(int i) const { return std::nullopt; }  // i is 1-based
  // Energy stored in the fix (wall springs) for the energy balance.
  virtual double stored_energy() const { return 0.0; }
  // Restart state beyond per-particle arrays (which Particles carries by itself).
  virtual void pack_restart(std::vector<double>& buf) const {}
  virtual void unpack_restart(const std::vector<double>& buf) {}
  // Particle positions this fix prescribes (move, wall) are integrated here, not by nve.
  virtual bool integrates() const { return false; }
  // The largest normal stiffness (N/m) this fix can put on one particle of its group, e.g. a wall's
  // kn; `timestep auto` counts it like one more contact of every particle in the group. 0: none.
  virtual double contact_stiffness(const Simulation&) const { return 0.0; }

  std::string id, group, style;
  uint32_t groupbit = 1;
};

class Compute {
 public:
  static constexpr const char* kind = "compute";
  explicit Compute(StyleArgs& a);
  virtual ~Compute() = default;
  virtual std::optional<double> scalar(Simulation&) { return std::nullopt; }
  virtual std::optional<double> vector(Simulation&, int i) { return std::nullopt; }
  std::string id, group, style;
  uint32_t groupbit = 1;
};

}  // namespace cleave
