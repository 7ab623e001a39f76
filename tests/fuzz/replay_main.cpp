// Runs a fuzz target's LLVMFuzzerTestOneInput over files and directories given on the command
// line (the seed corpora, or a libFuzzer artifact to reproduce): the same properties without
// libFuzzer, in the GCC host, ASan and coverage builds. Exit 0 when every input passed (a
// violation aborts), 1 when an input could not be read or none was given.
#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

// An exactly sized heap copy, as libFuzzer passes it: a read past the end is an ASan report.
void runBytes(const std::vector<uint8_t>& bytes, size_t n) {
  std::vector<uint8_t> data(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
  LLVMFuzzerTestOneInput(data.empty() ? nullptr : data.data(), data.size());
}

// The input, then its proper prefixes (longest first): the length checks of the code under test
// against real packets cut short. Every prefix within the last 256 octets (a packet or table cut
// anywhere), then every 17th length below that (longer streams: each stream opens a 1 MiB window,
// which keeps this modest under ASan).
bool runFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "cannot read %s\n", path.c_str());
    return false;
  }
  const std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::vector<uint8_t> bytes(chars.begin(), chars.end());
  const size_t dense_from = bytes.size() > 256u ? bytes.size() - 256u : 0u;
  for (size_t n = bytes.size() + 1; n-- > 0;) {
    if (n >= dense_from || n % 17u == 0u) runBytes(bytes, n);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  int inputs = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    struct stat st {};
    if (stat(arg.c_str(), &st) != 0) {
      std::fprintf(stderr, "no such input %s\n", arg.c_str());
      return 1;
    }
    std::vector<std::string> files;
    if (S_ISDIR(st.st_mode)) {
      DIR* dir = opendir(arg.c_str());
      if (dir == nullptr) return 1;
      while (const dirent* e = readdir(dir)) {
        const std::string name = e->d_name;
        if (name != "." && name != "..") files.push_back(arg + "/" + name);
      }
      closedir(dir);
      std::sort(files.begin(), files.end());
    } else {
      files.push_back(arg);
    }
    for (const std::string& f : files) {
      if (!runFile(f)) return 1;
      ++inputs;
    }
  }
  std::printf("%d inputs passed\n", inputs);
  return inputs > 0 ? 0 : 1;
}
