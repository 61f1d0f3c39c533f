#!/usr/bin/env bash
# End to end: `normals compute` (read + compute + write, allocation included) on 655k- and 2.6M-vertex binary
# PLY icospheres with float positions, beside `assimp export IN OUT -gsn` (Debian assimp-utils) on the same
# files: wall time (median of the runs) and peak resident memory of each process, as ratios.
# Usage: scripts/bench_end_to_end.sh [runs, default 3]
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
[ -x build/bin/normals ] || bash scripts/setup.sh
command -v assimp >/dev/null || { apt-get update -qq && apt-get install -y -qq assimp-utils >/dev/null; }
command -v python3 >/dev/null || { apt-get update -qq && apt-get install -y -qq python3 >/dev/null; }
files=build/bench-files
mkdir -p "$files"
for resolution in 1536 3072; do
  [ -s "$files/ico$resolution.ply" ] ||
    build/bin/normals generate sphere --tessellation ico --resolution "$resolution" --float-positions \
      -o "$files/ico$resolution.ply" --quiet
done
python3 - "$files" "$runs" <<'PY'
import os, statistics, subprocess, sys, time
files, runs = sys.argv[1], int(sys.argv[2])

def measure(command):
    """Wall seconds and peak RSS (MiB) of one run of command, its output discarded."""
    start = time.perf_counter()
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(process.pid, 0)
    elapsed = time.perf_counter() - start
    if status != 0:
        sys.exit(f"failed: {' '.join(command)}: {process.stderr.read().decode()}")
    return elapsed, usage.ru_maxrss / 1024

def header_counts(path):
    counts = {}
    with open(path, "rb") as f:
        for line in f:
            words = line.split()
            if words[:1] == [b"element"]: counts[words[1].decode()] = int(words[2])
            if words[:1] == [b"end_header"]: break
    return counts["vertex"], counts["face"]

print("end to end on binary PLY icospheres (float positions), median of %d runs" % runs)
print(f"{'vertices':>10}{'file MB':>9}{'ours ms':>9}{'ours MiB':>10}{'assimp ms':>11}{'assimp MiB':>12}"
      f"{'speed-up':>10}{'peak / (mesh+normals)':>23}")
for resolution in (1536, 3072):
    source = os.path.join(files, f"ico{resolution}.ply")
    vertices, faces = header_counts(source)
    ours = [measure(["build/bin/normals", "compute", source, "-o", os.path.join(files, "ours.ply"), "--quiet"])
            for _ in range(runs)]
    theirs = [measure(["assimp", "export", source, os.path.join(files, "assimp.ply"), "-gsn"]) for _ in range(runs)]
    t_ours, t_theirs = statistics.median(t for t, _ in ours), statistics.median(t for t, _ in theirs)
    m_ours, m_theirs = max(m for _, m in ours), max(m for _, m in theirs)
    # The mesh in memory (double positions, 32-bit indices and offsets) plus its vertex normals (double).
    in_memory = (vertices * 24 + faces * 3 * 4 + (faces + 1) * 4 + vertices * 24) / 2**20
    print(f"{vertices:>10}{os.path.getsize(source) / 1e6:>9.1f}{t_ours * 1e3:>9.0f}{m_ours:>10.0f}"
          f"{t_theirs * 1e3:>11.0f}{m_theirs:>12.0f}{t_theirs / t_ours:>9.1f}x{m_ours / in_memory:>22.2f}x")
PY
