# The example plug-in: built in the cambench tree, or on its own against an installed cambench:
#   cmake -S policies/examples/radial_kick -B build-plugin -DCMAKE_PREFIX_PATH=/path/to/prefix
cmake_minimum_required(VERSION 3.25)
project(cambench_radial_kick LANGUAGES CXX)
if(NOT TARGET cambench::sdk)
  find_package(cambench REQUIRED)
endif()
add_library(radial_kick MODULE radial_kick.cpp)
target_compile_features(radial_kick PRIVATE cxx_std_20)
target_link_libraries(radial_kick PRIVATE cambench::sdk)
set_target_properties(radial_kick PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden)
