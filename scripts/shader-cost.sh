#!/usr/bin/env bash
# Static cost of every surface fragment shader: ALU and texture instructions of the NIR that Mesa
# hands to llvmpipe (MESA_GLSL=dump,nir prints it at link time; the shader cache is disabled so that
# every program is compiled and printed). Writes docs/perf/shader-cost.json and
# docs/perf/shader-cost.md (override with --json FILE / --md FILE).
#
# llvmpipe runs both sides of every branch (masked SIMD lanes), so outside loops the static count
# is what each pixel pays; instructions inside loops are counted apart and multiplied by the
# loop's largest trip count for the per-pixel maxima. Every loop left in the NIR is named and
# given its trip count below (PROGRAMS); the script stops with a message when the number of
# fragment programs, or a program's loops (count, nesting, texture fetches per body), are not the
# ones listed: a shader or SurfaceRenderer change then needs this table updated, not a stale cost.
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
# One frame compiles every program of SurfaceRenderer (its constructor builds all twelve).
[[ -x "$build/bin/mesotile-capture" ]] || { echo "shader-cost: no $build/bin/mesotile-capture (set MESOTILE_BUILD_DIR)" >&2; exit 1; }
if ! MESA_SHADER_CACHE_DISABLE=true MESA_GLSL=dump,nir "$build/bin/mesotile-capture" --gltf "$root/assets/meshes/torus.glb" \
  --material "$root/materials/bricks.toml" --mode normal --size 64x64 --out "$tmp/frame.png" 2>"$tmp/nir.txt" >/dev/null; then  # Mesa prints to stderr
  echo "shader-cost: mesotile-capture failed; the end of its stderr:" >&2
  grep -v '^[[:space:]]' "$tmp/nir.txt" | tail -n 20 >&2
  exit 1
fi
python3 - "$tmp/nir.txt" "$json" "$md" <<'EOF'
import json, re, sys
nir_path, json_path, md_path = sys.argv[1:4]
text = open(nir_path).read()

# Trip counts of the loops bounded by a uniform: the shipped materials set none of these, so the
# defaults hold. refine_steps: features.refine_steps = 2 (material.cpp, docs/MATERIALS.md; the
# table-alone program MT_VDM_TABLE_ONLY is drawn only at 0). POM: N = 16, 32, 64 view layers
# (SurfaceParams::pom_steps, 32 by default; the rows pom-N) and its self-shadow march
# for (zs = z - dz; zs > 0; zs -= dz) with dz = z / (N/2): at most N/2 steps with rounding;
# bisection u_surface_debug.w = pom_refine_steps = 0 (as engines ship POM; only
# mesotile-fidelity's "exact" sets 8). MT_SILHOUETTE_STEPS = 8 (vdm.frag; 0 where no miss is
# possible, so 8 only near outlines). The compressed lookup's layer loop: ceil((rank + convex
# slices) / 4) = 2 (GpuMaterial's rank 8 - convex, 16-bit weights: 2 RGBA layers, 6 fetches).
# The shadow map's 3x3 PCF (surface_common.glsl), where Mesa left it a loop: 3 x 3. The tile
# view's cone loop (tile_view.glsl): u_cone_count, 0 outside the tile debug view (up to
# MT_MAX_CONES = 64 there), so 0 here.
REFINE_STEPS, SILHOUETTE_STEPS, LAYERS, POM_BISECTIONS, CONES = 2, 8, 2, 0, 0
PCF = [("pcf rows", 0, None, lambda n: 3), ("pcf columns", 1, "pcf rows", lambda n: 3)]
CONE = [("tile-view cones", 0, None, lambda n: CONES)]

def vdm_loops(refine, compressed, caster):
    """Loops of vdm.frag in NIR (source) order: name, texture fetches per body, parent, trips."""
    layers = [("compressed layers", 3, None, lambda n: LAYERS)] if compressed else []
    out = list(layers)
    if not caster:  # MT_SHADOW_PASS: silhouette_steps = 0 at compile time, the loop is removed
        out.append(("silhouette", 1, None, lambda n: SILHOUETTE_STEPS if refine else 0))
    out.append(("refine hit", 1, None, lambda n: refine))
    if caster:
        return out
    out += [("light " + l[0], l[1], l[2], l[3]) for l in layers]
    out.append(("refine shadow", 1, None, lambda n: refine))
    return out + CONE + PCF

# Fragment programs in link order: SurfaceRenderer's constructor (engine/render/src/surface_renderer.cpp),
# each with its loops as they are left in the NIR. pom's N is the row's.
PROGRAMS = [
    ("normal", CONE),
    ("pom", [("view march", 1, None, lambda n: n), ("bisection", 1, None, lambda n: POM_BISECTIONS),
             ("shadow march", 1, None, lambda n: n // 2)] + CONE),
    ("vdm", vdm_loops(REFINE_STEPS, False, False)),
    ("vdm table-only", vdm_loops(0, False, False)),
    ("reference", CONE),
    ("vdm-compressed", vdm_loops(REFINE_STEPS, True, False)),
    ("depth caster", []),
    ("pom caster", [("view march", 1, None, lambda n: n), ("bisection", 1, None, lambda n: POM_BISECTIONS)]),
    ("vdm caster", vdm_loops(REFINE_STEPS, False, True)),
    ("vdm-compressed caster", vdm_loops(REFINE_STEPS, True, True)),
    ("reference tessellated", CONE),
    ("reference tessellated caster", []),
]
shaders = re.split(r"^shader: ", text, flags=re.M)[1:]
fragments = [s for s in shaders if s.startswith("MESA_SHADER_FRAGMENT")]
if len(fragments) != len(PROGRAMS):
    sys.exit(f"shader-cost: {len(fragments)} fragment shaders printed, expected {len(PROGRAMS)} "
             f"({', '.join(p[0] for p in PROGRAMS)}): SurfaceRenderer's programs changed, or MESA_GLSL=nir "
             "printed nothing; update PROGRAMS in scripts/shader-cost.sh from surface_renderer.cpp")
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

def check(name, loops, expected):
    """The NIR's loops must be the listed ones: count, nesting and fetches per body."""
    names = [e[0] for e in expected]
    found = [(l["tex"], l["parent"]) for l in loops]
    want = [(e[1], names.index(e[2]) if e[2] else None) for e in expected]
    if found != want:
        sys.exit(f"shader-cost: {name}: the NIR has {len(loops)} loops (fetches per body, parent) {found}, "
                 f"expected {len(expected)} {list(zip(names, want))}: update PROGRAMS in scripts/shader-cost.sh")

rows = []
for (name, expected), body in zip(PROGRAMS, fragments):
    top, loops = count(body)
    check(name, loops, expected)
    variants = [(name.replace("pom", f"pom-{n}"), n) for n in (16, 32, 64)] if name.startswith("pom") else [(name, None)]
    for label, n in variants:
        trips = [e[3](n) for e in expected]
        alu, tex = top["alu"], top["tex"]
        for k, loop in enumerate(loops):
            m, p = trips[k], loop["parent"]
            while p is not None:
                m *= trips[p]
                p = loops[p]["parent"]
            alu += loop["alu"] * m
            tex += loop["tex"] * m
        rows.append({"program": label, "static_alu": top["alu"], "static_tex": top["tex"],
                     "loops": [{"loop": e[0], "alu": l["alu"], "tex": l["tex"], "max_trips": t}
                               for e, l, t in zip(expected, loops, trips)],
                     "per_pixel_max_alu": alu, "per_pixel_max_tex": tex})
with open(json_path, "w") as f:
    json.dump({"source": "MESA_GLSL=nir (Mesa NIR at link time, llvmpipe), scripts/shader-cost.sh",
               "trip_counts": {"refine_steps": REFINE_STEPS, "silhouette_steps": SILHOUETTE_STEPS,
                               "compressed_layers": LAYERS, "pom_bisections": POM_BISECTIONS,
                               "tile_view_cones": CONES, "pcf": "3 x 3"},
               "shaders": rows}, f, indent=1)
    f.write("\n")
with open(md_path, "w") as f:
    f.write("# Fragment shader cost (scripts/shader-cost.sh)\n\n")
    f.write("NIR instructions as Mesa hands them to llvmpipe. llvmpipe executes both sides of every branch\n")
    f.write("(masked SIMD lanes), so outside loops the static count is the per-pixel cost; loop bodies are\n")
    f.write("multiplied by their largest trip count (nested loops multiply). Trip counts of the loops bounded\n")
    f.write("by a uniform are the defaults (the shipped materials set none): vdm `features.refine_steps` = 2\n")
    f.write("(refine hit, refine shadow; the silhouette march MT_SILHOUETTE_STEPS = 8 near outlines only, 0\n")
    f.write("without refinement); `vdm table-only` is the program drawn at refine_steps 0, so its loops run 0\n")
    f.write("times; POM N view layers (rows pom-N), N/2 shadow steps, 0 bisection steps (mesotile-fidelity's\n")
    f.write("\"exact\" alone sets 8); the compressed lookup's 2 layers (rank 8 - convex slices, 16-bit W);\n")
    f.write("the shadow map's 3x3 PCF where Mesa left it a loop; the tile view's cone loop 0 (it runs only in\n")
    f.write("the tile debug view, up to 64 cones).\n\n")
    f.write("| program | static ALU | static tex | loop bodies (ALU / tex x most trips) | per-pixel max ALU | per-pixel max tex |\n")
    f.write("|---|---|---|---|---|---|\n")
    for r in rows:
        lp = ", ".join(f"{l['loop']} {l['alu']} / {l['tex']} x{l['max_trips']}" for l in r["loops"]) or "-"
        f.write(f"| {r['program']} | {r['static_alu']} | {r['static_tex']} | {lp} | {r['per_pixel_max_alu']} | {r['per_pixel_max_tex']} |\n")
print(open(md_path).read())
EOF
