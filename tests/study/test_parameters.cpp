// The .prm format: defaults, round trip, the shipped presets, bad values.
#include "granular_study/study_parameters.hpp"
#include "study_test_support.hpp"

#include <gtest/gtest.h>

#include <sstream>

using namespace granular::study;
using study_test::ScratchDir;
using study_test::write_file;

namespace {

// The one-line message of a refused file.
std::string refusal(const std::string& prm_text) {
  ScratchDir dir;
  try {
    read_parameters(write_file(dir.file("bad.prm"), prm_text));
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace

TEST(StudyParameters, AnEmptyFileGivesTheDocumentedDefaults) {
  ScratchDir dir;
  const StudyParameters p = read_parameters(write_file(dir.file("empty.prm"), "# nothing set\n"));
  const StudyParameters d;
  EXPECT_EQ(p.preparations, (std::vector<std::string>{"GG", "RL"}));
  EXPECT_EQ(p.grains, 3600);
  EXPECT_EQ(p.mu, 0.5);
  EXPECT_EQ(p.theta, d.theta);
  EXPECT_EQ(p.alpha, d.alpha);
  EXPECT_EQ(p.fit_models, (std::vector<std::string>{"spectral+fem"}));
  EXPECT_EQ(p.fit_gradings, (std::vector<std::string>{"linear"}));
  EXPECT_EQ(p.realizations, 150);
  EXPECT_TRUE(p.critical && p.ensembles && p.fits && p.micro && p.modes);
  EXPECT_EQ(p.modes_preparations, (std::vector<std::string>{"GG"}));
  EXPECT_EQ(p.launcher, "");
  EXPECT_EQ(p.critical_refine, 0);
}

TEST(StudyParameters, PrintedParametersReadBackToTheSameValues) {
  StudyParameters p;
  p.preparations = {"RL"};
  p.grains = 200;
  p.mu = 0.1;
  p.alpha["RL"] = {0, 2.5, 19.75};
  p.theta = {-45, 45};
  p.dem_options = "--kn 1e3 --budget 600000";
  p.fit_models = {"spectral", "fem", "graded"};
  p.fit_gradings = {"surface-shear", "linear-rotation"};
  p.fit_axis_starts = 5;
  p.launcher = "mpirun -np 8 --hostfile hosts";
  p.modes = false;
  p.critical_alpha = "12:22:1";
  p.critical_refine = 0.25;
  p.fit_jackknife = true;
  p.fit_jackknife_groups = 12;
  std::ostringstream text;
  write_parameters(text, p);
  ScratchDir dir;
  const StudyParameters q = read_parameters(write_file(dir.file("p.prm"), text.str()));
  EXPECT_EQ(q.preparations, p.preparations);
  EXPECT_EQ(q.grains, 200);
  EXPECT_EQ(q.mu, 0.1);
  EXPECT_EQ(q.alphas_of("RL"), p.alphas_of("RL"));
  EXPECT_EQ(q.theta, p.theta);
  EXPECT_EQ(q.dem_options, p.dem_options);
  EXPECT_EQ(q.fit_models, p.fit_models);
  EXPECT_EQ(q.fit_gradings, p.fit_gradings);
  EXPECT_EQ(q.fit_axis_starts, 5);
  EXPECT_EQ(q.launcher, p.launcher);
  EXPECT_FALSE(q.modes);
  EXPECT_EQ(q.critical_alpha, "12:22:1");
  EXPECT_EQ(q.critical_refine, 0.25);
  EXPECT_TRUE(q.fit_jackknife);
  EXPECT_EQ(q.fit_jackknife_groups, 12);
  // Documented: every entry has its comment.
  EXPECT_NE(text.str().find("# Coulomb friction coefficient."), std::string::npos);
}

TEST(StudyParameters, TheShippedPresetsAreValid) {
  for (const char* name : {"quick", "paper"}) {
    const StudyParameters p = read_parameters(std::string(GRANULAR_STUDY_PRESETS) + "/" + name + ".prm");
    EXPECT_FALSE(p.alphas_of("GG").empty()) << name;
  }
  const StudyParameters paper = read_parameters(std::string(GRANULAR_STUDY_PRESETS) + "/paper.prm");
  EXPECT_EQ(paper.grains, 3600);
  EXPECT_EQ(paper.preparations, (std::vector<std::string>{"GG", "RL"}));
  EXPECT_GE(paper.alphas_of("GG").size(), 9u);
  EXPECT_GE(paper.alphas_of("RL").size(), 9u);
  EXPECT_GT(paper.critical_refine, 0);
  EXPECT_EQ(paper.critical_search, "bisection");
}

TEST(StudyParameters, BadValuesAreRefusedInOneLineNamingTheParameter) {
  const auto check = [](const std::string& prm, const std::string& name) {
    const std::string msg = refusal(prm);
    EXPECT_NE(msg.find(name), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_NE(msg.find("bad.prm"), std::string::npos) << msg;
  };
  check("subsection DEM\n  set grains = abc\nend\n", "grains");
  check("subsection DEM\n  set grains = 0\nend\n", "grains");
  check("subsection DEM\n  set preparations = GG, XX\nend\n", "preparations");
  check("subsection ensembles\n  set theta = -60, 95\nend\n", "ensembles/theta");
  check("subsection ensembles\n  set alpha GG = 0, 90\nend\n", "ensembles/alpha GG");
  check("subsection critical angle\n  set alpha = 18:x:1\nend\n", "critical angle/alpha");
  check("subsection critical angle\n  set alpha = 12:22:1\n  set refine step = 1\nend\n",
        "critical angle/refine step");
  check("subsection critical angle\n  set alpha = 17\n  set refine step = 0.25\nend\n",
        "critical angle/refine step");
  check("subsection critical angle\n  set refine step = -0.25\nend\n", "refine step");
  check("subsection critical angle\n  set alpha = 17\n  set search = bisection\nend\n", "critical angle/search");
  check("subsection critical angle\n  set search = binary\nend\n", "search");
  check("subsection fits\n  set models = magic\nend\n", "models");
  check("subsection fits\n  set grading = quadratic\nend\n", "grading");
  check("subsection fits\n  set grading = linear, rotation, linear\nend\n", "fits/grading");
  check("subsection fits\n  set jackknife groups = -2\nend\n", "jackknife groups");
  check("subsection fits\n  set axis starts = 0\nend\n", "axis starts");
  check("subsection fits\n  set jackknife = maybe\nend\n", "jackknife");
  check("subsection execution\n  set threads = -1\nend\n", "threads");
  check("set no such thing = 1\n", "no such thing");
  check("subsection DEM\n  set preparations = RL\nend\nsubsection ensembles\n  set alpha RL =\nend\n",
        "ensembles/alpha RL");
}

TEST(StudyParameters, AMissingFileIsNamed) {
  try {
    read_parameters("/no/such/study.prm");
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/study.prm"), std::string::npos);
  }
}

// run --set: entries changed after the file, checked like its own lines; the
// paper preset grown in steps (fewer packings first, the critical scan later).
TEST(StudyParameters, OverridesChangeEntriesAfterTheFile) {
  const std::string paper = std::string(GRANULAR_STUDY_PRESETS) + "/paper.prm";
  const StudyParameters p = read_parameters(paper, " ensembles/realizations = 12 ;critical angle/enabled=false;");
  const StudyParameters q = read_parameters(paper);
  EXPECT_EQ(p.realizations, 12);
  EXPECT_FALSE(p.critical);
  EXPECT_EQ(q.realizations, 100);
  EXPECT_TRUE(q.critical);
  EXPECT_EQ(p.alphas_of("GG"), q.alphas_of("GG"));
  EXPECT_EQ(read_parameters(paper, "DEM/mu = 0.1").mu, 0.1);
  for (const char* bad : {"ensembles/realizations", "ensembles/no such = 1", "nowhere/realizations = 1",
                          "ensembles/realizations = many", "critical angle/enabled = maybe"}) {
    try {
      read_parameters(paper, bad);
      ADD_FAILURE() << "accepted --set '" << bad << "'";
    } catch (const ParameterError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind("--set '", 0), 0u) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }
}
