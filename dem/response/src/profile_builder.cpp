#include "dem_response/profile_builder.hpp"

#include <cmath>
#include <stdexcept>

namespace granular::dem {

std::vector<double> ProfileGrid::t_over_h() const {
  const int n = std::max(8, int(std::round(width / spacing)));
  const double period = width / h, dt = period / n;
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = -0.5 * period + i * dt;
  return t;
}

ResponseProfile coarse_grain(const BaseForceChange& r, const ProfileGrid& grid, const CoarseGrainingKernel& kernel) {
  const auto t = grid.t_over_h();
  const double period = grid.width / grid.h;
  std::vector<double> x(r.base_t.size()), qn(r.base_t.size()), qt(r.base_t.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    x[k] = std::remainder(r.base_t[k] - r.load_t, grid.width) / grid.h;
    qn[k] = -r.dfy[k];  // compression transmitted to the base is positive
    qt[k] = r.dfx[k];   // along +t
  }
  return {kernel.density(t, period, x, qn), kernel.density(t, period, x, qt)};
}

Profile average_profiles(const std::vector<ResponseProfile>& s, const ProfileGrid& grid) {
  Profile p;
  p.t_over_h = grid.t_over_h();
  const std::size_t n = p.t_over_h.size(), m = s.size();
  if (m == 0) throw std::invalid_argument("no response to average");
  p.has_errors = true;
  for (auto* col : {&p.sigma_nn, &p.sigma_nn_err, &p.sigma_tn, &p.sigma_tn_err}) col->assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double sn = 0, st = 0;
    for (const auto& r : s) sn += r.sigma_nn.at(i), st += r.sigma_tn.at(i);
    const double mn = sn / m, mt = st / m;
    double vn = 0, vt = 0;
    for (const auto& r : s) vn += (r.sigma_nn[i] - mn) * (r.sigma_nn[i] - mn), vt += (r.sigma_tn[i] - mt) * (r.sigma_tn[i] - mt);
    p.sigma_nn[i] = mn;
    p.sigma_tn[i] = mt;
    if (m > 1) {
      p.sigma_nn_err[i] = std::sqrt(vn / double(m - 1) / double(m));
      p.sigma_tn_err[i] = std::sqrt(vt / double(m - 1) / double(m));
    }
  }
  return p;
}

}  // namespace granular::dem
