// bench_fit: evaluations, forward-model time per evaluation and total time of
// a 4-parameter fit of three theta profiles (synthetic, GG-like material),
// with the spectral model, spectral search + FE polish, and FE alone; and the
// graded fit (surface layer, 6 parameters, FE) of profiles of a graded layer.
#include "granular_io/command_line.hpp"
#include "fit_core/fit_models.hpp"
#include "fit_core/graded_fit.hpp"
#include "fit_core/orthotropic_fit.hpp"
#include "fit_core/synthetic_profiles.hpp"
#ifdef GRANULAR_FIT_WITH_FE
#include "fem_fe/fe_layer.hpp"
#endif

#include <cstdio>
#include <sys/resource.h>
#include <iostream>

using namespace granular;

namespace {

double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) + 1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

void print(const char* label, const FitResult& r, const OrthotropicMaterial& truth, double cpu) {
  std::printf("%-16s %6zu evaluations  %8.3f ms/evaluation (model)  total %7.3f s wall, %7.3f s cpu  chi2/dof %.3f\n",
              label, r.evaluations, 1e3 * r.model_seconds / double(r.evaluations), r.seconds, cpu, r.chi2_per_dof);
  const Parameters p = parameters_of(r.material), t = parameters_of(truth);
  for (int a = 0; a < 4; ++a)
    std::printf("  %-11s fit %9.5f +- %8.5f   true %9.5f   (%+.2f sigma)\n", parameter_names[a], p[a],
                r.uncertainty.error[a], t[a], (p[a] - t[a]) / r.uncertainty.error[a]);
  if (r.has_surrogate)
    std::printf("  spectral optimum: %s\n", r.surrogate_optimum.describe().c_str());
}

// Fits with these options (with a surrogate: search on it, then refine on misfit) and prints
// the result with its CPU time.
FitResult timed_fit(const char* label, const FitOptions& options, const OrthotropicMaterial& truth,
                    ProfileMisfit& misfit, ProfileMisfit* surrogate = nullptr) {
  const double cpu = cpu_seconds();
  const FitResult r = surrogate ? OrthotropicFit(options).fit(misfit, *surrogate) : OrthotropicFit(options).fit(misfit);
  print(label, r, truth, cpu_seconds() - cpu);
  return r;
}

// One Levenberg-Marquardt search from the best of 16 screened materials: the
// search that FE alone can afford (orthofit --model fem).
FitOptions single_local_search(FitOptions options) {
  options.local_search = FitOptions::LocalSearch::levenberg_marquardt;
  options.n_starts = 1;
  options.n_screen = 16;
  return options;
}

#ifdef GRANULAR_FIT_WITH_FE
// Homogeneous fit (spectral search + FE refinement), then the graded fit from
// its optimum: what `orthofit --model graded` does.
void bench_graded(SyntheticProfileOptions o, const FitOptions& options, const std::string& command) {
  const double delta = 0.12, stiffness = 0.4;
  LayerGeometry geometry;
  geometry.width_over_h = o.width_over_h;
  FiniteElementLayer generator(geometry);
  const GradedMaterial grading = GradedMaterial::surface_layer(o.material, delta, stiffness);
  const ProfileSet data(make_synthetic_profiles(generator, grading, o, command), {"theta-60", "theta+0", "theta+60"});
  ProfileMisfit fem(data, layer_model_factory("fem")), spectral(data, layer_model_factory("spectral"));
  const double cpu = cpu_seconds();
  const FitResult h = OrthotropicFit(options).fit(fem, spectral);
  const GradedFitResult g = GradedFit(GradingFamily::named("surface"), options).fit(fem, h.material);
  std::printf("graded (surface) %6zu fem evaluations  %8.3f s/evaluation (model)  total %7.3f s wall (%.3f homogeneous), "
              "%7.3f s cpu  chi2/dof %.3f (homogeneous %.3f)\n",
              g.evaluations, g.model_seconds / double(g.evaluations), h.seconds + g.seconds, h.seconds,
              cpu_seconds() - cpu, g.chi2_per_dof, h.chi2_per_dof);
  const std::vector<double> truth{o.material.G_over_E1, o.material.E2_over_E1, o.material.nu21, o.material.tau_deg,
                                  delta, stiffness};
  for (std::size_t a = 0; a < g.parameters.size(); ++a)
    std::printf("  %-11s fit %9.5f +- %8.5f   true %9.5f   (%+.2f sigma)\n", g.parameter_names[a].c_str(),
                g.parameters[a], g.errors[a], truth[a], (g.parameters[a] - truth[a]) / g.errors[a]);
}
#endif

}  // namespace

int main(int argc, char** argv) {
  return run_fit_program("bench_fit", argc, argv, [&] {
    bool skip_fe_only = false, skip_graded = false;
    SyntheticProfileOptions o;
    CommandLine cli("bench_fit", "Times the orthotropic fit of three synthetic theta profiles (-60, 0, 60 deg).");
    cli.flag("skip-fe-only", "do not run the FE-only fit", skip_fe_only);
    cli.flag("skip-graded", "do not run the graded fit", skip_graded);
    cli.option("seed", "seed of the synthetic noise and of the search", o.seed);
    if (!cli.parse(argc, argv)) return 0;
    LayerGeometry geometry;
    geometry.width_over_h = o.width_over_h;
    const std::string source = fe_model_available() ? "fem" : "spectral";
    auto generator = layer_model_factory(source)(geometry);
    const auto profiles = make_synthetic_profiles(*generator, o, cli.invocation());
    const ProfileSet data(profiles, {"theta-60", "theta+0", "theta+60"});
    std::printf("data: %s synthetic, %zu points, true %s\n", source.c_str(), data.n_points(),
                o.material.describe().c_str());
    FitOptions options;
    options.seed = o.seed;
    {
      ProfileMisfit spectral(data, layer_model_factory("spectral"));
      timed_fit("spectral", options, o.material, spectral);
      ProfileMisfit spectral_lm(data, layer_model_factory("spectral"));
      timed_fit("spectral (LM)", single_local_search(options), o.material, spectral_lm);
    }
    if (fe_model_available()) {
      ProfileMisfit fem(data, layer_model_factory("fem")), spectral(data, layer_model_factory("spectral"));
      const FitResult r = timed_fit("spectral+fem", options, o.material, fem, &spectral);
      std::printf("  of which fem: %zu evaluations, %.3f s in the model (the first one adapts the mesh)\n",
                  fem.evaluations(), fem.model_seconds());
      // Re-solves on the adapted mesh: the cost of one more FE evaluation.
      const double before = fem.model_seconds();
      OrthotropicMaterial nearby = r.material;
      nearby.G_over_E1 *= 1.001;  // not the cached end point
      fem.chi2(nearby);
      std::printf("  one fem evaluation on the adapted mesh: %.3f s\n", fem.model_seconds() - before);
      if (!skip_fe_only) {
        ProfileMisfit fem_only(data, layer_model_factory("fem"));
        timed_fit("fem only", single_local_search(options), o.material, fem_only);
      }
#ifdef GRANULAR_FIT_WITH_FE
      if (!skip_graded) bench_graded(o, options, cli.invocation());
#endif
    }
    return 0;
  });
}
