#include "lidar_completion/core/gnuplot.h"

#include <cstdlib>
#include <fstream>

namespace lidar_completion {

bool gnuplotAvailable() {
  return std::system("command -v gnuplot >/dev/null 2>&1") == 0;
}

bool runGnuplot(const std::string& script_path, const std::string& script, bool quiet,
                std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error)
      *error = why;
    return false;
  };
  {
    std::ofstream out(script_path);
    if (!(out << script))
      return fail(script_path + ": cannot write the gnuplot script");
  }
  if (!gnuplotAvailable())
    return fail("gnuplot is not installed (Debian package gnuplot-nox)");
  const std::string command = "gnuplot '" + script_path + "'" + (quiet ? " 2>/dev/null" : "");
  if (std::system(command.c_str()) != 0)
    return fail("gnuplot failed on " + script_path);
  return true;
}

}  // namespace lidar_completion
