# Find SuiteSparse 5.x (KLU and CHOLMOD with their ordering packages).
# SuiteSparse before 7.0 installs no CMake or pkg-config files, so each library and
# its header are located here and exposed as imported targets:
#   SuiteSparse::KLU  SuiteSparse::CHOLMOD  SuiteSparse::config
include(FindPackageHandleStandardArgs)
find_path(SuiteSparse_INCLUDE_DIR NAMES klu.h cholmod.h PATH_SUFFIXES suitesparse)
foreach(lib suitesparseconfig amd colamd camd ccolamd btf klu cholmod)
  string(TOUPPER ${lib} LIB)
  find_library(SuiteSparse_${LIB}_LIBRARY NAMES ${lib})
  list(APPEND SuiteSparse_REQUIRED_VARS SuiteSparse_${LIB}_LIBRARY)
endforeach()
if(SuiteSparse_INCLUDE_DIR AND EXISTS "${SuiteSparse_INCLUDE_DIR}/SuiteSparse_config.h")
  file(STRINGS "${SuiteSparse_INCLUDE_DIR}/SuiteSparse_config.h" _ss_main REGEX "define SUITESPARSE_MAIN_VERSION")
  file(STRINGS "${SuiteSparse_INCLUDE_DIR}/SuiteSparse_config.h" _ss_sub REGEX "define SUITESPARSE_SUB_VERSION")
  string(REGEX MATCH "[0-9]+" _ss_main "${_ss_main}")
  string(REGEX MATCH "[0-9]+" _ss_sub "${_ss_sub}")
  set(SuiteSparse_VERSION "${_ss_main}.${_ss_sub}")
endif()
find_package_handle_standard_args(SuiteSparse
  REQUIRED_VARS SuiteSparse_INCLUDE_DIR ${SuiteSparse_REQUIRED_VARS}
  VERSION_VAR SuiteSparse_VERSION)
if(SuiteSparse_FOUND AND NOT TARGET SuiteSparse::config)
  add_library(SuiteSparse::config UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::config PROPERTIES
    IMPORTED_LOCATION "${SuiteSparse_SUITESPARSECONFIG_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparse_INCLUDE_DIR}")
  foreach(lib amd colamd camd ccolamd btf)
    string(TOUPPER ${lib} LIB)
    add_library(SuiteSparse::${LIB} UNKNOWN IMPORTED)
    set_target_properties(SuiteSparse::${LIB} PROPERTIES
      IMPORTED_LOCATION "${SuiteSparse_${LIB}_LIBRARY}"
      INTERFACE_LINK_LIBRARIES SuiteSparse::config)
  endforeach()
  add_library(SuiteSparse::KLU UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::KLU PROPERTIES
    IMPORTED_LOCATION "${SuiteSparse_KLU_LIBRARY}"
    INTERFACE_LINK_LIBRARIES "SuiteSparse::AMD;SuiteSparse::COLAMD;SuiteSparse::BTF;SuiteSparse::config")
  add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::CHOLMOD PROPERTIES
    IMPORTED_LOCATION "${SuiteSparse_CHOLMOD_LIBRARY}"
    INTERFACE_LINK_LIBRARIES "SuiteSparse::AMD;SuiteSparse::COLAMD;SuiteSparse::CAMD;SuiteSparse::CCOLAMD;SuiteSparse::config")
endif()
mark_as_advanced(SuiteSparse_INCLUDE_DIR)
