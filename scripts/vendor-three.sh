#!/usr/bin/env bash
# Reproduce the vendored three.js of the 3-D viewer (sim/static/viewer/):
#   three.bundle.min.js  three.js core + OrbitControls + STLLoader as one classic script
#                        (global THREE), so viewer pages also work from file://, where
#                        Chromium refuses ES modules;
#   three-LICENSE.txt    three.js' MIT licence.
# Both come from the npm registry at pinned versions (npm pack, npm install esbuild);
# the bundle exports only the names below (tree-shaken, minified).
set -euo pipefail
THREE_VERSION=0.187.0
ESBUILD_VERSION=0.28.2
here=$(cd "$(dirname "$0")/.." && pwd)
dest="$here/sim/static/viewer"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
npm install --silent --no-save --no-audit --no-fund --ignore-scripts "esbuild@$ESBUILD_VERSION" >/dev/null
npm pack --silent "three@$THREE_VERSION" >/dev/null  # after npm install, which prunes
mkdir -p node_modules/three
tar -xzf "three-$THREE_VERSION.tgz" -C node_modules/three --strip-components=1
cat > entry.js <<'JS'
export {
  BufferAttribute, BufferGeometry, Box3, Color, DirectionalLight, GridHelper, Group,
  HemisphereLight, Line, LineBasicMaterial, Matrix4, Mesh, MeshStandardMaterial,
  PerspectiveCamera, Quaternion, Raycaster, REVISION, Scene, Vector2, Vector3, WebGLRenderer,
} from "three";
export { OrbitControls } from "three/addons/controls/OrbitControls.js";
export { STLLoader } from "three/addons/loaders/STLLoader.js";
JS
# Every THREE.Name the viewer uses must be exported above.
for name in $(grep -o 'THREE\.[A-Za-z0-9_]*' "$dest/viewer.js" | sort -u | cut -d. -f2); do
  grep -qw "$name" entry.js || { echo "vendor-three: $name is used by viewer.js but not bundled" >&2; exit 1; }
done
# The esbuild binary comes from its platform package; --ignore-scripts skips only its check.
node_modules/.bin/esbuild entry.js --bundle --minify --format=iife --global-name=THREE \
  --legal-comments=none --target=es2020 \
  --banner:js="/* three.js r$(echo "$THREE_VERSION" | cut -d. -f2) (npm three@$THREE_VERSION), MIT licence: three-LICENSE.txt. Built by scripts/vendor-three.sh. */" \
  --outfile="$dest/three.bundle.min.js" --log-level=warning
cp node_modules/three/LICENSE "$dest/three-LICENSE.txt"
echo "vendor-three: three@$THREE_VERSION -> $dest ($(stat -c %s "$dest/three.bundle.min.js") bytes)"
