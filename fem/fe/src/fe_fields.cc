// FiniteElementLayer::field_samples: the displacement and stress of the last
// solve at the Gauss points of every cell, with their weights.
#include "fe_view.hpp"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include <cmath>
#include <stdexcept>

namespace granular {

using namespace dealii;

std::vector<FieldSample> FiniteElementLayer::field_samples(double theta_deg, unsigned points) const {
  const SolutionView v = view();
  if (!v.serial) throw std::logic_error("fem: field samples are serial only");
  if (points < 1 || points > 20) throw std::invalid_argument("fem: field samples need 1 to 20 points per direction");
  const double theta = theta_deg * 3.14159265358979323846 / 180.0, weight[2] = {std::cos(theta), std::sin(theta)};
  const QGauss<2> rule(points);
  FEValues<2> fv(v.mapping, v.fe, rule, update_values | update_gradients | update_quadrature_points | update_JxW_values);
  const FEValuesExtractors::Vector u_ext(0);
  std::vector<Tensor<1, 2>> u[2]{std::vector<Tensor<1, 2>>(rule.size()), std::vector<Tensor<1, 2>>(rule.size())};
  std::vector<Tensor<2, 2>> g[2]{std::vector<Tensor<2, 2>>(rule.size()), std::vector<Tensor<2, 2>>(rule.size())};
  std::vector<FieldSample> out;
  out.reserve(v.dof.get_triangulation().n_active_cells() * rule.size());
  for (const auto& cell : v.dof.active_cell_iterators()) {
    fv.reinit(cell);
    for (unsigned r = 0; r < 2; ++r) {
      fv[u_ext].get_function_values(*v.solution[r], u[r]);
      fv[u_ext].get_function_gradients(*v.solution[r], g[r]);
    }
    for (unsigned q = 0; q < rule.size(); ++q) {
      const Tensor<1, 2> uq = weight[0] * u[0][q] + weight[1] * u[1][q];
      const Tensor<2, 2> gq = weight[0] * g[0][q] + weight[1] * g[1][q];
      const double eps[3] = {gq[0][0], gq[1][1], gq[0][1] + gq[1][0]};
      const Matrix3 D = v.material.at(fv.quadrature_point(q)[1]).stiffness_voigt();
      double sigma[3] = {0, 0, 0};
      for (unsigned a = 0; a < 3; ++a)
        for (unsigned b = 0; b < 3; ++b) sigma[a] -= D[a][b] * eps[b];  // granular sign
      FieldSample s;
      s.t = fv.quadrature_point(q)[0];
      s.n = fv.quadrature_point(q)[1];
      s.weight = fv.JxW(q);
      s.u_t = uq[0];
      s.u_n = uq[1];
      s.stress = {sigma[0], sigma[1], sigma[2]};
      out.push_back(s);
    }
  }
  return out;
}

}  // namespace granular
