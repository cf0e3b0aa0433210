#include "run_folder.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

#include "csv.hpp"
#include "errors.hpp"
#include "text.hpp"

namespace gaitevo {

namespace {
// POSIX record locks belong to the process: a second lock of the same file from this
// process would succeed, and closing it would drop the first. So this process also keeps
// the list of the folders it holds.
std::mutex g_held_mutex;
std::set<std::string> g_held;

std::string lock_key(const std::string& dir) {
  std::error_code ec;
  const auto p = std::filesystem::weakly_canonical(dir, ec);
  return ec ? dir : p.string();
}
}  // namespace

RunLock::RunLock(const std::string& dir) : key_(lock_key(dir)) {
  const std::string path = (std::filesystem::path(dir) / kLockFile).string();
  {
    std::lock_guard<std::mutex> lk(g_held_mutex);
    if (g_held.count(key_)) {
      throw ConfigError("output folder " + dir + " is in use by another running gaitevo evolve (pid " +
                        std::to_string(::getpid()) + ", this process)");
    }
  }
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw ConfigError("output folder " + dir + " is not writable: cannot create " + path + ": " +
                      std::strerror(errno));
  }
  struct flock fl;
  std::memset(&fl, 0, sizeof fl);
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  if (::fcntl(fd_, F_SETLK, &fl) != 0) {
    const int err = errno;
    struct flock probe;
    std::memset(&probe, 0, sizeof probe);
    probe.l_type = F_WRLCK;
    probe.l_whence = SEEK_SET;
    std::string who;
    if (::fcntl(fd_, F_GETLK, &probe) == 0 && probe.l_type != F_UNLCK) {
      who = " (pid " + std::to_string(probe.l_pid) + ")";
    }
    ::close(fd_);
    fd_ = -1;
    if (err == EACCES || err == EAGAIN) {
      throw ConfigError("output folder " + dir + " is in use by another running gaitevo evolve" +
                        who + "; wait for it to end or choose another --out");
    }
    throw ConfigError("cannot lock " + path + ": " + std::strerror(err));
  }
  std::lock_guard<std::mutex> lk(g_held_mutex);
  g_held.insert(key_);
}

RunLock::~RunLock() {
  if (fd_ < 0) return;
  ::close(fd_);
  std::lock_guard<std::mutex> lk(g_held_mutex);
  g_held.erase(key_);
}

bool holds_run(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const char* name : {"run.toml", "stats.csv", "champion.genome", "checkpoints", "best"}) {
    if (fs::exists(fs::path(dir) / name, ec)) return true;
  }
  return false;
}

std::string stats_csv_header() {
  return "generation,best_fitness,mean_fitness,std_fitness,best_distance_m,best_speed_mps,"
         "evaluations,fell_fraction,diverged,evaluations_total,best_index,mean_distance_m,"
         "champion_fitness,champion_generation,best_gait\n";
}

std::string stats_csv_row(const GenerationStats& s) {
  std::ostringstream os;
  os << s.generation << ',' << format_g17(s.best_fitness) << ',' << format_g17(s.mean_fitness) << ','
     << format_g17(s.std_fitness) << ',' << format_g17(s.best_distance_m) << ','
     << format_g17(s.best_speed_mps) << ',' << s.evaluations << ',' << format_g17(s.fell_fraction)
     << ',' << s.diverged << ',' << s.evaluations_total << ',' << s.best_index << ','
     << format_g17(s.mean_distance_m) << ',' << format_g17(s.champion_fitness) << ','
     << s.champion_generation << ',' << s.best_gait << '\n';
  return os.str();
}

std::string curriculum_csv(const std::vector<GenerationStats>& history, bool restarts) {
  std::string out = restarts ? "generation,randomize_level,elite_survival,attempt_start\n"
                             : "generation,randomize_level,elite_survival\n";
  for (const auto& s : history) {
    if (s.randomize_level < 0) continue;
    out += std::to_string(s.generation) + ',' + std::to_string(s.randomize_level) + ',' + format_g17(s.elite_survival);
    out += restarts ? ',' + std::to_string(s.attempt_start) + '\n' : std::string("\n");
  }
  return out;
}

std::string stats_csv(const std::vector<GenerationStats>& history) {
  std::string out = stats_csv_header();
  for (const auto& s : history) out += stats_csv_row(s);
  return out;
}

std::string timing_csv_header() {
  return "generation,wall_s,evaluations,evals_per_s,checkpoint_s,ranks,per_rank_evaluations,simulated_s,"
         "per_rank_busy_s\n";
}

std::string timing_csv_row(int generation, double wall_s, int evaluations, double checkpoint_s,
                           const std::vector<long>& per_rank, double simulated_s,
                           const std::vector<double>& busy_s) {
  char buf[160];
  const double rate = wall_s > 0 ? evaluations / wall_s : 0.0;
  std::snprintf(buf, sizeof buf, "%d,%.6f,%d,%.3f,%.6f,%zu,", generation, wall_s, evaluations, rate,
                checkpoint_s, per_rank.size());
  std::string row = buf;
  for (std::size_t i = 0; i < per_rank.size(); ++i) {
    if (i) row += ';';
    row += std::to_string(per_rank[i]);
  }
  std::snprintf(buf, sizeof buf, ",%.3f,", simulated_s);
  row += buf;
  for (std::size_t i = 0; i < busy_s.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.3f", i ? ";" : "", busy_s[i]);
    row += buf;
  }
  return row + '\n';
}

std::string timing_csv_truncate(const std::string& text, int last) {
  std::string out = timing_csv_header();
  for (const CsvRow& row : parse_csv(text).rows) {
    const std::optional<double> gen = parse_number(row.fields[0]);
    // A row of a gaitevo before per_rank_busy_s gets that column empty.
    if (gen && *gen >= 1 && *gen <= last && *gen == static_cast<int>(*gen))
      out += row.text + (row.fields.size() == 8 ? ",\n" : "\n");
  }
  return out;
}

std::string best_file_name(int generation) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "gen-%04d.genome", generation);
  return buf;
}

}  // namespace gaitevo
