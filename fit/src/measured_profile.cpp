#include "fit_core/measured_profile.hpp"

#include "granular_io/csv_table.hpp"
#include "granular_io/profile.hpp"  // format_double

#include <cmath>
#include <stdexcept>
#include <vector>

namespace granular {

std::shared_ptr<const HeightProfile> read_micro_height_profile(const std::string& path, const std::string& preparation,
                                                               double alpha_deg, const std::string& quantity,
                                                               double h_over_d) {
  if (!(h_over_d > 0)) throw std::runtime_error("micro height profile: h_over_d must be > 0");
  const CsvTable t = read_csv_table(path);
  const std::string what = quantity + " of " + preparation + " at alpha " + format_double(alpha_deg) + " deg";
  std::vector<double> heights, values;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& row = t.rows[i];
    if (row.count("quantity") == 0 || row.at("quantity") != quantity || row.at("preparation") != preparation ||
        !(std::abs(t.number(i, "alpha_deg") - alpha_deg) < 1e-9))
      continue;
    const double lo = t.number(i, "y_lo_over_d"), hi = t.number(i, "y_hi_over_d"), v = t.number(i, "mean");
    if (!std::isfinite(lo) || !std::isfinite(hi) || !std::isfinite(v))
      throw std::runtime_error("'" + path + "': the " + what + " is not a number at " + format_double(lo) + " to " +
                               format_double(hi) + " d (samples made before the contacts were kept by height?)");
    heights.push_back(0.5 * (lo + hi) / h_over_d);
    values.push_back(v);
  }
  if (heights.empty()) throw std::runtime_error("'" + path + "' holds no " + what);
  try {
    return std::make_shared<const HeightProfile>(what + " (" + path + ")", heights, values);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("'" + path + "': " + e.what());
  }
}

}  // namespace granular
