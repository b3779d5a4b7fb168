# Sourced by the GPU-machine scripts (gpu-check, gpu-smoke, device-study): that machine lacks
# inih, so Debian's libinih packages, carried in .deps/debs (fetch them here with
# mkdir -p .deps/debs && cd .deps/debs && apt-get download libinih1 libinih-dev), are unpacked
# into .deps/root, never into /. Also lets Open MPI run as root there.
if ! pkg-config --exists inih 2>/dev/null; then
  mkdir -p .deps/root
  for deb in .deps/debs/*.deb; do dpkg -x "$deb" .deps/root; done
  pc=.deps/root/usr/lib/x86_64-linux-gnu/pkgconfig/inih.pc
  sed -i "s|^prefix=.*|prefix=$PWD/.deps/root/usr|" "$pc"
  export PKG_CONFIG_PATH="$PWD/.deps/root/usr/lib/x86_64-linux-gnu/pkgconfig${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
  export LD_LIBRARY_PATH="$PWD/.deps/root/usr/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi
# The studies (in pstac) include a few header-only Boost parts (Random's Sobol, Math's
# distributions); where the machine has no Boost, the headers they need are carried in
# .deps/boost/include (copied from Debian's libboost-dev by the closure g++ -M lists).
if [[ ! -f /usr/include/boost/version.hpp && -d .deps/boost/include ]]; then
  export CXXFLAGS="${CXXFLAGS:+$CXXFLAGS }-isystem $PWD/.deps/boost/include"
fi
# LBFGS++ (header-only): Debian's liblbfgspp-dev, carried in .deps/debs like inih and
# unpacked with it; CMake finds it in .deps/root/usr/include.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
