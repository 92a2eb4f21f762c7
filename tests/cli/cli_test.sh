#!/usr/bin/env bash
# Command-line tests of `granular run`: the real binary, its exit codes and the
# words its messages must contain (README, Exit codes).
#
#   cli_test.sh GRANULAR_BINARY SOURCE_DIR CASE
#
# Each case runs in a fresh temporary folder and takes a second or less: sweeps are
# cut short with --set protocol.nu_end=0.77 or similar (the seed preset relaxes
# about 60k steps to nu = 0.78, a fraction of a second).
set -u

BIN=$1
SRC=$2
CASE=$3
[[ "$BIN" = /* ]] || BIN="$PWD/$BIN"
WORK=$(mktemp -d "${TMPDIR:-/tmp}/granular_cli_${CASE}.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
cd "$WORK" || exit 1

SHORT=(--set protocol.nu_end=0.77)
FAILED=0
RC=0

fail() {
  echo "FAIL [$CASE]: $*" >&2
  FAILED=1
}

# g ARGS...: runs the binary; stdout in out.txt, stderr in err.txt, exit code in RC.
g() {
  "$BIN" "$@" >out.txt 2>err.txt
  RC=$?
  echo "+ granular $* -> $RC" >&2
  sed 's/^/  stderr: /' err.txt | head -n 40 >&2
}

expect_rc() {
  [[ $RC -eq $1 ]] || fail "exit code $RC, expected $1"
}

# expect_err TEXT...: every TEXT (fixed string) appears on stderr.
expect_err() {
  for t in "$@"; do grep -qF -- "$t" err.txt || fail "stderr lacks '$t'"; done
}
expect_err_re() {
  grep -qE -- "$1" err.txt || fail "stderr does not match /$1/"
}
expect_out() {
  for t in "$@"; do grep -qF -- "$t" out.txt || fail "stdout lacks '$t'"; done
}
expect_error_prefix() {
  grep -q '^granular: error: ' err.txt || fail "no line starts with 'granular: error: '"
}
rows_of() {  # data rows of a results CSV
  echo $(($(wc -l <"$1") - 1))
}
# numbers_in CSV COLUMN...: every row has a finite number in each COLUMN.
numbers_in() {
  /usr/bin/python3 - "$@" <<'PY' || fail "$1: not every row has numbers in: ${*:2}"
import csv, math, sys
path, cols = sys.argv[1], sys.argv[2:]
rows = list(csv.DictReader(open(path)))
bad = [(i, c, r.get(c)) for i, r in enumerate(rows) for c in cols
       if c not in r or not r[c] or not math.isfinite(float(r[c]))]
if not rows or bad:
    print("%s: %s" % (path, bad[:5] or "no rows"), file=sys.stderr)
    sys.exit(1)
PY
}

case "$CASE" in

  # ---- usage ----
  help)
    g run --help
    expect_rc 0
    expect_out "Usage: granular run SCENE [--set KEY=VALUE]..." "--resume CHECKPOINT" "Exit codes:" \
      "130  interrupted by Ctrl-C" "5    the run diverged"
    grep -q -- "--stop-after-steps" out.txt && fail "the testing aid --stop-after-steps shows in --help"
    g --help
    expect_rc 0
    expect_out "run" "render"
    ;;
  usage_unknown_option)
    g run seed --bogus
    expect_rc 1
    expect_error_prefix
    expect_err "--bogus"
    ;;
  usage_missing_scene)
    g run
    expect_rc 1
    expect_error_prefix
    expect_err "SCENE" "--resume" "seed"
    ;;
  usage_resume_with_set)
    g run --resume x.ckpt --set box.width=12
    expect_rc 1
    expect_err "--resume" "--set"
    ;;
  usage_bad_seed)
    g run seed --seed -1
    expect_rc 1
    expect_err "--seed" "'-1' is not a seed"
    ;;
  usage_same_output_twice)
    g run seed --out a.csv --checkpoint a.csv
    expect_rc 1
    expect_err "a.csv" "different files"
    ;;

  # ---- invalid scenes: exit 2, naming the key, the value and the fix ----
  unknown_key)
    g run seed --set box.widht=12
    expect_rc 2
    expect_error_prefix
    expect_err "box.widht" "did you mean box.width?"
    ;;
  wrong_type)
    g run seed --set box.width=true
    expect_rc 2
    expect_err "box.width" "expected a number" "true"
    ;;
  out_of_range)
    g run seed --set grains.radii.sd=-0.1
    expect_rc 2
    expect_err "grains.radii.sd = -0.1" ">= 0"
    ;;
  box_too_narrow)
    g run seed --set box.width=2
    expect_rc 2
    expect_err "box.width = 2" "largest interaction range"
    ;;
  grains_cannot_be_placed)
    # Equal disks cannot be put down at random above ~0.55 in 2D.
    g run seed --set grains.radii.sd=0 --set grains.placement_packing=0.6
    expect_rc 2
    expect_err "grains.count" "could not place grain" "grains.placement_packing"
    ;;
  dt_unstable)
    g run seed --set time.dt=2
    expect_rc 2
    expect_err "time.dt = 2" "cannot be stable" "use time.dt <="
    ;;
  overdamping_warning)
    g run seed "${SHORT[@]}" --set contact.gamma_n=5 --out r.csv
    expect_rc 0
    expect_err "granular: warning: " "contact.gamma_n = 5" "overdamps"
    [[ $(rows_of r.csv) -eq 3 ]] || fail "expected 3 rows in r.csv, got $(rows_of r.csv)"
    ;;

  control_characters_refused)
    # A line break in a text key was copied into the exported LAMMPS script as a
    # command (issue 31, item 1): refused in the file and in --set, shown escaped.
    printf 'name = "evil\\nshell touch PWNED\\nprint hi"\n' >evil.toml
    g run evil.toml --out r.csv
    expect_rc 2
    expect_error_prefix
    expect_err 'evil.toml:1: name = "evil\nshell touch PWNED\nprint hi": U+000A, a line break at byte 5' "remove it"
    [[ ! -e r.csv ]] || fail "a refused scene left a results CSV"
    g export-lammps evil.toml out
    expect_rc 2
    [[ ! -e out ]] || fail "a refused scene made the export folder"
    g run seed --set "name=$(printf 'a\nclear\nb')" --out r.csv
    expect_rc 2
    expect_err '--set name=a\x0aclear\x0ab: U+000A, a line break at byte 7'
    [[ $(wc -l <err.txt) -eq 1 ]] || fail "the override's line breaks reached the terminal"
    g jam seed --set "output.dump=$(printf 'd\tcsv')"
    expect_rc 2
    expect_err "U+0009, a tab"
    ;;

  # ---- during the run ----
  runaway_divergence)
    # Passes validation, but the wall jumps by 0.1 in nu with a coarse dt.
    g run seed --set protocol.step=0.1 --set protocol.nu_end=0.95 --set time.dt_fraction=0.12 --out r.csv
    expect_rc 5
    expect_error_prefix
    expect_err_re "step [0-9]+ \(t = [0-9.e+]+\): grain [0-9]+ "
    expect_err "time.dt" "rows recorded before are in r.csv"
    [[ $(rows_of r.csv) -ge 1 ]] || fail "the rows before the divergence were lost"
    ;;
  relaxation_not_converged)
    g run seed --set protocol.relaxation_threshold=1e-14 --set protocol.max_relax_steps=3000
    expect_rc 6
    expect_err "protocol.max_relax_steps = 3000" "relaxation_threshold"
    ;;

  # ---- inputs: exit 3 ----
  missing_scene)
    g run no_such_scene.toml
    expect_rc 3
    expect_err "no_such_scene.toml" "preset"
    ;;
  truncated_initial_configuration)
    printf 'x,y,radius,kind\n0.5,0.0,0.5,bottom\n2.0,1.5,0.4,free\n4.0,1' >cut.csv
    printf '[grains]\ninitial_configuration = "cut.csv"\n' >cut.toml
    g run cut.toml
    expect_rc 3
    expect_error_prefix
    expect_err "cut.csv:4" "truncated"
    ;;
  corrupt_checkpoint)
    g run seed "${SHORT[@]}" --out r.csv --stop-after-steps 20000 --quiet
    expect_rc 130
    [[ -f r.csv.ckpt ]] || fail "no checkpoint r.csv.ckpt"
    # One flipped byte in the middle: the checksum catches it.
    cp r.csv.ckpt flipped.ckpt
    size=$(stat -c %s flipped.ckpt)
    printf '\xff' | dd of=flipped.ckpt bs=1 seek=$((size / 2)) conv=notrunc status=none
    g run --resume flipped.ckpt
    expect_rc 3
    expect_err "flipped.ckpt" "checksum"
    # Cut short: the length in the header catches it.
    head -c $((size - 100)) r.csv.ckpt >cut.ckpt
    g run --resume cut.ckpt
    expect_rc 3
    expect_err "cut.ckpt" "truncated"
    # Not a checkpoint at all.
    echo "name = \"this is a scene, not a checkpoint\"" >text.ckpt
    g run --resume text.ckpt
    expect_rc 3
    expect_err "text.ckpt" "GRANCKPT"
    g run --resume missing.ckpt
    expect_rc 3
    expect_err "missing.ckpt"
    ;;

  inputs_that_never_end)
    # A device or a FIFO as an input (issue 31, items 7 and 10): /dev/zero grew
    # memory until bad_alloc, a FIFO blocked for ever, /proc/self/mem (EIO on
    # every read) ran the seed as an empty scene. Each is refused at once, exit 3.
    mkfifo pipe
    for input in /dev/zero pipe /proc/self/mem; do
      for args in "run $input --out o.csv" "jam $input --out o.csv" "bench $input --steps 10" "export-lammps $input ex" \
        "ensemble $input --seeds 1-2 --out ens" "run seed --set grains.initial_configuration=$input --out o.csv" \
        "run --resume $input"; do
        # shellcheck disable=SC2086
        timeout 120 "$BIN" $args >out.txt 2>err.txt
        RC=$?
        echo "+ granular $args -> $RC" >&2
        [[ $RC -ne 124 ]] || fail "granular $args did not end"
        expect_rc 3
        expect_err "'$input': "
        if [[ $input == /proc/self/mem ]]; then expect_err "read error"; else expect_err "not a regular file"; fi
      done
    done
    [[ -p pipe ]] || fail "the FIFO was replaced"
    ;;

  # ---- outputs: exit 4, checked before the run ----
  unwritable_out)
    g run seed --out /nonexistent/folder/r.csv
    expect_rc 4
    expect_error_prefix
    expect_err "/nonexistent/folder/r.csv" "does not exist" "--out"
    g run seed --out r.csv --dump /nonexistent/d.csv
    expect_rc 4
    expect_err "/nonexistent/d.csv" "--dump"
    [[ -e r.csv ]] && fail "the run started although --dump was not writable"
    g run seed --out r.csv --checkpoint /nonexistent/c.ckpt
    expect_rc 4
    expect_err "/nonexistent/c.ckpt" "--checkpoint"
    mkdir folder
    g run seed --out folder
    expect_rc 4
    expect_err "folder" "is a folder"
    ;;

  hostile_outputs)
    # Outputs that are not regular files (issue 31, item 2): refused with exit 4,
    # naming them, before anything is written; the device or FIFO stays as it was
    # (a rename over one made it a regular file; as root, over /dev/null itself).
    mkfifo fifo
    devices=(fifo)
    if [[ $(id -u) -eq 0 ]] && mknod null c 1 3; then
      devices+=(null)
    else
      echo "not root: no character device (mknod), only the FIFO" >&2
    fi
    for dev in "${devices[@]}"; do
      g run seed "${SHORT[@]}" --out r.csv --dump $dev
      expect_rc 4
      expect_err "cannot write the final configuration '$dev': '$dev' is a" "not a regular file" "--dump CSV"
      [[ ! -e r.csv ]] || fail "a run refused for its --dump left a results CSV"
      g run seed "${SHORT[@]}" --out r.csv --checkpoint $dev
      expect_rc 4
      expect_err "cannot write the checkpoint '$dev'" "not a regular file"
      g jam seed --out $dev
      expect_rc 4
      expect_err "cannot write the state at nu_J to '$dev': '$dev' is a"
      g bench seed --steps 10 --repeat 1 --csv $dev
      expect_rc 4
      expect_err "cannot write the bench CSV '$dev'"
      mkdir -p exp_$dev pics_$dev
      cp -a $dev exp_$dev/data.granular
      g export-lammps seed exp_$dev
      expect_rc 4
      expect_err "cannot write 'exp_$dev/data.granular': 'exp_$dev/data.granular' is a"
      cp -a $dev pics_$dev/relaxed_0001_nu_0.760.png
      g render seed "${SHORT[@]}" --size 64x48 --out pics_$dev
      expect_rc 4
      expect_err "pics_$dev/relaxed_0001_nu_0.760.png' is a"
      for f in $dev exp_$dev/data.granular pics_$dev/relaxed_0001_nu_0.760.png; do
        if [[ $dev == fifo ]]; then [[ -p $f ]] || fail "$f is no longer a FIFO"; else [[ -c $f ]] || fail "$f is no longer a character device"; fi
      done
    done
    ! compgen -G '*.tmp' >/dev/null && ! compgen -G '*/*.tmp' >/dev/null || fail "temporaries left: $(ls ./*.tmp ./*/*.tmp 2>/dev/null)"

    # Ctrl-C during render: every picture under its name is whole (it ends with
    # PNG's IEND chunk); a killed write leaves at most a NAME.XXXXXX.tmp.
    for at in 0.6 1.0 1.4; do
      timeout -s INT $at "$BIN" render teaching --size 1920x1080 --out sig_$at >/dev/null 2>&1
      for f in sig_$at/*.png; do
        [[ -e $f ]] || continue
        [[ $(tail -c 8 "$f" | od -An -tx1 | tr -d ' \n') == 49454e44ae426082 ]] || fail "$f was cut short by Ctrl-C at $at s"
      done
    done

    # A full disk (issue 31, item 4): a 160 KiB tmpfs. An earlier export is kept
    # whole, and a picture that does not fit is absent, not cut short.
    mkdir small
    if [[ $(id -u) -ne 0 ]] || ! mount -t tmpfs -o size=160k tmpfs small 2>/dev/null; then
      echo "SKIPPED the full-disk part: it mounts a small tmpfs, which needs root (and CAP_SYS_ADMIN)" >&2
    else
      trap 'umount "$WORK/small"; rm -rf "$WORK"' EXIT
      g export-lammps seed small/exp -q
      expect_rc 0
      cp small/exp/data.granular seed_data.granular
      g export-lammps teaching small/exp -q
      expect_rc 4
      expect_err "cannot write 'small/exp/data.granular': No space left on device"
      cmp -s seed_data.granular small/exp/data.granular || fail "the earlier export's data.granular was changed"
      rm -rf small/exp
      g render seed "${SHORT[@]}" --size 800x600 --out small/pics
      expect_rc 4
      expect_err "cannot write 'small/pics/relaxed_0001_nu_0.760.png': No space left on device"
      [[ $(ls small/pics) == relaxed_0000_nu_0.750.png ]] || fail "the full disk left: $(ls small/pics)"
      head -c 8 small/pics/relaxed_0000_nu_0.750.png | od -An -tx1 | tr -d ' ' | grep -q 89504e470d0a1a0a || fail "the first picture is not a PNG"
      rm -rf small/pics
      g run seed "${SHORT[@]}" --out small/r.csv --dump small/d.csv --set grains.count=3000 --set box.width=60 --set protocol.nu_end=0.75
      expect_rc 4
      expect_err "cannot write configuration file 'small/d.csv': No space left on device"
      [[ ! -e small/d.csv ]] || fail "a dump cut short was left"
      ! compgen -G 'small/*.tmp' >/dev/null || fail "temporaries left on the full disk: $(ls small)"
    fi
    ;;

  outputs_over_inputs)
    # An output that is an input, or another output, is refused before anything is
    # written, naming both (issue 31, item 3); each of these exited 0 and
    # destroyed the file.
    printf 'name = "mine"\n[protocol]\nnu_end = 0.77\n' >s.toml
    "$BIN" run seed "${SHORT[@]}" --out first.csv --dump init.csv --quiet >/dev/null 2>&1
    printf 'name = "from_csv"\n[grains]\ninitial_configuration = "init.csv"\n[protocol]\nnu_end = 0.77\n' >c.toml
    ln -s s.toml link.csv
    sums=$(md5sum s.toml c.toml init.csv)
    while IFS='|' read -r args text; do
      # shellcheck disable=SC2086
      g $args
      expect_rc 1
      expect_error_prefix
      expect_err "$text" "are the same file" "must be different files"
    done <<CASES
run s.toml --out o.csv --dump o.csv|--out (the results CSV) 'o.csv' and --dump (the final configuration) 'o.csv'
run s.toml --out o.csv --dump ./o.csv|'./o.csv'
run s.toml --out o.csv --dump $WORK/o.csv|'$WORK/o.csv'
run s.toml --out s.toml|the scene file 's.toml' and --out (the results CSV) 's.toml'
run s.toml --out link.csv|would destroy the scene file
run s.toml --out o.csv --dump s.toml|writing --dump (the final configuration) would destroy the scene file
run c.toml --out init.csv|the initial configuration (grains.initial_configuration) 'init.csv' and --out
run c.toml --out o.csv --dump ./init.csv|would destroy the initial configuration
run s.toml --out o.csv --checkpoint s.toml|--checkpoint (the checkpoint) 's.toml'
run s.toml --out o.csv --checkpoint o.csv|one would overwrite the other
jam s.toml --out s.toml|--out (the state at nu_J) 's.toml'
jam c.toml --out init.csv|would destroy the initial configuration
bench s.toml --steps 10 --csv s.toml|--csv (the bench CSV) 's.toml'
moduli s.toml --out s.toml|--out (the moduli CSV) 's.toml'
CASES
    mkdir exp && cp s.toml exp/in.granular
    g export-lammps exp/in.granular exp
    expect_rc 1
    expect_err "DIR's in.granular 'exp/in.granular'" "would destroy the scene file"
    cmp -s s.toml exp/in.granular || fail "the export overwrote its scene"
    [[ $(md5sum s.toml c.toml init.csv) == "$sums" ]] || fail "an input was changed"
    compgen -G 'o.csv*' >/dev/null && fail "a refused run left $(ls o.csv*)"
    # Resuming: the CSV may not go over the checkpoint it resumes from; the
    # checkpoint itself is written again, as before.
    g run s.toml --out r.csv --stop-after-steps 2000 --quiet
    expect_rc 130
    g run --resume r.csv.ckpt --out r.csv.ckpt
    expect_rc 1
    expect_err "would destroy the checkpoint resumed from"
    g run --resume r.csv.ckpt --stop-after-steps 100 --quiet
    expect_rc 130
    g run --resume r.csv.ckpt --quiet
    expect_rc 0
    ;;

  # ---- interrupt and resume ----
  stop_and_resume_identical)
    g run seed --set protocol.nu_end=0.8 --out full.csv --quiet
    expect_rc 0
    cp out.txt full_nu_c.txt
    # Twice interrupted: once in the unrecorded approach, once between rows.
    g run seed --set protocol.nu_end=0.8 --out part.csv --stop-after-steps 2000
    expect_rc 130
    expect_err "checkpoint written to part.csv.ckpt" "granular run --resume part.csv.ckpt"
    resume_cmd=$(sed -n 's/^granular: to continue: granular //p' err.txt)
    [[ "$resume_cmd" == "run --resume part.csv.ckpt" ]] || fail "unexpected resume command '$resume_cmd'"
    g run --resume part.csv.ckpt --stop-after-steps 40000
    expect_rc 130
    expect_err "resuming" "granular run --resume part.csv.ckpt"
    # shellcheck disable=SC2086
    g $resume_cmd
    expect_rc 0
    cmp full.csv part.csv || fail "resumed CSV differs from the uninterrupted run's"
    cmp full_nu_c.txt out.txt || fail "nu_c differs after resume"
    [[ $(rows_of part.csv) -eq 6 ]] || fail "expected 6 rows, got $(rows_of part.csv)"
    ;;
  scene_outputs_stay_here)
    # A scene shared by someone else wrote wherever its output keys said (issue
    # 31, item 6b): a scene's own output paths stay below the folder it is run in;
    # the command line may name any.
    echo "keep" >victim.txt
    mkdir -p here && cd here || exit 1
    printf '[output]\ncsv = "../victim.txt"\n[protocol]\nnu_end = 0.77\n' >up.toml
    g run up.toml
    expect_rc 2
    expect_err "output.csv = '../victim.txt': a path out of this folder" "(--out CSV)"
    printf '[output]\ndump = "%s/victim.txt"\n[protocol]\nnu_end = 0.77\n' "$WORK" >abs.toml
    g run abs.toml --out r.csv
    expect_rc 2
    expect_err "output.dump = '$WORK/victim.txt': an absolute path"
    [[ $(cat ../victim.txt) == keep ]] || fail "a scene's output overwrote a file outside its folder"
    g run up.toml --out ../mine.csv --quiet
    expect_rc 0
    [[ -s ../mine.csv ]] || fail "an output named on the command line was not written"
    printf 'name = "../x"\n' >slash.toml
    g jam slash.toml
    expect_rc 2
    expect_err "name = '../x' holds a '/'" "--out CSV"
    cd .. || exit 1
    ;;

  resume_from_another_folder)
    # The checkpoint keeps the CSV's path as given; resumed from another folder the
    # rows went to a new CSV there and the interrupted one stayed partial (issue
    # 31, item 6). They go on where they were, and the run says where.
    g run seed --set protocol.nu_end=0.8 --out full.csv --dump full_dump.csv --quiet
    mkdir -p a/out b
    cd a || exit 1
    g run seed --set protocol.nu_end=0.8 --out out/rel.csv --dump dump.csv --stop-after-steps 2000 --quiet
    expect_rc 130
    cd ../b || exit 1
    g run --resume ../a/out/rel.csv.ckpt
    expect_rc 0
    expect_err "granular: resuming in another folder: the rows go on in $WORK/a/out/rel.csv"
    cd .. || exit 1
    [[ -z $(ls b | grep -v -e out.txt -e err.txt) ]] || fail "the resumed run wrote into the folder it was resumed in: $(ls b)"
    cmp full.csv a/out/rel.csv || fail "the interrupted CSV was not completed as an uninterrupted run's"
    cmp full_dump.csv a/dump.csv || fail "the dump did not go to the interrupted run's folder"
    ;;

  sigint_writes_checkpoint)
    # A real Ctrl-C once the run is stepping (its first progress line; a fixed
    # delay could land in the setup on a busy machine, which is exit 8): the
    # teaching scene (2000 grains) runs for several seconds.
    "$BIN" run teaching --out t.csv >out.txt 2>err.txt &
    pid=$!
    for _ in $(seq 1200); do grep -q "steps/s" err.txt && break; sleep 0.05; done
    kill -INT $pid
    wait $pid
    RC=$?
    sed 's/^/  stderr: /' err.txt >&2
    expect_rc 130
    expect_err "interrupted (Ctrl-C)" "checkpoint written to t.csv.ckpt" "granular run --resume t.csv.ckpt"
    [[ -f t.csv.ckpt ]] && ! compgen -G 't.csv.ckpt.*' >/dev/null || fail "no checkpoint, or a temporary left behind"
    g run --resume t.csv.ckpt --stop-after-steps 100 --quiet
    expect_rc 130
    ;;

  non_utf8_names_resume)
    # A legal file name that is not UTF-8 (Latin-1 "r\xe9sultats.csv"): its checkpoint resumes.
    out=$(printf 'r\xe9sultats.csv')
    g run seed "${SHORT[@]}" --set "name=$(printf 'sc\xe8ne')" --out "$out" --stop-after-steps 3000 --quiet
    expect_rc 130
    g run --resume "$out.ckpt" --quiet
    expect_rc 0
    g run seed "${SHORT[@]}" --set "name=$(printf 'sc\xe8ne')" --out ref.csv --quiet
    cmp -s ref.csv "$out" || fail "the resumed run's CSV differs from an uninterrupted one"
    ;;

  two_runs_one_csv)
    # The second run given the same CSV is refused at once, naming the first; the
    # first's file is untouched.
    "$BIN" run teaching --out same.csv --quiet >first.txt 2>&1 &
    pid=$!
    for _ in $(seq 100); do [[ -e same.csv ]] && break; sleep 0.05; done
    g run seed "${SHORT[@]}" --out same.csv
    expect_rc 4
    expect_err "is being written by another granular run (pid $pid)" "choose another path with --out CSV"
    kill -INT $pid
    wait $pid
    [[ $(head -c 5 same.csv) == "index" ]] || fail "the first run's CSV was overwritten"
    ;;

  disk_full)
    # A file-size limit stands in for a full disk (the write fails with EFBIG part
    # way through a row): the CSV keeps whole rows only, an earlier dump is left
    # whole and no stub of the new one stays.
    (trap '' XFSZ; ulimit -f 4; "$BIN" run seed --out r.csv --quiet >out.txt 2>err.txt)
    RC=$?
    expect_rc 4
    expect_err "writing the results CSV 'r.csv' failed" "whole rows written before"
    [[ $(tail -c 1 r.csv | od -An -c | tr -d ' ') == '\n' ]] || fail "the CSV ends inside a row"
    [[ $(awk -F, '{print NF}' r.csv | sort -u | wc -l) -eq 1 ]] || fail "rows of different lengths in the CSV"
    echo "an earlier dump" >d.csv
    (trap '' XFSZ; ulimit -f 12; "$BIN" run seed --out r2.csv --dump d.csv --quiet >out.txt 2>err.txt)
    RC=$?
    expect_rc 4
    expect_err "cannot write configuration file 'd.csv'" "an earlier file there is left as it was"
    [[ $(cat d.csv) == "an earlier dump" ]] || fail "the earlier dump was changed"
    ! compgen -G 'd.csv.*' >/dev/null || fail "a stub of the dump was left behind: $(ls d.csv.*)"
    ;;

  messages_name_the_cause)
    # Each message names the real cause (issue 11, item 8), not a symptom.
    while IFS='|' read -r setting text; do
      g run seed --set "$setting" --out m.csv
      expect_rc 2
      expect_err "$text"
    done <<'CASES'
contact.gamma_n=1e300|contact.gamma_n = 1e+300 leaves no usable time step: with it the stability bound is
contact.k_n=1e300|contact.k_n = 1e+300: must be in [1e-06, 1e+06]
grains.count=3|grains.count = 3 in box.width = 10: at protocol.nu_end = 0.9 the packing would be about
box.width=1e300|less than one largest grain (2 * grains.radii.max = 1.4804): narrow box.width to at most
CASES
    g nosuch
    expect_rc 1
    expect_err "unknown subcommand 'nosuch': the subcommands are run, render, gui, export-lammps, jam"
    printf '\xef\xbb\xbfx,y,radius\n1,1,0.5\n' >bom.csv
    g run seed --set grains.initial_configuration=bom.csv --out m.csv
    grep -q "unknown column" err.txt && fail "the byte-order mark was read as part of a column name"
    head -c 64 "$BIN" >binary.csv
    g run seed --set grains.initial_configuration=binary.csv --out m.csv
    expect_rc 3
    expect_err "binary.csv:1: a NUL byte: this is not a text file"
    LC_ALL=C grep -q $'\x7fELF' err.txt && fail "raw bytes of the binary were echoed"
    "$BIN" run seed "${SHORT[@]}" --out d.csv --dump packing.csv --quiet >/dev/null 2>&1
    awk -F, -v OFS=, 'NR == 2 { $4 = "1e200" } { print }' packing.csv >fast.csv
    g run seed --set grains.initial_configuration=fast.csv --out m.csv
    expect_err "free grain 0 (counting the file's free rows from 0) starts with speed 1e+200" "Give speeds below"
    grep -q "time.dt" err.txt && fail "the message blames the time step"
    printf 'x,y,radius\n5,5,1e-300\n3,5,0.5\n' >tiny.csv
    g run seed --set grains.initial_configuration=tiny.csv --out m.csv
    expect_rc 3
    expect_err "tiny.csv:2: column 3 (radius): radius '1e-300' is below 1e-06"
    mkdir folder
    g run --resume folder
    expect_rc 3
    expect_err "cannot read checkpoint 'folder': it is a folder"
    for bad in nan -1; do
      g render seed --at-nu $bad --out pics
      expect_rc 2
      expect_err "--at-nu $bad: must be a packing fraction in (0, 1)"
    done
    g render seed --every 0 --out pics
    expect_rc 1
    expect_err "--every: '0' must be a whole number of steps >= 1"
    # One error, one exit code, in every subcommand.
    for sub in run render jam; do
      g $sub nosuch --out o
      expect_rc 3
    done
    ;;

  sigint_during_setup)
    # Placing 2 million grains takes seconds with nothing to save yet: Ctrl-C ends
    # the run at once (exit 8, no checkpoint), not after the placement.
    "$BIN" run teaching --set grains.count=2000000 --set box.width=2000 --out big.csv >out.txt 2>err.txt &
    pid=$!
    for _ in $(seq 100); do grep -q "placing 2000000 grains" err.txt && break; sleep 0.05; done
    sleep 0.3
    start=$(date +%s%N)
    kill -INT $pid
    wait $pid
    RC=$?
    ms=$((($(date +%s%N) - start) / 1000000))
    sed 's/^/  stderr: /' err.txt >&2
    expect_rc 8
    expect_err "interrupted while setting up the scene" "no checkpoint"
    ((ms < 1000)) || fail "the run took $ms ms to answer Ctrl-C during setup"
    [[ ! -e big.csv.ckpt ]] || fail "a checkpoint was written although no step had run"
    [[ ! -e big.csv ]] || fail "an empty results CSV was left behind"
    ;;

  deep_toml_key)
    # The TOML reader would overflow its stack on 40,000 key parts (exit 139 before).
    python3 -c "print('# fine\n' + 'a.' * 40000 + 'a = 1')" >deep.toml
    g run deep.toml --out d.csv
    expect_rc 2
    expect_error_prefix
    expect_err "deep.toml:2: a key of more than 16 parts"
    ;;

  values_that_name_their_key)
    # Tiny values that ran into a divergence (exit 5) or a relaxation that never
    # ended (exit 6) advising max_relax_steps, or a count that overflowed in
    # silence: refused, naming the key (issue 31, items 9 and 10).
    while IFS='|' read -r setting text; do
      g run seed --set "$setting" --out m.csv
      expect_rc 2
      expect_err "$text"
      [[ ! -e m.csv ]] || fail "a refused scene left a results CSV"
    done <<'CASES'
box.wall_spacing=1e-5|box.wall_spacing = 1e-05: must be >= box.wall_radius / 10 = 0.05
box.wall_spacing=1e-300|box.wall_spacing = 1e-300: must be >= box.wall_radius / 10
time.dt=1e-300|time.dt = 1e-300: one collision of the heaviest pair
time.dt_fraction=1e-300|time.dt_fraction = 1e-300: one collision of the heaviest pair
box.wall_mass=1e-300|box.wall_mass = 1e-300 sets the smallest pair's collision time
protocol.force_floor=1e-300|protocol.force_floor = 1e-300: must be at least 1e-14
CASES
    g export-lammps seed ex --set box.wall_spacing=1e-300
    expect_rc 2
    g export-lammps seed ex --run 99999999999999999999
    expect_rc 1
    expect_err "--run: '99999999999999999999' must be a whole number of MD steps in [0, 9223372036854775807]"
    [[ ! -e ex ]] || fail "a refused export made its folder"
    mkdir folder
    g jam seed --out folder
    expect_rc 4
    expect_err "'folder' is a folder"
    ;;

  sweeps_that_could_not_end)
    # Radii that no draw can fill, and millions of states: refused, not run for ever.
    g run seed --set grains.radii.min=0.5 --set grains.radii.max=0.5 --out r.csv
    expect_rc 2
    expect_err "grains.radii.sd = 0.1" "set grains.radii.sd = 0 for equal radii"
    g run seed --set protocol.step=1e-9 --out s.csv
    expect_rc 2
    expect_err "protocol.step = 1e-09" "use protocol.step >="
    g run seed --set box.bulk_margin=100 --out b.csv
    expect_rc 2
    expect_err "box.bulk_margin = 100" "use box.bulk_margin <"
    # A periodic box has no walls: a margin for them ran and was ignored (issue 31, item 9).
    g run periodic --set box.bulk_margin=3 --out b.csv
    expect_rc 2
    expect_err "box.bulk_margin = 3: a periodic box" "has no walls"
    # Grains that cannot fit in memory: refused before they are drawn, by key
    # (issue 31, item 7). An address-space limit stands for a smaller machine;
    # a sanitizer build cannot start under one, and is left out of this check.
    if (ulimit -v 2000000; "$BIN" --version >/dev/null 2>&1); then
        (ulimit -v 2000000; exec "$BIN" run seed --set grains.count=10000000 --out m.csv) >out.txt 2>err.txt
        RC=$?
        expect_rc 2
        expect_err "grains.count = 10000000: needs about" "lower grains.count to at most"
    fi
    # Beyond 64 bits the message still names the key (issue 31, item 10).
    g run seed --set grains.count=99999999999999999999 --out c.csv
    expect_rc 2
    expect_err "grains.count = 99999999999999999999: out of range" "[1, 10000000]"
    g run seed --set time.dt=5 --out dt.csv
    expect_rc 2
    # Tolerances below a double's resolution at nu ran for ever (issue 31, item 8);
    # --from nan was taken as no --from.
    g jam seed --tolerance 1e-17 --out j.csv
    expect_rc 2
    expect_err "--tolerance 1e-17: below what a double resolves at nu = 0.9" "give at least 8.88e-16"
    g ensemble seed --seeds 1-2 --tolerance 1e-17 --out ens
    expect_rc 2
    expect_err "--tolerance 1e-17: below what a double resolves"
    [[ ! -e ens ]] || fail "a refused ensemble made its folder"
    g jam seed --from nan --out j.csv
    expect_rc 2
    expect_err "--from nan: must be a packing fraction"
    [[ ! -e dt.csv ]] || fail "a run refused before its sweep left an empty results CSV"
    ;;

  # ---- scenes and outputs ----
  preset_scene)
    g run seed-gamma2 "${SHORT[@]}" --out g2.csv
    expect_rc 0
    [[ $(rows_of g2.csv) -eq 3 ]] || fail "expected 3 rows in g2.csv"
    head -n 1 g2.csv | grep -q '^index,grid_index,step,time,nu,' || fail "g2.csv has no results header"
    expect_out "nu_c not found" "protocol.nu_end"
    ;;
  toml_scene_and_defaults)
    printf 'name = "mine"\n[protocol]\nnu_end = 0.77\n[output]\ncsv = "mine.csv"\n' >mine.toml
    g run mine.toml --quiet
    expect_rc 0
    [[ -f mine.csv ]] || fail "output.csv of the scene was not written"
    [[ -s err.txt ]] && fail "--quiet printed on stderr"
    g run mine.toml --out progress.csv
    expect_rc 0
    expect_err "granular: relaxed  nu = 0.7500" "rows = 3" "steps/s" "3 rows written to progress.csv"
    cmp mine.csv progress.csv || fail "the same scene gave different rows"
    ;;
  seed_option)
    g run seed "${SHORT[@]}" --out a.csv --quiet
    g run seed "${SHORT[@]}" --out b.csv --quiet --seed 1
    g run seed "${SHORT[@]}" --out c.csv --quiet --seed 2
    expect_rc 0
    cmp a.csv b.csv || fail "--seed 1 differs from the preset's seed 1"
    cmp -s a.csv c.csv && fail "--seed 2 gave the rows of seed 1"
    ;;
  dump_reads_back)
    g run seed "${SHORT[@]}" --out a.csv --dump final.csv --quiet
    expect_rc 0
    head -n 1 final.csv | grep -q '^x,y,radius,vx,vy,mass,kind' || fail "final.csv has no configuration header"
    [[ $(grep -c ',free$' final.csv) -eq 100 ]] || fail "final.csv does not hold the 100 free grains"
    g run seed --set grains.initial_configuration=final.csv --set protocol.nu_end=0.79 --out b.csv --quiet
    expect_rc 0
    [[ $(rows_of b.csv) -ge 1 ]] || fail "the run from the dump recorded nothing"
    ;;
  moduli_above_jam)
    # granular moduli --above-jam: nu_J found, then the states above it; a row
    # each with numbers where promised, the spectra as files.
    g moduli periodic --above-jam 1e-3,1e-2 --modes 3 --spectrum spec --out m.csv
    expect_rc 0
    expect_out "2 states measured; the moduli are in m.csv, the spectra in spec"
    expect_err "granular: moduli: nu_J = "
    [[ $(rows_of m.csv) -eq 2 ]] || fail "m.csv has $(rows_of m.csv) rows, expected 2"
    head -n 1 m.csv | grep -q '^nu,dnu,grains,backbone,Z_rattler_free,P,force_balance_max,polish_steps,isostatic_excess,B,G_simple,G_pure,' ||
      fail "m.csv header: $(head -n 1 m.csv)"
    # B, G_simple, G_pure and lowest_eigenvalue are numbers on every row, never nan.
    awk -F, 'NR > 1 && ($10 == "" || $11 == "" || $12 == "" || $20 == "") { bad = 1 } END { exit bad }' m.csv ||
      fail "an empty modulus: $(cat m.csv)"
    ! grep -qi nan m.csv || fail "nan in m.csv"
    awk -F, 'NR > 1 && !($10 > 0.1) { bad = 1 } END { exit bad }' m.csv || fail "B not finite and positive: $(cat m.csv)"
    for k in 000 001; do
      [[ -s spec/state_${k}_modes.csv && -s spec/state_${k}_dos.csv ]] || fail "spectrum files of state $k"
      [[ $(head -c 8 spec/state_${k}_dos.png | od -An -tx1 | tr -d ' ') == 89504e470d0a1a0a ]] || fail "spec/state_${k}_dos.png is not a PNG"
    done
    [[ $(rows_of spec/state_001_modes.csv) -gt 900 ]] || fail "the whole spectrum has $(rows_of spec/state_001_modes.csv) modes"
    ;;
  moduli_sweep_and_frames)
    # Every state of the sweep (G = 0 below jamming, > 0 above), and one frame
    # read back with its cell; a frame not at rest and a CSV without a cell refused.
    g moduli seed --set protocol.nu_start=0.82 --set protocol.nu_end=0.86 --out s.csv --quiet
    expect_rc 0
    [[ $(rows_of s.csv) -eq 5 ]] || fail "s.csv has $(rows_of s.csv) rows, expected 5"
    # Columns: 4 backbone, 16-19 the wall stiffnesses and their affine parts.
    awk -F, 'NR == 2 { exit !($4 == 0 && $16 == "0" && $17 == "0" && $18 == "0" && $19 == "0") }' s.csv ||
      fail "no backbone at nu = 0.82 should give stiffness 0: $(head -n 2 s.csv)"
    grep -q 'no backbone' s.csv || fail "no note for the unjammed state"
    # The normal stiffness is positive; the shear one a number (it can be negative).
    awk -F, 'END { exit !($4 > 50 && $16 > 0 && $17 != "" && $18 > $16 && $19 > 0) }' s.csv ||
      fail "walls at nu = 0.86: $(tail -n 1 s.csv)"
    g run periodic --set protocol.nu_end=0.85 --trajectory traj --out r.csv --quiet
    expect_rc 0
    last=$(ls traj/frame_*.xyz | tail -n 1)
    g moduli --configuration "$last" --modes 2 --out f.csv
    expect_rc 0
    [[ $(rows_of f.csv) -eq 1 ]] || fail "f.csv has $(rows_of f.csv) rows"
    expect_out "1 state measured"
    awk -F, 'END { exit !($10 > 0.1) }' f.csv || fail "the frame's B: $(cat f.csv)"
    g run periodic --set protocol.nu_end=0.81 --trajectory moving --set output.trajectory_every=50 --out r2.csv --quiet
    moving=$(ls moving/frame_*.xyz | head -n 3 | tail -n 1)
    g moduli --configuration "$moving"
    expect_rc 3
    expect_err "the state is not at rest"
    g moduli --configuration r.csv
    expect_rc 3
    expect_err "configuration CSV, which has no cell"
    ;;
  moduli_bad_input)
    g moduli periodic --above-jam 0.5
    expect_rc 2
    expect_err "--above-jam 0.5: must be a distance in nu above the jamming point in (0, 0.2)"
    g moduli seed --at-nu 0.835
    expect_rc 2
    expect_err "--at-nu 0.835 is not a state this sweep records"
    g moduli seed --at-nu 0.84 --above-jam 1e-3
    expect_rc 1
    expect_err "two ways to choose"
    g moduli
    expect_rc 1
    expect_err "give a SCENE or --configuration FRAME.xyz"
    g moduli seed --at-nu 0.88 --modes 1000 --set protocol.nu_start=0.88
    expect_rc 2
    expect_err "--modes 1000: the backbone has"
    g moduli seed --at-nu 0.830000005 --set protocol.nu_start=0.82 --set protocol.nu_end=0.84
    expect_rc 0
    expect_out "1 state measured"
    g moduli --configuration nowhere.xyz
    expect_rc 3
    expect_err "nowhere.xyz: not a regular file"
    ;;
  ensemble_foreign_member)
    # A member file from another ensemble (another gamma_n), copied into this
    # one's slot of the same seed and size, is refused by the ensemble's hash.
    g ensemble seed --seeds 1-1 --sizes 60 --out a --quiet
    expect_rc 0
    g ensemble seed --seeds 1-1 --sizes 60 --set contact.gamma_n=1.5 --out b --quiet
    expect_rc 0
    cp b/members/seed_1_N_60.json a/members/seed_1_N_60.json
    g ensemble seed --seeds 1-1 --sizes 60 --out a --quiet
    expect_rc 3
    expect_err "a/members/seed_1_N_60.json is a member of another ensemble"
    ;;
  configuration_piles)
    # Grains a file piles on each other are refused by key before anything runs
    # (a pile of 2000 at one point was a divergence blaming dt, and a 10^6 one
    # ran out of memory in the neighbour list); a folder is refused naming the key.
    { echo x,y,radius; for _ in $(seq 2000); do echo 1,1,0.5; done; } >pile.csv
    g run periodic --set grains.initial_configuration=pile.csv --quiet
    expect_rc 2
    expect_err "grains.initial_configuration: 2000 grains have their centres within 1 of (1, 1): they pile on each other"
    printf 'x,y,radius\n5,5,0.5\n5.3,5,0.5\n8,8,0.5\n' >pair.csv
    g run periodic --set grains.initial_configuration=pair.csv --quiet
    expect_rc 2
    expect_err "grains 1 and 2 (rows of the file's free grains) at (5, 5) and (5.3, 5) overlap by more than half"
    mkdir -p folder
    g run seed --set grains.initial_configuration=folder --quiet
    expect_rc 3
    expect_err "grains.initial_configuration = 'folder': "
    ;;
  nu_c_full_sweep)
    g run seed --out s.csv --quiet
    expect_rc 0
    grep -qE '^nu_c = 0\.8[0-9]+ \+- 0\.0[0-9]+ \(isostatic backbone from nu = 0\.8[0-9]+ on, Z_rf = [34]\.[0-9]+; not at 0\.8[0-9]+\); pressure fit over [0-9] states: nu_c = 0\.8[0-9]+' out.txt ||
      fail "no nu_c line: $(cat out.txt)"
    ;;
  ensemble)
    # granular ensemble: members in parallel, tables, resumable without redoing a member.
    g ensemble seed --seeds 1-4 --jobs 2 --out full
    expect_rc 0
    expect_err "4 members (4 seeds x 1 sizes), 0 done, 4 to run on 2 jobs"
    expect_out "N = 100: 4 seeds: nu_J = "
    head -n 1 full/summary.csv | grep -q '^N,seeds,nu_J_mean,nu_J_sd,nu_c_mean,nu_c_sd,nu_c_seeds,Z_c_mean,Z_c_sd,beta,beta_err,' ||
      fail "summary.csv header: $(head -n 1 full/summary.csv)"
    grep -q ',psi,psi_err,' full/summary.csv || fail "summary.csv lacks psi, psi_err"
    grep -q ',beta_iso,beta_iso_err,beta_iso_points,periodic,' full/summary.csv || fail "summary.csv lacks beta_iso"
    [[ $(rows_of full/seeds.csv) -eq 4 ]] || fail "seeds.csv has $(rows_of full/seeds.csv) rows, expected 4"
    for s in 1 2 3 4; do
      [[ -s full/members/seed_${s}_N_100.csv && -s full/members/seed_${s}_N_100_above.csv ]] || fail "member $s files"
    done
    # The plots (their pixels: tests/render/test_plot.cpp) and report.md, which
    # states the command, the commit and the machine and embeds every plot.
    expect_out "the report in full/report.md"
    for p in z_excess isostatic_excess pressure nu_j_histogram moduli omega_star dos; do
      [[ $(head -c 8 full/$p.png | od -An -tx1 | tr -d ' ') == 89504e470d0a1a0a ]] || fail "full/$p.png is not a PNG"
      grep -qF "]($p.png)" full/report.md || fail "report.md does not embed $p.png"
    done
    # Between walls the mechanics are the wall's stiffnesses (100 grains: omega*
    # is not resolved; the periodic case ensemble_mechanics checks it).
    grep -q '^N,.*,periodic,G_exponent,G_exponent_err,G_points,B_mean,B_sd,' full/summary.csv ||
      fail "summary.csv lacks the mechanics: $(head -n 1 full/summary.csv)"
    [[ $(cut -d, -f19 full/summary.csv | tail -n 1) == 0 ]] || fail "summary.csv does not say periodic = 0 between walls"
    numbers_in full/summary.csv G_exponent G_exponent_err B_mean B_sd B_ratio states G_negative
    numbers_in full/members/seed_1_N_100_above.csv wall_normal_stiffness wall_shear_stiffness lowest_eigenvalue
    expect_out "N = 100: wall shear stiffness ~ dnu^"
    [[ ! -e full/nu_j_vs_n.png ]] || fail "a plot against N with one size"
    # The plots' context is made by the worker left idle first; with no OSMesa
    # that worker's error reaches the plots as a message, and the tables and
    # report.md are written.
    GRANULAR_OSMESA_LIBRARY=libdoesnotexist.so g ensemble seed --seeds 1-3 --jobs 2 --out noplots
    expect_rc 0
    expect_err "the plots were not drawn (" "cannot load libdoesnotexist.so"
    [[ -s noplots/seeds.csv && -s noplots/report.md ]] || fail "no tables or report without OSMesa"
    [[ ! -e noplots/z_excess.png ]] || fail "a plot without OSMesa"
    commit=$("$BIN" --version | sed 's/^granular //')
    if head=$(git -C "$SRC" rev-parse --short=12 HEAD 2>/dev/null); then
      [[ $commit == "$head" || $commit == "$head-dirty" ]] || fail "granular --version says $commit, the tree is at $head (the stamp is taken at build time: rebuild)"
    fi
    grep -qF "granular ensemble seed --seeds 1-4 --out full" full/report.md || fail "report.md lacks the command"
    grep -qF "at commit \`$commit\`" full/report.md || fail "report.md lacks the commit $commit"
    grep -qF "the members were computed at \`$commit\` (4 members)" full/report.md || fail "report.md lacks the members' commit"
    grep -qF "$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')" full/report.md || fail "report.md lacks the machine"
    grep -qE '^\| 100 \| 4 \| 0\.8[0-9]{3} ± 0\.0[0-9]{3} \|' full/report.md || fail "report.md's summary row: $(grep '^| 100' full/report.md)"
    [[ $(grep -c '^| [1-4] | 100 |' full/report.md) -eq 4 ]] || fail "report.md's seed rows"
    # On a terminal (script(1) gives it one): one bar for the whole ensemble, redrawn
    # in place under the member lines.
    script -qec "$(printf '%q ' "$BIN" ensemble seed --seeds 1-2 --jobs 2 --out tty)" /dev/null >tty.txt 2>&1
    grep -qF $'\r[########################] 2/2 members' tty.txt || fail "no full bar on a terminal: $(cat -v tty.txt | head -c 600)"
    grep -qF $'\r[............' tty.txt || fail "no empty bar at the start on a terminal"
    grep -qF "running: seed " tty.txt || fail "the bar does not name the running members"
    [[ $(grep -c $'\r' err.txt) -eq 0 ]] || fail "a bar was drawn into a file (not a terminal)"
    # Interrupted after one member (as Ctrl-C would), then continued: nothing redone,
    # the same tables as the uninterrupted run.
    g ensemble seed --seeds 1-4 --jobs 2 --out part --stop-after-members 1
    expect_rc 130
    expect_err "run the same command again to continue"
    done_now=$(ls part/members/*.json | wc -l)
    [[ $done_now -ge 1 && $done_now -lt 4 ]] || fail "$done_now members done after the interrupt"
    [[ ! -e part/seeds.csv ]] || fail "seeds.csv written for an unfinished ensemble"
    first=$(ls part/members/*.json | head -n 1)
    stamp=$(stat -c %Y.%s "$first"); sum=$(md5sum <"$first")
    sleep 1
    g ensemble seed --seeds 1-4 --jobs 2 --out part
    expect_rc 0
    expect_err "4 members (4 seeds x 1 sizes), $done_now done, $((4 - done_now)) to run"
    [[ $(stat -c %Y.%s "$first") == "$stamp" && $(md5sum <"$first") == "$sum" ]] || fail "a finished member was redone"
    cmp -s full/summary.csv part/summary.csv || fail "summary after resume differs: $(diff full/summary.csv part/summary.csv)"
    cmp -s <(cut -d, -f1-15,17- full/seeds.csv) <(cut -d, -f1-15,17- part/seeds.csv) ||
      fail "seeds.csv after resume differs (beyond the seconds column)"
    # A member's result copied into another's slot is refused, naming it (issue 31,
    # item 5): seeds.csv listed seed 1 twice.
    cp -r full forged && cp forged/members/seed_1_N_100.json forged/members/seed_2_N_100.json
    g ensemble seed --seeds 1-4 --jobs 2 --out forged
    expect_rc 3
    expect_err "forged/members/seed_2_N_100.json holds the result of seed 1, N = 100, not of its own slot's seed 2, N = 100"
    # Bad input: a clear error each, nothing overwritten.
    cp full/ensemble.json before.json
    g ensemble seed --seeds 1-4 --out full --set contact.gamma_n=0.5
    expect_rc 4
    expect_err "the folder holds another ensemble (its ensemble.json differs in: scene); nothing was changed"
    cmp -s before.json full/ensemble.json || fail "ensemble.json was changed"
    g ensemble seed --seeds 4-1 --out x
    expect_rc 2
    expect_err "--seeds 4-1: the range is reversed"
    g ensemble seed --seeds 1-x --out x
    expect_rc 2
    expect_err "--seeds 1-x: seeds are whole numbers"
    g ensemble seed --seeds 1-2 --sizes 5 --out x
    expect_rc 2
    expect_err "a size of 5 grains: an ensemble member needs at least 10"
    g ensemble seed --seeds 1-2 --sizes 0 --out x
    expect_rc 2
    expect_err "a size of 0 grains"
    g ensemble seed --seeds 1-2 --sizes 100,200,100 --out x
    expect_rc 2
    expect_err "--sizes: 100 is given twice"
    g ensemble seed --seeds 1-2 --sizes 20000000 --out x
    expect_rc 2
    expect_err "grains.count"
    [[ ! -e x ]] || fail "a refused ensemble made its folder"
    mkdir -p notmine && echo keep >notmine/file.txt
    g ensemble seed --seeds 1-2 --out notmine
    expect_rc 4
    expect_err "is not an ensemble's (no ensemble.json)"
    [[ $(cat notmine/file.txt) == keep ]] || fail "a file in a foreign folder changed"
    g ensemble seed --seeds 1-2 --out /proc/nope
    expect_rc 4
    ;;

  ensemble_mechanics)
    # The periodic box's B and G per state, the summary's exponents, the plots;
    # a member file from before the mechanics is run again.
    g ensemble periodic --sizes 300 --seeds 1-2 --jobs 2 --out mech
    expect_rc 0
    expect_out "N = 300: G ~ dnu^" "B = " "omega* ~ dnu^"
    numbers_in mech/summary.csv G_exponent G_exponent_err G_points B_mean B_sd B_ratio B_exponent B_exponent_err \
      omega_star_exponent omega_star_exponent_err omega_star_points states G_negative G_simple_negative \
      G_pure_negative unstable_states floppy_states
    [[ $(cut -d, -f19 mech/summary.csv | tail -n 1) == 1 ]] || fail "summary.csv does not say periodic = 1"
    for s in 1 2; do
      numbers_in mech/members/seed_${s}_N_300_above.csv B G_simple G_pure G lowest_eigenvalue negative_modes backbone
    done
    for p in moduli dos omega_star; do
      [[ $(head -c 8 mech/$p.png | od -An -tx1 | tr -d ' ') == 89504e470d0a1a0a ]] || fail "mech/$p.png is not a PNG"
    done
    grep -qF "## Mechanics" mech/report.md || fail "report.md has no Mechanics section"
    grep -qF "O'Hern et al." mech/report.md || fail "report.md does not discuss the moduli against the literature"
    grep -qF "Dagois-Bohy" mech/report.md || fail "report.md does not discuss negative G"
    # An old member (no mechanics in its .json) is not done: it runs again, and
    # the tables come out as before.
    cp -r mech old
    /usr/bin/python3 -c "
import json, sys
p = 'old/members/seed_1_N_300.json'
j = json.load(open(p))
for a in j['above']: del a['mechanics']
json.dump(j, open(p, 'w'))"
    g ensemble periodic --sizes 300 --seeds 1-2 --jobs 2 --out old
    expect_rc 0
    expect_err "2 members (2 seeds x 1 sizes), 1 done, 1 to run" \
      "1 of them was done before the ensemble measured mechanics (no moduli or ensemble hash in its .json): it runs again"
    grep -q '"mechanics"' old/members/seed_1_N_300.json || fail "the old member was not measured again"
    cmp -s mech/summary.csv old/summary.csv || fail "summary after rerunning the old member differs"
    ;;

  jam_threads)
    # granular jam on two threads: the same stdout as on one; bad counts named.
    g jam seed --threads 1 --out one.csv
    expect_rc 0
    cp out.txt one.txt
    g jam seed --threads 2 --out two.csv
    expect_rc 0
    expect_err "on 2 threads ("
    sed 's/one.csv$//' one.txt > a.txt
    sed 's/two.csv$//' out.txt > b.txt
    cmp -s a.txt b.txt || fail "jam on 2 threads printed $(cat out.txt), on 1 $(cat one.txt)"
    cmp -s one.csv two.csv || fail "the states at nu_J differ between 1 and 2 threads"
    for bad in 0 3 -1; do
      g jam seed --threads $bad
      expect_rc 2
      expect_err "--threads $bad: the finder runs 1 trial at a time, or 2"
    done
    ;;

  bench_command)
    # granular bench: grain-steps per second and a CSV row per repeat.
    g bench seed --steps 200 --repeat 3 --csv bench.csv
    expect_rc 0
    grep -qE '^[0-9.e+]+ grain-steps/s \([0-9.]+ ns per grain-step; median of 3 x 200 steps, 1 thread\): forces [0-9]+ %' out.txt ||
      fail "no rate line: $(cat out.txt)"
    expect_err "bench 'seed': 100 grains and 20 wall particles, 200 steps x 3 repeats, 1 thread"
    head -n 1 bench.csv | grep -q '^scene,repeat,threads,grains,particles,steps,seconds,grain_steps_per_s,' ||
      fail "bench.csv header: $(head -n 1 bench.csv)"
    [[ $(rows_of bench.csv) -eq 3 ]] || fail "bench.csv has $(rows_of bench.csv) rows, expected 3"
    awk -F, 'NR > 1 && !($3 == 1 && $4 == 100 && $6 == 200 && $7 > 0 && $8 > 0) { bad = 1 } END { exit bad }' bench.csv ||
      fail "bench.csv rows: $(cat bench.csv)"
    # The vector path in use, in the header line and the CSV; forced by the environment,
    # an unknown one named with the fix.
    expect_err "vector path "
    GRANULAR_VECTOR_PATH=baseline g bench seed --steps 20 --repeat 1 --csv base.csv
    expect_rc 0
    expect_err "vector path baseline (GRANULAR_VECTOR_PATH)"
    # Columns by name: neighbour_builds came after vector_path.
    [[ $(awk -F, 'NR == 1 { for (c = 1; c <= NF; ++c) if ($c == "vector_path") k = c } NR == 2 { print $k }' base.csv) == baseline ]] ||
      fail "base.csv: $(cat base.csv)"
    head -n 1 base.csv | grep -q ',neighbour_builds$' || fail "base.csv header: $(head -n 1 base.csv)"
    GRANULAR_VECTOR_PATH=avx9 g bench seed --steps 20 --repeat 1 --quiet
    expect_rc 0
    expect_err "GRANULAR_VECTOR_PATH=avx9 is not a vector path; using"
    expect_err "(choose baseline, avx2 or avx512)"
    # From a configuration CSV, walls included.
    g run seed "${SHORT[@]}" --out a.csv --dump final.csv --quiet
    g bench seed --set grains.initial_configuration=final.csv --steps 50 --repeat 1 --quiet
    expect_rc 0
    expect_out "median of 1 x 50 steps"
    # Bad input: a clear error each, exit 1 (usage) or 2 (scene).
    g bench seed --threads 0
    expect_rc 1
    expect_err "--threads: '0' must be a whole number of threads in [1, 256]"
    g bench seed --threads -2
    expect_rc 1
    expect_err "'-2' must be a whole number of threads"
    g bench seed --steps 0
    expect_rc 1
    expect_err "--steps: '0' must be a whole number of MD steps in [1, 1000000000], e.g. --steps 1000"
    g bench large --steps 1000000000
    expect_rc 1
    expect_err "particle-steps, hours of stepping; use at most --steps"
    g bench seed --threads 999
    expect_rc 1
    g bench seed --threads 64 --steps 20 --repeat 1 --quiet
    expect_rc 0
    expect_err_re "warning: --threads 64 is more than this machine's [0-9]+ cores: using [0-9]+"
    printf 'x,y,radius,kind\n' >walls_only.csv
    for x in 0.5 1.5 2.5 3.5; do printf '%s,0.5,0.5,bottom\n%s,5,0.5,top\n' $x $x >>walls_only.csv; done
    g bench seed --set grains.initial_configuration=walls_only.csv --set box.width=4
    expect_rc 3
    expect_err "no free grains: every row is a wall particle"
    ;;
  threads_option)
    # --threads for run (a scene key, engine.threads): the same rows to round-off.
    g run seed "${SHORT[@]}" --out one.csv --quiet
    g run seed "${SHORT[@]}" --out two.csv --quiet --threads 2
    expect_rc 0
    [[ $(rows_of one.csv) -eq $(rows_of two.csv) ]] || fail "--threads 2 recorded another number of rows"
    g run seed "${SHORT[@]}" --out three.csv --quiet --set engine.threads=2
    cmp two.csv three.csv || fail "--threads 2 and engine.threads = 2 differ"
    g run seed --quiet --set engine.threads=0
    expect_rc 2
    expect_err "engine.threads = 0: must be an integer in [1, 256]"
    g run seed "${SHORT[@]}" --out r.csv --quiet --stop-after-steps 500
    g run --resume r.csv.ckpt --threads 2 --quiet
    expect_rc 1
    expect_err "drop SCENE, --set, --seed and --threads"
    ;;

  *)
    echo "unknown case '$CASE'" >&2
    exit 2
    ;;
esac

exit $FAILED
