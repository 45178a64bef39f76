# hapticd_warnings(target): the project's warning set; errors when HAPTICD_WERROR is on (CI).
function(hapticd_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
                              -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion
                              -Wformat=2 -Wimplicit-fallthrough>
    $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra>)
  if(HAPTICD_SANITIZE)
    # gcc's -Wnull-dereference reports paths the sanitizers' instrumentation adds (a false "potential null
    # pointer dereference" inside libstdc++'s basic_string under TSan at -O1); Release keeps the check.
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wno-null-dereference>)
  endif()
  if(HAPTICD_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
