//! `stress … --slurm N --results DIR`: the batch as a Slurm job array of N shards and a
//! dependent merge job, printed as a bash script to submit.

use crate::escape::{shell_line, shell_word};

/// The submission script for `args` (the `stress` arguments without `--slurm`, `--results`
/// and `--json`, their paths absolute), run by `exe`, in `shards` shards writing to the
/// absolute directory `results`.
///
/// Each array task runs its shard (`--shard $SLURM_ARRAY_TASK_ID/N --json`), up to three
/// times while it fails (exit status ≥ 2; 1 means a run collided, a result). The merge job
/// runs after every task has ended (`afterany`), so a shard that failed three times is named
/// by `merge` ("shards … of N are missing") instead of the merge never running. Reports are
/// written as `….part` and renamed when whole, so a failed shard or merge leaves no report.
/// `WAIT=1 bash script` waits for the merge and returns its exit status.
///
/// Every word from the user goes through [`shell_word`], and the job scripts are quoted
/// heredocs, so nothing in a path or argument is expanded or run by the shell: the words reach
/// `hybridnav` exactly as given.
///
/// # Panics
/// When `shards` is 0.
pub fn script(exe: &str, args: &[String], shards: usize, results: &str) -> String {
    assert!(shards > 0, "a Slurm array of no shards");
    let stress = shell_line(args);
    let exe = shell_word(exe);
    let dir = shell_word(results);
    let last = shards - 1;
    format!(
        r#"#!/bin/bash
# hybridnav stress as a Slurm job array of {shards} shards and a dependent merge job.
# Submit: bash THIS_FILE      (WAIT=1 bash THIS_FILE waits for the merge)
set -euo pipefail
RESULTS={dir}
mkdir -p "$RESULTS"
rm -f "$RESULTS/merged.json"
ARRAY=$(sbatch --parsable --array=0-{last} --job-name=hybridnav-stress --output="$RESULTS/shard-%a.log" <<'TASK'
#!/bin/bash
RESULTS={dir}
for attempt in 1 2 3; do
  status=0
  {exe} stress {stress} --shard "$SLURM_ARRAY_TASK_ID/{shards}" --json > "$RESULTS/shard-$SLURM_ARRAY_TASK_ID.json.part" || status=$?
  if [ "$status" -le 1 ]; then
    mv "$RESULTS/shard-$SLURM_ARRAY_TASK_ID.json.part" "$RESULTS/shard-$SLURM_ARRAY_TASK_ID.json"
    exit 0
  fi
  echo "shard $SLURM_ARRAY_TASK_ID: attempt $attempt failed with status $status" >&2
done
exit 2
TASK
)
ARRAY=${{ARRAY%%;*}}
MERGE=$(sbatch --parsable ${{WAIT:+--wait}} --dependency=afterany:"$ARRAY" --job-name=hybridnav-merge \
  --output="$RESULTS/merge.log" <<'MERGE'
#!/bin/bash
RESULTS={dir}
{exe} merge "$RESULTS"/shard-*.json --json > "$RESULTS/merged.json.part"
mv "$RESULTS/merged.json.part" "$RESULTS/merged.json"
MERGE
)
echo "submitted array $ARRAY ({shards} shards) and merge ${{MERGE%%;*}}; merged summary: $RESULTS/merged.json"
"#
    )
}
