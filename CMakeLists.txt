# pmm: PMM test analysis and manoeuvre simulation. Builds libpmm, the pmm
# program, the tests (ctest) and the benchmarks. Options:
#   PMM_WERROR    warnings are errors (on in CI through the Makefile)
#   PMM_SANITIZE  build everything with AddressSanitizer and UBSan
#   PMM_SANITIZE_THREAD  build everything with ThreadSanitizer (the threaded
#                 stages: the analysis of a campaign's runs, the Monte Carlo draws)
cmake_minimum_required(VERSION 3.18)
project(pmm VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(PMM_WERROR "Treat warnings as errors" OFF)
option(PMM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PMM_SANITIZE_THREAD "Build with ThreadSanitizer" OFF)

add_compile_options(-Wall -Wextra -Wshadow -Wstrict-prototypes -Wno-unused-parameter)
add_compile_definitions(_DEFAULT_SOURCE)  # POSIX plus M_PI and madvise
if(PMM_WERROR)
  add_compile_options(-Werror)
endif()
if(PMM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PMM_SANITIZE_THREAD)
  if(PMM_SANITIZE)
    message(FATAL_ERROR "PMM_SANITIZE and PMM_SANITIZE_THREAD cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# ---- dependencies: each one named by its Debian package when missing ----
find_package(PkgConfig)
set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)
if(NOT PKG_CONFIG_FOUND)
  message(FATAL_ERROR "pkg-config not found: install the Debian package 'pkg-config' (or run scripts/deps.sh)")
endif()

macro(pmm_require_pc var module debpkg)
  pkg_check_modules(${var} IMPORTED_TARGET ${module})
  if(NOT ${var}_FOUND)
    message(FATAL_ERROR "${module} not found: install the Debian package '${debpkg}' (or run scripts/deps.sh)")
  endif()
endmacro()

macro(pmm_require_lib var header lib debpkg)
  find_path(${var}_INCLUDE_DIR ${header} PATH_SUFFIXES suitesparse)
  find_library(${var}_LIBRARY ${lib})
  if(NOT ${var}_INCLUDE_DIR OR NOT ${var}_LIBRARY)
    message(FATAL_ERROR "${header} / lib${lib} not found: install the Debian package '${debpkg}' (or run scripts/deps.sh)")
  endif()
endmacro()

pmm_require_pc(GSL gsl libgsl-dev)
pmm_require_pc(INIH inih libinih-dev)
pmm_require_pc(PLPLOT plplot libplplot-dev)
pmm_require_lib(CSV csv.h csv libcsv-dev)
pmm_require_lib(SPQR SuiteSparseQR_C.h spqr libsuitesparse-dev)
pmm_require_lib(CHOLMOD cholmod.h cholmod libsuitesparse-dev)
pmm_require_lib(SSCONFIG SuiteSparse_config.h suitesparseconfig libsuitesparse-dev)

# ---- libpmm ----
configure_file(include/pmm/version.h.in ${CMAKE_BINARY_DIR}/include/pmm/version.h @ONLY)
# One set of objects (position-independent) for both libraries: the static
# libpmm.a that the program, the tests and the benchmarks link, and the
# shared libpmm.so.MAJOR (versioned SONAME) for other programs; the private
# headers in lib/ mark their functions hidden, so that the shared library
# exports only what include/pmm/ declares (tests/symbols.sh checks it).
file(GLOB_RECURSE PMM_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/lib/*.c)
# lib/<module>/: each folder is a private include path, so a module names a
# private header by its file name ("textio.h"); tests/includes.sh checks
# that it names only those its module may use (tests/includes.map)
file(GLOB PMM_LIB_MODULES LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/lib/*)
set(PMM_PRIVATE_INCLUDE_DIRS "")
foreach(dir ${PMM_LIB_MODULES})
  if(IS_DIRECTORY ${dir})
    list(APPEND PMM_PRIVATE_INCLUDE_DIRS ${dir})
  endif()
endforeach()
set(PMM_DEPS PkgConfig::GSL PkgConfig::INIH PkgConfig::PLPLOT
  ${CSV_LIBRARY} ${SPQR_LIBRARY} ${CHOLMOD_LIBRARY} ${SSCONFIG_LIBRARY} Threads::Threads m)
add_library(pmm_objects OBJECT ${PMM_LIB_SOURCES})
set_target_properties(pmm_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(pmm_objects PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include>
  PRIVATE ${PMM_PRIVATE_INCLUDE_DIRS} ${CSV_INCLUDE_DIR} ${SPQR_INCLUDE_DIR})
target_link_libraries(pmm_objects PRIVATE PkgConfig::GSL PkgConfig::INIH PkgConfig::PLPLOT)
add_library(pmm STATIC $<TARGET_OBJECTS:pmm_objects>)
target_include_directories(pmm PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(pmm PUBLIC ${PMM_DEPS})
add_library(pmm_shared SHARED $<TARGET_OBJECTS:pmm_objects>)
set_target_properties(pmm_shared PROPERTIES OUTPUT_NAME pmm VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME pmm)
target_include_directories(pmm_shared PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(pmm_shared PRIVATE ${PMM_DEPS})
set_target_properties(pmm PROPERTIES EXPORT_NAME pmm_static)

# ---- the pmm program ----
file(GLOB PMM_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tools/*.c)
add_executable(pmm-cli ${PMM_TOOL_SOURCES})
set_target_properties(pmm-cli PROPERTIES OUTPUT_NAME pmm RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_include_directories(pmm-cli PRIVATE ${CMAKE_SOURCE_DIR}/tools)
target_link_libraries(pmm-cli PRIVATE pmm)

# ---- man pages: made from the --help text of pmm and of each command
# (scripts/man.sh), so that they cannot drift apart ----
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/man/.stamp
  COMMAND sh ${CMAKE_SOURCE_DIR}/scripts/man.sh $<TARGET_FILE:pmm-cli> ${CMAKE_BINARY_DIR}/man ${PROJECT_VERSION}
  DEPENDS pmm-cli ${CMAKE_SOURCE_DIR}/scripts/man.sh
  COMMENT "man pages from the --help texts")
add_custom_target(pmm-man ALL DEPENDS ${CMAKE_BINARY_DIR}/man/.stamp)

# ---- install: cmake --install (make install PREFIX=...) ----
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS pmm-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS pmm pmm_shared EXPORT pmmTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} NAMELINK_COMPONENT Development
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
file(GLOB PMM_PUBLIC_HEADERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/include/pmm/*.h)
install(FILES ${PMM_PUBLIC_HEADERS} ${CMAKE_BINARY_DIR}/include/pmm/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pmm)
install(EXPORT pmmTargets NAMESPACE pmm:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pmm)
configure_package_config_file(${CMAKE_SOURCE_DIR}/scripts/pmmConfig.cmake.in
  ${CMAKE_BINARY_DIR}/pmmConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pmm)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/pmmConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/pmmConfig.cmake ${CMAKE_BINARY_DIR}/pmmConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pmm)
# relocatable: the prefix is found from the .pc file's own place
file(RELATIVE_PATH PMM_PC_TO_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
configure_file(${CMAKE_SOURCE_DIR}/scripts/pmm.pc.in ${CMAKE_BINARY_DIR}/pmm.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/pmm.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(DIRECTORY ${CMAKE_BINARY_DIR}/man/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 FILES_MATCHING PATTERN "*.1")
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${CMAKE_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# ---- tests and benchmarks ----
enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
