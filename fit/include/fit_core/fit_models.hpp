// The forward models the fit can use, by name: "spectral" (exact periodic
// layer, fem_models) always; "fem" (deal.II FE layer, fem_fe) when the
// project is built with deal.II.
#pragma once

#include "fit_core/misfit.hpp"

#include <functional>
#include <string>

namespace granular {

bool fe_model_available();
// Throws std::invalid_argument for an unknown name, or "fem" without deal.II.
LayerModelFactory layer_model_factory(const std::string& name);

// main() of a program that may solve the FE model: the FE's MPI session (in
// the deal.II build) for the whole run around run_main(program, body), which
// turns an exception into one line on stderr and the exit code.
int run_fit_program(const std::string& program, int argc, char** argv, const std::function<int()>& body);

}  // namespace granular
