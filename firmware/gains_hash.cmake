# The hash of the generated header a build compiles (docs/FORMATS.md, "The header's hash"): the
# first 16 hex digits of the SHA-256 of GAINS_DIR/tvc_gains.h's bytes, as tvc-tune computes it.
# tvc_gains_hash_definition(TARGET SOURCE GAINS_DIR): SOURCE (firmware/src/gains_tag.cpp) of
# TARGET is compiled with TVC_GAINS_HASH="<hash>"; an edit of the header re-runs CMake, so the
# image never carries a stale hash.
function(tvc_gains_hash_definition target source gains_dir)
  set(header ${gains_dir}/tvc_gains.h)
  if(NOT EXISTS ${header})
    message(FATAL_ERROR "${header}: no such file (the generated header the firmware compiles)")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${header})
  file(SHA256 ${header} sha256)
  string(SUBSTRING ${sha256} 0 16 hash)
  set_property(SOURCE ${source} TARGET_DIRECTORY ${target} APPEND PROPERTY COMPILE_DEFINITIONS
               TVC_GAINS_HASH="${hash}")
endfunction()
