// The HTML report: page data from a trial, the template filled, run folders read.
#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "battery.hpp"
#include "controller.hpp"
#include "errors.hpp"
#include "fsutil.hpp"
#include "text.hpp"

#ifndef GAITEVO_DATADIR_REL
#define GAITEVO_DATADIR_REL "../share/gaitevo"
#endif

namespace gaitevo {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kTitleToken = "@@GAITEVO_TITLE@@";
constexpr const char* kDataToken = "@@GAITEVO_DATA@@";

// v rounded to `decimals` (-1: unchanged); non-finite values become null.
json number(double v, int decimals) {
  if (!std::isfinite(v)) return nullptr;
  if (decimals < 0) return v;
  const double p = std::pow(10.0, decimals);
  const double r = std::round(v * p) / p;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

const char* shape_name(Shape s) {
  switch (s) {
    case Shape::Box:
      return "box";
    case Shape::Capsule:
      return "capsule";
    case Shape::Sphere:
      return "sphere";
  }
  return "box";
}

std::string html_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The page's "result" and "gait" objects: result_json's (docs/FORMATS.md), its gait object
// beside the rest. "gait_class" repeats gait.class for viewer/, which reads that key.
std::pair<json, json> page_result(const TrialResult& r) {
  nlohmann::ordered_json result = result_json(r);
  nlohmann::ordered_json gait = std::move(result["gait"]);
  result.erase("gait");
  gait["gait_class"] = gait["class"];
  return {json(result), json(gait)};
}

}  // namespace

TrajectoryOptions report_trajectory_options() { return TrajectoryOptions{50.0, 5}; }

namespace {

// A point, direction or quaternion at full precision.
template <std::size_t N>
json vector_json(const std::array<double, N>& v) {
  json a = json::array();
  for (double x : v) a.push_back(number(x, -1));
  return a;
}

// One static geom: its type and the fields that type has, then role and surface.
json geom_json(const StaticGeom& g) {
  json j;
  switch (g.shape) {
    case StaticShape::Plane:
      j = {{"type", "plane"}, {"normal", vector_json(g.normal)}, {"offset", number(g.offset, -1)}};
      break;
    case StaticShape::Box:
      j = {{"type", "box"},
           {"pos", vector_json(g.pos)},
           {"quat", vector_json(g.quat)},
           {"size", vector_json(g.size)}};
      break;
    case StaticShape::Sphere:
      j = {{"type", "sphere"}, {"pos", vector_json(g.pos)}, {"radius", number(g.size[0], -1)}};
      break;
  }
  j["role"] = g.role;
  j["surface"] = g.surface;
  return j;
}

}  // namespace

json world_json(const WorldSpec& world) {
  json surfaces = json::array();
  for (const Surface& s : world.surfaces)
    surfaces.push_back({{"friction", number(s.friction, -1)},
                        {"erp", number(s.erp, -1)},
                        {"cfm", number(s.cfm, -1)}});
  json geoms = json::array();
  for (const StaticGeom& g : world.geoms) geoms.push_back(geom_json(g));
  json markers = json::array();
  for (const Marker& m : world.markers)
    markers.push_back(
        {{"pos", vector_json(m.pos)}, {"radius", number(m.radius, -1)}, {"label", m.label}});
  json polylines = json::array();
  for (const Polyline& p : world.polylines) {
    json points = json::array();
    for (const auto& q : p.points) points.push_back(vector_json(q));
    polylines.push_back({{"points", std::move(points)}, {"role", p.role}});
  }
  return {{"surfaces", std::move(surfaces)},
          {"geoms", std::move(geoms)},
          {"markers", std::move(markers)},
          {"polylines", std::move(polylines)}};
}

json trajectory_json(const RobotSpec& spec, const TrialRecording& rec, const TrialResult& r,
                     const TrajectoryOptions& options) {
  const std::size_t n = spec.bodies.size();
  json bodies = json::array();
  double total_mass = 0;
  for (const BodySpec& b : spec.bodies) {
    bodies.push_back({{"name", b.name},
                      {"shape", shape_name(b.shape)},
                      {"size", {b.size[0], b.size[1], b.size[2]}},
                      {"mass", b.mass},
                      {"is_foot", b.is_foot},
                      {"start_pos", {b.pos[0], b.pos[1], b.pos[2]}}});
    total_mass += b.mass;
  }
  const double interval = options.max_fps > 0 ? 1.0 / options.max_fps : 0.0;
  const double eps = 1e-9;
  double next_t = -1e300;
  json frames = json::array();
  for (std::size_t k = 0; k < rec.frames.size(); ++k) {
    const std::vector<double>& row = rec.frames[k];
    if (row.size() != 1 + 7 * n)
      throw std::runtime_error("trajectory: recorded frame " + std::to_string(k) + " has " +
                               std::to_string(row.size()) + " values, expected " +
                               std::to_string(1 + 7 * n) +
                               " (time, then x y z qw qx qy qz per body)");
    const double t = row[0];
    const bool last = k + 1 == rec.frames.size();
    const bool fall_frame = r.fell && std::abs(t - r.fall_time_s) < eps;
    const bool due = interval == 0 || t >= next_t - eps;
    if (!(due || last || fall_frame)) continue;
    if (due && interval > 0) {
      if (next_t < -1e299) next_t = t;
      while (next_t <= t + eps) next_t += interval;
    }
    std::array<double, 3> com{0, 0, 0};
    json poses = json::array();
    for (std::size_t i = 0; i < n; ++i) {
      const double* p = &row[1 + 7 * i];
      for (int j = 0; j < 3; ++j) com[j] += spec.bodies[i].mass * p[j];
      json pose = json::array();
      for (int j = 0; j < 7; ++j) pose.push_back(number(p[j], options.decimals));
      poses.push_back(std::move(pose));
    }
    json c = json::array();
    for (int j = 0; j < 3; ++j)
      c.push_back(number(total_mass > 0 ? com[j] / total_mass : 0.0, options.decimals));
    frames.push_back({{"t", number(t, options.decimals < 0 ? -1 : 6)},
                      {"com", std::move(c)},
                      {"poses", std::move(poses)}});
  }
  return {{"format", "gaitevo-trajectory"},
          {"version", 1},
          {"coordinates",
           "x forward, y left, z up, metres; quaternion w x y z rotates body axes into world axes"},
          {"bodies", std::move(bodies)},
          {"torso", spec.torso},
          {"head", spec.head},
          {"left_foot", spec.left_foot},
          {"right_foot", spec.right_foot},
          {"max_fps", options.max_fps > 0 ? json(options.max_fps) : json(nullptr)},
          {"duration_s", number(rec.frames.empty() ? r.time_s : rec.frames.back()[0], -1)},  // not the hold
          {"fell", r.fell},
          {"fall_time_s", r.fell ? number(r.fall_time_s, -1) : json(nullptr)},
          {"status", r.status()},
          {"world", world_json(rec.world)},
          {"frames", std::move(frames)}};
}

json trace_json(const TrialRecording& rec, int decimals) {
  json rows = json::array();
  for (const auto& row : rec.trace) {
    json out = json::array();
    for (double v : row) out.push_back(number(v, decimals));
    rows.push_back(std::move(out));
  }
  return {{"columns", rec.trace_columns}, {"rows", std::move(rows)}};
}

json trial_report_data(const Config& cfg, const GenomeFile& genome, const std::string& title,
                       const std::string& origin) {
  const RobotSpec spec = make_robot_spec(cfg);
  const ControllerLayout layout = controller_layout(spec);
  check_genome_fits(genome, layout, origin);

  TrialRecording rec;
  rec.want_trace = true;
  rec.want_frames = true;
  const TrialResult r = evaluate(spec, genome.genes, cfg, &rec);

  json warnings = json::array();
  for (const std::string& w : evaluation_warnings(genome, cfg, origin)) warnings.push_back(w);
  if (genome.fitness &&
      std::abs(*genome.fitness - r.fitness) > 1e-9 * std::max(1.0, std::abs(r.fitness)))
    warnings.push_back("the replay's fitness " + format_shortest(r.fitness) +
                       " differs from the recorded fitness " + format_shortest(*genome.fitness));
  if (r.diverged) warnings.push_back("the simulation diverged at " + format_shortest(r.time_s) + " s");

  json axes = json::array();
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  for (const AxisSpec& a : spec.axes)
    axes.push_back({{"name", a.name},
                    {"min_deg", a.min_rad * kDeg},
                    {"max_deg", a.max_rad * kDeg},
                    {"rest_deg", a.rest_rad * kDeg}});

  json g = {{"topology", genome.topology},
            {"model_fingerprint", genome.model_fingerprint},
            {"genes", genome.genes.size()},
            {"gaitevo_version", genome.gaitevo_version}};
  if (genome.generation) g["generation"] = *genome.generation;
  if (genome.fitness) g["fitness"] = number(*genome.fitness, -1);
  if (genome.seed) g["seed"] = *genome.seed;

  auto [result, gait] = page_result(r);
  return {{"format", "gaitevo-report"},
          {"version", 1},
          {"title", title},
          {"generated_by", std::string("gaitevo ") + kGaitevoVersion},
          {"config", to_toml(cfg)},
          {"result", std::move(result)},
          {"gait", std::move(gait)},
          {"genome", std::move(g)},
          {"axes", std::move(axes)},
          {"trace", trace_json(rec, 5)},
          {"trajectory", trajectory_json(spec, rec, r, report_trajectory_options())},
          {"warnings", std::move(warnings)}};
}

std::string report_template_path() {
  fs::path p;
  if (const char* dir = std::getenv("GAITEVO_DATA_DIR"); dir != nullptr && *dir != '\0') {
    p = fs::path(dir) / "report_template.html";
  } else {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec)
      throw std::runtime_error("cannot find this executable's folder (/proc/self/exe): " +
                               ec.message());
    p = (exe.parent_path() / GAITEVO_DATADIR_REL / "report_template.html").lexically_normal();
  }
  if (!fs::is_regular_file(p))
    throw ConfigError(
        "the report template " + p.string() +
        " does not exist; build with -DGAITEVO_VIEWER=ON (needs node and npm) and "
        "install, or set GAITEVO_DATA_DIR to the folder that holds report_template.html");
  return p.string();
}

std::string fill_report_template(const std::string& template_html, const json& data) {
  const std::size_t ti = template_html.find(kTitleToken);
  const std::size_t di = template_html.find(kDataToken);
  if (ti == std::string::npos || di == std::string::npos || di < ti)
    throw std::runtime_error(
        "the report template lacks its @@GAITEVO_TITLE@@ or @@GAITEVO_DATA@@ placeholder");
  std::string title = "gaitevo report";
  if (data.is_object() && data.contains("title") && data["title"].is_string())
    title = data["title"].get<std::string>();

  // JSON inside <script>: every '<' as \u003c, so no "</script" or "<!--" can occur. A '<'
  // only ever appears inside JSON strings, where the escape means the same character.
  const std::string text = data.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string safe;
  safe.reserve(text.size() + 64);
  for (char c : text) {
    if (c == '<')
      safe += "\\u003c";
    else
      safe += c;
  }
  const std::size_t tl = std::string(kTitleToken).size();
  const std::size_t dl = std::string(kDataToken).size();
  std::string out;
  out.reserve(template_html.size() + safe.size() + title.size());
  out.append(template_html, 0, ti);
  out += html_escape(title);
  out.append(template_html, ti + tl, di - (ti + tl));
  out += safe;
  out.append(template_html, di + dl, std::string::npos);
  return out;
}

namespace {

// The champion's recorded fitness against stats.csv (as read_stats_csv gives it: best_fitness
// finite in every row, at least one row): its last champion_fitness (the validation aggregate
// under randomised trials, where best_fitness is the training one), or in files without that
// column the best best_fitness of all generations.
std::optional<std::string> champion_mismatch(const json& stats, const GenomeFile& genome) {
  if (!genome.fitness) return std::nullopt;
  const auto& columns = stats["columns"];
  const auto index = [&columns](const char* name) {
    return std::size_t(std::find(columns.begin(), columns.end(), name) - columns.begin());
  };
  double recorded = -1e300;
  std::string what = "best fitness";
  if (const std::size_t c = index("champion_fitness"); c < columns.size()) {
    const json& cell = stats["rows"].back()[c];
    if (!cell.is_number()) return "stats.csv's last champion_fitness is not a number: the champion cannot be checked";
    recorded = cell.get<double>();
    what = "last champion_fitness";
  } else {
    const std::size_t b = index("best_fitness");
    for (const auto& row : stats["rows"]) recorded = std::max(recorded, row[b].get<double>());
  }
  if (std::abs(recorded - *genome.fitness) <= 1e-6 * std::max(1.0, std::abs(recorded))) return std::nullopt;
  return "stats.csv's " + what + " " + format_shortest(recorded) + " differs from the champion's " +
         format_shortest(*genome.fitness);
}

}  // namespace

void write_run_report(const std::string& run_dir, const std::string& out_html) {
  if (!fs::is_directory(run_dir)) throw DataError(run_dir + ": no such run folder");
  const fs::path dir(run_dir);
  json stats = read_stats_csv((dir / "stats.csv").string());

  const std::string genome_path = (dir / "champion.genome").string();
  if (!fs::exists(genome_path))
    throw DataError(genome_path + ": missing (the run has no champion yet)");
  const GenomeFile genome = read_genome_file(genome_path);
  Config cfg;
  try {
    if (genome.config_toml) {
      cfg = parse_config(*genome.config_toml, genome_path + " (embedded config)");
    } else if (fs::exists(dir / "run.toml")) {
      cfg = load_config((dir / "run.toml").string());
    } else {
      throw DataError(genome_path + ": no embedded configuration and no run.toml beside it");
    }
  } catch (const ConfigError& e) {
    throw DataError(std::string("the run's configuration cannot be used: ") + e.what());
  }

  std::string name = dir.lexically_normal().filename().string();
  if (name.empty() || name == ".")
    name = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  const std::string page = read_file(report_template_path());  // before the trial is re-run
  json data = trial_report_data(cfg, genome, "gaitevo run " + name, genome_path);

  if (const auto w = champion_mismatch(stats, genome)) data["warnings"].push_back(*w);
  data["stats"] = std::move(stats);
  attach_robustness(data, cfg, genome, genome_path);
  write_file_atomic(out_html, fill_report_template(page, data));
}

void attach_robustness(json& data, const Config& cfg, const GenomeFile& genome, const std::string& genome_path) {
  if (genome_path.empty()) return;
  if (auto b = cached_battery_of(genome_path, cfg, genome.genes)) {
    data["robustness"] = json::parse(b->dump());
    data["robustness"]["genome_path"] = genome_path;
  }
}

void write_genome_report(const Config& cfg, const GenomeFile& genome, const std::string& out_html,
                         const std::string& genome_path, const std::string& condition) {
  std::string title = "gaitevo genome";
  if (genome.generation) title += ", generation " + std::to_string(*genome.generation);
  if (genome.fitness) title += ", fitness " + format_g(*genome.fitness, 6) + (condition.empty() ? "" : " (recorded)");
  if (!condition.empty()) title += ", battery condition " + condition;
  const std::string page = read_file(report_template_path());  // before the trial is run
  json data = trial_report_data(cfg, genome, title, "the genome");
  attach_robustness(data, cfg, genome, genome_path);
  write_file_atomic(out_html, fill_report_template(page, data));
}

}  // namespace gaitevo
