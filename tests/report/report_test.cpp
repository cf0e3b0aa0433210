// The report library and `gaitevo report`: stats.csv refused with the problem named, the
// trajectory format, the template filled safely, run folders turned into pages.
#include "report.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "elman.hpp"
#include "errors.hpp"
#include "fsutil.hpp"
#include "genome.hpp"
#include "robot.hpp"
#include "../common/test_util.hpp"
#include "trial.hpp"

using namespace gaitevo;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::string temp_dir() {
  char tmpl[] = "/tmp/gaitevo-report-test-XXXXXX";
  const char* d = mkdtemp(tmpl);
  if (d == nullptr) throw std::runtime_error("mkdtemp failed");
  return d;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

struct CommandResult {
  int exit_code;
  std::string err;
  std::string out;
};

// Runs the built gaitevo with a shell argument string; captures stdout and stderr.
CommandResult run_gaitevo(const std::string& args) {
  const std::string dir = temp_dir();
  const std::string cmd = std::string(GAITEVO_BIN) + " " + args + " >" + dir + "/stdout 2>" + dir + "/stderr";
  const int status = std::system(cmd.c_str());
  auto text = [](const std::string& path) {
    try {
      return read_file(path);
    } catch (const std::exception&) {
      return std::string();
    }
  };
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text(dir + "/stderr"), text(dir + "/stdout")};
}

bool have_template() {
  try {
    report_template_path();
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

// The JSON the page carries, read back out of a written report.
json page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"gaitevo-data\">";
  const std::size_t a = html.find(open);
  if (a == std::string::npos) throw std::runtime_error("no data block");
  const std::size_t b = html.find("</script>", a + open.size());
  return json::parse(html.substr(a + open.size(), b - a - open.size()));
}

Config short_config(double duration) {
  Config cfg;
  cfg.trial.duration = duration;
  return cfg;
}

// A trial of `duration` seconds with frames recorded, from random genes of `seed`.
struct RecordedTrial {
  Config cfg;
  RobotSpec spec;
  TrialRecording rec;
  TrialResult r;
};
RecordedTrial recorded_trial(double duration, std::uint64_t seed) {
  RecordedTrial t{short_config(duration), {}, {}, {}};
  t.spec = make_robot_spec(t.cfg);
  t.rec.want_frames = true;
  t.r = run_trial(t.spec, random_genes(topology_for(t.spec).gene_count(), seed), t.cfg, &t.rec);
  return t;
}

// A run folder written by hand: stats.csv with `generations` rows ending at the champion's
// fitness and a champion.genome with its configuration embedded.
std::string make_run_folder(int generations, const Config& cfg, std::uint64_t seed = 7) {
  const std::string dir = temp_dir();
  const RobotSpec spec = make_robot_spec(cfg);
  const ElmanTopology topo = topology_for(spec);
  GenomeFile g;
  g.genes = random_genes(topo.gene_count(), seed);
  g.topology = topo.fingerprint();
  g.model_fingerprint = model_fingerprint(cfg);
  const TrialResult r = run_trial(spec, g.genes, cfg);
  g.fitness = r.fitness;
  g.generation = generations;
  g.seed = seed;
  g.config_toml = to_toml(cfg);
  write_genome_file(dir + "/champion.genome", g);
  std::string csv = "generation,best_fitness,mean_fitness,std_fitness,best_gait\n";
  char line[200];
  for (int k = 1; k <= generations; ++k) {
    const double best = r.fitness * (0.5 + 0.5 * k / generations);
    std::snprintf(line, sizeof line, "%d,%.17g,%.17g,0.1,lunge\n", k, best, 0.5 * best);
    csv += line;
  }
  write_text(dir + "/stats.csv", csv);
  return dir;
}

std::string stats_error(const std::string& csv_text) {
  const std::string dir = temp_dir();
  write_text(dir + "/stats.csv", csv_text);
  try {
    read_stats_csv(dir + "/stats.csv");
  } catch (const DataError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

// ---- stats.csv ----------------------------------------------------------------------

TEST(StatsCsv, ReadsEveryColumnAndRow) {
  const std::string dir = temp_dir();
  write_text(
      dir + "/stats.csv",
      "generation,best_fitness,mean_fitness,best_gait\n1,2.5,1.0,walk\r\n2,3.0,1.5,skate\n\n");
  const json s = read_stats_csv(dir + "/stats.csv");
  ASSERT_EQ(s["columns"].size(), 4u);
  ASSERT_EQ(s["rows"].size(), 2u);
  EXPECT_EQ(s["rows"][1][0], 2);
  EXPECT_DOUBLE_EQ(s["rows"][1][1].get<double>(), 3.0);
  EXPECT_EQ(s["rows"][1][3], "skate");
}

TEST(StatsCsv, RefusesAnEmptyFile) {
  EXPECT_NE(stats_error("").find("empty"), std::string::npos);
  EXPECT_NE(stats_error("\n  \n").find("empty"), std::string::npos);
}

TEST(StatsCsv, RefusesAHeaderWithoutGenerations) {
  EXPECT_NE(stats_error("generation,best_fitness,mean_fitness\n").find("no generations"),
            std::string::npos);
}

TEST(StatsCsv, NamesTheLineOfARaggedRow) {
  const std::string e = stats_error("generation,best_fitness,mean_fitness\n1,2,1\n2,3\n");
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
  EXPECT_NE(e.find("2 fields, the header has 3"), std::string::npos) << e;
}

TEST(StatsCsv, NamesTheColumnAndValueThatIsNotANumber) {
  const std::string e = stats_error("generation,best_fitness,mean_fitness\n1,abc,1\n");
  EXPECT_NE(e.find("best_fitness"), std::string::npos) << e;
  EXPECT_NE(e.find("'abc'"), std::string::npos) << e;
  EXPECT_NE(
      stats_error("generation,best_fitness,mean_fitness\n1,nan,1\n").find("not a finite number"),
      std::string::npos);
}

TEST(StatsCsv, NamesAMissingColumn) {
  const std::string e = stats_error("generation,best_fitness\n1,2\n");
  EXPECT_NE(e.find("'mean_fitness'"), std::string::npos) << e;
}

TEST(StatsCsv, RefusesGenerationsOutOfOrder) {
  const std::string e = stats_error("generation,best_fitness,mean_fitness\n2,1,1\n2,1,1\n");
  EXPECT_NE(e.find("does not follow"), std::string::npos) << e;
  EXPECT_NE(stats_error("generation,best_fitness,mean_fitness\n1.5,1,1\n").find("whole number"),
            std::string::npos);
}

TEST(StatsCsv, AMissingFileIsADataError) {
  EXPECT_THROW(read_stats_csv(temp_dir() + "/stats.csv"), DataError);
}

// ---- trajectory JSON ----------------------------------------------------------------

TEST(Trajectory, ListsEveryBodyWithItsShapeSizeAndMass) {
  auto [cfg, spec, rec, r] = recorded_trial(0.5, 1);
  const json t = trajectory_json(spec, rec, r);
  EXPECT_EQ(t["format"], "gaitevo-trajectory");
  EXPECT_EQ(t["version"], 1);
  ASSERT_EQ(t["bodies"].size(), spec.bodies.size());
  std::set<std::string> shapes;
  for (std::size_t i = 0; i < spec.bodies.size(); ++i) {
    const json& b = t["bodies"][i];
    EXPECT_EQ(b["name"], spec.bodies[i].name);
    EXPECT_EQ(b["mass"].get<double>(), spec.bodies[i].mass);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(b["size"][j].get<double>(), spec.bodies[i].size[j]);
    shapes.insert(b["shape"].get<std::string>());
  }
  EXPECT_EQ(shapes, (std::set<std::string>{"box", "capsule", "sphere"}));
  EXPECT_EQ(t["torso"], spec.torso);
}

TEST(Trajectory, KeepsEveryFrameByDefaultWithUnitQuaternions) {
  auto [cfg, spec, rec, r] = recorded_trial(1.0, 2);
  const json t = trajectory_json(spec, rec, r);
  ASSERT_EQ(t["frames"].size(), rec.frames.size());
  double previous = -1;
  for (std::size_t k = 0; k < rec.frames.size(); ++k) {
    const json& f = t["frames"][k];
    EXPECT_EQ(f["t"].get<double>(), rec.frames[k][0]);  // full precision
    EXPECT_GT(f["t"].get<double>(), previous);
    previous = f["t"].get<double>();
    ASSERT_EQ(f["poses"].size(), spec.bodies.size());
    for (const json& p : f["poses"]) {
      ASSERT_EQ(p.size(), 7u);
      double n2 = 0;
      for (int j = 3; j < 7; ++j) n2 += p[j].get<double>() * p[j].get<double>();
      const double n = std::sqrt(n2);
      EXPECT_NEAR(n, 1.0, 1e-9);
    }
  }
}

TEST(Trajectory, CentreOfMassIsTheMassWeightedMean) {
  // Synthetic frames: every body at its start position, then moved by 1 m along x.
  const RobotSpec spec = make_robot_spec(Config{});
  TrialRecording rec;
  for (int k = 0; k < 2; ++k) {
    std::vector<double> row{0.01 * (k + 1)};
    for (const BodySpec& b : spec.bodies)
      row.insert(row.end(), {b.pos[0] + k, b.pos[1], b.pos[2], 1, 0, 0, 0});
    rec.frames.push_back(row);
  }
  TrialResult r;
  double m = 0, z = 0;
  for (const BodySpec& b : spec.bodies) {
    m += b.mass;
    z += b.mass * b.pos[2];
  }
  const json t = trajectory_json(spec, rec, r);
  EXPECT_NEAR(t["frames"][1]["com"][2].get<double>(), z / m, 1e-12);
  EXPECT_NEAR(t["frames"][1]["com"][0].get<double>() - t["frames"][0]["com"][0].get<double>(), 1.0,
              1e-12);
  EXPECT_TRUE(t["fall_time_s"].is_null());
  EXPECT_EQ(t["fell"], false);
}

TEST(Trajectory, RefusesFramesOfTheWrongWidth) {
  const RobotSpec spec = make_robot_spec(Config{});
  TrialRecording rec;
  rec.frames.push_back({0.0, 1.0, 2.0});
  EXPECT_THROW(trajectory_json(spec, rec, TrialResult{}), std::runtime_error);
}

TEST(Trajectory, ReportOptionsThinTo50FpsAndKeepTheLastAndFallFrames) {
  auto [cfg, spec, rec, r] = recorded_trial(4.0, 3);
  ASSERT_TRUE(r.fell) << "this seed is expected to fall";
  const json t = trajectory_json(spec, rec, r, report_trajectory_options());
  const auto& f = t["frames"];
  const double span = rec.frames.back()[0] - rec.frames.front()[0];
  EXPECT_NEAR(double(f.size()), span * 50 + 1, 2.0);
  EXPECT_EQ(f.back()["t"].get<double>(), std::round(rec.frames.back()[0] * 1e6) / 1e6);
  bool has_fall = false;
  for (const json& fr : f) has_fall |= std::abs(fr["t"].get<double>() - r.fall_time_s) < 1e-6;
  EXPECT_TRUE(has_fall);
  EXPECT_NEAR(t["fall_time_s"].get<double>(), r.fall_time_s, 1e-12);
  for (std::size_t k = 1; k < f.size(); ++k)
    EXPECT_GT(f[k]["t"].get<double>(), f[k - 1]["t"].get<double>());
}

// ---- the world section --------------------------------------------------------------

TEST(WorldJson, WritesEveryKindOfThingInTheDocumentedFormat) {
  // A 5 % slope (normal tilted back about y), a box turned 90 degrees about z on a second
  // surface, a waypoint and a course of two legs.
  WorldSpec w;
  w.surfaces.push_back(Surface{0.6, 0.3, 1e-4});
  StaticGeom slope;
  slope.normal = {-0.6, 0.0, 0.8};
  slope.offset = 0.25;
  StaticGeom box;
  box.shape = StaticShape::Box;
  box.pos = {2.0, 0.5, 0.1};
  box.quat = {0.5, 0.0, 0.0, 0.5};
  box.size = {0.4, 1.0, 0.2};
  box.role = "obstacle";
  box.surface = 1;
  StaticGeom ball;
  ball.shape = StaticShape::Sphere;
  ball.pos = {3.0, -1.0, 0.25};
  ball.size = {0.25, 0.0, 0.0};
  ball.role = "obstacle";
  w.geoms = {slope, box, ball};
  w.markers.push_back(Marker{{4.0, 0.0, 0.0}, 0.3, "waypoint 1"});
  w.polylines.push_back(Polyline{{{0, 0, 0}, {4, 0, 0}, {4, 2, 0.5}}, "course"});

  const json expected = json::parse(R"({
    "surfaces": [{"friction": 1.0, "erp": 0.2, "cfm": 1e-5},
                 {"friction": 0.6, "erp": 0.3, "cfm": 1e-4}],
    "geoms": [
      {"type": "plane", "normal": [-0.6, 0.0, 0.8], "offset": 0.25, "role": "ground", "surface": 0},
      {"type": "box", "pos": [2.0, 0.5, 0.1], "quat": [0.5, 0.0, 0.0, 0.5], "size": [0.4, 1.0, 0.2],
       "role": "obstacle", "surface": 1},
      {"type": "sphere", "pos": [3.0, -1.0, 0.25], "radius": 0.25, "role": "obstacle", "surface": 0}
    ],
    "markers": [{"pos": [4.0, 0.0, 0.0], "radius": 0.3, "label": "waypoint 1"}],
    "polylines": [{"points": [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [4.0, 2.0, 0.5]], "role": "course"}]
  })");
  EXPECT_EQ(world_json(w), expected) << world_json(w).dump(2);
}

TEST(WorldJson, ANonFiniteValueBecomesNull) {
  WorldSpec w;
  w.geoms.push_back(StaticGeom{});
  w.geoms[0].offset = std::nan("");
  EXPECT_TRUE(world_json(w)["geoms"][0]["offset"].is_null());
}

TEST(WorldJson, TheTrajectoryCarriesTheWorldTheTrialRanIn) {
  auto [cfg, spec, rec, r] = recorded_trial(0.2, 1);
  json t = trajectory_json(spec, rec, r, report_trajectory_options());
  EXPECT_EQ(t["world"], world_json(rec.world));
  // Today's trial: one ground plane z = 0 with the robot's contact parameters.
  ASSERT_EQ(t["world"]["geoms"].size(), 1u);
  EXPECT_EQ(t["world"]["geoms"][0]["type"], "plane");
  EXPECT_EQ(t["world"]["geoms"][0]["normal"], json::parse("[0.0, 0.0, 1.0]"));
  EXPECT_EQ(t["world"]["geoms"][0]["role"], "ground");
  EXPECT_EQ(t["world"]["surfaces"][0]["friction"].get<double>(), cfg.robot.friction);

  // Another world in the recording is the world in the trajectory.
  rec.world.geoms[0].normal = {0.0, 0.6, 0.8};
  rec.world.markers.push_back(Marker{{1, 2, 3}, 0.1, "m"});
  t = trajectory_json(spec, rec, r);
  EXPECT_EQ(t["world"]["geoms"][0]["normal"], json::parse("[0.0, 0.6, 0.8]"));
  EXPECT_EQ(t["world"]["markers"][0]["label"], "m");
}

// ---- the template -------------------------------------------------------------------

TEST(Template, FillsBothPlaceholdersAndEscapesScriptEnds) {
  const std::string tpl =
      "<title>@@GAITEVO_TITLE@@</title><script type=\"application/json\" "
      "id=\"gaitevo-data\">@@GAITEVO_DATA@@"
      "</script>";
  const json data = {{"title", "<b>run & \"x\"</b>"},
                     {"config", "</script><script>alert(1)</script><!-- x"},
                     {"n", 1.5}};
  const std::string html = fill_report_template(tpl, data);
  EXPECT_NE(html.find("<title>&lt;b&gt;run &amp; &quot;x&quot;&lt;/b&gt;</title>"),
            std::string::npos)
      << html;
  EXPECT_EQ(html.find("alert(1)</script>"), std::string::npos);
  EXPECT_EQ(html.find("<!--"), std::string::npos);
  EXPECT_EQ(page_data(html), data);
}

TEST(Template, RefusesATemplateWithoutPlaceholders) {
  EXPECT_THROW(fill_report_template("<html></html>", json::object()), std::runtime_error);
}

TEST(Template, IsFoundThroughGaitevoDataDir) {
  const std::string dir = temp_dir();
  ::setenv("GAITEVO_DATA_DIR", dir.c_str(), 1);
  try {
    report_template_path();
    ADD_FAILURE() << "an empty GAITEVO_DATA_DIR must not give a template";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("GAITEVO_DATA_DIR"), std::string::npos);
  }
  write_text(dir + "/report_template.html", "x");
  EXPECT_EQ(report_template_path(), dir + "/report_template.html");
  ::unsetenv("GAITEVO_DATA_DIR");
}

TEST(Template, TheBuiltTemplateSitsBesideTheExecutable) {
  if (!have_template()) GTEST_SKIP() << "built without the viewer (GAITEVO_VIEWER=OFF)";
  const std::string html = read_file(report_template_path());
  EXPECT_NE(html.find("@@GAITEVO_DATA@@"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);  // nothing loaded from the network
}

// ---- page data and run folders ------------------------------------------------------

TEST(ReportData, HoldsEveryPartThePageShows) {
  const Config cfg = short_config(1.0);
  const RobotSpec spec = make_robot_spec(cfg);
  GenomeFile g;
  g.genes = random_genes(topology_for(spec).gene_count(), 4);
  g.topology = topology_for(spec).fingerprint();
  const json d = trial_report_data(cfg, g, "t", "test genome");
  for (const char* k :
       {"title", "config", "result", "gait", "genome", "axes", "trace", "trajectory", "warnings"})
    EXPECT_TRUE(d.contains(k)) << k;
  EXPECT_EQ(d["axes"].size(), spec.axes.size());
  EXPECT_EQ(d["trace"]["columns"].size(), d["trace"]["rows"][0].size());
  EXPECT_TRUE(d["warnings"].empty());
  EXPECT_EQ(to_toml(parse_config(d["config"].get<std::string>(), "page")), to_toml(cfg));
}

TEST(ReportData, WarnsWhenTheReplayDiffersFromTheRecordedFitness) {
  const Config cfg = short_config(1.0);
  const RobotSpec spec = make_robot_spec(cfg);
  GenomeFile g;
  g.genes = random_genes(topology_for(spec).gene_count(), 4);
  g.topology = topology_for(spec).fingerprint();
  g.fitness = 123.0;
  const json d = trial_report_data(cfg, g, "t", "test genome");
  ASSERT_EQ(d["warnings"].size(), 1u);
  EXPECT_NE(d["warnings"][0].get<std::string>().find("123"), std::string::npos);
}

// `eval --genome G --duration 2 --replay`: the page names the other duration, not a model.
TEST(ReportData, AnotherConditionIsNamedButNotCalledAnotherModel) {
  const GenomeFile g = test::genome_written_with(short_config(1.0), 4);
  const json d = trial_report_data(short_config(2.0), g, "t", "test genome");
  ASSERT_EQ(d["warnings"].size(), 1u) << d["warnings"].dump();
  const std::string w = d["warnings"][0].get<std::string>();
  EXPECT_NE(w.find("trial.duration 1.0 -> 2.0"), std::string::npos) << w;
  EXPECT_EQ(w.find("model"), std::string::npos) << w;
}

TEST(ReportData, RefusesAGenomeThatDoesNotFitTheNetwork) {
  GenomeFile g;
  g.genes = Genes(5, 0.5);
  EXPECT_THROW(trial_report_data(Config{}, g, "t", "short genome"), DataError);
}

TEST(RunReport, ATenSecondTrialStaysUnder5MB) {
  if (!have_template()) GTEST_SKIP() << "built without the viewer (GAITEVO_VIEWER=OFF)";
  Config cfg;  // 10 s
  cfg.trial.stop_on_fall = false;
  const std::string dir = make_run_folder(30, cfg);
  write_run_report(dir, dir + "/report.html");
  const auto size = fs::file_size(dir + "/report.html");
  EXPECT_LT(size, 5u * 1024 * 1024);
  const json d = page_data(read_file(dir + "/report.html"));
  EXPECT_EQ(d["stats"]["rows"].size(), 30u);
  EXPECT_NEAR(d["trajectory"]["frames"].back()["t"].get<double>(), 10.0, 0.011);
  EXPECT_GE(d["trajectory"]["frames"].size(), 490u);
  EXPECT_LE(d["trajectory"]["frames"].size(), 520u);
  EXPECT_EQ(d["title"], "gaitevo run " + fs::path(dir).filename().string());
  EXPECT_TRUE(d["warnings"].empty()) << d["warnings"].dump();
}

// Under randomised trials best_fitness is the training aggregate and the champion's fitness
// the validation one: the page compares the champion with champion_fitness, and warns only
// when that differs.
TEST(RunReport, TheChampionIsComparedWithTheChampionFitnessColumn) {
  if (!have_template()) GTEST_SKIP() << "built without the viewer (GAITEVO_VIEWER=OFF)";
  const std::string dir = make_run_folder(3, short_config(1.0));
  const double f = *read_genome_file(dir + "/champion.genome").fitness;
  const auto stats = [&](double champion) {
    char line[300];
    std::string csv = "generation,best_fitness,mean_fitness,champion_fitness,best_gait\n";
    for (int k = 1; k <= 3; ++k) {
      std::snprintf(line, sizeof line, "%d,%.17g,%.17g,%.17g,lunge\n", k, 3 * f + 1, f, champion);
      csv += line;
    }
    write_text(dir + "/stats.csv", csv);
    write_run_report(dir, dir + "/report.html");
    return page_data(read_file(dir + "/report.html"))["warnings"];
  };
  EXPECT_TRUE(stats(f).empty()) << stats(f).dump();
  const json w = stats(f + 1);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].get<std::string>().find("champion_fitness"), std::string::npos) << w.dump();
}

TEST(RunReport, GenomeReportHasNoStats) {
  if (!have_template()) GTEST_SKIP() << "built without the viewer (GAITEVO_VIEWER=OFF)";
  const Config cfg = short_config(2.0);
  const RobotSpec spec = make_robot_spec(cfg);
  GenomeFile g;
  g.genes = random_genes(topology_for(spec).gene_count(), 5);
  g.topology = topology_for(spec).fingerprint();
  g.generation = 4;
  const std::string out = temp_dir() + "/genome.html";
  write_genome_report(cfg, g, out);
  const json d = page_data(read_file(out));
  EXPECT_FALSE(d.contains("stats"));
  EXPECT_EQ(d["genome"]["generation"], 4);
  // `eval --condition C --replay`: the page names the condition it replays.
  write_genome_report(cfg, g, out, "", "slope-5deg");
  EXPECT_EQ(page_data(read_file(out))["title"], "gaitevo genome, generation 4, battery condition slope-5deg");
}

// ---- gaitevo report -----------------------------------------------------------------

TEST(ReportCli, WritesRunDirReportHtmlByDefault) {
  if (!have_template()) GTEST_SKIP() << "built without the viewer (GAITEVO_VIEWER=OFF)";
  const std::string dir = make_run_folder(5, short_config(2.0));
  const CommandResult r = run_gaitevo("report " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir + "/report.html"));
  const CommandResult r2 = run_gaitevo("report " + dir + " --out " + dir + "/other.html");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_TRUE(fs::exists(dir + "/other.html"));
}

TEST(ReportCli, AnEmptyStatsCsvIsExit3AndNamesTheFile) {
  const std::string dir = make_run_folder(3, short_config(1.0));
  write_text(dir + "/stats.csv", "");
  const CommandResult r = run_gaitevo("report " + dir);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("stats.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("empty"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/report.html"));
}

TEST(ReportCli, AMalformedStatsCsvIsExit3AndKeepsThePreviousReport) {
  const std::string dir = make_run_folder(3, short_config(1.0));
  write_text(dir + "/report.html", "previous");
  write_text(dir + "/stats.csv", "generation,best_fitness,mean_fitness\n1,0.5,0.2\n2,oops,0.3\n");
  const CommandResult r = run_gaitevo("report " + dir);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("line 3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'oops'"), std::string::npos) << r.err;
  EXPECT_EQ(read_file(dir + "/report.html"), "previous");
}

TEST(ReportCli, AMissingChampionIsExit3) {
  const std::string dir = make_run_folder(3, short_config(1.0));
  fs::remove(dir + "/champion.genome");
  const CommandResult r = run_gaitevo("report " + dir);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("champion.genome"), std::string::npos) << r.err;
}

TEST(ReportCli, ACorruptChampionIsExit3) {
  const std::string dir = make_run_folder(3, short_config(1.0));
  write_text(dir + "/champion.genome", "{ not json");
  EXPECT_EQ(run_gaitevo("report " + dir).exit_code, 3);
}

// Without the template (a -DGAITEVO_VIEWER=OFF build, an installation without it) every command
// that writes a page refuses with exit 2 before it simulates or writes anything: eval writes
// its --trace and prints its JSON line right after the trial, so neither may appear.
// --trajectory needs no template.
TEST(ReportCli, WithoutTheTemplatePagesAreRefusedBeforeAnyWork) {
  const std::string empty = temp_dir(), out = temp_dir(), other = temp_dir();
  const std::string run = make_run_folder(3, short_config(1.0));
  ::setenv("GAITEVO_DATA_DIR", empty.c_str(), 1);
  const CommandResult eval = run_gaitevo("eval --random-genome 1 --set trial.stop_on_fall=false --trace " + out +
                                         "/t.csv --trajectory " + out + "/t.json --replay " + out + "/r.html");
  const bool eval_wrote_nothing = fs::is_empty(out);
  const CommandResult report = run_gaitevo("report " + run);
  const CommandResult trajectory = run_gaitevo("eval --random-genome 1 --duration 0.5 --trajectory " + other + "/t.json");
  ::unsetenv("GAITEVO_DATA_DIR");
  EXPECT_EQ(eval.exit_code, 2) << eval.err;
  EXPECT_NE(eval.err.find("report template"), std::string::npos) << eval.err;
  EXPECT_NE(eval.err.find("GAITEVO_VIEWER"), std::string::npos) << eval.err;
  EXPECT_EQ(eval.out, "");
  EXPECT_TRUE(eval_wrote_nothing);
  EXPECT_EQ(report.exit_code, 2) << report.err;
  EXPECT_FALSE(fs::exists(run + "/report.html"));
  EXPECT_EQ(trajectory.exit_code, 0) << trajectory.err;
  EXPECT_TRUE(fs::exists(other + "/t.json"));
}

TEST(ReportCli, ARunDirThatIsNoFolderIsAUsageError) {
  const CommandResult r = run_gaitevo("report " + temp_dir() + "/nothing-here");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("not a folder"), std::string::npos) << r.err;
}
