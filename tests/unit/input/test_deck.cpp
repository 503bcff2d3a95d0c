// Whole decks through Input: variables, loops with next/jump/label, if, include, print/log/echo,
// quit, and error locations.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "fake_host.hpp"

namespace cleave_input_test {
namespace {

using Strings = std::vector<std::string>;

class InputDeck : public ::testing::Test {
 protected:
  FakeHost host;
  cleave::Input in{host};
  std::string text(const std::string& name) { return *in.variables().text(name); }
};

TEST_F(InputDeck, EngineCommandsGoToTheHost) {
  in.run_string("atom_style sphere\n\nfix 1 all viscous 0.1 # damping\n");
  EXPECT_EQ(host.executed, (Strings{"atom_style sphere", "fix 1 all viscous 0.1"}));
  EXPECT_EQ(host.commands[1].loc.line, 3);
  EXPECT_EQ(host.commands[1].loc.text, "fix 1 all viscous 0.1 # damping");
}

TEST_F(InputDeck, HostErrorsGetTheCommandLocation) {
  InputError e = run_error(in, "cmd ok\nboom now\n", "in.b");
  EXPECT_EQ(e.loc().file, "in.b");
  EXPECT_EQ(e.loc().line, 2);
  EXPECT_EQ(e.format(), "ERROR: in.b:2: boom: host failure\n     2 | boom now");
}

TEST_F(InputDeck, IndexLoopStringEqualInternalDelete) {
  in.run_string(
      "variable i index a b c\n"
      "variable n loop 3\n"
      "variable m loop 8 10 pad\n"
      "variable s string \"hello world\"\n"
      "variable e equal 2*v_k\n"
      "variable k internal 4\n"
      "variable q string tmp\n"
      "variable q delete\n"
      "variable never delete\n");
  auto& v = in.variables();
  EXPECT_EQ(text("i"), "a");
  EXPECT_EQ(text("n"), "1");
  EXPECT_EQ(v.find("n")->values, (Strings{"1", "2", "3"}));
  EXPECT_EQ(v.find("m")->values, (Strings{"08", "09", "10"}));
  EXPECT_EQ(text("s"), "hello world");
  EXPECT_EQ(text("e"), "8");
  EXPECT_EQ(v.number("e"), 8.0);
  EXPECT_FALSE(v.exists("q"));
  v.set_internal("k", 0.25);
  EXPECT_EQ(text("e"), "0.5");
  EXPECT_EQ(in.evaluate("v_e*4+v_n"), 3.0);
}

TEST_F(InputDeck, EqualTextUsesPercent15g) {
  in.run_string("variable third equal 1/3\nvariable big equal 2^60\nvariable huge equal 1e300*1e8");
  EXPECT_EQ(text("third"), "0.333333333333333");
  EXPECT_EQ(text("big"), "1.15292150460685e+18");
  EXPECT_EQ(text("huge"), "1e+308");
}

TEST_F(InputDeck, ErrorInAVariableFormulaNamesTheVariable) {
  InputError e = run_error(in, "variable e equal foo+1\nvariable f equal 2*v_e\nprint \"f = ${f}\"", "in.f");
  EXPECT_STREQ(e.what(), "unknown name 'foo' in expression 'foo+1' (in variable 'e')");
  EXPECT_EQ(e.loc().line, 3);
  EXPECT_EQ(e.format(), "ERROR: in.f:3: unknown name 'foo' in expression 'foo+1' (in variable 'e')\n"
                        "     3 | print \"f = ${f}\"\n"
                        "       |            ^^^^");
}

TEST_F(InputDeck, EqualExpressionMayBeSeveralWords) {
  in.run_string("variable a equal 1 + 2 * 3");
  EXPECT_EQ(text("a"), "7");
  EXPECT_EQ(in.variables().find("a")->values[0], "1 + 2 * 3");
}

TEST_F(InputDeck, RedefinitionRules) {
  in.run_string(
      "variable i index first\n"
      "variable i index second\n"  // ignored: index variables are never redefined
      "variable l loop 2\n"
      "variable l loop 9\n"
      "variable s string one\n"
      "variable s string two\n"    // replaced
      "variable e equal 1\n"
      "variable e equal 2\n");
  EXPECT_EQ(text("i"), "first");
  EXPECT_EQ(in.variables().find("l")->values.size(), 2u);
  EXPECT_EQ(text("s"), "two");
  EXPECT_EQ(text("e"), "2");
  InputError e = run_error(in, "variable s equal 3");
  EXPECT_STREQ(e.what(),
               "variable: variable 's' already exists with style string; cannot redefine it as equal "
               "(use 'variable s delete' first)");
}

TEST_F(InputDeck, CliVariableWinsOverDeckIndex) {
  in.set_cli_variable("T", {"300"});
  in.run_string("variable T index 100\ncmd $T");
  EXPECT_EQ(host.executed, (Strings{"cmd 300"}));
  InputError e = run_error(in, "variable T equal 5");
  EXPECT_STREQ(e.what(), "variable: variable 'T' was set on the command line with -var (index style); "
                         "the deck cannot redefine it as equal");
}

TEST_F(InputDeck, StringStyleSubstitutesEvenWhenQuoted) {
  in.run_string("variable x string 5\nvariable s string \"x is $x\"\nvariable t string 'and ${x}'");
  EXPECT_EQ(text("s"), "x is 5");
  EXPECT_EQ(text("t"), "and 5");
}

TEST_F(InputDeck, VariableErrors) {
  EXPECT_STREQ(run_error(in, "variable").what(), "variable: missing variable name (usage: variable NAME STYLE ...)");
  EXPECT_STREQ(run_error(in, "variable a-b index 1").what(),
               "variable: variable name 'a-b' must contain only letters, digits and underscores");
  EXPECT_STREQ(run_error(in, "variable a").what(),
               "variable: missing style for variable 'a' (one of: index, loop, string, equal, internal, delete)");
  EXPECT_STREQ(run_error(in, "variable a equl 1").what(),
               "variable: unknown variable style 'equl' (expected one of: index, loop, string, equal, internal, "
               "delete); did you mean equal?");
  EXPECT_STREQ(run_error(in, "variable a atom x").what(),
               "variable: variable style 'atom' is not supported (supported: index, loop, string, equal, internal, delete)");
  EXPECT_STREQ(run_error(in, "variable a loop 0").what(), "variable: loop count 0 must be at least 1");
  EXPECT_STREQ(run_error(in, "variable a loop 5 2").what(),
               "variable: loop range 5..2 is empty (need N1 <= N2 and N2 >= 0)");
  EXPECT_STREQ(run_error(in, "variable a loop x").what(), "variable: loop bound 'x' is not an integer");
  EXPECT_STREQ(run_error(in, "variable a string x y").what(),
               "variable: string variable 'a' takes exactly one value, got 2 (quote text with spaces)");
  EXPECT_STREQ(run_error(in, "variable a index").what(), "variable: index variable 'a' needs at least one value");
  EXPECT_STREQ(run_error(in, "variable a equal").what(), "variable: missing formula for equal-style variable 'a'");
  InputError syn = run_error(in, "variable a equal 2 + * 3", "in.v");
  EXPECT_STREQ(syn.what(),
               "variable: syntax error in expression '2 + * 3': expected a number, name or '(' but found '*'");
  EXPECT_EQ(syn.loc().line, 1);
  EXPECT_EQ(syn.col(), 21);
  InputError quoted = run_error(in, "variable a equal \"2+\"");
  EXPECT_EQ(quoted.col(), 20);
}

TEST_F(InputDeck, IndexLoopOverThreeValues) {
  in.run_string(
      "variable a index x y z\n"
      "label top\n"
      "run $a\n"
      "next a\n"
      "jump SELF top\n"
      "done\n");
  EXPECT_EQ(host.executed, (Strings{"run x", "run y", "run z", "done"}));
  EXPECT_FALSE(in.variables().exists("a"));  // exhausted variables are deleted
}

TEST_F(InputDeck, LoopVariableDefinedInsideTheLoop) {
  // The classic LAMMPS idiom: the definition is re-read every pass but ignored once it exists.
  in.run_string(
      "label loop\n"
      "variable i loop 3\n"
      "step ${i}\n"
      "next i\n"
      "jump SELF loop\n"
      "variable i loop 2\n"  // i was deleted when exhausted, so this defines it again
      "again $i\n");
  EXPECT_EQ(host.executed, (Strings{"step 1", "step 2", "step 3", "again 1"}));
}

TEST_F(InputDeck, NextAdvancesSeveralVariables) {
  in.run_string(
      "variable a index 1 2 3\n"
      "variable b index p q\n"
      "label l\n"
      "use $a $b\n"
      "next a b\n"
      "jump SELF l\n"
      "after\n");
  // b runs out first; the jump is skipped; a is left at its second value.
  EXPECT_EQ(host.executed, (Strings{"use 1 p", "use 2 q", "after"}));
  EXPECT_EQ(text("a"), "3");
  EXPECT_FALSE(in.variables().exists("b"));
}

TEST_F(InputDeck, OnlyTheNextJumpIsSkipped) {
  std::string deck =
      "variable a index 1\n"
      "next a\n"
      "jump SELF nowhere\n"  // skipped (a exhausted)
      "jump SELF end\n"      // taken
      "skipped\n"
      "label end\n"
      "reached\n";
  in.run_string(deck);
  EXPECT_EQ(host.executed, (Strings{"reached"}));
}

TEST_F(InputDeck, JumpForwardSkipsWithoutSubstituting) {
  in.run_string("jump SELF later\nbad ${undefined}\nlabel other\nlabel later\ngood\n");
  EXPECT_EQ(host.executed, (Strings{"good"}));
}

TEST_F(InputDeck, JumpSelfWithoutLabelRestarts) {
  in.run_string("variable n loop 2\nrun $n\nnext n\njump SELF\nend\n");
  // Second pass: n exists (value 2), the define is ignored; then n runs out and the jump is skipped.
  EXPECT_EQ(host.executed, (Strings{"run 1", "run 2", "end"}));
}

TEST_F(InputDeck, BreakOutOfALoopWithIf) {
  in.run_string(
      "label loop\n"
      "variable a loop 5\n"
      "print \"A = $a\"\n"
      "if \"$a > 2\" then \"jump SELF break\"\n"
      "next a\n"
      "jump SELF loop\n"
      "label break\n"
      "variable a delete\n");
  EXPECT_EQ(host.printed(), (Strings{"A = 1", "A = 2", "A = 3"}));
  EXPECT_FALSE(in.variables().exists("a"));
}

TEST_F(InputDeck, JumpErrors) {
  InputError e = run_error(in, "cmd\njump SELF nowhere\ncmd\n", "in.j");
  EXPECT_STREQ(e.what(), "jump: label 'nowhere' not found in 'in.j'");
  EXPECT_EQ(e.loc().line, 2);
  InputError f = run_error(in, "jump /nonexistent/file.in");
  EXPECT_STREQ(f.what(), "cannot open file '/nonexistent/file.in': No such file or directory");
  EXPECT_EQ(f.col(), 5);
  EXPECT_STREQ(run_error(in, "jump").what(), "jump: usage: jump FILE|SELF [LABEL] (got 0 arguments)");
  EXPECT_STREQ(run_error(in, "label").what(), "label: expected 1 argument (the label name), got 0");
}

TEST_F(InputDeck, JumpToAnotherFile) {
  TempDir dir;
  std::string b = dir.write("b.in", "in_b_top\nlabel here\nin_b_label\n");
  std::string a = dir.write("a.in", "in_a\njump " + b + " here\nnot_reached\n");
  in.run_file(a);
  EXPECT_EQ(host.executed, (Strings{"in_a", "in_b_label"}));
  EXPECT_EQ(host.commands[1].loc.file, b);
  EXPECT_EQ(host.commands[1].loc.line, 3);
}

TEST_F(InputDeck, NextErrors) {
  EXPECT_STREQ(run_error(in, "next").what(), "next: missing variable name (usage: next NAME [NAME ...])");
  EXPECT_STREQ(run_error(in, "next zz").what(), "next: undefined variable 'zz'");
  EXPECT_STREQ(run_error(in, "variable e equal 1\nnext e").what(),
               "next: variable 'e' has style equal; only index and loop variables can be advanced");
  EXPECT_STREQ(run_error(in, "variable i index 1 2\nvariable l loop 2\nnext i l").what(),
               "next: all variables of one next command must have the same style");
}

TEST_F(InputDeck, IfThenElifElse) {
  in.run_string(
      "variable x equal 2\n"
      "if \"v_x > 1\" then \"yes1\" \"yes2\" else \"no\"\n"
      "if \"v_x > 5\" then \"big\" elif \"v_x > 1\" \"medium\" elif \"1\" \"never\" else \"small\"\n"
      "if \"v_x > 5\" then \"big\" elif \"v_x > 3\" \"medium\" else \"small\"\n"
      "if \"0\" then \"nothing\"\n"
      "if \"${x} == 2 && step == 100\" then 'both $x'\n");
  EXPECT_EQ(host.executed, (Strings{"yes1", "yes2", "medium", "small", "both 2"}));
  // Commands run at the if's location.
  EXPECT_EQ(host.commands[0].loc.line, 2);
}

TEST_F(InputDeck, IfNestedQuotesAndPrint) {
  in.run_string("variable a equal 3\nif \"$a > 2\" then \"print 'a is $a'\" \"\"\"print \"a+1 = $(v_a+1)\" \"\"\"");
  EXPECT_EQ(host.printed(), (Strings{"a is 3", "a+1 = 4"}));
}

TEST_F(InputDeck, IfComparesPlainWordsAsStrings) {
  in.run_string(
      "variable mode string brittle\n"
      "if \"${mode} == brittle\" then \"is_brittle\"\n"
      "if \"${mode} != ductile\" then \"not_ductile\"\n"
      "if \"${mode} == ductile\" then \"wrong\" else \"else_branch\"\n");
  EXPECT_EQ(host.executed, (Strings{"is_brittle", "not_ductile", "else_branch"}));
  EXPECT_STREQ(run_error(in, "if \"brittle == 1\" then x").what(),
               "unknown name 'brittle' in expression 'brittle == 1'");
}

TEST_F(InputDeck, IfErrors) {
  EXPECT_STREQ(run_error(in, "if \"1\" x").what(),
               "if: usage: if \"condition\" then \"command\" ... [elif \"condition\" \"command\" ...] [else \"command\" ...]");
  EXPECT_STREQ(run_error(in, "if \"1\" than x").what(), "if: expected 'then' after the condition, found 'than'");
  EXPECT_STREQ(run_error(in, "if \"1\" then else x").what(), "if: no command after 'then'");
  EXPECT_STREQ(run_error(in, "if \"1\" then x else").what(), "if: no command after 'else'");
  EXPECT_STREQ(run_error(in, "if \"1\" then x elif").what(), "if: missing condition after 'elif'");
  EXPECT_STREQ(run_error(in, "if \"1\" then x else y else z").what(), "if: nothing may follow the commands of 'else'");
  EXPECT_STREQ(run_error(in, "if \"1\" then \"\"").what(), "if: empty command");
  InputError cond = run_error(in, "if \"1 +\" then x", "in.i");
  EXPECT_STREQ(cond.what(),
               "syntax error in expression '1 +': expected a number, name or '(' but found the end of the expression");
  EXPECT_EQ(cond.col(), 7);
  // An error inside an if command points into the quotes of the if line.
  InputError inner = run_error(in, "cmd\nif \"1\" then \"print $(2*nope)\"", "in.i");
  EXPECT_EQ(inner.loc().line, 2);
  EXPECT_EQ(inner.col(), 23);
  EXPECT_EQ(inner.format(), "ERROR: in.i:2: unknown name 'nope' in expression '2*nope'\n"
                            "     2 | if \"1\" then \"print $(2*nope)\"\n"
                            "       |                        ^^^^");
  InputError host_err = run_error(in, "cmd\ncmd\nif \"1\" then boom", "in.i");
  EXPECT_EQ(host_err.loc().line, 3);
}

TEST_F(InputDeck, IncludeRelativeToTheWorkingDirectory) {
  TempDir dir;
  dir.write("params.in", "variable r equal 0.5mm\ninner $(v_r*1000:%g)\n");
  std::filesystem::create_directories(dir.path / "sub");
  dir.write("sub/deep.in", "deep\n");
  std::string main = dir.write("main.in", "before\ninclude params.in\nvariable d string sub\ninclude ${d}/deep.in\nafter $(v_r*2000:%g)\n");
  auto old = std::filesystem::current_path();
  std::filesystem::current_path(dir.path);
  try {
    in.run_file("main.in");
  } catch (...) {
    std::filesystem::current_path(old);
    throw;
  }
  std::filesystem::current_path(old);
  EXPECT_EQ(host.executed, (Strings{"before", "inner 0.5", "deep", "after 1"}));
  EXPECT_EQ(host.commands[1].loc.file, "params.in");
  EXPECT_EQ(host.commands[1].loc.line, 2);
  EXPECT_EQ(host.commands[3].loc.file, "main.in");
  EXPECT_EQ(host.commands[3].loc.line, 5);
}

TEST_F(InputDeck, IncludeMissingFile) {
  InputError e = run_error(in, "cmd\ninclude nothere.in\n", "in.inc");
  EXPECT_STREQ(e.what(), "cannot open file 'nothere.in': No such file or directory");
  EXPECT_EQ(e.loc().file, "in.inc");
  EXPECT_EQ(e.loc().line, 2);
  EXPECT_EQ(e.col(), 8);
  EXPECT_EQ(e.format(), "ERROR: in.inc:2: cannot open file 'nothere.in': No such file or directory\n"
                        "     2 | include nothere.in\n"
                        "       |         ^^^^^^^^^^");
}

TEST_F(InputDeck, RecursiveInclude) {
  TempDir dir;
  std::string self = (dir.path / "self.in").string();
  dir.write("self.in", "step\ninclude " + self + "\n");
  try {
    in.run_file(self);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "include nesting too deep (recursive include of '" + self + "'?)");
    EXPECT_EQ(e.loc().file, self);
    EXPECT_EQ(e.loc().line, 2);
  }
  EXPECT_EQ(host.executed.size(), 32u);  // 32 files were open when the 33rd include was refused
  // The reader is usable afterwards (stacks unwound).
  host.executed.clear();
  in.run_string("ok");
  EXPECT_EQ(host.executed, (Strings{"ok"}));
}

TEST_F(InputDeck, RunFileMissing) {
  try {
    in.run_file("/nonexistent/deck.in");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_FALSE(e.has_loc());
    EXPECT_EQ(e.format(), "ERROR: cannot open file '/nonexistent/deck.in': No such file or directory");
  }
}

TEST_F(InputDeck, Print) {
  TempDir dir;
  std::string out = (dir.path / "p.txt").string();
  in.run_string(
      "variable x equal 1.5\n"
      "print \"x = $x\"\n"
      "print 'single ${x}'\n"
      "print hidden screen no file " + out + "\n"
      "print more append " + out + " screen yes\n");
  ASSERT_EQ(host.messages.size(), 3u);
  EXPECT_EQ(host.messages[0], (std::pair<std::string, bool>{"x = 1.5", true}));
  EXPECT_EQ(host.messages[1].first, "single 1.5");
  EXPECT_EQ(host.messages[2].first, "more");
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(ss.str(), "hidden\nmore\n");
  EXPECT_STREQ(run_error(in, "print hello world").what(),
               "print: unknown keyword 'world' (expected one of: screen, file, append, universe; quote text that has spaces)");
  EXPECT_STREQ(run_error(in, "print x screen maybe").what(), "print: screen value must be one of yes|no, not 'maybe'");
  EXPECT_STREQ(run_error(in, "print").what(),
               "print: missing text (usage: print \"text\" [screen yes|no] [file|append FILE])");
}

TEST_F(InputDeck, LogEchoClear) {
  in.run_string("log run.log\nlog other.log append\nlog none\nclear\n");
  EXPECT_EQ(host.logs, (std::vector<std::pair<std::string, bool>>{{"run.log", false}, {"other.log", true}, {"none", false}}));
  EXPECT_EQ(host.clears, 1);
  EXPECT_STREQ(run_error(in, "log a b").what(), "log: unknown keyword 'b' (expected one of: append)");
  EXPECT_STREQ(run_error(in, "echo loud").what(), "echo: echo mode must be one of none|screen|log|both, not 'loud'");
  EXPECT_STREQ(run_error(in, "clear now").what(), "clear: takes no arguments");
}

TEST_F(InputDeck, EchoRoutesSubstitutedLines) {
  in.run_string(
      "variable v string 7\n"
      "echo screen\n"
      "cmd $v # comment\n"
      "echo log\n"
      "cmd2 ${v}\n"
      "echo both\n"
      "cmd3\n"
      "echo none\n"
      "cmd4\n");
  EXPECT_EQ(host.messages, (std::vector<std::pair<std::string, bool>>{
                               {"cmd 7", false}, {"echo log", false}, {"cmd3", true}, {"echo none", true}}));
  EXPECT_EQ(host.log_only, (Strings{"cmd2 7", "echo both"}));
  EXPECT_EQ(in.echo(), cleave::Input::Echo::None);
}

TEST_F(InputDeck, QuitStopsReading) {
  in.run_string("a\nquit\nb\n");
  EXPECT_EQ(host.executed, (Strings{"a"}));
  EXPECT_EQ(in.quit_status(), 0);
  in.run_string("c\n");  // a new top-level run starts afresh
  EXPECT_FALSE(in.quit_status().has_value());
  EXPECT_STREQ(run_error(in, "quit x").what(), "quit: exit status: 'x' is not an integer");
}

TEST_F(InputDeck, QuitFromIncludeAndIf) {
  TempDir dir;
  std::string inc = dir.write("q.in", "inner\nif \"1\" then \"quit 3\"\nnot_here\n");
  in.run_string("outer\ninclude " + inc + "\nnot_here_either\n");
  EXPECT_EQ(host.executed, (Strings{"outer", "inner"}));
  EXPECT_EQ(in.quit_status(), 3);
}

TEST_F(InputDeck, RunCommandFromTheEngine) {
  cleave::SourceLoc loc{"in.e", 9, "fix p all print 10 \"step $(step)\""};
  in.run_command("print \"step $(step)\"", loc);
  in.run_command("variable z equal 4", loc);
  EXPECT_EQ(host.printed(), (Strings{"step 100"}));
  EXPECT_EQ(in.evaluate("v_z"), 4.0);
  try {
    in.run_command("boom", loc);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.loc().line, 9);
  }
  try {
    in.run_command("jump SELF somewhere", loc);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "jump: label 'somewhere' not found (no deck file is being read)");
  }
}

}  // namespace
}  // namespace cleave_input_test
