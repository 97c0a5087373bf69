#include "dem_response/critical.hpp"

#include "dem_response/parallel.hpp"
#include "dem_response/resume.hpp"
#include "dem_core/settings.hpp"
#include "dem_core/random.hpp"
#include "granular_io/atomic_file.hpp"
#include "granular_io/header_lines.hpp"
#include "granular_io/plot.hpp"
#include "granular_io/profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace granular::dem {

std::size_t first_fall(const std::vector<CriticalPoint>& pts) {
  std::size_t k = 0;
  while (k < pts.size() && pts[k].fraction() > 0.5) ++k;
  return k;
}

double critical_angle(const std::vector<CriticalPoint>& pts) {
  const std::size_t k = first_fall(pts);
  if (k == pts.size()) return std::numeric_limits<double>::quiet_NaN();
  if (k == 0) return pts[0].alpha_deg;
  const double f0 = pts[k - 1].fraction(), f1 = pts[k].fraction();
  return pts[k - 1].alpha_deg + (f0 - 0.5) / (f0 - f1) * (pts[k].alpha_deg - pts[k - 1].alpha_deg);
}

Header critical_header(const CriticalOptions& o) {
  Header h;
  h.set("kind", "dem-critical-scan");
  const Header settings = preparation_settings(o.prepare);
  for (const auto& [key, value] : settings.entries())
    if (key != "alpha_deg") h.set(key, value);  // one row per alpha
  h.set("command", o.command);
  return h;
}

Header critical_fingerprint(const CriticalOptions& o) { return without_keys(critical_header(o), {"kind", "command"}); }

namespace {

long micro_degrees(double alpha_deg) { return std::lround(alpha_deg * 1e6); }

// Keys of a status file that describe the preparation itself; the others are
// the scan's settings.
const std::vector<std::string> status_keys{"kind",    "alpha_deg",         "realization",         "status",
                                           "command", "version",           "free_displacement",   "free_time_run",
                                           "free_max_speed", "free_max_speed_time", "free_verdict"};

struct StatusFile {
  long alpha_micro = 0;
  int realization = 0;
  bool at_rest = false;
};

std::string status_name(long alpha_micro, int r) {
  char name[64];
  std::snprintf(name, sizeof name, "alpha%+.6f_r%05d.txt", double(alpha_micro) / 1e6, r);
  return name;
}

Header read_header_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open '" + path + "'");
  Header h;
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(": ");
    if (line.rfind("# ", 0) != 0 || colon == std::string::npos)
      throw std::runtime_error("'" + path + "': bad line '" + line + "'");
    h.set(line.substr(2, colon - 2), line.substr(colon + 2));
  }
  return h;
}

// The finished status files of the work folder, each checked against this
// scan's settings, keyed by their file names.
std::map<std::string, StatusFile> finished_statuses(const std::string& work, const Header& settings) {
  std::map<std::string, StatusFile> out;
  if (!std::filesystem::is_directory(work)) return out;
  for (const auto& entry : std::filesystem::directory_iterator(work)) {
    const std::string name = entry.path().filename(), path = entry.path();
    if (name.rfind("alpha", 0) != 0 || name.size() < 4 || name.substr(name.size() - 4) != ".txt") continue;
    const Header h = read_header_lines(path);
    const auto not_status = [&] { return std::runtime_error("'" + path + "' is not a scan status file"); };
    if (h.get_or("kind", "") != "dem-critical-status") throw not_status();
    StatusFile s;
    try {
      s.alpha_micro = micro_degrees(h.number("alpha_deg"));
      s.realization = std::stoi(h.get("realization"));
      s.at_rest = h.get("status") == "static";
    } catch (const std::exception&) {
      throw not_status();
    }
    if (status_name(s.alpha_micro, s.realization) != name)
      throw std::runtime_error("'" + path + "' holds alpha " + h.get("alpha_deg") + ", realization " +
                               h.get("realization"));
    require_same_settings(settings, without_keys(h, status_keys), "the finished preparations in " + work);
    out.emplace(name, s);
  }
  return out;
}

}  // namespace

std::uint64_t critical_seed(std::uint64_t seed, double alpha_deg, int realization) {
  return derive_seed(derive_seed(seed, std::uint64_t(micro_degrees(alpha_deg))), std::uint64_t(realization));
}

std::vector<double> refined_angles(double low_deg, double high_deg, double step_deg) {
  std::vector<double> v;
  if (!(step_deg > 0)) return v;
  for (int j = 1;; ++j) {
    const long a = micro_degrees(low_deg + j * step_deg);
    if (a >= micro_degrees(high_deg)) return v;
    v.push_back(double(a) / 1e6);
  }
}

std::string search_name(CriticalSearch search) { return search == CriticalSearch::grid ? "grid" : "bisection"; }

CriticalSearch parse_search(const std::string& name) {
  if (name == "grid") return CriticalSearch::grid;
  if (name == "bisection") return CriticalSearch::bisection;
  throw std::invalid_argument("unknown search '" + name + "' (grid or bisection)");
}

std::string refinement_problem(const std::vector<double>& alpha_deg, double step) {
  if (!(step > 0)) return "the refine step " + format_double(step) + " deg must be > 0";
  std::vector<long> a;
  for (double x : alpha_deg) a.push_back(micro_degrees(x));
  std::sort(a.begin(), a.end());
  if (a.size() < 2) return "a refined scan needs a coarse range a:b:step of at least two angles";
  long spacing = a[1] - a[0];
  for (std::size_t k = 2; k < a.size(); ++k) spacing = std::min(spacing, a[k] - a[k - 1]);
  if (micro_degrees(step) >= spacing)
    return "the refine step " + format_double(step) + " deg must be below the coarse step " +
           format_double(double(spacing) / 1e6) + " deg";
  return "";
}

namespace {

// The coarse angles (sorted, micro-degrees) as the user wrote them: a:b:step
// when evenly spaced, else a list.
std::string range_text(const std::vector<long>& a) {
  bool even = true;
  for (std::size_t k = 2; k < a.size(); ++k) even = even && a[k] - a[k - 1] == a[1] - a[0];
  const auto deg = [](long x) { return format_double(double(x) / 1e6); };
  if (even && a.size() > 1) return deg(a.front()) + ":" + deg(a.back()) + ":" + deg(a[1] - a[0]);
  std::string s;
  for (long x : a) s += (s.empty() ? "" : ", ") + deg(x);
  return s;
}

// Runs the preparations of a scan, one group of angles at a time (the coarse
// ones, then the refined ones), skipping those finished in the work folder;
// the progress counts accumulate over the groups.
class ScanRunner {
public:
  explicit ScanRunner(const CriticalOptions& o)
      : o_(o), work_(o.out_csv + ".work"), settings_(critical_fingerprint(o)),
        finished_(finished_statuses(work_, settings_)) {
    make_directories(work_);
  }

  // The points of these angles (micro-degrees), in their order.
  std::vector<CriticalPoint> run(const std::vector<long>& alphas) {
    const int na = int(alphas.size()), nr = o_.realizations;
    const auto alpha_of = [&](int job) { return double(alphas[job / nr]) / 1e6; };
    const auto name_of = [&](int job) { return status_name(alphas[job / nr], job % nr); };
    int resumed = 0;
    for (int job = mpi_rank(); job < na * nr; job += mpi_size()) ++total_, resumed += finished_.count(name_of(job));
    resumed_ += resumed;
    done_ += resumed;
    if (o_.progress && resumed > 0) o_.progress(done_, resumed_, total_);
    std::mutex m;
    std::string error;
    try {
      run_jobs(na * nr, o_.threads, [&](int job) {
        if (finished_.count(name_of(job))) return;
        PrepareOptions po = o_.prepare;
        po.alpha_deg = alpha_of(job);
        po.seed = critical_seed(o_.prepare.seed, po.alpha_deg, job % nr);
        po.progress = nullptr;
        const Preparation prep = o_.make_layer ? o_.make_layer(po) : prepare_layer(po);
        Header h;
        h.set("kind", "dem-critical-status");
        for (const auto& [key, value] : settings_.entries()) h.set(key, value);
        h.set("alpha_deg", po.alpha_deg);
        h.set("realization", job % nr);
        h.set("status", prep.status == RelaxStatus::at_rest ? "static" : "flowing");
        if (po.flow_rule == FlowRule::free_dynamics) {  // how clear the verdict was
          h.set("free_time_run", prep.free_time);
          h.set("free_displacement", prep.free_displacement);
          h.set("free_max_speed", prep.free_max_speed);
          h.set("free_max_speed_time", prep.free_max_speed_time);
          h.set("free_verdict", prep.free_verdict);
        }
        h.set("command", o_.command);
        write_file_atomically(work_ + "/" + name_of(job), [&](std::ostream& out) { write_header_lines(out, h); });
        std::lock_guard<std::mutex> lock(m);
        ++done_;
        if (o_.progress) o_.progress(done_, resumed_, total_);
      });
    } catch (const std::exception& e) {
      error = e.what();
    }
    const bool failed = mpi_any(!error.empty());
    mpi_barrier();
    if (failed) throw std::runtime_error(error.empty() ? "another MPI rank failed" : error);
    std::vector<CriticalPoint> pts(na);
    for (int job = 0; job < na * nr; ++job) {
      auto it = finished_.find(name_of(job));
      if (it == finished_.end()) {  // run now, by this rank or another
        const Header h = read_header_lines(work_ + "/" + name_of(job));
        StatusFile s;
        s.at_rest = h.get_or("status", "") == "static";
        it = finished_.emplace(name_of(job), s).first;
      }
      CriticalPoint& p = pts[job / nr];
      p.alpha_deg = alpha_of(job);
      ++p.realizations;
      p.at_rest += it->second.at_rest;
    }
    return pts;
  }

  int resumed() const { return resumed_; }

private:
  const CriticalOptions& o_;
  const std::string work_;
  const Header settings_;
  std::map<std::string, StatusFile> finished_;  // also those of earlier groups, once run
  int done_ = 0, resumed_ = 0, total_ = 0;      // this rank's
};

// The points of the coarse angles (sorted) that a bisection visits, by alpha: the crossing of
// 1/2 by halving [lo, hi] (the static fraction above 1/2 at lo, at or below
// it at hi; the ends of the range stand for both until visited), then, when
// the crossing is inside the range, steps down to the nearest all-static angle
// and up to the nearest all-flowing one.  On a static fraction that falls
// with alpha these give the points of a grid scan near the crossing.
std::vector<CriticalPoint> bisect(const std::vector<long>& alphas, ScanRunner& runner) {
  std::map<long, CriticalPoint> visited;  // by index
  const auto fraction = [&](long i) {
    auto it = visited.find(i);
    if (it == visited.end()) it = visited.emplace(i, runner.run({alphas[std::size_t(i)]}).front()).first;
    return it->second.fraction();
  };
  const long n = long(alphas.size());
  long lo = -1, hi = n;
  while (hi - lo > 1) {
    const long mid = (lo + hi) / 2;
    (fraction(mid) > 0.5 ? lo : hi) = mid;
  }
  if (lo >= 0 && hi < n) {
    for (long i = lo; i > 0 && fraction(i) < 1;) fraction(--i);
    for (long i = hi; i + 1 < n && fraction(i) > 0;) fraction(++i);
  }
  std::vector<CriticalPoint> pts;
  for (const auto& [i, p] : visited) pts.push_back(p);
  return pts;
}

// Adds the refined angles of a coarse scan (points sorted by alpha) and says
// what was done in the header.
void refine(CriticalScan& scan, ScanRunner& runner, double step, Header& h) {
  std::vector<CriticalPoint>& pts = scan.points;
  const std::size_t k = first_fall(pts);
  if (k == 0) {
    scan.refinement = "none: the static fraction is 1/2 or below already at the first angle (alpha_c at or below "
                      "the range)";
  } else if (k == pts.size()) {
    scan.refinement = "none: the static fraction stays above 1/2 at every angle (alpha_c above the range)";
  } else {
    scan.bracket_deg = {pts[k - 1].alpha_deg, pts[k].alpha_deg};
    std::vector<long> added;
    for (double a : refined_angles(pts[k - 1].alpha_deg, pts[k].alpha_deg, step)) added.push_back(micro_degrees(a));
    const std::vector<CriticalPoint> more = runner.run(added);
    pts.insert(pts.end(), more.begin(), more.end());
    std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.alpha_deg < b.alpha_deg; });
    scan.refinement = std::to_string(added.size()) + " angles added by " + format_double(step) +
                      " deg inside the coarse bracket";
  }
  h.set("refine_step_deg", step);
  h.set("refinement", scan.refinement);
  if (!scan.bracket_deg.empty())
    h.set("bracket_deg", format_double(scan.bracket_deg[0]) + ", " + format_double(scan.bracket_deg[1]));
}

}  // namespace

CriticalScan run_critical_scan(const CriticalOptions& o) {
  if (o.alpha_deg.empty() || o.realizations < 1) throw std::invalid_argument("need angles and realizations");
  std::vector<long> alphas;  // micro-degrees
  for (double a : o.alpha_deg) {
    alphas.push_back(micro_degrees(a));
    if (std::count(alphas.begin(), alphas.end(), alphas.back()) > 1)
      throw std::invalid_argument("alpha " + format_double(a) + " deg is listed twice");
  }
  const bool refined = o.refine_step_deg != 0, bisection = o.search == CriticalSearch::bisection;
  if (refined) {
    const std::string why = refinement_problem(o.alpha_deg, o.refine_step_deg);
    if (!why.empty()) throw std::invalid_argument(why);
  }
  if (bisection && alphas.size() < 2) throw std::invalid_argument("a bisection needs at least two angles");
  if (refined || bisection) std::sort(alphas.begin(), alphas.end());
  ScanRunner runner(o);
  CriticalScan scan;
  scan.points = bisection ? bisect(alphas, runner) : runner.run(alphas);
  Header h = critical_header(o);
  if (bisection) h.set("search", search_name(o.search));
  if (refined || bisection) h.set("coarse_alpha_deg", range_text(alphas));
  if (refined) refine(scan, runner, o.refine_step_deg, h);
  scan.resumed = runner.resumed();
  const std::vector<CriticalPoint>& pts = scan.points;
  if (mpi_rank() == 0) {
    h.set("alpha_c_deg", critical_angle(pts));
    write_file_atomically(o.out_csv, [&](std::ostream& out) {
      write_header_lines(out, h);
      out << "alpha_deg,realizations,static,fraction_static\n";
      for (const auto& p : pts)
        out << format_double(p.alpha_deg) << ',' << p.realizations << ',' << p.at_rest << ','
            << format_double(p.fraction()) << "\n";
    });
    std::string png = o.out_csv;
    if (png.size() > 4 && png.substr(png.size() - 4) == ".csv") png.resize(png.size() - 4);
    run_plot_script("dem/scripts/plot_critical.py", {png + ".png", o.out_csv});
  }
  mpi_barrier();
  return scan;
}

}  // namespace granular::dem
