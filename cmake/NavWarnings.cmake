# nav_set_warnings(TARGET): the project's warning set, applied per target (no global flags).
# Warnings are errors (NAV_WARNINGS_AS_ERRORS, on by default): the build stays warning-free.
# The asan preset turns it off: with the sanitizers GCC 12 warns falsely inside libstdc++
# (maybe-uninitialized in std::regex).
option(NAV_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" ON)
function(nav_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(NAV_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()
