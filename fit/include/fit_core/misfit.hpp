// The fit's objective: a forward LayerModel evaluated on a periodic grid for
// each file's geometry (the file's own points when they are that grid),
// smoothed by the kernel that the file's header names, read at the file's
// points, and compared with sigma_nn and sigma_tn of every file at once.
#pragma once

#include "fem_models/graded_material.hpp"
#include "fem_models/layer_model.hpp"
#include "fit_core/profile_set.hpp"

#include <functional>
#include <memory>
#include <vector>

namespace granular {

// Builds a forward model for one layer geometry (models are made per geometry).
using LayerModelFactory = std::function<std::unique_ptr<LayerModel>(const LayerGeometry&)>;

class ProfileMisfit {
public:
  ProfileMisfit(const ProfileSet& data, const LayerModelFactory& make_model);
  ~ProfileMisfit();
  ProfileMisfit(ProfileMisfit&&) noexcept;

  // (model - data) / sigma: per file, sigma_nn at every t then sigma_tn.
  std::vector<double> residuals(const OrthotropicMaterial& material);
  double chi2(const OrthotropicMaterial& material);
  // The smoothed model profiles, one per data file, with the data's header
  // (source and the material are set by the caller).
  std::vector<Profile> model_profiles(const OrthotropicMaterial& material);
  // The same for moduli graded in depth; the models must be GradedLayerModels
  // (FE), else std::invalid_argument.
  std::vector<double> residuals(const GradedMaterial& material);
  double chi2(const GradedMaterial& material);
  std::vector<Profile> model_profiles(const GradedMaterial& material);

  const ProfileSet& data() const { return data_; }
  std::size_t n_residuals() const { return data_.n_points(); }
  std::string model_name() const;
  std::size_t evaluations() const { return evaluations_; }  // forward solves (repeats are cached)
  double model_seconds() const { return model_seconds_; }  // time inside the forward model

  // Correlation matrix (n x n, row-major, n = points of the file) of the
  // residuals of one file component, when the noise is white below the grid
  // scale and then smoothed by the file's kernel (DEM coarse graining):
  // rho(t_l - t_k), for any set of points (ProfileSampling::noise_correlation).
  std::vector<double> residual_correlation(std::size_t file) const;

private:
  struct Group;  // files sharing one geometry and t grid: one forward solve
  const ProfileSet& data_;
  std::vector<std::unique_ptr<Group>> groups_;
  std::size_t evaluations_ = 0;
  double model_seconds_ = 0;
  // The last evaluation: searches ask for their end point again (chi2,
  // profiles, report), which an FE model would solve again.
  std::string last_key_;
  std::vector<std::vector<double>> last_responses_;

  using Solve = std::function<BaseResponse(LayerModel&, const std::vector<double>& t_over_h)>;
  // Smoothed responses of every file for the material named `key`.
  std::vector<std::vector<double>> evaluate(const std::string& key, const Solve& solve);
  std::vector<std::vector<double>> evaluate(const OrthotropicMaterial& material);
  std::vector<std::vector<double>> evaluate(const GradedMaterial& material);
  std::vector<double> residuals_of(const std::vector<std::vector<double>>& model) const;
  std::vector<Profile> profiles_of(const std::vector<std::vector<double>>& model) const;
};

}  // namespace granular
