#!/usr/bin/env bash
# Redraws every picture of docs/GUIDE.md (docs/images/) with the commands the guide shows, from a
# release build. Run from anywhere; the shared data is METROSY_SHARED or ../shared beside the
# workspace. Look at every picture afterwards.
#
#   cargo build --release --bin metrosy && scripts/guide_images.sh
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
shared=${METROSY_SHARED:-$root/../shared}
m="$root/target/release/metrosy --quiet"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
img="$root/docs/images"
S="$shared/meshes"

$m demo --out out --size 520x260 --spacing 0.035
cp out/demo.png "$img/demo.png"

printf '1 1\n8528 -2\n' > amphora_vector.sings
$m design "$S/amphora.obj" --spec amphora_vector.sings --out out/amphora_vector \
  --size 800x400 --spacing 0.03 --look-at 8528 --loops
cp out/amphora_vector/field.png "$img/amphora_vector.png"
printf '4 1\n8528 -8\n' > amphora_cross.sings
$m design "$S/amphora.obj" --spec amphora_cross.sings --out out/amphora_cross \
  --size 800x400 --spacing 0.03 --look-at 8528 --loops --refine
cp out/amphora_cross/field.png "$img/amphora_cross.png"

$m sample "$S/bunny.obj" --n 3 > bunny_3.sings
$m design "$S/bunny.obj" --spec bunny_3.sings --out out/bunny_3 --size 720x360 --spacing 0.03 --view 0,0,-1
cp out/bunny_3/field.png "$img/bunny_3.png"
$m sample "$S/bunny.obj" --n 4 > bunny_4.sings
$m design "$S/bunny.obj" --spec bunny_4.sings --out out/bunny_4 --size 800x400 --spacing 0.03 --view 0,0,-1
cp out/bunny_4/field.png "$img/bunny_4.png"

$m sample builtin:sphere --n 1 --k 2 > sphere_vector.sings
$m design builtin:sphere --spec sphere_vector.sings --out out/sphere_vector --size 800x400 --spacing 0.03 --look-at 3
cp out/sphere_vector/field.png "$img/sphere_vector.png"
printf '1 1\n347 2\n' > spot_vector.sings
$m design "$S/spot_low.obj" --spec spot_vector.sings --out out/spot_vector --size 800x400 --spacing 0.03 --view -1,0,0
cp out/spot_vector/field.png "$img/spot_vector.png"

printf '4 0\n' > none_4.sings
$m design "$S/cat_head.obj" --spec none_4.sings --out out/cat_aligned --align-boundary \
  --size 800x400 --spacing 0.03 --view 0,0,1
cp out/cat_aligned/field.png "$img/cat_aligned.png"
$m design "$S/cat_head.obj" --spec none_4.sings --out out/cat_free --size 800x400 --spacing 0.03 --view 0,0,1
cp out/cat_free/field.png "$img/cat_free.png"

$m design "$S/bunny.obj" --spec bunny_4.sings --out out/edit --size 800x400 --spacing 0.03 --view 0,0,-1
cp out/edit/field.png "$img/edit_before.png"
printf '{"orientation": [{"face": 1000, "direction": [1, 1, 0]}, {"face": 2500, "direction": [0, 1, 1]}]}' > edit.json
$m edit out/edit --constraints edit.json --size 800x400 --spacing 0.03 --view 0,0,-1
cp out/edit/edited/field.png "$img/edit_after.png"

$m design "$S/fertility_9k.obj" --auto-cones --out out/auto --size 1200x600
cp out/auto/field.png "$img/auto_cones_fertility.png"

printf '4 5\n49438 2\n11 2\n27512 2\n17367 1\n21017 1\n' > venus_5.sings
$m design "$S/venus_100k.obj" --spec venus_5.sings --refine --out out/venus
$m hatch out/venus/mesh.obj out/venus/field.rawfield --out out/venus_hatch --size 1200x600 --view -1,0,0 --up 0,0,1
cp out/venus_hatch/hatch.png "$img/hatch_venus.png"
printf '4 6\n661 2\n207 2\n355 1\n188 1\n144 1\n466 1\n' > bimba_6.sings
$m design "$S/bimba_1k.obj" --spec bimba_6.sings --out out/bimba6
$m hatch "$S/bimba_1k.obj" out/bimba6/field.rawfield --out out/bimba_before --size 1200x600 --view 0,0,-1
cp out/bimba_before/hatch.png "$img/hatch_bimba_before.png"
$m hatch "$S/bimba_1k.obj" out/bimba6/field.rawfield --out out/bimba_after --size 1200x600 --view 0,0,-1 \
  --follow-curvature
cp out/bimba_after/hatch.png "$img/hatch_bimba_after.png"
$m remesh "$S/spot_low.obj" --lattice quad --faces 1500 --out out/spot_quads
cp out/spot_quads/remesh.png "$img/remesh_spot_quads.png"
$m remesh "$S/amphora.obj" --lattice quad --faces 2000 --out out/amphora_quads
cp out/amphora_quads/remesh.png "$img/remesh_amphora_quads.png"
$m remesh "$S/amphora.obj" --lattice triangle --faces 3000 --out out/amphora_tris
cp out/amphora_tris/remesh.png "$img/remesh_amphora_triangles.png"

# Fig. 1 (c-d): the obelisk on bimba (pyramid on the head, prism on the bust).
printf '{"faces": [[56, 184, 620, 489], [56, 489, 77, 243], [243, 77, 296], [489, 620, 173, 77], [77, 173, 296], [620, 184, 235, 173], [173, 235, 296], [184, 56, 243, 235], [235, 243, 296]]}' > obelisk_bimba.json
$m remesh "$S/bimba_1k.obj" --polyhedron obelisk_bimba.json --faces 600 --out out/obelisk_bimba
cp out/obelisk_bimba/remesh.png "$img/obelisk_bimba_remesh.png"
cp out/obelisk_bimba/field.png "$img/obelisk_bimba_field.png"
cp out/obelisk_bimba/net.png "$img/obelisk_bimba_net.png"

# A genus-1 polycube-like P: the square-frame torus on bob split twice (the test picks the cones
# and writes the mesh and P.json into target/tmp).
(cd "$root" && METROSY_MESHES="$S" cargo test --release -q -p metrosy-remesh --test polyhedron_genus1 >/dev/null)
$m remesh "$root/target/tmp/frame_bob.obj" --polyhedron "$root/target/tmp/frame_bob.json" --size 0.1 --out out/frame_bob
cp out/frame_bob/remesh.png "$img/frame_bob_remesh.png"
cp out/frame_bob/field.png "$img/frame_bob_field.png"

$m knot builtin:plait-8x5 --out out/plait --size 900x600
cp out/plait/knot.png "$img/knot_plait.png"
$m knot builtin:cube-4 --out out/cube --size 1200x600 --view -1,-0.8,-0.6
cp out/cube/knot.png "$img/knot_cube.png"
$m knot builtin:torus-18x6 --out out/torus --size 1200x600 --view 0,-1,-1.6
cp out/torus/knot.png "$img/knot_torus.png"
$m knot builtin:torus-18x6 --walls every-3 --out out/torus_walls --size 1200x600 --view 0,-1,-1.6
cp out/torus_walls/knot.png "$img/knot_torus_walls.png"
# Figs. 1 (f) and 13 on the quad remeshes above: the plain plait and rings around the cones.
$m knot out/spot_quads/remesh.obj --width 0.2 --offset 0.13 --out out/knot_spot --size 820x650 --view 1,0,0 --front-only
cp out/knot_spot/knot.png "$img/knot_spot_plait.png"
$m knot out/spot_quads/remesh.obj --width 0.2 --offset 0.13 --walls rings-4 --out out/knot_spot_rings --size 820x650 --view 1,0,0 --front-only
cp out/knot_spot_rings/knot.png "$img/knot_spot_rings.png"
$m knot out/amphora_quads/remesh.obj --width 0.2 --offset 0.13 --out out/knot_amphora --size 500x620 --view 0,0,1 --front-only
cp out/knot_amphora/knot.png "$img/knot_amphora_plait.png"
$m knot out/amphora_quads/remesh.obj --width 0.2 --offset 0.13 --walls rings-4 --out out/knot_amphora_rings --size 500x620 --view 0,0,1 --front-only
cp out/knot_amphora_rings/knot.png "$img/knot_amphora_rings.png"
$m knot out/amphora_quads/remesh.obj --width 0.2 --offset 0.13 --walls rings-4 --out out/knot_amphora_detail --size 640x460 --view 0,0,1 \
  --front-only --zoom 3
cp out/knot_amphora_detail/knot.png "$img/knot_amphora_rings_detail.png"
echo "redrawn: $(ls "$img" | wc -l) pictures in docs/images"
