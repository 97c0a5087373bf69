#include "crosscheck_core/local_stiffness.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace granular::crosscheck {

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// d f / d x along one grid line of m values spaced h: central inside, one-sided at the ends.
double difference(const std::vector<double>& f, std::size_t first, std::size_t stride, std::size_t k, std::size_t m,
                  double h) {
  const auto at = [&](std::size_t i) { return f[first + i * stride]; };
  if (k == 0) return (at(1) - at(0)) / h;
  if (k + 1 == m) return (at(m - 1) - at(m - 2)) / h;
  return (at(k + 1) - at(k - 1)) / (2 * h);
}

Eigen::Matrix3d to_eigen(const Matrix3& a) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = a[std::size_t(i)][std::size_t(j)];
  return m;
}

// The compliance in the axes (1, 2) of an angle tau from n (toward +t):
// e1 = (sin tau, cos tau), e2 = (cos tau, -sin tau) in (t, n), as in
// OrthotropicMaterial::stiffness.  Stress and engineering strain rotate by
// T_sigma and T_eps; eps' = T_eps S T_sigma^-1 sigma'.
Eigen::Matrix3d compliance_in_axes(const Eigen::Matrix3d& S, double tau_deg) {
  const double s = std::sin(tau_deg * pi / 180), c = std::cos(tau_deg * pi / 180);
  Eigen::Matrix3d T_sigma, T_eps;
  T_sigma << s * s, c * c, 2 * s * c, c * c, s * s, -2 * s * c, s * c, -s * c, c * c - s * s;
  T_eps << s * s, c * c, s * c, c * c, s * s, -s * c, 2 * s * c, -2 * s * c, c * c - s * s;
  return T_eps * S * T_sigma.inverse();
}

double coupling(const Eigen::Matrix3d& S, double tau_deg) {
  const Eigen::Matrix3d R = compliance_in_axes(S, tau_deg);
  return std::hypot(R(0, 2), R(1, 2)) / R.diagonal().norm();
}

}  // namespace

GridStrain granular_strain(const GridPoints& grid, const std::vector<double>& u_t, const std::vector<double>& u_n) {
  const std::size_t np = grid.t.size(), nt = grid.nt;
  if (nt < 2 || np % nt != 0 || np / nt < 2 || grid.n.size() != np || u_t.size() != np || u_n.size() != np)
    throw std::invalid_argument("local stiffness: the displacement is not on a tensor grid of at least 2 x 2 points");
  const std::size_t nn = np / nt;
  const double dt = grid.t[1] - grid.t[0], dn = grid.n[nt] - grid.n[0];
  GridStrain e{std::vector<double>(np), std::vector<double>(np), std::vector<double>(np)};
  for (std::size_t j = 0; j < nn; ++j)
    for (std::size_t i = 0; i < nt; ++i) {
      const std::size_t p = j * nt + i;
      const double dut_dt = difference(u_t, j * nt, 1, i, nt, dt), dun_dn = difference(u_n, i, nt, j, nn, dn);
      const double dut_dn = difference(u_t, i, nt, j, nn, dn), dun_dt = difference(u_n, j * nt, 1, i, nt, dt);
      e.tt[p] = -dut_dt;
      e.nn[p] = -dun_dn;
      e.tn[p] = -(dut_dn + dun_dt);
    }
  return e;
}

std::vector<bool> band_points(const GridPoints& grid, const BandRegion& band) {
  std::vector<bool> in(grid.t.size());
  for (std::size_t p = 0; p < in.size(); ++p)
    in[p] = grid.n[p] >= band.n_min && grid.n[p] < band.n_max && std::abs(grid.t[p]) <= band.t_max &&
            std::hypot(grid.t[p], grid.n[p] - 1.0) >= band.exclude_radius;
  return in;
}

LocalStiffness fit_local_stiffness(const std::vector<ResponseFields>& responses, const std::vector<bool>& in) {
  // Unknowns c = (C00, C01, C02, C11, C12, C22); three equations per point.
  Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
  double yy = 0;
  LocalStiffness fit;
  for (const ResponseFields& r : responses)
    for (std::size_t p = 0; p < in.size(); ++p) {
      if (!in[p]) continue;
      const double e[3] = {r.strain.tt.at(p), r.strain.nn.at(p), r.strain.tn.at(p)};
      const double s[3] = {r.sigma_tt->at(p), r.sigma_nn->at(p), r.sigma_tn->at(p)};
      bool finite = true;
      for (int k = 0; k < 3; ++k) finite = finite && std::isfinite(e[k]) && std::isfinite(s[k]);
      if (!finite) continue;
      Eigen::Matrix<double, 3, 6> A;
      A << e[0], e[1], e[2], 0, 0, 0, 0, e[0], 0, e[1], e[2], 0, 0, 0, e[0], 0, e[1], e[2];
      const Eigen::Vector3d y(s[0], s[1], s[2]);
      normal += A.transpose() * A;
      rhs += A.transpose() * y;
      yy += y.squaredNorm();
      ++fit.points;
    }
  const Eigen::ColPivHouseholderQR<Eigen::Matrix<double, 6, 6>> qr(normal);
  if (fit.points == 0 || qr.rank() < 6)
    throw std::runtime_error("local stiffness: the strains of the band leave C undetermined (" +
                             std::to_string(fit.points) + " points; needs two or more independent responses)");
  const Eigen::Matrix<double, 6, 1> c = qr.solve(rhs);
  fit.C = {{{{c[0], c[1], c[2]}}, {{c[1], c[3], c[4]}}, {{c[2], c[4], c[5]}}}};
  // |y - A c|^2 = y.y - 2 c.(A^T y) + c.(A^T A) c
  const double rr = yy - 2 * c.dot(rhs) + c.dot(normal * c);
  fit.relative_residual = std::sqrt(std::max(0.0, rr) / yy);
  return fit;
}

OrthotropicReading nearest_orthotropic(const Matrix3& C_in) {
  const Eigen::Matrix3d C = to_eigen(C_in);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (C + C.transpose()));
  if (!(eig.eigenvalues().minCoeff() > 0)) throw std::runtime_error("local stiffness: C is not positive definite");
  const Eigen::Matrix3d S = C.inverse();
  // Axes are defined modulo 90 deg (a swap of 1 and 2): scan (-45, 45], then
  // refine the best step by golden sections.
  double best = -45, best_value = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= 900; ++k) {
    const double tau = -45 + 0.1 * k, v = coupling(S, tau);
    if (v < best_value) best_value = v, best = tau;
  }
  double a = best - 0.1, b = best + 0.1;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int k = 0; k < 60; ++k) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    if (coupling(S, x1) < coupling(S, x2))
      b = x2;
    else
      a = x1;
  }
  const double tau = 0.5 * (a + b);
  const Eigen::Matrix3d R = compliance_in_axes(S, tau);
  OrthotropicReading out;
  out.E1 = 1 / R(0, 0);
  const double E2 = 1 / R(1, 1), G = 1 / R(2, 2);
  const OrthotropicMaterial m{G * R(0, 0), E2 * R(0, 0), -R(0, 1) * E2, tau};
  if (m.E2_over_E1 > 1) out.E1 = E2;  // canonical() swaps the axes
  out.material = m.canonical();
  out.non_orthotropy = coupling(S, tau);
  return out;
}

EnsembleStiffness ensemble_stiffness(const std::vector<Matrix3>& per_packing) {
  const std::size_t N = per_packing.size();
  if (N == 0) throw std::invalid_argument("local stiffness: no packing to average");
  const auto mean_without = [&](std::size_t skip) {
    Matrix3 m{};
    const double count = double(skip < N ? N - 1 : N);
    for (std::size_t k = 0; k < N; ++k)
      if (k != skip)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) m[i][j] += per_packing[k][i][j] / count;
    return m;
  };
  EnsembleStiffness e;
  e.packings = N;
  e.C_mean = mean_without(N);
  e.reading = nearest_orthotropic(e.C_mean);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double var = 0;
      for (const Matrix3& c : per_packing) var += (c[i][j] - e.C_mean[i][j]) * (c[i][j] - e.C_mean[i][j]);
      e.C_error[i][j] = N > 1 ? std::sqrt(var / double(N - 1) / double(N)) : nan;
    }
  if (N == 1) {
    e.E1_error = e.G_over_E1_error = e.E2_over_E1_error = e.nu21_error = e.tau_deg_error = nan;
    return e;
  }
  double s[5] = {0, 0, 0, 0, 0};
  const OrthotropicMaterial& all = e.reading.material;
  for (std::size_t k = 0; k < N; ++k) {
    const OrthotropicReading r = nearest_orthotropic(mean_without(k));
    const double d[5] = {r.E1 - e.reading.E1, r.material.G_over_E1 - all.G_over_E1,
                         r.material.E2_over_E1 - all.E2_over_E1, r.material.nu21 - all.nu21,
                         reduce_axis_angle_deg(r.material.tau_deg - all.tau_deg)};
    for (int q = 0; q < 5; ++q) s[q] += d[q] * d[q];
  }
  const double f = double(N - 1) / double(N);
  e.E1_error = std::sqrt(f * s[0]);
  e.G_over_E1_error = std::sqrt(f * s[1]);
  e.E2_over_E1_error = std::sqrt(f * s[2]);
  e.nu21_error = std::sqrt(f * s[3]);
  e.tau_deg_error = std::sqrt(f * s[4]);
  return e;
}

GradedMaterial stacked_layers(const std::vector<double>& edges, const std::vector<OrthotropicReading>& bands) {
  if (bands.empty() || edges.size() != bands.size() + 1)
    throw std::invalid_argument("local stiffness: stacked layers need one more band edge than bands");
  std::vector<DepthModuli> layers;
  for (const auto& b : bands) layers.push_back(DepthModuli::of(b.material, b.E1));
  return GradedMaterial::layered(std::vector<double>(edges.begin() + 1, edges.end() - 1), layers);
}

OrthotropicReading less_kernel_bias(const OrthotropicReading& reading, const OrthotropicReading& control,
                                    const OrthotropicMaterial& fitted) {
  const OrthotropicMaterial& d = reading.material;
  const OrthotropicMaterial& c = control.material;
  OrthotropicReading out = reading;
  out.material = {d.G_over_E1 - (c.G_over_E1 - fitted.G_over_E1), d.E2_over_E1 * fitted.E2_over_E1 / c.E2_over_E1,
                  d.nu21 - (c.nu21 - fitted.nu21),
                  reduce_axis_angle_deg(d.tau_deg - reduce_axis_angle_deg(c.tau_deg - fitted.tau_deg))};
  out.E1 = reading.E1 / control.E1;
  return out;
}

}  // namespace granular::crosscheck
