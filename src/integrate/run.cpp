// The time loop: velocity Verlet with LAMMPS's fix hooks, neighbour rebuilds on displacement,
// thermo, dumps and restarts at their intervals, and checks that stop a run that has gone wrong.
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <fmt/format.h>

#include "core/simulation.hpp"
#include "output/thermo.hpp"

namespace cleave {

namespace {
volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int s) { g_signal = s; }
double now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}
std::string hms(double s) {
  long t = static_cast<long>(s + 0.5);
  return fmt::format("{:02}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60);
}
}  // namespace

bool Simulation::interrupted() const { return g_signal != 0; }

// Each part is charged to `timers` (LAMMPS's Pair / Bond / Modify sections).
void Simulation::compute_forces() {
  double t0 = now();
  particles.zero_forces();
  if (energy.tally) { energy.contact_strain = 0; energy.bond_strain = 0; energy.wall_strain = 0; }
  if (contact) contact->compute(*this);
  double t1 = now();
  if (bond_style) bond_style->compute(*this);
  double t2 = now();
  for (auto& f : fixes) f->post_force(*this);
  timers.pair += t1 - t0;
  timers.bond += t2 - t1;
  timers.modify += now() - t2;
}

void Simulation::setup_run() {
  if (!domain.exists) throw InputError("run: create_box (or read_data / read_restart) must come first");
  if (particles.size() == 0) throw InputError("run: there are no particles");
  neighbor.hsize = contact ? contact->history_size() : 0;
  // Keep the list (and its contact history) when the particles did not change between runs.
  if (neighbor.first.size() != particles.size() + 1) neighbor.invalidate();
  if (neighbor.needs_build(*this)) neighbor.build(*this);
  if (dt_safety > 0) {
    double dc = critical_timestep();
    if (!(dc > 0)) throw InputError("timestep auto: cannot estimate a critical time step (no contact or bond style?)");
    dt = dt_safety * dc;
    message(fmt::format("timestep auto: critical {:.6g} s, using {:.6g} s", dc, dt));
  }
  if (!(dt > 0)) throw InputError("run: no timestep set (use `timestep DT` or `timestep auto SAFETY`)");
  for (auto& f : fixes) f->init(*this);
  energy.tally = true;
  compute_forces();
  for (auto& f : fixes) f->setup(*this);
}

void Simulation::check_particles() {
  const auto& p = particles;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(p.z[i]) || !std::isfinite(p.vx[i]) ||
        !std::isfinite(p.vy[i]) || !std::isfinite(p.vz[i])) {
      double dc = critical_timestep();
      throw RuntimeError(fmt::format(
          "step {}: particle {} has a non-finite position or velocity (NaN/Inf). Likely cause: the timestep "
          "{:.4g} s is above the critical one; `timestep auto 0.8` would use {:.4g} s",
          step, p.tag[i], dt, 0.8 * dc));
    }
    if (!domain.inside(p.x[i], p.y[i], p.z[i]))
      throw RuntimeError(fmt::format(
          "step {}: particle {} left the box at ({:.6g}, {:.6g}, {:.6g}) (the boundary is not periodic there); "
          "likely cause: a wall or fix moved it out, or the timestep is too large",
          step, p.tag[i], p.x[i], p.y[i], p.z[i]));
  }
}

void Simulation::end_of_step_output(bool last) {
  bool trow = last || (thermo->every > 0 && step % thermo->every == 0);
  if (trow) {
    thermo->row(*this);
    if (energy_check_tol > 0) {
      double wb = std::abs(energy.boundary);
      double bal = *thermo->keyword(*this, "ebalance");
      if (wb > 0 && std::abs(bal) > energy_check_tol * wb)
        message(fmt::format("WARNING: step {}: energy balance drifts by {:.3g} J ({:.2f} % of the boundary work)",
                            step, bal, 100 * std::abs(bal) / wb));
    }
  }
  for (auto& d : dumps)
    if (step % d->every == 0 && d->last_step != step) d->write(*this);
  if (restart_every > 0 && step % restart_every == 0 && !restart_file.empty()) {
    auto it = command_registry().find("write_restart");
    if (it != command_registry().end()) {
      std::string name = restart_file;
      auto star = name.find('*');
      if (star != std::string::npos) name.replace(star, 1, std::to_string(step));
      Command c{"write_restart", {Token{name}}, SourceLoc{"<restart>", 0, ""}};
      it->second.fn(*this, c);
    }
  }
}

void Simulation::run(int64_t nsteps, bool pre) {
  if (nsteps < 0) throw InputError("run: number of steps must not be negative");
  if (skip_runs) {
    message(fmt::format("run {} skipped: an earlier run was stopped by fix halt with `error soft`", nsteps));
    return;
  }
  auto old_int = std::signal(SIGINT, on_signal);
  auto old_term = std::signal(SIGTERM, on_signal);
  g_signal = 0;
  halt_ = false;
  run_start = step;
  run_stop = step + nsteps;
  run_steps = nsteps;
#ifdef _OPENMP
  // Threads only where asked for (`processors N`, -threads N): oversubscribed OpenMP barriers are
  // far slower than one thread. Results are the same bits for any thread count.
  omp_set_num_threads(nthreads);
#endif
  if (pre || !setup_valid) setup_run();
  setup_valid = true;
  thermo->header(*this);
  thermo->row(*this);
  for (auto& d : dumps)
    if (step % d->every == 0 && d->last_step != step) d->write(*this);
  cpu_start = now();
  double last_progress = cpu_start;
  bool tty = isatty(fileno(stdout));
  int64_t done = 0;
  timers = Timers{};
  for (int64_t s = 0; s < nsteps; ++s) {
    int64_t next = step + 1;
    energy.tally = next == run_stop || (thermo->every > 0 && next % thermo->every == 0) || energy_check_tol > 0;
    double t0 = now();
    for (auto& f : fixes) f->initial_integrate(*this);
    step = next;
    time += dt;
    double t1 = now();
    if (neighbor.needs_build(*this)) neighbor.build(*this);
    double t2 = now();
    compute_forces();
    double t3 = now();
    for (auto& f : fixes) f->final_integrate(*this);
    for (auto& f : fixes) f->end_of_step(*this);
    ++done;
    if (check_numerics && (step % 50 == 0 || step == run_stop)) check_particles();
    bool stop = halt_ || g_signal != 0;
    double t4 = now();
    end_of_step_output(step == run_stop || stop);
    timers.modify += (t1 - t0) + (t4 - t3);
    timers.neigh += t2 - t1;
    timers.output += now() - t4;
    if (stop) break;
    if (progress && screen_ && (step & 63) == 0) {
      double t = now();
      if (t - last_progress >= 1.0) {
        last_progress = t;
        double rate = done / (t - cpu_start);
        std::string line = fmt::format("  {:5.1f}% step {} of {}, {:.4g} steps/s, {} left", 100.0 * done / nsteps,
                                       step, run_stop, rate, hms((nsteps - done) / rate));
        std::fprintf(stdout, tty ? "\r%s\x1b[K" : "%s\n", line.c_str());
        std::fflush(stdout);
      }
    }
  }
  if (progress && screen_ && tty && now() - cpu_start >= 1.0) std::fprintf(stdout, "\r\x1b[K");
  double elapsed = now() - cpu_start;
  thermo->footer(*this, elapsed, done);
  int sig = g_signal;
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  if (halt_ && !sig) message(fmt::format("run stopped at step {}: {}", step, halt_reason_));
  if (sig) {
    auto it = command_registry().find("write_restart");
    std::string name = restart_file.empty() ? "interrupt.restart" : restart_file;
    auto star = name.find('*');
    if (star != std::string::npos) name.replace(star, 1, std::to_string(step));
    if (it != command_registry().end()) {
      Command c{"write_restart", {Token{name}}, SourceLoc{"<signal>", 0, ""}};
      it->second.fn(*this, c);
    }
    for (auto& d : dumps) d->close();
    throw RuntimeError(fmt::format("interrupted by signal {} at step {}; restart written to '{}'", sig, step, name));
  }
}

}  // namespace cleave
