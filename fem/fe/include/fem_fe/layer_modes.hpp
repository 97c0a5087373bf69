// Vibration modes of the continuum layer: K u = omega^2 M u on the same
// domain and boundary conditions as FiniteElementLayer (base clamped, surface
// free, sides periodic), uniform mesh of Q_p elements, the lowest modes by
// shift-invert Lanczos (ARPACK through deal.II, UMFPACK for K^-1).  Units:
// h = 1, E1 = 1, density 1, so omega is in sqrt(E1 / (rho h^2)).  Plain C++
// header (pimpl).
#pragma once

#include "fem_fe/fe_layer.hpp"  // FieldSample
#include "fem_models/layer_model.hpp"

#include <memory>
#include <vector>

namespace granular {

struct ModeOptions {
  unsigned degree = 2;              // Q_degree Lagrange elements
  unsigned coarse_cells_per_h = 4;  // as FiniteElementOptions, then refined uniformly
  unsigned refinements = 1;         // uniform refinements of the coarse mesh
  bool periodic = true;             // false: free lateral sides
  double tolerance = 1e-10;         // ARPACK's relative accuracy of the eigenvalues
};

struct ModeStatistics {
  unsigned long n_dofs = 0, n_cells = 0;
  double setup_seconds = 0;   // mesh, dofs, constraints, K and M
  double solve_seconds = 0;   // factorisation of K and the Lanczos iteration
};

class LayerModes {
public:
  // Throws std::invalid_argument for a bad geometry or options (the load
  // width of the geometry plays no part).
  explicit LayerModes(const LayerGeometry& geometry, const ModeOptions& options = {});
  ~LayerModes();
  LayerModes(const LayerModes&) = delete;
  LayerModes& operator=(const LayerModes&) = delete;

  // The `count` lowest angular frequencies, ascending (validates the material).
  std::vector<double> solve(const OrthotropicMaterial& material, unsigned count);
  // Displacement of mode k (0-based, of the last solve) at the points of a
  // Gauss rule of `points` per direction in every cell, normalised to
  // integral |u|^2 = 1 (density 1); the stress entries are zero.
  std::vector<FieldSample> shape_samples(unsigned k, unsigned points) const;
  const ModeStatistics& statistics() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granular
