// main() of the fuzz targets in a build without libFuzzer: runs every file named on the
// command line (or every file in a named folder) through LLVMFuzzerTestOneInput once, so the
// seed and regression corpora are replayed by ctest in every build tree.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {
int replay(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "replay: cannot read %s\n", file.c_str());
    return 1;
  }
  const std::vector<char> bytes{std::istreambuf_iterator<char>(in), {}};
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  int inputs = 0, bad = 0;
  for (int a = 1; a < argc; ++a) {
    const fs::path p(argv[a]);
    std::vector<fs::path> files;
    if (fs::is_directory(p)) {
      for (const auto& e : fs::directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else {
      files.push_back(p);
    }
    for (const fs::path& f : files) {
      bad += replay(f);
      ++inputs;
    }
  }
  std::printf("replayed %d inputs\n", inputs);
  return bad == 0 && inputs > 0 ? 0 : 1;
}
