# Per-target defaults: nncd sets no global flags. Every nncd target calls
# nncd_target_defaults(); consumers of the installed package get none of it.
function(nncd_target_defaults target)
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_compile_features(${target} INTERFACE cxx_std_20)
    return()
  endif()
  target_compile_features(${target} PUBLIC cxx_std_20)
  if(NNCD_PYTHON AND type STREQUAL "STATIC_LIBRARY")
    # Linked into the Python module too. No semantic interposition: calls
    # within a library still inline as they do without -fPIC.
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  endif()
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${NNCD_WERROR}>:-Werror>)
  if(NNCD_SANITIZE)
    # UBSan without the checks ASan already makes (null: a null access is a
    # SEGV report; object-size: ASan's redzones) and without vptr and
    # alignment (no downcasts or type punning here): they instrument every
    # pointer access and double the compile time of template-heavy code; the
    # arithmetic, shift, bounds, float-cast, enum/bool and return checks stay.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined
                                             -fno-sanitize=null,object-size,vptr,alignment,nonnull-attribute,returns-nonnull-attribute
                                             -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(NNCD_FUZZ AND target IN_LIST NNCD_FUZZ_INSTRUMENTED)
    # Coverage (and the sanitizers) in the libraries with the parsers that
    # libFuzzer drives: without their edges it fuzzes blind. Not in the
    # collision library, whose precomputation (clearance fields, BVHs) the
    # pose fuzzer's problems need at start-up: instrumented, it took longer
    # than the whole fuzzing budget.
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all)
  endif()
endfunction()

