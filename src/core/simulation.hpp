// The whole engine state, passed explicitly (no globals). It is the InputHost of the deck reader:
// every non-language command arrives in execute() and is looked up in the command registry.
#pragma once
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "core/fix.hpp"
#include "core/formulas.hpp"
#include "domain/domain.hpp"
#include "domain/region.hpp"
#include "input/host.hpp"
#include "model/bonds.hpp"
#include "model/contact.hpp"
#include "neighbor/neighbor.hpp"
#include "output/dump.hpp"
#include "particles/particles.hpp"

namespace cleave {

class Input;
class Thermo;

// Energy bookkeeping (PFC energy tracking). Accumulated terms grow every step; stored terms are
// recomputed at tally steps (thermo output), when `tally` is set before the force computation.
struct Energy {
  bool tally = true;
  double boundary = 0;       // work done on the particles by walls and prescribed motion
  double slip = 0;           // frictional slip dissipation (contacts and walls)
  double damping = 0;        // local and viscous damping dissipation
  double broken = 0;         // strain energy released by broken bonds
  double contact_strain = 0; // stored in contact springs (tally steps)
  double bond_strain = 0;    // stored in bonds (tally steps)
  double wall_strain = 0;    // stored in wall-particle springs (tally steps)
};

class Groups {
 public:
  Groups() { names_.push_back("all"); }
  int find(const std::string& name) const;             // -1 if unknown
  uint32_t bit(const std::string& name) const;         // throws InputError if unknown
  int add(const std::string& name);                    // existing or new index (max 32 groups)
  const std::vector<std::string>& names() const { return names_; }
 private:
  std::vector<std::string> names_;
};

// What read_restart keeps for the styles the deck declares again after it (as in LAMMPS, a restart
// file holds no styles): a fix declared with a saved ID gets its Fix::pack_restart buffer, the bond
// style takes over the saved bonds, the contact style the restored neighbour list and its history.
struct RestartPending {
  struct FixState {
    std::string style;          // the fix style that wrote the buffer
    std::vector<double> buf;    // Fix::pack_restart
  };
  std::map<std::string, FixState> fixes;        // by fix ID
  bool bonds = false;                           // bonds were read: bond_style may be declared although bonds exist
  std::vector<std::string> bond_state_names;    // BondStyle::state_names of the style that wrote them ({} unknown)
  int contact_hsize = -1;                       // >= 0: list and history restored for this many history doubles
  double contact_gap = 0;                       //   and this interaction gap
};

class Simulation : public InputHost {
 public:
  Simulation();
  ~Simulation() override;

  // InputHost
  void execute(const Command& cmd) override;
  std::optional<double> thermo_keyword(std::string_view name) override;
  std::optional<double> fix_value(std::string_view id, int index) override;
  std::optional<double> compute_value(std::string_view id, int index) override;
  std::optional<double> group_function(std::string_view fn, std::string_view group, std::string_view arg) override;
  void clear() override;
  void message(const std::string& text, bool to_log = true) override;
  void open_log(const std::string& path, bool append) override;
  void log_message(const std::string& text) override { log_only(text); }
  void set_formulas(Formulas* f) override { formulas_ = f; }

  // The deck's variables, for styles that evaluate them (thermo v_ columns, fix halt, fix peak, a
  // wall velocity); nullptr without a deck reader.
  Formulas* formulas() const { return formulas_; }

  // Output streams: screen (stdout unless -screen none) and log.cleave.
  void set_screen(bool on) { screen_ = on; }
  bool screen() const { return screen_; }
  std::FILE* log() const { return log_; }
  void log_only(const std::string& text);   // log file only
  void screen_only(const std::string& text);

  // The run loop.
  void run(int64_t nsteps, bool pre = true);
  void compute_forces();
  void setup_run();
  void request_halt(const std::string& why) { halt_ = true; halt_reason_ = why; }
  bool skip_runs = false;    // set by `fix halt ... error soft`: later run commands are skipped (LAMMPS)
  bool interrupted() const;

  // Bond failure: marks bond k broken in the given mode, records the crack, releases energy.
  void break_bond(size_t k, CrackMode mode, double released_energy, double bond_radius);
  // Critical time step estimate (s) from masses and stiffnesses (timestep auto).
  double critical_timestep() const;
  double kinetic_energy() const;
  double rotational_energy() const;
  // After particles are added, removed or reordered: bonds, neighbours and fixes follow.
  void particles_changed();
  Fix* find_fix(std::string_view id) const;
  Region& region(const Command& cmd, size_t arg_index) const;  // by ID at cmd.args[i]; errors if unknown
  uint32_t group_bit(const Command& cmd, size_t arg_index) const;

  Domain domain;
  Particles particles;
  Groups groups;
  std::map<std::string, std::unique_ptr<Region>, std::less<>> regions;
  std::unique_ptr<ContactStyle> contact;
  std::unique_ptr<BondStyle> bond_style;
  BondStore bonds;
  std::vector<Crack> cracks;
  NeighborList neighbor;
  std::vector<std::unique_ptr<Fix>> fixes;
  std::vector<std::unique_ptr<Compute>> computes;
  std::vector<std::unique_ptr<Dump>> dumps;
  std::unique_ptr<Thermo> thermo;
  Energy energy;
  Input* input = nullptr;    // the deck reader (set by main), for the commands that run deck text
  std::string units = "si";

  int64_t step = 0;
  double time = 0;
  double dt = 0;             // 0 until `timestep`
  double dt_safety = -1;     // >0: `timestep auto SAFETY`, recomputed at each run
  int64_t run_start = 0, run_stop = 0, run_steps = 0;
  double cpu_start = 0;      // wall clock at run start
  // Wall-clock seconds per section of the last run, printed like LAMMPS's timing breakdown.
  struct Timers { double pair = 0, bond = 0, neigh = 0, modify = 0, output = 0; } timers;
  int64_t restart_every = 0;
  std::string restart_file;
  RestartPending restart_pending;   // set by read_restart, taken by cmd_fix / cmd_bond_style / cmd_contact_style
  bool progress = true;      // progress line on screen for long runs
  bool check_numerics = true;
  bool setup_valid = false;  // a run has set up with the current styles (else `run N pre no` sets up anyway)
  double energy_check_tol = -1;  // >0: warn when the energy balance drifts by more than this fraction
  int nthreads = 1;
  int chunks = 0;            // ownership chunks of the force loops (0: from the particle count; core/chunks.hpp)

 private:
  void reset_state();
  void check_particles();   // NaN/Inf, runaway, lost particles: RuntimeError naming the step and particle
  void end_of_step_output(bool last);
  bool screen_ = true;
  std::FILE* log_ = nullptr;
  Formulas* formulas_ = nullptr;
  bool halt_ = false;
  std::string halt_reason_;
};

// Engine commands (everything that is not deck language) register here, like styles:
//   CLEAVE_COMMAND("create_box", cmd_create_box, "create_box N REGION-ID");
using CommandFn = void (*)(Simulation&, const Command&);
struct CommandEntry {
  CommandFn fn;
  std::string doc;
};
std::map<std::string, CommandEntry>& command_registry();
bool register_command(const std::string& name, CommandFn fn, const char* doc);
#define CLEAVE_COMMAND(NAME, FN, DOC) \
  namespace { [[maybe_unused]] const bool cleave_cmd_##FN = ::cleave::register_command(NAME, &FN, DOC); }

}  // namespace cleave
