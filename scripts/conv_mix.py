#!/usr/bin/env python3
"""A rule for some configurations only, tried without a build: the rows of
the listed configurations from a trial run of 'hevsim validate --json' (e.g.
with --set Conv:control.stop_start=true), every other row from the base run;
prints the class's median |error| / mean signed error (all rows, FTP75) and
scripts/conv_halves.py's halves A and B for the base and for the mix.

--warm-bags: take only FTP75 bags 2 and 3 of the listed configurations from
the trial (bag 1, the cold start, from the base) and recompose the FTP75
composite (0.43 / 0.57 of the cold and hot UDDS, bag distances 3.591 and
3.859 mi, 40 CFR 600.113): a rule that holds only with the engine warm.

usage: python3 scripts/conv_mix.py [--class CLASS] [--warm-bags] BASE.json TRIAL.json ID [ID ...]
"""
import statistics
import sys
import json

import conv_halves

BAG_MI = (3.591, 3.859)  # bags 1/3 and bag 2 of the UDDS


def composite_mpg(b1, b2, b3):
    """FTP75 composite from the three bags' mpg (gallons per mile weighted)."""
    d1, d2 = BAG_MI
    cold = (d1 / b1 + d2 / b2) / (d1 + d2)
    hot = (d1 / b3 + d2 / b2) / (d1 + d2)
    return 1.0 / (0.43 * cold + 0.57 * hot)


def mixed(base, trial, ids, warm_bags):
    t = {(r["id"], r["cycle"]): r for r in trial["rows"]}
    rows = []
    for r in base["rows"]:
        tr = t.get((r["id"], r["cycle"]))
        if r["id"] not in ids or tr is None:
            rows.append(r)
        elif not warm_bags:
            rows.append(tr)
        elif r["cycle"] == "FTP75" and r.get("ftp_bags_mpg") and tr.get("ftp_bags_mpg"):
            a, b = r["ftp_bags_mpg"], tr["ftp_bags_mpg"]
            sim = r["simulated"] * composite_mpg(*a) / composite_mpg(a[0], b[1], b[2])
            rows.append(dict(r, simulated=sim, error=sim / r["measured"] - 1))
        else:
            rows.append(r)
    return {"rows": rows}


def line(j, label, cls):
    keep = [r for r in j["rows"] if r["powertrain"] == cls and r["compared"]
            and not r.get("excluded")]
    out = label
    for cyc in ("all", "FTP75"):
        e = [r["error"] for r in keep if cyc == "all" or r["cycle"] == cyc]
        if e:
            out += "  %s %.2f/%+.2f" % (cyc, 100 * statistics.median(abs(x) for x in e),
                                        100 * statistics.mean(e))
    for half in "AB":
        s = conv_halves.stats(j, half, cls)
        if "all" in s:
            out += "  %s %.2f/%+.2f" % (half, 100 * s["all"][1], 100 * s["all"][2])
    return out


def main(argv):
    args, cls, warm = argv[1:], "Conv", False
    while args[:1] and args[0].startswith("--"):
        if args[0] == "--class" and len(args) > 1:
            cls, args = args[1], args[2:]
        elif args[0] == "--warm-bags":
            warm, args = True, args[1:]
        else:
            sys.exit(__doc__.strip().splitlines()[-1])
    if len(args) < 3 or cls not in conv_halves.CYCLES:
        sys.exit(__doc__.strip().splitlines()[-1])
    base, trial = (json.load(open(p)) for p in args[:2])
    ids = set(args[2:])
    known = {r["id"] for r in base["rows"] if r["powertrain"] == cls}
    unknown = sorted(ids - known)
    if unknown:
        sys.exit("conv_mix.py: not a %s configuration of %s: %s" % (cls, args[0], " ".join(unknown)))
    print(line(base, "base:", cls))
    print(line(mixed(base, trial, ids, warm), "mix (%d configurations%s):" % (
        len(ids), ", FTP75 bags 2-3" if warm else ""), cls))


if __name__ == "__main__":
    main(sys.argv)
