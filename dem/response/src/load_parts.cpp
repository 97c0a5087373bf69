#include "dem_response/load_parts.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace granular::dem {

namespace {

constexpr double pi = 3.14159265358979323846;

bool same_theta(double a, double b) { return format_double(a) == format_double(b); }

bool chosen(const std::vector<double>& thetas, double theta) {
  return std::any_of(thetas.begin(), thetas.end(), [&](double t) { return same_theta(t, theta); });
}

// a x + b y, elementwise.
std::vector<double> combine(double a, const std::vector<double>& x, double b, const std::vector<double>& y) {
  std::vector<double> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = a * x[i] + b * y[i];
  return out;
}

struct Split {
  ResponseProfile normal, tangential;
};

// Least squares over the responses of one load point: minimises
// sum_k |sigma_k - cos_k R_n - sin_k R_t|^2 pointwise; false when the angles
// do not fix both parts (a single theta, or all equal).
bool split(const std::vector<ResponseProfile>& sigma, const std::vector<double>& theta_deg, Split& out) {
  double cc = 0, cs = 0, ss = 0;
  for (double t : theta_deg) {
    const double c = std::cos(t * pi / 180), s = std::sin(t * pi / 180);
    cc += c * c, cs += c * s, ss += s * s;
  }
  const double det = cc * ss - cs * cs;
  if (!(det > 1e-6 * (cc + ss) * (cc + ss))) return false;
  const std::size_t n = sigma.front().sigma_nn.size();
  for (auto* part : {&out.normal, &out.tangential}) part->sigma_nn.assign(n, 0.0), part->sigma_tn.assign(n, 0.0);
  for (std::size_t k = 0; k < sigma.size(); ++k) {
    const double c = std::cos(theta_deg[k] * pi / 180), s = std::sin(theta_deg[k] * pi / 180);
    const double wn = (ss * c - cs * s) / det, wt = (cc * s - cs * c) / det;  // rows of the inverse normal matrix
    out.normal.sigma_nn = combine(1, out.normal.sigma_nn, wn, sigma[k].sigma_nn);
    out.normal.sigma_tn = combine(1, out.normal.sigma_tn, wn, sigma[k].sigma_tn);
    out.tangential.sigma_nn = combine(1, out.tangential.sigma_nn, wt, sigma[k].sigma_nn);
    out.tangential.sigma_tn = combine(1, out.tangential.sigma_tn, wt, sigma[k].sigma_tn);
  }
  return true;
}

ResponseProfile mean_of(const std::vector<ResponseProfile>& samples, const ProfileGrid& grid) {
  const Profile m = average_profiles(samples, grid);
  return {m.sigma_nn, m.sigma_tn};
}

}  // namespace

LoadParts load_part_profiles(const std::vector<RealizationRecord>& records, const LoadPartOptions& o,
                             const Header& base) {
  const ProfileGrid grid = ensemble_grid(records, o.grid_spacing);
  const CoarseGrainingKernel kernel(CoarseGrainingKernel::parse_type(o.kernel), o.w_over_d / grid.h);
  LoadParts parts;
  for (const auto& r : records)
    for (const auto& b : r.responses)
      if (r.at_rest && (o.theta_deg.empty() || chosen(o.theta_deg, b.theta_deg)) && !chosen(parts.theta_deg, b.theta_deg))
        parts.theta_deg.push_back(b.theta_deg);
  for (double t : o.theta_deg)
    if (!chosen(parts.theta_deg, t)) throw std::runtime_error("no response at theta = " + format_double(t));
  std::sort(parts.theta_deg.begin(), parts.theta_deg.end());
  const std::size_t nt = parts.theta_deg.size();
  const auto theta_index = [&](double t) {
    for (std::size_t k = 0; k < nt; ++k)
      if (same_theta(parts.theta_deg[k], t)) return k;
    return nt;
  };

  // Per realization: the mean parts over its load points, and per theta the
  // mean residual of the split.
  std::vector<ResponseProfile> normal, tangential, per_point_normal, per_point_tangential;
  std::vector<std::vector<ResponseProfile>> residual(nt);
  int responses = 0, discarded = 0;
  for (const auto& r : records) {
    if (!r.at_rest) continue;
    std::vector<ResponseProfile> mine_n, mine_t;
    std::vector<std::vector<ResponseProfile>> mine_residual(nt);
    for (std::size_t first = 0; first < r.responses.size();) {
      // The responses of one load point are contiguous (respond_packing's order).
      std::size_t end = first;
      while (end < r.responses.size() && r.responses[end].load_id == r.responses[first].load_id &&
             r.responses[end].load_t == r.responses[first].load_t)
        ++end;
      std::vector<ResponseProfile> sigma;
      std::vector<double> theta;
      for (std::size_t k = first; k < end; ++k) {
        const BaseForceChange& b = r.responses[k];
        if (theta_index(b.theta_deg) == nt) continue;
        if (!b.ok) {
          ++discarded;
          continue;
        }
        sigma.push_back(coarse_grain(b, grid, kernel));
        theta.push_back(b.theta_deg);
      }
      first = end;
      if (sigma.empty()) continue;
      Split s;
      if (!split(sigma, theta, s)) {
        ++parts.undetermined;
        continue;
      }
      ++parts.load_points;
      responses += int(sigma.size());
      mine_n.push_back(s.normal);
      mine_t.push_back(s.tangential);
      for (std::size_t k = 0; k < sigma.size(); ++k) {
        const double c = std::cos(theta[k] * pi / 180), sn = std::sin(theta[k] * pi / 180);
        ResponseProfile res;
        res.sigma_nn = combine(1, sigma[k].sigma_nn, -1, combine(c, s.normal.sigma_nn, sn, s.tangential.sigma_nn));
        res.sigma_tn = combine(1, sigma[k].sigma_tn, -1, combine(c, s.normal.sigma_tn, sn, s.tangential.sigma_tn));
        mine_residual[theta_index(theta[k])].push_back(std::move(res));
      }
    }
    if (mine_n.empty()) continue;
    per_point_normal.insert(per_point_normal.end(), mine_n.begin(), mine_n.end());
    per_point_tangential.insert(per_point_tangential.end(), mine_t.begin(), mine_t.end());
    normal.push_back(mean_of(mine_n, grid));
    tangential.push_back(mean_of(mine_t, grid));
    for (std::size_t k = 0; k < nt; ++k)
      if (!mine_residual[k].empty()) residual[k].push_back(mean_of(mine_residual[k], grid));
  }
  if (normal.empty())
    throw std::runtime_error("no load point with accepted responses at two different theta: the parts are not fixed");
  for (const auto& res : residual) {
    double largest = 0;
    if (!res.empty()) {
      const ResponseProfile m = mean_of(res, grid);
      for (std::size_t i = 0; i < m.sigma_nn.size(); ++i)
        largest = std::max({largest, std::abs(m.sigma_nn[i]), std::abs(m.sigma_tn[i])});
    }
    parts.superposition_residual.push_back(largest);
  }

  // Realizations are the independent samples; with a single one, its load points.
  const bool by_realization = normal.size() > 1;
  parts.normal = average_profiles(by_realization ? normal : per_point_normal, grid);
  parts.tangential = average_profiles(by_realization ? tangential : per_point_tangential, grid);
  std::string thetas, residuals;
  for (std::size_t k = 0; k < nt; ++k) {
    thetas += (k ? "," : "") + format_double(parts.theta_deg[k]);
    residuals += (k ? "," : "") + format_double(parts.superposition_residual[k]);
  }
  for (auto [profile, name, theta] : {std::tuple{&parts.normal, "normal", 0.0}, {&parts.tangential, "tangential", 90.0}}) {
    profile->header = base;
    profile->header.set("theta_deg", theta);
    profile->header.set("load_part", name);
    profile->header.set("h_over_d", grid.h);
    profile->header.set("width_over_h", grid.width / grid.h);
    profile->header.set("cg_kernel", o.kernel);
    profile->header.set("w_over_d", o.w_over_d);
    profile->header.set("grid_spacing_over_d", o.grid_spacing);
    profile->header.set("n_realizations", normal.size());
    profile->header.set("n_responses", responses);
    profile->header.set("discarded_responses", discarded);
    profile->header.set("split_thetas_deg", thetas);
    profile->header.set("split_load_points", parts.load_points);
    profile->header.set("split_undetermined_load_points", parts.undetermined);
    profile->header.set("superposition_residual", residuals);
    profile->header.set("error_samples", by_realization ? "realizations" : "load points");
  }
  return parts;
}

}  // namespace granular::dem
