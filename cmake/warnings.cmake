# Warnings for the project's own targets; third-party headers come in as SYSTEM includes.
function(ncsmac_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
    -Woverloaded-virtual -Wconversion -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  if(NCSMAC_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
