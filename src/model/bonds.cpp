#include "model/bonds.hpp"

#include <algorithm>
#include <numeric>

#include "particles/particles.hpp"

namespace cleave {

void BondStore::prepare_buffers(int dim) {
  // Sized, not cleared: the style writes every bond's slots (zeros for broken bonds) each step.
  if (fbuf.size() != size() * fstride(dim)) fbuf.assign(size() * fstride(dim), 0.0);
  if (fail.size() != size()) fail.assign(size(), 0);
}

void BondStore::gather_forces(Particles& p, int dim) {
  const size_t n = p.size();
  if (csr_version_ != version || csr_n_ != n) {
    pfirst_.assign(n + 1, 0);
    for (size_t k = 0; k < size(); ++k) { ++pfirst_[ia[k] + 1]; ++pfirst_[ib[k] + 1]; }
    for (size_t i = 0; i < n; ++i) pfirst_[i + 1] += pfirst_[i];
    plist_.assign(pfirst_[n], 0);
    std::vector<int> fill(pfirst_.begin(), pfirst_.end() - 1);
    for (size_t k = 0; k < size(); ++k) {
      plist_[fill[ia[k]]++] = static_cast<int>(2 * k);
      plist_[fill[ib[k]]++] = static_cast<int>(2 * k + 1);
    }
    csr_version_ = version;
    csr_n_ = n;
  }
  const int st = fstride(dim);
  const double* fb = fbuf.data();
  const int* pf = pfirst_.data();
  const int* pl = plist_.data();
  double *FX = p.fx.data(), *FY = p.fy.data(), *FZ = p.fz.data();
  double *TX = p.tx.data(), *TY = p.ty.data(), *TZ = p.tz.data();
  // Each particle's terms in bond order, added to its force as they come: the order of
  // scatter_forces() over all bonds, so one thread may scatter instead (same bits).
  if (dim == 2) {
#pragma omp parallel for schedule(static)
    for (long i = 0; i < static_cast<long>(n); ++i) {
      double fx = FX[i], fy = FY[i], tz = TZ[i];
      for (int q = pf[i]; q < pf[i + 1]; ++q) {
        const int e = pl[q];
        const double* f = fb + static_cast<size_t>(e >> 1) * 4;
        if (e & 1) { fx += f[0]; fy += f[1]; tz += f[3]; }   // i is b: +F
        else { fx -= f[0]; fy -= f[1]; tz += f[2]; }          // i is a: -F
      }
      FX[i] = fx; FY[i] = fy; TZ[i] = tz;
    }
  } else {
#pragma omp parallel for schedule(static)
    for (long i = 0; i < static_cast<long>(n); ++i) {
      double a[6] = {FX[i], FY[i], FZ[i], TX[i], TY[i], TZ[i]};
      for (int q = pf[i]; q < pf[i + 1]; ++q) {
        const int e = pl[q];
        const double* f = fb + static_cast<size_t>(e >> 1) * st;
        if (e & 1) {
          for (int c = 0; c < 3; ++c) { a[c] += f[c]; a[3 + c] += f[6 + c]; }
        } else {
          for (int c = 0; c < 3; ++c) { a[c] -= f[c]; a[3 + c] += f[3 + c]; }
        }
      }
      FX[i] = a[0]; FY[i] = a[1]; FZ[i] = a[2]; TX[i] = a[3]; TY[i] = a[4]; TZ[i] = a[5];
    }
  }
}

void BondStore::scatter_forces(Particles& p, int dim, size_t lo, size_t hi) const {
  const double* fb = fbuf.data();
  const int *A = ia.data(), *Bv = ib.data();
  double *FX = p.fx.data(), *FY = p.fy.data(), *FZ = p.fz.data();
  double *TX = p.tx.data(), *TY = p.ty.data(), *TZ = p.tz.data();
  if (dim == 2) {
    for (size_t k = lo; k < hi; ++k) {
      const double* f = fb + k * 4;
      const int a = A[k], b = Bv[k];
      FX[a] -= f[0]; FY[a] -= f[1]; TZ[a] += f[2];
      FX[b] += f[0]; FY[b] += f[1]; TZ[b] += f[3];
    }
  } else {
    for (size_t k = lo; k < hi; ++k) {
      const double* f = fb + k * 9;
      const int a = A[k], b = Bv[k];
      FX[a] -= f[0]; FY[a] -= f[1]; FZ[a] -= f[2]; TX[a] += f[3]; TY[a] += f[4]; TZ[a] += f[5];
      FX[b] += f[0]; FY[b] += f[1]; FZ[b] += f[2]; TX[b] += f[6]; TY[b] += f[7]; TZ[b] += f[8];
    }
  }
}

void BondStore::reserve(size_t n) {
  tag_a.reserve(n); tag_b.reserve(n); ia.reserve(n); ib.reserve(n); broken.reserve(n);
  state.reserve(n * static_cast<size_t>(nstate));
}

size_t BondStore::add(int64_t a, int64_t b, int i, int j) {
  ++version;
  tag_a.push_back(a); tag_b.push_back(b); ia.push_back(i); ib.push_back(j); broken.push_back(0);
  state.resize(state.size() + nstate, 0.0);
  ++created;
  return size() - 1;
}

void BondStore::refresh_indices(const Particles& p) {
  ++version;
  size_t out = 0;
  for (size_t k = 0; k < size(); ++k) {
    int i = p.index_of(tag_a[k]), j = p.index_of(tag_b[k]);
    if (i < 0 || j < 0) {  // a particle was deleted: the bond goes with it
      if (broken[k]) { --nbroken; broken[k] == 1 ? --ntensile : --nshear; }
      --created;
      continue;
    }
    tag_a[out] = tag_a[k]; tag_b[out] = tag_b[k]; ia[out] = i; ib[out] = j; broken[out] = broken[k];
    for (int s = 0; s < nstate; ++s) state[out * nstate + s] = state[k * nstate + s];
    ++out;
  }
  tag_a.resize(out); tag_b.resize(out); ia.resize(out); ib.resize(out); broken.resize(out);
  state.resize(out * nstate);
}

void BondStore::sort_by_particles() {
  const size_t nb = size();
  if (nb < 2) return;
  std::vector<int> ord(nb);
  std::iota(ord.begin(), ord.end(), 0);
  auto key = [&](int k) {
    const int a = std::min(ia[k], ib[k]), b = std::max(ia[k], ib[k]);
    return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
  };
  std::stable_sort(ord.begin(), ord.end(), [&](int x, int y) { return key(x) < key(y); });
  bool identity = true;
  for (size_t k = 0; k < nb && identity; ++k) identity = ord[k] == static_cast<int>(k);
  if (identity) return;
  auto apply = [&](auto& v, size_t w) {
    auto old = v;
    for (size_t k = 0; k < nb; ++k)
      for (size_t c = 0; c < w; ++c) v[k * w + c] = old[static_cast<size_t>(ord[k]) * w + c];
  };
  apply(tag_a, 1); apply(tag_b, 1); apply(ia, 1); apply(ib, 1); apply(broken, 1);
  apply(state, static_cast<size_t>(nstate));
  ++version;
}

void BondStore::clear() { *this = BondStore{}; }

}  // namespace cleave
