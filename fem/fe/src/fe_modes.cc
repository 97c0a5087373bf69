// deal.II implementation of LayerModes: uniform mesh -> dofs + constraints
// (clamp, periodicity) -> K (material) and M (unit density) with the
// constraints condensed -> ARPACK shift-invert about 0 with K^-1 by UMFPACK.
// The constrained rows keep a diagonal in K and get none in M: their
// eigenvalues are infinite, the far end of the shift-invert spectrum, so no
// spurious mode reaches the lowest ones.
#include "fem_fe/layer_modes.hpp"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/arpack_solver.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <numeric>
#include <stdexcept>

namespace granular {

using namespace dealii;

namespace {

constexpr types::boundary_id left_id = 0, right_id = 1, base_id = 2;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

struct LayerModes::Impl {
  LayerGeometry geometry;
  ModeOptions options;
  ModeStatistics stats;
  Triangulation<2> tria;
  FESystem<2> fe;
  DoFHandler<2> dof;
  MappingQ1<2> mapping;
  AffineConstraints<double> constraints;
  SparsityPattern pattern;
  SparseMatrix<double> K, M;
  std::vector<Vector<double>> vectors;  // of the last solve, constraints distributed

  Impl(const LayerGeometry& g, const ModeOptions& o) : geometry(g), options(o), fe(FE_Q<2>(std::max(1u, o.degree)), 2) {
    if (!(geometry.width_over_h > 0) || !std::isfinite(geometry.width_over_h))
      throw std::invalid_argument("width L/h must be a positive number");
    if (options.degree < 1 || options.degree > 6) throw std::invalid_argument("element degree must be in 1..6");
    if (options.coarse_cells_per_h < 1) throw std::invalid_argument("coarse_cells_per_h must be >= 1");
    if (options.refinements > 8) throw std::invalid_argument("at most 8 uniform refinements");
    if (!(options.tolerance > 0 && options.tolerance < 1)) throw std::invalid_argument("tolerance must be in (0, 1)");
    const auto start = std::chrono::steady_clock::now();
    const double L = geometry.width_over_h;
    const unsigned n_n = options.coarse_cells_per_h;
    const unsigned n_t = std::max(2u, unsigned(std::lround(L * n_n)));
    GridGenerator::subdivided_hyper_rectangle(tria, {n_t, n_n}, Point<2>(-L / 2, 0.0), Point<2>(L / 2, 1.0), true);
    tria.refine_global(options.refinements);
    dof.reinit(tria);
    dof.distribute_dofs(fe);
    DoFTools::make_zero_boundary_constraints(dof, base_id, constraints);
    if (options.periodic) DoFTools::make_periodicity_constraints(dof, left_id, right_id, 0, constraints);
    constraints.close();
    DynamicSparsityPattern dsp(dof.n_dofs());
    DoFTools::make_sparsity_pattern(dof, dsp, constraints, false);
    pattern.copy_from(dsp);
    M.reinit(pattern);
    assemble_mass();
    stats.n_dofs = dof.n_dofs();
    stats.n_cells = tria.n_active_cells();
    stats.setup_seconds = seconds_since(start);
  }

  void assemble_mass() {
    const QGauss<2> rule(options.degree + 1);
    FEValues<2> fv(mapping, fe, rule, update_values | update_JxW_values);
    const unsigned n = fe.n_dofs_per_cell();
    FullMatrix<double> local(n, n);
    std::vector<types::global_dof_index> dofs(n);
    for (const auto& cell : dof.active_cell_iterators()) {
      fv.reinit(cell);
      local = 0;
      for (unsigned q = 0; q < rule.size(); ++q)
        for (unsigned i = 0; i < n; ++i)
          for (unsigned j = 0; j < n; ++j)
            if (fe.system_to_component_index(i).first == fe.system_to_component_index(j).first)
              local(i, j) += fv.shape_value(i, q) * fv.shape_value(j, q) * fv.JxW(q);
      cell->get_dof_indices(dofs);
      constraints.distribute_local_to_global(local, dofs, M);
    }
    for (types::global_dof_index i = 0; i < dof.n_dofs(); ++i)
      if (constraints.is_constrained(i)) M.set(i, i, 0.0);
  }

  void assemble_stiffness(const Matrix3& D) {
    const auto start = std::chrono::steady_clock::now();
    K.reinit(pattern);
    const QGauss<2> rule(options.degree + 1);
    FEValues<2> fv(mapping, fe, rule, update_gradients | update_JxW_values);
    const FEValuesExtractors::Vector u(0);
    const unsigned n = fe.n_dofs_per_cell();
    FullMatrix<double> local(n, n);
    std::vector<types::global_dof_index> dofs(n);
    std::vector<std::array<double, 3>> strain(n);  // Voigt [e_tt, e_nn, 2 e_tn] of each shape function
    for (const auto& cell : dof.active_cell_iterators()) {
      fv.reinit(cell);
      local = 0;
      for (unsigned q = 0; q < rule.size(); ++q) {
        for (unsigned i = 0; i < n; ++i) {
          const SymmetricTensor<2, 2> e = fv[u].symmetric_gradient(i, q);
          strain[i] = {{e[0][0], e[1][1], 2 * e[0][1]}};
        }
        for (unsigned i = 0; i < n; ++i)
          for (unsigned j = 0; j < n; ++j) {
            double s = 0;
            for (unsigned a = 0; a < 3; ++a)
              for (unsigned b = 0; b < 3; ++b) s += strain[i][a] * D[a][b] * strain[j][b];
            local(i, j) += s * fv.JxW(q);
          }
      }
      cell->get_dof_indices(dofs);
      constraints.distribute_local_to_global(local, dofs, K);
    }
    stats.setup_seconds += seconds_since(start);
  }

  std::vector<double> solve(const OrthotropicMaterial& material, unsigned count) {
    material.validate();
    const unsigned free_dofs = unsigned(dof.n_dofs() - constraints.n_constraints());
    if (count < 1 || count + 2 >= free_dofs) throw std::invalid_argument("mode count must be in 1 .. dofs - 3");
    assemble_stiffness(material.stiffness_voigt());
    const auto start = std::chrono::steady_clock::now();
    SparseDirectUMFPACK inverse;
    inverse.initialize(K);
    // Lanczos basis of 2 count + 2 vectors (ARPACK's advice: at least 2 nev).
    const unsigned basis = std::min(free_dofs - 1, 2 * count + 2);
    SolverControl control(std::max(1000u, 50 * count), options.tolerance);
    ArpackSolver::AdditionalData data(basis, ArpackSolver::largest_magnitude, true);
    ArpackSolver arpack(control, data);
    std::vector<std::complex<double>> lambda(count);
    std::vector<Vector<double>> x(count, Vector<double>(dof.n_dofs()));
    // A start vector inside the free space: ARPACK's random one has
    // components on the constrained dofs, outside M's range.
    Vector<double> start_vector(dof.n_dofs());
    for (types::global_dof_index i = 0; i < dof.n_dofs(); ++i)
      start_vector[i] = constraints.is_constrained(i) ? 0.0 : 1.0 + 0.5 * std::sin(0.7 * double(i));
    arpack.set_initial_vector(start_vector);
    arpack.solve(K, M, inverse, lambda, x, count);
    stats.solve_seconds = seconds_since(start);
    std::vector<unsigned> order(count);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](unsigned a, unsigned b) { return lambda[a].real() < lambda[b].real(); });
    std::vector<double> omega;
    vectors.clear();
    for (unsigned k : order) {
      omega.push_back(std::sqrt(std::max(0.0, lambda[k].real())));
      constraints.distribute(x[k]);
      const double norm = std::sqrt(M.matrix_norm_square(x[k]));
      x[k] /= norm;
      vectors.push_back(x[k]);
    }
    return omega;
  }
};

LayerModes::LayerModes(const LayerGeometry& geometry, const ModeOptions& options)
    : impl_(std::make_unique<Impl>(geometry, options)) {}

LayerModes::~LayerModes() = default;

std::vector<double> LayerModes::solve(const OrthotropicMaterial& material, unsigned count) {
  return impl_->solve(material, count);
}

std::vector<FieldSample> LayerModes::shape_samples(unsigned k, unsigned points) const {
  const auto& im = *impl_;
  if (k >= im.vectors.size()) throw std::invalid_argument("mode index beyond the modes of the last solve");
  if (points < 1 || points > 20) throw std::invalid_argument("mode samples need 1 to 20 points per direction");
  const QGauss<2> rule(points);
  FEValues<2> fv(im.mapping, im.fe, rule, update_values | update_quadrature_points | update_JxW_values);
  const FEValuesExtractors::Vector u_ext(0);
  std::vector<Tensor<1, 2>> u(rule.size());
  std::vector<FieldSample> out;
  out.reserve(im.tria.n_active_cells() * rule.size());
  for (const auto& cell : im.dof.active_cell_iterators()) {
    fv.reinit(cell);
    fv[u_ext].get_function_values(im.vectors[k], u);
    for (unsigned q = 0; q < rule.size(); ++q) {
      FieldSample s;
      s.t = fv.quadrature_point(q)[0];
      s.n = fv.quadrature_point(q)[1];
      s.weight = fv.JxW(q);
      s.u_t = u[q][0];
      s.u_n = u[q][1];
      out.push_back(s);
    }
  }
  return out;
}

const ModeStatistics& LayerModes::statistics() const { return impl_->stats; }

}  // namespace granular
