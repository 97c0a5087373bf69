// Read-only view of the last solve of a FiniteElementLayer, for the
// translation units beside fe_layer.cc that post-process it (fe_fields.cc).
#pragma once

#include "fem_fe/fe_layer.hpp"

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/trilinos_vector.h>

#include <array>

namespace granular {

struct FiniteElementLayer::SolutionView {
  const dealii::DoFHandler<2>& dof;
  const dealii::FESystem<2>& fe;
  const dealii::Mapping<2>& mapping;
  // Responses to the unit loads F = -n (theta = 0) and F = +t (theta = 90), ghosted.
  std::array<const dealii::TrilinosWrappers::MPI::Vector*, 2> solution;
  const GradedMaterial& material;  // of the last solve: moduli at the height n/h
  bool serial;
};

}  // namespace granular
