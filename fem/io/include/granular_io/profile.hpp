// The stress-response profile: the one file format that the DEM writes, the
// continuum models write, and the fit reads (fem/io/FORMATS.md); its header
// lines are the style of every table (table.hpp, csv_table.hpp).
#pragma once

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace granular {

// Ordered "# key: value" header.  Unknown keys are kept and written back.
class Header {
public:
  void set(const std::string& key, const std::string& value);
  void set(const std::string& key, double value);  // written with %.17g trimmed
  // Integers (seeds, counts) are written exactly, never through a double.
  template <class Integer, std::enable_if_t<std::is_integral_v<Integer>, int> = 0>
  void set(const std::string& key, Integer value) {
    set(key, std::to_string(value));
  }
  bool has(const std::string& key) const;
  // Throws std::runtime_error naming the key when it is missing.
  const std::string& get(const std::string& key) const;
  std::string get_or(const std::string& key, const std::string& fallback) const;
  // Parses the value as a finite double; throws naming the key otherwise.
  double number(const std::string& key) const;
  double number_or(const std::string& key, double fallback) const;
  const std::vector<std::pair<std::string, std::string>>& entries() const { return entries_; }

private:
  std::vector<std::pair<std::string, std::string>> entries_;
};

// One (preparation, alpha, theta) profile.  sigma_* are sigma * h / F0, t is t/h.
struct Profile {
  Header header;
  std::vector<double> t_over_h;
  std::vector<double> sigma_nn, sigma_nn_err;
  std::vector<double> sigma_tn, sigma_tn_err;
  bool has_errors = false;  // false when the file has no *_err columns

  std::size_t size() const { return t_over_h.size(); }
  // Integrals of sigma_nn and sigma_tn over t/h (trapezoid on the periodic,
  // evenly spaced grid: the plain sum times the spacing).  For the response to
  // F0 alone these are cos(theta) and sin(theta) (fem/io/FORMATS.md sum rules).
  double integral_nn() const;
  double integral_tn() const;
  double spacing() const;  // grid step in t/h
};

// What read_profile demands of t_over_h: strictly increasing always; evenly
// spaced (the periodic grid that integral_nn/tn and the kernel assume) unless
// the reader handles any points itself (the fit interpolates its model).
enum class ProfileGrid { even, increasing };

// Reads a profile; throws std::runtime_error with a one-line message naming the
// file and the problem (missing file, not a profile, missing column, NaN,
// unsorted or uneven t grid, ragged row).
Profile read_profile(const std::string& path, ProfileGrid grid = ProfileGrid::even);

// Writes atomically (temporary file + rename).  Errors columns are written when
// profile.has_errors.  Throws std::runtime_error on I/O failure.
void write_profile(const std::string& path, const Profile& profile);
// Same text to a stream (stdout for command-line tools).
void write_profile(std::ostream& out, const Profile& profile);

// "profile_theta+030.csv" for theta = 30 deg (fem/io/FORMATS.md file names).
std::string profile_file_name(double theta_deg);

// Formats a double so that it reads back bit-identical (shortest %.17g form).
std::string format_double(double value);

}  // namespace granular
