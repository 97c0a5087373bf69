// The contact law of a packing: which law (by name) and its parameters.
// Laws (dem/README.md "Contact laws"; one class each in dem_core/laws/):
//  - linear:         fn = kn delta - gamma_n v_n; ft = -kt xi - gamma_t v_t, |ft| <= mu fn
//  - linear-rolling: linear, plus a rolling spring-dashpot M_r = -kr theta_r - gamma_r w_r,
//                    |M_r| <= mu_r R_eff fn (Estrada, Taboada, Radjai, PRE 78, 021301, 2008)
//  - hertz-mindlin:  fn = kn sqrt(R_eff) delta^1.5 - gamma_n(delta) v_n (Tsuji damping),
//                    kt(delta) = kt_over_kn dfn/ddelta (Mindlin), |ft| <= mu fn
// The header keys written by write_law() are the one record of the law in
// every output (snapshots, profiles, ensemble fingerprints).
#pragma once

#include "granular_io/profile.hpp"

#include <stdexcept>
#include <string>

namespace granular::dem {

enum class LawKind { linear, linear_rolling, hertz_mindlin };

struct ContactLaw {
  LawKind kind = LawKind::linear;
  // linear, linear-rolling: normal stiffness, <m> g / <d>.
  // hertz-mindlin: the Hertz constant (4/3) E*, fn = kn sqrt(R_eff) delta^1.5.
  double kn = 1e4;
  double kt_over_kn = 0.75;  // tangential / normal (tangent) stiffness
  double mu = 0.5;           // Coulomb friction coefficient
  double restitution = 0.5;  // normal restitution of the lightest pair (sets gamma_n)
  // Tangential damping ratio: gamma_t = 2 zeta_t sqrt(m_eff kt).
  double tangential_damping = 0;
  // linear-rolling only.
  double rolling_friction = 0.1;   // mu_r: |M_r| <= mu_r R_eff fn
  double rolling_stiffness = 1.0;  // kr = rolling_stiffness kn R_eff^2 (torque per radian)
  double rolling_damping = 0;      // zeta_r: gamma_r = 2 zeta_r sqrt(I_eff kr)
  double kt() const { return kt_over_kn * kn; }
};

const std::string& law_name(LawKind kind);
// Throws std::invalid_argument listing the known names.
LawKind parse_law(const std::string& name);
// A non-physical parameter: its header key and the condition it breaks.
class InvalidLaw : public std::invalid_argument {
public:
  InvalidLaw(const ContactLaw& law, std::string key, std::string condition);
  std::string key, condition;
};
// Throws InvalidLaw for the first non-physical parameter.
void validate(const ContactLaw& law);

// Header keys of the law: contact_law and the parameters the law uses.
void write_law(Header& header, const ContactLaw& law);
// Inverse of write_law; a header without contact_law is the linear law
// (files written before the law was a choice), its tangential damping 0.
// Throws std::runtime_error naming the missing or bad key.
ContactLaw read_law(const Header& header);
// Whether a header key belongs to some law (contact_law and every parameter key).
bool is_law_key(const std::string& key);

// Tangent stiffness of one contact of overlap delta (> 0) and effective
// radius R_eff, carrying the tangential force ft: fn, ft, M_r change by
// dfn = kn ddelta, dft = -kt ds + dft_ddelta ddelta, dM_r = -kr dtheta_r.
struct ContactStiffness {
  double kn = 0, kt = 0, kr = 0;
  double dft_ddelta = 0;  // Mindlin: kt grows with the overlap (0 for the linear laws)
};
ContactStiffness contact_stiffness(const ContactLaw& law, double delta, double r_eff, double ft);
// Largest rolling torque of a contact (0 for laws without rolling resistance).
double rolling_torque_limit(const ContactLaw& law, double r_eff, double fn);

}  // namespace granular::dem
