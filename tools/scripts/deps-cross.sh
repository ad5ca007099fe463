#!/bin/sh
# make deps-cross CROSS=aarch64-linux-gnu|arm-linux-gnueabihf [SYSROOT=DIR]
# The host side (the cross compiler and qemu-user: host-architecture
# Debian packages) is installed as make deps installs; the target's
# libraries (LCM, FFTW, cmocka and what they link) are downloaded from
# Debian and unpacked into SYSROOT, never installed: apt runs with its own
# state directory and the target architecture, so the host's package
# database, its architectures and its liblcm are untouched (Debian's
# liblcm1 is not co-installable across architectures).
set -e
cross=$1
sysroot=$2
case "$cross" in
aarch64-linux-gnu) arch=arm64 ;;
arm-linux-gnueabihf) arch=armhf ;;
*)
    echo "deps-cross: CROSS='$cross': give CROSS=aarch64-linux-gnu or CROSS=arm-linux-gnueabihf" >&2
    exit 2
    ;;
esac
[ -n "$sysroot" ] || { echo "deps-cross: no SYSROOT" >&2; exit 2; }
# the cross compiler's C library headers are only a recommendation of
# gcc-$cross, which deps.sh does not install
sh tools/scripts/deps.sh "gcc-$cross" "libc6-dev-$arch-cross" qemu-user
[ -f "$sysroot/.complete" ] && exit 0
if [ "$(id -u)" != 0 ]; then
    echo "deps-cross: downloading the $arch libraries needs apt-get as root (it installs nothing)" >&2
    exit 1
fi
case "$sysroot" in /*) ;; *) sysroot="$(pwd)/$sysroot" ;; esac
apt_dir="$sysroot.apt"
rm -rf "$sysroot" "$apt_dir"
mkdir -p "$apt_dir/lists/partial" "$apt_dir/archives/partial" "$sysroot"
: > "$apt_dir/status"
set -- -o "APT::Architecture=$arch" -o "APT::Architectures::=$arch" -o "Dir::State=$apt_dir" \
    -o "Dir::State::Lists=$apt_dir/lists" -o "Dir::State::status=$apt_dir/status" -o "Dir::Cache=$apt_dir" \
    -o "Dir::Cache::archives=$apt_dir/archives" -o Debug::NoLocking=1 -o APT::Sandbox::User=root
echo "deps-cross: the $arch package lists (apt's own state in $apt_dir)" >&2
apt-get "$@" update -qq
# what the libraries and the C programs link, and what those link
pkgs="liblcm-dev liblcm1 libglib2.0-0 libpcre2-8-0 libffi8 libmount1 libselinux1 libblkid1 zlib1g
      libfftw3-dev libfftw3-double3 libcmocka-dev libcmocka0"
list=""
for p in $pkgs; do list="$list $p:$arch"; done
echo "deps-cross: downloading$list" >&2
(cd "$apt_dir/archives" && apt-get "$@" download $list)
for deb in "$apt_dir"/archives/*.deb; do
    dpkg-deb -x "$deb" "$sysroot"
done
# absolute symlinks inside the sysroot (libfoo.so -> /lib/...) point at the host: make them relative to it
find "$sysroot" -type l | while read -r l; do
    t=$(readlink "$l")
    case "$t" in /*) ln -sfn "$sysroot$t" "$l" ;; esac
done
touch "$sysroot/.complete"
echo "deps-cross: $arch sysroot ready in $sysroot" >&2
