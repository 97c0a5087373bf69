// The contact stiffness matrix of a packing in the harmonic approximation
// (derivation in dem/analysis/README.md, "The stiffness matrix").
// Degrees of freedom: (u_t, u_n, rotation) per mobile grain that has at least
// one contact; base grains are fixed.  Per contact, with n from i to j,
// t = n turned +90 deg and lever arms l_i, l_j to the contact point:
//   dn = (u_j - u_i).n,   s = (u_j - u_i).t - (l_i w_i + l_j w_j),
//   theta_r = w_j - w_i,  energy kn dn^2/2 + kt s^2/2 + kr theta_r^2/2,
// with the law's tangent stiffnesses at the contact's overlap
// (contact_stiffness(): constant for the linear laws, kn = 1.5 kn sqrt(R_eff delta)
// and kt = kt_over_kn kn for Hertz-Mindlin; kr only with rolling resistance).
// With prestress, the first-order change of the force directions and lever
// arms under the displacement (terms of relative size f / (kn r)).
#pragma once

#include "dem_core/packing.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <cstddef>
#include <vector>

namespace granular::dem {

struct StiffnessOptions {
  // Geometric (prestress) terms of the normal forces: -(fn/r) t t^T.
  bool prestress = false;
  // With prestress: also the terms of the tangential forces (rotation of ft
  // with the contact, change of the lever arms, and for Hertz-Mindlin the
  // growth of kt with the overlap, dft = ft ddelta / (2 delta)).  They make K
  // non-symmetric; the modes (a symmetric problem) always leave them out.
  bool tangential_prestress = true;
  // Contacts at the Coulomb threshold (|ft| >= (1 - sliding_tolerance) mu fn)
  // keep their tangential spring unless this is set (then they carry a fixed
  // ft: free slip to first order); likewise the rolling spring of contacts at
  // the rolling threshold (|mr| >= (1 - sliding_tolerance) mu_r R_eff fn).
  bool drop_sliding = false;
  double sliding_tolerance = 1e-6;

  bool symmetric() const { return !(prestress && tangential_prestress); }
};

// Contact frame: normal (nx, ny) from i to j, distance r, lever arms,
// overlap and effective radius R_i R_j / (R_i + R_j).
struct ContactGeometry {
  double nx = 1, ny = 0, r = 1, l_i = 0.5, l_j = 0.5, delta = 0, r_eff = 0.25;
  double tx() const { return -ny; }
  double ty() const { return nx; }
};
ContactGeometry contact_geometry(const Packing& packing, const Contact& contact);

bool is_sliding(const Contact& contact, const ContactLaw& law, double tolerance);
bool is_rolling(const Contact& contact, const ContactLaw& law, double r_eff, double tolerance);

// Tangent stiffness of one contact over (x_i, y_i, w_i, x_j, y_j, w_j): the
// generalised contact forces change by -block * dq.
using ContactBlock = Eigen::Matrix<double, 6, 6>;
ContactBlock contact_block(const ContactGeometry& geometry, const Contact& contact, const ContactLaw& law,
                           const StiffnessOptions& options);

// Which grains carry degrees of freedom: mobile grains with at least one contact.
class DofMap {
public:
  explicit DofMap(const Packing& packing);
  // First of the three dofs of grain g, or -1 when the grain has none.
  long first(std::size_t grain) const { return first_[grain]; }
  long size() const { return size_; }
  std::size_t grains_with_dofs() const { return static_cast<std::size_t>(size_ / 3); }

private:
  std::vector<long> first_;
  long size_ = 0;
};

Eigen::SparseMatrix<double> assemble_stiffness(const Packing& packing, const DofMap& dofs,
                                               const StiffnessOptions& options = {});

// Diagonal of the mass matrix: (m, m, I) per grain with dofs (I from the
// snapshot, m R^2 / 2 for a disc).
Eigen::VectorXd mass_diagonal(const Packing& packing, const DofMap& dofs);

}  // namespace granular::dem
