// The 2D parallel bond has two implementations of one law: the vectorised block loop
// (BondParallel::block_2d, taken when x and y are not periodic and the rate effect is off) and the
// scalar one (bond_2d, taken otherwise). A specimen loaded to failure must follow the same path with
// both: the rate effect switched on with a coefficient so small that its gain is exactly 1 sends the
// same deck through the scalar code.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/simulation.hpp"
#include "input/input.hpp"

namespace cleave {
namespace {

struct Outcome {
  std::vector<double> x, y, wz;
  int64_t nbroken = 0, ntensile = 0, nshear = 0;
  double bond_strain = 0;
  size_t nbonds = 0, fbuf = 0;  // bonds, and doubles in the bond force buffer after the run
};

Outcome run(const std::string& bond_extra, int steps) {
  Simulation sim;
  sim.set_screen(false);
  Input in(sim);
  sim.input = &in;
  in.run_string(
      "units si\ndimension 2\nboundary f f p\n"
      "region box block -6mm 6mm -11mm 11mm -0.5 0.5\ncreate_box 1 box\n"
      "region spec block -4mm 4mm -8mm 8mm -0.5 0.5\n"
      "create_particles 1 region spec radius uniform 0.3mm 0.45mm density 2400 porosity 0.21 seed 3\n"
      "contact_style linear emod 10GPa kratio 1.5 friction 0.5\n"
      "bond_style parallel emod 10GPa kratio 1.5 tensile 8MPa 2MPa shear 16MPa 4MPa seed 5 "
      "microcracks 0.1 1e-7 " + bond_extra + "\n"
      "create_bonds all gap 0.02mm\n"
      "fix top all wall_move plane y 8mm hi velocity 0 -0.5 0\n"
      "fix bot all wall_move plane y -8mm lo velocity 0 0.5 0\n"
      "fix nve all nve/sphere damp/local 0.7\n"
      "timestep auto 0.8\nthermo 100000\n"
      "run " + std::to_string(steps) + "\n",
      "paths.in");
  Outcome o;
  const auto& p = sim.particles;
  for (size_t i = 0; i < p.size(); ++i) {
    o.x.push_back(p.x[i]); o.y.push_back(p.y[i]); o.wz.push_back(p.wz[i]);
  }
  o.nbroken = sim.bonds.nbroken; o.ntensile = sim.bonds.ntensile; o.nshear = sim.bonds.nshear;
  for (size_t k = 0; k < sim.bonds.size(); ++k) o.bond_strain += sim.bond_style->energy(sim, k);
  o.nbonds = sim.bonds.size();
  o.fbuf = sim.bonds.fbuf.size();
  return o;
}

TEST(BondParallelPaths, VectorisedAndScalar2DAgree) {
  // Elastic part first: no bond has broken yet, the two paths must agree to rounding.
  Outcome a = run("", 300), b = run("rate 1e-300 1", 300);
  ASSERT_EQ(a.x.size(), b.x.size());
  ASSERT_GT(a.bond_strain, 0.0);
  EXPECT_EQ(a.nbroken, b.nbroken);
  double span = 0, dmax = 0;
  for (size_t i = 0; i < a.x.size(); ++i) {
    span = std::max(span, std::abs(a.y[i]));
    dmax = std::max({dmax, std::abs(a.x[i] - b.x[i]), std::abs(a.y[i] - b.y[i])});
  }
  EXPECT_LT(dmax, 1e-12 * span);
  EXPECT_NEAR(a.bond_strain, b.bond_strain, 1e-9 * a.bond_strain);
  // The vectorised path scatters its forces itself and holds no force buffer (peak memory, issue 6);
  // the scalar path writes 4 doubles a bond there.
  EXPECT_EQ(a.fbuf, 0u);
  EXPECT_EQ(b.fbuf, 4 * b.nbonds);

  // To failure: the same bonds break in the same modes (a difference in the last bits could flip a
  // bond at its threshold, so counts are compared with a small tolerance).
  Outcome c = run("", 3000), d = run("rate 1e-300 1", 3000);
  ASSERT_GT(c.nbroken, 20) << "the specimen should be failing";
  EXPECT_NEAR(static_cast<double>(c.nbroken), static_cast<double>(d.nbroken), 0.05 * c.nbroken + 2);
  EXPECT_NEAR(static_cast<double>(c.ntensile), static_cast<double>(d.ntensile), 0.05 * c.ntensile + 2);
}

}  // namespace
}  // namespace cleave
