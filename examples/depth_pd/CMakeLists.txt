# Build a fathom plugin out of tree:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<fathom install prefix> && cmake --build build
#   FATHOM_PLUGIN_PATH=$PWD/build fathom run depth_pd.world
cmake_minimum_required(VERSION 3.16)
project(depth_pd CXX)
find_package(fathom REQUIRED)
fathom_add_plugin(depth_pd depth_pd.cc)
