#include "course.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include <boost/random/mersenne_twister.hpp>

#include "errors.hpp"
#include "fsutil.hpp"
#include "seeds.hpp"
#include "text.hpp"
#include "toml_text.hpp"

namespace gaitevo {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::uint64_t kCourseStream = 21;
constexpr std::size_t kMaxCourseFileBytes = 1 << 20;
constexpr std::size_t kMaxWaypoints = 100, kMaxObstacles = 1000;
constexpr double kMinLegM = 1.5;        // m: a leg longer than the reach radius and then some
constexpr double kMaxCoordM = 1e4;      // m
constexpr double kClearM = 1.5;         // m: generated obstacles stay this far from both leg ends
constexpr double kHeadingDelayS = 3.0;  // s after each waypoint before the heading error counts
constexpr double kVelocityWindowS = 1.0;  // s over which the CoM velocity is averaged

using Vec2 = std::array<double, 2>;

double dist(const Vec2& a, const Vec2& b) { return std::hypot(b[0] - a[0], b[1] - a[1]); }

// Uniform in [lo, hi) from one engine word (as conditions.cpp draws: one word per value).
double uniform(boost::random::mt19937_64& e, double lo, double hi) {
  return lo + double(e() >> 11) * 0x1.0p-53 * (hi - lo);
}

[[noreturn]] void bad(const std::string& origin, const std::string& what) {
  throw ConfigError(origin + ": " + what);
}

// A whole word as a double (std::from_chars: no locale, the shortest text reads back exactly).
bool parse_double(const std::string& word, double& out) {
  const char* end = word.data() + word.size();
  const auto [ptr, ec] = std::from_chars(word.data(), end, out);
  return ec == std::errc() && ptr == end;
}

bool finite_all(std::initializer_list<double> v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x) && std::fabs(x) <= kMaxCoordM; });
}

}  // namespace

double Course::length_m() const {
  double len = 0;
  Vec2 at{start[0], start[1]};
  for (const Vec2& w : waypoints) {
    len += dist(at, w);
    at = w;
  }
  return len;
}

std::string course_problem(const Course& c) {
  if (c.waypoints.empty()) return "a course needs at least one waypoint";
  if (c.waypoints.size() > kMaxWaypoints) return "more than " + std::to_string(kMaxWaypoints) + " waypoints";
  if (c.obstacles.size() > kMaxObstacles) return "more than " + std::to_string(kMaxObstacles) + " obstacles";
  if (!finite_all({c.start[0], c.start[1], c.start[2]})) return "start is not three finite numbers within 10 km (x m, y m, heading deg)";
  Vec2 at{c.start[0], c.start[1]};
  for (std::size_t i = 0; i < c.waypoints.size(); ++i) {
    const Vec2& w = c.waypoints[i];
    if (!finite_all({w[0], w[1]})) return "waypoint " + std::to_string(i + 1) + " is not two finite numbers within 10 km";
    if (dist(at, w) < kMinLegM)
      return "waypoint " + std::to_string(i + 1) + " is " + format_shortest(dist(at, w)) +
             " m from the point before it; legs are at least " + format_shortest(kMinLegM) + " m";
    at = w;
  }
  for (std::size_t i = 0; i < c.obstacles.size(); ++i) {
    const CourseObstacle& o = c.obstacles[i];
    const std::string name = "obstacle " + std::to_string(i + 1);
    if (!finite_all({o.x, o.y, o.yaw_deg, o.length, o.width, o.height})) return name + " has a value that is not finite or beyond 10 km";
    if (!(o.length > 0 && o.width > 0 && o.height > 0 && o.length <= 100 && o.width <= 100 && o.height <= 100))
      return name + ": length, width and height must be in (0, 100] m";
  }
  return "";
}

// ---- canonical text --------------------------------------------------------------------

std::string course_text(const Course& c) {
  std::string s(kCourseTextPrefix);
  auto num = [&s](double v) { s += ' ' + format_shortest(v); };
  s += " start";
  for (double v : c.start) num(v);
  s += "; waypoints";
  for (std::size_t i = 0; i < c.waypoints.size(); ++i) {
    if (i) s += ',';
    num(c.waypoints[i][0]);
    num(c.waypoints[i][1]);
  }
  s += "; obstacles";
  for (std::size_t i = 0; i < c.obstacles.size(); ++i) {
    const CourseObstacle& o = c.obstacles[i];
    if (i) s += ',';
    for (double v : {o.x, o.y, o.yaw_deg, o.length, o.width, o.height}) num(v);
  }
  return s;
}

namespace {
// The numbers of one comma-separated item; throws unless there are exactly n.
std::vector<double> numbers(const std::string& item, std::size_t n, const std::string& origin, const std::string& what) {
  std::istringstream in(item);
  in.imbue(std::locale::classic());
  std::vector<double> v;
  std::string word;
  while (in >> word) {
    double x = 0;
    if (!parse_double(word, x)) bad(origin, "embedded course: " + what + ": '" + word + "' is not a number");
    v.push_back(x);
  }
  if (v.size() != n)
    bad(origin, "embedded course: " + what + " has " + std::to_string(v.size()) + " numbers, expected " + std::to_string(n));
  return v;
}

std::vector<std::string> split(std::string_view s, char sep) {
  std::vector<std::string> out(1);
  for (char ch : s) {
    if (ch == sep) out.emplace_back();
    else out.back() += ch;
  }
  return out;
}

std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}
}  // namespace

Course parse_course_text(std::string_view text, const std::string& origin) {
  if (!text.starts_with(kCourseTextPrefix))
    bad(origin, "an embedded course starts with \"" + std::string(kCourseTextPrefix) + "\"");
  const std::vector<std::string> parts = split(text.substr(kCourseTextPrefix.size()), ';');
  if (parts.size() != 3) bad(origin, "embedded course: expected 'start ...; waypoints ...; obstacles ...'");
  const std::array<std::string, 3> heads{"start", "waypoints", "obstacles"};
  std::array<std::string, 3> body;
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string p = trimmed(parts[k]);
    if (p.rfind(heads[k], 0) != 0) bad(origin, "embedded course: part " + std::to_string(k + 1) + " is not '" + heads[k] + "'");
    body[k] = p.substr(heads[k].size());
  }
  Course c;
  const std::vector<double> st = numbers(body[0], 3, origin, "start");
  c.start = {st[0], st[1], st[2]};
  if (!trimmed(body[1]).empty())
    for (const std::string& item : split(body[1], ',')) {
      const auto v = numbers(item, 2, origin, "waypoint " + std::to_string(c.waypoints.size() + 1));
      c.waypoints.push_back({v[0], v[1]});
    }
  if (!trimmed(body[2]).empty())
    for (const std::string& item : split(body[2], ',')) {
      const auto v = numbers(item, 6, origin, "obstacle " + std::to_string(c.obstacles.size() + 1));
      c.obstacles.push_back({v[0], v[1], v[2], v[3], v[4], v[5]});
    }
  if (const std::string p = course_problem(c); !p.empty()) bad(origin, "embedded course: " + p);
  return c;
}

// ---- course files ----------------------------------------------------------------------

namespace {
std::vector<double> toml_numbers(const toml::node* node, std::size_t n, const std::string& origin, const std::string& key) {
  const toml::array* a = node ? node->as_array() : nullptr;
  if (!a || a->size() != n) bad(origin, key + " must be an array of " + std::to_string(n) + " numbers");
  std::vector<double> v;
  for (const toml::node& x : *a) {
    if (auto f = x.value_exact<double>()) v.push_back(*f);
    else if (auto i = x.value_exact<int64_t>()) v.push_back(double(*i));
    else bad(origin, key + " must be an array of " + std::to_string(n) + " numbers");
  }
  return v;
}
}  // namespace

Course parse_course_toml(const std::string& toml_text, const std::string& origin) {
  const toml::table t = parse_toml(toml_text, origin);
  for (auto&& [key, node] : t) {
    const std::string k(key.str());
    if (k != "start" && k != "waypoints" && k != "obstacle")
      bad(origin, "unknown key '" + k + "' (a course file has start, waypoints and [[obstacle]] tables)");
  }
  Course c;
  if (t.contains("start")) {
    const auto v = toml_numbers(t.get("start"), 3, origin, "start");
    c.start = {v[0], v[1], v[2]};
  }
  const toml::array* wps = t["waypoints"].as_array();
  if (!wps) bad(origin, "waypoints must be an array of [x, y] pairs (m)");
  for (std::size_t i = 0; i < wps->size(); ++i) {
    const auto v = toml_numbers(wps->get(i), 2, origin, "waypoints[" + std::to_string(i) + "]");
    c.waypoints.push_back({v[0], v[1]});
  }
  if (t.contains("obstacle")) {
    const toml::array* obs = t["obstacle"].as_array();
    if (!obs) bad(origin, "obstacle must be an array of tables ([[obstacle]])");
    for (std::size_t i = 0; i < obs->size(); ++i) {
      const std::string name = "obstacle " + std::to_string(i + 1);
      const toml::table* o = obs->get(i)->as_table();
      if (!o) bad(origin, name + " is not a table");
      for (auto&& [key, node] : *o) {
        const std::string k(key.str());
        if (k != "center" && k != "size" && k != "yaw_deg")
          bad(origin, name + ": unknown key '" + k + "' (center, size, yaw_deg)");
      }
      const auto at = toml_numbers(o->get("center"), 2, origin, name + ".center");
      const auto size = toml_numbers(o->get("size"), 3, origin, name + ".size");
      CourseObstacle ob{at[0], at[1], 0, size[0], size[1], size[2]};
      if (o->contains("yaw_deg")) {
        const auto y = (*o)["yaw_deg"].value<double>();
        if (!y) bad(origin, name + ".yaw_deg must be a number (deg)");
        ob.yaw_deg = *y;
      }
      c.obstacles.push_back(ob);
    }
  }
  if (const std::string p = course_problem(c); !p.empty()) bad(origin, p);
  return c;
}

std::string resolve_course(const std::string& value, const std::string& origin) {
  if (value == "none" || value == "random") return value;
  if (value.starts_with(kCourseTextPrefix)) return course_text(parse_course_text(value, origin + ": world.course"));
  namespace fs = std::filesystem;
  fs::path path(value);
  std::error_code ec;
  if (path.is_relative() && origin != "--set") {
    const fs::path beside = fs::path(origin).parent_path() / path;
    if (!fs::path(origin).parent_path().empty() && fs::is_regular_file(beside, ec)) path = beside;
  }
  if (value.empty() || !fs::is_regular_file(path, ec))
    throw ConfigError(origin + ": world.course = \"" + value +
                      "\" is invalid; valid: \"none\", \"random\", a course file's path or an embedded course (" +
                      (fs::exists(path, ec) ? "not a regular file" : "no such file") + ")");
  if (fs::file_size(path, ec) > kMaxCourseFileBytes)
    throw ConfigError(origin + ": world.course = \"" + value + "\": the course file is larger than 1 MiB");
  std::string text;
  try {
    text = read_file(path.string());
  } catch (const DataError& e) {
    throw ConfigError(origin + ": world.course = \"" + value + "\": " + e.what());
  }
  return course_text(parse_course_toml(text, path.string()));
}

// ---- generated courses -----------------------------------------------------------------

// A leg's turn in deg: uniform in +-course_turn_deg, or with course_turn_min_deg > 0 uniform
// in magnitude between the two, either side alike (one draw in both cases, so the obstacles'
// draws that follow do not move).
static double draw_turn(boost::random::mt19937_64& e, const WorldConfig& wc) {
  if (wc.course_turn_min_deg <= 0) return uniform(e, -wc.course_turn_deg, wc.course_turn_deg);
  const double u = uniform(e, -1, 1);
  return std::copysign(wc.course_turn_min_deg + std::fabs(u) * (wc.course_turn_deg - wc.course_turn_min_deg), u);
}

Course generate_course(const WorldConfig& wc) {
  boost::random::mt19937_64 e(derive_seed({wc.course_seed, kCourseStream}));
  Course c;
  double heading = 0.0;  // rad; the first leg runs along the start heading
  Vec2 at{0, 0};
  std::vector<double> leg_heading;
  for (int i = 0; i < wc.course_waypoints; ++i) {
    const double len = uniform(e, wc.course_leg_min_m, wc.course_leg_max_m);
    const double turn = draw_turn(e, wc) * kDeg;
    if (i > 0) heading += turn;
    at = {at[0] + len * std::cos(heading), at[1] + len * std::sin(heading)};
    c.waypoints.push_back(at);
    leg_heading.push_back(heading);
  }
  // Obstacles in turn on each leg, across its straight line (the footprint's centre within
  // 40% of its width of the line), clear of both ends.
  Vec2 from{0, 0};
  for (int k = 0; k < wc.course_obstacles; ++k) {
    const std::size_t leg = std::size_t(k) % c.waypoints.size();
    const Vec2 a = leg == 0 ? from : c.waypoints[leg - 1], b = c.waypoints[leg];
    const double len = dist(a, b), h = leg_heading[leg];
    const bool tall = uniform(e, 0, 1) < wc.course_tall_share;
    CourseObstacle o;
    o.height = tall ? uniform(e, 0.5, 1.2) : uniform(e, 0.02, 0.06);
    o.length = tall ? uniform(e, 0.3, 0.8) : uniform(e, 0.2, 0.5);
    o.width = tall ? uniform(e, 0.3, 1.0) : uniform(e, 0.6, 1.5);
    const double along = uniform(e, kClearM, std::max(kClearM, len - kClearM));
    const double across = uniform(e, -0.4, 0.4) * o.width;
    o.x = a[0] + along * std::cos(h) - across * std::sin(h);
    o.y = a[1] + along * std::sin(h) + across * std::cos(h);
    o.yaw_deg = h / kDeg;
    c.obstacles.push_back(o);
  }
  return c;
}

Config course_check_config(Config c, std::uint64_t seed, double duration_s) {
  if (!course_from_file(c.world)) c.world.course = "random";
  c.world.course_seed = seed;
  c.trial.duration = duration_s;
  c.randomize.trials = 0;
  validate(c);
  return c;
}

double course_check_time_s(const TrialResult& r) { return r.fell ? r.fall_time_s : r.time_s; }

bool course_from_file(const WorldConfig& wc) { return wc.course != "none" && wc.course != "random"; }

Course course_of(const WorldConfig& wc) {
  if (wc.course == "none") return {};
  if (wc.course == "random") return generate_course(wc);
  return parse_course_text(wc.course, "world.course");
}

void add_course(WorldSpec& scene, const Course& c) {
  if (c.empty()) return;
  for (const CourseObstacle& o : c.obstacles) {
    StaticGeom g;
    g.shape = StaticShape::Box;
    g.pos = {o.x, o.y, o.height / 2};
    const double half = o.yaw_deg * kDeg / 2;
    g.quat = {std::cos(half), 0, 0, std::sin(half)};
    g.size = {o.length, o.width, o.height};
    g.role = "obstacle";
    scene.geoms.push_back(g);
  }
  Polyline path;
  path.points.push_back({c.start[0], c.start[1], 0});
  for (std::size_t i = 0; i < c.waypoints.size(); ++i) {
    const Vec2& w = c.waypoints[i];
    scene.markers.push_back({{w[0], w[1], 0}, kWaypointReachM, "waypoint " + std::to_string(i + 1)});
    path.points.push_back({w[0], w[1], 0});
  }
  scene.polylines.push_back(path);
}

// ---- the course stage ------------------------------------------------------------------

CourseTracker::CourseTracker(const Course& c, double control_period, double lookahead_m)
    : course_(c), control_period_(control_period), lookahead_m_(lookahead_m) {
  if (course_.empty()) return;
  path_.push_back({c.start[0], c.start[1]});
  for (const Vec2& w : c.waypoints) path_.push_back(w);
  double done = 0;
  for (std::size_t i = 0; i + 1 < path_.size(); ++i) {
    done_m_.push_back(done);
    done += dist(path_[i], path_[i + 1]);
  }
}

void CourseTracker::start(State& s) {
  // Without a course: far ahead along +x, so the heading inputs read a relative compass.
  goal_ = course_.empty() ? Vec2{1e3, 0} : goal_from({s.com[0], s.com[1]});
  s.goal = goal_;
}

// The point of the path (start, then the waypoints) at arc length arc_m from the start,
// clamped to the path's ends.
Vec2 CourseTracker::point_at(double arc_m) const {
  for (std::size_t leg = 0; leg < done_m_.size(); ++leg) {
    const Vec2 &a = path_[leg], &b = path_[leg + 1];
    const double len = dist(a, b), along = arc_m - done_m_[leg];
    if (along <= len) {
      const double f = std::max(along, 0.0) / len;
      return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])};
    }
  }
  return path_.back();
}

// What the heading inputs point at (s.goal): the next waypoint, or with a lookahead the path
// lookahead_m_ ahead of the CoM's projection on the current leg. Once the projection is at
// the leg's end and the waypoint is not reached (cut too wide, or walked past), the waypoint
// itself again, so the robot comes back to it rather than following the next leg without it.
Vec2 CourseTracker::goal_from(const Vec2& com) const {
  const std::size_t leg = current_leg();
  if (lookahead_m_ <= 0 || completed()) return course_.waypoints[leg];
  const double at = along(leg, com);
  if (at >= dist(path_[leg], path_[leg + 1])) return course_.waypoints[leg];
  return point_at(done_m_[leg] + std::max(at, 0.0) + lookahead_m_);
}

// The CoM's progress: the legs before the one being walked plus its projection on that one,
// clamped to the leg.
double CourseTracker::progress_at(const std::array<double, 3>& com) const {
  const std::size_t leg = current_leg();
  const double len = dist(path_[leg], path_[leg + 1]);
  return done_m_[leg] + (completed() ? len : std::clamp(along(leg, {com[0], com[1]}), 0.0, len));
}

// The leg being walked: towards the first waypoint not yet reached, the last once all are.
std::size_t CourseTracker::current_leg() const {
  return std::min<std::size_t>(std::size_t(reached_), course_.waypoints.size() - 1);
}

// The CoM's projection on leg `leg`, m from its start (unclamped: < 0 behind, > length past it).
double CourseTracker::along(std::size_t leg, const Vec2& com) const {
  const Vec2 &a = path_[leg], &b = path_[leg + 1];
  return ((com[0] - a[0]) * (b[0] - a[0]) + (com[1] - a[1]) * (b[1] - a[1])) / dist(a, b);
}

void CourseTracker::sample(State& s) {
  const std::size_t window = std::size_t(std::lround(kVelocityWindowS / control_period_));
  recent_.push_back({s.com[0], s.com[1]});
  if (recent_.size() > window + 1) recent_.pop_front();
  s.walk = {recent_.back()[0] - recent_.front()[0], recent_.back()[1] - recent_.front()[1]};
  if (course_.empty() || completed()) return;
  const Vec2 com{s.com[0], s.com[1]};
  const std::size_t leg = std::size_t(reached_);
  // The heading error of the leg being walked, from 3 s after its start.
  const double vx = s.walk[0], vy = s.walk[1];
  // A robot that barely moves (under 5 cm in the second) has no heading to compare.
  if (s.time - last_reach_time_ >= kHeadingDelayS && recent_.size() == window + 1 && std::hypot(vx, vy) >= kWalkMinMoveM) {
    const Vec2 &a = path_[leg], &b = path_[leg + 1];
    const double want = std::atan2(b[1] - a[1], b[0] - a[0]);
    const double err = std::remainder(std::atan2(vy, vx) - want, 2 * std::numbers::pi);
    heading_sum_deg_ += std::fabs(err) / kDeg;
    ++heading_samples_;
  }
  if (dist(com, path_[leg + 1]) <= kWaypointReachM) {
    ++reached_;
    last_reach_time_ = s.time;
  }
  goal_ = goal_from(com);
  s.goal = goal_;
}

void CourseTracker::fill(TrialResult& r, const std::array<double, 3>& end) const {
  if (course_.empty()) return;
  CourseSummary& c = r.course;
  c.waypoints = int(course_.waypoints.size());
  c.reached = reached_;
  c.completed = completed();
  c.length_m = course_.length_m();
  c.progress_m = progress_at(end);
  c.heading_error_deg = heading_samples_ > 0 ? heading_sum_deg_ / double(heading_samples_) : 0.0;
}

}  // namespace gaitevo
