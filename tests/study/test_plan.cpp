// Stage keys and folders: what changes a result changes the folder, what
// does not (threads, launcher, paths, spelling) leaves it.
#include "granular_study/cost_model.hpp"
#include "granular_study/study_plan.hpp"

#include <gtest/gtest.h>

#include <map>

using namespace granular::study;

namespace {

StudyParameters small() {
  StudyParameters p;
  p.preparations = {"GG", "RL"};
  p.grains = 200;
  p.alpha = {{"GG", {0, 10}}, {"RL", {5}}};
  p.theta = {-60, 60};
  p.realizations = 3;
  p.fit_models = {"spectral", "spectral+fem"};
  return p;
}

std::vector<std::string> folders(const StudyParameters& p) {
  std::vector<std::string> v;
  for (const auto& s : plan_study(p).stages) v.push_back(s.folder);
  return v;
}

std::map<std::string, std::string> folder_by_label(const StudyParameters& p) {
  std::map<std::string, std::string> m;
  for (const auto& s : plan_study(p).stages)
    m[std::string(kind_name(s.kind)) + " " + s.preparation + " " + s.model + " " + std::to_string(s.alpha_deg)] = s.folder;
  return m;
}

}  // namespace

TEST(StudyPlan, ShortHashIsFnv1a64) {
  // Published FNV-1a 64 test vectors: "" -> cbf29ce484222325, "a" -> af63dc4c8601ec8c.
  EXPECT_EQ(short_hash(""), "cbf29ce484");
  EXPECT_EQ(short_hash("a"), "af63dc4c86");
}

TEST(StudyPlan, StagesInRunOrder) {
  const StudyPlan plan = plan_study(small());
  std::map<StageKind, int> count;
  for (const auto& s : plan.stages) ++count[s.kind];
  EXPECT_EQ(count[StageKind::critical], 2);
  EXPECT_EQ(count[StageKind::ensemble], 3);
  EXPECT_EQ(count[StageKind::fit], 4);    // 2 preparations x 2 models
  EXPECT_EQ(count[StageKind::micro], 3);
  EXPECT_EQ(count[StageKind::modes], 2);  // GG only (the paper's choice)
  for (std::size_t i = 0; i < plan.stages.size(); ++i)
    for (std::size_t e : plan.stages[i].inputs) {
      EXPECT_LT(e, i);
      EXPECT_EQ(plan.stages[e].kind, StageKind::ensemble);
    }
  const std::size_t e = plan.ensemble_of("GG", 10);
  ASSERT_NE(e, std::size_t(-1));
  EXPECT_EQ(plan.stages[e].folder.rfind("ensembles/GG_alpha10-", 0), 0u) << plan.stages[e].folder;
}

TEST(StudyPlan, ExecutionParametersAndSpellingDoNotChangeAnyFolder) {
  const auto base = folders(small());
  StudyParameters p = small();
  p.threads = 7;
  p.launcher = "mpirun -np 8 --hostfile hosts";
  p.bin_dir = "/opt/granular/bin";
  p.output_folder = "elsewhere";
  p.figure1_alpha = 3;
  EXPECT_EQ(folders(p), base);
  StudyParameters q = small();
  q.critical_alpha = "18.0:23:0.250";  // the default 18:23:0.25 spelt otherwise
  q.dem_options = "  ";
  EXPECT_EQ(folders(q), base);
  StudyParameters r = small(), s = small();
  r.dem_options = "--kn 1e3  --budget 600000";
  s.dem_options = "--kn 1e3 --budget 600000";
  EXPECT_EQ(folders(r), folders(s));
}

TEST(StudyPlan, AResultChangingParameterChangesItsStagesAndWhatReadsThem) {
  const auto base = folder_by_label(small());
  const auto changed = [&](const StudyParameters& p) {
    std::vector<std::string> v;
    for (const auto& [label, folder] : folder_by_label(p))
      if (base.count(label) && base.at(label) != folder) v.push_back(label.substr(0, label.find(' ')));
    return v;
  };
  StudyParameters mu = small();
  mu.mu = 0.1;  // every DEM stage and everything downstream
  EXPECT_EQ(changed(mu).size(), base.size());
  StudyParameters theta = small();
  theta.theta = {-60, 0, 60};  // ensembles and downstream, not the critical scan
  for (const auto& kind : changed(theta)) EXPECT_NE(kind, "critical");
  EXPECT_EQ(changed(theta).size(), base.size() - 2);
  StudyParameters extra = small();
  extra.ensemble_options = "--method linear";
  EXPECT_EQ(changed(extra).size(), base.size() - 2);
  StudyParameters fit = small();
  fit.fit_seed = 2;  // the fits only
  for (const auto& kind : changed(fit)) EXPECT_EQ(kind, "fit");
  EXPECT_EQ(changed(fit).size(), 4u);
  StudyParameters modes = small();
  modes.modes_snapshots = 2;
  EXPECT_EQ(changed(modes), (std::vector<std::string>{"modes", "modes"}));
}

TEST(StudyPlan, ARefineStepChangesTheCriticalScansOnlyAndReachesTheirCommand) {
  const auto base = folder_by_label(small());
  StudyParameters refined = small();
  refined.critical_refine = 0.25;
  std::vector<std::string> changed;
  for (const auto& [label, folder] : folder_by_label(refined))
    if (base.at(label) != folder) changed.push_back(label.substr(0, label.find(' ')));
  EXPECT_EQ(changed, (std::vector<std::string>{"critical", "critical"}));
  const StudyPlan plan = plan_study(refined);
  const Stage& scan = plan.stages.at(0);
  ASSERT_EQ(scan.kind, StageKind::critical);
  const std::string args = scan.key.substr(0, scan.key.find("\n", scan.key.find("args:")));
  EXPECT_NE(args.find(" --alpha 18:23:0.25 --realizations 10 --refine 0.25"), std::string::npos) << scan.key;
  EXPECT_EQ(plan_study(small()).stages.at(0).key.find("--refine"), std::string::npos);  // 0: off, as before
}

TEST(StudyPlan, ABisectionChangesTheCriticalScansOnlyAndAGridKeepsTheirOldKey) {
  const auto base = folder_by_label(small());
  StudyParameters bisected = small();
  bisected.critical_search = "bisection";
  std::vector<std::string> changed;
  for (const auto& [label, folder] : folder_by_label(bisected))
    if (base.at(label) != folder) changed.push_back(label.substr(0, label.find(' ')));
  EXPECT_EQ(changed, (std::vector<std::string>{"critical", "critical"}));
  EXPECT_NE(plan_study(bisected).stages.at(0).key.find(" --search bisection"), std::string::npos);
  // grid, the default, adds nothing: the folders of scans made before the option stay theirs.
  EXPECT_EQ(plan_study(small()).stages.at(0).key.find("--search"), std::string::npos);
}

TEST(StudyPlan, MoreRealizationsKeepTheEnsembleFoldersAndChangeWhatReadsThem) {
  // The ensemble's folder leaves the count out (dem-layer reuses its finished
  // records); the fits and micro read every realization, so theirs change;
  // modes read the first `snapshots per alpha` (1 here), which stay the same.
  const auto base = plan_study(small());
  StudyParameters more = small();
  more.realizations = 4;
  const auto grown = plan_study(more);
  ASSERT_EQ(grown.stages.size(), base.stages.size());
  for (std::size_t i = 0; i < base.stages.size(); ++i) {
    const Stage& a = base.stages[i];
    const Stage& b = grown.stages[i];
    const bool reads_all = a.kind == StageKind::fit || a.kind == StageKind::micro;
    EXPECT_EQ(a.folder != b.folder, reads_all) << a.folder << " " << b.folder;
    if (a.kind != StageKind::ensemble) continue;
    EXPECT_NE(a.done_mark(), b.done_mark());  // a folder done with 3 is not done with 4
    EXPECT_EQ(b.extent_args, (std::vector<std::string>{"--realizations", "4"}));
  }
  // Fewer realizations than snapshots per alpha: the modes read them all, so a larger count changes them.
  StudyParameters few = small(), fewer = small();
  few.modes_snapshots = fewer.modes_snapshots = 4;
  fewer.realizations = 2;
  const auto modes_folder = [](const StudyParameters& p) {
    for (const auto& s : plan_study(p).stages)
      if (s.kind == StageKind::modes) return s.folder;
    return std::string();
  };
  EXPECT_NE(modes_folder(few), modes_folder(fewer));
}

// The jackknife of each fit: one stage per fit, after every other, reading
// that fit; its folder follows the fit's (a changed fit seed or ensemble
// count makes a new one) and nothing else; none without fits.
TEST(StudyPlan, AJackknifePerFitFollowsItsFit) {
  StudyParameters p = small();
  p.fit_jackknife = true;
  const StudyPlan plan = plan_study(p);
  int jackknives = 0;
  for (std::size_t i = 0; i < plan.stages.size(); ++i) {
    const Stage& s = plan.stages[i];
    if (s.kind != StageKind::jackknife) {
      EXPECT_EQ(jackknives, 0) << "a jackknife before " << s.folder;
      continue;
    }
    ++jackknives;
    ASSERT_EQ(s.inputs.size(), 1u);
    const Stage& fit = plan.stages[s.inputs[0]];
    EXPECT_EQ(fit.kind, StageKind::fit);
    EXPECT_EQ(fit.preparation, s.preparation);
    EXPECT_EQ(fit.model, s.model);
    EXPECT_EQ(s.model, p.fit_models.front());  // the model of record's fits only
    EXPECT_EQ(s.folder.rfind("jackknife/" + s.preparation + "_" + s.model + "-", 0), 0u) << s.folder;
  }
  EXPECT_EQ(jackknives, 2);  // 2 preparations
  // The other stages are those of the study without it.
  StudyParameters without = small();
  std::vector<std::string> others;
  for (const auto& s : plan.stages)
    if (s.kind != StageKind::jackknife) others.push_back(s.folder);
  EXPECT_EQ(others, folders(without));

  const auto jackknife_folders = [](const StudyParameters& q) {
    std::vector<std::string> v;
    for (const auto& s : plan_study(q).stages)
      if (s.kind == StageKind::jackknife) v.push_back(s.folder);
    return v;
  };
  StudyParameters reseeded = p, threaded = p, grown = p, unfitted = p;
  reseeded.fit_seed = 2;
  threaded.threads = 7;
  grown.realizations = 5;
  unfitted.fits = false;
  const auto base = jackknife_folders(p);
  for (std::size_t k = 0; k < base.size(); ++k) {
    EXPECT_NE(jackknife_folders(reseeded)[k], base[k]);
    EXPECT_NE(jackknife_folders(grown)[k], base[k]);
  }
  EXPECT_EQ(jackknife_folders(threaded), base);
  EXPECT_TRUE(jackknife_folders(unfitted).empty());
  // Groups: the jackknife's folder changes, and only it.
  StudyParameters groups = p;
  groups.fit_jackknife_groups = 12;
  const StudyPlan grouped = plan_study(groups);
  for (std::size_t i = 0; i < plan.stages.size(); ++i) {
    EXPECT_EQ(grouped.stages[i].folder != plan.stages[i].folder, plan.stages[i].kind == StageKind::jackknife);
    if (plan.stages[i].kind == StageKind::jackknife) {
      EXPECT_EQ(grouped.stages[i].key_args, (std::vector<std::string>{"jackknife_fits.py", "--groups", "12"}));
    }
  }
}

// The graded model is a fit of its own, keyed by its grading and its axis
// starts: a change of either changes the graded fits and nothing else, and leaves the
// homogeneous fits' folders as they were without a graded model.
TEST(StudyPlan, TheGradedFitIsKeyedByItsGradingAlone) {
  StudyParameters p = small();
  const auto homogeneous = folder_by_label(p);
  p.fit_models.push_back("graded");
  const StudyPlan plan = plan_study(p);
  int graded = 0;
  for (const Stage& s : plan.stages) {
    if (s.kind == StageKind::fit && s.model == "graded") {
      ++graded;
      EXPECT_EQ(s.key_args, (std::vector<std::string>{"orthofit", "--scan", "--model", "graded", "--seed", "1",
                                                      "--grading", "linear", "--axis-starts", "3", "--profile"}));
      continue;
    }
    const std::string label =
        std::string(kind_name(s.kind)) + " " + s.preparation + " " + s.model + " " + std::to_string(s.alpha_deg);
    EXPECT_EQ(homogeneous.at(label), s.folder) << label;
  }
  EXPECT_EQ(graded, 2);
  StudyParameters power = p;
  power.fit_gradings = {"power"};
  const StudyPlan other = plan_study(power);
  ASSERT_EQ(other.stages.size(), plan.stages.size());
  for (std::size_t i = 0; i < plan.stages.size(); ++i)
    EXPECT_EQ(other.stages[i].folder != plan.stages[i].folder, plan.stages[i].model == "graded") << plan.stages[i].folder;
  StudyParameters one_start = p;
  one_start.fit_axis_starts = 1;
  const StudyPlan single = plan_study(one_start);
  ASSERT_EQ(single.stages.size(), plan.stages.size());
  for (std::size_t i = 0; i < plan.stages.size(); ++i)
    EXPECT_EQ(single.stages[i].folder != plan.stages[i].folder, plan.stages[i].model == "graded") << plan.stages[i].folder;

  // A second family is a graded fit of its own per preparation, beside the
  // first, whose folder (its results) stays where it was.
  StudyParameters both = p;
  both.fit_gradings = {"linear", "linear-rotation"};
  std::map<std::string, std::string> folder_of;  // fit_name + preparation -> folder
  for (const Stage& s : plan_study(both).stages)
    if (s.kind == StageKind::fit && s.model == "graded") folder_of[s.fit_name() + " " + s.preparation] = s.folder;
  ASSERT_EQ(folder_of.size(), 4u);
  for (const Stage& s : plan.stages)
    if (s.kind == StageKind::fit && s.model == "graded") {
      EXPECT_EQ(s.fit_name(), "graded linear");
      EXPECT_EQ(folder_of.at("graded linear " + s.preparation), s.folder);
      EXPECT_NE(folder_of.at("graded linear-rotation " + s.preparation), s.folder);
    }
}

TEST(StudyPlan, OptionsSplitLikeAShell) {
  EXPECT_EQ(split_words(" --a 1  --b 'x y' \"z\"", "w"), (std::vector<std::string>{"--a", "1", "--b", "x y", "z"}));
  EXPECT_THROW(split_words("--a 'open", "DEM/extra options"), ParameterError);
  try {
    plan_study([] {
      StudyParameters p = small();
      p.dem_options = "--a 'open";
      return p;
    }());
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("DEM/extra options"), std::string::npos);
  }
}

TEST(StudyPlan, LauncherRanks) {
  EXPECT_EQ(launcher_ranks(""), 1);
  EXPECT_EQ(launcher_ranks("mpirun -np 8 --hostfile hosts"), 8);
  EXPECT_EQ(launcher_ranks("srun -n 16"), 16);
  EXPECT_EQ(launcher_ranks("mpirun --hostfile hosts"), 1);
}
