#!/bin/sh
# scripts/conv_mix.py and scripts/conv_stop_start.py (docs/validation.md,
# "What is not reached yet", conventional cars): a mix of a validate run with
# itself is that run; the FTP75 composite recomposed from a row's three bags
# (40 CFR 600.113 weights, the schedule's bag distances; the driven ones
# differ by less than that) is the row's simulated composite to 1e-5 on every
# conventional row; an unknown configuration is refused naming it; the
# conv-stop-start block of docs/validation.md is what the script prints now.
# TAP-style lines.
# Usage: sh tests/conv_stop_start_test.sh BUILD_DIR   (from the repository root)
build=${1:-build}
. "$(dirname "$0")/tap.sh" # tmp, n, ok, nok, check

"$build/hevsim" validate --vehicles data/validation/vehicles.csv --results data/validation/results.csv \
  --json > "$tmp/v.json" 2> "$tmp/err"
check "validate on the shared set exits 0" $?
python3 scripts/conv_mix.py "$tmp/v.json" "$tmp/v.json" CONV_2015_FORD_F150_2.7_6AT > "$tmp/mix" 2> "$tmp/err" &&
  [ "$(sed -n 1p "$tmp/mix" | cut -d: -f2-)" = "$(sed -n 2p "$tmp/mix" | cut -d: -f2-)" ]
check "a run mixed with itself is the run" $?
python3 - "$tmp/v.json" > "$tmp/err" 2>&1 <<'PY'
import json, sys
sys.path.insert(0, "scripts")
import conv_mix
rows = [r for r in json.load(open(sys.argv[1]))["rows"]
        if r["powertrain"] == "Conv" and r["cycle"] == "FTP75" and r.get("ftp_bags_mpg")]
bad = [r["id"] for r in rows
       if abs(235.2145833 / conv_mix.composite_mpg(*r["ftp_bags_mpg"]) / r["simulated"] - 1) > 1e-5]
print("%d FTP75 rows, %d off: %s" % (len(rows), len(bad), " ".join(bad)))
sys.exit(1 if bad or len(rows) < 40 else 0)
PY
check "the FTP75 composite recomposed from the bags is validate's (every conventional row, 1e-5)" $?
python3 scripts/conv_mix.py "$tmp/v.json" "$tmp/v.json" CONV_NO_SUCH_CAR > /dev/null 2> "$tmp/err"
[ $? -ne 0 ] && grep -q CONV_NO_SUCH_CAR "$tmp/err"
check "an unknown configuration is refused naming it" $?
python3 scripts/conv_stop_start.py "$build" --check 2> "$tmp/err"
check "docs/validation.md conv-stop-start block is what scripts/conv_stop_start.py prints" $?
echo "1..$n"
