#include "base_trace.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace granular {

namespace {

// Lagrange basis polynomial j through the nodes xi, at x.
double lagrange(const std::vector<double>& xi, std::size_t j, double x) {
  double v = 1.0;
  for (std::size_t k = 0; k < xi.size(); ++k)
    if (k != j) v *= (x - xi[k]) / (xi[j] - xi[k]);
  return v;
}

}  // namespace

struct BaseTrace::Factor {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
};

BaseTrace::BaseTrace() = default;
BaseTrace::~BaseTrace() = default;
BaseTrace::BaseTrace(BaseTrace&&) noexcept = default;
BaseTrace& BaseTrace::operator=(BaseTrace&&) noexcept = default;

void BaseTrace::build(std::vector<BaseFace> faces, double period, const std::vector<double>& quad_points,
                      const std::vector<double>& quad_weights) {
  if (faces.empty()) throw std::logic_error("base trace: no base faces");
  period_ = period;
  quad_points_ = quad_points;
  quad_weights_ = quad_weights;
  std::sort(faces.begin(), faces.end(), [](const BaseFace& a, const BaseFace& b) { return a.x0 < b.x0; });
  std::map<long, std::size_t> node_of_dof;
  dof_t_.clear();
  dof_n_.clear();
  faces_.clear();
  for (const auto& f : faces) {
    Face face{f.x0, f.x1, f.xi, {}};
    for (std::size_t i = 0; i < f.xi.size(); ++i) {
      auto [it, inserted] = node_of_dof.emplace(f.dof_t[i], dof_t_.size());
      if (inserted) {
        dof_t_.push_back(f.dof_t[i]);
        dof_n_.push_back(f.dof_n[i]);
      }
      face.node.push_back(it->second);
    }
    faces_.push_back(std::move(face));
  }
  std::vector<Eigen::Triplet<double>> entries;
  for (const auto& f : faces_)
    for (std::size_t q = 0; q < quad_points_.size(); ++q) {
      const double w = quad_weights_[q] * (f.x1 - f.x0);
      for (std::size_t i = 0; i < f.xi.size(); ++i)
        for (std::size_t j = 0; j < f.xi.size(); ++j)
          entries.emplace_back(f.node[i], f.node[j],
                               w * lagrange(f.xi, i, quad_points_[q]) * lagrange(f.xi, j, quad_points_[q]));
    }
  Eigen::SparseMatrix<double> mass(n_nodes(), n_nodes());
  mass.setFromTriplets(entries.begin(), entries.end());
  factor_ = std::make_unique<Factor>();
  factor_->ldlt.compute(mass);
  if (factor_->ldlt.info() != Eigen::Success) throw std::runtime_error("base trace: singular base mass matrix");
}

std::vector<double> BaseTrace::density(const std::vector<double>& nodal_force) const {
  const Eigen::Map<const Eigen::VectorXd> r(nodal_force.data(), Eigen::Index(nodal_force.size()));
  const Eigen::VectorXd g = factor_->ldlt.solve(r);
  return std::vector<double>(g.data(), g.data() + g.size());
}

double BaseTrace::value(const Face& face, const std::vector<double>& nodal_values, double x) const {
  const double u = (x - face.x0) / (face.x1 - face.x0);
  double v = 0;
  for (std::size_t i = 0; i < face.xi.size(); ++i) v += nodal_values[face.node[i]] * lagrange(face.xi, i, u);
  return v;
}

std::vector<double> BaseTrace::evaluate(const std::vector<double>& nodal_values, const std::vector<double>& t) const {
  std::vector<double> out(t.size(), 0.0);
  for (std::size_t k = 0; k < t.size(); ++k) {
    double x = t[k];
    if (period_ > 0) x -= period_ * std::floor(x / period_ + 0.5);  // into [-L/2, L/2)
    auto it = std::upper_bound(faces_.begin(), faces_.end(), x, [](double v, const Face& f) { return v < f.x0; });
    if (it == faces_.begin()) continue;
    --it;
    if (x > it->x1 * (1 + 1e-14) + 1e-14) continue;  // off the base (wide domain)
    out[k] = value(*it, nodal_values, x);
  }
  return out;
}

double BaseTrace::integral(const std::vector<double>& nodal_values) const {
  double sum = 0;
  for (const auto& f : faces_)
    for (std::size_t q = 0; q < quad_points_.size(); ++q)
      sum += quad_weights_[q] * (f.x1 - f.x0) * value(f, nodal_values, f.x0 + (f.x1 - f.x0) * quad_points_[q]);
  return sum;
}

}  // namespace granular
