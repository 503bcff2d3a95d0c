// Equal-style expressions: every operator and function with exact answers, LAMMPS precedence,
// references to the host, and error messages.
#include <cmath>

#include <gtest/gtest.h>

#include "fake_host.hpp"
#include "input/expression.hpp"
#include "input/variables.hpp"

namespace cleave_input_test {
namespace {

using cleave::Expression;
using cleave::ExpressionError;

class InputExpression : public ::testing::Test {
 protected:
  FakeHost host;
  cleave::Variables vars{host};
  double ev(const std::string& e) { return Expression::parse(e).eval(vars); }
  std::string err(const std::string& e) {
    try {
      ev(e);
    } catch (const InputError& x) {
      return x.what();
    }
    ADD_FAILURE() << "no error for " << e;
    return "";
  }
  void define(const std::string& line) {
    Command c;
    c.name = "variable";
    size_t s = 0;
    while (s < line.size()) {
      size_t e = line.find(' ', s);
      if (e == std::string::npos) e = line.size();
      c.args.push_back({line.substr(s, e - s), static_cast<int>(s), false});
      s = e + 1;
    }
    vars.define(c);
  }
};

TEST_F(InputExpression, Numbers) {
  EXPECT_EQ(ev("42"), 42.0);
  EXPECT_EQ(ev("1e-6"), 1e-6);
  EXPECT_EQ(ev("2.5E3"), 2500.0);
  EXPECT_EQ(ev(".5"), 0.5);
  EXPECT_EQ(ev("3."), 3.0);
  EXPECT_EQ(ev("  7  "), 7.0);
}

TEST_F(InputExpression, UnitSuffixes) {
  EXPECT_DOUBLE_EQ(ev("0.2mm"), 0.2e-3);
  EXPECT_DOUBLE_EQ(ev("50MPa"), 50e6);
  EXPECT_DOUBLE_EQ(ev("10us"), 10e-6);
  EXPECT_DOUBLE_EQ(ev("2km"), 2000.0);
  EXPECT_DOUBLE_EQ(ev("1e-3m*2"), 2e-3);
  EXPECT_DOUBLE_EQ(ev("2*1.5GPa"), 3e9);
  EXPECT_NE(err("3xyz").find("unknown unit 'xyz' in '3xyz'"), std::string::npos) << err("3xyz");
}

TEST_F(InputExpression, Arithmetic) {
  EXPECT_EQ(ev("1+2"), 3.0);
  EXPECT_EQ(ev("5-7"), -2.0);
  EXPECT_EQ(ev("6*7"), 42.0);
  EXPECT_EQ(ev("7/2"), 3.5);
  EXPECT_EQ(ev("7%3"), 1.0);
  EXPECT_EQ(ev("2^10"), 1024.0);
  EXPECT_EQ(ev("1+2*3"), 7.0);
  EXPECT_EQ(ev("(1+2)*3"), 9.0);
  EXPECT_EQ(ev("10-4-3"), 3.0);   // left to right
  EXPECT_EQ(ev("64/4/2"), 8.0);
  EXPECT_EQ(ev("2*-3"), -6.0);
  EXPECT_EQ(ev("+4"), 4.0);
  EXPECT_EQ(ev("- -4"), 4.0);
}

// LAMMPS manual: unary minus is above ^, and operators are evaluated left to right.
TEST_F(InputExpression, LammpsPrecedence) {
  EXPECT_EQ(ev("-2^2"), 4.0);
  EXPECT_EQ(ev("-(2^2)"), -4.0);
  EXPECT_EQ(ev("2^3^2"), 64.0);
  EXPECT_EQ(ev("2^(3^2)"), 512.0);
  EXPECT_EQ(ev("2^-1"), 0.5);
  EXPECT_EQ(ev("2*3^2"), 18.0);
  EXPECT_EQ(ev("!0+1"), 2.0);      // (!0)+1
  EXPECT_EQ(ev("1+2<4"), 1.0);     // arithmetic above relational
  EXPECT_EQ(ev("1<2==1"), 1.0);    // relational above equality
  EXPECT_EQ(ev("1||0&&0"), 1.0);   // && above ||
  EXPECT_EQ(ev("0&&1||1"), 1.0);
}

TEST_F(InputExpression, ComparisonAndLogic) {
  EXPECT_EQ(ev("1<2"), 1.0);
  EXPECT_EQ(ev("2<2"), 0.0);
  EXPECT_EQ(ev("2<=2"), 1.0);
  EXPECT_EQ(ev("3>2"), 1.0);
  EXPECT_EQ(ev("2>=3"), 0.0);
  EXPECT_EQ(ev("2==2"), 1.0);
  EXPECT_EQ(ev("2!=2"), 0.0);
  EXPECT_EQ(ev("1&&2"), 1.0);
  EXPECT_EQ(ev("1&&0"), 0.0);
  EXPECT_EQ(ev("0||0"), 0.0);
  EXPECT_EQ(ev("0||3"), 1.0);
  EXPECT_EQ(ev("1|^1"), 0.0);
  EXPECT_EQ(ev("1|^0"), 1.0);
  EXPECT_EQ(ev("!0"), 1.0);
  EXPECT_EQ(ev("!5"), 0.0);
  EXPECT_EQ(ev("!!5"), 1.0);
}

TEST_F(InputExpression, Functions) {
  EXPECT_EQ(ev("sqrt(16)"), 4.0);
  EXPECT_EQ(ev("exp(0)"), 1.0);
  EXPECT_DOUBLE_EQ(ev("ln(exp(2))"), 2.0);
  EXPECT_EQ(ev("log(1000)"), 3.0);
  EXPECT_EQ(ev("abs(-3)"), 3.0);
  EXPECT_EQ(ev("sin(0)"), 0.0);
  EXPECT_EQ(ev("cos(0)"), 1.0);
  EXPECT_DOUBLE_EQ(ev("tan(PI/4)"), 1.0);
  EXPECT_DOUBLE_EQ(ev("asin(1)"), M_PI / 2);
  EXPECT_EQ(ev("acos(1)"), 0.0);
  EXPECT_DOUBLE_EQ(ev("atan(1)"), M_PI / 4);
  EXPECT_DOUBLE_EQ(ev("atan2(1,-1)"), 3 * M_PI / 4);
  EXPECT_EQ(ev("min(3,1,2)"), 1.0);
  EXPECT_EQ(ev("max(3, 1, 2)"), 3.0);
  EXPECT_EQ(ev("floor(-1.5)"), -2.0);
  EXPECT_EQ(ev("ceil(1.2)"), 2.0);
  EXPECT_EQ(ev("round(2.5)"), 3.0);
  EXPECT_EQ(ev("round(-2.5)"), -3.0);
  EXPECT_EQ(ev("ternary(1,10,20)"), 10.0);
  EXPECT_EQ(ev("ternary(0,10,20)"), 20.0);
  EXPECT_EQ(ev("sqrt(9)+max(1,sqrt(4))*2"), 7.0);
  EXPECT_EQ(ev("PI"), 3.14159265358979323846);
  EXPECT_EQ(ev("yes+on+true+no+off+false"), 3.0);
}

TEST_F(InputExpression, HostReferences) {
  EXPECT_EQ(ev("step"), 100.0);
  EXPECT_EQ(ev("step*time"), 50.0);
  EXPECT_EQ(ev("f_load"), 7.0);
  EXPECT_EQ(ev("f_load[2]"), 9.0);
  EXPECT_EQ(ev("c_stress+c_stress[1]"), 7.0);
  EXPECT_EQ(ev("count(top)"), 42.0);
  EXPECT_EQ(ev("xcm(top,y)"), 2.0);
  EXPECT_EQ(ev("bound( top , zmax )*4"), 1.0);
  // Host values are read at every evaluation, not at parse time.
  Expression e = Expression::parse("ke*2");
  EXPECT_EQ(e.eval(vars), 5.0);
  host.thermo["ke"] = 4.0;
  EXPECT_EQ(e.eval(vars), 8.0);
  EXPECT_FALSE(e.is_constant());
  EXPECT_TRUE(Expression::parse("2*PI+sqrt(4)").is_constant());
}

TEST_F(InputExpression, VariableReferences) {
  define("a equal 2");
  define("b equal v_a*3");
  define("s string 2.5");
  define("len string 2mm");
  EXPECT_EQ(ev("v_b+1"), 7.0);
  EXPECT_EQ(ev("v_s*2"), 5.0);
  EXPECT_DOUBLE_EQ(ev("v_len"), 2e-3);
  define("a equal 10");  // equal-style variables are evaluated afresh each time
  EXPECT_EQ(ev("v_b"), 30.0);
}

TEST_F(InputExpression, SelfReferenceIsAnError) {
  define("a equal v_a+1");
  EXPECT_EQ(err("v_a"), "variable 'a' refers to itself (a -> a)");
  define("p equal v_q");
  define("q equal 1+v_p");
  EXPECT_EQ(err("v_p"), "variable 'p' refers to itself (p -> q -> p)");
}

TEST_F(InputExpression, UnknownNames) {
  EXPECT_EQ(err("1+foo"), "unknown name 'foo' in expression '1+foo'");
  define("x equal 1");
  EXPECT_EQ(err("x*2"), "unknown name 'x' in expression 'x*2'; did you mean v_x?");
  EXPECT_EQ(err("v_nope"), "undefined variable 'nope' in expression 'v_nope'");
  EXPECT_EQ(err("f_nope"), "f_nope: no fix with ID 'nope' (in expression 'f_nope')");
  EXPECT_EQ(err("c_stress[5]"), "c_stress[5]: no compute with ID 'stress' or it has no value 5 (in expression 'c_stress[5]')");
  EXPECT_EQ(err("count(bottom)"), "count(): unknown group 'bottom' (in expression 'count(bottom)')");
  define("s string abc");
  EXPECT_EQ(err("v_s"), "variable 's' has the value 'abc', which is not a number");
}

TEST_F(InputExpression, SyntaxErrors) {
  EXPECT_EQ(err("2+"), "syntax error in expression '2+': expected a number, name or '(' but found the end of the expression");
  EXPECT_EQ(err("2+*3"), "syntax error in expression '2+*3': expected a number, name or '(' but found '*'");
  EXPECT_EQ(err("(1+2"), "syntax error in expression '(1+2': expected ')' to close the '(' at position 1 but found the end of the expression");
  EXPECT_EQ(err("1 2"), "syntax error in expression '1 2': expected an operator or the end of the expression but found '2'");
  EXPECT_EQ(err("1 & 2"), "syntax error in expression '1 & 2': expected an operator or the end of the expression but found '&' (logical and is '&&')");
  EXPECT_EQ(err("1 = 2"), "syntax error in expression '1 = 2': expected an operator or the end of the expression but found '=' (comparison is '==')");
  EXPECT_EQ(err(""), "syntax error in expression '': the expression is empty");
  EXPECT_EQ(err("sqrt(1,2)"), "syntax error in expression 'sqrt(1,2)': sqrt() takes 1 argument, got 2");
  EXPECT_EQ(err("atan2(1)"), "syntax error in expression 'atan2(1)': atan2() takes 2 arguments, got 1");
  EXPECT_EQ(err("min(1)"), "syntax error in expression 'min(1)': min() takes at least 2 arguments, got 1");
  EXPECT_EQ(err("sqr(4)"), "syntax error in expression 'sqr(4)': unknown function 'sqr'; did you mean sqrt, sin?");
  EXPECT_EQ(err("xcm(top,w)"), "syntax error in expression 'xcm(top,w)': unknown keyword 'w' in xcm(group,x|y|z)");
  EXPECT_EQ(err("count(a,b)"), "syntax error in expression 'count(a,b)': count needs count(group) (found 'a,b')");
  EXPECT_EQ(err("f_load[0]"), "syntax error in expression 'f_load[0]': the index in 'f_load[0]' must be a positive integer");
  EXPECT_EQ(err("v_a[1]"), "syntax error in expression 'v_a[1]': 'v_a[...]' is not supported: variables have one value");
  EXPECT_EQ(err(")"), "syntax error in expression ')': expected a number, name or '(' but found ')'");
}

TEST_F(InputExpression, ErrorPositions) {
  cleave::SourceLoc loc{"in.x", 3, "variable a equal 2+*3"};
  try {
    Expression::parse("2+*3", &loc, 17);
    FAIL();
  } catch (const ExpressionError& e) {
    EXPECT_EQ(e.loc().line, 3);
    EXPECT_EQ(e.col(), 19);
    EXPECT_EQ(e.pos(), 2);
    EXPECT_EQ(e.format(),
              "ERROR: in.x:3: syntax error in expression '2+*3': expected a number, name or '(' but found '*'\n"
              "     3 | variable a equal 2+*3\n"
              "       |                    ^");
  }
  // Evaluation errors carry the parse-time location too.
  Expression e = Expression::parse("1+bogus", &loc, 10);
  try {
    e.eval(vars);
    FAIL();
  } catch (const InputError& x) {
    EXPECT_EQ(x.loc().file, "in.x");
    EXPECT_EQ(x.col(), 12);
    EXPECT_EQ(x.len(), 5);
  }
}

TEST_F(InputExpression, DeepNestingIsAnErrorNotACrash) {
  std::string deep(5000, '(');
  EXPECT_NE(err(deep + "1").find("nested too deeply"), std::string::npos);
  EXPECT_EQ(ev(std::string(100, '(') + "1" + std::string(100, ')')), 1.0);
}

}  // namespace
}  // namespace cleave_input_test
