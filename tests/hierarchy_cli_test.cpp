// The cut hierarchy through the CLI: --parts, --max-parts and the warning for a count the
// shape does not allow, and a coarser faces.seg derived from report.json alone (the rule
// docs/cli.md gives, written here independently of the library's coarserParts).
#ifdef SEALDEC_CLI

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "cli_run.h"
#include "sealdec/seg_io.h"

namespace fs = std::filesystem;
using namespace sealdec;
using test::Run;
using test::Scratch;
using test::sealdecCli;

namespace {

nlohmann::json report(const fs::path& dir) { return nlohmann::json::parse(std::ifstream(dir / "report.json")); }

/// The finest faces.seg of `dir` taken to the level of its first k cuts, from report.json:
/// each part's node followed up while it is S + 2k or more.
std::vector<std::int32_t> coarserSeg(const fs::path& dir, int k) {
  const nlohmann::json j = report(dir);
  const int solids = j["hierarchy"]["solids"];
  std::map<int, int> parent;
  for (const auto& cut : j["cuts"])
    for (const auto& child : cut["children"]) parent[child.get<int>()] = cut["node"].get<int>();
  std::vector<int> level;
  for (const auto& part : j["parts"]) {
    int node = part["node"];
    while (node >= solids + 2 * k) node = parent.at(node);
    level.push_back(node);
  }
  std::vector<std::int32_t> seg = readSeg(dir / "faces.seg");
  for (std::int32_t& label : seg) label = level.at(label);
  return seg;
}

/// Whether two labellings are the same partition of the faces.
bool samePartition(const std::vector<std::int32_t>& a, const std::vector<std::int32_t>& b) {
  if (a.size() != b.size()) return false;
  std::map<std::int32_t, std::int32_t> ab, ba;
  for (std::size_t f = 0; f < a.size(); ++f)
    if (ab.emplace(a[f], b[f]).first->second != b[f] || ba.emplace(b[f], a[f]).first->second != a[f]) return false;
  return true;
}

}  // namespace

TEST_CASE("cli hierarchy: --parts N gives N parts, and a coarser faces.seg follows from the report alone") {
  Scratch s;
  REQUIRE(sealdecCli("shape ant -o " + s.path("ant.off"), s.dir).status == 0);
  Run r = sealdecCli("decompose " + s.path("ant.off") + " -o " + s.path("fine") + " -q", s.dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const nlohmann::json fine = report(s.dir / "fine");
  const int cuts = static_cast<int>(fine["cuts"].size());
  REQUIRE(cuts >= 4);
  for (int i = 0; i < cuts; ++i) CHECK(fine["cuts"][i]["rank"] == i + 1);
  for (int parts : {2, 4}) {
    CAPTURE(parts);
    const std::string out = "parts-" + std::to_string(parts);
    r = sealdecCli(
        "decompose " + s.path("ant.off") + " -o " + s.path(out) + " --parts " + std::to_string(parts) + " -q", s.dir);
    REQUIRE(r.status == 0);
    CHECK(r.err.find("warning") == std::string::npos);
    CHECK(report(s.dir / out)["parts"].size() == parts);
    const std::vector<std::int32_t> direct = readSeg(s.dir / out / "faces.seg");
    CHECK(std::set<std::int32_t>(direct.begin(), direct.end()).size() == parts);
    CHECK(samePartition(coarserSeg(s.dir / "fine", parts - 1), direct));
  }
  r = sealdecCli("decompose " + s.path("ant.off") + " -o " + s.path("max") + " --max-parts 3 -q", s.dir);
  REQUIRE(r.status == 0);
  CHECK(report(s.dir / "max")["parts"].size() == 3);
}

TEST_CASE("cli hierarchy: more parts than the shape allows gives what it allows, with a warning") {
  Scratch s;
  REQUIRE(sealdecCli("shape box -o " + s.path("box.off"), s.dir).status == 0);
  const Run r = sealdecCli("decompose " + s.path("box.off") + " -o " + s.path("out") + " --parts 3 -q", s.dir);
  REQUIRE(r.status == 0);
  CHECK(r.err.find("warning: 1 part of the 3 asked for") != std::string::npos);
  CHECK(report(s.dir / "out")["hierarchy"]["parts_short"] == 2);
}

#endif
