#include "fit_core/fit_models.hpp"

#include "fem_models/spectral_layer.hpp"
#include "granular_io/command_line.hpp"
#ifdef GRANULAR_FIT_WITH_FE
#include "fem_fe/fe_layer.hpp"
#endif

#include <stdexcept>

namespace granular {

bool fe_model_available() {
#ifdef GRANULAR_FIT_WITH_FE
  return true;
#else
  return false;
#endif
}

LayerModelFactory layer_model_factory(const std::string& name) {
  if (name == "spectral")
    return [](const LayerGeometry& g) -> std::unique_ptr<LayerModel> { return std::make_unique<SpectralLayer>(g); };
  if (name == "fem") {
#ifdef GRANULAR_FIT_WITH_FE
    // Default options: the mesh adapts to the first material it sees, then
    // stays fixed, so the model is a smooth function of the parameters.
    return [](const LayerGeometry& g) -> std::unique_ptr<LayerModel> {
      return std::make_unique<FiniteElementLayer>(g);
    };
#else
    throw std::invalid_argument("model 'fem' needs the deal.II build (configure with -DGRANULAR_WITH_DEALII=ON)");
#endif
  }
  throw std::invalid_argument("unknown model '" + name + "' (spectral or fem)");
}

int run_fit_program(const std::string& program, int argc, char** argv, const std::function<int()>& body) {
#ifdef GRANULAR_FIT_WITH_FE
  MpiSession mpi(argc, argv);
#else
  (void)argc, (void)argv;
#endif
  return run_main(program, body);
}

}  // namespace granular
