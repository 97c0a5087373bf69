// Resume and skip: a stage is done only with its key and its outputs; the
// dry run shows what is done, what remains, and estimates it from records.
#include "granular_study/cost_model.hpp"
#include "granular_study/folder_lock.hpp"
#include "granular_study/stage_commands.hpp"
#include "granular_study/study_folder.hpp"
#include "granular_study/study_runner.hpp"
#include "study_test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

using namespace granular::study;
using study_test::read_file;
using study_test::ScratchDir;
using study_test::write_file;
namespace fs = std::filesystem;

namespace {

StudyParameters tiny(const std::string& out, int realizations = 4) {
  StudyParameters p;
  p.output_folder = out;
  p.preparations = {"GG"};
  p.grains = 200;
  p.alpha = {{"GG", {0, 10}}};
  p.theta = {-60, 60};
  p.realizations = realizations;
  p.positions = 4;
  p.threads = 1;
  p.fit_models = {"spectral"};
  return p;
}

// A finished realization record as dem-layer writes it (header and end);
// cpu < 0: a record of an earlier build, without cpu_seconds.
void write_record(const StudyFolder& f, const Stage& e, int r, double wall, bool at_rest, int responses,
                  double cpu = -1) {
  fs::create_directories(f.path(e) + "/realizations");
  char name[32];
  std::snprintf(name, sizeof name, "/realizations/r%06d.txt", r);
  std::ostringstream s;
  s << "# kind: dem-realization\n# status: " << (at_rest ? "static" : "flowing") << "\n# wall_seconds: " << wall << "\n";
  if (cpu >= 0) s << "# cpu_seconds: " << cpu << "\n";
  for (int k = 0; k < responses; ++k) s << "response 60 1 2 1 100 0 0 0 ok\n";
  s << "end\n";
  write_file(f.path(e) + name, s.str());
}

// The indices of a plan's stages of one kind, in run order.
std::vector<std::size_t> stages_of(const StudyPlan& plan, StageKind kind) {
  std::vector<std::size_t> v;
  for (std::size_t i = 0; i < plan.stages.size(); ++i)
    if (plan.stages[i].kind == kind) v.push_back(i);
  return v;
}

// A tiny study in a scratch folder, its plan and its folder.
struct TinyStudy {
  ScratchDir dir;
  StudyParameters p;
  StudyPlan plan;
  StudyFolder f;
  explicit TinyStudy(int realizations) : p(tiny(dir.path(), realizations)), plan(plan_study(p)), f(p.output_folder) {}
};

}  // namespace

TEST(StudyFolder, DoneNeedsTheMatchingKeyAndTheOutputs) {
  ScratchDir dir;
  const StudyParameters p = tiny(dir.path());
  const StudyPlan plan = plan_study(p);
  const StudyFolder f(p.output_folder);
  const Stage& crit = plan.stages.at(0);
  ASSERT_EQ(crit.kind, StageKind::critical);
  EXPECT_FALSE(f.done(crit));
  fs::create_directories(f.path(crit));
  f.mark_done(crit);
  EXPECT_FALSE(f.done(crit)) << "key without scan.csv";
  write_file(f.path(crit) + "/scan.csv", "alpha_deg\n");
  EXPECT_TRUE(f.done(crit));
  write_file(f.path(crit) + "/stage.key", crit.key + "tampered\n");
  EXPECT_FALSE(f.done(crit)) << "a key of other arguments";

  const Stage& ens = plan.stages.at(plan.ensemble_of("GG", 10));
  for (int r = 0; r < 3; ++r) write_record(f, ens, r, 5, true, 2);
  f.mark_done(ens);
  EXPECT_FALSE(f.done(ens)) << "3 of 4 records";
  write_record(f, ens, 3, 5, false, 0);
  EXPECT_TRUE(f.done(ens));
  EXPECT_EQ(f.static_realizations(ens), (std::vector<int>{0, 1, 2}));
}

TEST(StudyFolder, DryRunShowsStatesCommandsAndAnEstimateFromRecords) {
  ScratchDir dir;
  StudyParameters p = tiny(dir.path());
  p.launcher = "mpirun -np 3";
  const StudyPlan plan = plan_study(p);
  const StudyFolder f(p.output_folder);
  const Stage& e0 = plan.stages.at(plan.ensemble_of("GG", 0));
  const Stage& e10 = plan.stages.at(plan.ensemble_of("GG", 10));
  // alpha = 0: one of four realizations done in 10 s; three remain on 3 ranks x 1 thread.
  write_record(f, e0, 0, 10, true, 8);
  const CostModel cost(plan, p, f);
  const Estimate est0 = cost.remaining(plan.ensemble_of("GG", 0));
  EXPECT_EQ(est0.basis, "own records (1, wall time)");
  EXPECT_NEAR(est0.seconds, 3 + 1 * 10, 1e-9);  // program start + ceil(3 / 3) packings of 10 s
  EXPECT_FALSE(cost.calibration_on_cpu_time());  // the record states no CPU time
  // alpha = 10 has no record: the model scaled by measured / modelled on the alpha = 0 record.
  const double scale = 10 / CostModel::packing_seconds("GG", 200, 8);
  EXPECT_NEAR(cost.calibration(), scale, 1e-12);
  const Estimate est10 = cost.remaining(plan.ensemble_of("GG", 10));
  EXPECT_NEAR(est10.seconds, 3 + 2 * scale * CostModel::packing_seconds("GG", 200, 8), 1e-9);  // ceil(4/3) = 2

  // The critical scan 18:23:0.25 (21 angles) of 10 preparations on 3 ranks, no
  // record of its own: the model (1.5 preparations per layer) scaled as above.
  const double layer = 1.5 * scale * (CostModel::packing_seconds("GG", 200, 0) - 0.035 * 0.2);
  EXPECT_NEAR(cost.remaining(0).seconds, 3 + 21 * 10 * layer / 3, 1e-9);
  // Refined by 0.1: the 21 coarse angles and the 2 of one coarse step (low + 0.1, low + 0.2).
  StudyParameters refined = p;
  refined.critical_refine = 0.1;
  const StudyPlan refined_plan = plan_study(refined);
  const CostModel refined_cost(refined_plan, refined, f);
  EXPECT_NEAR(refined_cost.remaining(0).seconds, 3 + 23 * 10 * layer / 3, 1e-9);
  EXPECT_NE(refined_cost.remaining(0).basis.find("21 coarse + 2 refined angles (one bracket)"), std::string::npos)
      << refined_cost.remaining(0).basis;
  // By bisection: ceil(log2(21 + 1)) = 5 angles to the bracket, one step outward on each side: 7, then the 2 refined.
  refined.critical_search = "bisection";
  const StudyPlan bisected_plan = plan_study(refined);
  const CostModel bisected_cost(bisected_plan, refined, f);
  EXPECT_NEAR(bisected_cost.remaining(0).seconds, 3 + 9 * 10 * layer / 3, 1e-9);
  EXPECT_NE(bisected_cost.remaining(0).basis.find("7 coarse angles by bisection + 2 refined (one bracket)"),
            std::string::npos)
      << bisected_cost.remaining(0).basis;

  RunRequest r;
  r.parameters = p;
  r.tools = {"/bin/dem-layer", "/bin/orthofit"};
  r.dry_run = true;
  std::ostringstream out;
  EXPECT_EQ(run_study(r, out), 0);
  const std::string text = out.str();
  for (const auto& s : plan.stages) EXPECT_NE(text.find(f.path(s)), std::string::npos) << s.folder;
  EXPECT_NE(text.find("1/4 realizations"), std::string::npos) << text;
  EXPECT_NE(text.find("mpirun -np 3 /bin/dem-layer ensemble --protocol GG --alpha 10"), std::string::npos) << text;
  // The ensembles write what micro and modes read: micro samples, the first snapshot.
  EXPECT_NE(text.find("--threads 1 --out " + f.path(e10) + " --save-micro --save-snapshots --snapshot-count 1"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("0 of " + std::to_string(plan.stages.size()) + " stages done"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(p.output_folder + "/study.prm")) << "a dry run writes nothing";
}

// A done analysis asks its ensemble for nothing: on a fresh clone (snapshots
// are not shipped) a grown ensemble would otherwise prepare its first packings
// again for the snapshots of modes that are already computed.
TEST(StudyFolder, AnEnsembleSavesOnlyWhatItsUnfinishedAnalysesRead) {
  const TinyStudy study(4);
  const auto& [dir, p, plan, f] = study;
  const std::size_t i10 = plan.ensemble_of("GG", 10);
  const Tools tools{"/bin/dem-layer", "/bin/orthofit"};
  const auto ensemble_command = [&] {
    const Invocation inv = invocation_of(i10, plan, p, tools, f);
    std::string words;
    for (const auto& w : inv.argv) words += " " + w;
    return words;
  };
  EXPECT_NE(ensemble_command().find(" --save-micro --save-snapshots --snapshot-count 1"), std::string::npos);
  const auto analysis_of = [&](StageKind kind) -> const Stage& {
    for (std::size_t i : stages_of(plan, kind))
      if (plan.stages[i].inputs.at(0) == i10) return plan.stages[i];
    throw std::runtime_error("no analysis of the ensemble");
  };
  const Stage& modes = analysis_of(StageKind::modes);
  fs::create_directories(f.path(modes));
  write_file(f.path(modes) + "/modes_summary.csv", "alpha\n");
  f.mark_done(modes);
  std::string words = ensemble_command();
  EXPECT_EQ(words.find("--save-snapshots"), std::string::npos) << words;
  EXPECT_NE(words.find(" --save-micro"), std::string::npos) << words;
  const Stage& micro = analysis_of(StageKind::micro);
  fs::create_directories(f.path(micro));
  write_file(f.path(micro) + "/micro_summary.csv", "alpha\n");
  f.mark_done(micro);
  words = ensemble_command();
  EXPECT_EQ(words.find("--save-"), std::string::npos) << words;
  // The other ensemble's analyses are not done: it still saves both.
  const Invocation e0 = invocation_of(plan.ensemble_of("GG", 0), plan, p, tools, f);
  EXPECT_NE(std::find(e0.argv.begin(), e0.argv.end(), "--save-snapshots"), e0.argv.end());
}

TEST(StudyFolder, OnePackingThatWaitedDoesNotScaleTheEstimates) {
  const TinyStudy study(8);
  const auto& [dir, p, plan, f] = study;
  const std::size_t i0 = plan.ensemble_of("GG", 0);
  // Records of 10, 12 and 1000 s (the last one waited on a loaded machine): the median is 12.
  for (const auto& [r, wall] : std::vector<std::pair<int, double>>{{0, 10}, {1, 1000}, {2, 12}})
    write_record(f, plan.stages.at(i0), r, wall, true, 8);
  const CostModel cost(plan, p, f);
  EXPECT_NEAR(cost.remaining(i0).seconds, 3 + 5 * 12, 1e-9);  // 5 packings left on one thread
  EXPECT_NEAR(cost.calibration(), 12 / CostModel::packing_seconds("GG", 200, 8), 1e-12);
  // An even count takes the mean of the middle two: 10, 12, 14, 1000 -> 13.
  write_record(f, plan.stages.at(i0), 3, 14, true, 8);
  EXPECT_NEAR(CostModel(plan, p, f).remaining(i0).seconds, 3 + 4 * 13, 1e-9);
}

// Records that state their thread's CPU time are trusted over wall times,
// which carry the load of the machine when they were made: the records of
// earlier builds (wall only) then no longer count, in the ensemble's own
// estimate nor in the calibration of the model for the others.
TEST(StudyFolder, RecordsWithTheirCpuTimeSetTheEstimatesWithoutTheLoad) {
  const TinyStudy study(8);
  const auto& [dir, p, plan, f] = study;
  const std::size_t i0 = plan.ensemble_of("GG", 0), i10 = plan.ensemble_of("GG", 10);
  // alpha 0: two records of an earlier build made beside other runs (30, 40 s
  // of wall), two new ones of 10 and 12 s of CPU (25 and 90 s of wall).
  write_record(f, plan.stages.at(i0), 0, 30, true, 8);
  write_record(f, plan.stages.at(i0), 1, 40, true, 8);
  write_record(f, plan.stages.at(i0), 2, 25, true, 8, 10);
  write_record(f, plan.stages.at(i0), 3, 90, true, 8, 12);
  const CostModel cost(plan, p, f);
  const Estimate own = cost.remaining(i0);
  EXPECT_EQ(own.basis, "own records (2, CPU time)");
  EXPECT_NEAR(own.seconds, 3 + 4 * 11, 1e-9);  // 4 packings left on one thread, median CPU 11 s
  // alpha 10 has no record: the model scaled by the median of CPU / modelled.
  const double scale = 11 / CostModel::packing_seconds("GG", 200, 8);
  EXPECT_NEAR(cost.calibration(), scale, 1e-12);
  EXPECT_EQ(cost.calibration_records(), 2);
  EXPECT_TRUE(cost.calibration_on_cpu_time());
  EXPECT_NEAR(cost.remaining(i10).seconds, 3 + 8 * scale * CostModel::packing_seconds("GG", 200, 8), 1e-9);
  EXPECT_NE(cost.remaining(i10).basis.find("calibrated on 2 records, CPU time"), std::string::npos)
      << cost.remaining(i10).basis;
}

// The jackknife's estimate: one fit (spectral, 0.5 s per angle at 3 theta;
// 2 theta here) per static packing of each ensemble with two at least, its
// n sets of n - 1 packings coarse-grained again (8 responses per packing,
// 0.0016 s x 0.2 each at 200 grains), and two program starts (3 s) per
// ensemble; an ensemble already fitted costs nothing.  alpha 0: 3 static of
// 4; alpha 10: 1 static (no jackknife).
TEST(StudyFolder, AJackknifeCostsOneFitPerStaticPackingOfEachAngle) {
  ScratchDir dir;
  StudyParameters p = tiny(dir.path());
  p.fit_jackknife = true;
  const StudyPlan plan = plan_study(p);
  const StudyFolder f(p.output_folder);
  const std::size_t e0 = plan.ensemble_of("GG", 0), e10 = plan.ensemble_of("GG", 10);
  for (int r = 0; r < 4; ++r) write_record(f, plan.stages.at(e0), r, 10, r != 2, 8);
  for (int r = 0; r < 4; ++r) write_record(f, plan.stages.at(e10), r, 10, r == 0, 8);
  ASSERT_EQ(stages_of(plan, StageKind::jackknife).size(), 1u);
  const std::size_t j = stages_of(plan, StageKind::jackknife)[0];
  const Estimate e = CostModel(plan, p, f).remaining(j);
  EXPECT_NEAR(e.seconds, 3 + 2 * 3 + 3 * 2 * 8 * 0.0016 * 0.2 + 3 * 0.5 * 2 / 3.0, 1e-9);
  EXPECT_EQ(e.basis, "model, 3 sets to fit");
  const std::string fitted = f.path(plan.stages[j]) + "/" + fs::path(plan.stages[e0].folder).filename().string();
  fs::create_directories(fitted);
  write_file(fitted + "/fits.csv", "alpha_deg\n0\n");
  EXPECT_NEAR(CostModel(plan, p, f).remaining(j).seconds, 3, 1e-9);
  EXPECT_EQ(f.finished_parts(plan.stages[j]), 1);
  // Ensembles still growing to 6: each counted at 6 static packings (the
  // fitted one's table is of 4 and is redone: the jackknife's folder changes).
  p.realizations = 6;
  const StudyPlan grown = plan_study(p);
  const std::size_t g = stages_of(grown, StageKind::jackknife).at(0);
  EXPECT_NEAR(CostModel(grown, p, f).remaining(g).seconds, 3 + 2 * (2 * 3 + 6 * 5 * 8 * 0.0016 * 0.2 + 6 * 0.5 * 2 / 3.0),
              1e-9);
  // 4 groups of the 6: 4 fits each, and 4 x 6 - 6 = 18 packings coarse-grained again.
  p.fit_jackknife_groups = 4;
  const StudyPlan groups = plan_study(p);
  EXPECT_NEAR(CostModel(groups, p, f).remaining(g).seconds, 3 + 2 * (2 * 3 + 18 * 8 * 0.0016 * 0.2 + 4 * 0.5 * 2 / 3.0),
              1e-9);
}

// The modes estimate: the model, 0.5 + 2.9 n^3 s per snapshot (0.5232 s at
// 200 grains), until snapshots are analysed; then the model scaled by the
// median of the seconds they state (eigen-solve and response) over it.
// Ratios 0.3, 0.5 and 2 (one solve that waited): median 0.5.
TEST(StudyFolder, TheModesEstimateIsCalibratedOnTheSnapshotsAlreadyAnalysed) {
  ScratchDir dir;
  StudyParameters p = tiny(dir.path());
  p.modes_snapshots = 4;
  const StudyPlan plan = plan_study(p);
  const StudyFolder f(p.output_folder);
  const std::vector<std::size_t> modes = stages_of(plan, StageKind::modes);
  ASSERT_EQ(modes.size(), 2u);
  const double model = 0.5 + 2.9 * 0.2 * 0.2 * 0.2;
  EXPECT_NEAR(CostModel(plan, p, f).remaining(modes[1]).seconds, 3 + 4 * model, 1e-9);
  EXPECT_EQ(CostModel(plan, p, f).remaining(modes[1]).basis, "model");
  const double ratios[] = {0.3, 0.5, 2};
  for (int k = 0; k < 3; ++k) {
    const std::string part = f.path(plan.stages[modes[0]]) + "/r00000" + std::to_string(k);
    fs::create_directories(part);
    write_file(part + "/summary.csv", "# kind: vibration-modes-summary\nfile,n70,seconds,response_seconds\nr.snap,9," +
                                          std::to_string(ratios[k] * model - 0.01) + ",0.01\n");
  }
  const CostModel cost(plan, p, f);
  EXPECT_NEAR(cost.modes_calibration(), 0.5, 1e-5);
  EXPECT_NEAR(cost.remaining(modes[0]).seconds, 3 + 1 * 0.5 * model, 1e-5);  // 3 of 4 snapshots analysed
  EXPECT_NEAR(cost.remaining(modes[1]).seconds, 3 + 4 * 0.5 * model, 1e-5);
  EXPECT_EQ(cost.remaining(modes[1]).basis, "model x 0.50 (calibrated on 3 snapshots)");
}

// The kinds without records of their own are scaled by their finished
// stages: a GG fit recorded at 6 s of wall against 12 s modelled makes the
// RL fit's estimate half the model (3 + 2 x 0.5 x 2 / 3 s: two angles,
// spectral, 2 theta); the micro estimates keep the model; a duration left in
// an unfinished stage, or unreadable, calibrates nothing.
TEST(StudyFolder, FitEstimatesAreCalibratedOnTheFitsAlreadyRun) {
  ScratchDir dir;
  StudyParameters p = tiny(dir.path());
  p.preparations = {"GG", "RL"};
  p.alpha["RL"] = {0, 10};
  const StudyPlan plan = plan_study(p);
  const StudyFolder f(p.output_folder);
  std::map<std::string, std::size_t> fit, micro;
  for (std::size_t i : stages_of(plan, StageKind::fit)) fit[plan.stages[i].preparation] = i;
  for (std::size_t i : stages_of(plan, StageKind::micro)) micro[plan.stages[i].preparation] = i;
  ASSERT_EQ(fit.size(), 2u);
  const Stage& gg = plan.stages[fit["GG"]];
  const double model = 3 + 2 * 0.5 * 2 / 3.0;
  const Estimate before = CostModel(plan, p, f).remaining(fit["RL"]);
  EXPECT_NEAR(before.seconds, model, 1e-9);
  EXPECT_NEAR(before.model_seconds, model, 1e-9);
  EXPECT_EQ(before.basis, "model");
  fs::create_directories(f.path(gg));
  f.record_duration(gg, {6, 12});
  ASSERT_TRUE(f.duration(gg));
  EXPECT_DOUBLE_EQ(f.duration(gg)->wall_seconds, 6);
  EXPECT_EQ(CostModel(plan, p, f).stage_calibration(StageKind::fit).stages, 0) << "the GG fit is not done yet";
  write_file(f.path(gg) + "/scan.csv", "alpha_deg\n0\n");
  f.mark_done(gg);
  const CostModel cost(plan, p, f);
  EXPECT_NEAR(cost.stage_calibration(StageKind::fit).factor, 0.5, 1e-12);
  const Estimate after = cost.remaining(fit["RL"]);
  EXPECT_NEAR(after.seconds, 0.5 * model, 1e-9);
  EXPECT_NEAR(after.model_seconds, model, 1e-9);
  EXPECT_EQ(after.basis, "model x 0.50 (calibrated on 1 finished stage)");
  EXPECT_EQ(cost.remaining(micro["RL"]).basis, "model");
  EXPECT_EQ(cost.remaining(fit["GG"]).seconds, 0);
  write_file(f.path(gg) + "/stage.seconds", "wall_seconds six\n");
  EXPECT_FALSE(f.duration(gg));
  EXPECT_EQ(CostModel(plan, p, f).stage_calibration(StageKind::fit).stages, 0);
}

// One run per output folder: while a run holds it, a second one is refused
// in one line naming the folder and the holder's pid, before it writes
// anything; a dry run (it writes nothing) is not; the lock goes with its
// holder, also when the holder dies without cleaning up (the kernel drops
// an flock with its process; the stale file left behind locks nothing).
TEST(StudyFolder, ASecondRunOfTheSameFolderIsRefusedWhileTheFirstRuns) {
  ScratchDir dir;
  const StudyParameters p = tiny(dir.path());
  fs::create_directories(p.output_folder);
  const std::string lock_file = p.output_folder + "/" + FolderLock::file_name;
  RunRequest r;
  r.parameters = p;
  r.tools = {"/bin/false", "/bin/false"};
  r.quiet = true;
  std::ostringstream out;
  {
    const FolderLock first(p.output_folder);
    const std::string pid = std::to_string(getpid());
    EXPECT_EQ(read_file(lock_file), pid + "\n");
    try {
      run_study(r, out);
      ADD_FAILURE() << "a second run was not refused";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "'" + p.output_folder + "' is in use by another granular-study run (pid " + pid +
                                           "): wait for it to end or stop it, then rerun");
    }
    EXPECT_FALSE(fs::exists(p.output_folder + "/study.prm"));
    r.dry_run = true;
    EXPECT_EQ(run_study(r, out), 0);
  }
  EXPECT_FALSE(fs::exists(lock_file)) << "the holder removes its file";
  const pid_t child = fork();
  if (child == 0) {
    new FolderLock(p.output_folder);  // never destroyed: the file stays
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(fs::exists(lock_file)) << "the dead holder's file is left";
  EXPECT_NO_THROW(FolderLock again(p.output_folder));
}
