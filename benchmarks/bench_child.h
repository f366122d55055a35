// One measured run in a forked child process, shared by the benchmarks: its peak memory (the
// child's maxrss) is its own, and a run that hangs, crashes or exceeds its CPU-time limit costs
// only its own row. The child sends its JSON back through a pipe.
#pragma once

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "bench_clock.h"
#include "pattern/error.h"

namespace pattern::bench {

// Finite numbers only: NaN or infinity become null, so that the JSON stays valid and the
// reader sees the finding instead of a made-up number.
inline nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

// An Error as one line of a JSON row: "code: message".
inline std::string error_text(const Error& e) { return std::string(to_string(e.code())) + ": " + e.message(); }

// Where and when a benchmark ran: host, cores, UTC date, the load average at the start (the
// machine is shared), and the BLAS thread count, which changes CHOLMOD's rounding and speed.
inline nlohmann::json machine_info() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const std::time_t t = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  const char* blas_threads = std::getenv("OPENBLAS_NUM_THREADS");
  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  return {{"host", host}, {"cores", sysconf(_SC_NPROCESSORS_ONLN)}, {"date", date}, {"load_average_1min_at_start", load[0]},
          {"OPENBLAS_NUM_THREADS", blas_threads ? blas_threads : "unset"}};
}

// Runs `body` in a child process limited to `time_limit` seconds of CPU time; returns its JSON
// with `wall_seconds`, `cpu_seconds` and `peak_rss_mb` added, and `error` set when the child
// threw, was stopped at the limit or died.
inline nlohmann::json in_child(const std::function<nlohmann::json()>& body, int time_limit) {
  using nlohmann::json;
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) return {{"error", "pipe failed"}};
  std::cout.flush();
  std::fflush(nullptr);
  const double start = now_seconds();
  const pid_t pid = fork();
  if (pid < 0) {
    close(pipe_fd[0]);
    close(pipe_fd[1]);
    return {{"error", "fork failed"}};
  }
  if (pid == 0) {
    close(pipe_fd[0]);
    // The limit is on CPU time (SIGXCPU), so that a loaded machine does not turn slow runs into
    // timeouts; a wall-clock alarm at 10x is the backstop for a run that blocks.
    rlimit cpu{static_cast<rlim_t>(time_limit), static_cast<rlim_t>(time_limit) + 5};
    setrlimit(RLIMIT_CPU, &cpu);
    alarm(static_cast<unsigned>(10 * time_limit));
    json result;
    try {
      result = body();
    } catch (const Error& e) {
      result = {{"error", error_text(e)}};
    } catch (const std::exception& e) {
      result = {{"error", std::string("exception: ") + e.what()}};
    }
    const std::string text = result.dump();
    size_t written = 0;
    while (written < text.size()) {
      const ssize_t n = write(pipe_fd[1], text.data() + written, text.size() - written);
      if (n <= 0) break;
      written += static_cast<size_t>(n);
    }
    close(pipe_fd[1]);
    _exit(0);
  }
  close(pipe_fd[1]);
  std::string text;
  char buffer[65536];
  for (ssize_t n; (n = read(pipe_fd[0], buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<size_t>(n));
  close(pipe_fd[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  json result = json::parse(text, nullptr, false);
  if (result.is_discarded() || !result.is_object()) result = json::object();
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    result["error"] = sig == SIGXCPU   ? "over the limit of " + std::to_string(time_limit) + " s of CPU time"
                      : sig == SIGALRM ? "blocked: over " + std::to_string(10 * time_limit) + " s of wall time"
                                       : "killed by signal " + std::to_string(sig);
  }
  result["wall_seconds"] = now_seconds() - start;
  result["peak_rss_mb"] = usage.ru_maxrss / 1024.0;  // kB on Linux
  // CPU time of the child: on a shared machine, the figure to compare (wall times include waiting).
  result["cpu_seconds"] = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                          1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  return result;
}

}  // namespace pattern::bench
