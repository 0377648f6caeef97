#!/usr/bin/env bash
# libOSMesa (and libLLVM behind it) is loaded only when a frame is drawn
# (render/gl_context.cc dlopens it), never at a fathom start:
#  1. no ELF file the build made (the CLI, the plugins, the Python module, the
#     tests) has libOSMesa as a NEEDED entry (readelf -d), and the CLI's whole
#     dependency tree (ldd) holds no libOSMesa, libLLVM or libglapi;
#  2. `fathom run` and `fathom plot` do not load it (LD_DEBUG=files lists every
#     object the loader maps, dlopen too); `fathom render` does (the check of 2 can fail);
#  3. a libOSMesa that cannot be loaded (not an ELF file) or is not OSMesa (a
#     library without its functions) is an error naming the file and the
#     loader's reason, exit 2, before anything is written.
# Env: FATHOM_EXE (build/bin/fathom), FATHOM_BUILD (build tree), SRC (source tree),
#      OSMESA_SONAME (the soname render/CMakeLists.txt read, e.g. libOSMesa.so.8).
set -u
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
fathom=$FATHOM_EXE
world="$SRC/worlds/default.world"

# 1. Link time.
n=0
while IFS= read -r -d '' f; do
  head -c 4 "$f" | grep -q $'^\x7fELF' || continue
  n=$((n + 1))
  needed=$(readelf -d "$f" 2>/dev/null | grep '(NEEDED)')
  if grep -qi 'osmesa\|libLLVM\|libglapi' <<<"$needed"; then fail "$f needs: $(grep -i 'osmesa\|llvm\|glapi' <<<"$needed")"; fi
done < <(find "$FATHOM_BUILD/bin" "$FATHOM_BUILD/plugins" "$FATHOM_BUILD/python" -type f \( -perm -u+x -o -name '*.so' \) -print0 2>/dev/null)
[ "$n" -ge 2 ] || fail "found only $n ELF files in $FATHOM_BUILD/bin, plugins, python"
readelf -d "$fathom" | grep -q '(NEEDED).*libstdc++' || fail "readelf -d shows no NEEDED entries of $fathom"
deps=$(ldd "$fathom") || fail "ldd $fathom"
grep -q 'libBullet' <<<"$deps" || fail "ldd $fathom lists no libBullet: $deps"
if grep -i -E 'osmesa|llvm|glapi' <<<"$deps"; then fail "ldd $fathom: the CLI loads OSMesa or LLVM at its start"; fi
echo "ok: $n ELF files, none needs libOSMesa; ldd fathom: no OSMesa, LLVM, glapi"

# 2. Run time: which objects the loader maps.
loaded() { LD_DEBUG=files LD_DEBUG_OUTPUT="$tmp/ld.$1" "${@:2}" >"$tmp/$1.out" 2>"$tmp/$1.err"; }
maps_osmesa() { cat "$tmp/ld.$1".* 2>/dev/null | grep -E 'file=[^ ]*(libOSMesa|libLLVM)' | grep -q 'generating link map\|calling init'; }
loaded run "$fathom" run "$world" --duration 0.5 --out "$tmp/run" --quiet || fail "fathom run: $(cat "$tmp/run.err")"
grep -q 'file=' "$tmp"/ld.run.* || fail "LD_DEBUG=files wrote nothing for fathom run"
if maps_osmesa run; then fail "fathom run loaded libOSMesa/libLLVM"; fi
loaded plot "$fathom" plot "$tmp/run" --out "$tmp/plots" || fail "fathom plot: $(cat "$tmp/plot.err")"
ls "$tmp"/plots/*.png >/dev/null 2>&1 || fail "fathom plot wrote no PNG"
if maps_osmesa plot; then fail "fathom plot loaded libOSMesa/libLLVM"; fi
loaded render "$fathom" render "$world" --duration 0.25 --fps 4 --size 64x64 --no-video --out "$tmp/render" --quiet ||
  fail "fathom render: $(cat "$tmp/render.err")"
test -f "$tmp/render/frames/frame_00000.png" || fail "fathom render wrote no frame"
maps_osmesa render || fail "fathom render drew a frame without loading libOSMesa (LD_DEBUG=files saw no libOSMesa)"
echo "ok: run and plot do not load libOSMesa, render does"

# 3. A libOSMesa that cannot be used: found first through LD_LIBRARY_PATH.
soname=$OSMESA_SONAME
grep -q "file=$soname .*dynamically loaded by" "$tmp"/ld.render.* || fail "render did not dlopen $soname"
bad() {  # NAME EXPECTED-TEXT...
  local name=$1; shift
  LD_LIBRARY_PATH="$tmp/$name" "$fathom" render "$world" --duration 0.25 --fps 4 --size 64x64 --no-video \
    --out "$tmp/out_$name" --quiet >"$tmp/$name.out" 2>"$tmp/$name.err"
  local rc=$?
  [ "$rc" -eq 2 ] || fail "$name: exit $rc, expected 2: $(cat "$tmp/$name.err")"
  for text in "$@"; do grep -qF -- "$text" "$tmp/$name.err" || fail "$name: message lacks '$text': $(cat "$tmp/$name.err")"; done
  [ "$(wc -l <"$tmp/$name.err")" -eq 1 ] || fail "$name: expected one line on stderr: $(cat "$tmp/$name.err")"
  [ ! -s "$tmp/$name.out" ] || fail "$name: stdout not empty"
  [ ! -e "$tmp/out_$name" ] || fail "$name: the output folder was created"
  ls -d "$tmp"/out_"$name"* >/dev/null 2>&1 && fail "$name: a partial output folder was created"
  echo "ok: $name: $(cat "$tmp/$name.err")"
}
mkdir "$tmp/garbage" && yes "not a shared library" | head -c 8192 >"$tmp/garbage/$soname"
bad garbage "fathom: error: cannot load $soname (Mesa's off-screen OpenGL" "$tmp/garbage/$soname" "invalid ELF header"
# A real library, but not OSMesa: zlib.
mkdir "$tmp/notosmesa" && cp "$(ldd "$fathom" | awk '/libz\.so/ {print $3}')" "$tmp/notosmesa/$soname" || fail "copy zlib"
bad notosmesa "fathom: error: cannot use $tmp/notosmesa/$soname as $soname" "it has no OSMesaCreateContextAttribs" \
  "undefined symbol: OSMesaCreateContextAttribs"
echo PASS
