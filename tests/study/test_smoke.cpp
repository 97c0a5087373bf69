// A tiny study end to end through the executables (150 grains, a refined
// critical scan, 2 alphas, 2 realizations, spectral fit), then the same
// command again: nothing is recomputed.  Figures are left out here
// (GRANULAR_SCRIPT_DIR points to an empty folder) to keep the test fast.
#include "granular_study/study_report.hpp"
#include "study_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

using namespace granular::study;
using granular::CsvTable;
using granular::read_csv_table;
using study_test::read_file;
using study_test::ScratchDir;
using study_test::write_file;
namespace fs = std::filesystem;

namespace {

int run(const std::string& command) { return std::system(command.c_str()); }

std::map<std::string, fs::file_time_type> times_of_every_file(const std::string& root) {
  std::map<std::string, fs::file_time_type> m;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file() && e.path().string().find("/logs/") == std::string::npos &&
        e.path().filename() != "report.md" && e.path().parent_path().filename() != "figures")
      m[e.path().string()] = e.last_write_time();
  return m;
}

}  // namespace

TEST(StudySmoke, TinyStudyEndToEndThenNothingIsRecomputed) {
  ScratchDir dir;
  fs::create_directories(dir.file("no-scripts"));
  const std::string prm = write_file(dir.file("tiny.prm"), "set output folder = " + dir.file("out") + R"(
subsection DEM
  set preparations = GG
  set grains = 150
end
subsection critical angle
  set alpha = 10:30:20
  set realizations per angle = 1
  set refine step = 10
end
subsection ensembles
  set alpha GG = 0, 10
  set theta = -60, 60
  set realizations = 2
end
subsection fits
  set models = spectral
end
subsection micro
  set extra options = --exclude-base 1 --exclude-surface 1 --no-plot
end
subsection modes
  set extra options = --no-plot
end
subsection execution
  set threads = 2
end
)");
  const std::string cmd = "GRANULAR_SCRIPT_DIR=" + dir.file("no-scripts") + " " + GRANULAR_STUDY_EXE + " run " + prm;
  ASSERT_EQ(run(cmd + " > " + dir.file("run1.txt") + " 2>&1"), 0) << read_file(dir.file("run1.txt"));
  const std::string first = read_file(dir.file("run1.txt"));
  EXPECT_NE(first.find("8 stages run, 0 already done"), std::string::npos) << first;
  // Progress on stderr after each stage, the ETA from the cost model.
  EXPECT_NE(first.find("granular-study: 1/8 stages done, elapsed "), std::string::npos) << first;
  EXPECT_NE(first.find(", ETA "), std::string::npos) << first;
  EXPECT_NE(first.find("granular-study: 7/8 stages done, elapsed "), std::string::npos) << first;
  EXPECT_NE(first.find("granular-study: 8/8 stages done"), std::string::npos) << first;
  // Every stage run records its wall seconds beside the model's estimate.
  for (const char* area : {"critical", "ensembles", "fits", "micro", "modes"})
    for (const auto& e : fs::directory_iterator(dir.file(std::string("out/") + area))) {
      const std::string seconds = read_file(e.path().string() + "/stage.seconds");
      EXPECT_EQ(seconds.rfind("wall_seconds ", 0), 0u) << e.path();
      EXPECT_NE(seconds.find("\nmodelled_seconds "), std::string::npos) << e.path();
    }

  // The fit table parses: two alphas, finite moduli with errors.
  const StudyParameters p = read_parameters(dir.file("out/study.prm"));
  std::string table;
  for (const auto& e : fs::directory_iterator(dir.file("out/fits"))) table = e.path().string() + "/scan.csv";
  const CsvTable t = read_csv_table(table);
  ASSERT_EQ(t.rows.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_GT(t.number(i, "G_over_E1"), 0);
    EXPECT_GT(t.number(i, "G_over_E1_err"), 0);
    EXPECT_TRUE(std::isfinite(t.number(i, "tau_deg")));
  }
  const std::string report = read_file(dir.file("out/report.md"));
  EXPECT_NE(report.find("## Fitted moduli"), std::string::npos);
  EXPECT_NE(report.find("| 10 | "), std::string::npos) << report;
  EXPECT_NE(report.find("## Against the paper"), std::string::npos);
  EXPECT_NE(report.find("alpha_c (GG)"), std::string::npos);
  EXPECT_EQ(p.grains, 150);
  // The refine step reached dem-layer critical: its CSV names it.
  std::string scan;
  for (const auto& e : fs::directory_iterator(dir.file("out/critical"))) scan = e.path().string() + "/scan.csv";
  const CsvTable c = read_csv_table(scan);
  EXPECT_EQ(c.header.at("refine_step_deg"), "10");
  EXPECT_EQ(c.header.at("coarse_alpha_deg"), "10:30:20");
  EXPECT_EQ(c.rows.size(), c.header.count("bracket_deg") ? 3u : 2u);

  // Same command again, the programs taken from another folder: every stage
  // skipped, no result file rewritten (study.prm included: it never keeps
  // the bin dir, a path of one machine).
  EXPECT_TRUE(p.bin_dir.empty());
  fs::create_directories(dir.file("bin"));
  fs::create_symlink(GRANULAR_DEM_LAYER_EXE, dir.file("bin/dem-layer"));
  fs::create_symlink(GRANULAR_ORTHOFIT_EXE, dir.file("bin/orthofit"));
  const auto before = times_of_every_file(dir.file("out"));
  ASSERT_EQ(run(cmd + " --bin-dir " + dir.file("bin") + " --quiet > " + dir.file("run2.txt") + " 2>&1"), 0)
      << read_file(dir.file("run2.txt"));
  const std::string second = read_file(dir.file("run2.txt"));
  EXPECT_NE(second.find("0 stages run, 8 already done"), std::string::npos) << second;
  EXPECT_EQ(second.find("granular-study: "), std::string::npos) << "--quiet prints no progress: " << second;
  EXPECT_EQ(times_of_every_file(dir.file("out")), before);

  // A changed result-changing parameter makes new folders beside the old ones.
  write_file(prm, read_file(prm) + "subsection fits\n  set seed = 2\nend\n");
  ASSERT_EQ(run(cmd + " > " + dir.file("run3.txt") + " 2>&1"), 0) << read_file(dir.file("run3.txt"));
  EXPECT_NE(read_file(dir.file("run3.txt")).find("1 stages run, 7 already done"), std::string::npos)
      << read_file(dir.file("run3.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.file("out/fits")), fs::directory_iterator()), 2);

  // One more realization: the same ensemble folders, their finished records
  // untouched (bytes and times), one new record each; the fit and micro that
  // read them are new stages, the modes (first snapshot only) are not.
  std::map<std::string, std::string> records;
  for (const auto& e : fs::recursive_directory_iterator(dir.file("out/ensembles")))
    if (e.path().parent_path().filename() == "realizations") records[e.path().string()] = read_file(e.path());
  ASSERT_EQ(records.size(), 4u);
  const auto all_times = times_of_every_file(dir.file("out"));
  write_file(prm, read_file(prm) + "subsection ensembles\n  set realizations = 3\nend\n");
  ASSERT_EQ(run(cmd + " > " + dir.file("run4.txt") + " 2>&1"), 0) << read_file(dir.file("run4.txt"));
  const std::string fourth = read_file(dir.file("run4.txt"));
  EXPECT_NE(fourth.find("5 stages run, 3 already done"), std::string::npos) << fourth;  // 2 ensembles, fit, 2 micro
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.file("out/ensembles")), fs::directory_iterator()), 2);
  int grown = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir.file("out/ensembles")))
    if (e.path().parent_path().filename() == "realizations") {
      const auto old = records.find(e.path().string());
      if (old == records.end()) {
        ++grown;
        EXPECT_EQ(e.path().filename(), "r000002.txt");
        continue;
      }
      EXPECT_EQ(read_file(e.path()), old->second) << e.path();
      EXPECT_EQ(e.last_write_time(), all_times.at(e.path().string())) << e.path();
    }
  EXPECT_EQ(grown, 2);

  // A checkout keeps the records, not the snapshots or micro samples: with
  // those gone and micro and modes to redo, the ensembles prepare the packings
  // again first, and the tables come out the same.
  std::map<std::string, std::string> tables;
  for (const char* area : {"micro", "modes"})
    for (const auto& e : fs::directory_iterator(dir.file(std::string("out/") + area))) {
      for (const char* f : {"/micro_summary.csv", "/modes_summary.csv"})
        if (fs::exists(e.path().string() + f)) tables[e.path().string() + f] = read_file(e.path().string() + f);
      fs::remove(e.path() / "stage.key");
    }
  ASSERT_GE(tables.size(), 2u);  // micro and modes of alpha 0 at least
  // alpha 0 loses its micro samples, alpha 10 its snapshots.
  for (const auto& e : fs::directory_iterator(dir.file("out/ensembles")))
    fs::remove_all(e.path() / (e.path().filename().string().rfind("GG_alpha0-", 0) == 0 ? "micro" : "snapshots"));
  ASSERT_EQ(run(cmd + " > " + dir.file("run5.txt") + " 2>&1"), 0) << read_file(dir.file("run5.txt"));
  const std::string fifth = read_file(dir.file("run5.txt"));
  EXPECT_NE(fifth.find("4 stages run"), std::string::npos) << fifth;
  EXPECT_NE(fifth.find("again for their micro samples"), std::string::npos) << fifth;
  EXPECT_NE(fifth.find("again for their snapshots"), std::string::npos) << fifth;
  for (const auto& [path, text] : tables) EXPECT_EQ(read_file(path), text) << path;

  // The jackknife, asked for now, is one more stage: it fits each ensemble
  // without each packing in turn (3 sets of 2 each here) and the report
  // shows its errors; the script is the only one given to this run.
  fs::create_directories(dir.file("no-scripts/fit/study/scripts"));
  fs::create_symlink(fs::path(GRANULAR_STUDY_PRESETS).parent_path() / "scripts" / "jackknife_fits.py",
                     dir.file("no-scripts/fit/study/scripts/jackknife_fits.py"));
  write_file(prm, read_file(prm) + "subsection fits\n  set jackknife = true\nend\n");
  ASSERT_EQ(run(cmd + " > " + dir.file("run6.txt") + " 2>&1"), 0) << read_file(dir.file("run6.txt"));
  const std::string sixth = read_file(dir.file("run6.txt"));
  EXPECT_NE(sixth.find("1 stages run, 8 already done"), std::string::npos) << sixth;
  std::string jackknife;
  for (const auto& e : fs::directory_iterator(dir.file("out/jackknife"))) jackknife = e.path().string() + "/jackknife.csv";
  const CsvTable j = read_csv_table(jackknife);
  ASSERT_EQ(j.rows.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(j.number(i, "sets"), 3);
    EXPECT_GT(j.number(i, "G_over_E1_jackknife_err"), 0);
  }
  const std::string with_jackknife = read_file(dir.file("out/report.md"));
  EXPECT_NE(with_jackknife.find("| GG | spectral | 0 | 3 | "), std::string::npos) << with_jackknife;
  EXPECT_NE(with_jackknife.find("(jackknife errors)"), std::string::npos) << with_jackknife;
}
