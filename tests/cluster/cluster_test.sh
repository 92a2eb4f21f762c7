#!/usr/bin/env bash
# An ensemble past one process: shards, GNU parallel, a real one-node Slurm
# (slurm_cluster.sh), and --merge; each against one local run of the same
# ensemble.
#
#   cluster_test.sh GRANULAR_BINARY SOURCE_DIR CASE
#
# The tables must equal the local run's: summary.csv byte for byte, seeds.csv
# but for its seconds column (each member's own wall time).
set -u
BIN=$1
SRC=$(cd "$2" && pwd)
CASE=$3
[[ "$BIN" = /* ]] || BIN="$PWD/$BIN"
WORK=$(mktemp -d "${TMPDIR:-/tmp}/granular_cluster_${CASE}.XXXXXX")
CLUSTER="$WORK/slurm-daemons"
cleanup() {
  [[ -f "$CLUSTER/slurm.conf" ]] && bash "$SRC/tests/cluster/slurm_cluster.sh" stop "$CLUSTER"
  rm -rf "$WORK"
}
trap cleanup EXIT
cd "$WORK" || exit 1
FAILED=0
fail() {
  echo "FAIL [$CASE]: $*" >&2
  FAILED=1
}
g() {
  "$BIN" "$@" >out.txt 2>err.txt
  RC=$?
  echo "+ granular $* -> $RC" >&2
  sed 's/^/  stderr: /' err.txt | head -n 20 >&2
  sed 's/^/  stdout: /' out.txt | head -n 20 >&2
}
expect_rc() { [[ $RC -eq $1 ]] || fail "exit code $RC, expected $1"; }
expect_err() { for t in "$@"; do grep -qF -- "$t" err.txt || fail "stderr lacks '$t'"; done; }
expect_out() { for t in "$@"; do grep -qF -- "$t" out.txt || fail "stdout lacks '$t'"; done; }
# Six members of the seed's scene: two sizes, three seeds (a few seconds each).
ENS=(ensemble seed --seeds 1-3 --sizes 60,100)
# The local run every case compares with.
local_run() {
  "$BIN" "${ENS[@]}" --jobs 2 --out local --quiet >local.txt 2>&1 || fail "the local run failed: $(tail -n 5 local.txt)"
}
same_tables() {  # DIR
  cmp -s local/summary.csv "$1/summary.csv" || fail "$1/summary.csv differs from one local run's"
  cmp -s <(cut -d, -f16 --complement local/seeds.csv) <(cut -d, -f16 --complement "$1/seeds.csv") ||
    fail "$1/seeds.csv differs from one local run's (seconds aside)"
  [[ -s "$1/report.md" ]] || fail "$1 has no report.md"
}

case "$CASE" in
  shards)
    local_run
    for k in 0 1 2; do
      g "${ENS[@]}" --shard $k/3 --jobs 1 --out sharded --quiet
      expect_rc 0
      expect_out "shard $k/3: its members are done"
      [[ ! -e sharded/summary.csv ]] || fail "a shard built the tables"
    done
    expect_out "6 of 6 members are done" "granular ensemble --merge sharded builds the tables"
    g ensemble --merge sharded --quiet
    expect_rc 0
    expect_out "the tables are in sharded/seeds.csv"
    same_tables sharded
    # One member by its index, from the folder alone: already done.
    g ensemble --out sharded --member 4
    expect_rc 0
    expect_out "member 4 (seed 2, N 100) is done already"
    ;;
  parallel)
    command -v parallel >/dev/null || { echo "SKIP: GNU parallel is not installed (bash .ci/deps installs it)"; exit 77; }
    local_run
    "$BIN" "${ENS[@]}" --shard 0/3 --jobs 1 --out par --quiet >/dev/null 2>&1  # plans the folder, runs shard 0
    parallel --will-cite --halt now,fail=1 "$BIN" ensemble --out par --member {} --quiet ::: 0 1 2 3 4 5 ||
      fail "GNU parallel's member tasks failed"
    g ensemble --merge par --quiet
    expect_rc 0
    same_tables par
    ;;
  slurm)
    if ! out=$(bash "$SRC/tests/cluster/slurm_cluster.sh" start "$CLUSTER" 2>&1); then
      echo "SKIP: $out"
      exit 77
    fi
    export "${out##*$'\n'}"  # SLURM_CONF=...
    local_run
    g "${ENS[@]}" --out slurmed --slurm --max-running 2 --time 00:30:00 --submit
    expect_rc 0
    expect_out "6 of 6 members to run as a job array" "submitted: members job"
    grep -qF -- '#SBATCH --array=0-5%2' slurmed/slurm/members.sbatch || fail "members.sbatch: $(cat slurmed/slurm/members.sbatch)"
    merge_job=$(sed -n 's/.*merge job \([0-9]*\) after it.*/\1/p' out.txt)
    [[ -n "$merge_job" ]] || fail "no merge job id printed"
    for _ in $(seq 1 600); do  # up to 10 minutes for six members and the merge
      [[ -s slurmed/report.md ]] && ! squeue -h -j "$merge_job" 2>/dev/null | grep -q . && break
      sleep 1
    done
    [[ -s slurmed/report.md ]] || fail "the merge job did not write report.md: $(cat slurmed/slurm/logs/*.log 2>/dev/null | tail -n 20)"
    same_tables slurmed
    # Resubmitting when all is done runs nothing.
    g "${ENS[@]}" --out slurmed --slurm --submit
    expect_rc 0
    expect_out "every member is done: granular ensemble --merge slurmed builds the tables"
    ;;
  bad_input)
    g "${ENS[@]}" --shard 3/3 --out x
    expect_rc 2
    expect_err "--shard 3/3: K must be below N"
    g "${ENS[@]}" --shard two --out x
    expect_rc 2
    expect_err "--shard two: a shard is K/N"
    g "${ENS[@]}" --shard 0/2 --slurm --out x
    expect_rc 1
    expect_err "--shard and --slurm are two ways to split an ensemble"
    g ensemble --merge nowhere
    expect_rc 3
    expect_err "--out nowhere: no ensemble here"
    # A planned ensemble with members missing: the message names them and the commands.
    g "${ENS[@]}" --shard 0/3 --jobs 1 --out partial --quiet
    g ensemble --merge partial
    expect_rc 3
    expect_err "--merge partial: 4 of 6 members are not done: 1 (seed 2, N 60)" "--member I" \
      "granular ensemble seed --seeds 1-3 --sizes 60,100 --out partial"
    g ensemble --out partial --member 6
    expect_rc 2
    expect_err "--member 6: the ensemble in partial has members 0 to 5"
    g ensemble seed --seeds 1-3 --out partial --member 0
    expect_rc 1
    expect_err "--member and --merge read the scene and the members from the folder"
    # A folder another ensemble owns: refused, nothing changed.
    g ensemble seed --seeds 1-3 --sizes 60,100 --set contact.gamma_n=1.5 --out partial --slurm
    expect_rc 4
    expect_err "the folder holds another ensemble"
    [[ ! -e partial/slurm ]] || fail "the other ensemble's folder was written into"
    # --submit without sbatch on PATH: exit 7 naming it; the scripts are written.
    PATH=/nonexistent g "${ENS[@]}" --out partial --slurm --submit
    expect_rc 7
    expect_err "sbatch is not on PATH"
    [[ -s partial/slurm/members.sbatch ]] || fail "the scripts were not written"
    grep -qF -- '#SBATCH --array=1-2,4-5' partial/slurm/members.sbatch || fail "the array is not the undone members: $(grep array partial/slurm/members.sbatch)"
    # User text on #SBATCH lines is refused, on command lines quoted.
    g "${ENS[@]}" --out partial --slurm --partition 'a b'
    expect_rc 1
    expect_err "--partition 'a b': a partition name is"
    g "${ENS[@]}" --out partial --slurm --time '1:00;rm'
    expect_rc 1
    expect_err "--time '1:00;rm': a time limit is"
    mkdir -p 'odd dir'
    g "${ENS[@]}" --out 'odd dir/e' --slurm
    expect_rc 1
    expect_err "which take no blanks, quotes"
    ;;
  *)
    echo "unknown case '$CASE'" >&2
    exit 2
    ;;
esac
exit $FAILED
