// Line-level rules: words, quotes, comments, continuation, substitution, columns, bad bytes.
#include <gtest/gtest.h>

#include "fake_host.hpp"

namespace cleave_input_test {
namespace {

using cleave::SourceLoc;

class InputParse : public ::testing::Test {
 protected:
  FakeHost host;
  cleave::Input in{host};
  Command parse(const std::string& line) { return in.parse_line(line, SourceLoc{"in.t", 1, line}); }
  InputError parse_error(const std::string& line) {
    try {
      parse(line);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "no error for: " << line;
    return InputError("none");
  }
  std::vector<std::string> texts(const Command& c) {
    std::vector<std::string> v;
    for (const auto& a : c.args) v.push_back(a.text);
    return v;
  }
};

TEST_F(InputParse, WordsAndColumns) {
  Command c = parse("fix  1 all\tmove   0.2mm");
  EXPECT_EQ(c.name, "fix");
  EXPECT_EQ(texts(c), (std::vector<std::string>{"1", "all", "move", "0.2mm"}));
  EXPECT_EQ(c.args[0].col, 5);
  EXPECT_EQ(c.args[1].col, 7);
  EXPECT_EQ(c.args[2].col, 11);
  EXPECT_EQ(c.args[3].col, 18);
  EXPECT_FALSE(c.args[0].quoted);
  EXPECT_EQ(c.loc.file, "in.t");
}

TEST_F(InputParse, BlankAndCommentLines) {
  EXPECT_EQ(parse("").name, "");
  EXPECT_EQ(parse("   \t ").name, "");
  EXPECT_EQ(parse("# just a comment").name, "");
  EXPECT_EQ(parse("   # indented comment").name, "");
}

TEST_F(InputParse, Quotes) {
  Command c = parse(R"(print "a b" 'c  d' """e "f" g""" "")");
  EXPECT_EQ(texts(c), (std::vector<std::string>{"a b", "c  d", "e \"f\" g", ""}));
  for (const auto& a : c.args) EXPECT_TRUE(a.quoted);
  EXPECT_EQ(c.args[0].col, 7);   // first character inside the quotes
  EXPECT_EQ(c.args[1].col, 13);
  EXPECT_EQ(c.args[2].col, 22);
  EXPECT_EQ(c.args[3].col, 34);  // empty: just after the opening quote
  Command d = parse("cmd 'it\"s'");
  EXPECT_EQ(d.args[0].text, "it\"s");
}

TEST_F(InputParse, CommentsOutsideQuotesOnly) {
  EXPECT_EQ(texts(parse("timestep 1.0 # the step")), (std::vector<std::string>{"1.0"}));
  EXPECT_EQ(texts(parse("timestep 1.0#no blank needed")), (std::vector<std::string>{"1.0"}));
  EXPECT_EQ(texts(parse("print \"a # b\" # c")), (std::vector<std::string>{"a # b"}));
  EXPECT_EQ(texts(parse("print 'x#y'")), (std::vector<std::string>{"x#y"}));
  EXPECT_EQ(texts(parse("print \"\"\"x # y\"\"\"")), (std::vector<std::string>{"x # y"}));
}

TEST_F(InputParse, QuoteErrors) {
  InputError e = parse_error("print \"abc");
  EXPECT_STREQ(e.what(), "unterminated quote");
  EXPECT_EQ(e.col(), 6);
  EXPECT_STREQ(parse_error("print 'abc").what(), "unterminated quote");
  EXPECT_STREQ(parse_error("print \"\"\"abc").what(), "unterminated quote");
  EXPECT_EQ(parse_error("print \"\"\"abc").len(), 3);
  InputError f = parse_error("print \"a\"b");
  EXPECT_STREQ(f.what(), "a closing quote must be followed by a blank (or end the line)");
  EXPECT_EQ(f.col(), 9);
  EXPECT_EQ(f.format(), "ERROR: in.t:1: a closing quote must be followed by a blank (or end the line)\n"
                        "     1 | print \"a\"b\n"
                        "       |          ^");
}

TEST_F(InputParse, DollarSubstitutionForms) {
  in.run_string("variable x string 5\nvariable name string hello\nvariable a equal 2*3");
  EXPECT_EQ(texts(parse("cmd $x ${name} $a")), (std::vector<std::string>{"5", "hello", "6"}));
  EXPECT_EQ(texts(parse("cmd $xx")), (std::vector<std::string>{"5x"}));  // $x then a literal x
  EXPECT_EQ(texts(parse("cmd a${x}b")), (std::vector<std::string>{"a5b"}));
  EXPECT_EQ(texts(parse("cmd $(1+2) $(v_a/4) $(1/3:%.3f) $(PI:%8.4f)")),
            (std::vector<std::string>{"3", "1.5", "0.333", "3.1416"}));
  EXPECT_EQ(texts(parse("cmd $(0.1)")), (std::vector<std::string>{"0.10000000000000000555"}));  // %.20g
  EXPECT_EQ(texts(parse("cmd $((1+2)*2)")), (std::vector<std::string>{"6"}));
  EXPECT_EQ(texts(parse("cmd $(2e-3:%g)")), (std::vector<std::string>{"0.002"}));
}

TEST_F(InputParse, NoSubstitutionInsideQuotesOnTheLine) {
  in.run_string("variable x string 5");
  Command c = parse(R"(cmd "$x" '$x' """${x}""" $x)");
  EXPECT_EQ(texts(c), (std::vector<std::string>{"$x", "$x", "${x}", "5"}));
}

TEST_F(InputParse, SubstitutedWordsSplitAndKeepColumns) {
  in.run_string("variable s string \"a b\"\nvariable long string 1234567890");
  Command c = parse("cmd $s ${long} next");
  EXPECT_EQ(texts(c), (std::vector<std::string>{"a", "b", "1234567890", "next"}));
  EXPECT_EQ(c.args[0].col, 4);   // words from a substitution point at the '$'
  EXPECT_EQ(c.args[1].col, 4);
  EXPECT_EQ(c.args[2].col, 7);
  EXPECT_EQ(c.args[3].col, 15);  // column in the original (unsubstituted) line
}

TEST_F(InputParse, SubstitutionErrors) {
  InputError e = parse_error("fix 1 all move ${speed} 0 0");
  EXPECT_STREQ(e.what(), "undefined variable 'speed'");
  EXPECT_EQ(e.col(), 15);
  EXPECT_EQ(e.len(), 8);
  EXPECT_EQ(e.format(), "ERROR: in.t:1: undefined variable 'speed'\n"
                        "     1 | fix 1 all move ${speed} 0 0\n"
                        "       |                ^^^^^^^^");
  in.run_string("variable speed1 equal 2");
  EXPECT_STREQ(parse_error("cmd ${speed}").what(), "undefined variable 'speed'; did you mean speed1?");
  EXPECT_STREQ(parse_error("cmd $q").what(), "undefined variable 'q'");
  EXPECT_EQ(parse_error("cmd $q").col(), 4);
  EXPECT_STREQ(parse_error("cmd 1 $").what(), "'$' at the end of the line (write $x, ${name} or $(expression))");
  EXPECT_STREQ(parse_error("cmd ${abc").what(), "missing '}' to close '${'");
  EXPECT_STREQ(parse_error("cmd $(1+(2)").what(), "missing ')' to close '$('");
  EXPECT_STREQ(parse_error("cmd $(1:%d)").what(),
               "invalid format '%d' in $(...): expected one floating-point conversion such as %.3f, %10.4e or %g");
  InputError x = parse_error("cmd $(1+)");
  EXPECT_STREQ(x.what(),
               "syntax error in expression '1+': expected a number, name or '(' but found the end of the expression");
  EXPECT_EQ(x.col(), 8);
  InputError y = parse_error("cmd $(2*nokey)");
  EXPECT_STREQ(y.what(), "unknown name 'nokey' in expression '2*nokey'");
  EXPECT_EQ(y.col(), 8);
  EXPECT_EQ(y.len(), 5);
}

TEST_F(InputParse, ContinuationJoinsLines) {
  in.run_string("cmd a &\n   b &\nc\ncmd2 d", "in.c");
  ASSERT_EQ(host.commands.size(), 2u);
  EXPECT_EQ(host.executed[0], "cmd a b c");
  EXPECT_EQ(host.commands[0].loc.line, 1);
  EXPECT_EQ(host.commands[0].loc.text, "cmd a    b c");
  EXPECT_EQ(host.commands[0].args[1].col, 9);
  EXPECT_EQ(host.commands[1].loc.line, 4);
  EXPECT_EQ(host.commands[1].loc.file, "in.c");
}

TEST_F(InputParse, ContinuationGluesWithoutBlank) {
  in.run_string("cmd ab&\ncd\ncmd \"long &\n text\"");
  EXPECT_EQ(host.executed, (std::vector<std::string>{"cmd abcd", "cmd long  text"}));
}

TEST_F(InputParse, ContinuationAndComments) {
  // A comment ending in '&' swallows the next line; a comment after '&' stops the continuation.
  in.run_string("# comment &\ncmd hidden\ncmd a & # note\ncmd b");
  EXPECT_EQ(host.executed, (std::vector<std::string>{"cmd a &", "cmd b"}));
}

TEST_F(InputParse, TripleQuotesSpanLines) {
  in.run_string("print \"\"\"line one\n  line two &\nline three\"\"\"\ncmd after");
  ASSERT_EQ(host.messages.size(), 1u);
  EXPECT_EQ(host.messages[0].first, "line one\n  line two &\nline three");
  ASSERT_EQ(host.commands.size(), 1u);
  EXPECT_EQ(host.commands[0].loc.line, 4);
}

TEST_F(InputParse, UnterminatedTripleQuoteAtEndOfFile) {
  InputError e = run_error(in, "cmd a\nprint \"\"\"never\nclosed\n");
  EXPECT_STREQ(e.what(), "unterminated quote");
  EXPECT_EQ(e.loc().line, 2);
  EXPECT_EQ(e.col(), 6);
}

TEST_F(InputParse, WindowsLineEndings) {
  in.run_string("cmd a\r\ncmd b &\r\n c\r\n");
  EXPECT_EQ(host.executed, (std::vector<std::string>{"cmd a", "cmd b c"}));
  EXPECT_EQ(host.commands[1].loc.text, "cmd b  c");
}

TEST_F(InputParse, InvalidBytes) {
  InputError nul = run_error(in, std::string("cmd a\ncmd b\0c\n", 14));
  EXPECT_STREQ(nul.what(), "invalid byte 0x00 (deck files must be UTF-8 text)");
  EXPECT_EQ(nul.loc().line, 2);
  EXPECT_EQ(nul.col(), 5);
  InputError ff = run_error(in, "cmd \xff\n");
  EXPECT_STREQ(ff.what(), "invalid byte 0xff (deck files must be UTF-8 text)");
  EXPECT_EQ(ff.loc().line, 1);
  InputError lone = run_error(in, "cmd caf\xc3\n");  // truncated 2-byte sequence
  EXPECT_STREQ(lone.what(), "invalid byte 0xc3 (deck files must be UTF-8 text)");
  InputError overlong = run_error(in, "cmd \xc0\xaf\n");
  EXPECT_STREQ(overlong.what(), "invalid byte 0xc0 (deck files must be UTF-8 text)");
  host.executed.clear();
  in.run_string("cmd \"Temp\xc3\xa9rature \xe2\x86\x92 \xf0\x9f\x99\x82\"\n");  // valid UTF-8 passes through
  EXPECT_EQ(host.executed, (std::vector<std::string>{"cmd Temp\xc3\xa9rature \xe2\x86\x92 \xf0\x9f\x99\x82"}));
}

TEST_F(InputParse, LineTooLong) {
  std::string big = "cmd " + std::string(1048577, 'x');
  InputError e = run_error(in, "cmd ok\n" + big);
  EXPECT_EQ(std::string(e.what()).rfind("line too long", 0), 0u) << e.what();
  EXPECT_EQ(e.loc().line, 2);
  std::string joined;
  for (int i = 0; i < 3; ++i) joined += std::string(400000, 'y') + "&\n";
  InputError j = run_error(in, "cmd " + joined + "end");
  EXPECT_EQ(std::string(j.what()).rfind("line too long", 0), 0u) << j.what();
  std::string fine = "cmd " + std::string(1000000, 'z');
  host.executed.clear();
  in.run_string(fine);
  EXPECT_EQ(host.executed.size(), 1u);
}

TEST_F(InputParse, EmptyCommandName) {
  InputError e = parse_error("\"\" x");
  EXPECT_STREQ(e.what(), "empty command name");
}

}  // namespace
}  // namespace cleave_input_test
