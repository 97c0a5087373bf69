#include "dem_core/contact_law.hpp"

#include "dem_core/contact_laws.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace granular::dem {

namespace {

const std::string law_names[] = {"linear", "linear-rolling", "hertz-mindlin"};
const LawKind law_kinds[] = {LawKind::linear, LawKind::linear_rolling, LawKind::hertz_mindlin};

// Parameter keys: those of every law, then those of the rolling resistance.
const char* const common_keys[] = {"kn", "kt_over_kn", "mu", "restitution", "tangential_damping"};
const char* const rolling_keys[] = {"rolling_friction", "rolling_stiffness", "rolling_damping"};

double* field(ContactLaw& law, const std::string& key) {
  if (key == "kn") return &law.kn;
  if (key == "kt_over_kn") return &law.kt_over_kn;
  if (key == "mu") return &law.mu;
  if (key == "restitution") return &law.restitution;
  if (key == "tangential_damping") return &law.tangential_damping;
  if (key == "rolling_friction") return &law.rolling_friction;
  if (key == "rolling_stiffness") return &law.rolling_stiffness;
  if (key == "rolling_damping") return &law.rolling_damping;
  return nullptr;
}

bool has_rolling(LawKind kind) { return kind == LawKind::linear_rolling; }

}  // namespace

const std::string& law_name(LawKind kind) {
  for (std::size_t k = 0; k < std::size(law_kinds); ++k)
    if (law_kinds[k] == kind) return law_names[k];
  return law_names[0];
}

LawKind parse_law(const std::string& name) {
  for (std::size_t k = 0; k < std::size(law_kinds); ++k)
    if (law_names[k] == name) return law_kinds[k];
  throw std::invalid_argument("unknown contact law '" + name + "' (linear, linear-rolling or hertz-mindlin)");
}

InvalidLaw::InvalidLaw(const ContactLaw& law, std::string k, std::string c)
    : std::invalid_argument("contact law " + law_name(law.kind) + ": " + k + " " + c), key(std::move(k)),
      condition(std::move(c)) {}

void validate(const ContactLaw& law) {
  const auto require = [&](bool ok, const char* key, const char* condition) {
    if (!ok) throw InvalidLaw(law, key, condition);
  };
  require(law.kn > 0 && std::isfinite(law.kn), "kn", "must be > 0");
  require(law.kt_over_kn >= 0 && std::isfinite(law.kt_over_kn), "kt_over_kn", "must be >= 0");
  require(law.mu >= 0 && std::isfinite(law.mu), "mu", "must be >= 0");
  require(law.restitution > 0 && law.restitution <= 1, "restitution", "must be in (0, 1]");
  require(law.tangential_damping >= 0 && std::isfinite(law.tangential_damping), "tangential_damping",
          "must be >= 0");
  require(law.tangential_damping == 0 || law.kt_over_kn > 0, "tangential_damping", "needs kt_over_kn > 0");
  if (has_rolling(law.kind)) {
    require(law.rolling_friction >= 0 && std::isfinite(law.rolling_friction), "rolling_friction", "must be >= 0");
    require(law.rolling_stiffness > 0 && std::isfinite(law.rolling_stiffness), "rolling_stiffness", "must be > 0");
    require(law.rolling_damping >= 0 && std::isfinite(law.rolling_damping), "rolling_damping", "must be >= 0");
  }
}

void write_law(Header& h, const ContactLaw& law) {
  h.set("contact_law", law_name(law.kind));
  ContactLaw copy = law;
  for (const char* k : common_keys) h.set(k, *field(copy, k));
  if (has_rolling(law.kind))
    for (const char* k : rolling_keys) h.set(k, *field(copy, k));
}

ContactLaw read_law(const Header& h) {
  ContactLaw law;
  try {
    law.kind = parse_law(h.get_or("contact_law", "linear"));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("contact_law: ") + e.what());
  }
  const bool recorded = h.has("contact_law");
  for (const char* k : common_keys)
    // Files from before the law was a choice have no tangential damping key.
    if (recorded || std::string(k) != "tangential_damping") *field(law, k) = h.number(k);
    else law.tangential_damping = 0;
  if (has_rolling(law.kind))
    for (const char* k : rolling_keys) *field(law, k) = h.number(k);
  try {
    validate(law);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  return law;
}

bool is_law_key(const std::string& key) {
  ContactLaw scratch;
  return key == "contact_law" || field(scratch, key) != nullptr;
}

ContactStiffness contact_stiffness(const ContactLaw& law, double delta, double r_eff, double ft) {
  return with_law(law, [&](const auto& l) { return l.stiffness(delta, r_eff, ft); });
}

double rolling_torque_limit(const ContactLaw& law, double r_eff, double fn) {
  return has_rolling(law.kind) ? law.rolling_friction * r_eff * fn : 0.0;
}

namespace {

// Tsuji's normal law in units where m_eff = K = v0 = 1 (all its collisions
// are this one rescaled): x'' = -x^1.5 - a x^0.25 x', x(0) = 0, x'(0) = 1.
// The grains part when x returns to 0 or the force, clipped at 0, vanishes;
// the restitution is then -x'.  RK4, 4000 steps per unit time.
double tsuji_restitution(double a) {
  const auto accel = [a](double x, double v) {
    const double xp = x > 0 ? x : 0.0, r = std::sqrt(xp);
    return -xp * r - a * std::sqrt(r) * v;
  };
  const double h = 2.5e-4;
  double x = 0, v = 1;
  for (int s = 0; s < 400000; ++s) {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    const double fn = accel(xn, vn);  // force per unit mass, <= 0 while repulsive
    if (v < 0 && (xn <= 0 || fn >= 0)) {
      // Interpolate the end within the step: where x or the force reaches 0.
      const double f0 = accel(x, v);
      const double w = xn <= 0 ? x / (x - xn) : -f0 / (fn - f0);
      return -(v + w * (vn - v));
    }
    x = xn, v = vn;
  }
  throw std::runtime_error("Tsuji damping: the collision does not end");
}

}  // namespace

double tsuji_damping(double e) {
  if (!(e > 0 && e <= 1)) throw std::invalid_argument("restitution must be in (0, 1]");
  if (e == 1) return 0.0;
  // Memo of the last calibration (laws are rebuilt per force evaluation).
  thread_local double last_e = -1, last_a = 0;
  if (e == last_e) return last_a;
  double lo = 0, hi = 1;
  while (tsuji_restitution(hi) > e) hi *= 2;
  for (int it = 0; it < 60 && hi - lo > 1e-13 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (tsuji_restitution(mid) > e ? lo : hi) = mid;
  }
  last_e = e;
  last_a = 0.5 * (lo + hi);
  return last_a;
}

double hertz_contact_duration(double K, double m_eff, double v) {
  // int_0^1 (1 - x^2.5)^(-1/2) dx = sqrt(pi) Gamma(7/5) / Gamma(9/10).
  const double integral = std::sqrt(M_PI) * std::tgamma(1.4) / std::tgamma(0.9);
  const double delta_max = std::pow(5 * m_eff * v * v / (4 * K), 0.4);
  return 2 * integral * delta_max / v;
}

}  // namespace granular::dem
