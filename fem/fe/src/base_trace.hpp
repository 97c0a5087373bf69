// The finite-element space restricted to the base n = 0: continuous piecewise
// Lagrange polynomials on the base faces.  Turns the reaction forces of the
// clamped dofs into a traction density by the L2 projection M g = R (M the
// base mass matrix), so that the integral of g equals the sum of the
// reactions exactly: the sum rules hold to round-off.  Plain C++ (Eigen).
#pragma once

#include <memory>
#include <vector>

namespace granular {

struct BaseFace {
  double x0 = 0, x1 = 0;            // t range of the face
  std::vector<double> xi;           // unit coordinates of its nodes, in [0, 1]
  std::vector<long> dof_t, dof_n;   // global dofs of those nodes (periodic images folded)
};

class BaseTrace {
public:
  BaseTrace();
  ~BaseTrace();
  BaseTrace(BaseTrace&&) noexcept;
  BaseTrace& operator=(BaseTrace&&) noexcept;

  // period > 0: t wraps into [-period/2, period/2); 0: values vanish off the faces.
  // (quad_points, quad_weights): a rule on [0, 1] exact for the mass matrix.
  void build(std::vector<BaseFace> faces, double period, const std::vector<double>& quad_points,
             const std::vector<double>& quad_weights);
  std::size_t n_nodes() const { return dof_t_.size(); }
  const std::vector<long>& dofs(unsigned component) const { return component == 0 ? dof_t_ : dof_n_; }

  // Nodal values of the density whose moments against the basis are `nodal_force`.
  std::vector<double> density(const std::vector<double>& nodal_force) const;
  std::vector<double> evaluate(const std::vector<double>& nodal_values, const std::vector<double>& t) const;
  double integral(const std::vector<double>& nodal_values) const;

private:
  struct Face {
    double x0, x1;
    std::vector<double> xi;
    std::vector<std::size_t> node;
  };
  double value(const Face& face, const std::vector<double>& nodal_values, double x) const;

  std::vector<Face> faces_;  // sorted by x0
  std::vector<long> dof_t_, dof_n_;
  double period_ = 0;
  std::vector<double> quad_points_, quad_weights_;
  struct Factor;
  std::unique_ptr<Factor> factor_;
};

}  // namespace granular
