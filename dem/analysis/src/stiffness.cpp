#include "dem_analysis/stiffness.hpp"

#include "dem_core/contact_forces.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace granular::dem {

ContactGeometry contact_geometry(const Packing& packing, const Contact& contact) {
  const Grain& a = packing.grains.at(static_cast<std::size_t>(contact.i));
  const Grain& b = packing.grains.at(static_cast<std::size_t>(contact.j));
  const double dx = periodic_dx(b.x - a.x, packing.width), dy = b.y - a.y;
  ContactGeometry g;
  g.r = std::hypot(dx, dy);
  if (!(g.r > 0)) throw std::runtime_error("contact " + std::to_string(a.id) + "-" + std::to_string(b.id) +
                                           ": grains at the same position");
  g.nx = dx / g.r;
  g.ny = dy / g.r;
  g.delta = a.radius + b.radius - g.r;
  g.l_i = a.radius - 0.5 * g.delta;
  g.l_j = b.radius - 0.5 * g.delta;
  g.r_eff = a.radius * b.radius / (a.radius + b.radius);
  return g;
}

bool is_sliding(const Contact& contact, const ContactLaw& law, double tolerance) {
  return contact.fn > 0 && std::abs(contact.ft) >= (1 - tolerance) * law.mu * contact.fn;
}

bool is_rolling(const Contact& contact, const ContactLaw& law, double r_eff, double tolerance) {
  return contact.fn > 0 && std::abs(contact.mr) >= (1 - tolerance) * rolling_torque_limit(law, r_eff, contact.fn);
}

ContactBlock contact_block(const ContactGeometry& g, const Contact& c, const ContactLaw& law,
                           const StiffnessOptions& options) {
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  const double tx = g.tx(), ty = g.ty();
  // dn = b_n.dq, s = b_t.dq, t.(u_j - u_i) = g_t.dq
  Vec6 b_n, b_t, g_t, b_r, torque_rows;
  b_n << -g.nx, -g.ny, 0, g.nx, g.ny, 0;
  b_t << -tx, -ty, -g.l_i, tx, ty, -g.l_j;
  g_t << -tx, -ty, 0, tx, ty, 0;
  b_r << 0, 0, -1, 0, 0, 1;
  torque_rows << 0, 0, 1, 0, 0, 1;
  const ContactStiffness s = contact_stiffness(law, g.delta, g.r_eff, c.ft);
  const bool tangential_spring = !(options.drop_sliding && is_sliding(c, law, options.sliding_tolerance));
  ContactBlock k = s.kn * b_n * b_n.transpose();
  if (tangential_spring) k += s.kt * b_t * b_t.transpose();
  if (s.kr > 0 && !(options.drop_sliding && is_rolling(c, law, g.r_eff, options.sliding_tolerance)))
    k += s.kr * b_r * b_r.transpose();
  if (options.prestress) {
    // The normal force turns with the contact: dF_j = (fn/r) t (t.du).
    k -= (c.fn / g.r) * g_t * g_t.transpose();
    if (options.tangential_prestress) {
      // ft turns with the contact, dF_j = -(ft/r) n (t.du), and both lever
      // arms grow by dn/2: dT_i = dT_j = -(ft/2) dn.
      k += (c.ft / g.r) * b_n * g_t.transpose();
      k += (0.5 * c.ft) * torque_rows * b_n.transpose();
      // Mindlin: ft = -kt(delta) xi changes with the overlap, ddelta = -dn.
      if (tangential_spring && s.dft_ddelta != 0) k += s.dft_ddelta * b_t * b_n.transpose();
    }
  }
  return k;
}

DofMap::DofMap(const Packing& packing) : first_(packing.grains.size(), -1) {
  std::vector<char> touched(packing.grains.size(), 0);
  for (const Contact& c : packing.contacts) {
    if (c.i < 0 || c.j < 0 || static_cast<std::size_t>(c.i) >= touched.size() ||
        static_cast<std::size_t>(c.j) >= touched.size() || c.i == c.j)
      throw std::runtime_error("contact with invalid grain indices " + std::to_string(c.i) + ", " +
                               std::to_string(c.j));
    touched[static_cast<std::size_t>(c.i)] = touched[static_cast<std::size_t>(c.j)] = 1;
  }
  for (std::size_t g = 0; g < packing.grains.size(); ++g)
    if (!packing.grains[g].fixed && touched[g]) {
      first_[g] = size_;
      size_ += 3;
    }
}

Eigen::SparseMatrix<double> assemble_stiffness(const Packing& packing, const DofMap& dofs,
                                               const StiffnessOptions& options) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(packing.contacts.size() * 36);
  for (const Contact& c : packing.contacts) {
    const ContactBlock k = contact_block(contact_geometry(packing, c), c, packing.law, options);
    const long base[2] = {dofs.first(static_cast<std::size_t>(c.i)), dofs.first(static_cast<std::size_t>(c.j))};
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        if (base[a] < 0 || base[b] < 0) continue;
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q) entries.emplace_back(base[a] + p, base[b] + q, k(3 * a + p, 3 * b + q));
      }
  }
  Eigen::SparseMatrix<double> K(dofs.size(), dofs.size());
  K.setFromTriplets(entries.begin(), entries.end());
  return K;
}

Eigen::VectorXd mass_diagonal(const Packing& packing, const DofMap& dofs) {
  Eigen::VectorXd m(dofs.size());
  for (std::size_t g = 0; g < packing.grains.size(); ++g) {
    const long d = dofs.first(g);
    if (d < 0) continue;
    const Grain& grain = packing.grains[g];
    if (!(grain.mass > 0) || !(grain.inertia > 0))
      throw std::runtime_error("grain " + std::to_string(grain.id) + ": mass and moment of inertia must be positive");
    m[d] = m[d + 1] = grain.mass;
    m[d + 2] = grain.inertia;
  }
  return m;
}

}  // namespace granular::dem
