#!/usr/bin/env bash
# Runs the benchmark suite (build/bin/normals_bench) and prints summary tables in Markdown: each of ours beside
# the peers and the memory-bandwidth bound measured in the same run, as ratios. Huge pages are requested for
# the whole run (as the CLI does), so that first-touch page faults, which cost ~10 us per 4 KiB page on these
# machines, do not dominate anyone.
# Usage: scripts/bench.sh [extra Google Benchmark flags], e.g. --benchmark_filter=ico655k
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/bin/normals_bench ] || bash scripts/setup.sh
command -v python3 >/dev/null || { apt-get update -qq && apt-get install -y -qq python3 >/dev/null; }
out=build/bench-results.json
GLIBC_TUNABLES=glibc.malloc.hugetlb=1 build/bin/normals_bench --benchmark_min_time=0.3 --benchmark_format=json "$@" >"$out"
python3 - "$out" <<'PY'
import json, sys
data = json.load(open(sys.argv[1]))
runs = {b["name"].replace("/real_time", ""): b for b in data["benchmarks"]}
def ms(name): return runs[name]["real_time"] if name in runs else None
context = data["context"]
print(f"{context.get('num_cpus')} CPUs at {context.get('mhz_per_cpu')} MHz, {context.get('host_name')}, "
      f"{context.get('date')}; times are Google Benchmark means in ms, ratios within this run\n")
meshes = ["icosphere 41k", "icosphere 655k", "icosphere 2.6M", "shuffled icosphere 655k", "refined_elephant 44k"]
weights = ["uniform", "area", "angle", "max", "quadric", "jet", "auto"]
for m, label in enumerate(meshes):
    om, cg = ms(f"peer/openmesh_update_normals/{m}"), ms(f"peer/cgal_compute_vertex_normals/{m}")
    bound = {t: ms(f"stream_copy/{m}/{t}") for t in (1, 2)}
    if om is None or bound[1] is None: continue
    vertices = runs[f"peer/openmesh_update_normals/{m}"]["vertices"]
    print(f"### {label} ({vertices:,.0f} vertices)\n")
    print(f"OpenMesh update_normals {om:.2f} ms, CGAL compute_vertex_normals {cg:.2f} ms, "
          f"bandwidth bound (memcpy of the minimum traffic) {bound[1]:.3f} ms on 1 thread, {bound[2]:.3f} on 2\n")
    print("| method | threads | ms | ns/vertex | x bound | vs OpenMesh | vs CGAL |")
    print("|---|---|---|---|---|---|---|")
    def row(name, method, t):
        r = runs.get(name)
        if not r: return
        t_ms = r["real_time"]
        print(f"| {method} | {t} | {t_ms:.2f} | {r['ns_per_vertex']:.1f} | {t_ms / bound[t]:.1f} | "
              f"{om / t_ms:.2f}x | {cg / t_ms:.2f}x |")
    for t in (1, 2): row(f"face_normals/{m}/{t}", "face normals, double", t)
    for scalar in ("double", "float"):
        for i, w in enumerate(weights):
            for t in (1, 2): row(f"vertex_normals<{scalar}>/{m}/{i}/{t}", f"vertex {w}, {scalar}", t)
    for crease in (1, 300):
        for t in (1, 2):
            row(f"corner_normals/{m}/{crease}/{t}", f"corners angle, crease {crease / 10:g} deg", t)
    for t in (1, 2): row(f"vertex_normals_with_adjacency/{m}/1/{t}", "vertex area, adjacency rebuilt", t)
    angle = {t: ms(f"vertex_normals<double>/{m}/2/{t}") for t in (1, 2)}
    area = {t: ms(f"vertex_normals<double>/{m}/1/{t}") for t in (1, 2)}
    corners = {t: ms(f"corner_normals/{m}/300/{t}") for t in (1, 2)}
    plain, lane, floor = (ms(f"plain_area_loop<PlainParts::{p}>/{m}") for p in ("none", "lane", "lane_and_check"))
    if plain and lane and floor:
        print(f"\narea (1 thread) / plain indexed area loop without the policy (reference): {area[1] / plain:.2f}; "
              f"the plain loop with the 1-norm lane of the vanishing test / the plain loop: {lane / plain:.2f}; "
              f"with the lane and the structure check on entry (the policy's floor) / the plain loop: "
              f"{floor / plain:.2f}; area / that floor: {area[1] / floor:.2f}")
    jet, cgal_jet = ms(f"vertex_normals<double>/{m}/5/1"), ms(f"peer/cgal_jet3/{m}")
    if jet and cgal_jet:
        print(f"\njet / angle vertex normals: {jet / angle[1]:.1f} (1 thread); CGAL jet fitting (degree 3, same "
              f"rings) / jet: {cgal_jet / jet:.1f}")
    fit_alone, gather_alone = ms(f"fit_parts/{m}/0"), ms(f"fit_parts/{m}/1")
    if jet and fit_alone and gather_alone:
        print(f"\nthe jet's parts (references) / angle: its fit alone over neighbourhoods made beforehand "
              f"{fit_alone / angle[1]:.1f}, its two-ring gather alone {gather_alone / angle[1]:.1f}, the rest (the "
              f"start, the bookkeeping) {(jet - fit_alone - gather_alone) / angle[1]:.1f}")
    plain_cubic, plain_quartic = ms(f"plain_height_fit/{m}/3"), ms(f"plain_height_fit/{m}/4")
    if jet and fit_alone and plain_cubic:
        print(f"\nthe plain textbook cubic fit over the same neighbourhoods (reference: outer products, Cholesky, no "
              f"policy) / angle: {plain_cubic / angle[1]:.1f}; the jet's fit alone / it: {fit_alone / plain_cubic:.2f}; "
              f"the whole jet / it: {jet / plain_cubic:.2f}")
    estimate = {w: ms(f"normal_errors/{m}/{i}/1") for i, w in ((2, "angle"), (5, "jet"))}
    automatic = ms(f"vertex_normals<double>/{m}/6/1")
    model_alone = ms(f"fit_parts/{m}/2")
    if estimate["angle"] and jet and model_alone:
        print(f"\nerror estimate (1 thread): of angle / angle: {estimate['angle'] / angle[1]:.0f}, of jet / jet: "
              f"{estimate['jet'] / jet:.1f}; auto / angle: {automatic / angle[1]:.0f}, auto / jet: {automatic / jet:.1f}; "
              f"the estimate's model fit alone (reference) / jet: {model_alone / jet:.2f}, / angle: "
              f"{model_alone / angle[1]:.0f}")
    if model_alone and plain_quartic and jet:
        print(f"\nthe plain textbook quartic fit over the same three-rings (reference) / jet: {plain_quartic / jet:.2f}; "
              f"the estimate's model fit alone / it: {model_alone / plain_quartic:.2f}")
    print(f"\nangle / area: {angle[1] / area[1]:.2f} (1 thread), {angle[2] / area[2]:.2f} (2); "
          f"corners (crease 30) / angle vertex normals: {corners[1] / angle[1]:.2f}, {corners[2] / angle[2]:.2f}")
    speedups = []
    for name, key in [("face normals", f"face_normals/{m}/{{}}")] + [
            (w, f"vertex_normals<double>/{m}/{i}/{{}}") for i, w in enumerate(weights)]:
        one, two = ms(key.format(1)), ms(key.format(2))
        if one and two: speedups.append(f"{name} {one / two:.2f}x")
    plain_two = ms(f"plain_area_loop_two_threads/{m}")
    if plain and plain_two:
        speedups.append(f"the plain indexed area loop (reference; each thread its own sums, so its bits depend on "
                        f"the thread count) {plain / plain_two:.2f}x")
    print(f"\n2 threads / 1 thread (faster by): {', '.join(speedups)}\n")
print("### File I/O, icosphere 655k (binary PLY with float positions, ASCII OBJ)\n")
print("Writes against a plain write of the same bytes (made beforehand, written in the same pieces, each "
      "piece's disk write started at once, fsync'd and renamed, as ours are): the system's share, which no writer "
      "can go below. OpenMesh does not fsync.\n")
print("| operation | ours ms | OpenMesh ms | speed-up | ours MB/s | reference ms | x reference |")
print("|---|---|---|---|---|---|---|")
copy = ms("copy_file_bytes/binary_ply")
for fmt in ("binary_ply", "ascii_obj"):
    a, b = runs.get(f"our_read/{fmt}/1"), runs.get(f"openmesh_read/{fmt}")
    if a and b:
        reference = f"{copy:.2f} (memcpy) | {a['real_time'] / copy:.0f}" if copy and fmt == "binary_ply" else " | "
        print(f"| read {fmt} | {a['real_time']:.1f} | {b['real_time']:.1f} | {b['real_time'] / a['real_time']:.1f}x "
              f"| {a['MB/s']:.0f} | {reference} |")
    two = runs.get(f"our_read/{fmt}/2")
    if a and b and two:
        print(f"| read {fmt}, 2 threads | {two['real_time']:.1f} | {b['real_time']:.1f} "
              f"| {b['real_time'] / two['real_time']:.1f}x | {two['MB/s']:.0f} | {a['real_time']:.1f} (1 thread) "
              f"| {two['real_time'] / a['real_time']:.2f} |")
for fmt in ("binary_ply", "ascii_obj"):
    a, b, plain = runs.get(f"our_write/{fmt}"), runs.get(f"openmesh_write/{fmt}"), runs.get(f"plain_write/{fmt}")
    if a and b and plain:
        print(f"| write {fmt} | {a['real_time']:.1f} | {b['real_time']:.1f} | {b['real_time'] / a['real_time']:.1f}x "
              f"| {a['MB/s']:.0f} | {plain['real_time']:.1f} (plain write, {plain['MB/s']:.0f} MB/s) "
              f"| {a['real_time'] / plain['real_time']:.2f} |")
PY
