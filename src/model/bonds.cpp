#include "model/bonds.hpp"

#include "particles/particles.hpp"

namespace cleave {

size_t BondStore::add(int64_t a, int64_t b, int i, int j) {
  tag_a.push_back(a); tag_b.push_back(b); ia.push_back(i); ib.push_back(j); broken.push_back(0);
  state.resize(state.size() + nstate, 0.0);
  ++created;
  return size() - 1;
}

void BondStore::refresh_indices(const Particles& p) {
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

void BondStore::clear() { *this = BondStore{}; }

}  // namespace cleave
