// contact_style hertz: Hertz-Mindlin no-slip contact (LAMMPS granular hertz/material + mindlin,
// without dashpots; PFC's hertz model).
//
//   contact_style hertz emod E poisson NU friction MU
//
// Both particles are of one material: E* = E / (2 (1 - NU^2)), G = E / (2 (1 + NU)),
// G* = G / (2 (2 - NU)), R* = ri rj / (ri + rj). With a = sqrt(R* delta):
//   Fn = 4/3 E* a delta = 4/3 E* sqrt(R*) delta^1.5,   ks = 8 G* a   (Mindlin, no micro-slip)
// and the incremental Coulomb-capped shear spring of the linear model (contact/pair_kernel.hpp).
// Strain energy: 2/5 Fn delta + 0.5 |Fs|^2 / ks (the shear term is exact only at fixed ks).
// 2D: the same (sphere) formulas are used for disks; only the masses are disk masses.
// Time step and walls need a linear stiffness: the tangent stiffness dFn/ddelta = 2 E* a taken at a
// reference overlap of 1 % of R* (R* = r for a wall), i.e. kn = 0.2 E* R*, ks = kn 2 (1 - NU)/(2 - NU).
#include <cmath>

#include "contact/hertz_kernel.hpp"
#include "contact/pair_loop.hpp"
#include "core/simulation.hpp"

namespace cleave {
namespace {

using contact::HertzKernel;

constexpr double kRefOverlap = 0.01;  // reference overlap / R* for linearised stiffnesses

class ContactHertz : public ContactStyle {
 public:
  static constexpr const char* doc =
      "contact_style hertz emod E poisson NU friction MU  (Hertz-Mindlin: Fn = 4/3 E* sqrt(R*) d^1.5, "
      "ks = 8 G* sqrt(R* d), Coulomb slip; same formulas in 2D)";

  explicit ContactHertz(StyleArgs& a) : ContactStyle(a) {
    auto& ar = a.args;
    bool have_e = false, have_nu = false, have_mu = false;
    double e = 0, nu = 0, mu = 0;
    while (!ar.done()) {
      std::string kw = ar.keyword({"emod", "poisson", "friction"});
      if (kw == "emod") { e = ar.number("emod", Quantity::Stress, Check::Positive); have_e = true; }
      else if (kw == "poisson") {
        nu = ar.number("poisson", Quantity::None);
        if (!(nu > -1.0 && nu < 0.5)) ar.fail("poisson ratio must be in (-1, 0.5)");
        have_nu = true;
      } else { mu = ar.number("friction", Quantity::None, Check::NonNegative); have_mu = true; }
    }
    if (!have_e) a.cmd.fail("hertz: missing `emod E`");
    if (!have_nu) a.cmd.fail("hertz: missing `poisson NU`");
    if (!have_mu) a.cmd.fail("hertz: missing `friction MU` (use `friction 0` for frictionless contacts)");
    double g = e / (2.0 * (1.0 + nu));
    k_ = HertzKernel{e / (2.0 * (1.0 - nu * nu)), g / (2.0 * (2.0 - nu)), mu};
  }

  int history_size() const override { return 3; }
  void compute(Simulation& sim) override { contact::run_pair_loop(sim, k_); }

  double normal_stiffness(double ri, double rj, const Simulation&) const override {
    double rstar = rj > 0 ? ri * rj / (ri + rj) : ri;
    return 2.0 * k_.estar * rstar * std::sqrt(kRefOverlap);
  }
  WallLaw wall_law(double r, const Simulation& sim) const override {
    double kn = normal_stiffness(r, 0.0, sim);
    return WallLaw{kn, kn * 4.0 * k_.gstar / k_.estar, k_.mu};
  }

 private:
  HertzKernel k_;
};

}  // namespace

CLEAVE_REGISTER(ContactStyle, "hertz", ContactHertz)

}  // namespace cleave
