// Shared pieces of the libFuzzer harnesses (tests/fuzz/fuzz_*.cpp).
//
// Built two ways:
//  - with clang and -fsanitize=fuzzer (tests/fuzz/CMakeLists.txt, `make fuzz`): libFuzzer's main();
//  - with -DCLEAVE_FUZZ_REPLAY and replay_main.cpp (tests/CMakeLists.txt, every `make test`): a plain
//    program that runs each file of the committed corpus once.
// An expected outcome (the input is rejected with an InputError) returns normally; anything else
// (a crash, a sanitizer report, an exception other than cleave's, an "internal error") is a finding:
// finding() prints it and aborts, which both libFuzzer and ctest see as a failure.
#pragma once
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

namespace fuzz {

// Set by replay_main.cpp to the corpus file being run, so a finding names it.
inline const char* g_current_input = nullptr;

[[noreturn]] inline void finding(const char* what, std::string_view detail) {
  std::fprintf(stderr, "\nFUZZ FINDING: %s\n  %.*s\n", what, static_cast<int>(std::min<size_t>(detail.size(), 2000)),
               detail.data());
  if (g_current_input) std::fprintf(stderr, "  input: %s\n", g_current_input);
  std::fflush(stderr);
  std::abort();
}

// A private scratch directory: decks write dumps, logs, restarts and data files, always relative to
// the current directory. Each input runs inside it (chdir in, then back, so that libFuzzer's own files
// stay where the user asked for them) and it is emptied after each input.
class Scratch {
 public:
  Scratch() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "cleave_fuzz_XXXXXX").string();
    if (!mkdtemp(tmpl.data())) finding("cannot create a scratch directory", tmpl);
    dir_ = tmpl;
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  const std::filesystem::path& dir() const { return dir_; }

  // RAII: inside the scratch directory for one input.
  struct Enter {
    explicit Enter(const Scratch& s) : old(std::filesystem::current_path()) {
      std::filesystem::current_path(s.dir());
    }
    ~Enter() {
      std::error_code ec;
      for (auto& e : std::filesystem::directory_iterator(std::filesystem::current_path(), ec))
        std::filesystem::remove_all(e.path(), ec);
      std::filesystem::current_path(old, ec);
    }
    std::filesystem::path old;
  };

 private:
  std::filesystem::path dir_;
};

inline Scratch& scratch() {
  static Scratch s;
  return s;
}

// Decks may name files; keep them inside the scratch directory: no absolute paths (a word starting
// with '/') and no '..'. The rare deck that builds such a path from variables is not worth a sandbox.
inline bool paths_are_local(std::string_view text) {
  if (text.find("..") != std::string_view::npos) return false;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '/' && text[i] != '~') continue;
    char prev = i == 0 ? ' ' : text[i - 1];
    if (prev == ' ' || prev == '\t' || prev == '\n' || prev == '\r' || prev == '"' || prev == '\'' || prev == '{' ||
        prev == '}' || prev == '=' || prev == ':' || prev == '&')
      return false;
  }
  return true;
}

}  // namespace fuzz
