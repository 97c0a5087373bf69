#include "crosscheck_core/comparison.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace granular::crosscheck {

SmoothedFields smooth_samples(const std::vector<FieldSample>& samples, const GridPoints& grid,
                              const FieldKernel& kernel) {
  // The kernel factorises and the grid is a tensor grid: every field is
  // Gt diag(w f) Gn^T, one matrix product for the six fields and the mass.
  const std::size_t np = grid.t.size(), nt = grid.nt;
  if (grid.n.size() != np || nt == 0 || np % nt != 0) throw std::invalid_argument("crosscheck: not a tensor grid");
  const std::size_t nn = np / nt;
  const Eigen::Index S = Eigen::Index(samples.size());
  Eigen::MatrixXd Gt(Eigen::Index(nt), S), W(S, Eigen::Index(6 * nn));
  for (Eigen::Index s = 0; s < S; ++s) {
    const FieldSample& q = samples[std::size_t(s)];
    for (std::size_t i = 0; i < nt; ++i) Gt(Eigen::Index(i), s) = kernel.along_t(grid.t[i] - q.t);
    const double values[6] = {1.0, q.u_t, q.u_n, q.stress.tt, q.stress.nn, q.stress.tn};
    for (std::size_t j = 0; j < nn; ++j) {
      const double g = q.weight * kernel.along_n(grid.n[j * nt] - q.n);
      for (int f = 0; f < 6; ++f) W(s, Eigen::Index(f * nn + j)) = g * values[f];
    }
  }
  const Eigen::MatrixXd R = Gt * W;
  SmoothedFields out;
  std::vector<double>* fields[6] = {nullptr, &out.u_t, &out.u_n, &out.tt, &out.nn, &out.tn};
  for (int f = 1; f < 6; ++f) fields[f]->resize(np);
  for (std::size_t j = 0; j < nn; ++j)
    for (std::size_t i = 0; i < nt; ++i) {
      const std::size_t p = j * nt + i;
      if (std::abs(grid.t[p] - grid.t[i]) > 1e-12 || std::abs(grid.n[p] - grid.n[j * nt]) > 1e-12)
        throw std::invalid_argument("crosscheck: not a tensor grid");
      const double mass = R(Eigen::Index(i), Eigen::Index(j));
      for (int f = 1; f < 6; ++f) {
        const double v = R(Eigen::Index(i), Eigen::Index(f * nn + j));
        (*fields[f])[p] = f <= 2 ? (mass > 0 ? v / mass : std::numeric_limits<double>::quiet_NaN()) : v;
      }
    }
  return out;
}

std::vector<bool> displacement_region(const GridPoints& grid, double exclude_radius, double n_min, double n_max,
                                      const std::vector<double>& dem_u_t) {
  std::vector<bool> in(grid.t.size());
  for (std::size_t p = 0; p < in.size(); ++p)
    in[p] = grid.n[p] >= n_min && grid.n[p] <= n_max && std::hypot(grid.t[p], grid.n[p] - 1.0) >= exclude_radius &&
            std::isfinite(dem_u_t.at(p));
  return in;
}

ModulusFit fit_modulus(const std::vector<DisplacementPair>& responses, const std::vector<bool>& region) {
  double ff = 0, fd = 0, dd = 0;
  ModulusFit fit;
  for (const auto& r : responses)
    for (std::size_t p = 0; p < region.size(); ++p) {
      if (!region[p]) continue;
      const double ft = (*r.fe_t)[p], fn = (*r.fe_n)[p], dt = (*r.dem_t)[p], dn = (*r.dem_n)[p];
      ff += ft * ft + fn * fn;
      fd += ft * dt + fn * dn;
      dd += dt * dt + dn * dn;
      ++fit.points;
    }
  if (fit.points == 0 || !(fd > 0)) throw std::runtime_error("crosscheck: no displacement to fit E1/kn to");
  const double a = fd / ff;  // kn / E1
  fit.E1_over_kn = 1 / a;
  fit.relative_residual = std::sqrt(std::max(0.0, dd - 2 * a * fd + a * a * ff) / dd);
  return fit;
}

std::vector<double> depth_cut(const GridPoints& grid, const std::vector<double>& field, double cut) {
  const std::size_t nt = grid.nt, rows = grid.t.size() / nt;
  if (rows < 2) throw std::invalid_argument("crosscheck: the grid has fewer than two rows");
  std::size_t j = 0;
  while (j + 2 < rows && grid.n[(j + 1) * nt] < cut) ++j;
  const double n0 = grid.n[j * nt], n1 = grid.n[(j + 1) * nt];
  if (cut < n0 - 1e-12 || cut > n1 + 1e-12) throw std::invalid_argument("crosscheck: depth cut outside the grid");
  const double x = (cut - n0) / (n1 - n0);
  std::vector<double> out(nt);
  for (std::size_t i = 0; i < nt; ++i) out[i] = (1 - x) * field[j * nt + i] + x * field[(j + 1) * nt + i];
  return out;
}

double relative_l2(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
  double diff = 0, norm = 0;
  for (std::size_t c = 0; c < a.size(); ++c)
    for (std::size_t i = 0; i < a[c].size(); ++i) {
      diff += (a[c][i] - b[c][i]) * (a[c][i] - b[c][i]);
      norm += b[c][i] * b[c][i];
    }
  return std::sqrt(diff / norm);
}

double captured_fraction(const std::vector<double>& a_t, const std::vector<double>& a_n,
                         const std::vector<std::vector<double>>& b_t, const std::vector<std::vector<double>>& b_n,
                         const std::vector<bool>& region) {
  std::vector<std::size_t> idx;
  for (std::size_t p = 0; p < region.size(); ++p)
    if (region[p]) idx.push_back(p);
  const Eigen::Index m = Eigen::Index(2 * idx.size()), k = Eigen::Index(b_t.size());
  Eigen::MatrixXd B(m, k);
  Eigen::VectorXd a(m);
  for (std::size_t r = 0; r < idx.size(); ++r) {
    a[2 * r] = a_t[idx[r]];
    a[2 * r + 1] = a_n[idx[r]];
    for (Eigen::Index c = 0; c < k; ++c) {
      B(2 * r, c) = b_t[c][idx[r]];
      B(2 * r + 1, c) = b_n[c][idx[r]];
    }
  }
  const Eigen::VectorXd x = B.colPivHouseholderQr().solve(a);
  return (B * x).squaredNorm() / a.squaredNorm();
}

double mode_overlap(const std::vector<double>& a_t, const std::vector<double>& a_n, const std::vector<double>& b_t,
                    const std::vector<double>& b_n, const std::vector<bool>& region) {
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t p = 0; p < region.size(); ++p) {
    if (!region[p]) continue;
    ab += a_t[p] * b_t[p] + a_n[p] * b_n[p];
    aa += a_t[p] * a_t[p] + a_n[p] * a_n[p];
    bb += b_t[p] * b_t[p] + b_n[p] * b_n[p];
  }
  return ab * ab / (aa * bb);
}

}  // namespace granular::crosscheck
