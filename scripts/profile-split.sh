#!/bin/bash
# profile-split.sh BIN SCENE...: per scene, callgrind instructions per pixel inside
# `Integrator::trace` (160x120, one thread) and the shares of the primary and shadow
# queries, Embree's own code, the root finders (inclusive), each family's module
# (exclusive: a lower bound, inlined code counts in its caller) and World::interaction.
# The table "Where each family's time goes" in docs/benchmarks.md comes from it.
BIN=$1; shift
for S in "$@"; do
out=$(mktemp /tmp/cgs.XXXXXX)
valgrind --tool=callgrind --callgrind-out-file=$out --toggle-collect='*Integrator*trace*' $BIN render $S --width 160 --height 120 --threads 1 -q -o /tmp/split-$$.png >/dev/null 2>&1
callgrind_annotate --inclusive=yes $out > $out.inc 2>/dev/null
callgrind_annotate --inclusive=no --threshold=100 --auto=no $out > $out.exc 2>/dev/null
python3 - "$S" $out.inc $out.exc <<'PY'
import sys,re
name=sys.argv[1].split('/')[-1].replace('.kdl','')
def rows(f):
    out=[]
    for l in open(f):
        if 'Auto-annotated' in l or 'annotated source' in l: break
        m=re.match(r'\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+(.*)',l)
        if m: out.append((int(m.group(1).replace(',','')),m.group(2)))
    return out
inc=rows(sys.argv[2]); exc=rows(sys.argv[3])
tot=inc[0][0]
def incl(pat):
    v=[n for n,s in inc if re.search(pat,s)]
    return max(v) if v else 0
emb=sum(n for n,s in exc if 'libembree' in s)
libm=sum(n for n,s in exc if 'libm.so' in s)
def excl(pat): return sum(n for n,s in exc if re.search(pat,s))
pct=lambda x: f"{100*x/tot:4.0f}%"
print(f"{name:16} {tot//19200:6} px | primary {pct(incl(r'EmbreeAccel as rootray::accel::Accel>::intersect$'))} shadow {pct(incl(r'EmbreeAccel as rootray::accel::Accel>::occluded$'))} | embree {pct(emb)} roots {pct(incl(r'poly::Solver::solve_into$'))} csg {pct(excl(r'csg::'))} blob {pct(excl(r'blob::'))} implicit {pct(excl(r'implicit::'))} fractal {pct(excl(r'fractal::'))} libm {pct(libm)} shading {pct(incl(r'World::interaction$'))}")
PY
rm -f $out $out.inc $out.exc
done
