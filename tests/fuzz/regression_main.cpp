// The fuzz targets as regression tests (ctest fuzz.<name>), built by any compiler: every file
// of the corpus folder and of the crash folders given goes through LLVMFuzzerTestOneInput
// once. A crash fails the test by crashing it; an empty or missing corpus folder fails it too,
// so the test cannot pass on nothing.
//
//   fuzz_regression_<name> CORPUS_DIR [MORE_DIR...]   (MORE_DIRs may be absent: no crash yet)

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

std::vector<std::filesystem::path> files_in(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir, ec))
    if (entry.is_regular_file() && entry.path().filename().string().front() != '.')
      out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

bool run(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "%s: cannot be read\n", file.c_str());
    return false;
  }
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  std::vector<uint8_t> input(bytes.begin(), bytes.end());
  // A copy of exactly the input's size, as libFuzzer hands it: reads past its end are caught
  // by ASan in a sanitizer build.
  LLVMFuzzerTestOneInput(input.data(), input.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR [MORE_DIR...]\n", argv[0]);
    return 2;
  }
  const std::vector<std::filesystem::path> corpus = files_in(argv[1]);
  if (corpus.empty()) {
    std::fprintf(stderr, "%s: no corpus files (missing or empty folder)\n", argv[1]);
    return 1;
  }
  std::size_t inputs = 0;
  bool ok = true;
  for (int a = 1; a < argc; ++a) {
    const std::vector<std::filesystem::path> files = a == 1 ? corpus : files_in(argv[a]);
    for (const auto& file : files) {
      ok = run(file) && ok;
      ++inputs;
    }
    std::printf("%s: %zu inputs\n", argv[a], files.size());
  }
  std::printf("%zu inputs, none crashed\n", inputs);
  return ok ? 0 : 1;
}
