// The output folder of a study on disk: where each stage's results are, which
// stages are done, and the progress of unfinished ones.  A stage is done when
// its folder holds stage.key equal to its key and its outputs exist; the key
// file is written (atomically) only after the stage's program succeeded.
#pragma once

#include "granular_study/study_plan.hpp"

#include <optional>
#include <string>
#include <vector>

namespace granular::study {

class StudyFolder {
public:
  explicit StudyFolder(std::string root) : root_(std::move(root)) {}

  const std::string& root() const { return root_; }
  std::string path(const Stage& s) const { return root_ + "/" + s.folder; }
  std::string log_path(const Stage& s) const;

  bool done(const Stage& s) const;
  void mark_done(const Stage& s) const;

  // The wall seconds a stage's program took in the run that finished it, and
  // the cost model's uncalibrated estimate of that same work made when it
  // started (stage.seconds, beside stage.key): the cost model calibrates the
  // stages without records of their own (critical, fit, jackknife, micro) on
  // their ratio.  Absent for a stage finished before it was recorded.
  struct StageDuration {
    double wall_seconds;
    double modelled_seconds;
  };
  void record_duration(const Stage& s, const StageDuration& d) const;
  std::optional<StageDuration> duration(const Stage& s) const;

  // Ensembles: finished realization records (also of an interrupted run), and
  // which of them are static, in realization order.
  int finished_records(const Stage& ensemble) const;
  std::vector<int> static_realizations(const Stage& ensemble) const;
  // The files a micro or modes stage reads, which dem-layer ensemble derives
  // from the static realizations (--save-micro, --save-snapshots), whether
  // written yet or not: the micro samples of all, the snapshots of
  // realizations r < snapshot_count.  Either can be made again from the
  // records (the ensemble prepares the packing again), so neither needs
  // keeping once analysed; missing_inputs() counts those to make again.
  std::vector<std::string> analysis_inputs(const Stage& analysis, const Stage& ensemble, int snapshot_count) const;
  static int missing_inputs(const std::vector<std::string>& files);
  bool has_profiles(const Stage& ensemble) const;
  // The wall_seconds of every finished record (cost calibration), its
  // thread's cpu_seconds where the record states them (dem-layer since
  // 2026-12-24), and the number of responses in each.
  struct RecordCost {
    double wall_seconds;
    std::optional<double> cpu_seconds;
    int responses;
    bool at_rest;
  };
  std::vector<RecordCost> record_costs(const Stage& ensemble) const;

  // Critical scans: finished preparations of an interrupted scan.
  int finished_preparations(const Stage& critical) const;
  // Modes: snapshots already analysed; jackknife: ensembles already fitted.
  // part_tables() gives their tables (summary.csv, fits.csv), one per part.
  int finished_parts(const Stage& s) const { return int(part_tables(s).size()); }
  std::vector<std::string> part_tables(const Stage& s) const;

  // The file that marks a stage whose inputs had nothing to analyse (an
  // ensemble where every layer flowed), instead of its outputs.
  static constexpr const char* no_input_file = "no_input.txt";

private:
  std::string root_;
  bool outputs_exist(const Stage& s) const;
};

}  // namespace granular::study
