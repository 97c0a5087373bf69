// The dem-layer subcommands, one source file each in dem/app/src/; argv[0] is
// the subcommand name.  Each returns the process exit code: 0, or after one
// line "dem-layer NAME: error: ..." on stderr, 2 for a usage error and 1 for
// anything else.
//   prepare   a static layer (GG or RL) -> snapshot
//   respond   overload response of a snapshot -> profile CSVs
//   ensemble  many layers, averaged responses (threads, MPI, resumable)
//   critical  alpha_c scan: fraction of static layers per alpha
//   vtu       snapshot -> VTU for ParaView
//   micro     microstructure statistics of snapshots (CSV + PNG)
//   modes     vibration modes of snapshots, D, Q, response decomposition
//   fields    coarse-grained displacement and stress fields inside the layer, lowest modes
//   decompose normal and tangential parts of an ensemble's responses -> two profile CSVs
//   jackknife the ensemble's profiles without each packing in turn -> one profile set each
#pragma once

namespace granular::dem {

int run_prepare_command(int argc, const char* const* argv);
int run_respond_command(int argc, const char* const* argv);
int run_ensemble_command(int argc, const char* const* argv);
int run_critical_command(int argc, const char* const* argv);
int run_vtu_command(int argc, const char* const* argv);
int run_micro_command(int argc, const char* const* argv);
int run_modes_command(int argc, const char* const* argv);
int run_fields_command(int argc, const char* const* argv);
int run_decompose_command(int argc, const char* const* argv);
int run_jackknife_command(int argc, const char* const* argv);

}  // namespace granular::dem
