// The manual is part of the interface: every registered command and style has a page in docs/
// with LAMMPS's sections, and every deck line in a page's Examples section parses and names a known
// command and style.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "core/simulation.hpp"
#include "input/input.hpp"

namespace cleave {
namespace {

const std::filesystem::path kDocs = std::filesystem::path(CLEAVE_SOURCE_DIR) / "docs";
const std::set<std::string> kLanguage = {"variable", "next", "jump", "label", "if", "include", "print",
                                         "log", "echo", "clear", "quit", "shell"};

std::string page_name(const std::string& kind, const std::string& name) {
  std::string n = name;
  for (char& c : n)
    if (c == '/') c = '_';
  return kind.empty() ? n : kind + "_" + n;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void check_page(const std::string& page, std::vector<std::string>& missing) {
  auto path = kDocs / (page + ".md");
  if (!std::filesystem::exists(path)) {
    missing.push_back(page + ".md (missing)");
    return;
  }
  std::string text = slurp(path);
  for (const char* sec : {"Syntax", "Examples", "Description", "Restrictions", "Related commands", "Default"})
    if (text.find(std::string("## ") + sec) == std::string::npos)
      missing.push_back(page + ".md lacks section '## " + std::string(sec) + "'");
}

template <class Base>
void check_styles(const std::string& kind, std::vector<std::string>& missing) {
  for (auto& [name, e] : Registry<Base>::entries())
    if (name.rfind("test_", 0) != 0) check_page(page_name(kind, name), missing);  // test_*: styles of the tests
}

TEST(Docs, EveryCommandAndStyleHasAPage) {
  std::vector<std::string> missing;
  for (auto& [name, e] : command_registry()) check_page(name, missing);
  for (const auto& name : kLanguage)
    if (name != "shell") check_page(name, missing);
  check_styles<Region>("region", missing);
  check_styles<ContactStyle>("contact_style", missing);
  check_styles<BondStyle>("bond_style", missing);
  check_styles<Fix>("fix", missing);
  check_styles<Compute>("compute", missing);
  check_styles<Dump>("dump", missing);
  std::string all;
  for (auto& m : missing) all += "  " + m + "\n";
  EXPECT_TRUE(missing.empty()) << "manual pages missing or incomplete:\n" << all;
}

// A host that accepts commands without running them: examples are checked for syntax and names.
class NameCheckHost : public InputHost {
 public:
  void execute(const Command& c) override { seen.push_back(c); }
  std::optional<double> thermo_keyword(std::string_view) override { return 1.0; }
  std::optional<double> fix_value(std::string_view, int) override { return 1.0; }
  std::optional<double> compute_value(std::string_view, int) override { return 1.0; }
  std::optional<double> group_function(std::string_view, std::string_view, std::string_view) override { return 1.0; }
  void clear() override {}
  void message(const std::string&, bool) override {}
  void open_log(const std::string&, bool) override {}
  std::vector<Command> seen;
};

std::string style_problem(const Command& c) {
  auto arg = [&](size_t i) { return i < c.args.size() ? c.args[i].text : std::string(); };
  auto chk = [&](bool ok, const std::string& kind, const std::string& s) {
    return ok ? std::string() : "unknown " + kind + " style '" + s + "'";
  };
  if (c.name == "fix") return chk(Registry<Fix>::has(arg(2)), "fix", arg(2));
  if (c.name == "compute") return chk(Registry<Compute>::has(arg(2)), "compute", arg(2));
  if (c.name == "dump") return chk(Registry<Dump>::has(arg(2)), "dump", arg(2));
  if (c.name == "region") return chk(Registry<Region>::has(arg(1)), "region", arg(1));
  if (c.name == "contact_style") return chk(Registry<ContactStyle>::has(arg(0)), "contact", arg(0));
  if (c.name == "bond_style") return chk(Registry<BondStyle>::has(arg(0)), "bond", arg(0));
  return "";
}

TEST(Docs, ExamplesParseAndNameKnownCommands) {
  ASSERT_TRUE(std::filesystem::exists(kDocs));
  std::vector<std::string> problems;
  int checked = 0;
  for (auto& entry : std::filesystem::directory_iterator(kDocs)) {
    if (entry.path().extension() != ".md") continue;
    std::string text = slurp(entry.path());
    auto pos = text.find("## Examples");
    if (pos == std::string::npos) continue;
    auto end = text.find("\n## ", pos + 5);
    std::string section = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    // Deck lines are the contents of fenced code blocks in the Examples section.
    std::regex block("```[a-z]*\\n([\\s\\S]*?)```");
    for (auto it = std::sregex_iterator(section.begin(), section.end(), block); it != std::sregex_iterator(); ++it) {
      std::istringstream lines((*it)[1].str());
      std::string line;
      int ln = 0;
      while (std::getline(lines, line)) {
        ++ln;
        if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
        if (line.find('$') != std::string::npos) continue;  // substitution needs the deck's variables
        NameCheckHost host;
        Input in(host);
        try {
          Command c = in.parse_line(line, SourceLoc{entry.path().filename().string(), ln, line});
          ++checked;
          if (!command_registry().count(c.name) && !kLanguage.count(c.name)) {
            problems.push_back(entry.path().filename().string() + ": unknown command in '" + line + "'");
            continue;
          }
          std::string s = style_problem(c);
          if (!s.empty()) problems.push_back(entry.path().filename().string() + ": " + s + " in '" + line + "'");
        } catch (const InputError& e) {
          problems.push_back(entry.path().filename().string() + ": '" + line + "' does not parse: " + e.what());
        }
      }
    }
  }
  std::string all;
  for (auto& m : problems) all += "  " + m + "\n";
  EXPECT_TRUE(problems.empty()) << all;
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace cleave
