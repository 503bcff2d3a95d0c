// Bad arithmetic in equal-style formulas is an error naming the operation, the variable (innermost
// one whose formula failed) and, during a run, the step; legitimate formulas are unaffected.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "fake_host.hpp"
#include "input/expression.hpp"
#include "input/variables.hpp"

namespace cleave_input_test {
namespace {

using cleave::ArithmeticError;
using cleave::Expression;

class ExpressionErrors : public ::testing::Test {
 protected:
  FakeHost host;
  cleave::Input in{host};
  cleave::Variables& vars = in.variables();

  // The message of the error that reading `deck` raises.
  std::string deck_error(const std::string& deck) { return run_error(in, deck, "in.x").what(); }
  // The message of evaluating the equal-style variable `z` defined as `formula`.
  std::string variable_error(const std::string& formula) {
    in.run_string("variable z equal " + formula);
    try {
      vars.number("z");
    } catch (const ArithmeticError& e) {
      EXPECT_EQ(e.variable(), "z");
      return e.what();
    }
    ADD_FAILURE() << "no ArithmeticError for " << formula;
    return "";
  }
  double ev(const std::string& e) { return Expression::parse(e).eval(vars); }
};

TEST_F(ExpressionErrors, DivisionByZeroAtTheLineThatUsesTheVariable) {
  InputError e = run_error(in, "variable a equal 1\nvariable z equal 1/0\nprint \"${z}\"\n", "in.x");
  EXPECT_EQ(e.loc().line, 3);
  EXPECT_EQ(e.format(), "ERROR: in.x:3: variable z: division by zero in '1/0'\n"
                        "     3 | print \"${z}\"\n"
                        "       |        ^^^^");
  EXPECT_EQ(variable_error("0/0"), "variable z: division by zero in '0/0'");
  EXPECT_EQ(variable_error("2*(v_a/(v_a-1))+1"), "variable z: division by zero in '(v_a/(v_a-1))'");
}

TEST_F(ExpressionErrors, ModuloByZero) {
  EXPECT_EQ(variable_error("7%0"), "variable z: modulo by zero in '7%0'");
  EXPECT_EQ(ev("7%3"), 1.0);
}

TEST_F(ExpressionErrors, SquareRootOfANegative) {
  in.run_string("variable a equal -4");
  EXPECT_EQ(variable_error("sqrt(v_a)"), "variable z: square root of a negative number (-4) in 'sqrt(v_a)'");
  EXPECT_EQ(ev("sqrt(0)"), 0.0);
}

TEST_F(ExpressionErrors, LogarithmOfANumberNotPositive) {
  EXPECT_EQ(variable_error("ln(0)"), "variable z: ln of a number <= 0 (0) in 'ln(0)'");
  EXPECT_EQ(variable_error("1+log(-2)"), "variable z: log of a number <= 0 (-2) in 'log(-2)'");
  EXPECT_EQ(ev("ln(1)"), 0.0);
  EXPECT_EQ(ev("log(1000)"), 3.0);
}

TEST_F(ExpressionErrors, PowersWithoutAFiniteValue) {
  EXPECT_EQ(variable_error("0^-1"), "variable z: 0 raised to a negative power (-1) in '0^-1'");
  EXPECT_EQ(variable_error("-8^(1/3)"),
            "variable z: negative base -8 raised to a non-integer power (0.333333) in '-8^(1/3)'");
  EXPECT_EQ(variable_error("10^400"), "variable z: overflow (the result is too large for a double) in '10^400'");
  EXPECT_EQ(ev("0^0"), 1.0);
  EXPECT_EQ(ev("-8^3"), -512.0);
  EXPECT_EQ(ev("0^2"), 0.0);
}

TEST_F(ExpressionErrors, ArcSineAndArcCosineOutsideTheirDomain) {
  EXPECT_EQ(variable_error("asin(1.5)"), "variable z: asin of a number outside [-1, 1] (1.5) in 'asin(1.5)'");
  EXPECT_EQ(variable_error("acos(-2)"), "variable z: acos of a number outside [-1, 1] (-2) in 'acos(-2)'");
  EXPECT_DOUBLE_EQ(ev("asin(1)"), M_PI / 2);
  EXPECT_DOUBLE_EQ(ev("acos(-1)"), M_PI);
}

TEST_F(ExpressionErrors, OverflowAndOtherNonFiniteValues) {
  EXPECT_EQ(variable_error("exp(1000)"),
            "variable z: overflow (the result is too large for a double) in 'exp(1000)'");
  EXPECT_EQ(variable_error("1e300*1e300"),
            "variable z: overflow (the result is too large for a double) in '1e300*1e300'");
  // A value from the host that is already not finite: the formula as a whole is reported.
  host.thermo["ke"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(variable_error("ke*2"), "variable z: the value is nan in 'ke*2'");
  host.thermo["ke"] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(variable_error("ke"), "variable z: the value is inf in 'ke'");
}

TEST_F(ExpressionErrors, TheInnermostVariableIsNamed) {
  in.run_string("variable t equal 1/(step-100)\nvariable s equal 2*v_t");
  InputError e = run_error(in, "print \"s = ${s}\"", "in.x");
  EXPECT_STREQ(e.what(), "variable t: division by zero in '1/(step-100)'");
}

TEST_F(ExpressionErrors, ImmediateAndConditionsPointAtTheOperation) {
  InputError e = run_error(in, "print \"x = $(2+sqrt(-1))\"", "in.x");
  EXPECT_EQ(e.format(), "ERROR: in.x:1: square root of a negative number (-1) in 'sqrt(-1)'\n"
                        "     1 | print \"x = $(2+sqrt(-1))\"\n"
                        "       |                ^^^^^^^^");
  EXPECT_EQ(deck_error("variable n equal 0\nif \"1/v_n > 2\" then \"print big\""),
               "division by zero in '1/v_n'");
}

TEST_F(ExpressionErrors, DuringARunTheStepIsNamed) {
  in.run_string("variable a equal 1\nvariable b equal step-100\nvariable s equal v_a/v_b");
  try {
    vars.number_at_step("s", 200);
    ADD_FAILURE() << "no error";
  } catch (const cleave::RuntimeError& e) {
    EXPECT_STREQ(e.what(), "run: step 200: variable s: division by zero in 'v_a/v_b'");
  }
  host.thermo["step"] = 150;
  EXPECT_EQ(vars.number_at_step("s", 150), 0.02);
}

TEST_F(ExpressionErrors, LegitimateFormulasStillWork) {
  in.run_string("variable n equal 0\nvariable big equal 1e300*1e8");
  EXPECT_EQ(ev("v_n/5"), 0.0);
  EXPECT_EQ(ev("ternary(v_n>0,1/v_n,-1)"), -1.0);      // the branch not taken is not evaluated
  EXPECT_EQ(ev("ternary(v_n==0,7,sqrt(-1))"), 7.0);
  EXPECT_EQ(ev("ternary(0,1/0,5)"), 5.0);
  EXPECT_EQ(ev("v_big"), 1e308);
  EXPECT_EQ(ev("(v_n<1)*(v_n>=0)+(v_n!=0)"), 1.0);
  EXPECT_EQ(ev("1e308 > v_big/10"), 1.0);
  // A fault is not folded away at parse time: it is reported when evaluated, with its context.
  Expression e = Expression::parse("1/0");
  EXPECT_FALSE(e.is_constant());
  EXPECT_TRUE(Expression::parse("2^10").is_constant());
}

}  // namespace
}  // namespace cleave_input_test
