// Shared by the dump styles: the particles of a group in id order, the box header of LAMMPS's text
// dumps, and wrapped positions with image flags.
//
// Image flags: cleave integrates unwrapped positions (distances go through Domain::min_image), so a
// particle that crossed a periodic boundary sits outside the box. Dumps write LAMMPS's convention:
// x wrapped into [lo, hi) and the image flag ix = floor((x - lo) / L), so that x + ix L is the
// unwrapped position (xu). Should an integrator wrap positions itself and keep its crossings in a
// per-atom array "image" (3 doubles), those counts are added.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/simulation.hpp"

namespace cleave::dumpu {

// Indices of the particles in the group, sorted by tag (LAMMPS's `dump_modify sort id`).
inline std::vector<int> selected(const Simulation& sim, uint32_t groupbit) {
  const auto& p = sim.particles;
  std::vector<int> idx;
  idx.reserve(p.size());
  for (size_t i = 0; i < p.size(); ++i)
    if (p.mask[i] & groupbit) idx.push_back(static_cast<int>(i));
  std::sort(idx.begin(), idx.end(), [&](int a, int b) { return p.tag[a] < p.tag[b]; });
  return idx;
}

// "ff ff pp": LAMMPS's boundary flags of the BOX BOUNDS line (cleave keeps only periodic or not).
inline std::string boundary_flags(const Domain& d) {
  std::string s;
  for (int k = 0; k < 3; ++k) s += std::string(k ? " " : "") + (d.periodic[k] ? "pp" : "ff");
  return s;
}

// Box lines of the text dumps: %.17g so that readers get the exact doubles.
inline void write_box(std::FILE* fp, const Domain& d) {
  std::fprintf(fp, "ITEM: BOX BOUNDS %s\n", boundary_flags(d).c_str());
  for (int k = 0; k < 3; ++k) std::fprintf(fp, "%.17g %.17g\n", d.lo[k], d.hi[k]);
}

// Wrapped position and image flag of component k of particle i.
inline void wrap(const Simulation& sim, const std::vector<double>* image, int i, int k, double x, double& w,
                 long long& img) {
  const Domain& d = sim.domain;
  img = image ? static_cast<long long>(std::llround((*image)[static_cast<size_t>(i) * 3 + k])) : 0;
  w = x;
  if (!d.periodic[k]) return;
  const double L = d.length(k);
  if (!(L > 0)) return;
  double f = std::floor((x - d.lo[k]) / L);
  if (f != 0) {
    w = x - f * L;
    if (w >= d.hi[k]) { w -= L; f += 1; }   // round-off at the upper edge
    if (w < d.lo[k]) { w += L; f -= 1; }
    img += static_cast<long long>(f);
  }
}

inline const std::vector<double>* image_array(const Simulation& sim) {
  const auto& ex = sim.particles.extras();
  auto it = ex.find("image");
  return it != ex.end() && it->second.first == 3 ? &it->second.second : nullptr;
}

// Unwrapped position component (x + image L when an integrator wraps and counts crossings).
inline double unwrapped(const Simulation& sim, const std::vector<double>* image, int i, int k, double x) {
  if (!image || !sim.domain.periodic[k]) return x;
  return x + (*image)[static_cast<size_t>(i) * 3 + k] * sim.domain.length(k);
}

// A file name pattern with '*' replaced by the step.
inline std::string step_name(std::string pattern, int64_t step) {
  auto star = pattern.find('*');
  if (star != std::string::npos) pattern.replace(star, 1, std::to_string(step));
  return pattern;
}

}  // namespace cleave::dumpu
