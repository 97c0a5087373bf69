// Every output header names the version of the source that wrote it, next to
// the command, through the one header writer.
#include "granular_io/header_lines.hpp"
#include "granular_io/profile.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <sstream>

using namespace granular;

namespace {

std::string lines_of(const Header& h) {
  std::ostringstream out;
  write_header_lines(out, h);
  return out.str();
}

}  // namespace

TEST(HeaderLines, VersionIsGitDescribeOrUnknown) {
  // git describe --always --dirty --tags prints an abbreviated hash, TAG-N-gHASH, or a tag
  // when HEAD is tagged, each with -dirty when the tree is modified; "unknown" outside git.
  const std::string v = source_version();
  const std::regex described(R"(([0-9a-f]{7,40}|\S+-[0-9]+-g[0-9a-f]{7,40}|\S+?)(-dirty)?)");
  EXPECT_TRUE(v == "unknown" || std::regex_match(v, described)) << v;
  EXPECT_FALSE(v.empty());
}

TEST(HeaderLines, VersionFollowsTheCommand) {
  Header h;
  h.set("kind", "k");
  h.set("seed", "7");
  h.set("command", "prog --seed 7");
  h.set("alpha_deg", "10");
  const std::string v = source_version();
  EXPECT_EQ(lines_of(h), "# kind: k\n# seed: 7\n# command: prog --seed 7\n# version: " + v + "\n# alpha_deg: 10\n");
}

TEST(HeaderLines, AVersionReadBackIsReplacedInPlaceAndOneIsAddedWithoutACommand) {
  Header read_back;
  read_back.set("kind", "k");
  read_back.set("version", "0123abc-dirty");
  read_back.set("command", "old");
  EXPECT_EQ(lines_of(read_back), "# kind: k\n# version: " + std::string(source_version()) + "\n# command: old\n");
  Header bare;
  bare.set("kind", "k");
  EXPECT_EQ(lines_of(bare), "# kind: k\n# version: " + std::string(source_version()) + "\n");
}

TEST(HeaderLines, ProfileFilesCarryTheVersion) {
  Profile p;
  p.header.set("kind", "stress-response-profile");
  p.header.set("seed", "3");
  p.header.set("command", "make-it");
  p.t_over_h = {-1, 0, 1};
  p.sigma_nn = {0, 1, 0};
  p.sigma_tn = {0, 0, 0};
  std::ostringstream out;
  write_profile(out, p);
  EXPECT_NE(out.str().find("# command: make-it\n# version: " + std::string(source_version()) + "\n"),
            std::string::npos)
      << out.str();
}
