#include "neighbor/neighbor.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "core/simulation.hpp"

namespace cleave {

void NeighborList::clear() {
  *this = NeighborList{};
}

NeighborList::Saved NeighborList::save() const {
  Saved s;
  s.valid = valid_;
  s.row_tags = old_tags_;
  s.first = first;
  s.partner_tags = old_jtags_;
  s.hist = hist;
  s.touch = touch;
  s.xh = xh_; s.yh = yh_; s.zh = zh_;
  return s;
}

void NeighborList::restore(const Simulation& sim, Saved s) {
  const auto& p = sim.particles;
  size_t rows = s.first.empty() ? 0 : s.first.size() - 1;
  size_t npair = s.first.empty() ? 0 : static_cast<size_t>(s.first.back());
  bool ok = s.row_tags.size() >= rows && s.partner_tags.size() == npair && s.touch.size() == npair &&
            s.hist.size() == npair * static_cast<size_t>(hsize);
  for (size_t i = 0; ok && i < rows; ++i) ok = s.first[i] <= s.first[i + 1];
  std::vector<int> j(npair, -1);
  if (ok && s.valid) {
    // A current list: rows are the particles in index order, partners exist.
    ok = rows == p.size() && s.xh.size() == p.size() && s.yh.size() == p.size() && s.zh.size() == p.size();
    for (size_t i = 0; ok && i < rows; ++i) ok = s.row_tags[i] == p.tag[i];
    for (size_t q = 0; ok && q < npair; ++q) ok = (j[q] = p.index_of(s.partner_tags[q])) >= 0;
  } else if (ok) {
    for (size_t q = 0; q < npair; ++q) j[q] = p.index_of(s.partner_tags[q]);
  }
  if (!ok) throw RuntimeError("the saved neighbour list does not match the particles");
  first = std::move(s.first);
  nbr = std::move(j);
  hist = std::move(s.hist);
  touch = std::move(s.touch);
  old_tags_ = std::move(s.row_tags);
  old_jtags_ = std::move(s.partner_tags);
  xh_ = std::move(s.xh); yh_ = std::move(s.yh); zh_ = std::move(s.zh);
  valid_ = s.valid;
  ++version_;
}

par::CrossTerms& NeighborList::cross_terms(int dim, const par::Chunks& ch) {
  const size_t n = first.empty() ? 0 : first.size() - 1;
  if (cversion_ != version_ || cdim_ != dim || cK_ != ch.K || cross_.first.size() != n + 1) {
    std::vector<int> row(nbr.size());
    for (size_t i = 0; i < n; ++i)
      for (int q = first[i]; q < first[i + 1]; ++q) row[static_cast<size_t>(q)] = static_cast<int>(i);
    cross_.build(nbr.size(), n, dim, [&](size_t q) {
      const int j = nbr[q];
      return ch.of(static_cast<size_t>(j)) == ch.of(static_cast<size_t>(row[q])) ? -1 : j;
    });
    cversion_ = version_;
    cdim_ = dim;
    cK_ = ch.K;
  }
  return cross_;
}

bool NeighborList::needs_build(const Simulation& sim) const {
  const auto& p = sim.particles;
  if (!valid_ || xh_.size() != p.size()) return true;
  double lim = 0.25 * skin * skin;  // (skin/2)^2
  double vmax2 = 0;
  int build = 0;
  const double *X = p.x.data(), *Y = p.y.data(), *Z = p.z.data(), *XH = xh_.data(), *YH = yh_.data(), *ZH = zh_.data();
  const double *VX = p.vx.data(), *VY = p.vy.data(), *VZ = p.vz.data();
  // max and or are exact, so these reductions give the same answer for any thread count
#pragma omp parallel for schedule(static) reduction(max : vmax2) reduction(| : build)
  for (long i = 0; i < static_cast<long>(p.size()); ++i) {
    const double dx = X[i] - XH[i], dy = Y[i] - YH[i], dz = Z[i] - ZH[i];
    build |= dx * dx + dy * dy + dz * dz > lim;
    vmax2 = std::max(vmax2, VX[i] * VX[i] + VY[i] * VY[i] + VZ[i] * VZ[i]);
  }
  double step_move = std::sqrt(vmax2) * sim.dt;
  if (step_move > skin) {
    size_t worst = 0;
    double w = -1;
    for (size_t i = 0; i < p.size(); ++i) {
      double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
      if (v2 > w) { w = v2; worst = i; }
    }
    throw RuntimeError(fmt::format(
        "step {}: particle {} moved {:.4g} m in one step, more than the neighbour skin {:.4g} m; likely cause: "
        "the timestep {:.4g} s is above the critical one (`timestep auto 0.8` would use {:.4g} s) or a fix "
        "gives it an unphysical velocity",
        sim.step, p.tag[worst], step_move, skin, sim.dt, 0.8 * sim.critical_timestep()));
  }
  return build != 0;
}

void NeighborList::spatial_sort(Simulation& sim, double cell) {
  auto& p = sim.particles;
  size_t n = p.size();
  double lo[3] = {1e300, 1e300, 1e300};
  for (size_t i = 0; i < n; ++i) { lo[0] = std::min(lo[0], p.x[i]); lo[1] = std::min(lo[1], p.y[i]); lo[2] = std::min(lo[2], p.z[i]); }
  std::vector<uint64_t> key(n);
  for (size_t i = 0; i < n; ++i) {
    uint64_t cx = static_cast<uint64_t>((p.x[i] - lo[0]) / cell), cy = static_cast<uint64_t>((p.y[i] - lo[1]) / cell),
             cz = static_cast<uint64_t>((p.z[i] - lo[2]) / cell);
    key[i] = (cz << 42) | (cy << 21) | cx;
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  bool identity = true;
  for (size_t k = 0; k < n && identity; ++k) identity = order[k] == static_cast<int>(k);
  if (identity) return;
  p.permute(order);
  sim.bonds.refresh_indices(p);
  sim.bonds.sort_by_particles();
}

void NeighborList::build(Simulation& sim) {
  auto& p = sim.particles;
  const auto& dom = sim.domain;
  size_t n = p.size();
  double rmin = 1e300, rmax = 0;
  for (double r : p.radius) { rmin = std::min(rmin, r); rmax = std::max(rmax, r); }
  if (n == 0) { first.assign(1, 0); nbr.clear(); hist.clear(); touch.clear(); valid_ = true; xh_.clear(); yh_.clear(); zh_.clear(); ++version_; return; }
  if (skin < 0) skin = 0.2 * rmin;
  double gap = sim.contact ? sim.contact->interaction_gap() : 0.0;
  double cell = 2 * rmax + skin + gap;

  // Old pairs, keyed by tag pair, to carry contact history over.
  std::vector<std::pair<uint64_t, int>> old_keys;
  std::vector<double> old_hist;
  if (hsize > 0 && !nbr.empty() && first.size() >= 2) {
    size_t nold = first.size() - 1;
    for (size_t i = 0; i < nold && i < old_tags_.size(); ++i)
      for (int q = first[i]; q < first[i + 1]; ++q) {
        bool keep = touch.size() > static_cast<size_t>(q) && touch[q];
        for (int h = 0; h < hsize && !keep; ++h) keep = hist[static_cast<size_t>(q) * hsize + h] != 0.0;
        if (!keep) continue;
        uint64_t key = (static_cast<uint64_t>(old_tags_[i]) << 32) | static_cast<uint64_t>(old_jtags_[q]);
        old_keys.emplace_back(key, static_cast<int>(old_hist.size() / hsize));
        old_hist.insert(old_hist.end(), hist.begin() + static_cast<long>(q) * hsize,
                        hist.begin() + static_cast<long>(q + 1) * hsize);
      }
    std::sort(old_keys.begin(), old_keys.end());
  }

  if (sort_every > 0 && nbuilds % sort_every == 0) spatial_sort(sim, cell);

  // Bin.
  int nc[3] = {1, 1, 1};
  double blo[3], bcell[3];
  const std::vector<double>* X[3] = {&p.x, &p.y, &p.z};
  for (int d = 0; d < 3; ++d) {
    double lo = dom.lo[d], hi = dom.hi[d];
    if (!dom.periodic[d] || d >= dom.dimension) {
      lo = 1e300; hi = -1e300;
      for (double v : *X[d]) { lo = std::min(lo, v); hi = std::max(hi, v); }
    }
    double L = std::max(hi - lo, 0.0);
    if (d < dom.dimension) nc[d] = std::max(1, static_cast<int>(L / cell));
    if (dom.periodic[d] && d < dom.dimension && nc[d] < 3) nc[d] = 1;  // tiny periodic box: one cell, all pairs
    if (nc[d] > 4096) nc[d] = 4096;
    blo[d] = lo;
    bcell[d] = nc[d] > 0 && L > 0 ? L / nc[d] : 1.0;
  }
  size_t ncell = static_cast<size_t>(nc[0]) * nc[1] * nc[2];
  cell_head_.assign(ncell, -1);
  cell_next_.assign(n, -1);
  std::vector<int> pc(n * 3);
  for (size_t i = 0; i < n; ++i) {
    int c[3];
    for (int d = 0; d < 3; ++d) {
      int k = static_cast<int>(((*X[d])[i] - blo[d]) / bcell[d]);
      c[d] = std::clamp(k, 0, nc[d] - 1);
      pc[i * 3 + d] = c[d];
    }
    size_t id = (static_cast<size_t>(c[2]) * nc[1] + c[1]) * nc[0] + c[0];
    // Insert at the end of the cell's chain so each chain is in index order (deterministic).
    cell_next_[i] = -1;
    if (cell_head_[id] < 0) cell_head_[id] = static_cast<int>(i);
    else {
      int t = cell_head_[id];
      while (cell_next_[t] >= 0) t = cell_next_[t];
      cell_next_[t] = static_cast<int>(i);
    }
  }

  first.assign(n + 1, 0);
  nbr.clear();
  std::vector<int> stencil;
  const int rz = dom.dimension == 3 ? 1 : 0;
  for (size_t i = 0; i < n; ++i) {
    first[i] = static_cast<int>(nbr.size());
    stencil.clear();
    for (int dz = -rz; dz <= rz; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          int c[3] = {pc[i * 3] + dx, pc[i * 3 + 1] + dy, pc[i * 3 + 2] + dz};
          bool ok = true;
          for (int d = 0; d < 3; ++d) {
            if (c[d] >= 0 && c[d] < nc[d]) continue;
            if (dom.periodic[d] && d < dom.dimension) c[d] = (c[d] + nc[d]) % nc[d];
            else ok = false;
          }
          if (!ok) continue;
          stencil.push_back(static_cast<int>((static_cast<size_t>(c[2]) * nc[1] + c[1]) * nc[0] + c[0]));
        }
    std::sort(stencil.begin(), stencil.end());
    stencil.erase(std::unique(stencil.begin(), stencil.end()), stencil.end());
    size_t row0 = nbr.size();
    for (int cidx : stencil)
      for (int j = cell_head_[cidx]; j >= 0; j = cell_next_[j]) {
        if (p.tag[j] <= p.tag[i]) continue;  // each pair once, oriented from the lower tag
        double dx = dom.min_image(0, p.x[j] - p.x[i]), dy = dom.min_image(1, p.y[j] - p.y[i]),
               dz = dom.min_image(2, p.z[j] - p.z[i]);
        double cut = p.radius[i] + p.radius[j] + skin + gap;
        if (dx * dx + dy * dy + dz * dz < cut * cut) nbr.push_back(j);
      }
    std::sort(nbr.begin() + static_cast<long>(row0), nbr.end());
  }
  first[n] = static_cast<int>(nbr.size());

  hist.assign(nbr.size() * static_cast<size_t>(hsize), 0.0);
  touch.assign(nbr.size(), 0);
  old_tags_.assign(p.tag.begin(), p.tag.end());
  old_jtags_.resize(nbr.size());
  for (size_t q = 0; q < nbr.size(); ++q) old_jtags_[q] = p.tag[nbr[q]];
  if (!old_keys.empty()) {
    for (size_t i = 0; i < n; ++i)
      for (int q = first[i]; q < first[i + 1]; ++q) {
        uint64_t key = (static_cast<uint64_t>(p.tag[i]) << 32) | static_cast<uint64_t>(p.tag[nbr[q]]);
        auto it = std::lower_bound(old_keys.begin(), old_keys.end(), std::make_pair(key, -1));
        if (it == old_keys.end() || it->first != key) continue;
        std::copy_n(old_hist.begin() + static_cast<long>(it->second) * hsize, hsize,
                    hist.begin() + static_cast<long>(q) * hsize);
        touch[q] = 1;
      }
  }
  xh_ = p.x; yh_ = p.y; zh_ = p.z;
  valid_ = true;
  ++nbuilds;
  ++version_;
}

}  // namespace cleave
