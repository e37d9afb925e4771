#pragma once
// What every benchmark prints about how it was run: the machine and its load.
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>

#include "core/errors.h"

namespace nctd::bench {

inline std::string load_average() {  // the 1, 5 and 15 minute load averages
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

inline std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "?";
}

// A benchmark's main: errors are said on stderr with the program's name and exit with their code (2 for input).
template <class Run>
int run_main(const char* name, Run run) {
  try {
    return run();
  } catch (const Error& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", name, e.what());
    return 2;
  }
}

}  // namespace nctd::bench
