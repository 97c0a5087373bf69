// Estimated wall time of the stages still to run, on a machine otherwise idle
// (threads x ranks no more than its cores).  Ensembles are calibrated from
// the finished realization records, by the CPU seconds of the thread that
// made each where records state them (else their wall seconds, which carry
// the machine's load when they were made): an ensemble with records of its
// own uses their median; otherwise the model below is scaled by the median of
// measured / modelled over every record of the study.  The model (CPU
// seconds of one core, bench_study_cost at 3600 grains, alpha 10, default
// DEM settings; N grains, n = N / 1000):
//   preparation   GG 5.3 n^1.5 s, RL 5.0 n^1.5 s (+ 0.1 s), more than half of
//                 it the free-dynamics rest test; a critical-scan preparation
//                 1.5 times that (layers that flow run the whole free time);
//                 a refined scan: the coarse angles plus the refined ones of
//                 one coarse step (one bracket, inside the range)
//   MD response   0.035 n s per packing (the unloaded reference) + 0.057 n s
//                 each (theta x min(positions, 6) per packing)
//   fit           per angle: spectral 0.5 s, spectral+fem 0.7 s (11 and 14 s
//                 for the 10 angles x 5 theta of data/study/paper_mu10), fem 40 s
//                 (at 3 theta, in proportion to their number); a jackknife
//                 one fit per static packing of each angle (two at least),
//                 or per group when fewer, and the packings of its sets
//                 coarse-grained again (n sets of n - 1, or G of n - n / G),
//                 0.0016 n s per response (23 s for
//                 12 packings x 30 responses at 3600 grains, measured;
//                 an ensemble still growing counts all its realizations)
//   micro         0.02 n s per snapshot; modes 0.5 + 2.9 n^3 s per snapshot,
//                 scaled by the median of measured / modelled over the
//                 snapshots already analysed (the seconds their summary.csv
//                 states: 39 to 60 s at 3600 grains, against 135 modelled)
//   every program start with its figure: 3 s
// The kinds without records of their own (critical scans, fits, jackknifes,
// micro) are then scaled, kind by kind, by the median of wall / modelled
// over the stages of the plan already finished with a recorded duration
// (StudyFolder::duration).
#pragma once

#include "granular_study/study_folder.hpp"

#include <map>
#include <string>

namespace granular::study {

struct Estimate {
  double seconds = 0;
  double model_seconds = 0;  // before the calibration on finished stages of the kind (what StageDuration records)
  std::string basis;  // "own records (12, CPU time)", "model x 1.4 (calibrated on 30 records, CPU time)", "model"
};

class CostModel {
public:
  // Calibrates on every finished record of the plan's ensembles.
  CostModel(const StudyPlan& plan, const StudyParameters& p, const StudyFolder& folder);
  // Wall time of what remains of stage i (0 when done).
  Estimate remaining(std::size_t i) const;
  double calibration() const { return calibration_; }
  int calibration_records() const { return calibration_records_; }
  bool calibration_on_cpu_time() const { return calibration_cpu_; }
  double modes_calibration() const { return modes_calibration_; }
  // The scale of a kind's estimates from its finished stages (1 and 0 stages when none).
  struct StageCalibration {
    double factor = 1;
    int stages = 0;
  };
  StageCalibration stage_calibration(StageKind kind) const;

  // The model's seconds for one packing: preparation and `responses` MD responses.
  static double packing_seconds(const std::string& preparation, int grains, int responses);

private:
  const StudyPlan& plan_;
  const StudyParameters& p_;
  const StudyFolder& folder_;
  double calibration_ = 1;
  int calibration_records_ = 0;
  bool calibration_cpu_ = false;  // on the records' CPU seconds (else their wall seconds)
  double modes_calibration_ = 1;
  int modes_calibration_snapshots_ = 0;
  int parallel_ = 1;  // threads x MPI ranks
  std::map<StageKind, StageCalibration> stage_calibration_;
  Estimate model(std::size_t i) const;
};

// The number of ranks a launcher starts ("-np N", "-n N", "--np N"), else 1.
int launcher_ranks(const std::string& launcher);

}  // namespace granular::study
