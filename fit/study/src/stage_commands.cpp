#include "granular_study/stage_commands.hpp"

#include "granular_io/atomic_file.hpp"
#include "granular_io/plot.hpp"

#include <algorithm>
#include <filesystem>

namespace fs = std::filesystem;

namespace granular::study {

#ifndef GRANULAR_STUDY_DEM_LAYER
#define GRANULAR_STUDY_DEM_LAYER ""
#endif
#ifndef GRANULAR_STUDY_ORTHOFIT
#define GRANULAR_STUDY_ORTHOFIT ""
#endif

Tools Tools::find(const std::string& bin_dir, const std::string& self_path) {
  const auto pick = [&](const std::string& name, const std::string& built) {
    if (!bin_dir.empty()) {
      const std::string p = (fs::path(bin_dir) / name).string();
      if (!fs::exists(p)) throw std::runtime_error("bin dir '" + bin_dir + "' has no " + name);
      return p;
    }
    const std::string beside = (fs::path(self_path).parent_path() / name).string();
    if (fs::exists(beside)) return beside;
    if (!built.empty() && fs::exists(built)) return built;
    throw std::runtime_error("cannot find " + name + " beside " + self_path + " or in the build tree: use --bin-dir");
  };
  return {pick("dem-layer", GRANULAR_STUDY_DEM_LAYER), pick("orthofit", GRANULAR_STUDY_ORTHOFIT)};
}

namespace {

std::vector<std::string> launched(const StudyParameters& p, const std::string& program) {
  std::vector<std::string> argv = split_words(p.launcher, "execution/launcher");
  argv.push_back(program);
  return argv;
}

void append_from(std::vector<std::string>& argv, const std::vector<std::string>& args, std::size_t first) {
  argv.insert(argv.end(), args.begin() + long(first), args.end());
}

bool modes_of(const StudyParameters& p, const std::string& preparation) {
  return p.modes && std::find(p.modes_preparations.begin(), p.modes_preparations.end(), preparation) !=
                        p.modes_preparations.end();
}

// What the micro and modes stages of an ensemble still need from its
// packings: the files are large (snapshots are not shipped), and making them
// again prepares the packings again, so a done analysis asks for nothing.
struct AnalysisNeeds {
  bool micro = false;
  bool snapshots = false;
};

AnalysisNeeds needs_of(std::size_t ensemble, const StudyPlan& plan, const StudyParameters& p,
                       const StudyFolder& folder) {
  const auto pending = [&](StageKind kind) {
    return std::any_of(plan.stages.begin(), plan.stages.end(), [&](const Stage& a) {
      return a.kind == kind && !a.inputs.empty() && a.inputs[0] == ensemble && !folder.done(a);
    });
  };
  const Stage& e = plan.stages[ensemble];
  return {p.micro && pending(StageKind::micro), modes_of(p, e.preparation) && pending(StageKind::modes)};
}

// dem-layer ensemble for stage e, with the files its analyses read: a micro
// sample of every static packing (with the micro stage's options), the
// snapshots of the first realizations for the modes.
std::vector<std::string> ensemble_argv(const Stage& e, const StudyParameters& p, const Tools& tools,
                                       const std::string& dir, AnalysisNeeds needs) {
  std::vector<std::string> argv = launched(p, tools.dem_layer);
  append_from(argv, e.key_args, 1);
  append_from(argv, e.extent_args, 0);
  argv.insert(argv.end(), {"--threads", std::to_string(p.threads), "--out", dir});
  if (needs.micro) {
    argv.push_back("--save-micro");
    // One word with '=': the value starts with "--".
    if (!p.micro_options.empty()) argv.push_back("--micro-options=" + p.micro_options);
  }
  if (needs.snapshots)
    argv.insert(argv.end(), {"--save-snapshots", "--snapshot-count", std::to_string(p.modes_snapshots)});
  return argv;
}

}  // namespace

Invocation invocation_of(std::size_t i, const StudyPlan& plan, const StudyParameters& p, const Tools& tools,
                         const StudyFolder& folder) {
  const Stage& s = plan.stages[i];
  const std::string dir = folder.path(s);
  Invocation inv;
  const std::string threads = std::to_string(p.threads);
  // Inputs: the ensembles this stage reads must be done.
  std::vector<std::size_t> pending;
  for (std::size_t e : s.inputs)
    if (!folder.done(plan.stages[e])) pending.push_back(e);
  const auto waiting = [&](const std::string& placeholder) {
    inv.state = Invocation::State::waiting;
    inv.note = "needs " + std::to_string(pending.size()) + " unfinished ensemble(s)" +
               (p.ensembles ? "" : " (ensembles are disabled: their folders must be complete)");
    return placeholder;
  };

  switch (s.kind) {
    case StageKind::critical:
      inv.argv = launched(p, tools.dem_layer);
      append_from(inv.argv, s.key_args, 1);
      for (const char* a : {"--threads", threads.c_str(), "--out"}) inv.argv.push_back(a);
      inv.argv.push_back(dir + "/scan.csv");
      break;
    case StageKind::ensemble:
      inv.argv = ensemble_argv(s, p, tools, dir, needs_of(i, plan, p, folder));
      if (!p.ensembles) {
        inv.state = Invocation::State::waiting;
        inv.note = "ensembles are disabled in the parameters";
      }
      break;
    case StageKind::micro:
    case StageKind::modes: {
      const Stage& e = plan.stages[s.inputs.at(0)];
      inv.argv = {tools.dem_layer, s.key_args[1]};
      if (!pending.empty()) {
        inv.argv.push_back(waiting("<static packings of " + e.folder + ">"));
      } else {
        const std::vector<std::string> files = folder.analysis_inputs(s, e, p.modes_snapshots);
        inv.missing_inputs = StudyFolder::missing_inputs(files);
        if (inv.missing_inputs > 0) {
          inv.before = ensemble_argv(e, p, tools, folder.path(e), needs_of(s.inputs.at(0), plan, p, folder));
          inv.note = "first prepares " + std::to_string(inv.missing_inputs) + " packing(s) of " + e.folder +
                     " again for their " + (s.kind == StageKind::micro ? "micro samples" : "snapshots");
        }
        if (files.empty()) {
          inv.state = Invocation::State::nothing_to_do;
          inv.note = "every layer of " + e.folder + " flowed";
        }
        inv.argv.insert(inv.argv.end(), files.begin(), files.end());
      }
      inv.argv.insert(inv.argv.end(), {"--out", dir});
      append_from(inv.argv, s.key_args, 2);
      if (s.kind == StageKind::modes) inv.env = {{"OPENBLAS_NUM_THREADS", threads}};
      break;
    }
    case StageKind::fit: {
      inv.argv = {tools.orthofit, "--scan", dir + "/input"};
      append_from(inv.argv, s.key_args, 2);
      inv.argv.insert(inv.argv.end(), {"--table", dir + "/scan.csv", "--json", dir + "/scan.json", "--plot",
                                       dir + "/moduli.png", "--profiles-out", dir + "/fitted", "--quiet"});
      if (!pending.empty()) {
        waiting("");
      } else {
        int with_profiles = 0;
        for (std::size_t e : s.inputs) with_profiles += folder.has_profiles(plan.stages[e]);
        if (with_profiles == 0) {
          inv.state = Invocation::State::nothing_to_do;
          inv.note = "no ensemble of " + s.preparation + " has a static layer";
        } else {
          inv.note = "fits " + std::to_string(with_profiles) + " of " + std::to_string(s.inputs.size()) +
                     " angles (the others have no static layer)";
        }
      }
      break;
    }
    case StageKind::jackknife: {
      const Stage& fit = plan.stages[s.inputs.at(0)];
      inv.argv = {python_interpreter(), plot_script_path("fit/study/scripts/jackknife_fits.py"), folder.path(fit),
                  "--out", dir, "--dem-layer", tools.dem_layer, "--orthofit", tools.orthofit};
      append_from(inv.argv, s.key_args, 1);  // --groups
      if (!pending.empty()) {
        inv.state = Invocation::State::waiting;
        inv.note = "needs the fit " + fit.folder;
      } else if (file_exists(folder.path(fit) + "/" + StudyFolder::no_input_file)) {
        inv.state = Invocation::State::nothing_to_do;
        inv.note = "the fit " + fit.folder + " had no static layer";
      }
      break;
    }
  }
  return inv;
}

}  // namespace granular::study
