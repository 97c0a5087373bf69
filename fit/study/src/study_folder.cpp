#include "granular_study/study_folder.hpp"

#include "granular_io/atomic_file.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace granular::study {

namespace {

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<fs::path> files_in(const std::string& dir, const std::string& prefix, const std::string& suffix) {
  std::vector<fs::path> v;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() >= prefix.size() + suffix.size() && name.compare(0, prefix.size(), prefix) == 0 &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0 && name.find(".tmp") == std::string::npos)
      v.push_back(it->path());
  }
  std::sort(v.begin(), v.end());
  return v;
}

// The value of a "# key: value" header line of a realization record.
std::string header_value(const std::string& text, const std::string& key) {
  const std::string tag = "# " + key + ": ";
  const auto at = text.find(tag);
  if (at == std::string::npos) return {};
  const auto end = text.find('\n', at);
  return text.substr(at + tag.size(), end - at - tag.size());
}

std::string record_name(int r, const char* ext) {
  char name[32];
  std::snprintf(name, sizeof name, "r%06d.%s", r, ext);
  return name;
}

}  // namespace

std::string StudyFolder::log_path(const Stage& s) const {
  std::string name = s.folder;
  std::replace(name.begin(), name.end(), '/', '_');
  return root_ + "/logs/" + name + ".log";
}

bool StudyFolder::outputs_exist(const Stage& s) const {
  const std::string dir = path(s);
  if (file_exists(dir + "/" + no_input_file)) return true;
  switch (s.kind) {
    case StageKind::critical: return file_exists(dir + "/scan.csv");
    case StageKind::ensemble: {
      // Every record r < realizations.
      const auto it = std::find(s.extent_args.begin(), s.extent_args.end(), "--realizations");
      const int n = std::stoi(*(it + 1));
      return finished_records(s) >= n;
    }
    case StageKind::fit: return file_exists(dir + "/scan.csv");
    case StageKind::micro: return file_exists(dir + "/micro_summary.csv");
    case StageKind::modes: return file_exists(dir + "/modes_summary.csv");
    case StageKind::jackknife: return file_exists(dir + "/jackknife.csv");
  }
  return false;
}

bool StudyFolder::done(const Stage& s) const {
  return read_all(path(s) + "/stage.key") == s.done_mark() && outputs_exist(s);
}

void StudyFolder::mark_done(const Stage& s) const {
  write_file_atomically(path(s) + "/stage.key", [&](std::ostream& out) { out << s.done_mark(); });
}

void StudyFolder::record_duration(const Stage& s, const StageDuration& d) const {
  write_file_atomically(path(s) + "/stage.seconds", [&](std::ostream& out) {
    out.precision(6);
    out << "wall_seconds " << d.wall_seconds << "\nmodelled_seconds " << d.modelled_seconds << "\n";
  });
}

std::optional<StudyFolder::StageDuration> StudyFolder::duration(const Stage& s) const {
  std::istringstream in(read_all(path(s) + "/stage.seconds"));
  std::string wall_key, modelled_key;
  StageDuration d{};
  if (!(in >> wall_key >> d.wall_seconds >> modelled_key >> d.modelled_seconds) || wall_key != "wall_seconds" ||
      modelled_key != "modelled_seconds" || !(d.wall_seconds >= 0) || !(d.modelled_seconds > 0))
    return std::nullopt;
  return d;
}

int StudyFolder::finished_records(const Stage& e) const {
  return int(files_in(path(e) + "/realizations", "r", ".txt").size());
}

std::vector<int> StudyFolder::static_realizations(const Stage& e) const {
  std::vector<int> v;
  for (const auto& f : files_in(path(e) + "/realizations", "r", ".txt"))
    if (header_value(read_all(f.string()), "status") == "static") v.push_back(std::stoi(f.stem().string().substr(1)));
  return v;
}

std::vector<std::string> StudyFolder::analysis_inputs(const Stage& analysis, const Stage& e, int snapshot_count) const {
  const bool micro = analysis.kind == StageKind::micro;
  std::vector<std::string> v;
  for (int r : static_realizations(e))
    if (micro || r < snapshot_count)
      v.push_back(path(e) + (micro ? "/micro/" + record_name(r, "txt") : "/snapshots/" + record_name(r, "snap")));
  return v;
}

int StudyFolder::missing_inputs(const std::vector<std::string>& files) {
  return int(std::count_if(files.begin(), files.end(), [](const std::string& f) { return !file_exists(f); }));
}

bool StudyFolder::has_profiles(const Stage& e) const { return !files_in(path(e), "profile_theta", ".csv").empty(); }

std::vector<StudyFolder::RecordCost> StudyFolder::record_costs(const Stage& e) const {
  std::vector<RecordCost> v;
  for (const auto& f : files_in(path(e) + "/realizations", "r", ".txt")) {
    const std::string text = read_all(f.string());
    const std::string wall = header_value(text, "wall_seconds");
    if (wall.empty()) continue;
    int responses = 0;
    for (std::size_t at = text.find("\nresponse "); at != std::string::npos; at = text.find("\nresponse ", at + 1))
      ++responses;
    const std::string cpu = header_value(text, "cpu_seconds");
    v.push_back({std::stod(wall), cpu.empty() ? std::nullopt : std::optional<double>(std::stod(cpu)), responses,
                 header_value(text, "status") == "static"});
  }
  return v;
}

int StudyFolder::finished_preparations(const Stage& c) const {
  return int(files_in(path(c) + "/scan.csv.work", "a", ".txt").size());
}

std::vector<std::string> StudyFolder::part_tables(const Stage& s) const {
  const char* table = s.kind == StageKind::modes ? "summary.csv" : "fits.csv";
  std::vector<std::string> v;
  std::error_code ec;
  for (fs::directory_iterator it(path(s), ec), end; !ec && it != end; it.increment(ec))
    if (it->is_directory() && file_exists((it->path() / table).string())) v.push_back((it->path() / table).string());
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace granular::study
