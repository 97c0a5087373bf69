// The study's report: OUTDIR/report.md with the paper's figures (PNG, drawn
// by fit/study/scripts/study_figures.py), a table of every fitted number
// with its uncertainty, and the paper's statements side by side with the
// measured ones, each marked agrees / differs / within errors / not measured.  Uses whatever
// stages are done; a partial study gives a partial report.
#pragma once

#include "granular_study/study_folder.hpp"
#include "granular_io/csv_table.hpp"

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace granular::study {

// One paper statement and the measured value.
struct Comparison {
  Comparison(std::string s, std::string p) : statement(std::move(s)), paper(std::move(p)) {}
  std::string statement, paper, measured, verdict;  // verdict: agrees, differs, within errors, not measured
};

// The comparisons of the paper's statements with the done stages.
std::vector<Comparison> compare_with_paper(const StudyParameters& p, const StudyPlan& plan, const StudyFolder& folder);

// Writes the figures and report.md; returns the report's path.
std::string write_report(const StudyParameters& p, const StudyPlan& plan, const StudyFolder& folder,
                         const std::string& command);

}  // namespace granular::study
