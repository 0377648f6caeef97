// `fathom sweep slurm DIR`: an sbatch job-array script that runs the plan's
// unfinished runs on a Slurm cluster, chunk by chunk, each array task as
// `fathom sweep run DIR --only <its ids>` (so the runs land in the plan folder's
// usual layout and `collect` does not care where they ran). DIR must be on a
// file system the compute nodes share, and the fathom executable at the same
// path there.
//
// The script, DIR/slurm/sweep.sbatch:
//   #SBATCH --job-name=fathom-<sweep name>
//   #SBATCH --array=0-<tasks-1>[%<max_parallel>]
//   #SBATCH --ntasks=1 --cpus-per-task=<cpus>
//   #SBATCH --output=DIR/slurm/%A_%a.out
//   #SBATCH --partition=<p> --time=<t>      (when given)
//   chunks=( "0000-0003" "0004-0007" ... ); exec fathom sweep run DIR --only ${chunks[$SLURM_ARRAY_TASK_ID]} --jobs <cpus>
#ifndef FATHOM_SWEEP_SLURM_H_
#define FATHOM_SWEEP_SLURM_H_

#include <string>
#include <vector>

#include "sweep/plan.h"

namespace fathom::sweep {

struct SlurmOptions {
  std::string partition, time;  // "" = the cluster's defaults
  int max_parallel = 0;         // 0 = no limit
  int chunk = 1;                // runs per array task
  int cpus_per_task = 1;        // and `--jobs` of each task's sweep run
  std::string fathom_exe;
};

struct SlurmScript {
  std::string path;  // the script
  int tasks = 0;     // array tasks
  int runs = 0;      // runs in them (the unfinished ones)
};

// Writes DIR/slurm/sweep.sbatch for the runs not finished yet. tasks = 0 (and
// no script) when every run is finished.
SlurmScript WriteSlurmScript(const std::string& dir, const Plan& plan, const SlurmOptions& options);
// `sbatch --parsable SCRIPT`; returns the job id. Throws InputError when sbatch
// is missing or refuses the job (its message included).
std::string SubmitSlurmScript(const std::string& script);
// "0000,0001,0002,0005" as "0000-0002,0005".
std::string CompressIds(const std::vector<std::string>& ids);

}  // namespace fathom::sweep

#endif  // FATHOM_SWEEP_SLURM_H_
