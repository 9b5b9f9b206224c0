# OMPL 1.5 ships an old-style config (variables, no targets): wrap it in an
# imported target, with its headers as SYSTEM so -Werror applies to nncd only.
function(nncd_find_ompl)
  if(TARGET nncd_ompl_imported)
    set(NNCD_HAVE_OMPL ON PARENT_SCOPE)
    return()
  endif()
  find_package(ompl QUIET)
  if(NOT ompl_FOUND AND NOT OMPL_FOUND)
    set(NNCD_HAVE_OMPL OFF PARENT_SCOPE)
    return()
  endif()
  # OMPL_LIBRARIES also names Boost's shared libraries as files, which
  # Debian's libompl-dev does not pull in; libompl.so carries its own
  # dependencies, so link it alone.
  find_library(NNCD_OMPL_LIBRARY NAMES ompl HINTS ${OMPL_LIBRARY_DIRS} REQUIRED)
  add_library(nncd_ompl_imported INTERFACE IMPORTED GLOBAL)
  target_include_directories(nncd_ompl_imported SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(nncd_ompl_imported INTERFACE ${NNCD_OMPL_LIBRARY})
  set(NNCD_HAVE_OMPL ON PARENT_SCOPE)
endfunction()
