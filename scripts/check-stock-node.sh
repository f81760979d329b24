#!/usr/bin/env bash
# Runs the browser and glTF tests with Debian 12's own nodejs 18 and npm 9 instead of whatever node
# this machine has (issue 21.4: the README's two commands must work on a stock Debian 12). Their
# .debs (npm with its ~350 node-* dependencies, nodejs, libnode108) are fetched with apt-get download
# and unpacked by dpkg -x; Debian's node loads parts of itself from /usr/share/nodejs, so the command
# runs in a private mount namespace where /usr/share and /usr/lib are overlays of the unpacked tree.
# Nothing is installed. Needs root (unshare -m, mount) and the Debian mirror. Leaves
# tests/export/js/node_modules and web/node_modules as npm 9 installed them.
#
#   scripts/check-stock-node.sh BUILD_DIR [WORK_DIR]
set -euo pipefail
build="$(cd "${1:?usage: check-stock-node.sh BUILD_DIR [WORK_DIR]}" && pwd)"
work="${2:-/tmp/t2s-stock-node}"
root="$(cd "$(dirname "$0")/.." && pwd)"
if [ "${T2S_IN_NAMESPACE:-}" != 1 ]; then
  mkdir -p "$work/debs" "$work/root"
  if [ ! -f "$work/unpacked" ]; then
    (cd "$work/debs" &&
     apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts --no-breaks --no-replaces \
       --no-enhances --no-pre-depends npm | grep -v '^[ <]' | sort -u |
     grep -E '^(node-|libnode|nodejs$|npm$|libjs-|eslint$|gyp$|handlebars$|libuv1$|libc-ares2$)' |
     sed "s/^nodejs\$/nodejs=$(apt-cache madison nodejs | awk '/debian/ {print $3; exit}')/" |
     xargs apt-get download -q)
    for d in "$work"/debs/*.deb; do dpkg -x "$d" "$work/root"; done
    touch "$work/unpacked"
  fi
  exec env T2S_IN_NAMESPACE=1 unshare -m "$0" "$build" "$work"
fi
mount -t overlay overlay -o "lowerdir=$work/root/usr/share:/usr/share" /usr/share
mount -t overlay overlay -o "lowerdir=$work/root/usr/lib:/usr/lib" /usr/lib
export PATH="$work/root/usr/bin:$PATH"
echo "check-stock-node: node $(node --version), npm $(npm --version) ($(command -v node))" >&2
for js in "$root/tests/export/js" "$root/web"; do
  rm -rf "$js/node_modules"
  npm ci --prefix "$js" --no-audit --no-fund --loglevel=error
  cp "$js/package-lock.json" "$js/node_modules/.t2s-installed-lock"
done
(cd "$root/web" && node node_modules/vite/bin/vite.js build --logLevel warn --emptyOutDir --outDir "$build/web")
cd "$build"
ctest --output-on-failure -R '^(ExportCli|Studio)\.'
