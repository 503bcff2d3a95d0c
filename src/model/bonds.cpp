#include "model/bonds.hpp"

#include <algorithm>
#include <numeric>

#include "particles/particles.hpp"

namespace cleave {

uint64_t BondStore::order_key(size_t k) const {
  const int a = std::min(ia[k], ib[k]), b = std::max(ia[k], ib[k]);
  return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
}

void BondStore::prepare_buffers(int dim, const par::Chunks& ch, bool force_buffer) {
  const size_t n = ch.n;
  // Sized, not cleared: the style writes every bond's slots (zeros for broken bonds) each step.
  if (!force_buffer) std::vector<double>().swap(fbuf);
  else if (fbuf.size() != size() * fstride(dim)) fbuf.assign(size() * fstride(dim), 0.0);
  if (fail.size() != size()) fail.assign(size(), 0);
  if (cross_version_ == version && cross_n_ == n && cross_dim_ == dim && chunks_.K == ch.K) return;
  // Chunk ranges need the bonds in the order of their lower particle index. Any other order is
  // made the canonical one (sort_by_particles: lower index, then higher), so that the order of the
  // force terms follows from the particle order alone, also after read_restart.
  for (size_t k = 1; k < size(); ++k)
    if (order_key(k) < order_key(k - 1)) { sort_by_particles(); break; }
  chunks_ = ch;
  cbounds_.assign(static_cast<size_t>(ch.K) + 1, size());
  size_t k = 0;
  for (int c = 0; c < ch.K; ++c) {
    while (k < size() && static_cast<size_t>(std::min(ia[k], ib[k])) < ch.lo(c)) ++k;
    cbounds_[static_cast<size_t>(c)] = k;
  }
  cross_.build(size(), n, dim, [&](size_t b) {
    const int lo = std::min(ia[b], ib[b]), hi = std::max(ia[b], ib[b]);
    return ch.of(static_cast<size_t>(lo)) == ch.of(static_cast<size_t>(hi)) ? -1 : hi;
  });
  cross_version_ = version;
  cross_n_ = n;
  cross_dim_ = dim;
}

void BondStore::scatter_forces(Particles& p, int dim, size_t lo, size_t hi) {
  const double* fb = fbuf.data();
  const int *A = ia.data(), *Bv = ib.data();
  const int* xslot = cross_.slot.data();
  double* xb = cross_.buf.data();
  double *FX = p.fx.data(), *FY = p.fy.data(), *FZ = p.fz.data();
  double *TX = p.tx.data(), *TY = p.ty.data(), *TZ = p.tz.data();
  const par::Forces3 F3{FX, FY, FZ, TX, TY, TZ, xb};
  // The particle of the other chunk (the higher index) gets its terms in its cross slot.
  if (dim == 2) {
    for (size_t k = lo; k < hi; ++k) {
      const double* f = fb + k * 4;
      scatter_2d(FX, FY, TZ, xb, A[k], Bv[k], xslot[k], f[0], f[1], f[2], f[3]);
    }
  } else {
    for (size_t k = lo; k < hi; ++k) {
      const double* f = fb + k * 9;
      const int a = A[k], b = Bv[k], xs = xslot[k];
      const bool a_cross = xs >= 0 && a > b;
      par::deliver_3d(F3, a, a_cross ? xs : -1, -f[0], -f[1], -f[2], f[3], f[4], f[5]);
      par::deliver_3d(F3, b, a_cross ? -1 : xs, f[0], f[1], f[2], f[6], f[7], f[8]);
    }
  }
}

void BondStore::add_cross(Particles& p, int dim, int chunk) const {
  cross_.add(p, dim, chunks_.lo(chunk), chunks_.lo(chunk + 1), nullptr);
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
  std::stable_sort(ord.begin(), ord.end(), [&](int x, int y) {
    return order_key(static_cast<size_t>(x)) < order_key(static_cast<size_t>(y));
  });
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
