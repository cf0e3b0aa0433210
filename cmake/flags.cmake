# Floating-point and warning flags shared by every gaitevo target.
# Determinism: a genome must replay bit for bit on every machine of a homogeneous
# cluster, so no -ffast-math, no FMA contraction and no -march=native.
add_library(gaitevo_flags INTERFACE)
target_compile_options(gaitevo_flags INTERFACE
  -Wall -Wextra -pedantic
  -ffp-contract=off -fno-fast-math
  $<$<BOOL:${GAITEVO_WERROR}>:-Werror>)
if(GAITEVO_FUZZ)
  # libFuzzer targets (tests/fuzz): clang only; the sanitizers come with them, and every
  # library is built with coverage for the fuzzer (the targets alone link libFuzzer itself).
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "gaitevo: -DGAITEVO_FUZZ=ON needs clang (CC=clang-14 CXX=clang++-14), "
                        "not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  set(GAITEVO_SANITIZE ON)
  target_compile_options(gaitevo_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()
if(GAITEVO_SANITIZE)
  # No recovery: the first UBSan report fails the test that triggered it.
  target_compile_options(gaitevo_flags INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all
                                                 -fno-omit-frame-pointer)
  target_link_options(gaitevo_flags INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
foreach(bad IN ITEMS -ffast-math -march=native -Ofast)
  if(CMAKE_CXX_FLAGS MATCHES "${bad}" OR CMAKE_CXX_FLAGS_RELEASE MATCHES "${bad}")
    message(FATAL_ERROR "gaitevo: ${bad} in CMAKE_CXX_FLAGS breaks trial determinism; remove it")
  endif()
endforeach()
