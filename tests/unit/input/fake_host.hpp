// A recording InputHost for the deck-reader tests: no engine, just the calls the reader makes.
// In its own namespace so it cannot clash (ODR) with other test helpers in the same binary.
#pragma once
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "input/host.hpp"
#include "input/input.hpp"

namespace cleave_input_test {

using cleave::Command;
using cleave::InputError;

struct FakeHost : cleave::InputHost {
  std::vector<std::string> executed;  // "name arg1 arg2 ..." of every engine command
  std::vector<Command> commands;
  std::vector<std::pair<std::string, bool>> messages;  // (text, to_log)
  std::vector<std::string> log_only;
  std::vector<std::pair<std::string, bool>> logs;      // open_log(path, append)
  std::map<std::string, double> thermo{{"step", 100}, {"time", 0.5}, {"ke", 2.5}};
  std::map<std::pair<std::string, int>, double> fixes{{{"load", 0}, 7.0}, {{"load", 2}, 9.0}};
  std::map<std::pair<std::string, int>, double> computes{{{"stress", 0}, 3.0}, {{"stress", 1}, 4.0}};
  int clears = 0;

  void execute(const Command& c) override {
    commands.push_back(c);
    std::string s = c.name;
    for (const auto& a : c.args) s += " " + a.text;
    executed.push_back(s);
    if (c.name == "boom") throw InputError("boom: host failure");
  }
  std::optional<double> thermo_keyword(std::string_view name) override {
    auto it = thermo.find(std::string(name));
    if (it == thermo.end()) return std::nullopt;
    return it->second;
  }
  std::optional<double> fix_value(std::string_view id, int index) override {
    auto it = fixes.find({std::string(id), index});
    if (it == fixes.end()) return std::nullopt;
    return it->second;
  }
  std::optional<double> compute_value(std::string_view id, int index) override {
    auto it = computes.find({std::string(id), index});
    if (it == computes.end()) return std::nullopt;
    return it->second;
  }
  std::optional<double> group_function(std::string_view fn, std::string_view group, std::string_view arg) override {
    if (group != "top") return std::nullopt;
    if (fn == "count") return 42.0;
    if (fn == "xcm") return arg == "x" ? 1.0 : arg == "y" ? 2.0 : 3.0;
    if (fn == "bound") return arg == "zmax" ? 0.25 : -0.25;
    return std::nullopt;
  }
  void clear() override { ++clears; }
  void message(const std::string& text, bool to_log) override { messages.emplace_back(text, to_log); }
  void log_message(const std::string& text) override { log_only.push_back(text); }
  void open_log(const std::string& path, bool append) override { logs.emplace_back(path, append); }

  std::vector<std::string> printed() const {
    std::vector<std::string> out;
    for (const auto& m : messages) out.push_back(m.first);
    return out;
  }
};

// A fresh directory under the system temp dir, removed at the end of the test.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path = std::filesystem::temp_directory_path() /
           (std::string("cleave_input_") + info->test_suite_name() + "_" + info->name());
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    auto p = path / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
};

// Run `deck` and return the error (fails the test if there is none).
inline InputError run_error(cleave::Input& in, const std::string& deck, const std::string& name = "in.test") {
  try {
    in.run_string(deck, name);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError from:\n" << deck;
  return InputError("no error");
}

}  // namespace cleave_input_test
