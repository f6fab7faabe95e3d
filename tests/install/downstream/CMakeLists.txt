# A downstream project: finds an installed Tessera and renders one frame.
cmake_minimum_required(VERSION 3.25)
project(tessera_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(tessera CONFIG REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE tessera::tessera)
