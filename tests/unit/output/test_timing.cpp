// The timing breakdown after each run (LAMMPS's "MPI task timing breakdown", one process): every
// section present once, the times adding up to the loop time, and the work charged to the section
// that did it.
#include <regex>

#include "output_util.hpp"

namespace cleave_output_test {
namespace {

struct Breakdown {
  double loop = -1;
  std::map<std::string, double> sec, pct;
};

Breakdown read_breakdown(const std::string& log) {
  Breakdown b;
  std::istringstream in(slurp(log));
  std::string line;
  const std::regex loop(R"(^Loop time of ([0-9.eE+-]+) on)");
  const std::regex row(R"(^(\w+)\s+\|\s+([0-9.eE+-]+)\s+\|\s+([0-9.]+)\s*$)");
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, loop)) b.loop = std::stod(m[1]);
    else if (std::regex_match(line, m, row)) {
      EXPECT_EQ(b.sec.count(m[1]), 0u) << "section " << m[1] << " twice";
      b.sec[m[1]] = std::stod(m[2]);
      b.pct[m[1]] = std::stod(m[3]);
    }
  }
  return b;
}

// A bonded 2D specimen between walls: contacts, bonds, fixes all do real work.
std::string deck(const std::string& dir) {
  return "units si\ndimension 2\nboundary f f p\n"
         "region box block -6mm 6mm -11mm 11mm -0.5 0.5\ncreate_box 1 box\n"
         "region spec block -5mm 5mm -10mm 10mm -0.5 0.5\n"
         "create_particles 1 region spec radius uniform 0.25mm 0.375mm density 2400 porosity 0.18 seed 3\n"
         "contact_style linear emod 10GPa kratio 1.5 friction 0.5\n"
         "bond_style parallel emod 10GPa kratio 1.5 tensile 1e15 0 shear 1e15 0\n"
         "create_bonds all gap 0.02mm\n"
         "fix top all wall_move plane y 10mm hi velocity 0 -0.5 0\n"
         "fix bot all wall_move plane y -10mm lo velocity 0 0.5 0\n"
         "fix nve all nve/sphere damp/local 0.7\n"
         "timestep auto 0.8\nthermo 500\n"
         "dump d all custom 100 " + dir + "d.* id x y vx vy fx fy\n"
         "run 2000\n";
}

TEST(TimingBreakdown, SectionsAddUpToTheLoopTime) {
  Scratch s;
  run_deck(deck(s.dir().string() + "/"), s / "log");
  Breakdown b = read_breakdown(s / "log");
  ASSERT_GT(b.loop, 0.0) << "no Loop time line";
  for (const char* k : {"Pair", "Bond", "Neigh", "Modify", "Output", "Other"})
    ASSERT_EQ(b.sec.count(k), 1u) << "section " << k << " missing";
  ASSERT_EQ(b.sec.size(), 6u);
  double sum = 0, psum = 0;
  for (auto& [k, v] : b.sec) {
    EXPECT_GE(v, 0.0) << k;
    sum += v;
    psum += b.pct[k];
  }
  // Printed with 5 significant digits, percentages with 2 decimals.
  EXPECT_NEAR(sum, b.loop, 1e-3 * b.loop + 1e-5);
  EXPECT_NEAR(psum, 100.0, 0.1);
  // The bond kernel and the contact loop carry the work; 21 dumps of the specimen are output;
  // the untimed rest of the loop is small.
  EXPECT_GT(b.sec["Bond"], 0.05 * b.loop);
  EXPECT_GT(b.sec["Pair"], 0.02 * b.loop);
  EXPECT_GT(b.sec["Modify"], 0.02 * b.loop);
  EXPECT_GT(b.sec["Output"], 0.0);
  EXPECT_LT(b.sec["Other"], 0.05 * b.loop);
}

}  // namespace
}  // namespace cleave_output_test
