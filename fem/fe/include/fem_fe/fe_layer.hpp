// The finite-element model of record of the layer: 2D linear elasticity on
// -L/2 < t < L/2, 0 < n < h (h = 1), base clamped, unit force on the free
// surface at t = 0, lateral sides periodic (default) or free on a wide domain;
// homogeneous or graded in n (moduli evaluated at the quadrature points).
// deal.II stays behind the pimpl: this header is plain C++.
#pragma once

#include "fem_models/graded_material.hpp"
#include "fem_models/halfspace.hpp"  // PlaneStress
#include "fem_models/layer_model.hpp"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace granular {

struct FiniteElementOptions {
  enum class Solver { automatic, direct, cg_amg };  // automatic: direct in serial, CG+AMG under MPI

  unsigned degree = 2;                 // Q_degree Lagrange elements
  unsigned coarse_cells_per_h = 4;     // initial mesh: this many square-ish cells per h, both ways
  unsigned max_adaptive_cycles = 12;   // Kelly-driven refinement cycles at most
  double refine_fraction = 0.3;        // fraction of cells refined per cycle
  // Kelly indicator times (cell size)^size_weight (negative: the degree).  The
  // base tractions see local errors through a smooth dual weight ~ h^p, so the
  // non-converging energy at the point force must not take all the refinement.
  double size_weight = -1;
  double profile_tolerance = 5e-4;     // stop when the base profile moves less than this * peak
  unsigned probe_points = 141;         // base points used for the convergence test
  bool periodic = true;                // false: free lateral sides (wide-domain mode)
  Solver solver = Solver::automatic;
  double cg_tolerance = 1e-12;         // relative residual of CG
  bool verbose = false;                // progress lines on stderr (rank 0)
  bool distributed = false;            // true: MPI_COMM_WORLD with a distributed mesh
};

struct FiniteElementStatistics {
  unsigned long n_dofs = 0, n_cells = 0;
  unsigned cycles = 0;                 // adaptive cycles done on the current mesh
  double setup_seconds = 0;            // dofs, constraints, sparsity, elementary parts (last mesh)
  double assembly_seconds = 0;         // material combination + global assembly (last solve)
  double solve_seconds = 0;            // factorisation / AMG setup + both solves (last solve)
  unsigned cg_iterations = 0;          // both responses, last solve (0 for the direct solver)
  std::string solver;                  // "umfpack" or "cg+amg"
};

// Initialises MPI for the program's lifetime if nobody did (deal.II, p4est and
// Trilinos need it); use once at the top of main().
class MpiSession {
public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  static int rank();  // in MPI_COMM_WORLD
  static int size();

private:
  bool owner_ = false;
};

// The solution at one quadrature point of the mesh with its integration
// weight: sum_q weight_q f(q) integrates f over the layer.  Units: t, n in h,
// displacement in F0/E1, stress in F0/h (granular sign, see PlaneStress).
struct FieldSample {
  double t = 0, n = 0, weight = 0;
  double u_t = 0, u_n = 0;
  PlaneStress stress;
};

class FiniteElementLayer : public GradedLayerModel {
public:
  // Throws std::invalid_argument for a bad geometry or options.
  FiniteElementLayer(const LayerGeometry& geometry, const FiniteElementOptions& options = {});
  ~FiniteElementLayer() override;
  FiniteElementLayer(const FiniteElementLayer&) = delete;
  FiniteElementLayer& operator=(const FiniteElementLayer&) = delete;

  // The first call adapts the mesh to this material (cycles until the base
  // profile converges); later calls re-solve on the same mesh (cheap).  The
  // material is validated before any mesh is built.
  BaseResponse base_response(const OrthotropicMaterial& material, const std::vector<double>& t_over_h) override;
  // Moduli varying with n/h.  A homogeneous grading costs what the material
  // does (cell matrices per refinement level); any other is integrated with
  // its moduli at the quadrature points, split at its interfaces, once per
  // (level, row of cells) since all cells of a row see the same heights.
  BaseResponse base_response(const GradedMaterial& material, const std::vector<double>& t_over_h) override;
  std::string name() const override { return "fem"; }

  // Rebuilds the mesh: coarse mesh refined uniformly `levels` times, no adaptivity.
  void use_uniform_mesh(unsigned levels);
  // Drops the mesh: the next base_response adapts again.
  void reset_mesh();

  // Integrals of the base traction densities (exact FE integrals, not
  // samples) of the last solve: {nn_normal, tn_normal, nn_tangential, tn_tangential}.
  std::array<double, 4> base_integrals() const;
  // Stress of the last solve at (t/h, n/h) for the force at theta, granular
  // sign (compression positive, see PlaneStress), sigma h / F0.  Serial only.
  PlaneStress stress(double theta_deg, double t_over_h, double n_over_h) const;
  // Displacement and stress of the last solve at theta, VTU for ParaView.
  void write_vtu(const std::string& path, double theta_deg) const;
  // Displacement and stress of the last solve at theta at the points of a
  // Gauss rule of `points` per direction in every cell: integrals of the
  // fields against a kernel (crosscheck's coarse graining).  Serial only.
  std::vector<FieldSample> field_samples(double theta_deg, unsigned points) const;

  const FiniteElementStatistics& statistics() const;
  const FiniteElementOptions& options() const;
  const LayerGeometry& geometry() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  struct SolutionView;  // read-only deal.II view of the last solve (src/fe_view.hpp)
  SolutionView view() const;
};

// A grading given by five expressions of the height n (n/h: 0 at the base, 1
// at the surface) for E1, E2, G (units of a reference modulus), nu21 and tau
// (deg), in deal.II's FunctionParser syntax (muParser: + - * / ^, exp, log,
// tanh, if(cond, a, b), ...; the constant pi).  `interfaces`: heights where
// the expressions jump (integrated exactly).  Throws std::invalid_argument
// naming the expression that does not parse.
GradedMaterial graded_material_from_expressions(const std::array<std::string, 5>& expressions,
                                                const std::vector<double>& interfaces = {});

}  // namespace granular
