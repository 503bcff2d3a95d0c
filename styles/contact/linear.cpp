// contact_style linear: PFC's linear contact model (LAMMPS gran/hooke/history without the
// tangential dashpot).
//
//   contact_style linear kn KN ks KS friction MU [damp_normal BETA]
//   contact_style linear emod E kratio K friction MU [damp_normal BETA]
//
// Normal force Fn = kn delta while the particles overlap (delta > 0; no tension), tangential force
// incremental (Fs <- Fs - ks dUs, rotated with the contact plane) with |Fs| <= MU Fn (Coulomb, slip
// energy tracked). `emod` is PFC's deformability form: kn = A E / L with L = ri + rj and
// A = 2 r t in 2D (t = `thickness`), A = pi r^2 in 3D, r = min(ri, rj); ks = kn / K.
// `damp_normal BETA` adds a normal dashpot at the fraction BETA of critical damping,
// c = 2 BETA sqrt(m* kn) with m* = mi mj / (mi + mj); the coefficient of restitution is then
// exp(-pi BETA / sqrt(1 - BETA^2)); its work goes to the damping energy.
// Walls (fix wall_move without kn/ks/friction) use the same law with L = r, A from r, m* = m.
#include "contact/linear_kernel.hpp"
#include "contact/pair_loop.hpp"
#include "core/simulation.hpp"

namespace cleave {
namespace {

using contact::LinearKernel;

class ContactLinear : public ContactStyle {
 public:
  static constexpr const char* doc =
      "contact_style linear kn KN ks KS friction MU [damp_normal BETA] [rolling MU_R] | "
      "contact_style linear emod E kratio K friction MU [damp_normal BETA]  "
      "(PFC linear model: Fn = kn overlap, incremental shear spring with Coulomb slip; emod: kn = A E / (ri + rj), "
      "A = 2 min(r) t in 2D, pi min(r)^2 in 3D, ks = kn / K; damp_normal: fraction of critical normal damping)";

  explicit ContactLinear(StyleArgs& a) : ContactStyle(a) {
    auto& ar = a.args;
    bool have_kn = false, have_ks = false, have_e = false, have_k = false, have_mu = false;
    k_ = LinearKernel{false, 0, 0, 0, 0, 0, 0, a.sim.domain.dimension == 2, a.sim.domain.thickness};
    if (ar.done()) a.cmd.fail("linear: expected `kn KN ks KS friction MU` or `emod E kratio K friction MU`");
    while (!ar.done()) {
      std::string kw = ar.keyword({"kn", "ks", "emod", "kratio", "friction", "damp_normal", "rolling"});
      if (kw == "rolling") { k_.mu_r = ar.number("rolling resistance coefficient", Quantity::None, Check::NonNegative); continue; }
      if (kw == "kn") { k_.kn = ar.number("kn", Quantity::Stiffness, Check::Positive); have_kn = true; }
      else if (kw == "ks") { k_.ks = ar.number("ks", Quantity::Stiffness, Check::NonNegative); have_ks = true; }
      else if (kw == "emod") { k_.emod = ar.number("emod", Quantity::Stress, Check::Positive); have_e = true; }
      else if (kw == "kratio") { k_.kratio = ar.number("kratio", Quantity::None, Check::Positive); have_k = true; }
      else if (kw == "friction") { k_.mu = ar.number("friction", Quantity::None, Check::NonNegative); have_mu = true; }
      else k_.beta = ar.number("damp_normal", Quantity::None, Check::OpenFraction);
    }
    if ((have_kn || have_ks) && (have_e || have_k))
      a.cmd.fail("linear: give either `kn ... ks ...` or `emod ... kratio ...`, not both");
    if (have_kn || have_ks) {
      if (!have_kn) a.cmd.fail("linear: `ks` needs `kn`");
      if (!have_ks) a.cmd.fail("linear: `kn` needs `ks` (the shear stiffness)");
    } else if (have_e || have_k) {
      if (!have_e) a.cmd.fail("linear: `kratio` needs `emod`");
      if (!have_k) a.cmd.fail("linear: `emod` needs `kratio` (kn/ks)");
      k_.emod_form = true;
      k_.inv_kratio = 1.0 / k_.kratio;
    } else {
      a.cmd.fail("linear: missing stiffness: `kn KN ks KS` or `emod E kratio K`");
    }
    if (!have_mu) a.cmd.fail("linear: missing `friction MU` (use `friction 0` for frictionless contacts)");
  }

  int history_size() const override { return (k_.beta > 0.0 ? 4 : 3) + (k_.mu_r > 0.0 ? 3 : 0); }

  void compute(Simulation& sim) override {
    // The dimension and thickness are read at every step: `thickness` may come after contact_style.
    k_.d2 = sim.domain.dimension == 2;
    k_.thickness = sim.domain.thickness;
    contact::run_pair_loop(sim, k_);
  }

  double normal_stiffness(double ri, double rj, const Simulation& sim) const override {
    LinearKernel k = k_;
    k.d2 = sim.domain.dimension == 2;
    k.thickness = sim.domain.thickness;
    return k.kn_of(ri, rj);
  }

  WallLaw wall_law(double r, const Simulation& sim) const override {
    double kn = normal_stiffness(r, 0.0, sim);
    return WallLaw{kn, k_.ks_of(kn), k_.mu};
  }

 private:
  LinearKernel k_;
};

}  // namespace

CLEAVE_REGISTER(ContactStyle, "linear", ContactLinear)

}  // namespace cleave
