# The C++ control-loop example built by CMake, as a ROS 2 package's CMakeLists.txt (ament_cmake)
# would build a controller against mshgnn: import the library, link it. Copy the three
# `mshgnn` lines into your own package.
#
#   cargo build --release -p mshgnn-capi
#   cmake -S crates/capi/examples/cmake -B build/predict && cmake --build build/predict
#   build/predict/predict models/solo-com-k4 1000
cmake_minimum_required(VERSION 3.16)
project(mshgnn_predict LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The mshgnn checkout, and the folder holding libmshgnn_capi.so (the release build's by default).
set(MSHGNN_DIR "${CMAKE_CURRENT_LIST_DIR}/../../../.." CACHE PATH "the mshgnn checkout")
set(MSHGNN_LIB_DIR "${MSHGNN_DIR}/target/release" CACHE PATH "the folder holding libmshgnn_capi.so")

add_library(mshgnn SHARED IMPORTED)
set_target_properties(mshgnn PROPERTIES
  IMPORTED_LOCATION "${MSHGNN_LIB_DIR}/libmshgnn_capi.so"
  INTERFACE_INCLUDE_DIRECTORIES "${MSHGNN_DIR}/crates/capi/include")

add_executable(predict "${MSHGNN_DIR}/crates/capi/examples/predict.cpp")
target_link_libraries(predict PRIVATE mshgnn)
