#!/usr/bin/env bash
# An installed fathom stands alone: install to a temporary prefix, move the
# prefix elsewhere (the configured prefix then does not exist), and run the
# installed worlds from a folder outside the source and build trees. strace
# records every file the installed fathom opens, stats or executes: none may
# lie in the source or the build tree. Models resolve by name through
# $FATHOM_MODEL_PATH, then the installed share/fathom/models.
# Env: FATHOM_BUILD (build tree), SRC (source tree), CMAKE.
set -u
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
src=$(cd "$SRC" && pwd -P)
build=$(cd "$FATHOM_BUILD" && pwd -P)
"$CMAKE" --install "$FATHOM_BUILD" --prefix "$tmp/prefix" >/dev/null || fail "cmake --install"
mv "$tmp/prefix" "$tmp/moved"
p="$tmp/moved"
fathom="$p/bin/fathom"
for f in share/fathom/worlds/default.world share/fathom/worlds/bluerov_closed_loop.world \
         share/fathom/worlds/thesis/e7_star_u0p3_smc.world share/fathom/models/bluerov2_heavy/bluerov2_heavy.urdf \
         share/fathom/models/medusa/medusa.urdf lib/fathom/plugins/fathom_hydrodynamics.so; do
  test -f "$p/$f" || fail "not installed: $f"
done
mkdir -p "$tmp/work" && cd "$tmp/work" || fail "cd"
# Runs the installed fathom under strace; fails if it touched the source or build tree.
# (LeakSanitizer cannot run under ptrace: in a sanitizer build its leak check is off here.)
traced() {
  local name=$1; shift
  strace -f -qq -e trace=file,execve -o "$tmp/$name.trace" env -u FATHOM_PLUGIN_PATH -u FATHOM_MODEL_PATH \
    ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" "$@" \
    >"$tmp/$name.out" 2>"$tmp/$name.err"
  local rc=$?
  if grep -E "\"($src|$build)(/|\")" "$tmp/$name.trace" | head -5 | grep -q .; then
    grep -E "\"($src|$build)(/|\")" "$tmp/$name.trace" | head -5
    fail "$name: the installed fathom looked into the source or build tree"
  fi
  return $rc
}
# The plugin search path is the moved prefix's, nothing else of fathom's.
traced plugins "$fathom" plugins || fail "fathom plugins: $(cat "$tmp/plugins.err")"
sed -n '/^search path:/,/^[^ ]/p' "$tmp/plugins.out" | grep '^  ' >"$tmp/dirs"
[ "$(cat "$tmp/dirs")" = "  $p/lib/fathom/plugins" ] || fail "search path: $(cat "$tmp/dirs")"
grep -q "^hydrodynamics" "$tmp/plugins.out" || grep -q "hydrodynamics  (environment" "$tmp/plugins.out" || fail "no hydrodynamics listed"
# The README's worlds, from the installed share/fathom.
traced default "$fathom" run "$p/share/fathom/worlds/default.world" --duration 5 --out run_default --quiet ||
  fail "default.world: $(cat "$tmp/default.err")"
test -s run_default/rov.csv || fail "no rov.csv"
traced closed "$fathom" run "$p/share/fathom/worlds/bluerov_closed_loop.world" --duration 3 --out run_closed --quiet ||
  fail "bluerov_closed_loop.world: $(cat "$tmp/closed.err")"
traced thesis "$fathom" run "$p/share/fathom/worlds/thesis/e7_star_u0p3_smc.world" --duration 3 --out run_e7 --quiet ||
  fail "e7 world: $(cat "$tmp/thesis.err")"
traced render "$fathom" render "$p/share/fathom/worlds/default.world" --duration 1 --fps 4 --size 160x90 \
  --out run_render --no-video --quiet || fail "render: $(cat "$tmp/render.err")"
test -f run_render/frames/frame_00003.png || fail "no frames"
# model="bluerov2_heavy" by name: the installed model.
cat >byname.world <<'W'
<world name="byname" seed="1">
  <physics step="0.01" duration="2"/>
  <vehicle name="rov" model="bluerov2_heavy">
    <pose xyz="0 0 2"/>
    <plugin file="hydrodynamics"/><plugin file="restoring"/>
  </vehicle>
</world>
W
traced byname "$fathom" run byname.world --out run_byname --quiet || fail "model by name: $(cat "$tmp/byname.err")"
grep -q "openat(.*\"$p/share/fathom/models/bluerov2_heavy/bluerov2_heavy.urdf\"" "$tmp/byname.trace" ||
  fail "model by name did not open the installed URDF"
# $FATHOM_MODEL_PATH comes first: a model of the same name there wins.
mkdir -p mymodels/bluerov2_heavy && cp "$p/share/fathom/models/bluerov2_heavy/bluerov2_heavy.urdf" mymodels/bluerov2_heavy/
strace -f -qq -e trace=openat -o "$tmp/env.trace" env FATHOM_MODEL_PATH="$tmp/work/mymodels" ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" "$fathom" run byname.world \
  --out run_env --quiet || fail "FATHOM_MODEL_PATH run"
grep -q "\"$tmp/work/mymodels/bluerov2_heavy/bluerov2_heavy.urdf\"" "$tmp/env.trace" || fail "FATHOM_MODEL_PATH not used"
grep -q "\"$p/share/fathom/models/bluerov2_heavy/bluerov2_heavy.urdf\"" "$tmp/env.trace" &&
  fail "FATHOM_MODEL_PATH did not take precedence"
# An unknown name: exit 2, the file and line, where it looked.
sed 's/model="bluerov2_heavy"/model="bluerov3"/' byname.world >bad.world
"$fathom" run bad.world --out run_bad 2>"$tmp/bad.err"; rc=$?
[ $rc -eq 2 ] || fail "unknown model: exit $rc"
grep -q "bad.world:3: <vehicle model>: no model named 'bluerov3' on the model path" "$tmp/bad.err" || fail "message: $(cat "$tmp/bad.err")"
grep -q "^  $p/share/fathom/models$" "$tmp/bad.err" || fail "message lacks the folder searched: $(cat "$tmp/bad.err")"
echo "installed fathom: standalone from $p"
