cmake_minimum_required(VERSION 3.25)
project(grainbridge VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 without -ffast-math: results must not depend on the thread count or on re-association.
# -fno-math-errno changes no result: nothing reads errno after a math call, and without it every
# sqrt in the contact laws carries a branch to the library for negative arguments.
# The instruction set: x86-64-v2 runs on any x86-64 machine of the last 15 years; x86-64-v3
# (AVX2, FMA) or native are faster where every node has them. Results are bitwise the same for
# any thread or rank count within one build, not between builds of different GRAINBRIDGE_ARCH.
set(GRAINBRIDGE_ARCH "x86-64-v2" CACHE STRING "-march= of Release builds")
# -ffp-contract=off: no fused multiply-adds where the instruction set has them, so that the AVX
# lanes of dem/contact/contact_lanes.cpp round as the scalar contact kernel does in any build.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -march=${GRAINBRIDGE_ARCH} -fno-math-errno -ffp-contract=off -DNDEBUG")

option(GRAINBRIDGE_WERROR "Treat compiler warnings as errors" OFF)
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-openmpi)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)  # Open MPI, the flavour Debian's HDF5 and PETSc link
find_package(VTK REQUIRED COMPONENTS IOXML CommonDataModel CommonCore)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)

function(grainbridge_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(GRAINBRIDGE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# A module library from every .cpp below its folder: adding a file needs no CMake edit.
function(grainbridge_module name dir)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT sources)  # a module that has no code yet still links
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${name}_empty.cpp "")
    set(sources ${CMAKE_CURRENT_BINARY_DIR}/${name}_empty.cpp)
  endif()
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  grainbridge_warnings(${name})
endfunction()

grainbridge_module(grainbridge_common common)
target_link_libraries(grainbridge_common PUBLIC Eigen3::Eigen PkgConfig::HDF5 PkgConfig::TOMLPP
                                                nlohmann_json::nlohmann_json)
target_compile_definitions(grainbridge_common PUBLIC
                           GRAINBRIDGE_VERSION="${PROJECT_VERSION}")

grainbridge_module(grainbridge_dem dem)
# The one file built for AVX; the pair loop calls it only where the processor has AVX.
set_source_files_properties(dem/contact/contact_lanes.cpp PROPERTIES COMPILE_OPTIONS "-mavx;-ffp-contract=off")
target_link_libraries(grainbridge_dem PUBLIC grainbridge_common OpenMP::OpenMP_CXX MPI::MPI_CXX ${VTK_LIBRARIES}
                                             ZLIB::ZLIB)  # the snapshot writer deflates its own chunks

grainbridge_module(grainbridge_coarse_grain coarse_grain)
target_link_libraries(grainbridge_coarse_grain PUBLIC grainbridge_common OpenMP::OpenMP_CXX
                                                      ${VTK_LIBRARIES} ZLIB::ZLIB)

grainbridge_module(grainbridge_analysis analysis)
target_link_libraries(grainbridge_analysis PUBLIC grainbridge_coarse_grain)

grainbridge_module(grainbridge_continuum continuum)
target_link_libraries(grainbridge_continuum PUBLIC grainbridge_common PRIVATE PkgConfig::PETSC)

grainbridge_module(grainbridge_coupling coupling)
target_link_libraries(grainbridge_coupling PUBLIC grainbridge_dem grainbridge_analysis grainbridge_continuum
                                                  CLI11::CLI11)  # the options sweep and demo share

# The program: one file per command in app/, main.cpp apart.
grainbridge_module(grainbridge_app app)
get_target_property(app_sources grainbridge_app SOURCES)
list(FILTER app_sources EXCLUDE REGEX ".*/app/main\\.cpp$")
set_target_properties(grainbridge_app PROPERTIES SOURCES "${app_sources}")
target_link_libraries(grainbridge_app PUBLIC grainbridge_coupling CLI11::CLI11)

add_executable(grainbridge app/main.cpp)
target_link_libraries(grainbridge PRIVATE grainbridge_app)
grainbridge_warnings(grainbridge)

enable_testing()
add_subdirectory(tests)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()
