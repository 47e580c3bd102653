#!/usr/bin/env bash
# Writes the release bundle dist/mrbd-fmu-<version>/ and dist/mrbd-fmu-<version>.tar.gz from what
# packaging already wrote (bash validation/build_fmu.sh, or packaging/build_multiplatform.sh for every
# platform): it copies, it does not build.
#   fmi2/  MRBDHalfCar.fmu, MRBDPack.fmu, HalfCarBody.fmu, MRBDFullCar.fmu, MRBDPack4.fmu, FullCarBody.fmu
#          (FMI 2.0, Model Exchange and Co-Simulation), MRBDFullSystem.ssp and MRBDFullSystemME.ssp,
#          MRBDSystem.ssp (Co-Simulation) and MRBDSystemME.ssp (Model Exchange)
#   fmi3/  the same ten as FMI 3.0
#   explorer/  the explorer's site folder (explorer/build.sh, which build_fmu.sh runs): open index.html;
#              licenses/ holds the licence notices of what its WebAssembly links
#   README.md, CHANGELOG.md, LICENSE, and SHA256SUMS over every file (check with sha256sum -c SHA256SUMS)
# <version> is the workspace's ([workspace.package] in Cargo.toml); every FMU's modelDescription.xml must
# carry it. A platform whose binary is missing from the FMUs (its toolchain was not installed) is named;
# with CI=true (or 1, yes) that is a failure, as the test command promises every platform.
# The archive is reproducible: sorted, owner 0, every time stamp the last commit's (or SOURCE_DATE_EPOCH).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
CI="${CI:-}"
case "${CI,,}" in true | 1 | yes) ci=1 ;; *) ci=0 ;; esac
fail() {
    echo "release_bundle: error: $*" >&2
    exit 1
}

version="$(sed -n '/^\[workspace.package\]/,/^\[/s/^version *= *"\(.*\)"/\1/p' Cargo.toml)"
[ -n "$version" ] || fail "no version under [workspace.package] in Cargo.toml"
name="mrbd-fmu-$version"
for file in README.md CHANGELOG.md LICENSE; do
    [ -f "$file" ] || fail "$file is missing at the repository root; the bundle ships it"
done
fmus=(MRBDHalfCar.fmu MRBDPack.fmu HalfCarBody.fmu MRBDFullCar.fmu MRBDPack4.fmu FullCarBody.fmu MRBDSystem.ssp
      MRBDSystemME.ssp MRBDFullSystem.ssp MRBDFullSystemME.ssp)
for standard in fmi2 fmi3; do
    folder=target/fmu
    [ "$standard" = fmi3 ] && folder=target/fmu/fmi3
    for file in "${fmus[@]}"; do
        [ -f "$folder/$file" ] || fail "$folder/$file is missing: package first (bash validation/build_fmu.sh)"
    done
done

# Every FMU: the workspace's version, and the platforms it has binaries for.
python="$root/.venv/bin/python"
[ -x "$python" ] || python=python3
missing="$("$python" - "$version" <<'EOF'
import re
import sys
import zipfile

version = sys.argv[1]
expected = {"target/fmu": ["linux64", "win64", "aarch64-linux", "darwin64"],
            "target/fmu/fmi3": ["x86_64-linux", "x86_64-windows", "aarch64-linux", "x86_64-darwin", "aarch64-darwin"]}
for folder, platforms in expected.items():
    for model in ("MRBDHalfCar", "MRBDPack", "HalfCarBody", "MRBDFullCar", "MRBDPack4", "FullCarBody"):
        path = f"{folder}/{model}.fmu"
        with zipfile.ZipFile(path) as fmu:
            names = fmu.namelist()
            xml = fmu.read("modelDescription.xml").decode()
        root = xml[xml.index("<fmiModelDescription"):]
        found = re.search(r'\sversion="([^"]*)"', root[:root.index(">")])
        if not found or found.group(1) != version:
            sys.exit(f"release_bundle: error: {path} has version {found and found.group(1)!r}, the workspace "
                     f"{version}: package again (bash validation/build_fmu.sh)")
        there = {n.split("/")[1] for n in names if n.startswith("binaries/") and n.count("/") >= 2}
        lacking = [p for p in platforms if p not in there]
        if lacking:
            print(f"{path}: {', '.join(lacking)}")
EOF
)"
if [ -n "$missing" ]; then
    echo "release_bundle: the FMUs have no binary for (its toolchain was not installed: bash packaging/install_toolchains.sh):"
    sed 's/^/  /' <<<"$missing"
    [ "$ci" = 0 ] || fail "CI=$CI and the bundle promises every platform"
fi

site="${CARGO_TARGET_DIR:-$root/target}/explorer/site"
if [ ! -f "$site/model-wasm.js" ]; then
    echo "release_bundle: no explorer in the bundle: $site is not built (bash explorer/build.sh)"
    [ "$ci" = 0 ] || fail "CI=$CI and the bundle promises the explorer"
fi

dist="$root/dist"
out="$dist/$name"
rm -rf "$out" "$out.tar.gz"
mkdir -p "$out/fmi2" "$out/fmi3"
for file in "${fmus[@]}"; do
    cp target/fmu/"$file" "$out/fmi2/"
    cp target/fmu/fmi3/"$file" "$out/fmi3/"
done
cp README.md CHANGELOG.md LICENSE "$out/"
if [ -f "$site/model-wasm.js" ]; then
    cp -R "$site" "$out/explorer"
    # The WebAssembly links the same third-party crates as the FMU binaries: the FMUs' notices
    # (documentation/licenses/, which cover the explorer's build too) go with the folder.
    mkdir -p "$out/explorer/licenses"
    python3 - target/fmu/MRBDHalfCar.fmu "$out/explorer/licenses" <<'EOF'
import sys, zipfile
from pathlib import Path
with zipfile.ZipFile(sys.argv[1]) as fmu:
    for name in fmu.namelist():
        if name.startswith("documentation/licenses/") and not name.endswith("/"):
            (Path(sys.argv[2]) / Path(name).name).write_bytes(fmu.read(name))
EOF
fi
(cd "$out" && find . -type f ! -name SHA256SUMS -printf '%P\n' | LC_ALL=C sort | xargs sha256sum > SHA256SUMS)

epoch="${SOURCE_DATE_EPOCH:-$(git log -1 --format=%ct 2>/dev/null || echo 0)}"
tar --sort=name --owner=0 --group=0 --numeric-owner --mtime="@$epoch" --mode='u+rw,go+r,go-w' \
    -C "$dist" -cf - "$name" | gzip -n -9 > "$out.tar.gz.partial"
mv "$out.tar.gz.partial" "$out.tar.gz"

echo "release_bundle: wrote $out/ and $out.tar.gz ($(stat -c %s "$out.tar.gz") bytes):"
(cd "$out" && find . -type f -printf '  %P (%s bytes)\n' | LC_ALL=C sort)
