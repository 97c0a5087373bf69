// The fit of a layer graded in depth (FE only): the four homogeneous
// parameters of the bulk (G/E1, E2/E1, nu21, tau) and the extra parameters of
// a small family of gradings, started from the homogeneous optimum, with the
// uncertainties of the homogeneous fit (Gauss-Newton sandwich covariance).
#pragma once

#include "fem_models/graded_material.hpp"
#include "fit_core/grading_catalog.hpp"
#include "fit_core/measured_profile.hpp"
#include "fit_core/misfit.hpp"
#include "fit_core/orthotropic_fit.hpp"

#include <memory>
#include <string>
#include <vector>

namespace granular {

class GradingFamily {
public:
  //   surface:        delta, stiffness        (surface_layer, shear = 1)
  //   surface-shear:  delta, stiffness, shear (surface_layer)
  //   power:          exponent, d0            (power_law)
  //   linear:         surface_ratio r         (power_law, exponent 1: moduli r + (1 - r) depth)
  //   rotation:       surface_rotation_deg    (rotated homogeneous: tau + rotation * n/h)
  //   linear-rotation: surface_ratio, surface_rotation_deg (rotated linear: r and tau decoupled)
  //   anisotropy:     surface_anisotropy_ratio (graded_anisotropy: ln(E1/E2) times 1 + (q - 1) n/h)
  //   linear-anisotropy: surface_ratio, surface_anisotropy_ratio (graded_anisotropy of the linear:
  //                   the stiffness and the anisotropy graded apart)
  //   skin:           delta, skin_anisotropy_ratio, skin_rotation_deg (surface_skin: a top layer
  //                   of its own anisotropy and axis)
  //   measured:       measured_exponent (following_profile: the moduli as a power of
  //                   measured.quantity)
  //   fabric:         fabric_anisotropy_exponent, fabric_axis_weight (following_fabric: the
  //                   anisotropy and the axis following measured.fabric_c2, fabric_s2)
  // The names are grading_catalog's.  Throws std::invalid_argument for another
  // name, for a family that follows a measurement without it, and for a
  // measurement given to a family that follows none.
  static GradingFamily named(const std::string& name, MeasuredLayer measured = {});
  static std::vector<std::string> names();
  static std::string names_text();  // "surface, ..., or linear-rotation", for messages

  const std::string& name() const { return name_; }
  std::size_t n_extra() const { return extras_.size(); }
  const std::string& extra_name(std::size_t i) const { return extras_.at(i).name; }
  GradedMaterial material(const OrthotropicMaterial& bulk, const std::vector<double>& extras) const;

  // Unconstrained search coordinate of extra i: logit of a thickness in
  // (0, 1), log of a positive factor, the exponent itself.
  double to_search(std::size_t i, double value) const;
  double from_search(std::size_t i, double y) const;
  // Central-difference step of extra i at `value` (as fd steps of the moduli).
  double difference_step(std::size_t i, double value) const;
  // A profile's next value of extra i from `value`, `step` away (step > 0,
  // signed by `direction`), kept in range: a thickness in [0.001, 0.999], a
  // ratio in [0.001, 1] (1 is reached: the homogeneous layer), a factor
  // within a factor 2 per step, an angle or the exponent freely.
  double profile_step(std::size_t i, double value, double step, int direction) const;
  // Whether a profile that reached `value` cannot go further in `direction`.
  bool at_range_end(std::size_t i, double value, int direction) const;
  // The extras screened, with the homogeneous bulk, for the start of the search.
  std::vector<std::vector<double>> start_grid() const;

private:
  // unit: a thickness in (0, 1); ratio: (0, 1], 1 the homogeneous layer;
  // angle: degrees, free, differenced as tau.
  enum class Range { unit, ratio, positive, angle, free };
  struct Extra {
    std::string name;
    Range range;
    std::vector<double> starts;
  };
  std::string name_;
  std::vector<Extra> extras_;
  MeasuredLayer measured_;
};

// chi2 along one extra parameter, every other parameter refitted at each
// value (the profile likelihood): its interval is where chi2 rises by less
// than `threshold` above the optimum, which a non-linear, strongly correlated
// parameter may make wider than, and lopsided about, the Gauss-Newton error.
struct ExtraProfile {
  std::string parameter;
  std::size_t index = 0;     // in GradedFitResult::parameters
  double threshold = 1;      // the rise of one stated error: C_ii / [(J^T J)^-1]_ii (1 for independent, weighted data)
  std::vector<double> values, chi2;  // ascending values, the optimum among them
  double chi2_min = 0;       // the lowest of the profile and the optimum
  std::vector<double> at_min;  // every parameter (as GradedFitResult::parameters) where chi2 is chi2_min
  double low = 0, high = 0;  // where chi2 - chi2_min = threshold (linear in its signed square root)
  // No point of that side rose by the threshold: the bound is the furthest
  // value explored (the range's end, e.g. r = 1, or where the walk stopped).
  bool low_open = false, high_open = false;
  std::size_t evaluations = 0;
};

struct GradedFitResult {
  std::string family;
  std::vector<std::string> parameter_names;  // G_over_E1, E2_over_E1, nu21, tau_deg, then the extras
  std::vector<double> parameters, errors;    // bulk canonical (E2/E1 <= 1)
  std::vector<std::vector<double>> covariance, correlation;
  std::vector<double> profile_threshold;  // per parameter: ExtraProfile::threshold
  bool identifiable = true;
  std::string grading;  // GradedMaterial::describe() of the optimum
  double chi2 = 0, chi2_per_dof = 0;
  std::size_t n_points = 0, evaluations = 0;
  double seconds = 0, model_seconds = 0;
  std::vector<double> start_extras;  // best of the start grid (of the best axis start)
  double start_chi2 = 0;
  // GradedFit::fit: the bulk tau of each axis start and the chi2 its search
  // reached (the result is the lowest).
  std::vector<double> axis_start_tau, axis_start_chi2;
  int restarts = 0;  // searches made again from a profile's lower point (fit_graded_layer)
};

class GradedFit {
public:
  // axis_starts: searches from the homogeneous bulk with its axis turned by
  // k 180/axis_starts deg, k = 0 .. axis_starts - 1 (a graded layer's optimum
  // may lie in another valley of tau than the homogeneous one's).
  GradedFit(GradingFamily family, FitOptions options = {}, int axis_starts = 1);

  // For each axis start, from the homogeneous optimum `homogeneous` (the
  // bulk) turned and the best extras of the family's start grid there:
  // Levenberg-Marquardt on the residuals of `misfit` (a graded model: FE) in
  // the admissible coordinates.  The lowest optimum, with the covariance of
  // all parameters from central differences.
  GradedFitResult fit(ProfileMisfit& misfit, const OrthotropicMaterial& homogeneous) const;
  // The same search and covariance from the parameter vector `start` (bulk
  // 4, then the extras): e.g. a profile's point below the optimum.
  GradedFitResult fit_from(ProfileMisfit& misfit, const std::vector<double>& start) const;
  // The profile of extra parameter `extra` (0-based among the extras) about
  // the optimum `optimum`: from it outward on each side, steps of its stated
  // error growing 1.6-fold, Levenberg-Marquardt of the other parameters from
  // the previous point, until chi2 has risen by 4 thresholds (two errors),
  // the range ends, or 12 points.
  ExtraProfile profile(ProfileMisfit& misfit, const GradedFitResult& optimum, std::size_t extra) const;
  // The graded material of a parameter vector (bulk 4, then the extras).
  GradedMaterial material(const std::vector<double>& parameters) const;
  const GradingFamily& family() const { return family_; }

private:
  // Levenberg-Marquardt from `bulk` and r.start_extras: r's parameters and chi2.
  GradedFitResult search(ProfileMisfit& misfit, const OrthotropicMaterial& bulk, GradedFitResult r) const;
  // The covariance, errors, names and chi2/dof of the optimum r.parameters.
  GradedFitResult describe(ProfileMisfit& misfit, GradedFitResult r) const;
  void say(const std::string& line) const;  // a progress line, when asked for
  GradingFamily family_;
  FitOptions options_;
  int axis_starts_ = 1;
};

}  // namespace granular
