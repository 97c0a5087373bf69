// A layer whose orthotropic moduli vary with the height n/h above the clamped
// base (0 at the base, 1 at the loaded surface): the DEM layer is not
// homogeneous (Z falls near the free surface, the first rows above the rough
// base have their own fabric).  Plain C++; the finite-element layer is the
// model that solves it (fem_fe), by evaluating the moduli at its quadrature
// points.
#pragma once

#include "fem_models/height_profile.hpp"
#include "fem_models/layer_model.hpp"
#include "fem_models/orthotropic.hpp"

#include <functional>
#include <string>
#include <vector>

namespace granular {

// The moduli at one height: E1, E2 and G in units of a reference modulus (the
// base tractions of a force depend on their ratios and how they vary, not on
// their scale), nu21 and tau as in OrthotropicMaterial.
struct DepthModuli {
  double E1 = 1, E2 = 1, G = 0.5 / 1.3, nu21 = 0.3, tau_deg = 0;

  static DepthModuli of(const OrthotropicMaterial& m, double E1 = 1.0);
  OrthotropicMaterial material() const { return {G / E1, E2 / E1, nu21, tau_deg}; }
  // Voigt stiffness in the (t, n) frame, units of the reference modulus.
  // Throws std::invalid_argument if E1 <= 0 or the ratios are not admissible.
  Matrix3 stiffness_voigt() const;
};

class GradedMaterial {
public:
  using Moduli = std::function<DepthModuli(double n_over_h)>;

  // `moduli` at heights in [0, 1]; `interfaces`: heights in (0, 1) where they
  // jump (the FE quadrature is split there, so a step is integrated exactly);
  // `description` names the grading uniquely: it is its identity (caches).
  GradedMaterial(Moduli moduli, std::vector<double> interfaces, std::string description);

  static GradedMaterial homogeneous(const OrthotropicMaterial& material);
  // Layers stacked from the base: moduli[0] below interfaces[0], moduli[i] on
  // (interfaces[i-1], interfaces[i]), the last one up to the surface.
  static GradedMaterial layered(const std::vector<double>& interfaces, const std::vector<DepthModuli>& moduli);
  // `bulk` (E1 = 1) below the height 1 - delta, the bulk moduli E1, E2, G times
  // `stiffness` and G times `shear` more above it (nu21 and tau unchanged).
  static GradedMaterial surface_layer(const OrthotropicMaterial& bulk, double delta, double stiffness,
                                      double shear = 1.0);
  // `bulk` with E1, E2, G times ((d + d0) / (1 + d0))^exponent, d = 1 - n the
  // depth below the surface: a power law of the depth (the pressure grows like
  // d), regularised at the surface by d0 > 0, equal to `bulk` at the base.
  static GradedMaterial power_law(const OrthotropicMaterial& bulk, double exponent, double d0);
  // `base` with its anisotropy a = ln(E1/E2) times 1 + (q - 1) n/h at every
  // height, q = surface_anisotropy_ratio: the base's at n = 0, q times it at
  // the surface (0: isotropic, < 0: the stiff axis turned by 90 deg);
  // sqrt(E1 E2), G, tau and sqrt(nu12 nu21) the base's at every height, so the
  // twin bulk (E1 and E2 swapped, tau + 90) gives the same layer; `base`
  // itself for q = 1.
  static GradedMaterial graded_anisotropy(const GradedMaterial& base, double surface_anisotropy_ratio);
  // `bulk` below the height 1 - delta; above it a skin of the bulk's moduli
  // with ln(E1/E2) times `anisotropy_ratio` (sqrt(E1 E2), G and sqrt(nu12
  // nu21) kept, as in graded_anisotropy) and its axis turned by
  // `rotation_deg`: the DEM's top row has a contact fabric of its own
  // (data/README.md, "the contact fabric versus height").
  static GradedMaterial surface_skin(const OrthotropicMaterial& bulk, double delta, double anisotropy_ratio,
                                     double rotation_deg);
  // `bulk` with E1, E2, G times (x(n) / <x>)^exponent, <x> the layer mean
  // of the measured profile x: the stiffness follows a quantity measured in
  // the DEM layer (e.g. the contacts' mobilisation: contacts near the
  // Coulomb threshold slide under a response) as a power of it; the bulk is
  // the layer where x is its mean, and exponent 0 the homogeneous layer.
  // Throws std::invalid_argument unless x is positive at every point.
  static GradedMaterial following_profile(const OrthotropicMaterial& bulk, const HeightProfile& x, double exponent);
  // `bulk` whose anisotropy and axis follow the contact fabric measured by
  // height, <cos 2a> and <sin 2a> of the contact normals a (from n toward +t,
  // as tau): a2 = 2 |(c2, s2)| and theta2 = atan2(s2, c2) / 2 at each height,
  // <a2> and <theta2> those of the layer-mean moments.  ln(E1/E2) is the
  // bulk's times (a2(n) / <a2>)^anisotropy_exponent (sqrt(E1 E2), G and
  // sqrt(nu12 nu21) kept, as in graded_anisotropy) and tau is the bulk's plus
  // axis_weight (theta2(n) - <theta2>), the difference taken in (-90, 90].
  // (0, 0) is the homogeneous layer; (1, 1) an anisotropy proportional to
  // the fabric's, with its axis turning as the contacts' does.
  static GradedMaterial following_fabric(const OrthotropicMaterial& bulk, const HeightProfile& c2, const HeightProfile& s2,
                                         double anisotropy_exponent, double axis_weight);
  // `base` with its orthotropic axis turned by surface_rotation_deg * n/h: tau
  // unchanged at the base, turned by surface_rotation_deg at the surface (the
  // fabric of the surface rows need not be the bulk's); `base` itself for 0.
  static GradedMaterial rotated(const GradedMaterial& base, double surface_rotation_deg);

  DepthModuli at(double n_over_h) const { return moduli_(n_over_h); }
  const std::vector<double>& interfaces() const { return interfaces_; }
  bool is_homogeneous() const { return homogeneous_; }  // made by homogeneous()
  const OrthotropicMaterial& homogeneous_material() const;  // throws std::logic_error unless is_homogeneous()
  const std::string& describe() const { return description_; }
  // Throws std::invalid_argument naming the height where the moduli are not
  // admissible (checked on 1001 heights and on both sides of each interface).
  void validate() const;

private:
  Moduli moduli_;
  std::vector<double> interfaces_;
  std::string description_;
  bool homogeneous_ = false;
  OrthotropicMaterial homogeneous_material_;
};

// A layer model that also solves graded materials (the FE layer).
class GradedLayerModel : public LayerModel {
public:
  using LayerModel::base_response;
  virtual BaseResponse base_response(const GradedMaterial& material, const std::vector<double>& t_over_h) = 0;
};

}  // namespace granular
