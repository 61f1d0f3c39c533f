#!/usr/bin/env bash
# End to end: `normals compute` (read + compute + write, allocation included) beside the tools people use on
# the same files: `assimp export IN OUT -gsn` (Debian assimp-utils) and Open3D 0.16 (Debian python3-open3d:
# read_triangle_mesh + compute_vertex_normals + write_triangle_mesh, run by /usr/bin/python3; shown with and
# without the ~1 s its import takes). Files: 655k- and 2.6M-vertex binary PLY icospheres with float positions,
# the 2.6M one also as OBJ in and out, and the largest mesh of Debian's CGAL data (refined_elephant.off).
# Prints wall time (median of the runs) and peak resident memory of each process, as ratios within the run,
# and our --crease 30 run against our vertex-normal run on the same file; 'net peak' is our peak less our
# peak on a tetrahedron in the same format, over the mesh. Every tool writes a new file: the
# previous run's output is removed before the clock starts, since freeing its pages (the kernel's work, the
# same for every tool, ~40 ms for the 2.6M PLY's 130 MB here) is no part of the job; our run replacing its own
# output is shown beside ("replacing").
# Usage: scripts/bench_end_to_end.sh [runs, default 3]
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
[ -x build/bin/normals ] || bash scripts/setup.sh
need=()
command -v assimp >/dev/null || need+=(assimp-utils)
command -v python3 >/dev/null || need+=(python3)
/usr/bin/python3 -c "import open3d" 2>/dev/null || need+=(python3-open3d)
((${#need[@]} == 0)) || { apt-get update -qq && apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null; }
files=build/bench-files
mkdir -p "$files"
for resolution in 1536 3072; do
  [ -s "$files/ico$resolution.ply" ] ||
    build/bin/normals generate sphere --tessellation ico --resolution "$resolution" --float-positions \
      -o "$files/ico$resolution.ply" --quiet
done
[ -s "$files/ico3072.obj" ] || build/bin/normals compute "$files/ico3072.ply" -o "$files/ico3072.obj" --quiet
elephant=$(find build/cgal-data -name refined_elephant.off | head -1)
python3 - "$files" "$runs" "$elephant" <<'PY'
import os, statistics, subprocess, sys, time
files, runs, elephant = sys.argv[1], int(sys.argv[2]), sys.argv[3]

def measure(command, output, replace=False):
    """Wall seconds and peak RSS (MiB) of one run of command writing output, its standard output discarded.
    output is removed first unless replace; the dirty pages earlier runs left are written out, so that a
    run's own fsync (ours does one; the peers do not) does not wait for another's output."""
    if not replace and os.path.exists(output):
        os.remove(output)
    os.sync()
    start = time.perf_counter()
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(process.pid, 0)
    elapsed = time.perf_counter() - start
    if status != 0:
        sys.exit(f"failed: {' '.join(command)}: {process.stderr.read().decode()}")
    return elapsed, usage.ru_maxrss / 1024

def median_run(command, output, replace=False):
    results = [measure(command, output, replace) for _ in range(runs)]
    return statistics.median(t for t, _ in results), max(m for _, m in results)

def counts(path):
    """Vertices and triangles, from a PLY header or by counting OBJ/OFF lines."""
    with open(path, "rb") as f:
        if path.endswith(".ply"):
            c = {}
            for line in f:
                words = line.split()
                if words[:1] == [b"element"]: c[words[1].decode()] = int(words[2])
                if words[:1] == [b"end_header"]: return c["vertex"], c["face"]
        if path.endswith(".off"):
            f.readline()
            v, t, _ = f.readline().split()
            return int(v), int(t)
        v = t = 0
        for line in f:
            v += line.startswith(b"v ")
            t += line.startswith(b"f ")
        return v, t

open3d = ("import open3d as o3d, sys; m = o3d.io.read_triangle_mesh(sys.argv[1]); m.compute_vertex_normals(); "
          "o3d.io.write_triangle_mesh(sys.argv[2], m)")
import_only = median_run(["/usr/bin/python3", "-c", "import open3d"], os.devnull, replace=True)[0]
print(f"end to end, median of {runs} runs; Open3D's import alone {import_only * 1e3:.0f} ms (subtracted in 'net')\n")
# A tetrahedron in each input format: our program's peak on it is what any run of it holds whatever the mesh
# (its code, its libraries, its threads), subtracted in 'net peak'.
tiny = os.path.join(files, "tetrahedron")
with open(tiny + ".off", "w") as f:
    f.write("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")
for ext in (".ply", ".obj"):
    subprocess.run(["build/bin/normals", "compute", tiny + ".off", "-o", tiny + ext, "--quiet"], check=True)
print(f"{'file':<28}{'vertices':>10}{'MB':>7}{'ours ms':>9}{'MiB':>6}{'crease 30':>10}{'assimp':>9}{'x':>6}"
      f"{'Open3D':>8}{'x':>6}{'net x':>7}{'peak/mesh':>11}{'net peak':>10}{'replacing':>11}")
cases = [(f"ico1536.ply", os.path.join(files, "ico1536.ply"), ".ply"),
         (f"ico3072.ply", os.path.join(files, "ico3072.ply"), ".ply"),
         (f"ico3072.obj -> .obj", os.path.join(files, "ico3072.obj"), ".obj"),
         (os.path.basename(elephant) + " -> .ply", elephant, ".ply")]
for label, source, ext in cases:
    vertices, faces = counts(source)
    out = lambda who: os.path.join(files, who + ext)
    ours = ["build/bin/normals", "compute", source, "-o", out("ours"), "--quiet"]
    t_ours, m_ours = median_run(ours, out("ours"))
    _, m_tiny = median_run(["build/bin/normals", "compute", tiny + os.path.splitext(source)[1], "-o",
                            out("ours_tiny"), "--quiet"], out("ours_tiny"))
    t_replacing, _ = median_run(ours, out("ours"), replace=True)
    t_crease, _ = median_run(["build/bin/normals", "compute", source, "-o", out("ours_crease"), "--crease", "30",
                              "--quiet"], out("ours_crease"))
    t_assimp, _ = median_run(["assimp", "export", source, out("assimp"), "-gsn"], out("assimp"))
    t_open3d, _ = median_run(["/usr/bin/python3", "-c", open3d, source, out("open3d")], out("open3d"))
    # The mesh in memory (double positions, 32-bit indices and offsets) plus its vertex normals (double).
    in_memory = (vertices * 24 + faces * 3 * 4 + (faces + 1) * 4 + vertices * 24) / 2**20
    print(f"{label:<28}{vertices:>10}{os.path.getsize(source) / 1e6:>7.1f}{t_ours * 1e3:>9.0f}{m_ours:>6.0f}"
          f"{t_crease / t_ours:>9.2f}x{t_assimp * 1e3:>9.0f}{t_assimp / t_ours:>5.1f}x{t_open3d * 1e3:>8.0f}"
          f"{t_open3d / t_ours:>5.1f}x{(t_open3d - import_only) / t_ours:>6.1f}x{m_ours / in_memory:>10.2f}x"
          f"{(m_ours - m_tiny) / in_memory:>9.2f}x{t_replacing * 1e3:>8.0f} ms")
PY
