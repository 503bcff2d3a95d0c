// Test helpers for the region / create_particles / delete_region tests: run deck lines on a
// Simulation without the deck reader (whitespace tokens, columns kept for error positions).
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/simulation.hpp"

namespace cleave::regions_test {

inline Command make_command(const std::string& line) {
  Command c;
  c.loc.file = "<test>";
  c.loc.line = 1;
  c.loc.text = line;
  size_t i = 0;
  bool first = true;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= line.size()) break;
    size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    std::string w = line.substr(i, j - i);
    if (first) {
      c.name = w;
      first = false;
    } else {
      c.args.push_back(Token{w, static_cast<int>(i), false});
    }
    i = j;
  }
  return c;
}

inline void run(Simulation& sim, const std::string& line) { sim.execute(make_command(line)); }

// Runs each line (separated by '\n').
inline void run_lines(Simulation& sim, const std::string& text) {
  size_t s = 0;
  while (s <= text.size()) {
    size_t e = text.find('\n', s);
    if (e == std::string::npos) e = text.size();
    std::string line = text.substr(s, e - s);
    if (line.find_first_not_of(" \t") != std::string::npos) run(sim, line);
    s = e + 1;
  }
}

// The error a line raises ("" if none); `col` receives the error column.
inline std::string error_of(Simulation& sim, const std::string& line, int* col = nullptr) {
  try {
    run(sim, line);
  } catch (const InputError& e) {
    if (col) *col = e.col();
    return e.what();
  }
  return "";
}

// Column of the n-th (0-based) argument of a line, as make_command computes it.
inline int arg_col(const std::string& line, size_t n) { return make_command(line).args.at(n).col; }

}  // namespace cleave::regions_test
