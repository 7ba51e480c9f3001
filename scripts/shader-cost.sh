#!/usr/bin/env bash
# Static cost of every surface fragment shader: ALU and texture instructions of the NIR that Mesa
# hands to llvmpipe (MESA_GLSL=dump,nir prints it at link time; the shader cache is disabled so that
# every program is compiled and printed). Writes docs/perf/shader-cost.json and
# docs/perf/shader-cost.md (override with --json FILE / --md FILE).
#
# llvmpipe runs both sides of every branch (masked SIMD lanes), so outside loops the static count
# is what each pixel pays; instructions inside loops are counted apart and multiplied by the
# loop's largest trip count for the per-pixel maxima (POM: N view layers and N/2 shadow steps).
# Needs mesotile-capture in MESOTILE_BUILD_DIR (default build/).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${MESOTILE_BUILD_DIR:-$root/build}
json=$root/docs/perf/shader-cost.json
md=$root/docs/perf/shader-cost.md
while [[ $# -gt 0 ]]; do
  case "$1" in
    --json) json=$2; shift 2 ;;
    --md) md=$2; shift 2 ;;
    *) echo "usage: scripts/shader-cost.sh [--json FILE] [--md FILE]" >&2; exit 2 ;;
  esac
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# One frame compiles every program of SurfaceRenderer (its constructor builds all nine).
MESA_SHADER_CACHE_DISABLE=true MESA_GLSL=dump,nir "$build/bin/mesotile-capture" --gltf "$root/assets/meshes/torus.glb" \
  --material "$root/materials/bricks.toml" --mode normal --size 64x64 --out "$tmp/frame.png" 2>"$tmp/nir.txt" >/dev/null  # Mesa prints to stderr
python3 - "$tmp/nir.txt" "$json" "$md" <<'EOF'
import json, re, sys
nir_path, json_path, md_path = sys.argv[1:4]
text = open(nir_path).read()
# Fragment shaders in link order: SurfaceRenderer's constructor (engine/render/src/surface_renderer.cpp).
programs = ["normal", "pom", "vdm", "reference", "vdm-compressed",
            "depth caster", "pom caster", "vdm caster", "vdm-compressed caster"]
shaders = re.split(r"^shader: ", text, flags=re.M)[1:]
fragments = [s for s in shaders if s.startswith("MESA_SHADER_FRAGMENT")]
if len(fragments) < len(programs):
    sys.exit(f"shader-cost: {len(fragments)} fragment shaders printed, expected {len(programs)} (is MESA_GLSL=nir supported?)")
TEX = re.compile(r"= \(\w+\)(tex|txl|txd|txb|txf|txf_ms|tg4|txs|lod|query_levels)\b")
ALU = re.compile(r"= (?!intrinsic|phi|undefined|load_const|\()([a-z][a-z0-9_]*) ")

def count(body):
    """Static ALU / tex counts outside loops, and per loop (in source order) its own counts and parent."""
    depth, loop_stack, loops = 0, [], []
    top = {"alu": 0, "tex": 0}
    for line in body.splitlines():
        s = line.strip()
        if s.startswith("loop {"):
            loops.append({"alu": 0, "tex": 0, "parent": loop_stack[-1][1] if loop_stack else None})
            loop_stack.append((depth, len(loops) - 1))
        if s.endswith("{"):
            depth += 1
        if s.startswith("}"):
            depth -= 1
            if loop_stack and loop_stack[-1][0] == depth:
                loop_stack.pop()
        target = loops[loop_stack[-1][1]] if loop_stack else top
        if TEX.search(s):
            target["tex"] += 1
        elif ALU.search(s):
            target["alu"] += 1
    return top, loops

# Largest trip count of each loop left in the NIR, in source order (the rest were unrolled):
# POM's view march N and shadow march N/2 (pom.frag); the compressed lookup's layer loop,
# ceil((rank + convex slices) / 4) = 2 for the default bricks table (rank 6 + 2 theta_max
# channels, vdm_lookup.glsl); the 3x3 PCF of shadow_visibility (outer, inner: 3 each) where
# Mesa did not unroll it.
LAYERS = 2
def trips(name, n_loops, steps):
    if name == "pom":
        t = [steps, steps // 2]
    elif name == "pom caster":
        t = [steps]
    elif name == "vdm-compressed":
        t = [LAYERS, LAYERS]
    elif name == "vdm-compressed caster":
        t = [LAYERS]
    else:
        t = []
    t += [3, 3] * ((n_loops - len(t)) // 2)  # the PCF pair
    if len(t) != n_loops:
        sys.exit(f"shader-cost: {name}: {n_loops} loops in the NIR, trip counts known for {len(t)}")
    return t

def maxima(name, top, loops, steps):
    t = trips(name, len(loops), steps)
    alu, tex = top["alu"], top["tex"]
    for k, loop in enumerate(loops):
        m, p = t[k], loop["parent"]
        while p is not None:
            m *= t[p]
            p = loops[p]["parent"]
        alu += loop["alu"] * m
        tex += loop["tex"] * m
    return alu, tex

rows = []
for name, body in zip(programs, fragments):
    top, loops = count(body)
    variants = [(f"{name.replace('pom', f'pom-{n}')}", n) for n in (16, 32, 64)] if name.startswith("pom") else [(name, None)]
    for label, n in variants:
        alu, tex = maxima(name, top, loops, n)
        rows.append({"program": label, "static_alu": top["alu"], "static_tex": top["tex"],
                     "loops": [{"alu": l["alu"], "tex": l["tex"], "max_trips": t}
                               for l, t in zip(loops, trips(name, len(loops), n))],
                     "per_pixel_max_alu": alu, "per_pixel_max_tex": tex})
with open(json_path, "w") as f:
    json.dump({"source": "MESA_GLSL=nir (Mesa NIR at link time, llvmpipe), scripts/shader-cost.sh",
               "shaders": rows}, f, indent=1)
    f.write("\n")
with open(md_path, "w") as f:
    f.write("# Fragment shader cost (scripts/shader-cost.sh)\n\n")
    f.write("NIR instructions as Mesa hands them to llvmpipe. llvmpipe executes both sides of every branch\n")
    f.write("(masked SIMD lanes), so outside loops the static count is the per-pixel cost; loop bodies\n")
    f.write("(POM) are multiplied by their largest trip count (N view layers, N/2 shadow steps).\n\n")
    f.write("| program | static ALU | static tex | loop bodies (ALU / tex x most trips; nested loops multiply) | per-pixel max ALU | per-pixel max tex |\n")
    f.write("|---|---|---|---|---|---|\n")
    for r in rows:
        lp = ", ".join(f"{l['alu']} / {l['tex']} x{l['max_trips']}" for l in r["loops"]) or "-"
        f.write(f"| {r['program']} | {r['static_alu']} | {r['static_tex']} | {lp} | {r['per_pixel_max_alu']} | {r['per_pixel_max_tex']} |\n")
print(open(md_path).read())
EOF
