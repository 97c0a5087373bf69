#include "fem_models/layer_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granular {

void BaseResponse::at_theta(double theta_deg, std::vector<double>& sigma_nn, std::vector<double>& sigma_tn) const {
  if (!(std::abs(theta_deg) < 90.0))
    throw std::invalid_argument("theta = " + std::to_string(theta_deg) + " deg is outside (-90, 90)");
  const double theta = theta_deg * 3.14159265358979323846 / 180.0;
  combined(std::cos(theta), std::sin(theta), sigma_nn, sigma_tn);
}

void BaseResponse::combined(double c, double s, std::vector<double>& sigma_nn, std::vector<double>& sigma_tn) const {
  sigma_nn.resize(t_over_h.size());
  sigma_tn.resize(t_over_h.size());
  for (std::size_t i = 0; i < t_over_h.size(); ++i) {
    sigma_nn[i] = c * nn_normal[i] + s * nn_tangential[i];
    sigma_tn[i] = c * tn_normal[i] + s * tn_tangential[i];
  }
}

double BaseResponse::peak() const {
  double p = 0;
  for (double v : nn_normal) p = std::max(p, std::abs(v));
  return p;
}

double BaseResponse::max_difference(const BaseResponse& other) const {
  if (other.t_over_h.size() != t_over_h.size())
    throw std::invalid_argument("comparing base responses at different points");
  double d = 0;
  for (std::size_t i = 0; i < t_over_h.size(); ++i)
    d = std::max({d, std::abs(nn_normal[i] - other.nn_normal[i]), std::abs(tn_normal[i] - other.tn_normal[i]),
                  std::abs(nn_tangential[i] - other.nn_tangential[i]),
                  std::abs(tn_tangential[i] - other.tn_tangential[i])});
  return d;
}

}  // namespace granular
