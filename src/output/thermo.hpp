// Thermodynamic output in LAMMPS's log layout, so that LAMMPS's log readers parse log.cleave:
// a "Per MPI rank memory allocation" line, a header starting with "Step", numeric rows, and
// "Loop time of ..." closing each run.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cleave {

class Simulation;

class Thermo {
 public:
  Thermo();
  int64_t every = 0;                        // 0: first and last step of each run only
  std::vector<std::string> columns;         // keywords, v_name, f_ID[i], c_ID[i]
  std::string norm_format = "%.8g";         // thermo_modify format float
  bool lost_ignore = false;

  void set_style(const std::vector<std::string>& cols) { columns = cols; }
  void header(Simulation& sim);
  void row(Simulation& sim);
  void footer(Simulation& sim, double seconds, int64_t nsteps);
  // Value of a thermo keyword (nullopt when the name is not a keyword).
  std::optional<double> keyword(Simulation& sim, std::string_view name);
  static const std::vector<std::string>& keyword_names();
  double value(Simulation& sim, const std::string& col);  // any column, throws InputError
  int64_t last_row_step = -1;
};

}  // namespace cleave
