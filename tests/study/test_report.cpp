// The report's sections built from fit tables: the comparison with other
// studies ('report/compare with': their fits beside this study's, labelled by
// what sets them apart, with the drop of the moduli and its propagated error;
// a study not run yet leaves a line instead of failing the report), the tau
// verdict, and the jackknife errors beside the stated ones.
#include "granular_study/study_report.hpp"
#include "study_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

using namespace granular::study;
using study_test::read_file;
using study_test::ScratchDir;
using study_test::write_file;
namespace fs = std::filesystem;

namespace {

StudyParameters tiny(const std::string& out, double mu, const std::string& dem_options) {
  StudyParameters p;
  p.output_folder = out;
  p.preparations = {"GG"};
  p.grains = 150;
  p.mu = mu;
  p.dem_options = dem_options;
  p.alpha = {{"GG", {0, 10}}};
  p.fit_models = {"spectral"};
  p.compare_with = {};
  return p;
}

// A study folder whose only done stages are its fits: G/E1 and E2/E1 go from
// `first` at alpha 0 to `first / drop` at alpha 10 (`rl_drop` for RL, the
// same when 0), each with a 2.5 % error; tau is `tau` (+- 1 deg) at every alpha.
void fitted_study(const StudyParameters& p, double first, double drop, double tau = 90, double rl_drop = 0) {
  const StudyPlan plan = plan_study(p);
  const StudyFolder f(p.output_folder);
  fs::create_directories(p.output_folder);
  std::ostringstream prm;
  write_parameters(prm, p);
  write_file(p.output_folder + "/study.prm", prm.str());
  for (const Stage& s : plan.stages) {
    if (s.kind != StageKind::fit) continue;
    fs::create_directories(f.path(s));
    std::ostringstream t;
    t << "# kind: orthofit-scan\n"
         "alpha_deg,preparation,G_over_E1,G_over_E1_err,E2_over_E1,E2_over_E1_err,nu21,nu21_err,tau_deg,tau_deg_err,"
         "chi2_per_dof,n_points\n";
    const double d = s.preparation == "RL" && rl_drop > 0 ? rl_drop : drop;
    for (const double alpha : {0.0, 10.0}) {
      const double v = alpha == 0 ? first : first / d;
      t << alpha << "," << s.preparation << "," << v << "," << 0.025 * v << "," << v << "," << 0.025 * v << ",0.3,0.01," << tau
        << ",1,1.2,100\n";
    }
    write_file(f.path(s) + "/scan.csv", t.str());
    f.mark_done(s);
  }
}

}  // namespace

TEST(StudyReport, ComparedStudiesAppearBesideThisOne) {
  ScratchDir dir;
  StudyParameters own = tiny(dir.file("mu0.5"), 0.5, "");
  const StudyParameters rolling = tiny(dir.file("rolling"), 0.1, "--contact-law linear-rolling");
  own.compare_with = {rolling.output_folder, dir.file("not_run_yet")};
  fitted_study(own, 0.4, 2);
  fitted_study(rolling, 0.5, 1.25);

  const std::string path = write_report(own, plan_study(own), StudyFolder(own.output_folder), "test");
  const std::string report = read_file(path);
  EXPECT_NE(report.find("## Beyond the paper"), std::string::npos) << report;
  // Drops 2 and 1.25, errors 2 x sqrt(2) x 0.025 = 0.071 and 1.25 x sqrt(2) x 0.025 = 0.044.
  EXPECT_NE(report.find("| this study: 150 grains, mu 0.5 | GG | n/a | 0 to 10 | 0.400 ± 0.010 | 2.000 ± 0.071 |"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("| 150 grains, mu 0.1, --contact-law linear-rolling | GG | n/a | 0 to 10 | 0.500 ± 0.013 | "
                        "1.250 ± 0.044 |"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("`" + dir.file("not_run_yet") + "`: not shown ("), std::string::npos) << report;
  // The figure script gets both studies' tables, labelled (commas of a label become ';').
  const std::string sources = read_file(own.output_folder + "/figures/sources.csv");
  EXPECT_NE(sources.find(",this study: 150 grains; mu 0.5\n"), std::string::npos) << sources;
  EXPECT_NE(sources.find(rolling.output_folder + "/fits/"), std::string::npos) << sources;
  EXPECT_NE(sources.find(",150 grains; mu 0.1; --contact-law linear-rolling\n"), std::string::npos) << sources;
  EXPECT_TRUE(fs::exists(own.output_folder + "/figures/compare_moduli.png"));

  // The parameter reads back from the file the run writes.
  std::ostringstream prm;
  write_parameters(prm, own);
  write_file(dir.file("own.prm"), prm.str());
  EXPECT_EQ(read_parameters(dir.file("own.prm")).compare_with, own.compare_with);
}

// The paper's tau = 93 deg at alpha = 0 puts the stiff axis (1, E1 >= E2)
// along t; tau is a direction, so -87 deg is the same axis, and 0 deg (the
// stiff axis along n) differs.
TEST(StudyReport, TauAtZeroTiltIsComparedAsTheStiffAxisDirection) {
  ScratchDir dir;
  const auto tau_verdict = [&](double tau) {
    const StudyParameters p = tiny(dir.file("tau" + std::to_string(tau)), 0.5, "");
    fitted_study(p, 0.4, 2, tau);
    for (const Comparison& c : compare_with_paper(p, plan_study(p), StudyFolder(p.output_folder)))
      if (c.statement.rfind("tau at alpha = 0", 0) == 0) return c.verdict + ": " + c.measured;
    return std::string("no tau statement");
  };
  EXPECT_EQ(tau_verdict(90), "agrees: 90.0 ± 1.0 deg: the stiff axis along t, 3.0 deg from the paper's");
  EXPECT_EQ(tau_verdict(-87), "agrees: -87.0 ± 1.0 deg: the stiff axis along t, 0.0 deg from the paper's");
  EXPECT_EQ(tau_verdict(0), "differs: 0.0 ± 1.0 deg: the stiff axis along n, 87.0 deg from the paper's");
  EXPECT_EQ(tau_verdict(-0.01), "differs: 0.0 ± 1.0 deg: the stiff axis along n, 87.0 deg from the paper's");
}

// The verdict stays the homogeneous fit's (the paper's model); each graded
// fit's axis at the base is stated beside it.
TEST(StudyReport, TheTauVerdictNamesTheGradedFitsAxisBesideTheHomogeneousOne) {
  ScratchDir dir;
  StudyParameters p = tiny(dir.file("graded"), 0.5, "");
  p.fit_models = {"spectral", "graded"};
  p.fit_gradings = {"linear", "anisotropy"};
  fitted_study(p, 0.4, 2, 0);
  std::string tau;
  for (const Comparison& c : compare_with_paper(p, plan_study(p), StudyFolder(p.output_folder)))
    if (c.statement.rfind("tau at alpha = 0", 0) == 0) tau = c.verdict + ": " + c.measured;
  EXPECT_EQ(tau, "differs: 0.0 ± 1.0 deg: the stiff axis along n, 87.0 deg from the paper's; the graded fits' axis at "
                 "the base: anisotropy 0.0 ± 1.0, linear 0.0 ± 1.0 deg");
}

// "A weaker drop than GG" (RL) is decided only by more than two combined
// errors.  G/E1 0.4 -> 0.4 / drop with 2.5 % errors at both ends: the drop's
// error is drop x sqrt(2) x 0.025, so GG's 2 +- 0.0707 against RL's 1.25 +-
// 0.0442 is 0.750 +- 0.083 (agrees), against 1.95 +- 0.0689 is 0.050 +- 0.099
// (within errors) and against 2.3 +- 0.0813 is -0.30 +- 0.11 (differs).
TEST(StudyReport, TheWeakerDropOfRlIsDecidedBeyondTwoErrors) {
  ScratchDir dir;
  const auto rl_verdict = [&](double rl_drop) {
    StudyParameters p = tiny(dir.file("rl" + std::to_string(rl_drop)), 0.5, "");
    p.preparations = {"GG", "RL"};
    p.alpha["RL"] = {0, 10};
    fitted_study(p, 0.4, 2, 90, rl_drop);
    for (const Comparison& c : compare_with_paper(p, plan_study(p), StudyFolder(p.output_folder)))
      if (c.statement == "G/E1 drops from small alpha to near alpha_c and stays finite (RL)")
        return c.verdict + ": " + c.measured;
    return std::string("no RL statement");
  };
  EXPECT_EQ(rl_verdict(1.25), "agrees: ratio 1.250 ± 0.044 between alpha = 0 and 10 deg; last 0.3200 ± 0.0080; "
                              "GG 2.000 ± 0.071, GG - RL 0.750 ± 0.083");
  EXPECT_EQ(rl_verdict(1.95), "within errors: ratio 1.950 ± 0.069 between alpha = 0 and 10 deg; last 0.2051 ± "
                              "0.0051; GG 2.000 ± 0.071, GG - RL 0.050 ± 0.099");
  EXPECT_EQ(rl_verdict(2.3), "differs: ratio 2.300 ± 0.081 between alpha = 0 and 10 deg; last 0.1739 ± 0.0043; "
                             "GG 2.000 ± 0.071, GG - RL -0.30 ± 0.11");
  EXPECT_EQ(rl_verdict(0.9).substr(0, 8), "differs:");  // a rise is no drop, whatever GG does
}

// A graded fit's table (orthofit --scan --model graded --profile) shows its
// grading's parameters with their errors, the bulk parameter each is most
// correlated with (largest |corr|, a NaN skipped), the profile interval
// (open where the table says so), how many errors away the homogeneous layer
// is, and the homogeneous chi2/dof beside its own; the model of record's
// table keeps its columns.  Homogeneous layer at alpha 0: chi2 rises by
// 4.11 x 3126 - 3.5 x 3125 = 1909.36, over the threshold 30: sqrt(63.65) =
// 7.98 -> 8.0; at 10, the same chi2/dof, by 5.25 x (3126 - 3125) = 5.25
// over 25: sqrt(0.21) = 0.46 -> 0.5.
TEST(StudyReport, AGradedFitShowsItsGradingAndBothChiSquares) {
  ScratchDir dir;
  StudyParameters p = tiny(dir.file("graded"), 0.5, "");
  p.fit_models = {"spectral", "graded"};
  p.fit_gradings = {"linear", "linear-rotation"};
  fitted_study(p, 0.4, 2);
  const StudyPlan plan = plan_study(p);
  const StudyFolder f(p.output_folder);
  for (const Stage& s : plan.stages)
    if (s.kind == StageKind::fit && s.grading == "linear-rotation")
      write_file(f.path(s) + "/scan.csv",
                 "# kind: orthotropic-fit-scan\n# grading: linear-rotation\n"
                 "alpha_deg,preparation,G_over_E1,G_over_E1_err,E2_over_E1,E2_over_E1_err,nu21,nu21_err,tau_deg,"
                 "tau_deg_err,chi2_per_dof,n_points,model,load_depth_over_h,surface_ratio,surface_ratio_err,"
                 "surface_rotation_deg,surface_rotation_deg_err,corr_surface_ratio_G_over_E1,"
                 "corr_surface_ratio_E2_over_E1,corr_surface_ratio_nu21,corr_surface_ratio_tau_deg,"
                 "corr_surface_rotation_deg_G_over_E1,corr_surface_rotation_deg_E2_over_E1,"
                 "corr_surface_rotation_deg_nu21,corr_surface_rotation_deg_tau_deg,surface_ratio_profile_low,"
                 "surface_ratio_profile_high,surface_ratio_profile_open,surface_ratio_profile_threshold,"
                 "surface_rotation_deg_profile_low,surface_rotation_deg_profile_high,surface_rotation_deg_profile_open,"
                 "surface_rotation_deg_profile_threshold,homogeneous_chi2_per_dof\n"
                 "0,GG,0.4,0.01,0.8,0.02,0.2,0.01,-2,1,3.2,3130,fem-graded,0,0.8,0.02,3,1,0.1,-0.2,0.05,-0.5,"
                 "0.1,0.2,0.1,-0.7,0.78,0.82,,30,2,4,,30,4.11\n");
    else if (s.kind == StageKind::fit && s.model == "graded")
      write_file(f.path(s) + "/scan.csv",
                 "# kind: orthotropic-fit-scan\n# grading: linear\n"
                 "alpha_deg,preparation,G_over_E1,G_over_E1_err,E2_over_E1,E2_over_E1_err,nu21,nu21_err,tau_deg,"
                 "tau_deg_err,chi2_per_dof,n_points,model,load_depth_over_h,surface_ratio,surface_ratio_err,"
                 "corr_surface_ratio_G_over_E1,corr_surface_ratio_E2_over_E1,corr_surface_ratio_nu21,"
                 "corr_surface_ratio_tau_deg,surface_ratio_profile_low,surface_ratio_profile_high,"
                 "surface_ratio_profile_open,surface_ratio_profile_threshold,homogeneous_chi2_per_dof\n"
                 "0,GG,0.41,0.01,0.8,0.02,0.2,0.01,1,1,3.5,3130,fem-graded,0,0.56,0.05,0.1,-0.2,0.05,-0.93,"
                 "0.53,0.6,,30,4.11\n"
                 "10,GG,0.36,0.01,0.7,0.02,0.2,0.01,-30,1,5.25,3130,fem-graded,0,1,0.8,0.3,0.61,-0.2,nan,"
                 "0.41,1,high,25,5.25\n");
  const std::string report = read_file(write_report(p, plan, f, "test"));
  EXPECT_NE(report.find("### GG, model graded (grading linear; the bulk's moduli)\n\n| alpha (deg) | G/E1 | E2/E1 | "
                        "nu21 | tau (deg) | surface_ratio | its strongest correlation | its profile interval | "
                        "homogeneous layer at (errors) | chi2/dof | chi2/dof homogeneous | "
                        "points |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n"
                        "| 0 | 0.410 ± 0.010 | 0.800 ± 0.020 | 0.200 ± 0.010 | 1.0 ± 1.0 | 0.560 ± 0.050 | -0.93 (tau) | "
                        "[0.530, 0.600] | 8.0 | 3.50 | 4.11 | 3130 |\n"
                        "| 10 | 0.360 ± 0.010 | 0.700 ± 0.020 | 0.200 ± 0.010 | -30.0 ± 1.0 | 1.00 ± 0.80 | 0.61 (E2/E1) | "
                        "[0.410, 1.000] open above | 0.5 | 5.25 | 5.25 | 3130 |"),
            std::string::npos)
      << report;
  // Two extras: each with its correlation and interval, and no distance to the homogeneous layer.
  EXPECT_NE(report.find("### GG, model graded (grading linear-rotation; the bulk's moduli)\n\n| alpha (deg) | G/E1 | "
                        "E2/E1 | nu21 | tau (deg) | surface_ratio | its strongest correlation | its profile interval | "
                        "surface_rotation_deg | its strongest correlation | its profile interval | chi2/dof | "
                        "chi2/dof homogeneous | points |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n"
                        "| 0 | 0.400 ± 0.010 | 0.800 ± 0.020 | 0.200 ± 0.010 | -2.0 ± 1.0 | 0.800 ± 0.020 | -0.50 (tau) | "
                        "[0.780, 0.820] | 3.0 ± 1.0 | -0.70 (tau) | [2.000, 4.000] | 3.20 | 4.11 | 3130 |\n\n"
                        "The layer's E1, E2, G scale with the height as r + (1 - r) depth"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("In the graded tables, 'its strongest correlation'"), std::string::npos) << report;
  EXPECT_NE(report.find("### GG, model spectral\n\n| alpha (deg) | G/E1 | E2/E1 | nu21 | tau (deg) | chi2/dof | points |\n"
                        "|---|---|---|---|---|---|---|\n"),
            std::string::npos)
      << report;
  // Drawn (fit/study/scripts/study_figures.py), and shown.
  EXPECT_TRUE(fs::exists(p.output_folder + "/figures/fig3_graded.png"));
  EXPECT_NE(report.find("](figures/fig3_graded.png)"), std::string::npos) << report;
}

// The jackknife section: what to set while the study has no jackknife stage
// done, then the stage's table, each error with its ratio to the stated one
// (0.0088 / 0.004 = 2.2); the drops and tau of 'Against the paper' then use
// the jackknife errors, and so do the error bars of Fig. 3.  G/E1 0.4 -> 0.2 with jackknife errors 0.0088 and
// 0.0060: ratio 2 +- 2 hypot(0.0088 / 0.4, 0.0060 / 0.2) = 2 +- 0.0744 (the
// stated 2.5 % errors give +- 0.0707); E2/E1 with 0.02 and 0.005: 2 +- 2
// hypot(0.05, 0.025) = 2 +- 0.112.
TEST(StudyReport, JackknifeErrorsAppearBesideTheStatedOnesAndServeTheVerdicts) {
  ScratchDir dir;
  StudyParameters p = tiny(dir.file("jk"), 0.5, "");
  p.fit_jackknife = true;
  p.compare_with = {dir.file("not_run_yet")};  // for the section "Beyond the paper"
  fitted_study(p, 0.4, 2);
  const StudyPlan plan = plan_study(p);
  const StudyFolder f(p.output_folder);
  const auto report = [&] { return read_file(write_report(p, plan, f, "test")); };
  const std::string before = report();
  EXPECT_NE(before.find("## Jackknife errors of the fits\n\nNot computed: `fits/jackknife = true`"), std::string::npos)
      << before;
  EXPECT_NE(before.find("ratio 2.000 ± 0.071 between alpha = 0 and 10 deg; last 0.2000 ± 0.0050 |"), std::string::npos)
      << before;

  const Stage* jackknife = nullptr;
  for (const Stage& s : plan.stages)
    if (s.kind == StageKind::jackknife) jackknife = &s;
  ASSERT_NE(jackknife, nullptr);
  fs::create_directories(f.path(*jackknife));
  write_file(f.path(*jackknife) + "/jackknife.csv",
             "# kind: jackknife-fit-errors\n"
             "preparation,alpha_deg,sets,model,G_over_E1,G_over_E1_err,G_over_E1_jackknife_err,G_over_E1_ratio,"
             "E2_over_E1,E2_over_E1_err,E2_over_E1_jackknife_err,E2_over_E1_ratio,nu21,nu21_err,nu21_jackknife_err,"
             "nu21_ratio,tau_deg,tau_deg_err,tau_deg_jackknife_err,tau_deg_ratio\n"
             "GG,0,12,spectral,0.4,0.004,0.0088,2.2,0.4,0.01,0.02,2,0.25,0.002,0.008,4,90,1,1.3,1.3\n"
             "GG,10,12,spectral,0.2,0.005,0.006,1.2,0.2,0.005,0.005,1,0.25,0.002,0.008,4,90,1,1.3,1.3\n");
  f.mark_done(*jackknife);
  const std::string after = report();
  EXPECT_NE(after.find("| GG | spectral | 0 | 12 | 0.4000 ± 0.0088 (2.2) | 0.400 ± 0.020 (2.0) | 0.2500 ± 0.0080 (4.0) | "
                       "90.0 ± 1.3 (1.3) |"),
            std::string::npos)
      << after;
  EXPECT_NE(after.find("(" + jackknife->folder + "/jackknife.csv)"), std::string::npos) << after;
  EXPECT_EQ(after.find("Not computed"), std::string::npos);
  EXPECT_NE(after.find("ratio 2.000 ± 0.074 between alpha = 0 and 10 deg; last 0.2000 ± 0.0060 (jackknife errors)"),
            std::string::npos)
      << after;
  EXPECT_NE(after.find("ratio 2.00 ± 0.11 between alpha = 0 and 10 deg; last 0.2000 ± 0.0050 (jackknife errors)"),
            std::string::npos)
      << after;
  EXPECT_NE(after.find("90.0 ± 1.3 deg (jackknife error): the stiff axis along t"), std::string::npos) << after;
  // So do the values at the smallest alpha in "Beyond the paper".
  EXPECT_NE(after.find("| 0 to 10 | 0.4000 ± 0.0088 | 2.000 ± 0.074 | 0.400 ± 0.020 | 2.00 ± 0.11 | 90.0 ± 1.3 |"),
            std::string::npos)
      << after;
  // Fig. 3 draws them too (fit/scripts/plot_scan.py --errors), and its caption says so.
  EXPECT_NE(before.find("versus alpha (one-sigma errors, as the fit states them)"), std::string::npos) << before;
  const std::string sources = read_file(p.output_folder + "/figures/sources.csv");
  EXPECT_NE(sources.find("\njackknife,GG,,spectral," + f.path(*jackknife) + "/jackknife.csv,\n"), std::string::npos)
      << sources;
  EXPECT_NE(after.find("versus alpha (one-sigma errors: the jackknife over packings for filled points, the fit's "
                       "stated errors for open ones)"),
            std::string::npos)
      << after;
}

// The stiff axis beside the axis of most contact normals (the micro stage's
// theta2, deg from n toward +t like tau), taken modulo 180 deg: packings at
// 87, 89 and -89 deg about the mean moments' axis of 88 deg are deviations
// -1, +1, +3, so 89.0 +- 2 / sqrt(3) = 89.0 +- 1.2 deg, 1.0 deg from tau = 90.
TEST(StudyReport, TheStiffAxisIsSetBesideTheAxisOfMostContacts) {
  ScratchDir dir;
  const StudyParameters p = tiny(dir.file("fabric"), 0.5, "");
  fitted_study(p, 0.4, 2, 90);
  const StudyPlan plan = plan_study(p);
  const StudyFolder f(p.output_folder);
  for (const Stage& s : plan.stages) {
    if (s.kind != StageKind::micro || s.alpha_deg != 0) continue;
    fs::create_directories(f.path(s));
    const double two_axis = 2 * 88 * std::acos(-1.0) / 180;
    std::ostringstream summary;
    summary.precision(17);
    summary << "# kind: micro-summary\npreparation,alpha_deg,n_snapshots,phi,phi_err,a2,a2_err,mean_cos2,mean_sin2\n"
            << "GG,0,3,0.82,0.001,0.1,0.01," << 0.05 * std::cos(two_axis) << "," << 0.05 * std::sin(two_axis) << "\n";
    write_file(f.path(s) + "/micro_summary.csv", summary.str());
    write_file(f.path(s) + "/micro_snapshots.csv",
               "# kind: micro-snapshots\nfile,preparation,alpha_deg,a2,theta2_deg\na,GG,0,0.1,87\nb,GG,0,0.1,89\n"
               "c,GG,0,0.1,-89\n");
    f.mark_done(s);
  }
  const std::string report = read_file(write_report(p, plan, f, "test"));
  EXPECT_NE(report.find("| 0.100 ± 0.010 | 89.0 ± 1.2 |"), std::string::npos) << report;
  EXPECT_NE(report.find("90.0 ± 1.0 deg: the stiff axis along t, 3.0 deg from the paper's; the axis of most contacts "
                        "(micro) is at 89.0 ± 1.2 deg, 1.0 deg from the stiff one"),
            std::string::npos)
      << report;
  EXPECT_TRUE(fs::exists(p.output_folder + "/figures/fig4_fabric_axis.png"));
  // This summary has no Z column: Fig. 4 is left out with a one-line message, not drawn from a partial table.
  EXPECT_FALSE(fs::exists(p.output_folder + "/figures/fig4_micro.png"));
}
