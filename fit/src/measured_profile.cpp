#include "fit_core/measured_profile.hpp"

#include "granular_io/csv_table.hpp"
#include "granular_io/profile.hpp"  // format_double

#include <cmath>
#include <stdexcept>
#include <vector>

namespace granular {

bool MeasuredLayer::holds(MeasuredInput input) const {
  switch (input) {
    case MeasuredInput::nothing: return true;
    case MeasuredInput::quantity: return bool(quantity);
    case MeasuredInput::fabric: return fabric_c2 && fabric_s2;
  }
  return false;
}

std::shared_ptr<const HeightProfile> read_micro_height_profile(const CsvTable& t, const std::string& path,
                                                               const MeasuredRows& rows, const std::string& quantity) {
  if (!(rows.h_over_d > 0)) throw std::runtime_error("micro height profile: h_over_d must be > 0");
  for (const char* column : {"preparation", "alpha_deg", "quantity", "y_lo_over_d", "y_hi_over_d", "mean"})
    if (!t.rows.empty() && t.rows.front().count(column) == 0)
      throw std::runtime_error("'" + path + "' has no column '" + column + "' (not a micro_profiles.csv of dem-layer micro?)");
  const std::string what =
      quantity + " of " + rows.preparation + " at alpha " + format_double(rows.alpha_deg) + " deg";
  std::vector<double> heights, values;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& row = t.rows[i];
    if (row.at("quantity") != quantity || row.at("preparation") != rows.preparation ||
        !(std::abs(t.number(i, "alpha_deg") - rows.alpha_deg) < 1e-9))
      continue;
    const double lo = t.number(i, "y_lo_over_d"), hi = t.number(i, "y_hi_over_d"), v = t.number(i, "mean");
    if (!std::isfinite(lo) || !std::isfinite(hi) || !std::isfinite(v))
      throw std::runtime_error("'" + path + "': the " + what + " is not a number at " + format_double(lo) + " to " +
                               format_double(hi) + " d (samples made before the contacts were kept by height?)");
    heights.push_back(0.5 * (lo + hi) / rows.h_over_d);
    values.push_back(v);
  }
  if (heights.empty()) throw std::runtime_error("'" + path + "' holds no " + what);
  try {
    return std::make_shared<const HeightProfile>(what + " (" + path + ")", heights, values);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("'" + path + "': " + e.what());
  }
}

std::shared_ptr<const HeightProfile> read_micro_height_profile(const std::string& path, const MeasuredRows& rows,
                                                               const std::string& quantity) {
  return read_micro_height_profile(read_csv_table(path), path, rows, quantity);
}

MeasuredLayer read_measured_layer(const std::string& path, const MeasuredRows& rows, MeasuredInput input,
                                  const std::string& quantity) {
  MeasuredLayer layer;
  if (input == MeasuredInput::nothing) return layer;
  const CsvTable table = read_csv_table(path);
  const auto read = [&](const std::string& q) { return read_micro_height_profile(table, path, rows, q); };
  if (input == MeasuredInput::fabric) {
    layer.fabric_c2 = read("fabric_c2");
    layer.fabric_s2 = read("fabric_s2");
  } else {
    layer.quantity = read(quantity);
  }
  return layer;
}

}  // namespace granular
