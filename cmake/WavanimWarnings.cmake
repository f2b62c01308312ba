# wavanim_warnings(target): the project's warning set, applied to every first-party target.
function(wavanim_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports -Wrestrict inside std::string::operator+ at -O2 (a false
    # positive, GCC bug 105329) for code that only concatenates strings.
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(WAVANIM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
