// The parameters of a study (what to compute, with which DEM and fits, how to
// run it).  Read from and written to deal.II ParameterHandler .prm files by
// study_parameters.cc, the one translation unit of the study that includes
// deal.II; everything else sees only this plain struct.
#pragma once

#include <iosfwd>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace granular::study {

// A bad parameter file: one line naming the file and the parameter.
struct ParameterError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct StudyParameters {
  std::string output_folder = "study";

  // subsection DEM: every dem-layer run that prepares layers.
  std::vector<std::string> preparations{"GG", "RL"};
  int grains = 3600;
  double mu = 0.5;
  unsigned long seed = 1;
  std::string dem_options;  // verbatim to dem-layer critical and ensemble

  // subsection critical angle
  bool critical = true;
  std::string critical_alpha = "18:23:0.25";  // a:b:step, deg
  int critical_realizations = 10;
  double critical_refine = 0;  // deg: angles by this step inside the bracket of the crossing; 0: none
  std::string critical_search = "grid";  // or "bisection" (dem-layer critical --search)

  // subsection ensembles
  bool ensembles = true;
  std::map<std::string, std::vector<double>> alpha{  // per preparation, deg
      {"GG", {0, 4, 8, 9, 10, 12, 15, 18, 19, 20}}, {"RL", {0, 4, 8, 9, 10, 12, 15, 17, 18, 19}}};
  std::vector<double> theta{-60, -30, 0, 30, 60};
  int realizations = 150;
  int positions = 4;
  std::string ensemble_options;  // verbatim to dem-layer ensemble only

  // subsection fits
  bool fits = true;
  std::vector<std::string> fit_models{"spectral+fem"};  // the first is the model of record
  std::vector<std::string> fit_gradings{"linear"};  // the graded model's families (orthofit --grading), a fit each
  int fit_axis_starts = 3;  // orthofit --axis-starts of the graded fits
  unsigned long fit_seed = 1;
  std::string fit_options;  // verbatim to orthofit
  bool fit_jackknife = false;  // a jackknife stage per fit of the model of record (fit/study/scripts/jackknife_fits.py)
  int fit_jackknife_groups = 0;  // groups of packings left out in turn; 0: each packing

  // subsection micro
  bool micro = true;
  std::string micro_options;

  // subsection modes
  bool modes = true;
  std::vector<std::string> modes_preparations{"GG"};
  int modes_snapshots = 1;  // per alpha
  double modes_theta = 0;
  std::string modes_options;

  // subsection execution (never changes a result)
  int threads = 2;
  std::string launcher;  // prefix of the MPI-capable runs, e.g. "mpirun -np 8 --hostfile hosts"
  std::string bin_dir;   // where dem-layer and orthofit are; empty: beside granular-study

  // subsection report
  double figure1_alpha = 10;
  std::vector<double> figure1_theta{-60, 60};
  std::vector<std::string> compare_with;  // output folders of other studies, beside this one in the report

  const std::vector<double>& alphas_of(const std::string& preparation) const;
};

// Reads a .prm file; unset entries keep their documented defaults.  Throws
// ParameterError ("FILE: line N: parameter 'section/name': ...").
// overrides: "subsection/entry = value" items separated by ';' (granular-study
// run --set), applied after the file, checked like its lines.
StudyParameters read_parameters(const std::string& path, const std::string& overrides = "");

// The documented parameter file of p (the defaults for StudyParameters()).
void write_parameters(std::ostream& out, const StudyParameters& p);

}  // namespace granular::study
