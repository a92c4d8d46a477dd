#!/usr/bin/env bash
# Runs every preset (each built-in example under each profile that accepts it) for a few
# steps with two sphm binaries and compares the run directories file by file, byte for
# byte: the proof that a change of the code's shape left the arithmetic alone.
#
# usage: benches/probes/same_runs.sh OLD_BINARY NEW_BINARY [STEPS] [ENGINES]
#   STEPS    steps of each run (default 3)
#   ENGINES  space-separated engines (default "literal fast")
# run.toml is compared as text and, where the texts differ, as the configuration each
# binary reads back from the other's file (`params` of the run directory's run.toml):
# the new binary may word a comment differently. restart.bin, which holds that text, is
# compared by continuing each binary's run with the other binary one step.
# Exit 1 when any step, time or body file differs.
set -u
old=$1 new=$2 steps=${3:-3} engines=${4:-literal fast}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
examples="shock-tube shear-cavity dam-collapse box-3d hydrostatic-tank hydrostatic-tank-3d floating-box floating-box-3d"
profiles="sphm liu corrected accurate"
same=0 differ=0 refused=0 toml=0
for engine in $engines; do
  for ex in $examples; do
    for pr in $profiles; do
      a=$work/old-$engine-$ex-$pr b=$work/new-$engine-$ex-$pr
      "$old" run "$ex" --profile "$pr" --engine "$engine" --steps "$steps" --save-every 1 \
        --format csv,mat,vtk --quiet --out "$a" >"$a.log" 2>&1
      ra=$?
      "$new" run "$ex" --profile "$pr" --engine "$engine" --steps "$steps" --save-every 1 \
        --format csv,mat,vtk --quiet --out "$b" >"$b.log" 2>&1
      rb=$?
      if [ $ra -ne $rb ]; then
        echo "DIFFER $engine $ex $pr: exit $ra (old) vs $rb (new)"; differ=$((differ+1)); continue
      fi
      if [ $ra -ne 0 ]; then
        if cmp -s "$a.log" "$b.log"; then refused=$((refused+1)); else
          echo "DIFFER $engine $ex $pr: both exit $ra, messages differ"; differ=$((differ+1)); fi
        continue
      fi
      bad=""
      for f in $(cd "$a" && ls) $(cd "$b" && ls); do
        case $f in run.toml|restart.bin|run.lock) continue ;; esac
        # (A .mat file's 116-byte text header holds the time it was written.)
        case $f in *.mat) skip=116 ;; *) skip=0 ;; esac
        cmp -s -i $skip "$a/$f" "$b/$f" || bad="$bad $f"
      done
      if ! cmp -s "$a/run.toml" "$b/run.toml"; then
        toml=$((toml+1))
        # Each binary reads the other's run.toml back to the same configuration.
        "$new" params "$a/run.toml" >"$a.pn" 2>&1 && "$new" params "$b/run.toml" >"$b.pn" 2>&1 \
          && cmp -s "$a.pn" "$b.pn" || bad="$bad run.toml(new reads)"
        "$old" params "$a/run.toml" >"$a.po" 2>&1 && "$old" params "$b/run.toml" >"$b.po" 2>&1 \
          && cmp -s "$a.po" "$b.po" || bad="$bad run.toml(old reads)"
      fi
      if ! cmp -s "$a/restart.bin" "$b/restart.bin"; then
        # restart.bin holds run.toml's text: each binary continues the other's run one
        # step, and the continued runs' files must agree byte for byte.
        cp -r "$a" "$a.n" && cp -r "$b" "$b.o"
        "$new" run --restart "$a.n" --steps 1 --quiet >/dev/null 2>&1 \
          && "$old" run --restart "$b.o" --steps 1 --quiet >/dev/null 2>&1 || bad="$bad restart"
        for f in $(cd "$a.n" && ls); do
          case $f in run.toml|restart.bin|run.lock) continue ;; *.mat) skip=116 ;; *) skip=0 ;; esac
          cmp -s -i $skip "$a.n/$f" "$b.o/$f" || bad="$bad restart:$f"
        done
      fi
      if [ -n "$bad" ]; then
        echo "DIFFER $engine $ex $pr:$bad"; differ=$((differ+1))
      else
        same=$((same+1))
      fi
    done
  done
done
echo "same: $same runs (run.toml texts differing but read back alike: $toml); refused alike: $refused; differ: $differ"
[ $differ -eq 0 ]
