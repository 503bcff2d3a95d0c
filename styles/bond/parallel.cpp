// bond_style parallel: PFC's linear parallel bond (Potyondy & Cundall 2004; PFC 5 "linearpbond" with
// inactive dashpots), a finite piece of cement between two particles that carries a force and a moment.
//
//   bond_style parallel emod E kratio K tensile MEAN STD shear MEAN STD
//              [cohesion C] [friction_angle PHI] [lambda L] [beta B] [seed S]
//              [distribution normal|weibull] [weibull_shape M]
//              [microcracks FRACTION APERTURE] [rate C RATE0]
//
// Geometry (R_a, R_b particle radii, t = 2D thickness):
//   R = lambda min(R_a, R_b);  2D: A = 2 R t, I = 2/3 R^3 t;  3D: A = pi R^2, I = pi R^4 / 4, J = pi R^4 / 2
//   kn = E / (R_a + R_b) (stiffness per unit area, Pa/m), ks = kn / K.
// Incremental force-displacement law, once per step (a second evaluation in the same step, as in a run's
// setup, adds nothing), from the relative motion at the contact point at mid-step (bond_util.hpp):
//   Fn += kn A dUn           (Fn > 0 is tension; dUn > 0 when the particles separate)
//   Fs := rot(Fs) - ks A dUs (shear force on b, kept in the current tangent plane)
//   Mb := rot(Mb) - kn I dthb, Mt -= ks J dtht (3D)   with dth = (w_b - w_a) dt split along n
//   force on b: -Fn n + Fs, moment on b: Mb + Mt n; a receives the opposite.
// Strength: sigma = Fn/A + beta |Mb| R / I, tau = |Fs|/A + beta |Mt| R / J (3D). The bond breaks in
// tension if sigma >= sigma_c, otherwise in shear if tau >= tau_c = c - (Fn/A) tan(phi), with c the bond's
// shear strength (cohesion) and Fn/A > 0 in tension, so compression raises the shear strength (PFC).
// Effects (docs/effect_*.md):
//   microcracks F a: a fraction F of the bonds (drawn at creation) are pre-existing open microcracks in
//     the cement: they carry no tension, shear or moment, and compression only once their normal
//     closure exceeds the aperture a: Fn = kn A min(0, Un + a) with Un the accumulated normal
//     displacement. They never break and count in nbond (crack_closure effect: the concave start).
//   rate C eps0: strengths scale by 1 + C ln(max(1, |dUn/dt| / (L eps0))), L = R_a + R_b, the bond's
//     normal strain rate (rate_dependence effect: stronger at faster loading).
#include <cmath>
#include <numbers>
#include <set>

#include <fmt/format.h>

#include "bond/bond_util.hpp"

namespace cleave {
namespace {

using namespace bondk;

class BondParallel : public BondStyle {
 public:
  static constexpr const char* doc =
      "bond_style parallel emod E kratio K tensile MEAN STD shear MEAN STD [cohesion C] [friction_angle PHI] "
      "[lambda L] [beta B] [seed S] [distribution normal|weibull] [weibull_shape M] "
      "[microcracks FRACTION APERTURE] [rate C RATE0]";

  // State slots of a bond (BondStore::state), in this order; see state_names().
  enum Slot : int {
    RAD, KN, KS, AREA, INER, POLAR, SIGC, TAUC, TANPHI, FN, FSX, FSY, FSZ, MBX, MBY, MBZ, MT, NX, NY, NZ, APERT, UN, LEN, NSLOT
  };

  explicit BondParallel(StyleArgs& sa) : BondStyle(sa) {
    Args& a = sa.args;
    std::set<std::string> seen;
    bool weibull = false;
    double shape = 0;
    size_t shape_pos = 0;
    while (!a.done()) {
      size_t at = a.pos();
      std::string kw = a.keyword({"emod", "kratio", "tensile", "shear", "cohesion", "friction_angle", "lambda",
                                  "beta", "seed", "distribution", "weibull_shape", "microcracks", "rate"});
      if (!seen.insert(kw).second) a.fail_at(at, "keyword '" + kw + "' given twice");
      if (kw == "emod") emod_ = a.number("emod", Quantity::Stress, Check::Positive);
      else if (kw == "kratio") kratio_ = a.number("kratio", Quantity::None, Check::Positive);
      else if (kw == "tensile") {
        ten_.mean = a.number("tensile strength mean", Quantity::Stress, Check::Positive);
        ten_.sd = a.number("tensile strength std", Quantity::Stress, Check::NonNegative);
      } else if (kw == "shear") {
        shr_.mean = a.number("shear strength mean", Quantity::Stress, Check::Positive);
        shr_.sd = a.number("shear strength std", Quantity::Stress, Check::NonNegative);
      } else if (kw == "cohesion") {
        cohesion_ = a.number("cohesion", Quantity::Stress, Check::NonNegative);
      } else if (kw == "friction_angle") {
        double phi = a.number("friction_angle", Quantity::Angle, Check::NonNegative);
        if (!(phi < 90)) a.fail(fmt::format("friction_angle = {} must be below 90 degrees", phi));
        tan_phi_ = std::tan(phi * std::numbers::pi / 180.0);
      } else if (kw == "lambda") lambda_ = a.number("lambda (radius multiplier)", Quantity::None, Check::Positive);
      else if (kw == "beta") beta_ = a.number("beta (moment-contribution factor)", Quantity::None, Check::Fraction);
      else if (kw == "seed") seed_ = static_cast<uint64_t>(a.integer("seed", Check::NonNegative));
      else if (kw == "distribution") weibull = a.choice("distribution", {"normal", "weibull"}) == "weibull";
      else if (kw == "microcracks") {
        crack_fraction_ = a.number("microcrack fraction", Quantity::None, Check::Fraction);
        aperture_ = a.number("microcrack aperture", Quantity::Length, Check::NonNegative);
      } else if (kw == "rate") {
        rate_c_ = a.number("rate coefficient C", Quantity::None, Check::NonNegative);
        rate_ref_ = a.number("reference strain rate RATE0 (1/s)", Quantity::None, Check::Positive);
      } else if (kw == "weibull_shape") {
        shape_pos = a.pos();
        shape = a.number("weibull_shape", Quantity::None, Check::Positive);
      }
    }
    const Command& c = sa.cmd;
    for (const char* req : {"emod", "kratio", "tensile"})
      if (!seen.count(req)) c.fail(fmt::format("missing keyword '{}' (syntax: {})", req, doc));
    if (seen.count("shear") && seen.count("cohesion"))
      c.fail("give the shear strength either as 'shear MEAN STD' (drawn per bond) or as 'cohesion C' (the same "
             "for every bond), not both");
    if (!seen.count("shear") && !seen.count("cohesion"))
      c.fail(fmt::format("missing keyword 'shear' (or 'cohesion') (syntax: {})", doc));
    if (seen.count("weibull_shape") && !weibull)
      c.fail_at(shape_pos, "weibull_shape needs 'distribution weibull'");
    has_cohesion_ = seen.count("cohesion") > 0;
    if (weibull) {
      ten_.set_weibull(shape);
      if (!has_cohesion_) shr_.set_weibull(shape);
      if (shape > 0 && (ten_.sd > 0 || shr_.sd > 0))
        sa.sim.message(fmt::format(
            "bond_style parallel: weibull_shape {:g} sets the scatter; the STD values are not used (the "
            "standard deviations are {:.4g} Pa tensile, {:.4g} Pa shear)",
            shape, ten_.actual_sd(), has_cohesion_ ? 0.0 : shr_.actual_sd()));
    }
    rng_ = Rng(seed_);
    last_step_ = sa.sim.step;
  }

  int state_size() const override { return NSLOT; }
  std::vector<std::string> state_names() const override {
    return {"radius", "kn", "ks", "A", "I", "J", "sigma_c", "tau_c", "tan_phi", "fn",
            "fs_x", "fs_y", "fs_z", "mb_x", "mb_y", "mb_z", "mt", "n_x", "n_y", "n_z",
            "aperture", "un", "length"};
  }

  void init_bond(Simulation& sim, size_t k, int i, int j) override {
    const auto& p = sim.particles;
    double* s = sim.bonds.st(k);
    for (int q = 0; q < NSLOT; ++q) s[q] = 0;
    double R = lambda_ * std::min(p.radius[i], p.radius[j]);
    const double pi = std::numbers::pi;
    s[RAD] = R;
    if (sim.domain.dimension == 2) {
      double t = sim.domain.thickness;
      s[AREA] = 2 * R * t;
      s[INER] = 2.0 / 3.0 * R * R * R * t;
      s[POLAR] = 0;
    } else {
      s[AREA] = pi * R * R;
      s[INER] = 0.25 * pi * R * R * R * R;
      s[POLAR] = 0.5 * pi * R * R * R * R;
    }
    s[KN] = emod_ / (p.radius[i] + p.radius[j]);
    s[KS] = s[KN] / kratio_;
    s[SIGC] = ten_.draw(rng_);
    s[TAUC] = has_cohesion_ ? cohesion_ : shr_.draw(rng_);
    s[TANPHI] = tan_phi_;
    Pair ps = pair_state(sim, i, j, sim.domain.dimension);
    store3(s + NX, ps.n);
    s[LEN] = p.radius[i] + p.radius[j];
    // Drawn after the strengths so that switching microcracks on leaves every strength unchanged.
    if (crack_fraction_ > 0 && rng_.uniform() < crack_fraction_) s[APERT] = std::max(aperture_, 1e-300);
  }

  bool scale(Simulation& sim, size_t k, double strength, double stiffness) override {
    double* s = sim.bonds.st(k);
    s[SIGC] *= strength;
    s[TAUC] *= strength;
    s[KN] *= stiffness;
    s[KS] *= stiffness;
    return true;
  }

  void compute(Simulation& sim) override {
    // Increments once per step: a second force evaluation in the same step (the setup of a run)
    // applies the stored loads again without moving them.
    bool update = sim.step != last_step_;
    last_step_ = sim.step;
    if (sim.domain.dimension == 2) kernel<2>(sim, update);
    else kernel<3>(sim, update);
  }

  void stiffness(const Simulation& sim, size_t k, double& kn, double& krot) const override {
    if (sim.bonds.broken[k]) { kn = krot = 0; return; }
    const double* s = sim.bonds.st(k);
    kn = s[KN] * s[AREA];
    krot = s[KN] * s[INER];
  }

  double energy(const Simulation& sim, size_t k) const override {
    if (sim.bonds.broken[k]) return 0.0;
    return strain_energy(sim.bonds.st(k));
  }

 private:
  static double strain_energy(const double* s) {
    double ka = s[KN] * s[AREA], ksa = s[KS] * s[AREA], kb = s[KN] * s[INER], kt = s[KS] * s[POLAR];
    double fs2 = s[FSX] * s[FSX] + s[FSY] * s[FSY] + s[FSZ] * s[FSZ];
    double mb2 = s[MBX] * s[MBX] + s[MBY] * s[MBY] + s[MBZ] * s[MBZ];
    double e = 0.5 * (s[FN] * s[FN] / ka + fs2 / ksa + mb2 / kb);
    if (kt > 0) e += 0.5 * s[MT] * s[MT] / kt;
    return e;
  }

  // Writes bond k's force on b and the torques into the bond force buffer (BondStore::fbuf).
  template <int D>
  static void put(double* f, const Pair& ps, V3 F, V3 M) {
    if constexpr (D == 2) {
      f[0] = F.x; f[1] = F.y;
      f[2] = -(ps.ra.x * F.y - ps.ra.y * F.x) - M.z;  // torque on a: ra x (-F) - M
      f[3] = (ps.rb.x * F.y - ps.rb.y * F.x) + M.z;   // torque on b: rb x F + M
    } else {
      V3 ta = cross(ps.ra, -F) - M, tb = cross(ps.rb, F) + M;
      store3(f, F); store3(f + 3, ta); store3(f + 6, tb);
    }
  }

  // One bond: update its loads (when dt != 0), test its strength, and either record the failure
  // mode (fail, with the released energy in e) or write its forces (and, when tallying, its energy).
  template <int D>
  void bond_one(const Simulation& sim, size_t k, double dt, double* s, double* f, char& fail, double& e) const {
    const auto& B = sim.bonds;
    const int a = B.ia[k], b = B.ib[k];
    Pair ps = pair_state(sim, a, b, D, 0.5 * dt);
    const V3 n = ps.n;
    if (s[APERT] > 0) {  // an open microcrack: compression only, once closed
      if (dt != 0) s[UN] += dt * dot(ps.vrel, ps.nm);
      double Fc = s[KN] * s[AREA] * std::min(0.0, s[UN] + s[APERT]);
      s[FN] = Fc;
      store3(s + NX, n);
      e = 0.5 * Fc * Fc / (s[KN] * s[AREA]);
      put<D>(f, ps, (-Fc) * n, V3{});
      return;
    }
    double Fn = s[FN], Mt = s[MT];
    V3 Fs = load3(s + FSX), Mb = load3(s + MBX);
    if (dt != 0) {
      const V3 nm = ps.nm;
      V3 du = dt * ps.vrel;
      double dun = dot(du, nm);
      V3 dth = dt * (ps.wb - ps.wa);
      if constexpr (D == 2) {
        // In the plane the frame rotation is exact on the shear magnitude along the tangent
        // t = z x n: carry fs = Fs . t0 over to the new tangent, then add the increment.
        V3 n0 = load3(s + NX);
        if (n0.x == 0 && n0.y == 0) n0 = n;
        const double fs0 = n0.x * Fs.y - n0.y * Fs.x;  // Fs . (z x n0)
        V3 t{-n.y, n.x, 0};
        V3 Fr = (n0.x * n.x + n0.y * n.y > -0.5) ? fs0 * t : Fs;  // a > 120 degree flip is no rotation
        const double ksa = s[KS] * s[AREA];
        V3 inc{du.x - dun * nm.x, du.y - dun * nm.y, 0};
        double fs = dot(Fr, t) - ksa * dot(inc, t);
        Fs = fs * t;
        Fn += (s[KN] * s[AREA]) * dun;
        Mb = V3{0, 0, Mb.z - (s[KN] * s[INER]) * dth.z};
      } else {
        V3 n0 = load3(s + NX);
        if (dot(n0, n0) == 0) n0 = n;
        // Carry the loads with the bond frame (tilt n0 -> n, spin about the axis), then add the
        // increments of this step, split along the mid-step normal.
        double spin = 0.5 * dot(ps.wa + ps.wb, nm) * dt;
        FrameRotation rot(n0, n, spin);
        Fs = rot.apply(Fs);
        Mb = rot.apply(Mb);
        Fn += (s[KN] * s[AREA]) * dun;
        Fs = tangential(Fs - (s[KS] * s[AREA]) * (du - dun * nm), n);
        double dtt = dot(dth, nm);
        Mb = tangential(Mb - (s[KN] * s[INER]) * (dth - dtt * nm), n);
        Mt -= s[KS] * s[POLAR] * dtt;
      }
    }
    if constexpr (D == 2) { Fs.z = 0; Mb.x = Mb.y = 0; Mt = 0; }
    s[FN] = Fn; store3(s + FSX, Fs); store3(s + MBX, Mb); s[MT] = Mt; store3(s + NX, n);

    // Strength: tension first (sigma at the periphery), then shear (Coulomb when tan_phi > 0).
    const double R = s[RAD], A = s[AREA];
    const double sig_n = Fn / A;
    const double sigma = sig_n + beta_ * norm(Mb) * R / s[INER];
    double tau = norm(Fs) / A;
    if (D == 3) tau += beta_ * std::abs(Mt) * R / s[POLAR];
    double gain = 1.0;
    if (rate_c_ > 0 && dt != 0) {
      double rate = std::abs(dot(ps.vrel, ps.nm)) / s[LEN];
      if (rate > rate_ref_) gain = 1.0 + rate_c_ * std::log(rate / rate_ref_);
    }
    int mode = 0;
    if (sigma >= gain * s[SIGC]) mode = static_cast<int>(CrackMode::Tensile);
    else if (tau >= gain * s[TAUC] - sig_n * s[TANPHI]) mode = static_cast<int>(CrackMode::Shear);
    if (mode) {
      e = strain_energy(s);
      fail = static_cast<char>(mode);
      s[FN] = 0; s[MT] = 0;
      for (int q = FSX; q <= MBZ; ++q) s[q] = 0;
      return;
    }
    e = strain_energy(s);
    put<D>(f, ps, (-Fn) * n + Fs, Mb + Mt * n);
  }

  // Bonds are independent within a step: the loop runs on all threads, writing per-bond results;
  // failures, energies and particle forces are then reduced in bond order (deterministic).
  template <int D>
  void kernel(Simulation& sim, bool update) {
    auto& B = sim.bonds;
    const double dt = update ? sim.dt : 0.0;
    const long nb = static_cast<long>(B.size());
    B.prepare_buffers(D);
    ebuf_.assign(nb, 0.0);
    constexpr int st = BondStore::fstride(D);
#pragma omp parallel for schedule(static)
    for (long k = 0; k < nb; ++k) {
      if (B.broken[k]) continue;
      bond_one<D>(sim, static_cast<size_t>(k), dt, B.st(k), B.fbuf.data() + k * st, B.fail[k], ebuf_[k]);
    }
    double stored = 0;
    for (long k = 0; k < nb; ++k) {
      if (B.broken[k]) continue;
      if (B.fail[k]) sim.break_bond(static_cast<size_t>(k), static_cast<CrackMode>(B.fail[k]), ebuf_[k], B.st(k)[RAD]);
      else stored += ebuf_[k];
    }
    if (sim.energy.tally) sim.energy.bond_strain += stored;
    B.gather_forces(sim.particles, D);
  }

  std::vector<double> ebuf_;
  double emod_ = 0, kratio_ = 0;
  StrengthDist ten_, shr_;
  bool has_cohesion_ = false;
  double cohesion_ = 0, tan_phi_ = 0;
  double lambda_ = 1.0, beta_ = 1.0;
  double crack_fraction_ = 0, aperture_ = 0;
  double rate_c_ = 0, rate_ref_ = 1;
  uint64_t seed_ = 12345;
  Rng rng_;
  int64_t last_step_ = 0;
};

}  // namespace

CLEAVE_REGISTER(BondStyle, "parallel", BondParallel)

}  // namespace cleave
