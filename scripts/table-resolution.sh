#!/usr/bin/env bash
# VDM table resolution and refinement by measurement (issue 13, docs/VDM.md "Resolution and
# refinement, measured"): the shipped fidelity cases (meshes, materials and views of
# render/fidelity.cpp) rendered in vdm with the shipped materials re-baked at every table size of
# TEXELS x POLAR x CURVATURES and each refine_steps of STEPS, against the `reference` mode, with
# pom-16 and pom-32 beside: mean colour error (whole, interior, rim; 8-bit levels) and mask IoU over
# the cases, one row per run, as a markdown table (stdout and --out).
# The reference and pom are captured once per case; every table size bakes once (its own atlas
# cache); the variants change only their copies of the materials (MESOTILE_MATERIAL_DIR is not
# needed: mesotile-capture takes --material).
# Usage: scripts/table-resolution.sh [--texels "32 64 128"] [--polar "8 16"] [--curvatures "5 9"]
#          [--steps "0 4"] [--cases REGEX] [--size 320x240] [--msaa 4] [--truth MODE] [--out FILE.md] [--keep DIR]
# --truth: what the renders are measured against (default `reference`, real displaced geometry;
# e.g. pom-256: the exact first hit of the bilinear height field along the straight ray, for the
# interior, where a reference mesh does not resolve the map's steep edges).
# e.g. the refinement curve at the default table: --texels 64 --polar 8 --curvatures 5 --steps "0 1 2 4 8"
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${MESOTILE_BUILD_DIR:-$root/build}
texels="32 64 128" polar="8 16" curvatures="5 9" steps="0 4" cases_re="." size=320x240 msaa=4 out="" keep="" truth=reference
while [[ $# -gt 0 ]]; do
  case "$1" in
    --texels) texels=$2; shift 2 ;;
    --polar) polar=$2; shift 2 ;;
    --curvatures) curvatures=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --cases) cases_re=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --msaa) msaa=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --keep) keep=$2; shift 2 ;;
    --truth) truth=$2; shift 2 ;;
    *) echo "table-resolution: unknown argument '$1' (see the usage at the top of $0)" >&2; exit 2 ;;
  esac
done
capture=$build/bin/mesotile-capture compare=$build/bin/mesotile-compare
for tool in "$capture" "$compare"; do
  [[ -x "$tool" ]] || { echo "table-resolution: $tool is missing: build mesotile-capture and mesotile-compare" >&2; exit 1; }
done
if [[ -n "$keep" ]]; then work=$keep; mkdir -p "$work"; else work=$(mktemp -d); trap 'rm -rf "$work"' EXIT; fi

# The cases of render::default_fidelity_cases(): material mesh; front (azimuth 30, elevation 25,
# 2.4 bounding-sphere radii) and grazing (75, 3, 2.2); light from 45, 45.
cases=()
for pair in "bricks uv_sphere" "weave torus" "rivets rounded_box" "pebbles genus2" "bricks torus_knot" "rivets capsule"; do
  for view in front grazing; do
    set -- $pair
    name="$1-$2-$view"
    [[ "$name" =~ $cases_re ]] && cases+=("$1 $2 $view")
  done
done
[[ ${#cases[@]} -gt 0 ]] || { echo "table-resolution: no case matches '$cases_re'" >&2; exit 1; }

# Bounding-sphere radius of a generated mesh (half its box diagonal, from the glTF POSITION bounds).
radius() {
  python3 - "$1" <<'EOF'
import json, struct, sys
b = open(sys.argv[1], "rb").read()
j = json.loads(b[20:20 + struct.unpack_from("<I", b, 12)[0]])
acc = [j["accessors"][p["attributes"]["POSITION"]] for m in j["meshes"] for p in m["primitives"]]
lo = [min(a["min"][i] for a in acc) for i in range(3)]
hi = [max(a["max"][i] for a in acc) for i in range(3)]
print(0.5 * sum((h - l) ** 2 for h, l in zip(hi, lo)) ** 0.5)
EOF
}

# A copy of the shipped materials with [bake] texels/polar_angles/curvatures and
# [features] refine_steps set (keys added to an existing section, or the section appended).
materials() {  # DIR TEXELS POLAR CURVATURES STEPS
  mkdir -p "$1/materials"
  ln -sfn "$root/assets" "$1/assets"
  python3 - "$root/materials" "$1/materials" "$2" "$3" "$4" "$5" <<'EOF'
import pathlib, re, sys
src, dst, texels, polar, curv, steps = sys.argv[1:]
want = {"bake": {"texels": texels, "polar_angles": polar, "curvatures": curv}, "features": {"refine_steps": steps}}
for f in pathlib.Path(src).glob("*.toml"):
    lines = f.read_text().splitlines()
    for section, keys in want.items():
        header = next((i for i, l in enumerate(lines) if re.fullmatch(r"\s*\[" + section + r"\]\s*(#.*)?", l)), None)
        body = [f"{k} = {v}" for k, v in keys.items()]
        lines = lines[:header + 1] + body + lines[header + 1:] if header is not None else lines + ["", f"[{section}]"] + body
    (pathlib.Path(dst) / f.name).write_text("\n".join(lines) + "\n")
EOF
}

shoot() {  # MATERIAL_FILE ATLAS_DIR MODE OUT_STEM  (uses $mesh $orbit)
  MESOTILE_ATLAS_DIR=$2 "$capture" --gltf "$root/assets/meshes/$mesh.glb" --material "$1" --mode "$3" --orbit "$orbit" \
    --light 45,45 --size "$size" --msaa "$msaa" --out "$4.png" --mask "$4.mask.png" >/dev/null 2>"$4.log" ||
    { cat "$4.log" >&2; exit 1; }
}

metrics() {  # A_STEM B_STEM -> one JSON line
  "$compare" "$1.png" "$2.png" --mask-a "$1.mask.png" --mask-b "$2.mask.png" --json
}

results=$work/results.jsonl
: >"$results"
materials "$work/shipped" 64 8 5 0  # for reference and pom (no VDM key changes them)
for c in "${cases[@]}"; do
  set -- $c
  material=$1 mesh=$2 view=$3 name="$1-$2-$3"
  r=$(radius "$root/assets/meshes/$mesh.glb")
  if [[ $view == front ]]; then orbit=$(python3 -c "print(f'30,25,{2.4 * $r}')"); else orbit=$(python3 -c "print(f'75,3,{2.2 * $r}')"); fi
  mkdir -p "$work/$name"
  for mode in $truth pom-16 pom-32; do
    [[ -f "$work/$name/$mode.png" ]] || shoot "$work/shipped/materials/$material.toml" "$work/atlas-64-8-5" "$mode" "$work/$name/$mode"
  done
  for mode in pom-16 pom-32; do
    echo "{\"case\": \"$name\", \"variant\": \"$mode\", \"metrics\": $(metrics "$work/$name/$mode" "$work/$name/$truth")}" >>"$results"
  done
  for t in $texels; do for p in $polar; do for k in $curvatures; do for s in $steps; do
    variant="vdm t$t p$p c$k r$s"
    dir="$work/mat-$t-$p-$k-$s"
    [[ -d "$dir" ]] || materials "$dir" "$t" "$p" "$k" "$s"
    stem="$work/$name/vdm-$t-$p-$k-$s"
    [[ -f "$stem.png" ]] || shoot "$dir/materials/$material.toml" "$work/atlas-$t-$p-$k" vdm "$stem"
    echo "{\"case\": \"$name\", \"variant\": \"$variant\", \"metrics\": $(metrics "$stem" "$work/$name/$truth")}" >>"$results"
    echo "table-resolution: $name $variant" >&2
  done; done; done; done
done

# Memory of each table size: the raw atlas (RG16F, 4 bytes a texel, 2-texel gutters, level 0 and
# its one mip level: docs/RENDERING.md) for a square map, over every azimuth (16).
python3 - "$results" "$out" "$texels" "$polar" "$curvatures" <<'EOF'
import json, sys, collections
path, out = sys.argv[1], sys.argv[2]
rows = [json.loads(l) for l in open(path)]
by = collections.OrderedDict()
for r in rows:
    by.setdefault(r["variant"], []).append(r["metrics"])
def mean(ms, key, scale=1.0, digits=2):
    v = [m[key] for m in ms if key in m]
    return f"{sum(v) / len(v) * scale:.{digits}f}" if v else ""
def worst_ratio(variant, key):  # the largest vdm / pom-32 ratio over the cases
    if variant.startswith("pom") or key not in by[variant][0]:
        return ""
    return f"{max(a[key] / max(b[key], 1e-9) for a, b in zip(by[variant], by['pom-32'])):.2f}"
def memory(variant):
    if variant.startswith("pom"):
        return ""
    t, p, c = (int(x[1:]) for x in variant.split()[1:4])
    level0 = (t + 4) * (t + 4) * 4 * p * 16 * c
    level1 = (t // 2 + 2) * (t // 2 + 2) * 4 * p * 16 * c
    return f"{(level0 + level1) / 2**20:.1f}"
n = len(next(iter(by.values())))
lines = [f"{n} cases; colour error in 8-bit levels (mean over the cases), IoU mean; 'worst / pom-32' = the largest ratio over the cases",
         "", "| variant | colour error | interior | rim | IoU | worst / pom-32 interior | worst / pom-32 rim | raw atlas MiB |",
         "|---|---|---|---|---|---|---|---|"]
for v, ms in by.items():
    lines.append(f"| {v} | {mean(ms, 'mean_color_error', 255)} | {mean(ms, 'interior_color_error', 255)} | "
                 f"{mean(ms, 'rim_color_error', 255)} | {mean(ms, 'mask_iou', 1.0, 4)} | {worst_ratio(v, 'interior_color_error')} | "
                 f"{worst_ratio(v, 'rim_color_error')} | {memory(v)} |")
text = "\n".join(lines) + "\n"
print(text, end="")
if out:
    open(out + ".tmp", "w").write(text)
    __import__("os").replace(out + ".tmp", out)
EOF
