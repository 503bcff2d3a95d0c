// The deck reader: LAMMPS input rules (one command per line, '#' comments, '&' continuation,
// quotes, $x / ${name} / $(expr) substitution) and the language commands it runs itself:
// variable, next, jump, label, if/then/elif/else, include, print, log, echo, clear, quit.
// Every other command goes to the InputHost.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/command.hpp"
#include "input/host.hpp"
#include "input/variables.hpp"

namespace cleave {

class Input {
 public:
  explicit Input(InputHost& host);
  ~Input();

  // -var NAME VALUE... from the command line: defines an index variable before the deck runs;
  // the deck's own `variable NAME index ...` is then ignored (LAMMPS behaviour).
  void set_cli_variable(const std::string& name, const std::vector<std::string>& values);
  void run_file(const std::string& path);                                   // a deck file (top level)
  void run_string(const std::string& text, const std::string& name = "<string>");
  enum class Echo { None, Screen, Log, Both };
  void set_echo(Echo e) { echo_ = e; }

  Variables& variables() { return vars_; }
  // Evaluate an equal-style expression (used by the engine for v_name in thermo, fix halt, ...).
  double evaluate(std::string_view expr);
  // Split one logical line into a Command (exposed for tests). Substitution uses the current variables.
  Command parse_line(const std::string& line, const SourceLoc& loc);

 private:
  struct Frame;
  void run_lines(Frame& f);
  bool builtin(const Command& cmd, Frame& f);  // true if handled
  InputHost& host_;
  Variables vars_;
  Echo echo_ = Echo::None;
  std::vector<std::string> include_stack_;
  Frame* current_ = nullptr;
};

}  // namespace cleave
