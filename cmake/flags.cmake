# Floating-point and warning flags shared by every gaitevo target.
# Determinism: a genome must replay bit for bit on every machine of a homogeneous
# cluster, so no -ffast-math, no FMA contraction and no -march=native.
add_library(gaitevo_flags INTERFACE)
target_compile_options(gaitevo_flags INTERFACE
  -Wall -Wextra -pedantic
  -ffp-contract=off -fno-fast-math
  $<$<BOOL:${GAITEVO_WERROR}>:-Werror>)
if(GAITEVO_SANITIZE)
  target_compile_options(gaitevo_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(gaitevo_flags INTERFACE -fsanitize=address,undefined)
endif()
foreach(bad IN ITEMS -ffast-math -march=native -Ofast)
  if(CMAKE_CXX_FLAGS MATCHES "${bad}" OR CMAKE_CXX_FLAGS_RELEASE MATCHES "${bad}")
    message(FATAL_ERROR "gaitevo: ${bad} in CMAKE_CXX_FLAGS breaks trial determinism; remove it")
  endif()
endforeach()
