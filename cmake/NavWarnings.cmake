# nav_set_warnings(TARGET): the project's warning set, applied per target (no global flags).
function(nav_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()
