// granular-study: the whole study in one command.  Reads a deal.II .prm file
// and runs the stages (critical scan, DEM ensembles, fits, micro, modes) as
// subprocesses of dem-layer and orthofit, resuming where it stopped; then
// writes the report.
#include "granular_study/study_report.hpp"
#include "granular_study/study_runner.hpp"
#include "granular_study/subprocess.hpp"

#include "granular_io/atomic_file.hpp"
#include "granular_io/command_line.hpp"

#include <filesystem>
#include <iostream>
#include <map>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace granular;
using namespace granular::study;

namespace {

#ifndef GRANULAR_STUDY_PRESET_DIR
#error "GRANULAR_STUDY_PRESET_DIR must be defined by the build"
#endif

std::string self_path() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : p.string();
}

std::string preset_path(const std::string& name) {
  const std::string path = std::string(GRANULAR_STUDY_PRESET_DIR) + "/" + name + ".prm";
  if (!fs::exists(path)) throw UsageError("--preset '" + name + "' is not one of the shipped presets (quick, paper)");
  return path;
}

// The parameter file of run and report; --set, --out and --bin-dir override it.
StudyParameters load(const std::string& prm, const std::string& out, const std::string& bin_dir,
                     const std::string& overrides = "") {
  StudyParameters p = read_parameters(prm, overrides);
  if (!out.empty()) p.output_folder = out;
  if (!bin_dir.empty()) p.bin_dir = bin_dir;
  return p;
}

int cmd_run(int argc, const char* const* argv) {
  CommandLine cl("granular-study run",
                 "Runs the study of a parameter file: every stage not yet done (critical scan, DEM ensembles,\n"
                 "fits, micro, modes), then the report.  Rerun the same command to resume after an interruption.");
  std::vector<std::string> prm;
  std::string preset, out, bin_dir, overrides;
  bool dry_run = false, quiet = false;
  cl.positional("PRM", "parameter file (granular-study print-parameters writes a documented default)", prm, 0);
  cl.option("preset", "a shipped parameter file instead of PRM: quick or paper", preset);
  cl.option("set", "entries to change, 'subsection/entry = value' separated by ';', e.g.\n"
            "\"ensembles/realizations = 12; critical angle/enabled = false\" (the run's study.prm records them)",
            overrides);
  cl.option("out", "output folder (overrides 'output folder' of the file)", out);
  cl.option("bin-dir", "folder of dem-layer and orthofit (default: beside granular-study)", bin_dir);
  cl.flag("dry-run", "print the plan (stages, commands, folders, what is done) and its estimated time; run nothing",
          dry_run);
  cl.flag("quiet", "no progress lines on stderr (stage lines and the summary still go to stdout)", quiet);
  if (!cl.parse(argc, argv)) return 0;
  if (prm.size() + !preset.empty() != 1) throw UsageError("give one parameter file or --preset NAME");
  RunRequest r;
  r.parameters = load(preset.empty() ? prm[0] : preset_path(preset), out, bin_dir, overrides);
  r.tools = Tools::find(r.parameters.bin_dir, self_path());
  r.dry_run = dry_run;
  r.quiet = quiet;
  r.command = cl.invocation();
  return run_study(r, std::cout);
}

int cmd_report(int argc, const char* const* argv) {
  CommandLine cl("granular-study report", "Writes OUTDIR/report.md and its figures from the stages done in OUTDIR.");
  std::vector<std::string> dirs;
  cl.positional("OUTDIR", "output folder of a study (holds the study.prm of its last run)", dirs);
  if (!cl.parse(argc, argv)) return 0;
  if (dirs.size() != 1) throw UsageError("report takes one output folder");
  const std::string prm = dirs[0] + "/study.prm";
  if (!fs::exists(prm)) throw std::runtime_error(prm + ": not found (is '" + dirs[0] + "' the folder of a study run?)");
  const StudyParameters p = load(prm, dirs[0], "");
  std::cout << "wrote " << write_report(p, plan_study(p), StudyFolder(p.output_folder), cl.invocation()) << "\n";
  return 0;
}

int cmd_print_parameters(int argc, const char* const* argv) {
  CommandLine cl("granular-study print-parameters", "Writes the documented default parameter file.");
  std::string out;
  cl.option("out", "file to write (default: standard output)", out);
  if (!cl.parse(argc, argv)) return 0;
  if (out.empty()) {
    write_parameters(std::cout, StudyParameters());
  } else {
    write_file_atomically(out, [](std::ostream& o) { write_parameters(o, StudyParameters()); });
    std::cout << "wrote " << out << "\n";
  }
  return 0;
}

const char* const usage_text =
    "usage: granular-study COMMAND [options]   (granular-study COMMAND --help for each)\n\n"
    "The whole study of an inclined frictional layer approaching alpha_c, in one command.\n\n"
    "commands:\n"
    "  run STUDY.prm [--dry-run]   run (or plan) every stage not yet done, then the report\n"
    "  run --preset quick|paper    the same with a shipped parameter file\n"
    "  report OUTDIR               the report of the stages done in OUTDIR\n"
    "  print-parameters            the documented default parameter file\n";

}  // namespace

int main(int argc, char** argv) {
  return run_main("granular-study", [&]() -> int {
    const std::map<std::string, int (*)(int, const char* const*)> commands{
        {"run", cmd_run}, {"report", cmd_report}, {"print-parameters", cmd_print_parameters}};
    if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
      std::cout << usage_text;
      return argc < 2 ? 2 : 0;
    }
    const auto it = commands.find(argv[1]);
    if (it == commands.end()) throw UsageError("unknown command '" + std::string(argv[1]) + "' (see --help)");
    try {
      return it->second(argc - 1, argv + 1);
    } catch (const Interrupted& e) {
      std::cerr << "granular-study: " << e.what() << ": finished results are kept; rerun the same command to resume\n";
      return 130;
    }
  });
}
