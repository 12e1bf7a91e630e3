# Warnings for the project's own targets; third-party headers come in as SYSTEM includes.
function(ncsmac_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
    -Woverloaded-virtual -Wconversion -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  if(NCSMAC_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports false "may be used uninitialized" on std::variant moves once ASan's
    # instrumentation changes inlining (seen on mac::Frame in polling_gateway.cpp); the Release
    # build keeps the warning.
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
  if(NCSMAC_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
