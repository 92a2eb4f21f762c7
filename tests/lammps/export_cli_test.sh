#!/usr/bin/env bash
# `granular export-lammps`: what it writes, its messages and exit codes, and (when
# lmp exists) that LAMMPS runs the exported protocol to the engine's nu grid.
#
#   export_cli_test.sh GRANULAR_BINARY [LMP]
set -u

BIN=$1
LMP=${2:-}
[[ "$BIN" = /* ]] || BIN="$PWD/$BIN"
WORK=$(mktemp -d "${TMPDIR:-/tmp}/granular_export_cli.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 1
FAILED=0
fail() {
  echo "FAIL: $*" >&2
  FAILED=1
}

# ---- usage and errors ----
"$BIN" export-lammps >out.txt 2>err.txt
[[ $? -eq 1 ]] || fail "no arguments: exit code should be 1"
"$BIN" export-lammps seed out --pair nonsense >out.txt 2>err.txt
[[ $? -eq 1 ]] || fail "--pair nonsense: exit code should be 1"
grep -q "gran/hooke or granular" err.txt || fail "--pair nonsense: message should name the choices"
"$BIN" export-lammps seed out --set box.width=-1 >out.txt 2>err.txt
[[ $? -eq 2 ]] || fail "invalid scene: exit code should be 2"
grep -q "^granular: error: .*box.width" err.txt || fail "invalid scene: message should name box.width"
"$BIN" export-lammps no-such-scene out >out.txt 2>err.txt
[[ $? -eq 3 ]] || fail "missing scene: exit code should be 3"
touch afile
"$BIN" export-lammps seed afile/sub >out.txt 2>err.txt
[[ $? -eq 4 ]] || fail "unwritable DIR: exit code should be 4"
"$BIN" export-lammps seed out --dump-every 10 >out.txt 2>err.txt
[[ $? -eq 1 ]] || fail "--dump-every without --run: exit code should be 1"

# ---- what it writes ----
"$BIN" export-lammps seed out --set protocol.nu_end=0.78 >out.txt 2>err.txt || fail "export of seed failed: $(cat err.txt)"
for f in data.granular in.granular; do [[ -s out/$f ]] || fail "out/$f missing"; done
grep -q "^120 atoms" out/data.granular || fail "data.granular should hold 100 grains + 20 wall particles"
grep -q "^3 atom types" out/data.granular || fail "data.granular should declare 3 atom types"
grep -q "^Atoms # sphere" out/data.granular || fail "data.granular should be atom_style sphere"
grep -q "^dimension       2" out/in.granular || fail "in.granular should be 2D"
grep -q "^boundary        p f p" out/in.granular || fail "walls: boundary p f p"
grep -q "^pair_style      gran/hooke 1 0 1 0 0 0$" out/in.granular || fail "seed: gran/hooke k_n 0 gamma_n 0 0 0, no limit_damping"
grep -q "exclude type 2 2 exclude type 3 3 exclude type 2 3" out/in.granular || fail "wall-wall pairs excluded"
grep -q "^fix             integrate free nve" out/in.granular || fail "only free grains integrated"
grep -q "mpirun -np K lmp -in in.granular" out/in.granular || fail "the header documents the MPI run"

"$BIN" export-lammps seed hooke --set contact.non_attractive=true -q >out.txt 2>err.txt || fail "clamped export failed"
grep -q "^pair_style      gran/hooke 1 0 1 0 0 0 limit_damping$" hooke/in.granular || fail "clamped scene: gran/hooke ... limit_damping"
"$BIN" export-lammps seed granular --pair granular -q >out.txt 2>err.txt || fail "--pair granular export failed"
grep -q "^pair_coeff      \* \* hooke 1 1 damping mass_velocity tangential linear_nohistory 0 0$" granular/in.granular || fail "--pair granular: hooke + mass_velocity"
"$BIN" export-lammps seed predicted --set time.damping_velocity=predicted -q >out.txt 2>err.txt || fail "predicted export failed"
grep -q "warning: time.damping_velocity" err.txt || fail "a non-half-step damping velocity should warn"
"$BIN" export-lammps periodic box -q >out.txt 2>err.txt || fail "periodic export failed"
grep -q "^boundary        p p p" box/in.granular || fail "periodic box: boundary p p p"
grep -q "change_box" box/in.granular || fail "periodic box: compressed by change_box"

# ---- user text never becomes a command (issue 31, item 1) ----
printf 'name = "evil\\nshell touch PWNED"\n' >evil.toml
"$BIN" export-lammps evil.toml evil >out.txt 2>err.txt
[[ $? -eq 2 ]] || fail "a name holding a line break: exit code should be 2"
grep -qF 'name = "evil\nshell touch PWNED": U+000A, a line break' err.txt || fail "the refusal should name the key and the value: $(cat err.txt)"
[[ ! -e evil ]] || fail "a refused scene made its export folder"
# The parser never sees a file's path: a legal name with line breaks in it goes into
# the script's header (the command line), and must stay a comment there.
scene=$'plain\nshell touch PWNED\n.toml'
printf 'name = "plain"\n' >"$scene"
"$BIN" export-lammps "$scene" hostile --run 10 -q >out.txt 2>err.txt || fail "export of a scene with a line break in its path failed: $(cat err.txt)"
grep -q '^shell' hostile/in.granular && fail "the scene's path became a command in in.granular"
grep -qF '# Written by: granular export-lammps plain\x0ashell touch PWNED\x0a.toml hostile' hostile/in.granular ||
  fail "the command line should be in the header, escaped: $(grep 'Written by' hostile/in.granular)"
if [[ -n "$LMP" ]]; then
  (cd hostile && OMP_NUM_THREADS=1 "$LMP" -in in.granular -log log.lammps -screen none) || fail "lmp failed on the hostile export"
  [[ ! -e hostile/PWNED ]] || fail "LAMMPS ran a command from the scene's path"
fi

# ---- LAMMPS runs it ----
if [[ -n "$LMP" ]]; then
  "$BIN" run seed --set protocol.nu_end=0.78 --out engine.csv --quiet >/dev/null 2>err.txt || fail "granular run failed"
  (cd out && OMP_NUM_THREADS=1 "$LMP" -in in.granular -log log.lammps -screen none) || fail "lmp failed on the export: $(tail -5 out/log.lammps)"
  [[ -s out/relaxed.granular.csv ]] || fail "lmp wrote no relaxed.granular.csv"
  lammps_nu=$(tail -n +2 out/relaxed.granular.csv | cut -d, -f5 | tr '\n' ' ')
  engine_nu=$(tail -n +2 engine.csv | cut -d, -f5 | tr '\n' ' ')
  [[ "$lammps_nu" == "$engine_nu" ]] || fail "relaxed states: LAMMPS nu = [$lammps_nu], engine nu = [$engine_nu]"
  grep -q "granular: protocol done" out/log.lammps || fail "the protocol did not finish"
else
  echo "no lmp: the LAMMPS run is skipped" >&2
fi

exit $FAILED
