// A libFuzzer-compatible driver for compilers without -fsanitize=fuzzer (GCC): runs every file
// given (or every file in the folders given) through LLVMFuzzerTestOneInput, then, with
// -max_total_time=N, random mutations of them (byte flips, inserts, deletes, splices) for N
// seconds with a fixed seed. It finds far less than libFuzzer (no coverage feedback) but runs
// under the same sanitizer build as the tests, which is what CI has time for.
// -timeout=N (seconds, default 20, as libFuzzer's 1200 is too long for CI) ends the process with
// status 70 when one input runs longer, writing it as <prefix>timeout-<n>-bytes: a hang is a finding.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
// Called by the sanitizers just before they abort (weak: absent without -fsanitize).
extern "C" void __sanitizer_set_death_callback(void (*callback)(void)) __attribute__((weak));

namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string* current_input = nullptr;
std::string crash_prefix = "./";

// Saves the input that is about to kill the process as <prefix>crash-<n bytes>, as libFuzzer does.
void save_current_input() {
  if (!current_input) return;
  const std::string path = crash_prefix + "crash-" + std::to_string(current_input->size()) + "-bytes";
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(current_input->data(), 1, current_input->size(), f);
    std::fclose(f);
    std::fprintf(stderr, "standalone fuzz driver: input written to %s\n", path.c_str());
  }
}

// From a signal handler, so only async-signal-safe calls (open, write, _exit).
void on_timeout(int) {
  static const char note[] = "standalone fuzz driver: one input ran past -timeout; ";
  (void)!write(2, note, sizeof note - 1);
  if (current_input) {
    char path[4096];
    const std::string& prefix = crash_prefix;
    size_t n = std::min(prefix.size(), sizeof path - 64);
    std::memcpy(path, prefix.data(), n);
    n += static_cast<size_t>(std::snprintf(path + n, 64, "timeout-%zu-bytes", current_input->size()));
    path[n] = '\0';
    const int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      (void)!write(fd, current_input->data(), current_input->size());
      close(fd);
      (void)!write(2, "input written to ", 17);
      (void)!write(2, path, n);
    }
  }
  (void)!write(2, "\n", 1);
  _exit(70);
}

unsigned timeout_seconds = 20;

void run_one(const std::string& bytes) {
  // A copy on the heap of exactly the input's size, so ASan sees reads past the end.
  std::vector<std::uint8_t> copy(bytes.begin(), bytes.end());
  current_input = &bytes;
  alarm(timeout_seconds);
  LLVMFuzzerTestOneInput(copy.data(), copy.size());
  alarm(0);
  current_input = nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  double max_total_time = 0;
  std::size_t max_len = 4096;
  unsigned seed = 1;
  std::vector<std::string> corpus;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("-max_total_time=", 0) == 0) max_total_time = std::atof(arg.c_str() + 16);
    else if (arg.rfind("-max_len=", 0) == 0) max_len = std::strtoul(arg.c_str() + 9, nullptr, 10);
    else if (arg.rfind("-artifact_prefix=", 0) == 0) crash_prefix = arg.substr(17);
    else if (arg.rfind("-timeout=", 0) == 0) timeout_seconds = static_cast<unsigned>(std::strtoul(arg.c_str() + 9, nullptr, 10));
    else if (arg.rfind("-seed=", 0) == 0) seed = static_cast<unsigned>(std::strtoul(arg.c_str() + 6, nullptr, 10));
    else if (arg.rfind("-", 0) == 0) continue;  // other libFuzzer flags: ignored
    else if (fs::is_directory(arg)) {
      std::vector<fs::path> files;
      for (const auto& e : fs::recursive_directory_iterator(arg))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) corpus.push_back(read(f));
    } else {
      corpus.push_back(read(arg));
    }
  }
  if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(save_current_input);
  std::signal(SIGALRM, on_timeout);
  for (const auto& c : corpus) run_one(c);
  long long executions = static_cast<long long>(corpus.size());
  if (max_total_time > 0) {
    if (corpus.empty()) corpus.push_back(std::string());
    std::mt19937_64 rng(seed);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(max_total_time);
    while (std::chrono::steady_clock::now() < end) {
      std::string input = corpus[rng() % corpus.size()];
      if (input.size() > max_len) input.resize(max_len);
      const int mutations = 1 + static_cast<int>(rng() % 8);
      for (int m = 0; m < mutations; ++m) {
        switch (rng() % 5) {
          case 0:
            if (!input.empty()) input[rng() % input.size()] ^= static_cast<char>(1u << (rng() % 8));
            break;
          case 1:
            if (!input.empty()) input[rng() % input.size()] = static_cast<char>(rng());
            break;
          case 2:
            input.insert(input.begin() + static_cast<long>(input.empty() ? 0 : rng() % input.size()), static_cast<char>(rng()));
            break;
          case 3:
            if (!input.empty()) input.erase(rng() % input.size(), 1 + rng() % 16);
            break;
          case 4: {
            const std::string& other = corpus[rng() % corpus.size()];
            if (!other.empty()) {
              const std::size_t from = rng() % other.size();
              input.insert(input.empty() ? 0 : rng() % input.size(), other.substr(from, 1 + rng() % 64));
            }
            break;
          }
        }
      }
      if (input.size() > max_len) input.resize(max_len);
      run_one(input);
      ++executions;
    }
  }
  std::printf("standalone fuzz driver: %lld executions (%zu corpus inputs), no crash\n", executions, corpus.size());
  return 0;
}
