// What the cambench command-line tests share: running the executable, reading what it wrote, and
// scratch paths unique to the test process.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cambench/testing/test_support.h"

namespace cambench::cli_test {

struct Result {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

inline Result run(const std::string& args) {
  // One file per process and call: ctest runs these tests in parallel processes.
  static int calls = 0;
  const std::string err_file = cambench::testing::scratch_folder() + "cambench_cli_test_stderr_" +
                               std::to_string(getpid()) + "_" + std::to_string(calls++) + ".txt";
  const std::string command = std::string(CAMBENCH_EXE) + " " + args + " 2>" + err_file;
  Result r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (FILE* f = fopen(err_file.c_str(), "r")) {
    while ((n = fread(buffer.data(), 1, buffer.size(), f)) > 0) r.err.append(buffer.data(), n);
    fclose(f);
  }
  std::remove(err_file.c_str());
  return r;
}

inline std::vector<std::vector<double>> parse_csv(const std::string& text, std::string* header) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream fields(line);
    std::string f;
    while (std::getline(fields, f, ',')) row.push_back(std::stod(f));
    rows.push_back(row);
  }
  return rows;
}

// A command that must fail: its exit code and a part of its message.
struct BadInputCase {
  std::string args;
  int exit_code;
  std::string message;
};

inline std::string slurp(const std::string& path) { return cambench::testing::read_file_bytes(path); }

// The path temp_path(name) gives, without clearing it.
inline std::string temp_path_kept(const std::string& name) {
  return cambench::testing::scratch_folder() + "cambench_cli_" + name + "_" + std::to_string(getpid());
}

// A fresh folder name in the test's scratch folder, unique to this process.
inline std::string temp_path(const std::string& name) {
  const std::string p = temp_path_kept(name);
  std::filesystem::remove_all(p);
  return p;
}

// The value of `column` in the first data row of a CSV file.
inline std::string first_row_field(const std::string& csv, const std::string& column) {
  std::istringstream in(csv);
  std::string header, row, name, value;
  std::getline(in, header);
  std::getline(in, row);
  std::istringstream h(header), r(row);
  while (std::getline(h, name, ',') && std::getline(r, value, ',')) {
    if (name == column) return value;
  }
  return "";
}

// While `first` runs (started in the background, and seen busy once `busy_file` exists), `second` on
// the same folder; returns the second's exit code and stderr, after both ended (the first with 0).
inline Result while_running(const std::string& first, const std::string& busy_file,
                            const std::string& second) {
  const std::string err = temp_path("lock_err") + ".txt", script_path = temp_path("lock_script") + ".sh";
  std::ofstream(script_path) << CAMBENCH_EXE << " " << first << " 2>/dev/null &\n"
                             << "pid=$!\n"
                             << "for i in $(seq 1 4000); do [ -f " << busy_file
                             << " ] && break; sleep 0.002; done\n"
                             << CAMBENCH_EXE << " " << second << " 2>" << err << "\n"
                             << "code=$?\n"
                             << "wait $pid || exit 99\n"
                             << "exit $code\n";
  const int status = std::system(("bash " + script_path).c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err);
  return r;
}

}  // namespace cambench::cli_test
