// libFuzzer harness: the equal-style expression evaluator (src/input/expression.hpp) with a fake host.
//
// Input: an expression; when it holds a newline, the text before the first one is first defined as
// the equal-style variable `u` (so the fuzzer can build chains of variables: v_u, v_w -> v_u ...).
// Expected outcomes: parse() or eval() throw an ExpressionError/InputError. Findings: a crash,
// sanitizer report or other exception; an error whose caret column lies outside the text; a constant
// (folded) expression that fails to evaluate or evaluates differently twice.
#include <cmath>
#include <cstring>
#include <map>

#include "fuzz_common.hpp"
#include "input/expression.hpp"
#include "input/host.hpp"
#include "input/variables.hpp"

namespace {

class FakeHost : public cleave::InputHost {
 public:
  void execute(const cleave::Command&) override {}
  std::optional<double> thermo_keyword(std::string_view n) override {
    static const std::map<std::string, double, std::less<>> kw = {
        {"step", 100}, {"time", 1e-4}, {"dt", 1e-6}, {"ke", 2.5}, {"nbond", 640}, {"zero", 0}, {"big", 1e300}};
    auto it = kw.find(n);
    if (it == kw.end()) return std::nullopt;
    return it->second;
  }
  std::optional<double> fix_value(std::string_view id, int index) override {
    if (id != "top" && id != "bot") return std::nullopt;
    if (index > 4) throw cleave::InputError("fix '" + std::string(id) + "' has no value [" + std::to_string(index) + "]");
    return id == "top" ? 0.05 * (index + 1) : -0.05;
  }
  std::optional<double> compute_value(std::string_view id, int index) override {
    if (id != "stress") return std::nullopt;
    return 1e6 * index;
  }
  std::optional<double> group_function(std::string_view fn, std::string_view group, std::string_view arg) override {
    if (group != "all" && group != "top") return std::nullopt;
    if (fn == "count") return 42.0;
    if (fn == "xcm") return arg == "x" ? 1.0 : arg == "y" ? 2.0 : 0.0;
    if (fn == "bound") return arg.size() > 1 && arg[1] == 'm' ? -0.5 : 0.5;
    return std::nullopt;
  }
  void clear() override {}
  void message(const std::string&, bool) override {}
  void open_log(const std::string&, bool) override {}
};

cleave::Command variable(const std::string& name, const std::string& style, const std::string& value) {
  cleave::Command c;
  c.name = "variable";
  c.args = {cleave::Token{name}, cleave::Token{style}, cleave::Token{value}};
  c.loc = cleave::SourceLoc{"<fuzz>", 1, "variable " + name + " " + style + " " + value};
  return c;
}

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0; }

void check_caret(const cleave::InputError& e, size_t text_size, const char* where) {
  (void)e.format();
  if (e.col() < -1 || (e.col() >= 0 && static_cast<size_t>(e.col()) > text_size) || e.len() < 0)
    fuzz::finding(where, std::string(e.what()) + " (col " + std::to_string(e.col()) + ", len " +
                             std::to_string(e.len()) + ", text of " + std::to_string(text_size) + " bytes)");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 4096) return 0;
  std::string text(reinterpret_cast<const char*>(data), size);
  FakeHost host;
  cleave::Variables vars(host);
  try {
    vars.define(variable("x", "equal", "2.5"));
    vars.define(variable("w", "equal", "v_u*2+v_x"));
    vars.define(variable("self", "equal", "v_self+1"));
    vars.define(variable("s", "string", "brittle"));
    vars.define(variable("n", "string", "45"));
    vars.define(variable("r", "internal", "0.2mm"));
  } catch (const std::exception& e) {
    fuzz::finding("the harness's own variables failed", e.what());
  }
  std::string expr = text;
  if (auto nl = text.find('\n'); nl != std::string::npos) {
    expr = text.substr(nl + 1);
    try {
      vars.define(variable("u", "equal", text.substr(0, nl)));
    } catch (const cleave::InputError& e) {
      check_caret(e, nl, "a variable definition error points outside the formula");
    } catch (const std::exception& e) {
      fuzz::finding("Variables::define threw a non-InputError", e.what());
    }
  }
  cleave::SourceLoc loc{"<fuzz>", 1, expr};
  cleave::Expression e;
  try {
    e = cleave::Expression::parse(expr, &loc, 0);
  } catch (const cleave::InputError& err) {
    check_caret(err, expr.size(), "a syntax error points outside the expression");
    return 0;
  } catch (const std::exception& err) {
    fuzz::finding("Expression::parse threw a non-InputError", err.what());
  }
  (void)e.bare_name();
  bool constant = e.is_constant();
  for (int pass = 0; pass < 2; ++pass) {
    double v1 = 0, v2 = 0;
    try {
      v1 = e.eval(vars);
      cleave::Expression copy = e;  // copies share the compiled tree
      v2 = copy.eval(vars);
    } catch (const cleave::InputError& err) {
      if (constant) fuzz::finding("a constant expression failed to evaluate", err.what());
      check_caret(err, expr.size(), "an evaluation error points outside the expression");
      return 0;
    } catch (const std::exception& err) {
      fuzz::finding("Expression::eval threw a non-InputError", err.what());
    }
    if (!same(v1, v2)) fuzz::finding("two evaluations of one expression differ", expr);
  }
  // The text evaluator (what $(...) and v_ use) agrees with the compiled one.
  try {
    double a = vars.evaluate(expr);
    double b = e.eval(vars);
    if (!same(a, b)) fuzz::finding("Variables::evaluate and Expression::eval differ", expr);
  } catch (const cleave::InputError&) {
    fuzz::finding("Variables::evaluate failed on an expression that evaluated", expr);
  }
  return 0;
}
