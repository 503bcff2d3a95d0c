// Restart files: the whole engine state in one binary file, so that a run continued from it is bit
// for bit the run that was never interrupted (docs/write_restart.md, docs/read_restart.md).
//
// Layout (native byte order, checked on reading):
//   16-byte magic "CLEAVE RESTART\n\0", uint32 format version, uint32 byte-order mark 0x01020304,
//   then sections: 4-character tag, uint64 payload length, payload; the last section "END " holds
//   the FNV-1a 64 checksum of every byte before it. Sections: META (cleave version, units, step,
//   time, dt, dt_safety), DOMN (box), PART (every particle array in index order and the per-atom
//   extras by name, next tag), GRPS (group names), BOND (store, states, counts, state names of the
//   style), CRAK (cracks), NEIG (the neighbour list as built, keyed by tag pairs, with its contact
//   history), ENER (energy accumulators), FIXS (each fix's pack_restart buffer by fix ID and style).
//
// Styles and fixes are not in the file (as in LAMMPS): the deck declares contact_style, bond_style
// and its fixes again after read_restart, and they pick up the saved state (Simulation::restart_pending).
#pragma once
#include <cstdint>
#include <string>

namespace cleave {

class Simulation;

constexpr uint32_t kRestartVersion = 2;  // 2: 2D contact history keeps the signed shear size in slot 2

// Writes PATH.tmp then renames it to PATH, so a crash never leaves a half-written restart file.
// Throws RuntimeError naming the file.
void write_restart_file(const Simulation& sim, const std::string& path);

// Reads PATH into a simulation that has no box yet. Throws InputError naming the file for a file
// that is missing, truncated, corrupt, of another version or byte order.
void read_restart_file(Simulation& sim, const std::string& path);

// `read_restart file.*`: the existing file matching the pattern with the largest step (LAMMPS).
std::string latest_restart_file(const std::string& pattern);

}  // namespace cleave
