// Do the two vCPUs behave as two cores? A division-throughput loop (compute-bound: 2 threads should
// take the same time for twice the work) and a sum over a 16 MB array split between the threads
// (memory-bound: the speed-up shows the shared bandwidth). Not part of the build:
//   g++ -O2 -fopenmp bench/two_cores.cpp -o /tmp/two_cores
//   for t in 1 2 1 2; do OMP_NUM_THREADS=$t /tmp/two_cores; done
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <vector>

static double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int main() {
  // Each thread: eight independent division chains (the divider's throughput, not its latency).
  auto t0 = std::chrono::steady_clock::now();
  double tot = 0;
#pragma omp parallel reduction(+ : tot)
  {
    double a[8];
    for (int k = 0; k < 8; ++k) a[k] = 1.0 + k + omp_get_thread_num();
    for (long i = 0; i < 50000000; ++i)
#pragma GCC unroll 8
      for (int k = 0; k < 8; ++k) a[k] = 1.0 / a[k] + 1.0;
    for (int k = 0; k < 8; ++k) tot += a[k];
  }
  std::printf("divisions, %d threads, each the full work: %.3f s (%g)\n", omp_get_max_threads(), seconds_since(t0), tot);

  // The same 100 passes over 16 MB, split between the threads.
  std::vector<double> v(2000000, 1.0);
  t0 = std::chrono::steady_clock::now();
  double sum = 0;
#pragma omp parallel reduction(+ : sum)
  {
    const int nt = omp_get_num_threads(), me = omp_get_thread_num();
    const size_t lo = v.size() * me / nt, hi = v.size() * (me + 1) / nt;
    for (int r = 0; r < 100; ++r)
      for (size_t i = lo; i < hi; ++i) sum += v[i];
  }
  std::printf("streaming, %d threads, the work split: %.3f s (%g)\n", omp_get_max_threads(), seconds_since(t0), sum);
}
