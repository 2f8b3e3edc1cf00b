# core/: pure C11 kernel, no Lua, in layers (docs/architecture.md).  Each folder is a static
# library whose PUBLIC include directory is the folder itself, and it links only the layers
# below it, so a header of a higher or sibling layer is not on its include path: the compiler
# refuses, e.g., an FE header included from core/mbs/.  tests/check_layers.py checks the same
# table on the sources.
#
#   base    core/*.c        ctx, progress, vec3, shared helpers        (nothing)
#   fe      core/fe/        model, mesher, elements, assembly, statics base
#   io      core/io/        .inp / .msh readers, .inp / .vtu writers   base fe
#   par     core/par/       MPI process group (rank, gathers, PETSc)   base
#   modal   core/modal/     modal solver, Sturm check, modal basis     base fe par
#   contact core/contact/   profiles, Hertz, creep, ECFA, rail curve   base
#   mbs     core/mbs/       rigid/FFR bodies, joints, forces, ODE      base
#   sim     core/sim/       coupled runs (FE-side basis -> dynamics)   all of the above
#   post    core/post/      results: field recovery, spectra           base fe io modal
file(GLOB BL_BASE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(blbase STATIC ${BL_BASE_SOURCES})
target_include_directories(blbase PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# (Threads: ctx.c populates large blocks from a helper thread)
find_package(Threads REQUIRED)
target_link_libraries(blbase PUBLIC m Threads::Threads)

# bl_layer(NAME dep...): the static library bl<NAME> from core/<NAME>/*.c seeing only deps.
function(bl_layer name)
  file(GLOB src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.c)
  add_library(bl${name} STATIC ${src})
  target_include_directories(bl${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${name})
  target_link_libraries(bl${name} PUBLIC ${ARGN})
endfunction()

bl_layer(fe      blbase bl_cholmod PkgConfig::LAPACKE PkgConfig::OPENBLAS)
bl_layer(io      blfe blbase)

# MPI + PETSc + SLEPc (Debian petsc-dev, slepc-dev, built with Open MPI and MUMPS): the
# distributed modal backend (core/modal/modal_slepc.c) and the MPI process group that
# ballast.study spreads its cases over (core/par/).  Enabled when found (BL_MPI=OFF to
# build without); the build says which.  Installed by tools/setup.sh.
option(BL_MPI "build the MPI/PETSc/SLEPc backend when PETSc and SLEPc are found" ON)
set(BL_HAVE_MPI OFF)
if(BL_MPI)
  pkg_check_modules(SLEPC IMPORTED_TARGET slepc)
  find_package(MPI COMPONENTS C)
  if(SLEPC_FOUND AND MPI_C_FOUND)
    set(BL_HAVE_MPI ON)
  endif()
endif()
set(BL_HAVE_MPI ${BL_HAVE_MPI} PARENT_SCOPE)   # tests/ registers the MPI tests
if(BL_HAVE_MPI)
  message(STATUS "ballast: MPI backend ON (SLEPc ${SLEPC_VERSION}, MPI ${MPI_C_VERSION}): "
                 "model:modal{backend = \"slepc\"}, ballast.study over mpirun ranks")
  bl_layer(par blbase PkgConfig::SLEPC MPI::MPI_C)
  target_compile_definitions(blpar PUBLIC BL_HAVE_MPI)
else()
  message(STATUS "ballast: MPI backend OFF (petsc-dev/slepc-dev/MPI not found or BL_MPI=OFF)")
  bl_layer(par blbase)
endif()
# Threads: the Sturm count beside the Lanczos iteration (core/modal/sturm_async.c); its
# helper thread caps MUMPS's OpenMP team at one thread (OpenMP's runtime, which CHOLMOD and
# MUMPS link anyway)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C)
bl_layer(modal   blpar blfe blbase bl_cholmod PkgConfig::LAPACKE PkgConfig::OPENBLAS
                 Threads::Threads OpenMP::OpenMP_C)
bl_layer(contact blbase PkgConfig::LAPACKE PkgConfig::OPENBLAS)
bl_layer(mbs     blbase PkgConfig::LAPACKE PkgConfig::OPENBLAS)
bl_layer(sim     blmbs blcontact blmodal blio blfe blbase)
# FFTW3 (double): the spectra of core/post/octave.c (one-third-octave bands).  Installed by
# tools/setup.sh (libfftw3-dev).
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
bl_layer(post    blmodal blio blfe blbase PkgConfig::LAPACKE PkgConfig::OPENBLAS PkgConfig::FFTW3)

# MUMPS (sequential) gives the inertia of the indefinite K - s M for the Sturm completeness
# check of the modal solver: it pivots (1x1/2x2) and is BLAS-3, where CHOLMOD's simplicial
# LDL' is unpivoted and ~15x slower.  Installed by tools/setup.sh (libmumps-seq-dev).
# An MPI build links MUMPS's parallel library instead (libmumps-dev, a PETSc dependency):
# the sequential one defines MPI stubs that would clash with the real MPI.
# (two cache variables: a reconfigure with the other BL_MPI must not keep the other library)
if(BL_HAVE_MPI)
  find_library(DMUMPS_PAR_LIBRARY dmumps REQUIRED)
  set(DMUMPS_LIBRARY ${DMUMPS_PAR_LIBRARY})
else()
  find_library(DMUMPS_SEQ_LIBRARY dmumps_seq REQUIRED)
  set(DMUMPS_LIBRARY ${DMUMPS_SEQ_LIBRARY})
endif()
find_path(DMUMPS_INCLUDE_DIR dmumps_c.h REQUIRED)
target_include_directories(blmodal PRIVATE ${DMUMPS_INCLUDE_DIR})
target_compile_definitions(blmodal PRIVATE BL_HAVE_MUMPS)
target_link_libraries(blmodal PUBLIC ${DMUMPS_LIBRARY})

# The whole kernel, for the renderer, the bindings, the tests and the benchmarks.
add_library(blcore INTERFACE)
target_link_libraries(blcore INTERFACE blpost blsim blio blmodal blpar blcontact blmbs blfe blbase)
