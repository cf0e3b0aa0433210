#include "checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <boost/archive/binary_iarchive_impl.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/archive/impl/archive_serializer_map.ipp>
#include <boost/archive/impl/basic_binary_iarchive.ipp>
#include <boost/archive/impl/basic_binary_iprimitive.ipp>
#include <boost/serialization/array_optimization.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/vector.hpp>

#include "errors.hpp"
#include "fsutil.hpp"
#include "hash.hpp"
#include "text.hpp"

namespace gaitevo {
namespace {
// Boost's binary_iarchive, except that every length prefix (a string's size, an element
// count) must not exceed the payload's size: a corrupt or
// hostile prefix is refused before anything is allocated for it, instead of asking for
// gigabytes (found by the checkpoint fuzzer, docs/RELIABILITY.md). Reads what
// binary_oarchive wrote, byte for byte.
class BoundedIarchive
    : public boost::archive::binary_iarchive_impl<BoundedIarchive, char, std::char_traits<char>> {
  using Base = boost::archive::binary_iarchive_impl<BoundedIarchive, char, std::char_traits<char>>;
  friend class boost::archive::detail::interface_iarchive<BoundedIarchive>;
  friend class boost::archive::basic_binary_iarchive<BoundedIarchive>;
  friend class boost::archive::basic_binary_iprimitive<BoundedIarchive, char, std::char_traits<char>>;
  friend class boost::archive::load_access;

 public:
  BoundedIarchive(std::istream& is, std::size_t payload_bytes) : Base(is, 0), limit_(payload_bytes) {
    init(0);  // the archive header, as binary_iarchive's constructor reads it
    // Archives before library version 6 read element counts as 32-bit values, past the
    // bound below; gaitevo's checkpoints were never written by such a Boost.
    if (get_library_version() < boost::serialization::library_version_type(6)) {
      throw DataError("archive library version " + std::to_string(unsigned(get_library_version())) +
                      " is older than any gaitevo checkpoint");
    }
  }

 private:
  template <class T>
  void load(T& t) {
    Base::load(t);
  }
  void load(std::size_t& n) {
    Base::load(n);
    check(n);
  }
  void load(boost::serialization::collection_size_type& n) {
    Base::load(n);
    check(std::size_t(n));
  }
  void check(std::size_t n) const {
    if (n > limit_) {
      throw DataError("a length prefix of " + std::to_string(n) + " exceeds the payload's " +
                      std::to_string(limit_) + " bytes");
    }
  }
  std::size_t limit_;
};
}  // namespace
}  // namespace gaitevo

// Vectors of numbers as one block, as binary_iarchive reads (and binary_oarchive wrote) them.
BOOST_SERIALIZATION_USE_ARRAY_OPTIMIZATION(gaitevo::BoundedIarchive)

namespace gaitevo {
namespace {

constexpr char kMagic[8] = {'G', 'E', 'V', 'O', 'C', 'K', 'P', 'T'};

void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_u64(std::string& s, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
std::uint64_t get_le(std::string_view s, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(s[at + i])) << (8 * i);
  return v;
}

// One function for both directions: Boost archives define operator& for saving and loading.
// A trial result is its packed form (result.hpp) as a vector, whose stored length is the
// number of fields the writer knew: a checkpoint written before later fields existed reads
// with those fields at their defaults; one from a gaitevo with more fields is refused.
template <class Ar>
void io(Ar& ar, TrialResult& r) {
  std::vector<double> v;
  if constexpr (Ar::is_saving::value) {
    const auto p = pack(r);
    v.assign(p.begin(), p.end());
  }
  ar & v;
  if constexpr (Ar::is_loading::value) r = unpack_stored(v);
}

template <class Ar>
void io(Ar& ar, GenerationStats& s) {
  ar & s.generation & s.best_fitness & s.mean_fitness & s.std_fitness & s.best_distance_m &
      s.best_speed_mps & s.evaluations & s.fell_fraction & s.diverged & s.evaluations_total &
      s.best_index & s.mean_distance_m & s.champion_fitness & s.champion_generation & s.best_gait;
}

template <class Ar, class T>
void io_vector(Ar& ar, std::vector<T>& v) {
  std::uint64_t n = v.size();
  ar & n;
  if constexpr (Ar::is_loading::value) {
    if (n > (1u << 24)) throw DataError("implausible element count");
    v.resize(n);
  }
  for (T& x : v) io(ar, x);
}

template <class Ar>
void io(Ar& ar, Checkpoint& c, std::uint32_t format) {
  ar & c.config_toml & c.model_fingerprint & c.topology & c.gene_count;
  GaState& s = c.state;
  ar & s.generation & s.population & s.engine & s.evaluations_total;
  io_vector(ar, s.results);
  io_vector(ar, s.history);
  ar & s.champion.genes & s.champion.generation & s.champion.index;
  io(ar, s.champion.result);
  if (format < 2) return;
  ar & s.randomize_level & s.champion.survival;
  for (GenerationStats& g : s.history) ar & g.randomize_level & g.elite_survival;
  if (format < 4) return;
  ar & s.attempt_start;
  for (GenerationStats& g : s.history) ar & g.attempt_start;
  if (format < 5) return;  // older runs: their simulated seconds count from the resume
  ar & s.simulated_s_total;
}

bool share_or_unset(double x) { return x == -1.0 || (x >= 0.0 && x <= 1.0); }

void check_consistent(const Checkpoint& c) {
  const GaState& s = c.state;
  // Strings that end up in JSON (champion, hall of fame, report): found by the checkpoint fuzzer.
  for (const std::string* t : {&c.config_toml, &c.model_fingerprint, &c.topology, &s.engine}) {
    if (!is_utf8(*t)) throw DataError("a text field is not UTF-8");
  }
  for (const GenerationStats& g : s.history) {
    if (!is_utf8(g.best_gait)) throw DataError("generation " + std::to_string(g.generation) + ": gait is not UTF-8 text");
  }
  if (s.generation < 1) throw DataError("generation " + std::to_string(s.generation) + " is not positive");
  if (s.population.empty()) throw DataError("empty population");
  if (s.results.size() != s.population.size()) throw DataError("result count differs from population size");
  if (static_cast<int>(s.history.size()) != s.generation) throw DataError("statistics history length differs from generation");
  for (const Genes& g : s.population) {
    if (static_cast<int>(g.size()) != c.gene_count) throw DataError("a genome has the wrong gene count");
  }
  if (s.champion.generation < 1 || static_cast<int>(s.champion.genes.size()) != c.gene_count) {
    throw DataError("champion missing or of the wrong size");
  }
  if (s.randomize_level < 0 || s.randomize_level > 1000000)
    throw DataError("curriculum level " + std::to_string(s.randomize_level) + " outside 0 to 1000000");
  if (!share_or_unset(s.champion.survival)) throw DataError("champion survival outside [0, 1]");
  if (!(s.simulated_s_total >= 0.0) || !std::isfinite(s.simulated_s_total))
    throw DataError("simulated seconds " + format_shortest(s.simulated_s_total) + " are not a finite count >= 0");
  if (s.attempt_start < 1 || s.attempt_start > s.generation + 1)
    throw DataError("attempt start " + std::to_string(s.attempt_start) + " outside 1 to generation + 1 (" +
                    std::to_string(s.generation + 1) + ")");
  for (const GenerationStats& g : s.history) {
    if (g.randomize_level < -1 || g.randomize_level > 1000000 || !share_or_unset(g.elite_survival))
      throw DataError("generation " + std::to_string(g.generation) + ": curriculum level or elite survival out of range");
    if (g.attempt_start < 1 || g.attempt_start > g.generation)
      throw DataError("generation " + std::to_string(g.generation) + ": attempt start " +
                      std::to_string(g.attempt_start) + " outside 1 to the generation");
  }
}

}  // namespace

std::string encode_checkpoint(const Checkpoint& c) {
  std::ostringstream os(std::ios::binary);
  {
    boost::archive::binary_oarchive oa(os);
    io(oa, const_cast<Checkpoint&>(c), kCheckpointFormat);  // saving does not modify
  }
  const std::string payload = os.str();
  std::string out(kMagic, sizeof kMagic);
  put_u32(out, kCheckpointFormat);
  put_u32(out, static_cast<std::uint32_t>(kCheckpointHeaderSize));
  put_u64(out, payload.size());
  const std::uint64_t sum = fnv1a64(payload, fnv1a64(out));
  put_u64(out, sum);
  out += payload;
  return out;
}

Checkpoint decode_checkpoint(std::string_view bytes, const std::string& origin) {
  auto fail = [&](const std::string& why) { return DataError(origin + ": " + why); };
  if (bytes.size() < kCheckpointHeaderSize) throw fail("too short for a checkpoint header");
  if (std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) throw fail("not a gaitevo checkpoint (bad magic)");
  const auto version = static_cast<std::uint32_t>(get_le(bytes, 8, 4));
  if (version < kOldestCheckpointFormat || version > kCheckpointFormat) {
    throw fail("checkpoint format " + std::to_string(version) + ", this gaitevo reads formats " +
               std::to_string(kOldestCheckpointFormat) + " to " + std::to_string(kCheckpointFormat));
  }
  if (get_le(bytes, 12, 4) != kCheckpointHeaderSize) throw fail("bad header size");
  const std::uint64_t length = get_le(bytes, 16, 8);
  if (length != bytes.size() - kCheckpointHeaderSize) {
    throw fail("payload length " + std::to_string(length) + " but " +
               std::to_string(bytes.size() - kCheckpointHeaderSize) + " bytes follow the header (truncated?)");
  }
  const std::string_view payload = bytes.substr(kCheckpointHeaderSize);
  const std::uint64_t sum = fnv1a64(payload, fnv1a64(bytes.substr(0, 24)));
  if (sum != get_le(bytes, 24, 8)) throw fail("checksum mismatch (corrupt file)");
  Checkpoint c;
  try {
    std::istringstream is(std::string(payload), std::ios::binary);
    BoundedIarchive ia(is, payload.size());
    io(ia, c, version);
  } catch (const DataError& e) {
    throw fail(e.what());
  } catch (const std::exception& e) {
    throw fail(std::string("payload does not deserialise: ") + e.what());
  }
  try {
    check_consistent(c);
  } catch (const DataError& e) {
    throw fail(e.what());
  }
  return c;
}

std::string checkpoint_file_name(int generation) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "gen-%06d.ckpt", generation);
  return buf;
}

std::vector<std::pair<int, std::string>> list_checkpoints(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::pair<int, std::string>> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    int gen = 0;
    char tail[8] = {0};
    if (name.size() == 15 && std::sscanf(name.c_str(), "gen-%6d.%4s", &gen, tail) == 2 &&
        std::string(tail) == "ckpt" && checkpoint_file_name(gen) == name) {
      out.emplace_back(gen, entry.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string save_checkpoint(const std::string& dir, const Checkpoint& c, int keep) {
  namespace fs = std::filesystem;
  const std::string path = (fs::path(dir) / checkpoint_file_name(c.state.generation)).string();
  write_file_atomic(path, encode_checkpoint(c));
  auto all = list_checkpoints(dir);
  std::vector<std::string> doomed;
  for (const auto& [gen, p] : all) {
    if (gen > c.state.generation) doomed.push_back(p);
  }
  std::erase_if(all, [&](const auto& e) { return e.first > c.state.generation; });
  const std::size_t k = static_cast<std::size_t>(std::max(keep, 1));
  for (std::size_t i = 0; i + k < all.size(); ++i) doomed.push_back(all[i].second);
  for (const std::string& p : doomed) {
    std::error_code ec;
    fs::remove(p, ec);  // a leftover file is harmless; never fail the run for it
  }
  return path;
}

std::optional<LoadedCheckpoint> load_latest_checkpoint(const std::string& dir) {
  const auto all = list_checkpoints(dir);
  if (all.empty()) return std::nullopt;
  LoadedCheckpoint out;
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    try {
      std::string bytes;
      try {
        bytes = read_file(it->second);
      } catch (const std::exception& e) {
        throw DataError(it->second + ": " + e.what());
      }
      out.checkpoint = decode_checkpoint(bytes, it->second);
      if (out.checkpoint.state.generation != it->first) {
        throw DataError(it->second + ": holds generation " +
                        std::to_string(out.checkpoint.state.generation) + ", not " +
                        std::to_string(it->first));
      }
      out.path = it->second;
      return out;
    } catch (const DataError& e) {
      out.rejected.push_back(e.what());
    }
  }
  std::string msg = "no valid checkpoint in " + dir + ":";
  for (const std::string& r : out.rejected) msg += "\n  " + r;
  throw DataError(msg);
}

}  // namespace gaitevo

// The archive's code, which Boost instantiates in its library only for its own archives.
template class boost::archive::basic_binary_iprimitive<gaitevo::BoundedIarchive, char, std::char_traits<char>>;
template class boost::archive::basic_binary_iarchive<gaitevo::BoundedIarchive>;
template class boost::archive::detail::archive_serializer_map<gaitevo::BoundedIarchive>;
