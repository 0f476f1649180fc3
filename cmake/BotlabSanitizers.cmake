# BOTLAB_SANITIZE is a comma-separated list handed to -fsanitize= for every target,
# e.g. "address,undefined". Undefined behaviour aborts instead of printing and continuing,
# so a sanitizer finding fails its test.
set(BOTLAB_SANITIZE "" CACHE STRING "Sanitizers for all targets (e.g. address,undefined)")
# The vptr check is off: Debian's LCM 1.3.1 C++ header (lcm-cpp-impl.hpp) casts its C
# subscription handle to its C++ Subscription type, which UBSan's vptr check rejects; every
# other undefined-behaviour check stays on.
if(BOTLAB_SANITIZE)
  add_compile_options(-fsanitize=${BOTLAB_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  if(BOTLAB_SANITIZE MATCHES "undefined")
    add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:-fno-sanitize=vptr>")
  endif()
  # GCC's -Wmaybe-uninitialized is unreliable under sanitizer instrumentation (GCC's manual says
  # sanitizers raise its false positives and advises against -Werror with them): at the sanitizer
  # preset's -O1, GCC 12 reports libstdc++'s own <regex> states as maybe uninitialized. The
  # release build keeps the warning, with -Werror in CI.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=${BOTLAB_SANITIZE})
endif()
