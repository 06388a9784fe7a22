# Sourced by bench/figures.sh and bench/render_check.sh: the screen-space
# selections of issue 16's camera (eye 2.5 bounding radii along +z, 60
# degrees vertical field of view, 1024x768) for a mesh of the cache.
# screen_space_selections NAME MESH WORK: encodes MESH (defaults), decodes it
# in full to WORK/NAME.full.ply and, for P = 1 and 4 pixels, streams what
# `vdpm stream --pixel-error P` sends and decodes it to WORK/NAME.pP.ply;
# sets EYE and CENTRE and prints each stream's size.
screen_space_selections() {
  local name="$1" mesh="$2" work="$3" f="$3/$1" p
  build/examples/vdpm encode "$mesh" -o "$f.vdpm" >/dev/null 2>&1
  build/examples/vdpm decode "$f.vdpm" -o "$f.full.ply" >/dev/null
  read -r EYE CENTRE < <(node bench/render/render.mjs --eye "$f.full.ply" 0,0,1 2.5)
  for p in 1 4; do
    build/examples/vdpm stream "$f.vdpm" --eye "$EYE" --target "$CENTRE" --fov 60 --viewport 1024x768 \
      --pixel-error "$p" -o "$f.p$p.vdps" >/dev/null
    build/examples/vdpm decode "$f.p$p.vdps" -o "$f.p$p.ply" >/dev/null
    echo "$name ${p}px: $(stat -c %s "$f.p$p.vdps") bytes streamed, $(stat -c %s "$f.vdpm") in the file"
  done
}
