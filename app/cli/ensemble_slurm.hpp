// An ensemble as a Slurm job array (granular ensemble --slurm): one array task
// per member not yet done, each running `granular ensemble --out DIR --member I`
// (the scene and the member list come from DIR), and a merge job after the array
// (--dependency=afterok) that builds the tables.
//
//   DIR/slurm/members.sbatch   the array: --array=I,J,K-L%M over the undone members
//   DIR/slurm/merge.sbatch     granular ensemble --merge DIR
//   DIR/slurm/logs/            member_<I>.log, merge.log
//
// Design note: quoting. The scripts are read twice: by sbatch (the #SBATCH lines,
// which take no quoting we can rely on) and by bash (the command lines). So
// every value on an #SBATCH line is checked against a character set that needs
// none (a partition name, a time, a folder without blanks, quotes, '%' or control
// characters), and every word of a command line is single-quoted
// (shell_quote): no text of the user's can become a command in either.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace granular::app {

struct SlurmOptions {
  std::string partition;  // empty: the cluster's default
  std::string time;       // empty: the partition's default; else [D-]HH:MM:SS and the shorter forms Slurm takes
  int max_running = 0;    // 0: no limit (the array's %M)
  bool submit = false;
};

// What each option must look like, or "" when it does: the messages name the
// option, the value and the fix.
std::string slurm_options_problem(const SlurmOptions& o);
// Why DIR cannot be named on an #SBATCH line, or "".
std::string slurm_folder_problem(const std::string& dir);

// "3,5,7-9": the indices (ascending) as Slurm's --array list.
std::string array_list(const std::vector<std::size_t>& indices);

struct SlurmScripts {
  std::string members, merge;  // their paths
};
// Writes the two scripts (and makes DIR/slurm/logs). `binary` and `dir` are
// absolute. Throws Error(Output).
SlurmScripts write_slurm_scripts(const std::string& binary, const std::string& dir,
                                 const std::vector<std::size_t>& undone, const SlurmOptions& o);

struct SlurmJobs {
  std::string members, merge;  // job ids
};
// Submits both (the merge after the array) with sbatch from PATH. Throws
// Error(Output) when sbatch refuses, naming its message; sbatch missing is the
// caller's to check first (exit 7).
SlurmJobs submit_slurm(const SlurmScripts& s);

}  // namespace granular::app
