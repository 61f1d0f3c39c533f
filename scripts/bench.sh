#!/usr/bin/env bash
# Runs the benchmark suite (build/bin/normals_bench) and prints summary tables: each of ours beside the peers
# measured in the same run, as ratios. Huge pages are requested for the whole run (as the CLI does), so that
# first-touch page faults, which cost ~10 us per 4 KiB page on these machines, do not dominate anyone.
# Usage: scripts/bench.sh [extra Google Benchmark flags]
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/bin/normals_bench ] || bash scripts/setup.sh
command -v python3 >/dev/null || { apt-get update -qq && apt-get install -y -qq python3 >/dev/null; }
out=build/bench-results.json
GLIBC_TUNABLES=glibc.malloc.hugetlb=1 build/bin/normals_bench --benchmark_min_time=0.5 --benchmark_format=json "$@" >"$out"
python3 - "$out" <<'PY'
import json, sys
runs = {b["name"].replace("/real_time", ""): b for b in json.load(open(sys.argv[1]))["benchmarks"]}
def ms(name): return runs[name]["real_time"] if name in runs else None
print(f"machine: {json.load(open(sys.argv[1]))['context'].get('num_cpus')} cpus; times are medians of Google Benchmark runs, ms\n")
weights = ["uniform", "area", "angle", "max"]
for level, size in [(6, "41k"), (8, "655k")]:
    om, cg, bw = ms(f"peer/openmesh_update_normals/{level}"), ms(f"peer/cgal_compute_vertex_normals/{level}"), ms(f"stream_copy/{level}")
    print(f"vertex normals, icosphere {size} vertices: OpenMesh update_normals {om:.2f}, CGAL {cg:.2f}, memcpy bound {bw:.3f}")
    print(f"  {'method':<22}{'ms':>9}{'vs OpenMesh':>13}{'vs CGAL':>9}{'x bound':>9}")
    for scalar in ["double", "float"]:
        for i, w in enumerate(weights):
            for t in [1, 2]:
                m = ms(f"our_vertex_normals<{scalar}>/{level}/{i}/{t}")
                if m: print(f"  {w+' '+scalar+' t'+str(t):<22}{m:>9.2f}{om/m:>12.2f}x{cg/m:>8.2f}x{m/bw:>8.1f}x")
    for crease in [2, 30]:
        for t in [1, 2]:
            m = ms(f"our_corner_normals/{level}/{crease}/{t}")
            v = ms(f"our_vertex_normals<double>/{level}/2/{t}")
            if m: print(f"  corners {crease:>2} deg t{t:<9}{m:>9.2f}{om/m:>12.2f}x{cg/m:>8.2f}x   ({m/v:.2f}x angle vertex normals)")
    print()
print("file I/O, icosphere 655k vertices (binary PLY 33 MB, ASCII OBJ 141 MB)")
print(f"  {'':<16}{'ours ms':>9}{'OpenMesh ms':>13}{'speed-up':>10}{'ours MB/s':>11}")
for op in ["read", "write"]:
    for fmt in ["binary_ply", "ascii_obj"]:
        a, b = runs.get(f"our_{op}/{fmt}"), runs.get(f"openmesh_{op}/{fmt}")
        if a and b: print(f"  {op+' '+fmt:<16}{a['real_time']:>9.1f}{b['real_time']:>13.1f}{b['real_time']/a['real_time']:>9.1f}x{a['MB/s']:>11.0f}")
PY
