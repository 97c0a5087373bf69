#include "dem_analysis/linear_response.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>

#include <cmath>
#include <stdexcept>
#include <string>

namespace granular::dem {

namespace {

// Relative residual above which the solution of K u = F is not trusted: a
// singular K (floppy mode reached by the load) gives garbage, not an error.
constexpr double kResidualTolerance = 1e-8;

template <class Solver>
Eigen::VectorXd solve_with(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& F) {
  Solver solver;
  solver.compute(K);
  if (solver.info() != Eigen::Success) throw std::runtime_error("stiffness matrix factorisation failed (singular)");
  Eigen::VectorXd u = solver.solve(F);
  if (solver.info() != Eigen::Success || !u.allFinite())
    throw std::runtime_error("stiffness matrix is singular: the load excites a floppy mode");
  return u;
}

}  // namespace

Eigen::VectorXd solve_stiffness(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& F, bool symmetric) {
  Eigen::VectorXd u = symmetric ? solve_with<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(K, F)
                                : solve_with<Eigen::SparseLU<Eigen::SparseMatrix<double>>>(K, F);
  const double residual = (K * u - F).norm();
  if (!(residual <= kResidualTolerance * F.norm()))
    throw std::runtime_error("stiffness matrix is singular: the load excites a floppy mode (relative residual " +
                             std::to_string(residual / F.norm()) + ")");
  return u;
}

LinearResponse linear_response(const Packing& packing, std::size_t loaded_grain, double Fx, double Fy,
                               const StiffnessOptions& options) {
  if (loaded_grain >= packing.grains.size())
    throw std::invalid_argument("loaded grain index " + std::to_string(loaded_grain) + " out of range");
  if (!std::isfinite(Fx) || !std::isfinite(Fy)) throw std::invalid_argument("overload force is not finite");
  const DofMap dofs(packing);
  const long loaded = dofs.first(loaded_grain);
  if (loaded < 0)
    throw std::invalid_argument("loaded grain " + std::to_string(packing.grains[loaded_grain].id) +
                                (packing.grains[loaded_grain].fixed ? " is a fixed base grain" : " has no contact"));

  Eigen::VectorXd F = Eigen::VectorXd::Zero(dofs.size());
  F[loaded] = Fx;
  F[loaded + 1] = Fy;
  const Eigen::VectorXd u = solve_stiffness(assemble_stiffness(packing, dofs, options), F, options.symmetric());

  const std::size_t n = packing.grains.size();
  LinearResponse out;
  out.ux.assign(n, 0.0);
  out.uy.assign(n, 0.0);
  out.urot.assign(n, 0.0);
  out.base_fx.assign(n, 0.0);
  out.base_fy.assign(n, 0.0);
  for (std::size_t g = 0; g < n; ++g)
    if (const long d = dofs.first(g); d >= 0) {
      out.ux[g] = u[d];
      out.uy[g] = u[d + 1];
      out.urot[g] = u[d + 2];
    }

  out.dfn.reserve(packing.contacts.size());
  out.dft.reserve(packing.contacts.size());
  const ContactLaw& law = packing.law;
  for (const Contact& c : packing.contacts) {
    const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
    const ContactGeometry geo = contact_geometry(packing, c);
    Eigen::Matrix<double, 6, 1> dq;
    dq << out.ux[i], out.uy[i], out.urot[i], out.ux[j], out.uy[j], out.urot[j];
    const double dn = geo.nx * (dq[3] - dq[0]) + geo.ny * (dq[4] - dq[1]);
    const double s = geo.tx() * (dq[3] - dq[0]) + geo.ty() * (dq[4] - dq[1]) - geo.l_i * dq[2] - geo.l_j * dq[5];
    const bool spring = !(options.drop_sliding && is_sliding(c, law, options.sliding_tolerance));
    const ContactStiffness k = contact_stiffness(law, geo.delta, geo.r_eff, c.ft);
    out.dfn.push_back(-k.kn * dn);
    out.dft.push_back(spring ? -k.kt * s : 0.0);
    const bool base_i = packing.grains[i].fixed, base_j = packing.grains[j].fixed;
    if (base_i == base_j) continue;  // mobile-mobile, or base-base (no change)
    const Eigen::Matrix<double, 6, 1> dQ = -contact_block(geo, c, law, options) * dq;
    const std::size_t b = base_i ? i : j;
    const int row = base_i ? 0 : 3;
    out.base_fx[b] += dQ[row];
    out.base_fy[b] += dQ[row + 1];
  }
  return out;
}

}  // namespace granular::dem
