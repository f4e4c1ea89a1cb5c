#!/usr/bin/env bash
# Make the Debian base image the Dockerfile builds FROM, without an image registry: debootstrap a
# minimal bookworm from the same apt mirror this host uses (its apt configuration, nothing else),
# then `docker import` it.
# Usage: tools/docker/base-image.sh IMAGE_TAG [DOCKER]   (does nothing when the image exists)
# APT_ETC (default /etc/apt) is the apt configuration to read the mirror from.
set -euo pipefail
tag=${1:?image tag}
docker=${2:-docker}
suite=bookworm
apt_etc=${APT_ETC:-/etc/apt}

if "$docker" image inspect "$tag" >/dev/null 2>&1; then
  echo "base image $tag: present"
  exit 0
fi

# The host's Debian mirror, from its apt configuration only (the project names no package host):
# the first URIs of a deb822 source, else the URI of the first `deb` line.
mirror=$(awk '/^URIs:/ {print $2; exit}' "$apt_etc"/sources.list.d/*.sources 2>/dev/null || true)
if [ -z "$mirror" ]; then
  mirror=$(awk '$1 == "deb" {for (i = 2; i <= NF; i++) if ($i ~ /^[a-z][a-z0-9+]*:\/\//) {print $i; exit}}' \
    "$apt_etc"/sources.list "$apt_etc"/sources.list.d/*.list 2>/dev/null || true)
fi
if [ -z "$mirror" ]; then
  echo "error: no Debian mirror in this host's apt configuration (no URIs: line in" >&2
  echo "  $apt_etc/sources.list.d/*.sources, no deb line in $apt_etc/sources.list or *.list)." >&2
  echo "  Configure apt with the mirror this machine may use, then run this again." >&2
  exit 1
fi

command -v debootstrap >/dev/null || {
  echo "installing debootstrap"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap
}

root=$(mktemp -d /var/tmp/float-station-rootfs.XXXXXX)
trap 'rm -rf "$root"' EXIT
echo "debootstrap $suite from $mirror (a few minutes)"
debootstrap --variant=minbase "$suite" "$root" "$mirror" >"$root.log" 2>&1 || {
  tail -20 "$root.log"
  exit 1
}
rm -f "$root.log"
# The image's apt uses the host's sources (same mirror, updates and security suites).
if ls "$apt_etc"/sources.list.d/debian.sources >/dev/null 2>&1; then
  cp "$apt_etc"/sources.list.d/debian.sources "$root/etc/apt/sources.list.d/"
  : >"$root/etc/apt/sources.list"
fi
rm -rf "$root"/var/cache/apt/archives/*.deb "$root"/var/lib/apt/lists/*
tar -C "$root" -c . | "$docker" import - "$tag" >/dev/null
echo "base image $tag: imported ($("$docker" image inspect -f '{{.Size}}' "$tag" | numfmt --to=iec))"
