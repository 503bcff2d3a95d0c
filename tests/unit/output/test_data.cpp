// read_data / write_data: LAMMPS data files of atom style sphere (and hybrid sphere bond) round-trip
// positions, radii, velocities, types, ids (with holes), periodic images and bonds; 2D rules; errors
// that name the file and line.
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "output_util.hpp"

namespace cleave_output_test {
namespace {

const char* kSpecimen =
    "units si\ndimension 3\nboundary p f f\nregion box block 0 1 0 2 0 3\ncreate_box 3 box\n"
    "create_particles 2 single 0.5 0.5 0.5 radius 0.1 density 1000\n"
    "create_particles 1 single 0.2 0.3 0.4 radius 0.05 density 2000\n"
    "create_particles 3 single 0.7 1.5 2.5 radius 0.08 density 2650\n"
    "create_particles 1 single 0.9 1.9 2.9 radius 0.07 density 2650\n";

TEST(Data, WriteThenReadRoundTrips) {
  Scratch s;
  Engine a;
  a.run(std::string(kSpecimen) + "region one block 0.85 0.95 1.85 1.95 2.85 2.95\ndelete_region one\n");
  auto& p = a.sim.particles;
  ASSERT_EQ(p.size(), 3u);  // ids 1 2 3, then 4 deleted... (delete_region removes id 4)
  p.x[1] = 2.2;             // two periodic images away in x
  p.vx[0] = 1.0 / 3;
  p.wy[2] = -7.25;
  a.run(at_dir("write_data @d.data\n", s));
  std::string text = slurp(s / "d.data");
  EXPECT_EQ(text.rfind("LAMMPS data file", 0), 0u);
  EXPECT_NE(text.find("\n3 atoms\n3 atom types\n"), std::string::npos);
  EXPECT_NE(text.find("\nAtoms # sphere\n\n"), std::string::npos);
  EXPECT_NE(text.find("\nVelocities\n\n"), std::string::npos);
  EXPECT_EQ(text.find("Bonds"), std::string::npos);
  EXPECT_NE(text.find("\n2 1 0.10000000000000001 2000 0.20000000000000018 0.29999999999999999 0.40000000000000002 2 0 0\n"),
            std::string::npos)
      << text;

  Engine b;
  b.run(at_dir("boundary p f f\nread_data @d.data\n", s));
  const auto& q = b.sim.particles;
  ASSERT_EQ(q.size(), 3u);
  EXPECT_EQ(b.sim.domain.ntypes, 3);
  EXPECT_EQ(b.sim.domain.lo, a.sim.domain.lo);
  EXPECT_EQ(b.sim.domain.hi, a.sim.domain.hi);
  for (size_t i = 0; i < p.size(); ++i) {
    int j = q.index_of(p.tag[i]);
    ASSERT_GE(j, 0);
    EXPECT_EQ(q.type[j], p.type[i]);
    EXPECT_EQ(q.radius[j], p.radius[i]);
    EXPECT_NEAR(q.x[j], p.x[i], 1e-15);  // wrapped + image: exact up to the rounding of x - 2 L + 2 L
    EXPECT_EQ(q.y[j], p.y[i]);
    EXPECT_EQ(q.z[j], p.z[i]);
    EXPECT_NEAR(q.mass[j], p.mass[i], 1e-15 * p.mass[i]);
    EXPECT_EQ(q.vx[j], p.vx[i]);
    EXPECT_EQ(q.wy[j], p.wy[i]);
  }
  EXPECT_EQ(q.max_tag(), 3);
  // New particles continue after the largest id read.
  b.run("create_particles 1 single 0.1 0.1 0.1 radius 0.01 density 1000\n");
  EXPECT_EQ(b.sim.particles.max_tag(), 4);
}

TEST(Data, TwoDimensionsUseDisksOfTheThickness) {
  Scratch s;
  Engine a;
  a.run(at_dir(
      "units si\ndimension 2\nthickness 0.5\nregion box block 0 1 0 1 -0.5 0.5\ncreate_box 1 box\n"
      "create_particles 1 single 0.3 0.4 0 radius 0.1 density 2000\nwrite_data @d2.data\n", s));
  std::string text = slurp(s / "d2.data");
  EXPECT_NE(text.find("-0.5 0.5 zlo zhi"), std::string::npos);
  EXPECT_NE(text.find("\n1 1 0.20000000000000001 2000 0.29999999999999999 0.40000000000000002 0 0 0 0\n"), std::string::npos)
      << text;
  Engine b;
  b.run(at_dir("dimension 2\nthickness 0.5\nread_data @d2.data\n", s));
  EXPECT_NEAR(b.sim.particles.mass[0], 2000 * std::numbers::pi * 0.01 * 0.5, 1e-12);
  spit(s / "z.data", "t\n\n1 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n1 1 0.1 1000 0.5 0.5 0.1\n");
  try {
    Engine c;
    c.run(at_dir("dimension 2\nread_data @z.data\n", s));
    FAIL() << "z != 0 accepted in 2D";
  } catch (const cleave::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("z = 0.1 in a 2D simulation"), std::string::npos) << e.what();
  }
}

TEST(Data, HybridStyleAndBonds) {
  ASSERT_TRUE(cleave::Registry<cleave::BondStyle>::has("parallel")) << "bond_style parallel not registered";
  Scratch s;
  const std::string bond = "bond_style parallel emod 10GPa kratio 2 tensile 5MPa 0 shear 5MPa 0\n";
  Engine a;
  a.run(at_dir(std::string(
                   "units si\ndimension 3\nboundary f f f\nregion box block 0 1 0 1 0 1\ncreate_box 1 box\n"
                   "create_particles 1 single 0.5 0.5 0.5 radius 0.1 density 1000\n"
                   "create_particles 1 single 0.7 0.5 0.5 radius 0.1 density 1000\n"
                   "create_particles 1 single 0.5 0.7 0.5 radius 0.1 density 1000\n") +
                   bond + "create_bonds all gap 0.001\n"
                   "write_data @b.data\nwrite_data @h.data style hybrid\nwrite_data @n.data bonds no\n",
               s));
  ASSERT_EQ(a.sim.bonds.size(), 2u);
  std::string h = slurp(s / "h.data");
  EXPECT_NE(h.find("\nAtoms # hybrid\n\n1 1 0.5 0.5 0.5 0.20000000000000001 1000 0 0 0 0\n"), std::string::npos) << h;
  EXPECT_NE(h.find("\n2 bonds\n1 bond types\n"), std::string::npos);
  EXPECT_NE(h.find("\nBonds\n\n1 1 1 2\n2 1 1 3\n"), std::string::npos) << h;
  EXPECT_EQ(slurp(s / "n.data").find("bonds"), std::string::npos);
  for (const char* f : {"b.data", "h.data"}) {
    Engine b;
    b.run(at_dir(bond + "read_data @" + f + "\n", s));
    EXPECT_EQ(b.sim.bonds.size(), 2u) << f;
    EXPECT_EQ(b.sim.bonds.tag_b, (std::vector<int64_t>{2, 3})) << f;
    EXPECT_EQ(b.sim.particles.x[1], 0.7) << f;
  }
  try {
    Engine c;
    c.run(at_dir("read_data @b.data\n", s));
    FAIL() << "bonds without a bond style";
  } catch (const cleave::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("declare bond_style before read_data"), std::string::npos) << e.what();
  }
}

TEST(Data, ErrorsNameTheFileAndLine) {
  Scratch s;
  auto expect = [&](const std::string& body, const std::string& what) {
    spit(s / "bad.data", body);
    try {
      Engine e;
      e.run(at_dir("read_data @bad.data\n", s));
      ADD_FAILURE() << "no error for: " << what;
    } catch (const cleave::InputError& e) {
      std::string m = e.what();
      EXPECT_NE(m.find(s / "bad.data"), std::string::npos) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
    }
  };
  const std::string head = "title\n\n2 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms # sphere\n\n";
  expect(head + "1 1 0.1 1000 0.5 0.5 0.5\n2 1 0.1 1000 0.5 0.5\n", ":11: an Atoms line of style sphere has 7 or 10 values, not 6");
  expect(head + "1 1 0.1 1000 0.5 0.5 0.5\n2 1 0.1 1000 1.5 0.5 0.5\n", "atom 2 is outside the box in x");
  expect(head + "1 1 0.1 1000 0.5 0.5 0.5\n1 1 0.1 1000 0.2 0.5 0.5\n", "atom-ID 1 appears twice");
  expect(head + "1 1 0.1 1000 0.5 0.5 0.5\n2 2 0.1 1000 0.2 0.5 0.5\n", "atom-type 2 is not in 1..1");
  expect(head + "1 1 0 1000 0.5 0.5 0.5\n2 1 0.1 1000 0.2 0.5 0.5\n", "diameter 0 must be positive");
  expect(head + "1 1 0.1 1000 0.5 0.5 0.5\n", "the file ends after 1 of 2 lines");
  expect("title\n\n2 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms # full\n\n", "atom style 'full'");
  expect("title\n\n2 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n0.1 0 0 xy xz yz\n", "triclinic");
  expect("title\n\n2 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n\nAtoms\n\n", "no `zlo zhi` line");
  expect(head + "1 1 0.1 1000 0.5 0.5 0.5\n2 1 0.1 1000 0.2 0.5 0.5\n\nImpropers\n\n1 1 1 2 1 2\n", "section 'Impropers'");
  try {
    Engine e;
    e.run("read_data /no/such/file.data\n");
    FAIL() << "missing file";
  } catch (const cleave::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open '/no/such/file.data'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cleave_output_test
