#pragma once
// The HTML report (issue 6): one self-contained page with the fitness curve, the joint
// traces, the foot contacts and a 3-D replay of a trial. The page is a template built by
// viewer/ (three.js and uPlot inlined) that these functions fill with JSON data. Formats:
// docs/REPORT.md.
#include <nlohmann/json.hpp>
#include <string>

#include "config.hpp"
#include "genome.hpp"
#include "robot.hpp"
#include "trial.hpp"

namespace gaitevo {

// How trajectory_json thins and rounds the recorded frames.
struct TrajectoryOptions {
  double max_fps = 0.0;  // frames per simulated second kept at most; 0 keeps every frame
  int decimals = -1;     // decimals kept of positions and quaternions; -1 keeps full precision
};

// Options of the report page: frames at 50 fps, 0.01 mm, traces rounded to 5 decimals.
TrajectoryOptions report_trajectory_options();

// The body poses of a recorded trial (rec.want_frames) as the documented trajectory JSON
// (`gaitevo eval --trajectory`): bodies with shape, size and mass; frames with time, centre
// of mass and per body position and quaternion (w x y z); the fall time; rec.world.
nlohmann::json trajectory_json(const RobotSpec& spec, const TrialRecording& rec,
                               const TrialResult& r, const TrajectoryOptions& options = {});

// The static scene of a trial (rec.world) as the trajectory's "world" section: surfaces,
// geoms (plane, box, sphere) with role and surface index, markers and polylines, at full
// precision; non-finite values become null (docs/REPORT.md).
nlohmann::json world_json(const WorldSpec& world);

// The trace of a recorded trial (rec.want_trace) as {"columns": [...], "rows": [[...]]},
// values rounded to `decimals` (-1: full precision); non-finite values become null.
nlohmann::json trace_json(const TrialRecording& rec, int decimals = -1);

// RUN_DIR/stats.csv as {"columns": [...], "rows": [[...]]}. Needs the columns generation,
// best_fitness and mean_fitness, at least one row, the header's field count on every row,
// numbers in those columns and increasing generations; throws DataError naming the file,
// the line and the problem otherwise. Other cells are numbers where they parse, else strings.
nlohmann::json read_stats_csv(const std::string& path);
// The same for stats.csv's text, `path` naming it in messages.
nlohmann::json stats_csv_json(const std::string& text, const std::string& path);

// Everything the page shows about one trial: re-runs `genes` with recording on and returns
// the page data without stats (title, config, result, gait, genome, axes, trace, trajectory,
// warnings). Throws DataError when the genome does not fit the configuration's network.
nlohmann::json trial_report_data(const Config& cfg, const GenomeFile& genome,
                                 const std::string& title, const std::string& origin);

// The report template: $GAITEVO_DATA_DIR/report_template.html when that variable is set,
// else <folder of this executable>/../share/gaitevo/report_template.html (the build tree and
// an installed prefix alike). Throws ConfigError (exit 2) when it does not exist: a build with
// -DGAITEVO_VIEWER=OFF, or an installation without it.
std::string report_template_path();

// Fills a template's two placeholders (@@GAITEVO_TITLE@@ with data["title"], HTML-escaped;
// @@GAITEVO_DATA@@ with the JSON, safe inside a <script> element). Pure; throws
// std::runtime_error when the template lacks a placeholder.
std::string fill_report_template(const std::string& template_html, const nlohmann::json& data);

// `gaitevo report RUN_DIR`: reads RUN_DIR/stats.csv and RUN_DIR/champion.genome (its
// embedded configuration, else RUN_DIR/run.toml), re-runs the champion's trial with
// recording, and writes the page to out_html atomically. Throws DataError for unusable files,
// and ConfigError when the template is missing (both before the trial is re-run).
void write_run_report(const std::string& run_dir, const std::string& out_html);

// `gaitevo eval --genome G --replay FILE.html`: the same page for one genome, without a run.
// Throws ConfigError when the template is missing, before the trial is run.
// genome_path, when given, is where the genome was read: its robustness battery cache beside it
// (FILE.robustness.json, battery.hpp) is shown when it matches. condition, when given, is the
// battery condition cfg holds (`eval --condition`), named in the page's title.
void write_genome_report(const Config& cfg, const GenomeFile& genome, const std::string& out_html,
                         const std::string& genome_path = "", const std::string& condition = "");

// The page's "robustness" section: the cached battery beside genome_path when it matches the
// genome, its configuration and the engine (else nothing is added).
void attach_robustness(nlohmann::json& data, const Config& cfg, const GenomeFile& genome,
                       const std::string& genome_path);

}  // namespace gaitevo
