cmake_minimum_required(VERSION 3.16)
project(EBBA VERSION 0.1.0 LANGUAGES CXX)

# EBBA: experience-based behavior adaptation of legged robots.
# Layers (each a library, each depending only on those below it):
#   sim -> control -> adaptation -> widgets -> app

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_compile_options(-Wall -Wextra)
option(EBBA_WERROR "Treat warnings as errors" OFF)
# ./ebba.sh test --asan and ./ebba.sh fuzz: AddressSanitizer + UBSan (build-asan). With
# EBBA_FUZZ (clang only) the code is also instrumented for libFuzzer and ebba_fuzz is built.
option(EBBA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EBBA_FUZZ "Build the libFuzzer driver test/fuzz (needs clang)" OFF)
# ./ebba.sh test --tsan: ThreadSanitizer (build-tsan) for the tests that run the station in its
# worker thread beside a front end's thread.
option(EBBA_SANITIZE_THREAD "Build with ThreadSanitizer" OFF)
if(EBBA_SANITIZE AND EBBA_SANITIZE_THREAD)
  message(FATAL_ERROR "EBBA_SANITIZE and EBBA_SANITIZE_THREAD exclude each other")
endif()
if(EBBA_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=thread)
endif()
if(EBBA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(EBBA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EBBA_FUZZ needs clang (CXX=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(EBBA_WERROR)
  add_compile_options(-Werror)
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(SQLite3 REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_package(Threads REQUIRED)
find_package(Qt5 5.12 REQUIRED COMPONENTS Core Gui Widgets OpenGL Test)
find_package(OpenSceneGraph 3.6 REQUIRED COMPONENTS osgViewer osgGA osgUtil osgDB osgText)
find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(benchmark REQUIRED)

# Where the shipped resources live (robots, tracks, library configs). Executables also look
# next to themselves (../resources) and in EBBA_RESOURCES at run time.
set(EBBA_RESOURCE_DIR "${CMAKE_SOURCE_DIR}/resources")
set(EBBA_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared")

enable_testing()
include(GoogleTest)

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(control)
add_subdirectory(adaptation)
add_subdirectory(widgets)
add_subdirectory(app)
add_subdirectory(test)
