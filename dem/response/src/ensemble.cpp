#include "dem_response/ensemble.hpp"

#include "dem_analysis/micro_sample.hpp"
#include "dem_response/parallel.hpp"
#include "dem_response/response_settings.hpp"
#include "dem_response/resume.hpp"
#include "dem_core/random.hpp"
#include "dem_core/snapshot.hpp"
#include "granular_io/atomic_file.hpp"
#include "granular_io/header_lines.hpp"
#include "granular_io/plot.hpp"
#include "granular_io/stopwatch.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace granular::dem {

// ---------------------------------------------------------------- records

namespace {

// Keys of a record that describe the realization itself; every other header
// key is a setting (RealizationRecord::settings).
const std::vector<std::string> record_keys{"kind",          "index",     "realization_seed", "status",
                                           "h",             "width",     "columns",          "positions",
                                           "missing_positions", "wall_seconds", "cpu_seconds",     "command",
                                           "version"};

}  // namespace

std::string stored_force_text(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9f", x);
  std::string t = buf;
  t.erase(t.find_last_not_of('0') + 1);
  if (t.back() == '.') t.pop_back();
  return t == "-0" ? "0" : t;
}

double stored_force(double x) { return std::strtod(stored_force_text(x).c_str(), nullptr); }

void write_record(const std::string& path, const RealizationRecord& r) {
  // The base grains are those of the packing, the same for every response.
  const std::vector<double>* base = nullptr;
  for (const BaseForceChange& b : r.responses)
    if (b.ok) {
      if (base && *base != b.base_t) throw std::logic_error("responses of one record with different base grains");
      base = &b.base_t;
    }
  Header h;
  h.set("kind", "dem-realization");
  for (const auto& [key, value] : r.settings.entries()) h.set(key, value);
  h.set("F0_over_mg", r.F0);
  h.set("index", r.index);
  h.set("realization_seed", r.seed);
  h.set("status", r.at_rest ? "static" : "flowing");
  h.set("h", r.h);
  h.set("width", r.width);
  h.set("columns", "base n_base base_t...; then per response: response theta_deg load_t load_id ok steps load_ux"
                   " load_uy n_base reason, and if ok n_base rows dF_t/F0 dF_n/F0 (9 decimals)");
  h.set("positions", r.positions);
  h.set("missing_positions", r.missing_positions);
  h.set("wall_seconds", r.wall_seconds);
  if (r.cpu_seconds) h.set("cpu_seconds", *r.cpu_seconds);
  h.set("command", r.command);
  write_file_atomically(path, [&](std::ostream& out) {
    write_header_lines(out, h);
    if (base) {
      out << "base " << base->size();
      for (double t : *base) out << ' ' << format_double(t);
      out << "\n";
    }
    for (const BaseForceChange& b : r.responses) {
      out << "response " << format_double(b.theta_deg) << ' ' << format_double(b.load_t) << ' ' << b.load_id << ' '
          << (b.ok ? 1 : 0) << ' ' << b.steps << ' ' << format_double(b.load_ux) << ' ' << format_double(b.load_uy)
          << ' ' << b.base_t.size() << ' ' << (b.ok ? "ok" : b.reason) << "\n";
      if (!b.ok) continue;
      for (std::size_t k = 0; k < b.base_t.size(); ++k)
        out << stored_force_text(b.dfx[k]) << ' ' << stored_force_text(b.dfy[k]) << "\n";
    }
    out << "end\n";
  });
}

RealizationRecord read_record(const std::string& path, RecordUse use) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open realization record '" + path + "'");
  RealizationRecord r;
  Header h;
  std::string line;
  bool complete = false;
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error("realization record '" + path + "': " + what);
  };
  std::vector<double> base;  // the base line; records of earlier builds have base_t in every row instead
  bool has_base = false;
  while (std::getline(in, line)) {
    if (line.rfind("# ", 0) == 0) {
      const auto colon = line.find(": ");
      if (colon == std::string::npos) fail("bad header line");
      h.set(line.substr(2, colon - 2), line.substr(colon + 2));
      continue;
    }
    if (line == "end") {
      complete = true;
      break;
    }
    if (line.rfind("base ", 0) == 0) {
      std::istringstream row(line.substr(5));
      std::size_t n = 0;
      if (has_base || !r.responses.empty() || !(row >> n)) fail("bad base line");
      base.resize(n);
      for (double& t : base)
        if (!(row >> t)) fail("truncated base line");
      has_base = true;
      continue;
    }
    std::istringstream row(line);
    std::string word;
    BaseForceChange b;
    int ok = 0;
    std::size_t n = 0;
    if (!(row >> word >> b.theta_deg >> b.load_t >> b.load_id >> ok >> b.steps >> b.load_ux >> b.load_uy >> n) ||
        word != "response")
      fail("bad response line '" + line + "'");
    row >> std::ws;
    std::getline(row, b.reason);
    b.ok = ok != 0;
    if (b.ok) {
      b.reason.clear();
      b.base_t.resize(n), b.dfx.resize(n), b.dfy.resize(n);
      if (has_base) {
        if (n != base.size()) fail("a response of " + std::to_string(n) + " base grains, the base line has " +
                                   std::to_string(base.size()));
        b.base_t = base;
      }
      for (std::size_t k = 0; k < n; ++k)
        if (!(has_base ? bool(in >> b.dfx[k] >> b.dfy[k]) : bool(in >> b.base_t[k] >> b.dfx[k] >> b.dfy[k])))
          fail("truncated base-force rows");
      std::getline(in, line);
    }
    r.responses.push_back(std::move(b));
  }
  if (!complete || h.get_or("kind", "") != "dem-realization") fail("incomplete or not a realization record");
  const bool without_settings = !h.has("realization_seed") && h.has("config");
  if (without_settings && use == RecordUse::resume)
    fail("written by an earlier dem-layer, without its settings; use another --out");
  const auto key = [&](const char* name) -> const std::string& {
    if (!h.has(name)) fail(std::string("missing header key '") + name + "'");
    return h.get(name);
  };
  try {
    r.index = std::stoi(key("index"));
    r.seed = std::stoull(key(without_settings ? "seed" : "realization_seed"));
    r.at_rest = key("status") == "static";
    r.h = std::stod(key("h"));
    r.width = std::stod(key("width"));
    r.positions = std::stoi(key("positions"));
    r.missing_positions = std::stoi(key("missing_positions"));
    r.wall_seconds = std::stod(key("wall_seconds"));
    if (h.has("cpu_seconds")) r.cpu_seconds = std::stod(h.get("cpu_seconds"));
    r.F0 = std::stod(key("F0_over_mg"));
    r.command = without_settings ? h.get_or("command", "") : key("command");
  } catch (const std::invalid_argument&) {
    fail("a header value is not a number");
  } catch (const std::out_of_range&) {
    fail("a header value is out of range");
  }
  r.settings = without_keys(h, record_keys);
  return r;
}

// -------------------------------------------------------------- responses

RealizationRecord respond_packing(const Packing& packing, const ResponseSetup& s, double offset) {
  RealizationRecord rec;
  rec.at_rest = true;
  rec.F0 = s.response.F0;
  rec.width = packing.width;
  rec.h = layer_thickness(packing);
  const int most = std::max(1, int(std::floor(packing.width / rec.h)));
  rec.positions = std::max(1, std::min(s.positions, most));
  if (offset < 0) offset = 0.5 * packing.width / rec.positions;
  const auto loads = choose_load_points(packing, rec.positions, offset, s.load_rule, rec.missing_positions);
  Packing reference = packing;
  if (s.response.method == ResponseMethod::md) {
    RelaxStatus status;
    reference = relax_reference(packing, s.response, status);
    if (status != RelaxStatus::at_rest) {
      rec.at_rest = false;  // the packing was not a stable equilibrium after all
      return rec;
    }
  }
  for (const LoadPoint& lp : loads)
    for (double theta : s.theta_deg) {
      BaseForceChange b = respond(reference, lp, theta, s.response);
      // A discarded response has base_t but no force changes.
      for (std::vector<double>* f : {&b.dfx, &b.dfy})
        for (double& x : *f) x = stored_force(x);
      rec.responses.push_back(std::move(b));
    }
  return rec;
}

namespace {

std::string theta_key(double theta) { return format_double(theta); }

}  // namespace

ProfileGrid ensemble_grid(const std::vector<RealizationRecord>& records, double spacing) {
  double h_sum = 0, width = 0;
  int n_static = 0;
  for (const auto& r : records)
    if (r.at_rest) h_sum += r.h, width = r.width, ++n_static;
  if (n_static == 0) throw std::runtime_error("no realization reached static equilibrium: no profile");
  for (const auto& r : records)
    if (r.at_rest && std::abs(r.width - width) > 1e-9 * width) throw std::runtime_error("realizations of different widths");
  ProfileGrid grid;
  grid.width = width;
  grid.h = h_sum / n_static;
  grid.spacing = spacing;
  return grid;
}

std::vector<Profile> ensemble_profiles(const std::vector<RealizationRecord>& records, const ResponseSetup& s,
                                       const Header& base) {
  const ProfileGrid grid = ensemble_grid(records, s.grid_spacing);
  const double width = grid.width;
  const CoarseGrainingKernel kernel(CoarseGrainingKernel::parse_type(s.kernel), s.w_over_d / grid.h);
  std::vector<Profile> out;
  for (double theta : s.theta_deg) {
    std::vector<ResponseProfile> per_realization, per_response;
    int used = 0, discarded = 0;
    for (const auto& r : records) {
      if (!r.at_rest) continue;
      std::vector<ResponseProfile> mine;
      for (const auto& b : r.responses) {
        if (theta_key(b.theta_deg) != theta_key(theta)) continue;
        if (!b.ok) {
          ++discarded;
          continue;
        }
        mine.push_back(coarse_grain(b, grid, kernel));
      }
      if (mine.empty()) continue;
      used += int(mine.size());
      per_response.insert(per_response.end(), mine.begin(), mine.end());
      const Profile m = average_profiles(mine, grid);
      per_realization.push_back({m.sigma_nn, m.sigma_tn});
    }
    if (used == 0) throw std::runtime_error("no accepted response at theta = " + format_double(theta));
    // Realizations are the independent samples; with a single one, its positions.
    Profile p = average_profiles(per_realization.size() > 1 ? per_realization : per_response, grid);
    p.header = base;
    p.header.set("theta_deg", theta);
    p.header.set("h_over_d", grid.h);
    p.header.set("width_over_h", width / grid.h);
    p.header.set("n_realizations", per_realization.size());
    p.header.set("n_responses", used);
    p.header.set("discarded_responses", discarded);
    p.header.set("error_samples", per_realization.size() > 1 ? "realizations" : "positions");
    out.push_back(std::move(p));
  }
  return out;
}

Header profile_header(const Header& preparation, const ResponseSetup& s, std::uint64_t seed,
                      const std::string& command) {
  Header settings = preparation;
  write_settings(s, settings);
  settings.set("seed", seed);
  Header h;
  h.set("kind", "stress-response-profile");
  h.set("source", "dem");
  // fem/io/FORMATS.md keys first, in its order; per-profile values are set by ensemble_profiles().
  for (const char* key : {"preparation", "alpha_deg", "theta_deg", "mu", "h_over_d", "width_over_h", "cg_kernel",
                          "w_over_d", "n_realizations", "F0_over_mg", "seed"})
    h.set(key, settings.get_or(key, "0"));
  h.set("command", command);
  h.set("method", settings.get("method"));
  h.set("positions_per_packing", s.positions);
  h.set("load_rule", "top grain within " + format_double(s.load_rule.window) + " d of the target, top within " +
                         format_double(s.load_rule.surface_depth) + " d of the surface, >= " +
                         std::to_string(s.load_rule.min_contacts) + " contacts" +
                         (s.load_rule.depth > 0 ? "; load on the grain closest to " +
                                                      format_double(s.load_rule.depth) + " d below its centre"
                                                : ""));
  for (const auto& [key, value] : settings.entries())
    if (!h.has(key)) h.set(key, value);
  return h;
}

Header profile_header(const PrepareOptions& o, const ResponseSetup& s, std::uint64_t seed, const std::string& command) {
  return profile_header(preparation_settings(o), s, seed, command);
}

Header record_settings(const Header& profile_header) {
  static const std::vector<std::string> per_run{
      "kind", "source", "command",                                // constants and provenance
      "theta_deg", "h_over_d", "width_over_h", "n_realizations",  // per-profile values
      "cg_kernel", "w_over_d", "grid_spacing_over_d",             // profiles are always recomputed from the records
      "load_rule",                                                // a sentence made of the load_* settings
      "version"};                                                 // of the program that wrote a snapshot read back
  return without_keys(profile_header, per_run);
}

Header ensemble_fingerprint(const PrepareOptions& prepare, const ResponseSetup& setup) {
  return record_settings(profile_header(prepare, setup, prepare.seed, ""));
}

std::vector<std::string> write_profiles(const std::string& dir, const std::vector<Profile>& profiles) {
  make_directories(dir);
  std::vector<std::string> paths;
  for (const Profile& p : profiles) {
    paths.push_back(dir + "/" + profile_file_name(p.header.number("theta_deg")));
    write_profile(paths.back(), p);
  }
  std::vector<std::string> args{dir + "/profiles.png"};
  args.insert(args.end(), paths.begin(), paths.end());
  run_plot_script("fem/io/scripts/plot_profiles.py", args);
  return paths;
}

// ---------------------------------------------------------------- ensemble

namespace {

// dir/sub/r000123.ext
std::string realization_file(const std::string& dir, const char* sub, int r, const char* ext) {
  char name[40];
  std::snprintf(name, sizeof name, "/r%06d.%s", r, ext);
  return dir + "/" + sub + name;
}
std::string record_path(const std::string& dir, int r) { return realization_file(dir, "realizations", r, "txt"); }

// The snapshot and micro sample of a realization, as EnsembleOptions asks for them.
class DerivedFiles {
public:
  explicit DerivedFiles(const EnsembleOptions& o) : o_(o) {
    if (o.save_snapshots) make_directories(o.out_dir + "/snapshots");
    if (o.save_micro) make_directories(o.out_dir + "/micro");
  }
  // What a finished static realization still lacks (a micro sample made
  // with other options, or unreadable, counts as lacking).
  bool lacking(int r) const { return (wants_snapshot(r) && !file_exists(snapshot(r))) || (o_.save_micro && !micro_current(r)); }
  void write(int r, const PrepareOptions& po, const Packing& packing, bool at_rest) const {
    Packing snap = packing;
    snap.meta.set("command", o_.command);
    snap.meta.set("realization", r);
    add_missing_settings(snap, preparation_settings(po));
    if (wants_snapshot(r) && !file_exists(snapshot(r))) write_snapshot(snapshot(r), snap);
    if (o_.save_micro && at_rest && !micro_current(r)) {
      Header extra;
      extra.set("realization", r);
      extra.set("command", o_.command);
      try {
        write_micro_sample(micro(r), micro_sample_of(snap, record_path(o_.out_dir, r), o_.micro), extra);
      } catch (const std::exception& e) {
        throw std::runtime_error("micro sample of realization " + std::to_string(r) + ": " + e.what());
      }
    }
  }

private:
  const EnsembleOptions& o_;
  bool wants_snapshot(int r) const { return o_.save_snapshots && (o_.snapshot_count <= 0 || r < o_.snapshot_count); }
  std::string snapshot(int r) const { return realization_file(o_.out_dir, "snapshots", r, "snap"); }
  std::string micro(int r) const { return realization_file(o_.out_dir, "micro", r, "txt"); }
  bool micro_current(int r) const {
    if (!file_exists(micro(r))) return false;
    try {
      return micro_options_difference(read_micro_sample(micro(r)).options, o_.micro).empty();
    } catch (const std::runtime_error&) {
      return false;
    }
  }
};

// A finished realization prepared again must be the packing its record describes.
void require_same_packing(const RealizationRecord& rec, const Preparation& prep, const std::string& dir) {
  if (prep.status == RelaxStatus::at_rest && prep.h == rec.h && prep.packing.width == rec.width) return;
  throw std::runtime_error("realization " + std::to_string(rec.index) + " of " + dir +
                           ", prepared again for its snapshot or micro sample, differs from its record (h " +
                           format_double(prep.h) + " vs " + format_double(rec.h) +
                           "): the record was made by another build; run without --save-snapshots and --save-micro");
}

// The records in dir/realizations (r000123.txt; temporaries are not records),
// by index.
std::map<int, RealizationRecord> records_in(const std::string& dir, RecordUse use,
                                            const std::function<void(const RealizationRecord&)>& check) {
  std::map<int, RealizationRecord> out;
  const std::filesystem::path folder = dir + "/realizations";
  if (!std::filesystem::is_directory(folder)) return out;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename();
    int r = -1;
    char tail = 0;
    if (name.size() != 11 || std::sscanf(name.c_str(), "r%6d.tx%c", &r, &tail) != 2 || tail != 't' || r < 0)
      continue;
    RealizationRecord rec = read_record(entry.path(), use);
    if (rec.index != r)
      throw std::runtime_error("realization record '" + entry.path().string() + "' holds realization " +
                               std::to_string(rec.index));
    check(rec);
    out.emplace(r, std::move(rec));
  }
  return out;
}

// The finished records, each checked against this run's settings.
std::map<int, RealizationRecord> finished_records(const std::string& dir, const Header& settings) {
  return records_in(dir, RecordUse::resume, [&](const RealizationRecord& rec) {
    require_same_settings(settings, rec.settings, "the finished realizations in " + dir);
  });
}

}  // namespace

std::vector<RealizationRecord> read_records(const std::string& dir) {
  if (!std::filesystem::is_directory(dir + "/realizations"))
    throw std::runtime_error("'" + dir + "' holds no realizations/ folder of an ensemble");
  std::vector<RealizationRecord> out;
  for (auto& [index, rec] : records_in(dir, RecordUse::analysis, [](const RealizationRecord&) {}))
    out.push_back(std::move(rec));
  if (out.empty()) throw std::runtime_error("'" + dir + "/realizations' holds no realization record");
  return out;
}

EnsembleSummary run_ensemble(const EnsembleOptions& o) {
  if (o.realizations < 1) throw std::invalid_argument("need at least one realization");
  for (double t : o.setup.theta_deg)
    if (!(std::abs(t) < 90)) throw std::invalid_argument("theta " + format_double(t) + " deg is out of (-90, 90)");
  const Header settings = ensemble_fingerprint(o.prepare, o.setup);
  std::map<int, RealizationRecord> finished = finished_records(o.out_dir, settings);
  make_directories(o.out_dir + "/realizations");
  const DerivedFiles derived(o);
  std::mutex progress_mutex;
  int done = 0, mine_total = 0, mine_finished = 0;
  for (int r = mpi_rank(); r < o.realizations; r += mpi_size()) ++mine_total, mine_finished += finished.count(r);
  EnsembleSummary summary;
  summary.realizations = o.realizations;
  summary.resumed = mine_finished;
  if (o.progress && mine_finished > 0) o.progress(mine_finished, mine_finished, mine_total);
  std::string local_error;
  try {
    run_jobs(o.realizations, o.threads, [&](int r) {
      const auto old = finished.find(r);
      const bool again = old != finished.end();
      if (again && !(old->second.at_rest && derived.lacking(r))) return;
      const Stopwatch clock;
      PrepareOptions po = o.prepare;
      po.seed = derive_seed(o.prepare.seed, std::uint64_t(r));
      po.progress = nullptr;
      const Preparation prep = prepare_layer(po);
      if (again) {
        require_same_packing(old->second, prep, o.out_dir);
        derived.write(r, po, prep.packing, true);
        std::lock_guard<std::mutex> lock(progress_mutex);
        ++summary.prepared_again;
        return;
      }
      RealizationRecord rec;
      rec.F0 = o.setup.response.F0;
      if (prep.status == RelaxStatus::at_rest) {
        Random rng(derive_seed(po.seed, 2));
        rec = respond_packing(prep.packing, o.setup, rng.uniform(0, prep.packing.width));
      }
      rec.index = r;
      rec.seed = po.seed;
      rec.settings = settings;
      rec.command = o.command;
      rec.h = prep.h;
      rec.width = prep.packing.width;
      rec.wall_seconds = clock.wall_s();
      rec.cpu_seconds = clock.cpu_s();
      derived.write(r, po, prep.packing, rec.at_rest);
      write_record(record_path(o.out_dir, r), rec);
      std::lock_guard<std::mutex> lock(progress_mutex);
      ++done;
      if (o.progress) o.progress(mine_finished + done, mine_finished, mine_total);
    });
  } catch (const std::exception& e) {
    local_error = e.what();
  }
  const bool any_error = mpi_any(!local_error.empty());
  mpi_barrier();
  if (any_error) throw std::runtime_error(local_error.empty() ? "another MPI rank failed" : local_error);
  std::vector<RealizationRecord> records;
  for (int r = 0; r < o.realizations; ++r) {
    const auto it = finished.find(r);
    records.push_back(it != finished.end() ? std::move(it->second) : read_record(record_path(o.out_dir, r)));
  }
  for (const auto& rec : records) {
    summary.at_rest += rec.at_rest;
    for (const auto& b : rec.responses) (b.ok ? summary.responses : summary.discarded)++;
  }
  if (mpi_rank() == 0 && summary.at_rest > 0) {
    Header base = profile_header(o.prepare, o.setup, o.prepare.seed, o.command);
    base.set("flowing_realizations", o.realizations - summary.at_rest);
    summary.profile_files = write_profiles(o.out_dir, ensemble_profiles(records, o.setup, base));
  }
  mpi_barrier();
  return summary;
}

}  // namespace granular::dem
