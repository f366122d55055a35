# SuiteSparse 5.12 ships neither a CMake config nor pkg-config files; expose CHOLMOD and
# SuiteSparseQR under the target names SuiteSparse 7 exports, so a later upgrade changes
# nothing downstream.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_path(SPQR_INCLUDE_DIR SuiteSparseQR.hpp PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SPQR_LIBRARY spqr REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)

function(suitesparse_imported_target target library include_dir dependency)
  if(NOT TARGET ${target})
    add_library(${target} UNKNOWN IMPORTED)
    set_target_properties(${target} PROPERTIES
      IMPORTED_LOCATION "${library}"
      INTERFACE_INCLUDE_DIRECTORIES "${include_dir}"
      INTERFACE_LINK_LIBRARIES "${dependency}")
  endif()
endfunction()

suitesparse_imported_target(SuiteSparse::CHOLMOD "${CHOLMOD_LIBRARY}" "${CHOLMOD_INCLUDE_DIR}" "${SUITESPARSE_CONFIG_LIBRARY}")
suitesparse_imported_target(SuiteSparse::SPQR "${SPQR_LIBRARY}" "${SPQR_INCLUDE_DIR}" SuiteSparse::CHOLMOD)
