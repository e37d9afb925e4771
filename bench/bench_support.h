#pragma once
// What every benchmark prints about how it was run: the machine and its load.
#include <fstream>
#include <string>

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

}  // namespace nctd::bench
