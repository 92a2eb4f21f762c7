#include "ensemble_slurm.hpp"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cstring>
#include <filesystem>
#include <regex>

#include "front_door.hpp"
#include "granular/atomic_file.hpp"
#include "granular/error.hpp"

extern char** environ;

namespace granular::app {
namespace {

namespace fs = std::filesystem;

// Runs argv (no shell) and returns its exit status and what it printed.
struct Ran {
  int status = -1;
  std::string out;
};
Ran run_capture(const std::vector<std::string>& argv) {
  Ran r;
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) return r;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[0]);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fd[1]);
  if (spawned == 0) {
    char buf[4096];
    for (ssize_t n; (n = read(pipe_fd[0], buf, sizeof buf)) > 0;) r.out.append(buf, static_cast<std::size_t>(n));
    int status = 0;
    if (waitpid(pid, &status, 0) == pid && WIFEXITED(status)) r.status = WEXITSTATUS(status);
  }
  close(pipe_fd[0]);
  return r;
}

std::string trimmed(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  return s;
}

}  // namespace

std::string slurm_options_problem(const SlurmOptions& o) {
  if (!o.partition.empty() && !std::regex_match(o.partition, std::regex("[A-Za-z0-9_.,-]{1,64}")))
    return fmt::format("--partition {}: a partition name is letters, digits and _ . , - (up to 64); e.g. --partition "
                       "normal",
                       shell_quote(o.partition));
  if (!o.time.empty() &&
      !std::regex_match(o.time, std::regex("([0-9]{1,3}-)?[0-9]{1,4}(:[0-5][0-9]){0,2}")))
    return fmt::format("--time {}: a time limit is HH:MM:SS (or D-HH:MM:SS, MM:SS, MM), e.g. --time 01:30:00",
                       shell_quote(o.time));
  if (o.max_running < 0) return fmt::format("--max-running {}: must be 1 or more (or left out: no limit)", o.max_running);
  return "";
}

std::string slurm_folder_problem(const std::string& dir) {
  for (const char c : dir)
    if (std::isspace(static_cast<unsigned char>(c)) || c == '"' || c == '\'' || c == '\\' || c == '%' ||
        static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      return fmt::format("--out {}: the Slurm scripts name the folder on #SBATCH lines, which take no blanks, quotes, "
                         "backslashes or '%': choose a folder without them",
                         shell_quote(dir));
  return "";
}

std::string array_list(const std::vector<std::size_t>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size();) {
    std::size_t j = i;
    while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += j > i ? fmt::format("{}-{}", v[i], v[j]) : std::to_string(v[i]);
    i = j + 1;
  }
  return out;
}

SlurmScripts write_slurm_scripts(const std::string& binary, const std::string& dir,
                                 const std::vector<std::size_t>& undone, const SlurmOptions& o) {
  const fs::path slurm = fs::path(dir) / "slurm", logs = slurm / "logs";
  std::error_code ec;
  fs::create_directories(logs, ec);
  if (ec) throw Error(ErrorKind::Output, fmt::format("cannot make {}: {}", logs.string(), ec.message()));
  std::string common;
  if (!o.partition.empty()) common += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time.empty()) common += "#SBATCH --time=" + o.time + "\n";
  const std::string members =
      "#!/bin/bash\n"
      "# granular ensemble --slurm: one array task per member of " + shell_quote(dir) + " not done yet;\n"
      "# the task's index is the member's in the ensemble's order (DIR/members.json).\n"
      "#SBATCH --job-name=granular-members\n"
      "#SBATCH --array=" + array_list(undone) + (o.max_running > 0 ? fmt::format("%{}", o.max_running) : "") + "\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --cpus-per-task=1\n"
      "#SBATCH --output=" + (logs / "member_%a.log").string() + "\n" + common +
      "exec " + shell_quote(binary) + " ensemble --out " + shell_quote(dir) +
      " --member \"$SLURM_ARRAY_TASK_ID\" --quiet\n";
  const std::string merge =
      "#!/bin/bash\n"
      "# granular ensemble --slurm: the tables, the plots and report.md once the array has run.\n"
      "#SBATCH --job-name=granular-merge\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --output=" + (logs / "merge.log").string() + "\n" + common +
      "exec " + shell_quote(binary) + " ensemble --merge " + shell_quote(dir) + "\n";
  SlurmScripts s{(slurm / "members.sbatch").string(), (slurm / "merge.sbatch").string()};
  write_file_atomically(s.members, members, "choose another --out");
  write_file_atomically(s.merge, merge, "choose another --out");
  return s;
}

SlurmJobs submit_slurm(const SlurmScripts& s) {
  auto id_of = [](const Ran& r, const std::string& what) {
    const std::string out = trimmed(r.out);
    const std::string id = out.substr(0, out.find(';'));  // --parsable: "ID" or "ID;CLUSTER"
    if (r.status != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
      throw Error(ErrorKind::Output, fmt::format("sbatch did not take {} (exit {}): {}", what, r.status,
                                                 out.empty() ? std::string("it printed nothing") : out));
    return id;
  };
  SlurmJobs j;
  j.members = id_of(run_capture({"sbatch", "--parsable", s.members}), s.members);
  j.merge = id_of(run_capture({"sbatch", "--parsable", "--dependency=afterok:" + j.members, s.merge}), s.merge);
  return j;
}

}  // namespace granular::app
