#include "output/dump.hpp"

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

#include "core/simulation.hpp"

namespace cleave {

Dump::Dump(StyleArgs& a) : id(a.id), group(a.group), style(a.style) {
  groupbit = a.sim.groups.bit(a.group);
  every = a.args.integer("dump interval N", Check::Positive);
  pattern = a.args.word("file name");
  multi_ = pattern.find('*') != std::string::npos;
}

Dump::~Dump() {
  if (fp_) std::fclose(fp_);
}

std::FILE* Dump::file_for_step(int64_t step) {
  if (multi_) {
    std::string name = pattern;
    name.replace(name.find('*'), 1, std::to_string(step));
    if (fp_) std::fclose(fp_);
    fp_ = std::fopen(name.c_str(), "w");
    current_name_ = name;
  } else if (!fp_) {
    fp_ = std::fopen(pattern.c_str(), "w");
    current_name_ = pattern;
  }
  if (!fp_) throw RuntimeError(fmt::format("dump {}: cannot open '{}': {}", id, current_name_, std::strerror(errno)));
  return fp_;
}

void Dump::finish_snapshot() {
  if (!fp_) return;
  bool bad = std::ferror(fp_) || std::fflush(fp_) != 0;
  if (multi_) {
    bad |= std::fclose(fp_) != 0;
    fp_ = nullptr;
  }
  if (bad) throw RuntimeError(fmt::format("dump {}: error writing '{}' (disk full?)", id, current_name_));
}

void Dump::close() {
  if (fp_) std::fclose(fp_);
  fp_ = nullptr;
}

}  // namespace cleave
