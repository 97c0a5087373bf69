#include "fem_models/graded_material.hpp"

#include "granular_io/profile.hpp"  // format_double

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granular {

DepthModuli DepthModuli::of(const OrthotropicMaterial& m, double E1) {
  return {E1, E1 * m.E2_over_E1, E1 * m.G_over_E1, m.nu21, m.tau_deg};
}

Matrix3 DepthModuli::stiffness_voigt() const {
  if (!(E1 > 0) || !std::isfinite(E1)) throw std::invalid_argument("E1 must be a positive number");
  Matrix3 c = material().stiffness_voigt();  // validates the ratios
  for (auto& row : c)
    for (double& v : row) v *= E1;
  return c;
}

GradedMaterial::GradedMaterial(Moduli moduli, std::vector<double> interfaces, std::string description)
    : moduli_(std::move(moduli)), interfaces_(std::move(interfaces)), description_(std::move(description)) {
  for (double n : interfaces_)
    if (!(n > 0 && n < 1)) throw std::invalid_argument("grading interfaces must lie in (0, 1), got " + format_double(n));
  std::sort(interfaces_.begin(), interfaces_.end());
}

GradedMaterial GradedMaterial::homogeneous(const OrthotropicMaterial& material) {
  const DepthModuli d = DepthModuli::of(material);
  GradedMaterial g([d](double) { return d; }, {}, "homogeneous " + material.describe());
  g.homogeneous_ = true;
  g.homogeneous_material_ = material;
  return g;
}

const OrthotropicMaterial& GradedMaterial::homogeneous_material() const {
  if (!homogeneous_) throw std::logic_error("grading '" + description_ + "' is not homogeneous");
  return homogeneous_material_;
}

GradedMaterial GradedMaterial::layered(const std::vector<double>& interfaces, const std::vector<DepthModuli>& moduli) {
  if (moduli.size() != interfaces.size() + 1) throw std::invalid_argument("layered grading: one more layer than interfaces");
  if (!std::is_sorted(interfaces.begin(), interfaces.end()))
    throw std::invalid_argument("layered grading: interfaces must increase from the base");
  std::string text = "layers";
  for (std::size_t i = 0; i < moduli.size(); ++i) {
    const DepthModuli& m = moduli[i];
    text += " [E1=" + format_double(m.E1) + " " + m.material().describe() + "]";
    if (i < interfaces.size()) text += " n=" + format_double(interfaces[i]);
  }
  auto at = [interfaces, moduli](double n) {
    const std::size_t i = std::size_t(std::upper_bound(interfaces.begin(), interfaces.end(), n) - interfaces.begin());
    return moduli[i];
  };
  return GradedMaterial(at, interfaces, text);
}

GradedMaterial GradedMaterial::surface_layer(const OrthotropicMaterial& bulk, double delta, double stiffness,
                                             double shear) {
  if (!(delta > 0 && delta < 1)) throw std::invalid_argument("surface layer thickness delta must be in (0, 1)");
  DepthModuli top = DepthModuli::of(bulk, stiffness);
  top.G *= shear;
  GradedMaterial g = layered({1.0 - delta}, {DepthModuli::of(bulk), top});
  g.description_ = "surface layer delta=" + format_double(delta) + " stiffness=" + format_double(stiffness) +
                   " shear=" + format_double(shear) + " on " + bulk.describe();
  return g;
}

namespace {
// m with E1, E2 and G times `factor` (its ratios, nu21 and tau kept).
DepthModuli stiffer(DepthModuli m, double factor) {
  m.E1 *= factor;
  m.E2 *= factor;
  m.G *= factor;
  return m;
}
}  // namespace

GradedMaterial GradedMaterial::power_law(const OrthotropicMaterial& bulk, double exponent, double d0) {
  if (!(d0 > 0) || !std::isfinite(exponent)) throw std::invalid_argument("power law: d0 must be > 0, exponent finite");
  const DepthModuli b = DepthModuli::of(bulk);
  auto at = [b, exponent, d0](double n) {
    return stiffer(b, std::pow((1.0 - n + d0) / (1.0 + d0), exponent));
  };
  return GradedMaterial(at, {},
                        "power law exponent=" + format_double(exponent) + " d0=" + format_double(d0) + " on " +
                            bulk.describe());
}

GradedMaterial GradedMaterial::following_profile(const OrthotropicMaterial& bulk, const HeightProfile& x,
                                                 double exponent) {
  if (!std::isfinite(exponent)) throw std::invalid_argument("grading following a profile: the exponent must be finite");
  for (double v : x.values())
    if (!(v > 0)) throw std::invalid_argument("grading following '" + x.name() + "': its values must be positive");
  const DepthModuli b = DepthModuli::of(bulk);
  auto at = [b, x, mean = x.layer_mean(), exponent](double n) {
    return stiffer(b, std::pow(x.at(n) / mean, exponent));
  };
  return GradedMaterial(at, {},
                        "moduli as (" + x.describe() + " / mean)^" + format_double(exponent) + " on " + bulk.describe());
}

namespace {
// m with its anisotropy a = ln(E1/E2) times `factor`; sqrt(E1 E2), G and
// sqrt(nu12 nu21) kept: the twin (E1, E2 swapped, tau + 90) of m gives the
// twin of the result.
DepthModuli with_anisotropy_times(DepthModuli m, double factor) {
  const double a0 = std::log(m.E1 / m.E2), a = a0 * factor, mean = std::sqrt(m.E1 * m.E2);
  m.E1 = mean * std::exp(a / 2);
  m.E2 = mean * std::exp(-a / 2);
  m.nu21 *= std::exp((a0 - a) / 2);
  return m;
}
}  // namespace

GradedMaterial GradedMaterial::graded_anisotropy(const GradedMaterial& base, double surface_anisotropy_ratio) {
  if (!std::isfinite(surface_anisotropy_ratio)) throw std::invalid_argument("graded anisotropy: the ratio must be finite");
  if (surface_anisotropy_ratio == 1) return base;
  // A base whose moduli scale together keeps its scale at each height.
  auto at = [moduli = base.moduli_, q = surface_anisotropy_ratio](double n) {
    return with_anisotropy_times(moduli(n), 1 + (q - 1) * n);
  };
  return GradedMaterial(at, base.interfaces_,
                        "anisotropy ln(E1/E2) times " + format_double(surface_anisotropy_ratio) + " at the surface, " +
                            base.describe());
}

namespace {
// The anisotropy a2 and the axis theta2 (deg) of the fabric moments <cos 2a>, <sin 2a>.
struct Fabric {
  double a2, theta2_deg;
};
Fabric fabric_of(double c2, double s2) { return {2 * std::hypot(c2, s2), 0.5 * std::atan2(s2, c2) * 180 / M_PI}; }
}  // namespace

GradedMaterial GradedMaterial::following_fabric(const OrthotropicMaterial& bulk, const HeightProfile& c2,
                                                const HeightProfile& s2, double anisotropy_exponent, double axis_weight) {
  if (!std::isfinite(anisotropy_exponent) || !std::isfinite(axis_weight))
    throw std::invalid_argument("grading following the fabric: the exponent and the axis weight must be finite");
  const Fabric mean = fabric_of(c2.layer_mean(), s2.layer_mean());
  if (!(mean.a2 > 0)) throw std::invalid_argument("grading following the fabric: the layer's fabric is isotropic");
  const DepthModuli b = DepthModuli::of(bulk);
  auto at = [b, c2, s2, mean, anisotropy_exponent, axis_weight](double n) {
    const Fabric here = fabric_of(c2.at(n), s2.at(n));
    DepthModuli m = with_anisotropy_times(b, std::pow(here.a2 / mean.a2, anisotropy_exponent));
    m.tau_deg += axis_weight * std::remainder(here.theta2_deg - mean.theta2_deg, 180.0);
    return m;
  };
  return GradedMaterial(at, {},
                        "anisotropy as (a2 / mean)^" + format_double(anisotropy_exponent) + ", axis " +
                            format_double(axis_weight) + " theta2 of fabric (" + c2.describe() + ", " + s2.describe() +
                            ") on " + bulk.describe());
}

GradedMaterial GradedMaterial::surface_skin(const OrthotropicMaterial& bulk, double delta, double anisotropy_ratio,
                                            double rotation_deg) {
  if (!(delta > 0 && delta < 1)) throw std::invalid_argument("surface skin thickness delta must be in (0, 1)");
  if (!std::isfinite(anisotropy_ratio) || !std::isfinite(rotation_deg))
    throw std::invalid_argument("surface skin: the anisotropy ratio and the rotation must be finite");
  DepthModuli skin = with_anisotropy_times(DepthModuli::of(bulk), anisotropy_ratio);
  skin.tau_deg += rotation_deg;
  GradedMaterial g = layered({1.0 - delta}, {DepthModuli::of(bulk), skin});
  g.description_ = "surface skin delta=" + format_double(delta) + " anisotropy times " + format_double(anisotropy_ratio) +
                   " axis turned by " + format_double(rotation_deg) + " deg on " + bulk.describe();
  return g;
}

GradedMaterial GradedMaterial::rotated(const GradedMaterial& base, double surface_rotation_deg) {
  if (!std::isfinite(surface_rotation_deg)) throw std::invalid_argument("rotated grading: the rotation must be finite");
  if (surface_rotation_deg == 0) return base;
  auto at = [moduli = base.moduli_, surface_rotation_deg](double n) {
    DepthModuli m = moduli(n);
    m.tau_deg += surface_rotation_deg * n;
    return m;
  };
  return GradedMaterial(at, base.interfaces_,
                        "axis turned by " + format_double(surface_rotation_deg) + " deg at the surface, " + base.describe());
}

void GradedMaterial::validate() const {
  if (homogeneous_) return homogeneous_material_.validate();
  std::vector<double> heights;
  for (int i = 0; i <= 1000; ++i) heights.push_back(i / 1000.0);
  for (double n : interfaces_) heights.insert(heights.end(), {n * (1 - 1e-9), n * (1 + 1e-9)});
  for (double n : heights) {
    try {
      moduli_(n).stiffness_voigt();
    } catch (const std::exception& e) {
      throw std::invalid_argument("grading '" + description_ + "' at n/h = " + format_double(n) + ": " + e.what());
    }
  }
}

}  // namespace granular
