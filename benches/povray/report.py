#!/usr/bin/env python3
"""The markdown section of the POV-Ray race.

  report.py RESULTS.tsv TABLE.md --machine M --date D --povray V --commit C
            --rustc R --rounds N --backend B
      writes the section (markers included) from race.sh's results
  report.py --splice TABLE.md DOC.md
      replaces the section between the markers in DOC.md, or appends it
"""
import argparse
import csv
import math
import re
import sys

BEGIN = "<!-- povray-race:begin -->"
END = "<!-- povray-race:end -->"


def num(v):
    return None if v in ("", "-") else float(v)


def fmt(v, digits):
    return "–" if v is None else f"{v:.{digits}f}"


def section(rows, a):
    head = ["family", "POV parse CPU-s", "POV bound CPU-s", "POV trace CPU-s",
            "rootray load s", "rootray build s", "rootray render CPU-s",
            "POV trace / rootray render", "POV process CPU-s", "rootray process CPU-s",
            "POV max RSS MiB", "rootray max RSS MiB", "rootray 1T/2T", "mask diff px"]
    lines = ["| " + " | ".join(head) + " |", "| --- |" + " ---: |" * (len(head) - 1)]
    ratios = []
    for r in rows:
        pt, rc = num(r["pov_trace"]), num(r["rr_render_cpu"])
        ratio = pt / rc if pt is not None and rc else None
        if ratio:
            ratios.append(ratio)
        w1, w2 = num(r["rr_wall1"]), num(r["rr_wall2"])
        speedup = w1 / w2 if w1 and w2 else None
        mib = lambda k: None if num(r[k]) is None else num(r[k]) / 1024
        cells = [r["family"], fmt(num(r["pov_parse"]), 3), fmt(num(r["pov_bound"]), 3), fmt(pt, 3),
                 fmt(num(r["rr_load"]), 3), fmt(num(r["rr_build"]), 3), fmt(rc, 3),
                 "no rootray equivalent yet" if rc is None else f"**{ratio:.2f}**",
                 fmt(num(r["pov_proc"]), 2), fmt(num(r["rr_proc"]), 2),
                 fmt(mib("pov_rss"), 1), fmt(mib("rr_rss"), 1), fmt(speedup, 2),
                 "–" if r["mask_diff"] in ("", "-") else r["mask_diff"]]
        lines.append("| " + " | ".join(cells) + " |")
    gm = math.exp(sum(map(math.log, ratios)) / len(ratios)) if ratios else None
    out = [BEGIN, "## Against POV-Ray (benches/povray/)", "",
           "Written by `benches/povray/race.sh`; re-running it replaces this section. The families, "
           "what differs between each pair and what every column means are in "
           "[benches/povray/README.md](../benches/povray/README.md).", "",
           f"* Machine: `{a.machine}` (lscpu), shared with other jobs: load average {a.load}; {a.date}.",
           f"* POV-Ray {a.povray} (Debian package `povray`); rootray at commit {a.commit}, "
           f"rustc {a.rustc}, release profile, `--backend {a.backend}`.",
           "* 640x480, 1 sample per pixel (POV-Ray `-A`), one point light with shadows, no reflection, "
           "one thread each (POV-Ray `+WT1`, rootray `--threads 1`); "
           f"best of {a.rounds} alternating round{'s' if a.rounds != 1 else ''} for every measure.",
           "* **POV trace / rootray render** > 1 means rootray is faster. *rootray 1T/2T*: render wall time "
           "with 1 thread over 2 threads. *mask diff px*: pixels (of 307,200) where the two hit masks disagree.",
           "", *lines, ""]
    if gm is not None:
        out.append(f"Geometric mean of POV trace / rootray render over the {len(ratios)} families with both: "
                   f"**{gm:.2f}**.")
        out.append("")
    out.append(END)
    return "\n".join(out) + "\n"


def splice(table_path, doc_path):
    with open(table_path) as f:
        new = f.read()
    with open(doc_path) as f:
        doc = f.read()
    pat = re.compile(re.escape(BEGIN) + r".*?" + re.escape(END) + r"\n?", re.S)
    if pat.search(doc):
        doc = pat.sub(lambda _: new, doc, count=1)
    else:
        doc = doc.rstrip("\n") + "\n\n" + new
    with open(doc_path, "w") as f:
        f.write(doc)


def main():
    if len(sys.argv) == 4 and sys.argv[1] == "--splice":
        splice(sys.argv[2], sys.argv[3])
        return
    p = argparse.ArgumentParser()
    p.add_argument("results")
    p.add_argument("table")
    for k in ("machine", "date", "povray", "commit", "rustc", "backend", "load"):
        p.add_argument("--" + k, required=True)
    p.add_argument("--rounds", type=int, required=True)
    a = p.parse_args()
    with open(a.results) as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    with open(a.table, "w") as f:
        f.write(section(rows, a))


if __name__ == "__main__":
    main()
