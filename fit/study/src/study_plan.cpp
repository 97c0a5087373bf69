#include "granular_study/study_plan.hpp"

#include "granular_io/profile.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>

namespace granular::study {

const char* kind_name(StageKind kind) {
  switch (kind) {
    case StageKind::critical: return "critical";
    case StageKind::ensemble: return "ensemble";
    case StageKind::fit: return "fit";
    case StageKind::micro: return "micro";
    case StageKind::modes: return "modes";
    case StageKind::jackknife: return "jackknife";
  }
  return "?";
}

std::string short_hash(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a 64: offset basis and prime
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
  return std::string(buf).substr(0, 10);
}

std::vector<std::string> split_words(const std::string& text, const std::string& what) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  char quote = 0;
  for (char c : text) {
    if (quote) {
      if (c == quote) quote = 0;
      else word += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      in_word = true;
    } else if (c == ' ' || c == '\t' || c == '\n') {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else {
      word += c;
      in_word = true;
    }
  }
  if (quote) throw ParameterError(what + ": unbalanced quote in '" + text + "'");
  if (in_word) words.push_back(word);
  return words;
}

std::size_t StudyPlan::ensemble_of(const std::string& preparation, double alpha_deg) const {
  for (std::size_t i = 0; i < stages.size(); ++i)
    if (stages[i].kind == StageKind::ensemble && stages[i].preparation == preparation &&
        stages[i].alpha_deg == alpha_deg)
      return i;
  return std::size_t(-1);
}

namespace {

std::string list_text(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ",") + format_double(x);
  return s;
}

void append(std::vector<std::string>& args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
}

// a:b:step with each number in one spelling ("18.0:23:0.50" -> "18:23:0.5").
std::string canonical_range(const std::string& text) {
  std::string out, part;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == ':') {
      out += (out.empty() ? "" : ":") + format_double(std::stod(part));
      part.clear();
    } else if (text[i] != ' ') {
      part += text[i];
    }
  }
  return out;
}

void finish(Stage& s, const StudyPlan& plan, const std::string& prefix, const char* area) {
  s.key = std::string("stage: ") + kind_name(s.kind) + "\nargs:";
  for (const auto& a : s.key_args) s.key += " " + a;
  if (!s.key_note.empty()) s.key += "\n" + s.key_note;
  // Modes read a fixed number of snapshots (in their key_note), not the whole ensemble.
  for (std::size_t i : s.inputs)
    s.key += "\ninput: " + plan.stages[i].folder + (s.kind == StageKind::modes ? "" : ", " + plan.stages[i].extent);
  s.key += "\n";
  s.folder = std::string(area) + "/" + prefix + "-" + short_hash(s.key);
}

std::string alpha_prefix(const std::string& prep, double alpha) { return prep + "_alpha" + format_double(alpha); }

}  // namespace

StudyPlan plan_study(const StudyParameters& p) {
  StudyPlan plan;
  const auto dem_words = split_words(p.dem_options, "DEM/extra options");
  const auto ensemble_words = split_words(p.ensemble_options, "ensembles/extra options");
  const auto fit_words = split_words(p.fit_options, "fits/extra options");
  const auto micro_words = split_words(p.micro_options, "micro/extra options");
  const auto modes_words = split_words(p.modes_options, "modes/extra options");
  const std::vector<std::string> layer{"--grains", std::to_string(p.grains), "--mu", format_double(p.mu), "--seed",
                                       std::to_string(p.seed)};

  if (p.critical)
    for (const auto& prep : p.preparations) {
      Stage s{StageKind::critical, prep};
      s.key_args = {"dem-layer", "critical", "--protocol", prep};
      append(s.key_args, layer);
      append(s.key_args, {"--alpha", canonical_range(p.critical_alpha), "--realizations",
                          std::to_string(p.critical_realizations)});
      if (p.critical_refine > 0) append(s.key_args, {"--refine", format_double(p.critical_refine)});
      if (p.critical_search != "grid") append(s.key_args, {"--search", p.critical_search});
      append(s.key_args, dem_words);
      finish(s, plan, prep, "critical");
      plan.stages.push_back(s);
    }

  const bool need_ensembles = p.ensembles || p.fits || p.micro || p.modes;
  if (need_ensembles)
    for (const auto& prep : p.preparations)
      for (double alpha : p.alphas_of(prep)) {
        if (plan.ensemble_of(prep, alpha) != std::size_t(-1)) continue;  // an angle listed twice
        Stage s{StageKind::ensemble, prep, alpha};
        s.key_args = {"dem-layer", "ensemble", "--protocol", prep, "--alpha", format_double(alpha)};
        append(s.key_args, layer);
        append(s.key_args, {"--theta", list_text(p.theta), "--positions", std::to_string(p.positions)});
        s.extent_args = {"--realizations", std::to_string(p.realizations)};
        s.extent = "realizations: " + std::to_string(p.realizations);
        append(s.key_args, dem_words);
        append(s.key_args, ensemble_words);
        finish(s, plan, alpha_prefix(prep, alpha), "ensembles");
        plan.stages.push_back(s);
      }

  const auto ensembles_of = [&](const std::string& prep) {
    std::vector<std::size_t> v;
    for (std::size_t i = 0; i < plan.stages.size(); ++i)
      if (plan.stages[i].kind == StageKind::ensemble && plan.stages[i].preparation == prep) v.push_back(i);
    return v;
  };
  if (p.fits)
    for (const auto& prep : p.preparations)
      for (const auto& model : p.fit_models)
        for (const auto& grading : model == "graded" ? p.fit_gradings : std::vector<std::string>{""}) {
          Stage s{StageKind::fit, prep};
          s.model = model;
          s.grading = grading;
          s.key_args = {"orthofit", "--scan", "--model", model, "--seed", std::to_string(p.fit_seed)};
          // The graded fit's extras are profiled: their Gauss-Newton errors alone misstate them.
          if (!grading.empty())
            append(s.key_args, {"--grading", grading, "--axis-starts", std::to_string(p.fit_axis_starts), "--profile"});
          append(s.key_args, fit_words);
          s.inputs = ensembles_of(prep);
          finish(s, plan, prep + "_" + model, "fits");
          plan.stages.push_back(s);
        }
  if (p.micro)
    for (const auto& prep : p.preparations)
      for (std::size_t e : ensembles_of(prep)) {
        Stage s{StageKind::micro, prep, plan.stages[e].alpha_deg};
        s.key_args = {"dem-layer", "micro"};
        append(s.key_args, micro_words);
        s.inputs = {e};
        finish(s, plan, alpha_prefix(prep, s.alpha_deg), "micro");
        plan.stages.push_back(s);
      }
  if (p.modes)
    for (const auto& prep : p.preparations) {
      if (std::find(p.modes_preparations.begin(), p.modes_preparations.end(), prep) == p.modes_preparations.end())
        continue;
      for (std::size_t e : ensembles_of(prep)) {
        Stage s{StageKind::modes, prep, plan.stages[e].alpha_deg};
        s.key_args = {"dem-layer", "modes", "--response", format_double(p.modes_theta)};
        // The first min(k, realizations) static snapshots: the same files when the ensemble grows past k.
        s.key_note = "snapshots per alpha: " + std::to_string(std::min(p.modes_snapshots, p.realizations));
        append(s.key_args, modes_words);
        s.inputs = {e};
        finish(s, plan, alpha_prefix(prep, s.alpha_deg), "modes");
        plan.stages.push_back(s);
      }
    }
  // The script reads the model, seed and options from the fit's own command,
  // so the fit's folder (keyed by them and by its ensembles) is its key.
  // Only the model of record's: a graded scan costs ten homogeneous ones.
  if (p.fits && p.fit_jackknife)
    for (std::size_t f = 0, n = plan.stages.size(); f < n; ++f) {
      if (plan.stages[f].kind != StageKind::fit || plan.stages[f].model != p.fit_models.front()) continue;
      Stage s{StageKind::jackknife, plan.stages[f].preparation};
      s.model = plan.stages[f].model;
      s.key_args = {"jackknife_fits.py"};
      if (p.fit_jackknife_groups > 0) append(s.key_args, {"--groups", std::to_string(p.fit_jackknife_groups)});
      s.inputs = {f};
      finish(s, plan, s.preparation + "_" + s.model, "jackknife");
      plan.stages.push_back(s);
    }
  return plan;
}

}  // namespace granular::study
