# syntax=docker/dockerfile:1
# sensornet: one image for every node, the role chosen by the command:
#
#   docker build -f deploy/docker/Dockerfile -t sensornet .      (from the repository root)
#   docker run --rm sensornet sensor --help
#   docker run --rm -v $PWD/deploy/config:/opt/sensornet/etc/sensornet:ro sensornet fusion
#
# Roles (deploy/docker/sensornet-entrypoint): sensor | robot | sim-robot | fusion, each
# with its config from /opt/sensornet/etc/sensornet unless --config is given.
# deploy/docker-compose.yml runs the demo topology from this image; docs/deploy.md.

ARG DEBIAN_IMAGE=debian:bookworm

# ---------------------------------------------------------------------------- build
FROM ${DEBIAN_IMAGE} AS build
# The dependency layer first: it is rebuilt only when the package list changes.
COPY deploy/install-deps.sh /src/deploy/install-deps.sh
COPY deploy/lib/ /src/deploy/lib/
RUN /src/deploy/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . /src
WORKDIR /src
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DSENSORNET_BUILD_TESTS=OFF -DSENSORNET_BUILD_BENCH=OFF \
 && cmake --build /build \
 && cmake --install /build --prefix /opt/sensornet --strip

# -------------------------------------------------------------------------- runtime
FROM ${DEBIAN_IMAGE} AS runtime
# Only the shared libraries the installed binaries link (the -dev packages' runtime
# halves; their own dependencies, e.g. tinyxml2, OpenSSL, Boost, FLANN, come along):
# Fast DDS, Cyclone DDS, yaml-cpp, spdlog, fmt, zlib; OpenCV core/imgcodecs/imgproc
# (map PNGs); PCL common/kdtree/search (fusion_server's PCL ICP backend: registration
# itself is header templates, libpcl_registration is not linked); zstd and lz4 (MCAP
# chunk compression of the recording tools); what robot_node's pose graph (Ceres, linked
# statically) needs: glog, SuiteSparse's CHOLMOD and CXSparse, BLAS/LAPACK. procps for the health checks (pgrep).
# ctest deploy.runtime_packages checks that each name exists in Debian and that the
# list covers every library the four node binaries link.
# runtime-packages-begin
ARG RUNTIME_PACKAGES="\
  libfastrtps2.9 libfastcdr1 \
  libddsc0debian \
  libyaml-cpp0.7 libspdlog1.10 libfmt9 \
  libopencv-core406 libopencv-imgcodecs406 libopencv-imgproc406 \
  libpcl-common1.13 libpcl-kdtree1.13 libpcl-search1.13 \
  libzstd1 liblz4-1 zlib1g \
  libgoogle-glog0v6 libcholmod3 libcxsparse3 libatlas3-base \
  procps"
# runtime-packages-end
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends ${RUNTIME_PACKAGES} \
 && rm -rf /var/lib/apt/lists/*
RUN useradd --system --home-dir /var/lib/sensornet --create-home --user-group \
      --groups dialout sensornet
COPY --from=build /opt/sensornet /opt/sensornet
ENV PATH=/opt/sensornet/bin:$PATH
# fusion's --state-dir (sensornet-entrypoint) and any --out directory live here.
VOLUME /var/lib/sensornet
WORKDIR /var/lib/sensornet
USER sensornet
ENTRYPOINT ["/opt/sensornet/bin/sensornet-entrypoint"]
CMD ["--help"]
