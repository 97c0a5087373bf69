#include "granular_study/study_runner.hpp"

#include "granular_study/cost_model.hpp"
#include "granular_study/folder_lock.hpp"
#include "granular_study/study_report.hpp"
#include "granular_study/subprocess.hpp"

#include "granular_io/atomic_file.hpp"
#include "granular_io/command_line.hpp"
#include "granular_io/progress.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

namespace fs = std::filesystem;

namespace granular::study {

namespace {

std::string duration_text(double s) {
  char buf[64];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

std::string progress_of(const Stage& s, const StudyParameters& p, const StudyFolder& f) {
  if (f.done(s)) return "done";
  if (s.kind == StageKind::ensemble) {
    const int n = f.finished_records(s);
    if (n > 0) return std::to_string(n) + "/" + std::to_string(p.realizations) + " realizations";
  }
  if (s.kind == StageKind::critical && f.finished_preparations(s) > 0)
    return std::to_string(f.finished_preparations(s)) + " preparations";
  if (s.kind == StageKind::modes && f.finished_parts(s) > 0)
    return std::to_string(f.finished_parts(s)) + "/" + std::to_string(p.modes_snapshots) + " snapshots";
  if (s.kind == StageKind::jackknife && f.finished_parts(s) > 0)
    return std::to_string(f.finished_parts(s)) + " ensembles fitted";
  return "to do";
}

std::string stage_label(const Stage& s) {
  std::ostringstream l;
  l << kind_name(s.kind) << " " << s.preparation;
  if (s.kind == StageKind::fit || s.kind == StageKind::jackknife) l << " " << s.fit_name();
  if (s.kind == StageKind::ensemble || s.kind == StageKind::micro || s.kind == StageKind::modes)
    l << " alpha " << s.alpha_deg;
  return l.str();
}

// orthofit --scan reads one folder of alpha subfolders: links to the
// ensembles that have profiles.
void link_fit_inputs(const Stage& s, const StudyPlan& plan, const StudyFolder& f) {
  const fs::path input = fs::path(f.path(s)) / "input";
  fs::remove_all(input);
  fs::create_directories(input);
  for (std::size_t e : s.inputs) {
    const Stage& ens = plan.stages[e];
    if (!f.has_profiles(ens)) continue;
    fs::create_directory_symlink(fs::path("..") / ".." / ".." / ens.folder, input / fs::path(ens.folder).filename());
  }
}

// A stage the run would do: not done, and not an ensemble of a plan that makes none.
bool still_to_run(const Stage& s, const StudyParameters& p, const StudyFolder& f) {
  return !f.done(s) && !(s.kind == StageKind::ensemble && !p.ensembles);
}

// Wall time of every stage still to run, from a cost model calibrated on the records finished so far.
double remaining_seconds(const StudyPlan& plan, const StudyParameters& p, const StudyFolder& f, const CostModel& cost) {
  double total = 0;
  for (std::size_t i = 0; i < plan.stages.size(); ++i)
    if (still_to_run(plan.stages[i], p, f)) total += cost.remaining(i).seconds;
  return total;
}

// While a stage's program runs, repeats the last line of its log (its own
// progress line) every interval, when it changed.
class LogWatch {
public:
  LogWatch(std::string label, std::string log, std::ostream* out, double interval_seconds = 30)
      : label_(std::move(label)), log_(std::move(log)), out_(out) {
    if (!out_) return;
    thread_ = std::thread([this, interval_seconds] {
      std::unique_lock<std::mutex> lock(mutex_);
      std::string shown;
      while (!stop_.wait_for(lock, std::chrono::duration<double>(interval_seconds), [this] { return stopping_; })) {
        const std::string line = last_line();
        if (!line.empty() && line != shown) *out_ << "  " << label_ << " | " << line << std::endl;
        shown = line;
      }
    });
  }
  ~LogWatch() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    stop_.notify_one();
    thread_.join();
  }
  LogWatch(const LogWatch&) = delete;
  LogWatch& operator=(const LogWatch&) = delete;

private:
  std::string label_, log_;
  std::ostream* out_;
  std::mutex mutex_;
  std::condition_variable stop_;
  bool stopping_ = false;
  std::thread thread_;

  std::string last_line() const {
    std::ifstream in(log_);
    std::string line, last;
    while (std::getline(in, line))
      if (!line.empty()) last = line;
    return last;
  }
};

}  // namespace

void print_plan(const RunRequest& r, std::ostream& out) {
  const StudyParameters& p = r.parameters;
  const StudyPlan plan = plan_study(p);
  const StudyFolder folder(p.output_folder);
  const CostModel cost(plan, p, folder);
  out << "plan of the study in " << p.output_folder << " (" << plan.stages.size() << " stages; threads "
      << p.threads << ", ranks " << launcher_ranks(p.launcher) << ")\n";
  double total = 0;
  int done = 0;
  for (std::size_t i = 0; i < plan.stages.size(); ++i) {
    const Stage& s = plan.stages[i];
    const Invocation inv = invocation_of(i, plan, p, r.tools, folder);
    const Estimate e = cost.remaining(i);
    const bool is_done = folder.done(s);
    done += is_done;
    if (still_to_run(s, p, folder)) total += e.seconds;
    out << "\n[" << i + 1 << "/" << plan.stages.size() << "] " << stage_label(s) << ": " << progress_of(s, p, folder);
    if (!is_done) out << ", estimate " << duration_text(e.seconds) << " (" << e.basis << ")";
    out << "\n  folder: " << folder.path(s) << "\n";
    if (!is_done) {
      if (!inv.note.empty()) out << "  note: " << inv.note << "\n";
      if (!inv.before.empty()) out << "  first: " << shell_words(inv.before) << "\n";
      out << "  command: " << shell_words(inv.argv) << "\n";
    }
  }
  out << "\n" << done << " of " << plan.stages.size() << " stages done; estimated time of the rest: "
      << duration_text(total) << " (wall, " << p.threads * launcher_ranks(p.launcher) << " packings at once";
  if (cost.calibration_records() > 0)
    out << "; DEM model scaled by " << cost.calibration() << " from " << cost.calibration_records() << " records, "
        << (cost.calibration_on_cpu_time() ? "CPU" : "wall") << " time";
  else
    out << "; DEM from the cost model, no finished record to calibrate it";
  out << "), then the report\n";
}

int run_study(const RunRequest& r, std::ostream& out) {
  if (r.dry_run) {
    print_plan(r, out);
    return 0;
  }
  const StudyParameters& p = r.parameters;
  const StudyPlan plan = plan_study(p);
  const StudyFolder folder(p.output_folder);
  make_directories(p.output_folder + "/logs");
  const FolderLock lock(p.output_folder);
  {  // the parameters of the last run, for `granular-study report` and reruns; rewritten only when they
     // change. Without 'bin dir': a path of this machine, which a rerun elsewhere would not find.
    StudyParameters kept = p;
    kept.bin_dir.clear();
    std::ostringstream prm;
    write_parameters(prm, kept);
    std::ifstream old(p.output_folder + "/study.prm");
    const std::string previous((std::istreambuf_iterator<char>(old)), std::istreambuf_iterator<char>());
    if (previous != prm.str())
      write_file_atomically(p.output_folder + "/study.prm", [&](std::ostream& o) { o << prm.str(); });
  }
  std::ostream* progress = r.quiet ? nullptr : (r.progress ? r.progress : &std::cerr);
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  int ran = 0, skipped = 0, waiting = 0;
  for (std::size_t i = 0; i < plan.stages.size(); ++i) {
    const CostModel cost(plan, p, folder);  // recalibrated on every stage finished so far
    if (progress && i > 0)
      *progress << "granular-study: " << i << "/" << plan.stages.size() << " stages done, elapsed "
                << format_duration(elapsed()) << ", ETA " << format_duration(remaining_seconds(plan, p, folder, cost))
                << std::endl;
    const Stage& s = plan.stages[i];
    out << "[" << i + 1 << "/" << plan.stages.size() << "] " << stage_label(s) << ": ";
    if (folder.done(s)) {
      out << "done (" << folder.path(s) << ")\n";
      ++skipped;
      continue;
    }
    const Invocation inv = invocation_of(i, plan, p, r.tools, folder);
    if (inv.state == Invocation::State::waiting) {
      out << "not run: " << inv.note << "\n";
      ++waiting;
      continue;
    }
    make_directories(folder.path(s));
    if (inv.state == Invocation::State::nothing_to_do) {
      write_file_atomically(folder.path(s) + "/" + StudyFolder::no_input_file, [&](std::ostream& o) { o << inv.note << "\n"; });
      folder.mark_done(s);
      out << "nothing to analyse: " << inv.note << "\n";
      continue;
    }
    if (s.kind == StageKind::fit) link_fit_inputs(s, plan, folder);
    out << "running (log " << folder.log_path(s) << ")" << std::endl;
    const double modelled = cost.remaining(i).model_seconds;
    const auto ts = std::chrono::steady_clock::now();
    if (!inv.before.empty()) out << "  " << inv.note << std::endl;
    int status = 0;
    for (const auto* argv : {&inv.before, &inv.argv}) {
      if (argv->empty() || status != 0) continue;
      {
        std::ofstream log(folder.log_path(s), std::ios::app);
        log << "$ " << shell_words(*argv) << "\n";
      }
      const LogWatch watch(stage_label(s), folder.log_path(s), progress);
      status = run_program(*argv, argv == &inv.argv ? inv.env : decltype(inv.env){}, folder.log_path(s));
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
    if (status != 0) {
      out << "  failed (exit status " << status << ") after " << duration_text(secs) << "; the end of its log:\n"
          << last_lines(folder.log_path(s), 6);
      return 1;
    }
    folder.record_duration(s, {secs, modelled});
    folder.mark_done(s);
    if (!folder.done(s)) {
      out << "  finished but its outputs are missing in " << folder.path(s) << "\n";
      return 1;
    }
    ++ran;
    out << "  done in " << duration_text(secs) << "\n";
  }
  if (progress)
    *progress << "granular-study: " << plan.stages.size() << "/" << plan.stages.size() << " stages done, elapsed "
              << format_duration(elapsed()) << std::endl;
  const std::string report = write_report(p, plan, folder, r.command);
  const double secs = elapsed();
  out << ran << " stages run, " << skipped << " already done, " << waiting << " not run; " << duration_text(secs)
      << "\nwrote " << report << "\n";
  return waiting > 0 ? 1 : 0;
}

}  // namespace granular::study
