// Ensembles: the same seed gives the same profiles whatever the number of
// threads; a run interrupted part-way, or extended by more realizations,
// reuses the finished records untouched and gives the profiles of an
// uninterrupted one; a rerun with another result-changing setting is refused.
#include "dem_response/ensemble.hpp"
#include "dem_analysis/micro_sample.hpp"
#include "dem_response/resume.hpp"
#include "dem_core/random.hpp"
#include "granular_io/atomic_file.hpp"
#include "dem_test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

using namespace granular;
using namespace granular::dem;
using namespace granular::dem::test_support;

namespace {

EnsembleOptions small_ensemble(const std::string& dir, int realizations, int threads) {
  EnsembleOptions o;
  o.prepare.protocol = Protocol::RL;
  o.prepare.grains = 120;
  o.prepare.alpha_deg = 5;
  o.prepare.seed = 11;
  o.setup.theta_deg = {-30, 30};
  o.setup.positions = 2;
  o.realizations = realizations;
  o.threads = threads;
  o.out_dir = dir;
  o.command = "test ensemble";
  return o;
}

// A record without its timings and command (the things two runs may not share).
std::string record_text(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind("# wall_seconds:", 0) != 0 && line.rfind("# cpu_seconds:", 0) != 0 &&
        line.rfind("# command:", 0) != 0)
      out += line + "\n";
  return out;
}

std::filesystem::file_time_type mtime(const std::string& path) { return std::filesystem::last_write_time(path); }

std::string fresh_dir(const std::string& name) { return test_support::fresh_dir("test_dem_ens", name, false); }

}  // namespace

TEST(Seeds, DerivedSeedsDifferPerRealizationAndRepeat) {
  EXPECT_EQ(derive_seed(1, 0), derive_seed(1, 0));
  EXPECT_NE(derive_seed(1, 0), derive_seed(1, 1));
  EXPECT_NE(derive_seed(1, 0), derive_seed(2, 0));
}

TEST(Ensemble, SameSeedSameProfilesWithOneOrTwoThreadsAndAfterARestart) {
  const std::string one = fresh_dir("one"), two = fresh_dir("two"), cut = fresh_dir("cut");
  const EnsembleSummary s1 = run_ensemble(small_ensemble(one, 3, 1));
  const EnsembleSummary s2 = run_ensemble(small_ensemble(two, 3, 2));
  ASSERT_EQ(s1.profile_files.size(), 2u);
  ASSERT_EQ(s1.at_rest, 3);
  ASSERT_EQ(s2.profile_files.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const std::string name = std::filesystem::path(s1.profile_files[k]).filename();
    EXPECT_EQ(slurp(one + "/" + name), slurp(two + "/" + name)) << name;
  }
  // Interrupted run: two realizations finished, a third one's temporary left
  // half-written; rerun with one realization more.
  run_ensemble(small_ensemble(cut, 2, 1));
  write_file_atomically(cut + "/realizations/r000002.txt.tmp.999", [](std::ostream& o) { o << "# kind: dem-real"; });
  for (const auto& f : std::filesystem::directory_iterator(cut))
    if (f.path().extension() == ".csv") std::filesystem::remove(f.path());
  const std::string r0 = cut + "/realizations/r000000.txt", r1 = cut + "/realizations/r000001.txt";
  const std::string text0 = slurp(r0), text1 = slurp(r1);
  const auto time0 = mtime(r0), time1 = mtime(r1);
  const EnsembleSummary s3 = run_ensemble(small_ensemble(cut, 3, 2));
  EXPECT_EQ(s3.resumed, 2);
  EXPECT_EQ(s3.at_rest, 3);
  // The finished records are read, not rewritten; the new one is the fresh run's.
  EXPECT_EQ(slurp(r0), text0);
  EXPECT_EQ(slurp(r1), text1);
  EXPECT_EQ(mtime(r0), time0);
  EXPECT_EQ(mtime(r1), time1);
  for (const char* r : {"/realizations/r000000.txt", "/realizations/r000001.txt", "/realizations/r000002.txt"})
    EXPECT_EQ(record_text(cut + r), record_text(one + r)) << r;
  for (std::size_t k = 0; k < 2; ++k) {
    const std::string name = std::filesystem::path(s1.profile_files[k]).filename();
    EXPECT_EQ(slurp(one + "/" + name), slurp(cut + "/" + name)) << name;
  }
  for (const auto& d : {one, two, cut}) std::filesystem::remove_all(d);
}

// Every setting that changes the records is checked, not just the few that
// identify an ensemble: the budget, the response tolerance, the prestress flag.
TEST(Ensemble, RerunWithAnotherResultSettingIsRefusedNamingItAndBothValues) {
  const std::string dir = fresh_dir("refused");
  const EnsembleOptions first = small_ensemble(dir, 1, 1);
  const EnsembleSummary s1 = run_ensemble(first);
  ASSERT_EQ(s1.profile_files.size(), 2u);
  const std::string record = dir + "/realizations/r000000.txt", profile = s1.profile_files[0];
  const auto record_time = mtime(record), profile_time = mtime(profile);

  EnsembleOptions budget = first;
  budget.prepare.relax.max_steps = 200000;
  budget.realizations = 2;
  const auto refused_budget = refusal([&] { run_ensemble(budget); }, "a rerun with another --budget");
  ASSERT_TRUE(refused_budget);
  EXPECT_EQ(difference_lines(*refused_budget), std::vector<std::string>{"relax_budget_steps: 200000, 400000"});
  EXPECT_EQ(std::string(refused_budget->what()), "relax_budget_steps differs from the finished realizations in " +
                                                     dir + " (this run 200000, finished 400000); use another --out");
  EnsembleOptions response = first;
  response.setup.response.prestress = true;
  response.setup.response.relax.rest.force = 1e-6;
  const auto refused_response = refusal([&] { run_ensemble(response); }, "a rerun with other response settings");
  ASSERT_TRUE(refused_response);
  ASSERT_EQ(refused_response->differences().size(), 2u);
  EXPECT_EQ(refused_response->differences()[0].key, "response_rest_force");
  EXPECT_EQ(refused_response->differences()[1].key, "prestress");
  // Refused before anything was computed or written.
  EXPECT_FALSE(std::filesystem::exists(dir + "/realizations/r000001.txt"));
  EXPECT_EQ(mtime(record), record_time);
  EXPECT_EQ(mtime(profile), profile_time);

  // The coarse-graining width only changes how profiles are made from the
  // records: accepted, and only the profiles are recomputed.
  EnsembleOptions wider = first;
  wider.setup.w_over_d = 8;
  const EnsembleSummary s2 = run_ensemble(wider);
  EXPECT_EQ(s2.resumed, 1);
  EXPECT_EQ(mtime(record), record_time);
  EXPECT_EQ(read_profile(profile).header.number("w_over_d"), 8);
  std::filesystem::remove_all(dir);
}

// --save-snapshots (of the first snapshot_count) and --save-micro write files
// derived from the packings; a finished static realization that lacks one, or
// whose micro sample was made with other options, is prepared again (its
// seed gives the same packing) and only that file is written: the record and
// the other files stay as they are, byte for byte.
TEST(Ensemble, MissingSnapshotsAndMicroSamplesArePreparedAgainFromTheirSeeds) {
  const std::string dir = fresh_dir("derived");
  EnsembleOptions o = small_ensemble(dir, 3, 2);
  o.save_snapshots = true;
  o.snapshot_count = 2;
  o.save_micro = true;
  o.micro.exclude_base = o.micro.exclude_surface = 1;  // a 120-grain layer is about 5 <d> thick
  const EnsembleSummary first = run_ensemble(o);
  ASSERT_EQ(first.at_rest, 3);
  EXPECT_EQ(first.prepared_again, 0);
  const auto snap = [&](int r) { return dir + "/snapshots/r00000" + std::to_string(r) + ".snap"; };
  const auto micro = [&](int r) { return dir + "/micro/r00000" + std::to_string(r) + ".txt"; };
  const auto record = [&](int r) { return dir + "/realizations/r00000" + std::to_string(r) + ".txt"; };
  EXPECT_TRUE(file_exists(snap(0)));
  EXPECT_TRUE(file_exists(snap(1)));
  EXPECT_FALSE(file_exists(snap(2)));  // r >= snapshot_count
  const std::string snap1 = slurp(snap(1)), micro0 = slurp(micro(0)), micro2 = slurp(micro(2)), record1 = slurp(record(1));
  const auto record_time = mtime(record(1)), micro2_time = mtime(micro(2));
  EXPECT_EQ(run_ensemble(o).prepared_again, 0);  // nothing lacking: nothing prepared

  std::filesystem::remove(snap(1));
  std::filesystem::remove(micro(0));
  const EnsembleSummary again = run_ensemble(o);
  EXPECT_EQ(again.resumed, 3);
  EXPECT_EQ(again.prepared_again, 2);
  EXPECT_EQ(slurp(snap(1)), snap1);
  EXPECT_EQ(slurp(micro(0)), micro0);
  EXPECT_EQ(slurp(record(1)), record1);
  EXPECT_EQ(mtime(record(1)), record_time);
  EXPECT_EQ(mtime(micro(2)), micro2_time);

  // Samples of other options are made again with this run's.
  EnsembleOptions other = o;
  other.micro.profile_bin = 2;
  EXPECT_EQ(run_ensemble(other).prepared_again, 3);
  EXPECT_EQ(read_micro_sample(micro(2)).options.profile_bin, 2);

  // A record that its seed does not reproduce is refused, naming the realization.
  std::string text = slurp(record(0));
  const auto at = text.find("# h: ");
  text.replace(at, text.find('\n', at) - at, "# h: 1.5");
  write_file_atomically(record(0), [&](std::ostream& out) { out << text; });
  std::filesystem::remove(micro(0));
  try {
    run_ensemble(o);
    FAIL() << "a record that its seed does not reproduce was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("realization 0 of " + dir), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("differs from its record (h "), std::string::npos) << e.what();
  }
  EXPECT_FALSE(file_exists(micro(0)));
  std::filesystem::remove_all(dir);
}

// The record format: the base grains once, the force changes at 9 decimals.
// A record read back is the record written (respond_packing() stores its
// forces so rounded), and records of earlier builds (base_t in every row,
// %.17g) still read.
TEST(Record, ForcesAtEightDecimalsBaseOnceAndEarlierRecordsRead) {
  EXPECT_EQ(stored_force_text(0.1), "0.1");
  EXPECT_EQ(stored_force_text(-0.008431623366758956), "-0.008431623");
  EXPECT_EQ(stored_force_text(-1e-10), "0");
  EXPECT_EQ(stored_force_text(2e-9), "0.000000002");
  EXPECT_EQ(stored_force_text(12.5), "12.5");
  EXPECT_EQ(stored_force_text(100), "100");
  EXPECT_EQ(stored_force(stored_force(-0.123456789)), stored_force(-0.123456789));

  const std::string dir = fresh_dir("record");
  EnsembleOptions o = small_ensemble(dir, 1, 1);
  run_ensemble(o);
  const std::string path = dir + "/realizations/r000000.txt";
  const RealizationRecord rec = read_record(path);
  ASSERT_GT(rec.responses.size(), 1u);
  for (const BaseForceChange& b : rec.responses) {
    if (!b.ok) continue;
    EXPECT_EQ(b.base_t, rec.responses.front().base_t);
    for (double f : b.dfx) EXPECT_EQ(f, stored_force(f));
  }
  // Written again, the same bytes.
  write_record(dir + "/again.txt", rec);
  EXPECT_EQ(slurp(dir + "/again.txt"), slurp(path));

  // The same record in the earlier format: every row "base_t dF_t dF_n".
  std::string old = slurp(path), rows;
  std::istringstream in(old);
  std::string line;
  std::vector<std::string> base;
  std::size_t k = 0;
  while (std::getline(in, line)) {
    if (line.rfind("base ", 0) == 0) {
      std::istringstream words(line.substr(5));
      std::string w;
      words >> w;
      while (words >> w) base.push_back(w);
      continue;
    }
    if (line.rfind("response ", 0) == 0) k = 0;
    else if (line.rfind("# ", 0) != 0 && line != "end") line = base.at(k++) + " " + line;
    rows += line + "\n";
  }
  write_file_atomically(dir + "/old.txt", [&](std::ostream& out) { out << rows; });
  const RealizationRecord earlier = read_record(dir + "/old.txt");
  ASSERT_EQ(earlier.responses.size(), rec.responses.size());
  for (std::size_t i = 0; i < rec.responses.size(); ++i) {
    EXPECT_EQ(earlier.responses[i].base_t, rec.responses[i].base_t);
    EXPECT_EQ(earlier.responses[i].dfx, rec.responses[i].dfx);
    EXPECT_EQ(earlier.responses[i].dfy, rec.responses[i].dfy);
  }
  EXPECT_LT(slurp(path).size(), rows.size());
  std::filesystem::remove_all(dir);
}

// A record states the CPU time of the thread that made it (the study's cost
// model reads it: wall time carries the machine's load).  A thread cannot run
// longer than it exists, so cpu <= wall (1 ms for the two clocks' reads).
// Records of earlier builds, without it, still resume: it is no setting.
TEST(Record, StatesTheCpuTimeOfItsThreadNoLongerThanItsWallTime) {
  const std::string dir = fresh_dir("cpu");
  run_ensemble(small_ensemble(dir, 2, 2));
  for (const char* name : {"/realizations/r000000.txt", "/realizations/r000001.txt"}) {
    const RealizationRecord rec = read_record(dir + name);
    ASSERT_TRUE(rec.cpu_seconds.has_value()) << name;
    EXPECT_GT(*rec.cpu_seconds, 0) << name;
    EXPECT_LE(*rec.cpu_seconds, rec.wall_seconds + 1e-3) << name;
  }
  // r000000 as an earlier build wrote it.
  const std::string r0 = dir + "/realizations/r000000.txt";
  std::istringstream in(slurp(r0));
  std::string line, earlier;
  while (std::getline(in, line))
    if (line.rfind("# cpu_seconds:", 0) != 0) earlier += line + "\n";
  write_file_atomically(r0, [&](std::ostream& out) { out << earlier; });
  EXPECT_FALSE(read_record(r0).cpu_seconds.has_value());
  const EnsembleSummary grown = run_ensemble(small_ensemble(dir, 3, 1));
  EXPECT_EQ(grown.resumed, 2);
  EXPECT_EQ(slurp(r0), earlier);
  std::filesystem::remove_all(dir);
}
