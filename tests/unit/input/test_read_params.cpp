// read_params: every parameter set shipped in potentials/ defines its leaves, and every broken parameter
// file of the fuzz corpus (tests/fuzz/corpus/params/bad_*.yaml) is refused with the deck's file and line
// and a message that names what is wrong. Runs through a real Simulation and Input, as a deck does, so
// that the sanitizer build sees the yaml-cpp node handling of every case.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "core/simulation.hpp"
#include "input/input.hpp"

namespace cleave {
namespace {

const std::filesystem::path kCorpus = std::filesystem::path(CLEAVE_TEST_DIR) / "fuzz" / "corpus" / "params";

struct Deck {
  Simulation sim;
  Input in{sim};
  Deck() {
    sim.set_screen(false);
    sim.input = &in;
  }
  ~Deck() { sim.input = nullptr; }
  std::string error(const std::string& text) {
    try {
      in.run_string(text, "in.params");
    } catch (const InputError& e) {
      return e.format();
    }
    return "";
  }
};

TEST(ReadParams, ShippedSetsDefineEveryLeaf) {
  const std::filesystem::path potentials = std::filesystem::path(CLEAVE_SOURCE_DIR) / "potentials";
  int sets = 0;
  for (const auto& e : std::filesystem::directory_iterator(potentials)) {
    if (e.path().extension() != ".yaml") continue;
    ++sets;
    Deck d;
    EXPECT_EQ(d.error("read_params " + e.path().string() + "\n"), "") << e.path();
    for (const char* leaf : {"rmin", "rratio", "density", "friction", "pb_emod", "pb_kratio", "pb_tensile",
                             "pb_tensile_sd", "pb_shear", "pb_shear_sd", "contact_emod", "pb_lambda", "pb_beta",
                             "damping", "porosity", "gap", "platen_speed"})
      EXPECT_TRUE(d.in.variables().exists(leaf)) << e.path() << ": " << leaf;
  }
  EXPECT_GE(sets, 3);
}

TEST(ReadParams, CommandLineAndEarlierDefinitionsWin) {
  Deck d;
  const auto file = (std::filesystem::path(CLEAVE_SOURCE_DIR) / "potentials" / "red_sandstone.yaml").string();
  EXPECT_EQ(d.error("variable pb_emod index 20GPa\nread_params " + file + "\n"), "");
  EXPECT_EQ(*d.in.variables().text("pb_emod"), "20GPa");
  EXPECT_EQ(*d.in.variables().text("pb_kratio"), "1.5");
}

TEST(ReadParams, NestedMapsJoinWithUnderscore) {
  const auto path = std::filesystem::temp_directory_path() / "cleave_read_params_nested.yaml";
  {
    std::ofstream f(path);
    f << "params:\n  pb:\n    emod: 35GPa\n    tensile: {mean: 50MPa}\n";
  }
  Deck d;
  EXPECT_EQ(d.error("read_params " + path.string() + "\n"), "");
  EXPECT_EQ(*d.in.variables().text("pb_emod"), "35GPa");
  EXPECT_EQ(*d.in.variables().text("pb_tensile_mean"), "50MPa");
  std::filesystem::remove(path);
}

// Each broken file of the corpus, and a phrase of the message it must give. Files that read_params
// accepts (the value is only wrong where a command parses it) are refused by the command that uses it:
// for those the deck goes on to that command.
TEST(ReadParams, BrokenFilesAreRefusedAtTheDeckLine) {
  const std::map<std::string, std::string> expect = {
      {"bad_missing_leaf.yaml", "undefined variable 'pb_emod'"},
      {"bad_empty_leaf.yaml", "parameter 'pb_emod' has no value"},
      {"bad_list_value.yaml", "parameter 'pb_tensile' must be a number or a word, not a list"},
      {"bad_nested_collision.yaml", "parameter 'pb_emod' is given twice"},
      {"bad_unit_suffix.yaml", "35MPam"},
      {"bad_unit_kind.yaml", "0.2MPa"},
      {"bad_duplicate_key.yaml", "parameter 'density' is given twice (" + (kCorpus / "bad_duplicate_key.yaml").string() + ":15)"},
      {"bad_deep_nesting.yaml", "undefined variable 'gap'"},
      {"bad_deep_flow.yaml", "undefined variable 'gap'"},
      {"bad_list_key.yaml", "parameter names must be words"},
      {"bad_map_key.yaml", "parameter names must be words"},
      {"bad_params_list.yaml", "has no `params:` map"},
      {"bad_no_params.yaml", "has no `params:` map"},
      {"bad_alias.yaml", "is not valid YAML"},
      {"bad_unterminated_flow.yaml", "is not valid YAML"},
      // yaml-cpp ends an unclosed quoted scalar at the end of the file: the leaf is read, the deck then
      // stops at the first leaf the file lacks.
      {"bad_unterminated_quote.yaml", "undefined variable 'gap'"},
      {"bad_tab.yaml", "is not valid YAML"},
      {"bad_overflow.yaml", "1e999GPa"},
      {"bad_key_not_a_name.yaml", "bad name"},
  };
  int seen = 0;
  for (const auto& e : std::filesystem::directory_iterator(kCorpus)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("bad_", 0) != 0) continue;
    ++seen;
    auto it = expect.find(name);
    ASSERT_NE(it, expect.end()) << "no expectation for corpus file " << name;
    Deck d;
    const std::string deck = "read_params " + e.path().string() +
                             "\nunits si\ndimension 2\nregion box block -3mm 3mm -3mm 3mm -0.5 0.5\n"
                             "create_box 1 box\nvariable g equal ${gap}\n"
                             "bond_style parallel emod ${pb_emod} kratio ${pb_kratio} tensile ${pb_tensile} "
                             "${pb_tensile_sd} shear ${pb_shear} ${pb_shear_sd} lambda ${pb_lambda} beta ${pb_beta}\n"
                             "create_particles 1 region box radius uniform ${gap} 0.45mm density ${density} "
                             "porosity 0.2 seed 1\n";
    const std::string msg = d.error(deck);
    EXPECT_EQ(msg.rfind("ERROR: in.params:", 0), 0u) << name << ": " << msg;
    EXPECT_NE(msg.find(it->second), std::string::npos) << name << ": " << msg;
    EXPECT_EQ(msg.find("internal error"), std::string::npos) << name << ": " << msg;
  }
  EXPECT_EQ(seen, static_cast<int>(expect.size()));
}

}  // namespace
}  // namespace cleave
